// The live preview of the body: a small three.js view of the skinned GLB the core made (or imported), on
// a floor, beside a height ruler with a tick every 10 cm. The camera stays put for bodies up to 2 m so a
// taller or heavier body looks taller or wider; drag or the arrow keys turn the body. Renders on demand.
import * as THREE from 'three';
import { disposeTree } from './disposeTree';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { BODY_COLOUR, CLEAR_COLOUR } from './constants';

const RULER_COLOUR = '#6b7584';
const CAMERA_FOV_DEG = 28;
/** The view always holds this box (metres; the body stands at the origin facing +Z), and the body's own. */
const REFERENCE_BOX = new THREE.Box3(new THREE.Vector3(-0.5, 0, -0.3), new THREE.Vector3(0.5, 2.0, 0.35));
const START_YAW = THREE.MathUtils.degToRad(-28);
const KEY_STEP = THREE.MathUtils.degToRad(15);

export class BodyPreview {
  readonly canvas: HTMLCanvasElement;
  private readonly renderer: THREE.WebGLRenderer;
  private readonly scene = new THREE.Scene();
  private readonly camera = new THREE.PerspectiveCamera(CAMERA_FOV_DEG, 1, 0.05, 30);
  private readonly turntable = new THREE.Group();
  private readonly ruler = new THREE.Group();
  private readonly material = new THREE.MeshStandardMaterial({ color: BODY_COLOUR, roughness: 0.75, metalness: 0 });
  private readonly loader = new GLTFLoader();
  private readonly resizeObserver: ResizeObserver;
  private body: THREE.Object3D | null = null;
  private bodyBox = new THREE.Box3(new THREE.Vector3(-0.25, 0, -0.15), new THREE.Vector3(0.25, 1.7, 0.15));
  private yaw = START_YAW;
  private frameRequested = false;
  /** increases with every show(); a slower parse of an older GLB must not replace a newer body */
  private generation = 0;

  constructor(private readonly container: HTMLElement) {
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.setClearColor(new THREE.Color(CLEAR_COLOUR), 1);
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = THREE.PCFShadowMap;
    this.canvas = this.renderer.domElement;
    this.canvas.className = 'body-preview-canvas';
    this.canvas.tabIndex = 0;
    this.canvas.setAttribute('role', 'img');
    container.appendChild(this.canvas);
    this.describe('No body yet.');

    this.scene.add(new THREE.HemisphereLight(0xffffff, 0xb9b2a6, 1.7));
    const key = new THREE.DirectionalLight(0xffffff, 2.0);
    key.position.set(1.2, 3.2, 2.4);
    key.castShadow = true;
    key.shadow.mapSize.set(512, 512);
    key.shadow.radius = 3;
    key.shadow.bias = -0.0005;
    const cam = key.shadow.camera;
    cam.left = -1.2; cam.right = 1.2; cam.top = 2.4; cam.bottom = -0.4; cam.near = 0.5; cam.far = 7;
    this.scene.add(key, key.target);
    const fill = new THREE.DirectionalLight(0xdfe8ff, 0.7);
    fill.position.set(-2, 1.2, -1);
    this.scene.add(fill);

    const floor = new THREE.Mesh(new THREE.CircleGeometry(0.55, 48), new THREE.MeshBasicMaterial({ color: '#dde2ea' }));
    floor.rotation.x = -Math.PI / 2;
    const shadow = new THREE.Mesh(new THREE.CircleGeometry(0.55, 48), new THREE.ShadowMaterial({ opacity: 0.22 }));
    shadow.rotation.x = -Math.PI / 2;
    shadow.position.y = 0.001;
    shadow.receiveShadow = true;
    this.scene.add(floor, shadow, this.turntable, this.ruler);

    this.bindControls();
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
    this.resize();
  }

