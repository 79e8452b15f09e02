// The 3D view: the analysed chair mesh coloured by part, on a floor grid in metres, with orbit controls
// and a colour legend; after a fit, the seated body on it (the posed, skinned GLB from the core, in the
// chair's coordinates). Renders on demand (after a change, a resize or a camera move), not every frame.
import * as THREE from 'three';
import { disposeTree } from './disposeTree';
import { pressureColourAttribute } from './pressureColours';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import type { ChairReport } from '../../wasm/js/chairfit.js';
import {
  BODY_COLOUR,
  CAMERA_FOV_DEG,
  CLEAR_COLOUR,
  GRID_MAJOR_COLOUR,
  GRID_MINOR_COLOUR,
  GRID_SIZE_M,
  GROUP_COLOURS,
  GROUP_LABELS,
  PART_CODES,
  PART_GROUP,
  VIEW_AZIMUTH_DEG,
  VIEW_ELEVATION_DEG,
  type PartGroup,
} from './constants';
import type { ChairMeshData } from './protocol';

/** Material slot of each legend group (geometry groups are sorted in this order). */
const GROUP_ORDER: readonly PartGroup[] = ['seat', 'back', 'arm', 'other', 'unknown'];
/** Above this many triangles the crease outline is skipped (it costs time and memory). */
const MAX_OUTLINE_TRIANGLES = 200_000;

/** Builds an indexed geometry whose triangles are sorted by legend group, with one draw group per group. */
export function buildPartGeometry(mesh: ChairMeshData): { geometry: THREE.BufferGeometry; triangles: Record<PartGroup, number> } {
  const triCount = Math.floor(mesh.indices.length / 3);
  const slotOfCode = PART_CODES.map((name) => GROUP_ORDER.indexOf(PART_GROUP[name]));
  const unknownSlot = GROUP_ORDER.indexOf('unknown');
  const slotOf = (t: number): number => {
    const code = t < mesh.parts.length ? mesh.parts[t] : 0;
    return code < slotOfCode.length ? slotOfCode[code] : unknownSlot;
  };
  const counts = new Array<number>(GROUP_ORDER.length).fill(0);
  for (let t = 0; t < triCount; t++) counts[slotOf(t)]++;
  const starts: number[] = [];
  let acc = 0;
  for (const c of counts) { starts.push(acc); acc += c; }
  const sorted = new Uint32Array(triCount * 3);
  const cursor = starts.slice();
  for (let t = 0; t < triCount; t++) {
    const o = cursor[slotOf(t)]++ * 3;
    sorted[o] = mesh.indices[t * 3];
    sorted[o + 1] = mesh.indices[t * 3 + 1];
    sorted[o + 2] = mesh.indices[t * 3 + 2];
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(mesh.positions, 3));
  geometry.setIndex(new THREE.BufferAttribute(sorted, 1));
  GROUP_ORDER.forEach((_, slot) => { if (counts[slot] > 0) geometry.addGroup(starts[slot] * 3, counts[slot] * 3, slot); });
  geometry.computeVertexNormals();  // shading is flat (derivatives); the normals serve the shadow's normal bias
  geometry.computeBoundingBox();
  geometry.computeBoundingSphere();
  const triangles = Object.fromEntries(GROUP_ORDER.map((g, i) => [g, counts[i]])) as Record<PartGroup, number>;
  return { geometry, triangles };
}

/**
 * Where to aim a perspective camera looking along -`dir` (a unit vector from the target towards the
 * camera), and how far back to put it, so that every vertex fits the view with `margin` to spare and the
 * chair is centred on screen. Uses at most ~100k vertices (evenly strided); the box corners without them.
 */
