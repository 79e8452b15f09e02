// The live preview of the body: a small three.js view of the skinned GLB the core made (or imported), on
// a floor, beside a height ruler with a tick every 10 cm. The camera stays put for bodies up to 2 m so a
// taller or heavier body looks taller or wider; drag or the arrow keys turn the body. Renders on demand.
import * as THREE from 'three';
import { disposeTree } from './disposeTree';
import { BODY_COLOUR, CLEAR_COLOUR } from './constants';
import { Stage } from './Stage';

const RULER_COLOUR = '#6b7584';
const CAMERA_FOV_DEG = 28;
/** The view always holds this box (metres; the body stands at the origin facing +Z), and the body's own. */
const REFERENCE_BOX = new THREE.Box3(new THREE.Vector3(-0.5, 0, -0.3), new THREE.Vector3(0.5, 2.0, 0.35));
const START_YAW = THREE.MathUtils.degToRad(-28);
const KEY_STEP = THREE.MathUtils.degToRad(15);

export class BodyPreview {
  readonly canvas: HTMLCanvasElement;
  private readonly stage: Stage;
  private readonly turntable = new THREE.Group();
  private readonly ruler = new THREE.Group();
  private readonly material = new THREE.MeshStandardMaterial({ color: BODY_COLOUR, roughness: 0.75, metalness: 0 });
  private body: THREE.Object3D | null = null;
  private bodyBox = new THREE.Box3(new THREE.Vector3(-0.25, 0, -0.15), new THREE.Vector3(0.25, 1.7, 0.15));
  private yaw = START_YAW;

  constructor(container: HTMLElement) {
    this.stage = new Stage(container, {
      clearColour: CLEAR_COLOUR, fov_deg: CAMERA_FOV_DEG, near: 0.05, far: 30, canvasClass: 'body-preview-canvas', label: '',
      lights: {
        hemisphere: 1.7,
        key: { intensity: 2.0, position: [1.2, 3.2, 2.4], shadow: { mapSize: 512, bias: -0.0005, radius: 3 } },
        fill: { intensity: 0.7, position: [-2, 1.2, -1] },
      },
      orbit: null,  // drag and the arrow keys turn the body, not the camera (bindControls)
    });
    this.canvas = this.stage.canvas;
    this.describe('No body yet.');
    const cam = this.stage.keyLight.shadow.camera;
    cam.left = -1.2; cam.right = 1.2; cam.top = 2.4; cam.bottom = -0.4; cam.near = 0.5; cam.far = 7;
    this.turn(START_YAW);

    const floor = new THREE.Mesh(new THREE.CircleGeometry(0.55, 48), new THREE.MeshBasicMaterial({ color: '#dde2ea' }));
    floor.rotation.x = -Math.PI / 2;
    const shadow = new THREE.Mesh(new THREE.CircleGeometry(0.55, 48), new THREE.ShadowMaterial({ opacity: 0.22 }));
    shadow.rotation.x = -Math.PI / 2;
    shadow.position.y = 0.001;
    shadow.receiveShadow = true;
    this.stage.scene.add(floor, shadow, this.turntable, this.ruler);

    this.bindControls();
    this.stage.onResize = () => { this.frame(); this.renderNow(); };
    this.stage.resize();
  }

  /**
   * Shows a body GLB (the skinned mesh over the 18 joints, feet on y = 0, facing +Z). `description` is the
   * canvas's accessible text, e.g. "Me: 163 cm, 68 kg". Resolves once drawn; rejects if the GLB does not load.
   */
  async show(glb: Uint8Array, description: string): Promise<void> {
    const root = await this.stage.parseGlb(glb);
    if (!root) return;  // a newer body was asked for meanwhile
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
    this.turn(START_YAW);
    this.stage.requestRender();
  }

  renderNow(): void {
    this.stage.renderNow();
  }

  dispose(): void {
    if (this.body) disposeTree(this.body, this.material);
    this.material.dispose();
    this.stage.dispose();
  }

  private describe(text: string): void {
    this.stage.describe(`3D preview of the body. ${text} Drag, or use the left and right arrow keys, to turn it.`);
  }

  /** Turns the body to `yaw` (radians about the vertical). */
  private turn(yaw: number): void {
    this.yaw = yaw;
    this.turntable.rotation.y = yaw;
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
    const tanH = tanV * this.stage.camera.aspect;
    const dist = Math.max(cy / tanV, (right - left) / 2 / tanH) * 1.04 + bodyR * 0.3;
    const elevation = THREE.MathUtils.degToRad(5);
    const camera = this.stage.camera;
    camera.position.set(cx, cy + Math.sin(elevation) * dist, Math.cos(elevation) * dist);
    camera.lookAt(cx, cy, 0);
    camera.near = dist / 20;
    camera.far = dist * 4;
    camera.updateProjectionMatrix();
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
      this.turn(this.yaw + (e.clientX - dragX) * 0.012);
      dragX = e.clientX;
      this.stage.requestRender();
    });
    const end = (): void => { dragX = null; };
    this.canvas.addEventListener('pointerup', end);
    this.canvas.addEventListener('pointercancel', end);
    this.canvas.addEventListener('keydown', (e) => {
      if (e.key === 'ArrowLeft') this.turn(this.yaw - KEY_STEP);
      else if (e.key === 'ArrowRight') this.turn(this.yaw + KEY_STEP);
      else if (e.key === 'Home') this.turn(START_YAW);
      else return;
      e.preventDefault();
      this.stage.requestRender();
    });
  }
}
