// The 3D view: the analysed chair mesh coloured by part, on a floor grid in metres, with orbit controls
// and a colour legend; after a fit, the seated body on it (the posed, skinned GLB from the core, in the
// chair's coordinates). Renders on demand (after a change, a resize or a camera move), not every frame.
import * as THREE from 'three';
import { disposeTree } from './disposeTree';
import { PartLegend } from './PartLegend';
import { pressureColourAttribute } from './pressureColours';
import { Stage, frameView, viewDirection } from './Stage';
import type { ChairReport } from '../../wasm/js/chairfit.js';
import type { SnapshotSource } from './snapshot';
import {
  BODY_COLOUR,
  CAMERA_FOV_DEG,
  CLEAR_COLOUR,
  GRID_MAJOR_COLOUR,
  GRID_MINOR_COLOUR,
  GRID_SIZE_M,
  GROUP_COLOURS,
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

export class ChairViewer {
  readonly canvas: HTMLCanvasElement;
  private readonly stage: Stage;
  private readonly floor = new THREE.Group();
  private readonly legend: PartLegend;
  private readonly materials: THREE.MeshStandardMaterial[];
  private readonly outlineMaterial = new THREE.LineBasicMaterial({ color: 0x1b2330, transparent: true, opacity: 0.35 });
  private chair: THREE.Group | null = null;
  private positions: Float32Array | null = null;
  /** the chair's box (the floor sits at its bottom) */
  private chairBounds = new THREE.Box3(new THREE.Vector3(-0.3, 0, -0.3), new THREE.Vector3(0.3, 1, 0.3));
  /** what the camera frames: the chair, and the seated body when there is one */
  private bounds = this.chairBounds.clone();
  private readonly bodyMaterial = new THREE.MeshStandardMaterial({ color: BODY_COLOUR, roughness: 0.72, metalness: 0, transparent: false });
  private body: THREE.Object3D | null = null;
  private pressureChair: THREE.Mesh | null = null;
  private bodyPressure: { values: Float32Array; top: number } | null = null;
  private pressureShown = false;
  private bodyStale = false;
  private readonly pressureMaterial = new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.85, metalness: 0 });
  // See-through, so the seat's map shows under the body; the body's own loaded skin is coloured too.
  private readonly bodyPressureMaterial = new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.72, metalness: 0, transparent: true, opacity: 0.45, depthWrite: false });
  /** positions of the chair and a sample of the seated body's skinned vertices, for framing */
  private framePositions: Float32Array | null = null;
  private chairLabel = 'the chair';
  private forward = new THREE.Vector3(0, 0, 1);

  /** `legendHost` receives the colour legend (default: an overlay inside `container`). */
  constructor(container: HTMLElement, legendHost: HTMLElement = container) {
    this.stage = new Stage(container, {
      clearColour: CLEAR_COLOUR, fov_deg: CAMERA_FOV_DEG, near: 0.01, far: 100, powerPreference: 'high-performance',
      canvasClass: 'viewer-canvas',
      label: '3D view of the chair, coloured by part. Drag or use the arrow keys to move the view; scroll or pinch to zoom.',
      lights: {
        hemisphere: 1.6,
        key: { intensity: 2.2, shadow: { mapSize: 1024, bias: -0.0004, normalBias: 0.015, radius: 4 } },  // placed on the chair by placeLight
        fill: { intensity: 0.6, position: [-2, 1.5, -1.5] },
      },
      orbit: { pan: true, maxPolarAngle: Math.PI * 0.495 },  // stay above the floor
    });
    this.canvas = this.stage.canvas;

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
    this.stage.scene.add(this.floor);
    this.legend = new PartLegend(legendHost);

    this.stage.onResize = () => {
      if (this.chair && !this.stage.userMoved) this.resetView();
      else this.stage.renderNow();
    };
    this.stage.resize();
    this.buildFloor();
    this.stage.controls?.update();
    this.stage.renderNow();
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
    // The crease outline (a few hundred ms on a big chair) is added after the chair is first drawn.
    if (triCount <= MAX_OUTLINE_TRIANGLES) this.addOutlineSoon(group, geometry);
    this.stage.scene.add(group);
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
    this.legend.show(triangles);
    this.frameOrKeep(keepView);
  }

  /**
   * Seats a body on the chair shown: `glb` is the core's posed, skinned body in the chair's coordinates
   * (the pose is in its joint nodes). Replaces any body shown before and frames both. `description` names
   * the body for the canvas's accessible text. Resolves once drawn; rejects if the GLB does not load.
   */
  async showSeatedBody(glb: Uint8Array, description: string, { keepView = false } = {}): Promise<void> {
    const root = await this.stage.parseGlb(glb);
    if (!root) return;  // another body was shown or the body cleared meanwhile
    this.removeBody();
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
    this.stage.scene.add(root);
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

  /** Adds the crease outline to `group` once the frame showing it without one is on screen (if it is still shown). */
  private addOutlineSoon(group: THREE.Group, geometry: THREE.BufferGeometry): void {
    requestAnimationFrame(() => setTimeout(() => {
      if (this.chair !== group) return;
      group.add(new THREE.LineSegments(new THREE.EdgesGeometry(geometry, 28), this.outlineMaterial));
      this.requestRender();
    }, 0));
  }

  /** Frames the scene again, unless `keep` and the user moved the view (then it is drawn as they left it). */
  private frameOrKeep(keep: boolean): void {
    if (keep && this.stage.userMoved) this.stage.renderNow();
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
      this.stage.scene.remove(this.pressureChair);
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
      this.stage.scene.add(this.pressureChair);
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
    this.bodyStale = stale;
    this.bodyMaterial.transparent = stale;
    this.bodyMaterial.opacity = stale ? 0.38 : 1;
    this.bodyMaterial.depthWrite = !stale;
    this.bodyMaterial.color.set(stale ? '#8d96a3' : BODY_COLOUR);
    this.bodyMaterial.needsUpdate = true;
    this.requestRender();
  }

  /** Removes the seated body (and drops one still being read); the chair stays. */
  clearBody(render = true): void {
    this.stage.dropParses();
    if (!this.body) return;
    this.removeBody();
    this.bounds = this.chairBounds.clone();
    this.framePositions = this.positions;
    this.describe(null);
    if (render) { this.placeLight(); this.resetView(); }
  }

  private removeBody(): void {
    if (!this.body) return;
    this.stage.scene.remove(this.body);
    disposeTree(this.body, this.bodyMaterial);
    this.body = null;
  }

  /** Frames the chair (and a seated body) from its front-left three-quarter view (the sitter's left, slightly above). */
  resetView(): void {
    const box = this.bounds;
    const dir = viewDirection(this.forward, VIEW_AZIMUTH_DEG, VIEW_ELEVATION_DEG);
    const tan = this.stage.tanHalfFov;
    const { target, distance } = frameView(this.framePositions, box, dir, tan.v, tan.h, 1.16);
    const size = box.getSize(new THREE.Vector3()).length();
    this.stage.lookFrom(target, dir, distance, { far: distance * 10 + size * 4 + GRID_SIZE_M * 2, minDistance: Math.max(0.05, size * 0.15), maxDistance: distance * 6 });
  }

  /** Renders synchronously (the drawing buffer is preserved, so tests can read it straight after). */
  renderNow(): void {
    this.stage.renderNow();
  }

  /**
   * The view as the user sees it (same camera, same aspect), drawn again at `width` device pixels across
   * (at least the canvas's own), with a seated body solid even while its fit is marked stale: a copy for a
   * picture of the fit (snapshot.ts). The canvas is drawn back at its own size afterwards.
   */
  capture(width = 1600): SnapshotSource {
    const renderer = this.stage.renderer;
    const cssW = Math.max(1, this.stage.container.clientWidth), cssH = Math.max(1, this.stage.container.clientHeight);
    const ratio = renderer.getPixelRatio();
    const k = Math.min(4, Math.max(ratio, width / cssW));
    const stale = this.bodyStale;
    if (stale) this.setBodyStale(false);
    renderer.setPixelRatio(k);
    renderer.setSize(cssW, cssH, false);
    this.stage.renderNow();
    const copy = document.createElement('canvas');
    copy.width = this.canvas.width;
    copy.height = this.canvas.height;
    copy.getContext('2d')?.drawImage(this.canvas, 0, 0);
    renderer.setPixelRatio(ratio);
    renderer.setSize(cssW, cssH, false);
    if (stale) this.setBodyStale(true);
    this.stage.renderNow();
    return { image: copy, width: copy.width, height: copy.height };
  }

  requestRender(): void {
    this.stage.requestRender();
  }

  /** Information for tests and for the page: WebGL renderer string. */
  describeGpu(): string {
    return this.stage.describeGpu();
  }

  dispose(): void {
    this.clearBody(false);
    this.bodyMaterial.dispose();
    this.clearChair();
    for (const m of this.materials) m.dispose();
    this.outlineMaterial.dispose();
    for (const m of [this.pressureMaterial, this.bodyPressureMaterial]) m.dispose();
    this.stage.dispose();
  }

  private clearChair(): void {
    this.setPressureOverlay(null, false);
    if (!this.chair) return;
    this.stage.scene.remove(this.chair);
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
    this.stage.keyLight.position.copy(centre)
      .addScaledVector(this.forward, 1.2 * r)
      .addScaledVector(left, 0.9 * r)
      .add(new THREE.Vector3(0, 2.2 * r, 0));
    this.stage.keyLight.target.position.copy(centre);
    const cam = this.stage.keyLight.shadow.camera;
    cam.left = -1.6 * r; cam.right = 1.6 * r; cam.top = 1.6 * r; cam.bottom = -1.6 * r;
    cam.near = 0.01; cam.far = 6 * r;
    this.stage.keyLight.shadow.normalBias = 0.012 * r;
    cam.updateProjectionMatrix();
    this.stage.keyLight.target.updateMatrixWorld();
  }

  /** The canvas's accessible text: the chair, and the body seated on it. */
  private describe(body: string | null): void {
    const what = body ? `${body} seated on ${this.chairLabel}, the chair coloured by part` : `${this.chairLabel}, coloured by part`;
    this.stage.describe(`3D view of ${what}. Drag or use the arrow keys to move the view; scroll or pinch to zoom.`);
  }
}
