// The element's 3D view: the product's chair as the shop made it (ProductModel: its materials, textures
// and colourway), optionally the part colours chairfit reads in it laid over (the analysed mesh), and after
// a fit the seated body in clay, with the pressure map over the chair and the body on request. Drawn
// through the page's one shared WebGL renderer into a 2D canvas (Stage surface 'shared'), on demand; drag
// to turn, scroll to zoom.
import * as THREE from 'three';
import { buildPartGeometry } from '../ChairViewer';
import { disposeTree } from '../disposeTree';
import type { ChairMeshData } from '../protocol';
import { pressureColourAttribute } from '../pressureColours';
import { Stage, frameView, viewDirection } from '../Stage';
import { GROUP_COLOURS } from '../constants';
import type { ProductModel } from './productModel';

/** The view's background (sRGB) unless the page sets --chairfit-view-background; tests count pixels that differ from it. */
export const EMBED_CLEAR_COLOUR = '#f1f3f6';
const BODY_COLOUR = '#c8a58c';
const FLOOR_COLOUR = '#e2e6ec';
const FOV_DEG = 32;
const AZIMUTH_DEG = 38;
const ELEVATION_DEG = 18;
/** A forward direction this far (degrees) from the one framed makes a view the user did not move framed again. */
const REFRAME_DEG = 10;

/** What a fit adds to the view. */
export interface ViewFit {
  /** the core's posed, skinned body in the chair's (scaled) coordinates */
  glb: Uint8Array;
  /** the chair as the fit left it (deformed by the seat's give), for the pressure map */
  chairMesh: ChairMeshData;
  /** kPa per chairMesh vertex and per body vertex; null without a deformation */
  pressure: { chair: Float32Array; body: Float32Array } | null;
  /** the colour map's top (kPa) */
  pressureTop: number;
}

