// The embed's small 3D view: the chair (one neutral colour: a product page, not the app's part legend) and,
// after a fit, the seated body in clay, on a floor disc; drag to turn, scroll to zoom. Renders on demand.
// The drawing buffer is kept so that tests can read the pixels.
import * as THREE from 'three';
import { disposeTree } from '../disposeTree';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { frameView } from '../ChairViewer';
import type { ChairMeshData } from '../protocol';

/** The view's background (sRGB); tests count pixels that differ from it. */
export const EMBED_CLEAR_COLOUR = '#f1f3f6';
const CHAIR_COLOUR = '#6f7b8c';
const BODY_COLOUR = '#c8a58c';
const FLOOR_COLOUR = '#e2e6ec';
const FOV_DEG = 32;
const AZIMUTH_DEG = 38;
const ELEVATION_DEG = 18;

export class EmbedViewer {
  readonly canvas: HTMLCanvasElement;
  private readonly renderer: THREE.WebGLRenderer;
  private readonly scene = new THREE.Scene();
  private readonly camera = new THREE.PerspectiveCamera(FOV_DEG, 1, 0.01, 50);
  private readonly controls: OrbitControls;
  private readonly chairMaterial = new THREE.MeshStandardMaterial({ color: CHAIR_COLOUR, roughness: 0.65, metalness: 0.05, flatShading: true, side: THREE.DoubleSide });
  private readonly bodyMaterial = new THREE.MeshStandardMaterial({ color: BODY_COLOUR, roughness: 0.75, metalness: 0 });
  private readonly edgeMaterial = new THREE.LineBasicMaterial({ color: 0x27303d, transparent: true, opacity: 0.3 });
  private readonly floor: THREE.Mesh;
  private readonly loader = new GLTFLoader();
  private readonly resizeObserver: ResizeObserver;
  private chair: THREE.Group | null = null;
  private body: THREE.Object3D | null = null;
  private chairBox = new THREE.Box3(new THREE.Vector3(-0.3, 0, -0.3), new THREE.Vector3(0.3, 0.9, 0.3));
  private forward = new THREE.Vector3(0, 0, 1);
  private frameRequested = false;
  private userMoved = false;
  /** increases with every change of what is shown; a slow GLB parse must not replace something newer */
  private generation = 0;

  constructor(private readonly container: HTMLElement) {
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.setClearColor(new THREE.Color(EMBED_CLEAR_COLOUR), 1);
    this.canvas = this.renderer.domElement;
    this.canvas.tabIndex = 0;
    this.canvas.setAttribute('role', 'img');
    this.describe('No chair yet.');
    container.appendChild(this.canvas);

    this.scene.add(new THREE.HemisphereLight(0xffffff, 0xb9b2a6, 1.7));
    const key = new THREE.DirectionalLight(0xffffff, 2.0);
    key.position.set(1.5, 3, 2.5);
    const fill = new THREE.DirectionalLight(0xdfe8ff, 0.6);
    fill.position.set(-2, 1.2, -1.5);
    this.camera.add(key, fill);  // lit from the viewer's side whichever way the view is turned
    this.scene.add(this.camera);
    this.floor = new THREE.Mesh(new THREE.CircleGeometry(1, 64), new THREE.MeshBasicMaterial({ color: FLOOR_COLOUR }));
    this.floor.rotation.x = -Math.PI / 2;
    this.scene.add(this.floor);

    this.controls = new OrbitControls(this.camera, this.canvas);
    this.controls.enableDamping = true;
    this.controls.dampingFactor = 0.12;
    this.controls.enablePan = false;
    this.controls.maxPolarAngle = Math.PI * 0.49;
    this.controls.listenToKeyEvents(this.canvas);
    this.controls.addEventListener('change', () => this.requestRender());
    this.controls.addEventListener('start', () => { this.userMoved = true; });

    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
    this.resize();
  }

  /** Shows a chair (world space, metres, Y up) facing `forward`, and removes any body. */
  showChair(mesh: ChairMeshData, forward: readonly number[], name: string): void {
    this.generation++;
    this.placeChair(mesh, forward, name);
  }