  /**
   * Shows a body GLB (the skinned mesh over the 18 joints, feet on y = 0, facing +Z). `description` is the
   * canvas's accessible text, e.g. "Me: 163 cm, 68 kg". Resolves once drawn; rejects if the GLB does not load.
   */
  async show(glb: Uint8Array, description: string): Promise<void> {
    const mine = ++this.generation;
    const buffer = glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength) as ArrayBuffer;
    const gltf = await this.loader.parseAsync(buffer, '');
    if (mine !== this.generation) { disposeTree(gltf.scene, this.material); return; }
    const root = gltf.scene;
    root.traverse((o) => {
      const mesh = o as THREE.Mesh;
      if (!mesh.isMesh) return;
      const old = mesh.material;
      for (const m of Array.isArray(old) ? old : [old]) m.dispose();
      mesh.material = this.material;
      mesh.castShadow = true;
      mesh.frustumCulled = false;  // a skinned mesh's bounds are of its bind pose; this one is small anyway
    });
    if (this.body) { this.turntable.remove(this.body); disposeTree(this.body, this.material); }
    this.body = root;
    this.turntable.add(root);
    this.bodyBox = new THREE.Box3().setFromObject(root, true);
    this.buildRuler(this.bodyBox.max.y);
    this.describe(description);
    this.frame();
    this.renderNow();
  }

  /** Turns the body back to its three-quarter view. */
  resetView(): void {
    this.yaw = START_YAW;
    this.requestRender();
  }

  renderNow(): void {
    this.turntable.rotation.y = this.yaw;
    this.renderer.render(this.scene, this.camera);
  }

  dispose(): void {
    this.resizeObserver.disconnect();
    if (this.body) disposeTree(this.body, this.material);
    this.material.dispose();
    this.renderer.dispose();
  }

  private describe(text: string): void {
    this.canvas.setAttribute('aria-label', `3D preview of the body. ${text} Drag, or use the left and right arrow keys, to turn it.`);
  }

  private requestRender(): void {
    if (this.frameRequested) return;
    this.frameRequested = true;
    requestAnimationFrame(() => { this.frameRequested = false; this.renderNow(); });
  }

  /** Camera in front, level with the middle of the view, far enough back for the reference box and the body at any turn. */
  private frame(): void {
    const b = this.bodyBox;
    const bodyR = Math.max(...[b.min.x, b.max.x].flatMap((x) => [b.min.z, b.max.z].map((z) => Math.hypot(x, z))));
    const left = Math.min(this.rulerX() - 0.08, -bodyR, REFERENCE_BOX.min.x);
    const right = Math.max(bodyR, REFERENCE_BOX.max.x);
    const top = Math.max(REFERENCE_BOX.max.y, b.max.y + 0.05);
    const cx = (left + right) / 2, cy = top / 2;
    const tanV = Math.tan(THREE.MathUtils.degToRad(CAMERA_FOV_DEG) / 2);
    const tanH = tanV * this.camera.aspect;
    const dist = Math.max(cy / tanV, (right - left) / 2 / tanH) * 1.04 + bodyR * 0.3;
    const elevation = THREE.MathUtils.degToRad(5);
    this.camera.position.set(cx, cy + Math.sin(elevation) * dist, Math.cos(elevation) * dist);
    this.camera.lookAt(cx, cy, 0);
    this.camera.near = dist / 20;
    this.camera.far = dist * 4;
    this.camera.updateProjectionMatrix();
  }

  private rulerX(): number {
    return Math.min(-0.5, this.bodyBox.min.x - 0.12);
  }

  /** A vertical ruler to just above the head: ticks every 10 cm, longer ones every 50 cm. */
  private buildRuler(top: number): void {
    for (const c of [...this.ruler.children]) {
      this.ruler.remove(c);
      (c as THREE.LineSegments).geometry.dispose();
      ((c as THREE.LineSegments).material as THREE.Material).dispose();
    }
    const x = this.rulerX();
    const end = Math.ceil(top * 10) / 10;
    const pts: number[] = [x, 0, 0, x, end, 0];
    for (let i = 0; i <= Math.round(end * 10); i++) {
      const y = i / 10;
      const len = i % 5 === 0 ? 0.06 : 0.03;
      pts.push(x, y, 0, x + len, y, 0);
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(pts, 3));
    this.ruler.add(new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: RULER_COLOUR })));
    // The top of the head, level across to the ruler.
    const head = new THREE.BufferGeometry();
    head.setAttribute('position', new THREE.Float32BufferAttribute([x, top, 0, 0, top, 0], 3));
    this.ruler.add(new THREE.LineSegments(head, new THREE.LineDashedMaterial({ color: RULER_COLOUR, dashSize: 0.02, gapSize: 0.015 })));
    (this.ruler.children[1] as THREE.LineSegments).computeLineDistances();
  }

  private bindControls(): void {
    let dragX: number | null = null;
    this.canvas.addEventListener('pointerdown', (e) => {
      dragX = e.clientX;
      this.canvas.setPointerCapture(e.pointerId);
    });
    this.canvas.addEventListener('pointermove', (e) => {
      if (dragX === null) return;
      this.yaw += (e.clientX - dragX) * 0.012;
      dragX = e.clientX;
      this.requestRender();
    });
    const end = (): void => { dragX = null; };
    this.canvas.addEventListener('pointerup', end);
    this.canvas.addEventListener('pointercancel', end);
    this.canvas.addEventListener('keydown', (e) => {
      if (e.key === 'ArrowLeft') this.yaw -= KEY_STEP;
      else if (e.key === 'ArrowRight') this.yaw += KEY_STEP;
      else if (e.key === 'Home') this.yaw = START_YAW;
      else return;
      e.preventDefault();
      this.requestRender();
    });
  }

  private resize(): void {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.frame();
    this.renderNow();
  }
}