export function frameView(positions: Float32Array | null, box: THREE.Box3, dir: THREE.Vector3, tanV: number,
  tanH: number, margin: number): { target: THREE.Vector3; distance: number } {
  const up = Math.abs(dir.y) > 0.999 ? new THREE.Vector3(0, 0, -1) : new THREE.Vector3(0, 1, 0);
  const right = new THREE.Vector3().crossVectors(up, dir).normalize();
  const camUp = new THREE.Vector3().crossVectors(dir, right);
  const c = box.getCenter(new THREE.Vector3());
  // Points in camera axes relative to the box centre: x right, y up, z towards the camera.
  let pts: number[];
  const n = positions ? positions.length / 3 : 0;
  if (positions && n > 0) {
    const stride = Math.max(1, Math.ceil(n / 100_000));
    pts = [];
    for (let i = 0; i < n; i += stride) {
      const px = positions[i * 3] - c.x, py = positions[i * 3 + 1] - c.y, pz = positions[i * 3 + 2] - c.z;
      pts.push(px * right.x + py * right.y + pz * right.z, px * camUp.x + py * camUp.y + pz * camUp.z,
        px * dir.x + py * dir.y + pz * dir.z);
    }
  } else {
    pts = [];
    for (let i = 0; i < 8; i++) {
      const p = new THREE.Vector3(i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y, i & 4 ? box.max.z : box.min.z).sub(c);
      pts.push(p.dot(right), p.dot(camUp), p.dot(dir));
    }
  }
  // Start from the centre of the orthographic outline, then correct once for perspective.
  let xmin = Infinity, xmax = -Infinity, ymin = Infinity, ymax = -Infinity;
  for (let i = 0; i < pts.length; i += 3) {
    xmin = Math.min(xmin, pts[i]); xmax = Math.max(xmax, pts[i]);
    ymin = Math.min(ymin, pts[i + 1]); ymax = Math.max(ymax, pts[i + 1]);
  }
  let cx = (xmin + xmax) / 2, cy = (ymin + ymax) / 2, dist = 0;
  const fit = (): number => {
    let d = 0.05;
    for (let i = 0; i < pts.length; i += 3) {
      const z = pts[i + 2];
      d = Math.max(d, z + Math.abs(pts[i] - cx) / tanH, z + Math.abs(pts[i + 1] - cy) / tanV);
    }
    return d;
  };
  for (let pass = 0; pass < 2; pass++) {
    dist = fit();
    let nxMin = Infinity, nxMax = -Infinity, nyMin = Infinity, nyMax = -Infinity;
    for (let i = 0; i < pts.length; i += 3) {
      const depth = Math.max(1e-6, dist - pts[i + 2]);
      const nx = (pts[i] - cx) / (depth * tanH), ny = (pts[i + 1] - cy) / (depth * tanV);
      nxMin = Math.min(nxMin, nx); nxMax = Math.max(nxMax, nx); nyMin = Math.min(nyMin, ny); nyMax = Math.max(nyMax, ny);
    }
    cx += ((nxMin + nxMax) / 2) * dist * tanH;
    cy += ((nyMin + nyMax) / 2) * dist * tanV;
  }
  dist = fit() * margin;
  const target = c.clone().addScaledVector(right, cx).addScaledVector(camUp, cy);
  return { target, distance: dist };
}