export class ProductView {
  readonly canvas: HTMLCanvasElement;
  private readonly stage: Stage;
  private readonly scaled = new THREE.Group();
  private readonly floor: THREE.Mesh;
  private readonly bodyMaterial = new THREE.MeshStandardMaterial({ color: BODY_COLOUR, roughness: 0.75, metalness: 0 });
  private readonly pressureMaterial = new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.85, metalness: 0, side: THREE.DoubleSide });
  private readonly partMaterials = (['seat', 'back', 'arm', 'other', 'unknown'] as const).map((g) => new THREE.MeshStandardMaterial({
    color: GROUP_COLOURS[g], roughness: 0.7, metalness: 0, flatShading: true, side: THREE.DoubleSide, transparent: true, opacity: 0.82,
    polygonOffset: true, polygonOffsetFactor: -1, polygonOffsetUnits: -1 }));
  private product: ProductModel | null = null;
  private parts: THREE.Mesh | null = null;
  private body: THREE.Object3D | null = null;
  private pressureChair: THREE.Mesh | null = null;
  private bodyPressure: Float32Array | null = null;
  private pressureTop = 0;
  private pressureOn = false;
  private forward = new THREE.Vector3(0, 0, 1);
  /** called after each picture is drawn (the element hides its poster) */
  onDrawn: () => void = () => {};

  constructor(container: HTMLElement) {
    this.stage = new Stage(container, {
      clearColour: EMBED_CLEAR_COLOUR, fov_deg: FOV_DEG, near: 0.01, far: 50, label: '', surface: 'shared', environment: 0.35,
      lights: {
        hemisphere: 1.5,
        key: { intensity: 1.8, position: [1.5, 3, 2.5] },
        fill: { intensity: 0.6, position: [-2, 1.2, -1.5] },
        followCamera: true,  // lit from the viewer's side whichever way the view is turned
      },
      orbit: { pan: false, maxPolarAngle: Math.PI * 0.49 },
    });
    this.canvas = this.stage.canvas;
    this.floor = new THREE.Mesh(new THREE.CircleGeometry(1, 64), new THREE.MeshBasicMaterial({ color: FLOOR_COLOUR }));
    this.floor.rotation.x = -Math.PI / 2;
    this.stage.scene.add(this.floor, this.scaled);
    this.stage.onResize = () => {
      if (this.product && !this.stage.userMoved) this.resetView();
      else this.draw();
    };
    this.stage.resize();
  }

  /** The canvas's accessible text. */
  describe(text: string): void {
    this.stage.describe(text);
  }

  /** The view's background colour (a CSS colour). */
  setBackground(colour: string): void {
    this.stage.setClearColour(colour);
  }

  /**
   * Shows a product's chair (the view takes it over: dispose() frees it), the file's positions times
   * `factor` (a model drawn at another scale), facing `forward` (the sitter's direction; glTF's +Z until the
   * analysis says). Removes any body, pressure map and part overlay.
   */
  showProduct(product: ProductModel, factor: number, forward: readonly number[] = [0, 0, 1]): void {
    this.clearFit();
    this.setParts(null);
    if (this.product) { this.scaled.remove(this.product.root); this.product.dispose(); }
    this.product = product;
    this.scaled.add(product.root);
    this.setScale(factor);
    this.setForwardVector(forward);
    this.resetView();
  }

  /** True while a product is shown. */
  get hasProduct(): boolean {
    return this.product !== null;
  }

  /** The positions' scale (the analysis's factor); frames again. */
  setScale(factor: number): void {
    const f = Number.isFinite(factor) && factor > 0 ? factor : 1;
    if (this.scaled.scale.x === f) return;
    this.scaled.scale.setScalar(f);
    this.scaled.updateMatrixWorld(true);
    if (this.product) this.resetView();
  }

  /** The sitter's direction from the analysis: framed again when it differs and the user has not turned the view. */
  setForward(forward: readonly number[]): void {
    const before = this.forward.clone();
    this.setForwardVector(forward);
    if (before.angleTo(this.forward) > THREE.MathUtils.degToRad(REFRAME_DEG) && !this.stage.userMoved) this.resetView();
  }

  /** Draws the product's variant `index` (-1: its own materials). */
  async showVariant(index: number): Promise<void> {
    if (!this.product || this.product.variantShown === index) return;
    await this.product.applyVariant(index);
    this.draw();
  }

  /** The part colours chairfit reads in the chair (the analysed mesh, already scaled), over the product; null removes them. */
  setParts(mesh: ChairMeshData | null): void {
    if (this.parts) {
      this.stage.scene.remove(this.parts);
      this.parts.geometry.dispose();
      this.parts = null;
    }
    if (mesh) {
      this.parts = new THREE.Mesh(buildPartGeometry(mesh).geometry, this.partMaterials);
      this.parts.visible = !this.pressureOn;
      this.stage.scene.add(this.parts);
    }
    this.draw();
  }

  /**
   * Seats the body on the product: the fit's GLB in the chair's coordinates. Resolves once drawn (false when
   * something newer was shown meanwhile); rejects when the GLB does not load.
   */
  async showFit(fit: ViewFit, description: string): Promise<boolean> {
    const root = await this.stage.parseGlb(fit.glb);
    if (!root) return false;
    this.clearFit();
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
    if (fit.pressure && fit.pressure.chair.length * 3 === fit.chairMesh.positions.length) {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(fit.chairMesh.positions, 3));
      g.setIndex(new THREE.BufferAttribute(fit.chairMesh.indices, 1));
      g.setAttribute('color', pressureColourAttribute(fit.pressure.chair, fit.pressureTop));
      g.computeVertexNormals();
      this.pressureChair = new THREE.Mesh(g, this.pressureMaterial);
      this.stage.scene.add(this.pressureChair);
      this.bodyPressure = fit.pressure.body;
      this.pressureTop = fit.pressureTop;
    }
    this.describe(description);
    this.applyPressure();
    this.resetView();
    return true;
  }

  /** True when the fit shown has a pressure map. */
  get hasPressure(): boolean {
    return this.pressureChair !== null;
  }

  /** Shows the pressure map (the deformed chair and the body coloured by kPa) in place of the product, or the product again. */
  showPressure(on: boolean): void {
    this.pressureOn = on;
    this.applyPressure();
    this.draw();
  }

  /** Removes the seated body and its pressure map (and drops a body still being read). */
  clearFit(): void {
    this.stage.dropParses();
    if (this.body) {
      this.stage.scene.remove(this.body);
      disposeTree(this.body, this.bodyMaterial);
      this.body = null;
    }
    if (this.pressureChair) {
      this.stage.scene.remove(this.pressureChair);
      this.pressureChair.geometry.dispose();
      this.pressureChair = null;
    }
    this.bodyPressure = null;
    this.applyPressure();
  }

  /** The three-quarter view from the sitter's front left, framing the chair and the body. */
  resetView(): void {
    const box = new THREE.Box3();
    if (this.product) box.expandByObject(this.product.root, true);
    if (box.isEmpty()) box.set(new THREE.Vector3(-0.3, 0, -0.3), new THREE.Vector3(0.3, 0.9, 0.3));
    const chairBox = box.clone();
    if (this.body) box.union(new THREE.Box3().setFromObject(this.body, true));
    const centre = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3());
    // The floor disc: just wider than the chair and body, and inside the framed view.
    const radius = Math.max(0.4, Math.hypot(size.x, size.z) * 0.55);
    this.floor.scale.setScalar(radius);
    this.floor.position.set(centre.x, chairBox.min.y - 0.001, centre.z);
    for (const a of [0, 0.5, 1, 1.5]) {
      box.expandByPoint(new THREE.Vector3(centre.x + Math.cos(a * Math.PI) * radius * 0.9, chairBox.min.y, centre.z + Math.sin(a * Math.PI) * radius * 0.9));
    }
    const dir = viewDirection(this.forward, AZIMUTH_DEG, ELEVATION_DEG);
    const tan = this.stage.tanHalfFov;
    const { target, distance } = frameView(null, box, dir, tan.v, tan.h, 1.08);
    this.stage.lookFrom(target, dir, distance, { far: distance * 10 + 10, minDistance: distance * 0.3, maxDistance: distance * 4 });
    this.onDrawn();
  }

  /** Draws now. */
  draw(): void {
    this.stage.renderNow();
    this.onDrawn();
  }

  /** Frees everything the view holds (the product too) and takes its canvas out of the page. */
  dispose(): void {
    this.clearFit();
    this.setParts(null);
    if (this.product) { this.scaled.remove(this.product.root); this.product.dispose(); this.product = null; }
    for (const m of [this.bodyMaterial, this.pressureMaterial, ...this.partMaterials]) m.dispose();
    this.floor.geometry.dispose();
    (this.floor.material as THREE.Material).dispose();
    this.stage.dispose();
  }

  private setForwardVector(forward: readonly number[]): void {
    const f = new THREE.Vector3(forward[0] ?? 0, 0, forward[2] ?? 1);
    this.forward = f.lengthSq() > 1e-8 ? f.normalize() : new THREE.Vector3(0, 0, 1);
  }

  /** The pressure map replaces the product and the part colours while it is on; the body takes its colours. */
  private applyPressure(): void {
    const on = this.pressureOn && this.pressureChair !== null;
    if (this.pressureChair) this.pressureChair.visible = on;
    if (this.product) this.product.root.visible = !on;
    if (this.parts) this.parts.visible = !on;
    this.body?.traverse((o) => {
      const mesh = o as THREE.Mesh;
      if (!mesh.isMesh) return;
      const count = mesh.geometry.attributes.position?.count ?? 0;
      if (on && this.bodyPressure && this.bodyPressure.length === count) {
        if (!mesh.geometry.attributes.color) mesh.geometry.setAttribute('color', pressureColourAttribute(this.bodyPressure, this.pressureTop));
        mesh.material = this.pressureMaterial;
      } else {
        mesh.material = this.bodyMaterial;
      }
    });
  }
}