  private placeChair(mesh: ChairMeshData, forward: readonly number[], name: string): void {
    this.clearBody();
    this.clearChair();
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(mesh.positions, 3));
    geometry.setIndex(new THREE.BufferAttribute(mesh.indices, 1));
    geometry.computeVertexNormals();
    geometry.computeBoundingBox();
    const group = new THREE.Group();
    group.add(new THREE.Mesh(geometry, this.chairMaterial));
    if (mesh.indices.length / 3 <= 200_000) group.add(new THREE.LineSegments(new THREE.EdgesGeometry(geometry, 30), this.edgeMaterial));
    this.scene.add(group);
    this.chair = group;
    this.chairBox = geometry.boundingBox?.clone() ?? new THREE.Box3().setFromObject(group);
    const f = new THREE.Vector3(forward[0] ?? 0, 0, forward[2] ?? 1);
    this.forward = f.lengthSq() > 1e-8 ? f.normalize() : new THREE.Vector3(0, 0, 1);
    this.describe(`${name}. Drag or use the arrow keys to turn the view; scroll to zoom.`);
    this.resetView();
  }

  /**
   * Shows the seated body (a skinned GLB in the chair's coordinates) on `chair` (the fit's own copy of the
   * chair mesh). Resolves once drawn; rejects when the GLB does not load.
   */
  async showFit(chair: ChairMeshData, forward: readonly number[], glb: Uint8Array, description: string): Promise<void> {
    const buffer = glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength) as ArrayBuffer;
    const mine = ++this.generation;
    const gltf = await this.loader.parseAsync(buffer, '');
    if (mine !== this.generation) { disposeTree(gltf.scene, this.bodyMaterial); return; }
    this.placeChair(chair, forward, description);
    const root = gltf.scene;
    root.traverse((o) => {
      const mesh = o as THREE.Mesh;
      if (!mesh.isMesh) return;
      for (const m of Array.isArray(mesh.material) ? mesh.material : [mesh.material]) m.dispose();
      mesh.material = this.bodyMaterial;
      mesh.frustumCulled = false;  // a skinned mesh's bounds are those of its bind pose
    });
    this.scene.add(root);
    this.body = root;
    root.updateMatrixWorld(true);
    this.resetView();
  }

  /** The chair's (and body's) three-quarter view from the sitter's front left. */
  resetView(): void {
    this.userMoved = false;
    const box = this.chairBox.clone();
    if (this.body) box.union(new THREE.Box3().setFromObject(this.body, true));
    const centre = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3());
    // The floor disc: just wider than the chair and body, and inside the framed view.
    const radius = Math.max(0.4, Math.hypot(size.x, size.z) * 0.55);
    this.floor.scale.setScalar(radius);
    this.floor.position.set(centre.x, this.chairBox.min.y - 0.001, centre.z);
    for (const a of [0, 0.5, 1, 1.5]) {
      box.expandByPoint(new THREE.Vector3(centre.x + Math.cos(a * Math.PI) * radius * 0.9, this.chairBox.min.y, centre.z + Math.sin(a * Math.PI) * radius * 0.9));
    }
    const up = new THREE.Vector3(0, 1, 0);
    const left = new THREE.Vector3().crossVectors(up, this.forward).normalize();
    const az = THREE.MathUtils.degToRad(AZIMUTH_DEG), el = THREE.MathUtils.degToRad(ELEVATION_DEG);
    const dir = new THREE.Vector3()
      .addScaledVector(this.forward, Math.cos(az) * Math.cos(el))
      .addScaledVector(left, Math.sin(az) * Math.cos(el))
      .addScaledVector(up, Math.sin(el))
      .normalize();
    const tanV = Math.tan(THREE.MathUtils.degToRad(FOV_DEG) / 2);
    const { target, distance } = frameView(null, box, dir, tanV, tanV * this.camera.aspect, 1.08);
    this.camera.near = Math.max(0.01, distance / 100);
    this.camera.far = distance * 10 + 10;
    this.camera.updateProjectionMatrix();
    this.camera.position.copy(target).addScaledVector(dir, distance);
    this.camera.lookAt(target);
    this.controls.target.copy(target);
    this.controls.minDistance = distance * 0.3;
    this.controls.maxDistance = distance * 4;
    this.controls.update();
    this.renderNow();
  }

  renderNow(): void {
    this.renderer.render(this.scene, this.camera);
  }

  dispose(): void {
    this.resizeObserver.disconnect();
    this.clearBody();
    this.clearChair();
    this.controls.dispose();
    for (const m of [this.chairMaterial, this.bodyMaterial, this.edgeMaterial]) m.dispose();
    this.floor.geometry.dispose();
    (this.floor.material as THREE.Material).dispose();
    this.renderer.dispose();
    this.canvas.remove();
  }

  private describe(text: string): void {
    this.canvas.setAttribute('aria-label', `3D view: ${text}`);
  }

  private requestRender(): void {
    if (this.frameRequested) return;
    this.frameRequested = true;
    requestAnimationFrame(() => {
      this.frameRequested = false;
      this.controls.update();
      this.renderNow();
    });
  }

  private resize(): void {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    if (this.chair && !this.userMoved) this.resetView();
    else this.renderNow();
  }

  private clearChair(): void {
    if (!this.chair) return;
    this.scene.remove(this.chair);
    this.chair.traverse((o) => { if (o instanceof THREE.Mesh || o instanceof THREE.LineSegments) o.geometry.dispose(); });
    this.chair = null;
  }

  private clearBody(): void {
    if (!this.body) return;
    this.scene.remove(this.body);
    disposeTree(this.body, this.bodyMaterial);
    this.body = null;
  }
}
