// The embed's small 3D view: the chair (one neutral colour: a product page, not the app's part legend) and,
// after a fit, the seated body in clay, on a floor disc; drag to turn, scroll to zoom. Renders on demand.
// The drawing buffer is kept so that tests can read the pixels.
import * as THREE from 'three';
import { disposeTree } from '../disposeTree';
import type { ChairMeshData } from '../protocol';
import { Stage, frameView, viewDirection } from '../Stage';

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
  private readonly stage: Stage;
  private readonly chairMaterial = new THREE.MeshStandardMaterial({ color: CHAIR_COLOUR, roughness: 0.65, metalness: 0.05, flatShading: true, side: THREE.DoubleSide });
  private readonly bodyMaterial = new THREE.MeshStandardMaterial({ color: BODY_COLOUR, roughness: 0.75, metalness: 0 });
  private readonly edgeMaterial = new THREE.LineBasicMaterial({ color: 0x27303d, transparent: true, opacity: 0.3 });
  private readonly floor: THREE.Mesh;
  private chair: THREE.Group | null = null;
  private body: THREE.Object3D | null = null;
  private chairBox = new THREE.Box3(new THREE.Vector3(-0.3, 0, -0.3), new THREE.Vector3(0.3, 0.9, 0.3));
  private forward = new THREE.Vector3(0, 0, 1);

  constructor(container: HTMLElement) {
    this.stage = new Stage(container, {
      clearColour: EMBED_CLEAR_COLOUR, fov_deg: FOV_DEG, near: 0.01, far: 50, label: '',
      lights: {
        hemisphere: 1.7,
        key: { intensity: 2.0, position: [1.5, 3, 2.5] },
        fill: { intensity: 0.6, position: [-2, 1.2, -1.5] },
        followCamera: true,  // lit from the viewer's side whichever way the view is turned
      },
      orbit: { pan: false, maxPolarAngle: Math.PI * 0.49 },
    });
    this.canvas = this.stage.canvas;
    this.describe('No chair yet.');
    this.floor = new THREE.Mesh(new THREE.CircleGeometry(1, 64), new THREE.MeshBasicMaterial({ color: FLOOR_COLOUR }));
    this.floor.rotation.x = -Math.PI / 2;
    this.stage.scene.add(this.floor);
    this.stage.onResize = () => {
      if (this.chair && !this.stage.userMoved) this.resetView();
      else this.stage.renderNow();
    };
    this.stage.resize();
  }

  /** Shows a chair (world space, metres, Y up) facing `forward`, and removes any body. */
  showChair(mesh: ChairMeshData, forward: readonly number[], name: string): void {
    this.stage.dropParses();  // a fit still being read must not come back over this chair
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
    this.stage.scene.add(group);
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
    const root = await this.stage.parseGlb(glb);
    if (!root) return;  // something newer is shown
    this.placeChair(chair, forward, description);
    root.traverse((o) => {
      const mesh = o as THREE.Mesh;
      if (!mesh.isMesh) return;
      for (const m of Array.isArray(mesh.material) ? mesh.material : [mesh.material]) m.dispose();
      mesh.material = this.bodyMaterial;
      mesh.frustumCulled = false;  // a skinned mesh's bounds are those of its bind pose
    });
    this.stage.scene.add(root);
    this.body = root;
    root.updateMatrixWorld(true);
    this.resetView();
  }

  /** The chair's (and body's) three-quarter view from the sitter's front left. */
  resetView(): void {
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
    const dir = viewDirection(this.forward, AZIMUTH_DEG, ELEVATION_DEG);
    const tan = this.stage.tanHalfFov;
    const { target, distance } = frameView(null, box, dir, tan.v, tan.h, 1.08);
    this.stage.lookFrom(target, dir, distance, { far: distance * 10 + 10, minDistance: distance * 0.3, maxDistance: distance * 4 });
  }

  renderNow(): void {
    this.stage.renderNow();
  }

  dispose(): void {
    this.clearBody();
    this.clearChair();
    for (const m of [this.chairMaterial, this.bodyMaterial, this.edgeMaterial]) m.dispose();
    this.floor.geometry.dispose();
    (this.floor.material as THREE.Material).dispose();
    this.stage.dispose();
  }

  private describe(text: string): void {
    this.stage.describe(`3D view: ${text}`);
  }

  private clearChair(): void {
    if (!this.chair) return;
    this.stage.scene.remove(this.chair);
    this.chair.traverse((o) => { if (o instanceof THREE.Mesh || o instanceof THREE.LineSegments) o.geometry.dispose(); });
    this.chair = null;
  }

  private clearBody(): void {
    if (!this.body) return;
    this.stage.scene.remove(this.body);
    disposeTree(this.body, this.bodyMaterial);
    this.body = null;
  }
}