export class ChairViewer {
  readonly canvas: HTMLCanvasElement;
  private readonly renderer: THREE.WebGLRenderer;
  private readonly scene = new THREE.Scene();
  private readonly camera = new THREE.PerspectiveCamera(CAMERA_FOV_DEG, 1, 0.01, 100);
  private readonly controls: OrbitControls;
  private readonly keyLight = new THREE.DirectionalLight(0xffffff, 2.2);
  private readonly floor = new THREE.Group();
  private readonly legend: HTMLElement;
  private readonly materials: THREE.MeshStandardMaterial[];
  private readonly outlineMaterial = new THREE.LineBasicMaterial({ color: 0x1b2330, transparent: true, opacity: 0.35 });
  private chair: THREE.Group | null = null;
  private positions: Float32Array | null = null;
  /** the chair's box (the floor sits at its bottom) */
  private chairBounds = new THREE.Box3(new THREE.Vector3(-0.3, 0, -0.3), new THREE.Vector3(0.3, 1, 0.3));
  /** what the camera frames: the chair, and the seated body when there is one */
  private bounds = this.chairBounds.clone();
  private readonly loader = new GLTFLoader();
  private readonly bodyMaterial = new THREE.MeshStandardMaterial({ color: BODY_COLOUR, roughness: 0.72, metalness: 0, transparent: false });
  private body: THREE.Object3D | null = null;
  private pressureChair: THREE.Mesh | null = null;
  private bodyPressure: { values: Float32Array; top: number } | null = null;
  private pressureShown = false;
  private readonly pressureMaterial = new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.85, metalness: 0 });
  // See-through, so the seat's map shows under the body; the body's own loaded skin is coloured too.
  private readonly bodyPressureMaterial = new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.72, metalness: 0, transparent: true, opacity: 0.45, depthWrite: false });
  /** positions of the chair and a sample of the seated body's skinned vertices, for framing */
  private framePositions: Float32Array | null = null;
  /** increases with every body shown or cleared: a slow parse of an older GLB must not come back */
  private bodyGeneration = 0;
  private chairLabel = 'the chair';
  private forward = new THREE.Vector3(0, 0, 1);
  private frameRequested = false;
  /** true once the user moved the camera: a resize then keeps their view instead of framing again */
  private userMoved = false;
  private readonly resizeObserver: ResizeObserver;

  /** `legendHost` receives the colour legend (default: an overlay inside `container`). */
  constructor(private readonly container: HTMLElement, legendHost: HTMLElement = container) {
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true, powerPreference: 'high-performance' });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.setClearColor(new THREE.Color(CLEAR_COLOUR), 1);
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = THREE.PCFShadowMap;  // r187: PCFSoftShadowMap is gone; PCF with shadow.radius blurs
    this.canvas = this.renderer.domElement;
    this.canvas.className = 'viewer-canvas';
    this.canvas.tabIndex = 0;
    this.canvas.setAttribute('role', 'img');
    this.canvas.setAttribute('aria-label', '3D view of the chair, coloured by part. Drag or use the arrow keys to move the view; scroll or pinch to zoom.');
    container.appendChild(this.canvas);

    this.materials = GROUP_ORDER.map((g) => new THREE.MeshStandardMaterial({
      color: new THREE.Color(GROUP_COLOURS[g]),
      roughness: 0.7,
      metalness: 0,
      flatShading: true,
      side: THREE.DoubleSide,
      polygonOffset: true,
      polygonOffsetFactor: 1,
      polygonOffsetUnits: 1,
    }));

    this.scene.add(new THREE.HemisphereLight(0xffffff, 0xb9b2a6, 1.6));
    this.keyLight.castShadow = true;
    this.keyLight.shadow.mapSize.set(1024, 1024);
    this.keyLight.shadow.bias = -0.0004;
    this.keyLight.shadow.normalBias = 0.015;
    this.keyLight.shadow.radius = 4;
    this.scene.add(this.keyLight, this.keyLight.target);
    const fill = new THREE.DirectionalLight(0xdfe8ff, 0.6);
    fill.position.set(-2, 1.5, -1.5);
    this.scene.add(fill);
    this.scene.add(this.floor);

    this.controls = new OrbitControls(this.camera, this.canvas);
    this.controls.enableDamping = true;
    this.controls.dampingFactor = 0.12;
    this.controls.screenSpacePanning = true;
    this.controls.maxPolarAngle = Math.PI * 0.495;  // stay above the floor
    this.controls.listenToKeyEvents(this.canvas);
    this.controls.addEventListener('change', () => this.requestRender());
    this.controls.addEventListener('start', () => { this.userMoved = true; });

    this.legend = document.createElement('div');
    this.legend.className = 'legend';
    legendHost.appendChild(this.legend);
    this.renderLegend(null);

    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
    this.resize();
    this.buildFloor();
    this.frame();
  }

  /**
   * Replaces the chair shown (and removes a seated body). The mesh's arrays are used directly (not copied).
   * `keepView` keeps a view the user moved (the designer's chair, made again as a slider moves).
   */
  showChair(mesh: ChairMeshData, report: ChairReport, label = 'the chair', { keepView = false } = {}): void {
    this.clearBody(false);
    this.clearChair();
    this.chairLabel = label;
    this.describe(null);
    const { geometry, triangles } = buildPartGeometry(mesh);
    const group = new THREE.Group();
    const solid = new THREE.Mesh(geometry, this.materials);
    solid.castShadow = true;
    solid.receiveShadow = true;
    group.add(solid);
    const triCount = mesh.indices.length / 3;
    if (triCount <= MAX_OUTLINE_TRIANGLES) {
      const edges = new THREE.EdgesGeometry(geometry, 28);
      group.add(new THREE.LineSegments(edges, this.outlineMaterial));
    }
    this.scene.add(group);
    this.chair = group;
    this.positions = mesh.positions;
    this.framePositions = mesh.positions;
    this.chairBounds = geometry.boundingBox ? geometry.boundingBox.clone() : new THREE.Box3().setFromObject(group);
    this.bounds = this.chairBounds.clone();
    const f = report.forward;
    const fw = new THREE.Vector3(f?.[0] ?? 0, 0, f?.[2] ?? 1);
    this.forward = fw.lengthSq() > 1e-8 ? fw.normalize() : new THREE.Vector3(0, 0, 1);
    this.buildFloor();
    this.placeLight();
    this.renderLegend(triangles);
    this.frameOrKeep(keepView);
  }

  /**
   * Seats a body on the chair shown: `glb` is the core's posed, skinned body in the chair's coordinates
   * (the pose is in its joint nodes). Replaces any body shown before and frames both. `description` names
   * the body for the canvas's accessible text. Resolves once drawn; rejects if the GLB does not load.
   */
  async showSeatedBody(glb: Uint8Array, description: string, { keepView = false } = {}): Promise<void> {
    const mine = ++this.bodyGeneration;
    const buffer = glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength) as ArrayBuffer;
    const gltf = await this.loader.parseAsync(buffer, '');
    if (mine !== this.bodyGeneration) { disposeTree(gltf.scene, this.bodyMaterial); return; }
    this.clearBody(false);
    this.bodyGeneration = mine;
    const root = gltf.scene;
    root.updateMatrixWorld(true);
    const sample: number[] = [];
    const v = new THREE.Vector3();
    root.traverse((o) => {
      const mesh = o as THREE.Mesh;
      if (!mesh.isMesh) return;
      const old = mesh.material;
      for (const m of Array.isArray(old) ? old : [old]) m.dispose();
      mesh.material = this.bodyMaterial;
      mesh.castShadow = true;
      mesh.receiveShadow = true;
      mesh.frustumCulled = false;  // a skinned mesh's bounds are those of its bind pose
      const skinned = o as THREE.SkinnedMesh;
      const count = mesh.geometry.attributes.position?.count ?? 0;
      const stride = Math.max(1, Math.ceil(count / 4000));
      for (let i = 0; i < count; i += stride) {
        if (skinned.isSkinnedMesh) skinned.getVertexPosition(i, v);
        else v.fromBufferAttribute(mesh.geometry.attributes.position, i);
        v.applyMatrix4(mesh.matrixWorld);
        sample.push(v.x, v.y, v.z);
      }
    });
    this.body = root;
    this.scene.add(root);
    this.setBodyStale(false);
    const bodyPositions = new Float32Array(sample);
    const bodyBox = new THREE.Box3().setFromArray(bodyPositions);
    this.bounds = this.chairBounds.clone().union(bodyBox);
    const chairN = this.positions ? this.positions.length : 0;
    const stride = Math.max(1, Math.ceil(chairN / 3 / 20000));
    const merged: number[] = [];
    if (this.positions) for (let i = 0; i < chairN; i += 3 * stride) merged.push(this.positions[i], this.positions[i + 1], this.positions[i + 2]);
    for (const x of bodyPositions) merged.push(x);
    this.framePositions = new Float32Array(merged);
    this.describe(description);
    this.placeLight();
    this.frameOrKeep(keepView);
  }

  /** Frames the scene again, unless `keep` and the user moved the view (then it is drawn as they left it). */
  private frameOrKeep(keep: boolean): void {
    if (keep && this.userMoved) this.renderNow();
    else this.resetView();
  }

  /**
   * The pressure overlay (a fit's seat deformation): the deformed chair coloured by its pressure per vertex
   * in place of the part colours, and the seated body coloured by its own. `null` removes it. `top` is the
   * colour map's highest value (kPa). Shown only while `visible`.
   */
  setPressureOverlay(overlay: { positions: Float32Array; indices: Uint32Array; chairKpa: Float32Array; bodyKpa: Float32Array; top: number } | null,
    visible: boolean): void {
    if (this.pressureChair) {
      this.scene.remove(this.pressureChair);
      this.pressureChair.geometry.dispose();
      this.pressureChair = null;
    }
    this.bodyPressure = null;
    if (overlay && overlay.chairKpa.length * 3 === overlay.positions.length) {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(overlay.positions, 3));
      g.setIndex(new THREE.BufferAttribute(overlay.indices, 1));
      g.setAttribute('color', pressureColourAttribute(overlay.chairKpa, overlay.top));
      g.computeVertexNormals();
      this.pressureChair = new THREE.Mesh(g, this.pressureMaterial);
      this.pressureChair.receiveShadow = true;
      this.scene.add(this.pressureChair);
      this.bodyPressure = { values: overlay.bodyKpa, top: overlay.top };
    }
    this.showPressure(visible);
  }

  /** Shows or hides the pressure overlay set by setPressureOverlay (no-op without one). */
  showPressure(visible: boolean): void {
    const on = visible && this.pressureChair !== null;
    this.pressureShown = on;
    if (this.pressureChair) this.pressureChair.visible = on;
    if (this.chair) this.chair.visible = !on;
    if (this.body) {
      this.body.traverse((o) => {
        const mesh = o as THREE.Mesh;
        if (!mesh.isMesh) return;
        const count = mesh.geometry.attributes.position?.count ?? 0;
        if (on && this.bodyPressure && this.bodyPressure.values.length === count) {
          mesh.geometry.setAttribute('color', pressureColourAttribute(this.bodyPressure.values, this.bodyPressure.top));
          mesh.material = this.bodyPressureMaterial;
        } else {
          mesh.material = this.bodyMaterial;
        }
      });
    }
    this.requestRender();
  }

  /** True while the pressure overlay is drawn. */
  get pressureVisible(): boolean {
    return this.pressureShown;
  }

  /** True when a seated body is shown. */
  get hasBody(): boolean {
    return this.body !== null;
  }

  /** Draws the seated body faded (its fit is for another body or chair than those chosen now), or solid again. */
  setBodyStale(stale: boolean): void {
    this.bodyMaterial.transparent = stale;
    this.bodyMaterial.opacity = stale ? 0.38 : 1;
    this.bodyMaterial.depthWrite = !stale;
    this.bodyMaterial.color.set(stale ? '#8d96a3' : BODY_COLOUR);
    this.bodyMaterial.needsUpdate = true;
    this.requestRender();
  }

  /** Removes the seated body; the chair stays. */
  clearBody(render = true): void {
    this.bodyGeneration++;
    if (!this.body) return;
    this.scene.remove(this.body);
    disposeTree(this.body, this.bodyMaterial);
    this.body = null;
    this.bounds = this.chairBounds.clone();
    this.framePositions = this.positions;
    this.describe(null);
    if (render) { this.placeLight(); this.resetView(); }
  }

  /** Frames the chair (and a seated body) from its front-left three-quarter view (the sitter's left, slightly above). */
  resetView(): void {
    this.userMoved = false;
    const box = this.bounds;
    const up = new THREE.Vector3(0, 1, 0);
    const left = new THREE.Vector3().crossVectors(up, this.forward).normalize();
    const az = THREE.MathUtils.degToRad(VIEW_AZIMUTH_DEG);
    const el = THREE.MathUtils.degToRad(VIEW_ELEVATION_DEG);
    const dir = new THREE.Vector3()
      .addScaledVector(this.forward, Math.cos(az) * Math.cos(el))
      .addScaledVector(left, Math.sin(az) * Math.cos(el))
      .addScaledVector(up, Math.sin(el))
      .normalize();
    const tanV = Math.tan(THREE.MathUtils.degToRad(this.camera.fov) / 2);
    const { target, distance: dist } = frameView(this.framePositions, box, dir, tanV, tanV * this.camera.aspect, 1.16);
    const size = box.getSize(new THREE.Vector3()).length();
    this.camera.near = Math.max(0.01, dist / 100);
    this.camera.far = dist * 10 + size * 4 + GRID_SIZE_M * 2;
    this.camera.updateProjectionMatrix();
    this.camera.position.copy(target).addScaledVector(dir, dist);
    this.camera.lookAt(target);
    this.controls.target.copy(target);
    this.controls.minDistance = Math.max(0.05, size * 0.15);
    this.controls.maxDistance = dist * 6;
    this.controls.update();
    this.renderNow();
  }

  /** Renders synchronously (the drawing buffer is preserved, so tests can read it straight after). */
  renderNow(): void {
    this.renderer.render(this.scene, this.camera);
  }

  requestRender(): void {
    if (this.frameRequested) return;
    this.frameRequested = true;
    requestAnimationFrame(() => this.frame());
  }

  /** Information for tests and for the page: WebGL renderer string. */
  describeGpu(): string {
    const gl = this.renderer.getContext();
    const ext = gl.getExtension('WEBGL_debug_renderer_info');
    return String(ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
  }

  dispose(): void {
    this.resizeObserver.disconnect();
    this.clearBody(false);
    this.bodyMaterial.dispose();
    this.clearChair();
    this.controls.dispose();
    for (const m of this.materials) m.dispose();
    this.outlineMaterial.dispose();
    this.renderer.dispose();
  }

  private frame(): void {
    this.frameRequested = false;
    this.controls.update();  // dispatches 'change' (and so another frame) while damping is still moving
    this.renderNow();
  }

  private resize(): void {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    if (this.chair && !this.userMoved) this.resetView();
    else this.renderNow();  // resizing clears the canvas: draw again before the next paint
  }

  private clearChair(): void {
    this.setPressureOverlay(null, false);
    if (!this.chair) return;
    this.scene.remove(this.chair);
    this.chair.traverse((o) => {
      if (o instanceof THREE.Mesh || o instanceof THREE.LineSegments) o.geometry.dispose();
    });
    this.chair = null;
  }

  /** Floor grid in metres (10 cm squares, a darker line every metre) and a shadow catcher, at the chair's lowest point. */
  private buildFloor(): void {
    for (const child of [...this.floor.children]) {
      this.floor.remove(child);
      if (child instanceof THREE.Mesh || child instanceof THREE.LineSegments) {
        child.geometry.dispose();
        (child.material as THREE.Material).dispose();
      }
    }
    const centre = this.chairBounds.getCenter(new THREE.Vector3());
    const minor = new THREE.GridHelper(GRID_SIZE_M, GRID_SIZE_M * 10, GRID_MINOR_COLOUR, GRID_MINOR_COLOUR);
    const major = new THREE.GridHelper(GRID_SIZE_M, GRID_SIZE_M, GRID_MAJOR_COLOUR, GRID_MAJOR_COLOUR);
    major.position.y = 0.0005;
    const shadow = new THREE.Mesh(new THREE.PlaneGeometry(GRID_SIZE_M, GRID_SIZE_M), new THREE.ShadowMaterial({ opacity: 0.2 }));
    shadow.rotation.x = -Math.PI / 2;
    shadow.position.y = 0.001;
    shadow.receiveShadow = true;
    this.floor.add(minor, major, shadow);
    // Grid lines on whole metres of the chair's own coordinates.
    this.floor.position.set(Math.round(centre.x), this.chairBounds.min.y, Math.round(centre.z));
  }

  private placeLight(): void {
    const centre = this.bounds.getCenter(new THREE.Vector3());
    const size = this.bounds.getSize(new THREE.Vector3());
    const r = Math.max(size.x, size.y, size.z, 0.3);
    const left = new THREE.Vector3().crossVectors(new THREE.Vector3(0, 1, 0), this.forward);
    this.keyLight.position.copy(centre)
      .addScaledVector(this.forward, 1.2 * r)
      .addScaledVector(left, 0.9 * r)
      .add(new THREE.Vector3(0, 2.2 * r, 0));
    this.keyLight.target.position.copy(centre);
    const cam = this.keyLight.shadow.camera;
    cam.left = -1.6 * r; cam.right = 1.6 * r; cam.top = 1.6 * r; cam.bottom = -1.6 * r;
    cam.near = 0.01; cam.far = 6 * r;
    this.keyLight.shadow.normalBias = 0.012 * r;
    cam.updateProjectionMatrix();
    this.keyLight.target.updateMatrixWorld();
  }

  /** The canvas's accessible text: the chair, and the body seated on it. */
  private describe(body: string | null): void {
    const what = body ? `${body} seated on ${this.chairLabel}, the chair coloured by part` : `${this.chairLabel}, coloured by part`;
    this.canvas.setAttribute('aria-label', `3D view of ${what}. Drag or use the arrow keys to move the view; scroll or pinch to zoom.`);
  }

  private renderLegend(triangles: Record<PartGroup, number> | null): void {
    this.legend.replaceChildren();
    const title = document.createElement('h2');
    title.className = 'visually-hidden';
    title.id = 'legend-title';
    title.textContent = 'Colours of the parts';
    const list = document.createElement('ul');
    list.setAttribute('aria-labelledby', title.id);
    for (const { group, label } of GROUP_LABELS) {
      const n = triangles?.[group] ?? 0;
      if (group === 'unknown' && n === 0) continue;
      const li = document.createElement('li');
      if (triangles && n === 0) li.className = 'absent';
      const sw = document.createElement('span');
      sw.className = 'swatch';
      sw.style.background = GROUP_COLOURS[group];
      sw.setAttribute('aria-hidden', 'true');
      const text = document.createElement('span');
      text.textContent = triangles && n === 0 ? `${label} (none)` : label;
      li.append(sw, text);
      li.dataset.group = group;
      list.appendChild(li);
    }
    this.legend.append(title, list);
  }
}
