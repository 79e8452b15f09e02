// The stage every 3D view of the page builds on (the chair viewer, the body preview, the embed's view): a
// WebGL renderer on a canvas in its container, a perspective camera, a hemisphere light with a key and a
// fill light, orbit controls when the view has them, rendering on demand (after a change, a resize or a
// camera move, never every frame), GLB parsing where only the latest parse may be shown, and dispose().
// A stage has its own renderer (the app's large views), or draws through the page's one shared renderer
// into a 2D canvas of its own (`surface: 'shared'`, every <chair-fit> card: PageRenderer.ts), so that a
// page of many views uses one WebGL context. Either way tests can read the pixels right after a render
// (an own renderer preserves its drawing buffer; a 2D canvas keeps its picture).
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { disposeTree } from './disposeTree';
import { Latest } from './LatestOnly';
import { PageRenderer, type SharedView } from './PageRenderer';

type Vec3 = readonly [number, number, number];

export interface StageLights {
  /** sky-to-ground hemisphere light (white sky, warm grey ground) */
  hemisphere: number;
  /** the key light; `shadow` makes it cast one (the renderer's shadow map is then on) */
  key: { intensity: number; position?: Vec3; shadow?: { mapSize: number; bias: number; normalBias?: number; radius: number } };
  /** the cool fill light from the other side */
  fill: { intensity: number; position: Vec3 };
  /** key and fill move with the camera (lit from the viewer's side whichever way the view is turned) */
  followCamera?: boolean;
}

export interface StageOrbit {
  /** right-drag pans (in screen space) when true */
  pan: boolean;
  /** the camera stays above this polar angle from straight up (radians; below PI/2 keeps it above the floor) */
  maxPolarAngle: number;
}

export interface StageOptions {
  /** the background (sRGB); tests count pixels that differ from it */
  clearColour: string;
  fov_deg: number;
  near: number;
  far: number;
  lights: StageLights;
  /** orbit controls on the canvas (drag, arrow keys, wheel); null: the view handles its own input */
  orbit: StageOrbit | null;
  powerPreference?: WebGLPowerPreference;
  canvasClass?: string;
  /** the canvas's accessible text to begin with */
  label: string;
  /** 'own' (default): a WebGL renderer of its own; 'shared': the page's one renderer, drawn into a 2D canvas */
  surface?: 'own' | 'shared';
  /** the scene reflects a neutral room (PBR product materials need it); shared surfaces only */
  environment?: number;
}

const GLTF_LOADER = new GLTFLoader();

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

/**
 * The unit vector from a target towards a camera that looks at it from `azimuth_deg` to the left of
 * `forward` (the way the sitter faces: the view from the sitter's front left) and `elevation_deg` above.
 */
export function viewDirection(forward: THREE.Vector3, azimuth_deg: number, elevation_deg: number): THREE.Vector3 {
  const up = new THREE.Vector3(0, 1, 0);
  const left = new THREE.Vector3().crossVectors(up, forward).normalize();
  const az = THREE.MathUtils.degToRad(azimuth_deg), el = THREE.MathUtils.degToRad(elevation_deg);
  return new THREE.Vector3()
    .addScaledVector(forward, Math.cos(az) * Math.cos(el))
    .addScaledVector(left, Math.sin(az) * Math.cos(el))
    .addScaledVector(up, Math.sin(el))
    .normalize();
}


export class Stage implements SharedView {
  /** the renderer that draws this stage (the page's shared one for a 'shared' surface) */
  readonly renderer: THREE.WebGLRenderer;
  readonly canvas: HTMLCanvasElement;
  /** the background colour (sRGB); setClearColour changes it */
  readonly clearColour: THREE.Color;
  private readonly shared: PageRenderer | null;
  private readonly environmentIntensity: number;
  readonly scene = new THREE.Scene();
  readonly camera: THREE.PerspectiveCamera;
  readonly keyLight: THREE.DirectionalLight;
  readonly controls: OrbitControls | null = null;
  /** called after every resize, once the camera's aspect is set (default: draw again) */
  onResize: () => void = () => this.renderNow();
  private readonly resizeObserver: ResizeObserver;
  private readonly parses = new Latest();
  private frameRequested = false;
  private moved = false;

  constructor(readonly container: HTMLElement, options: StageOptions) {
    this.clearColour = new THREE.Color(options.clearColour);
    this.environmentIntensity = options.environment ?? 0;
    if (options.surface === 'shared') {
      this.shared = PageRenderer.shared();
      this.renderer = this.shared.renderer;
      this.canvas = document.createElement('canvas');
      this.shared.register(this);
    } else {
      this.shared = null;
      this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true,
        ...(options.powerPreference ? { powerPreference: options.powerPreference } : {}) });
      this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
      this.renderer.setClearColor(this.clearColour, 1);
      this.canvas = this.renderer.domElement;
    }
    if (options.canvasClass) this.canvas.className = options.canvasClass;
    this.canvas.tabIndex = 0;
    this.canvas.setAttribute('role', 'img');
    this.describe(options.label);
    container.appendChild(this.canvas);

    this.camera = new THREE.PerspectiveCamera(options.fov_deg, 1, options.near, options.far);
    this.keyLight = this.addLights(options.lights);

    if (options.orbit) {
      const controls = new OrbitControls(this.camera, this.canvas);
      controls.enableDamping = true;
      controls.dampingFactor = 0.12;
      controls.enablePan = options.orbit.pan;
      controls.screenSpacePanning = true;
      controls.maxPolarAngle = options.orbit.maxPolarAngle;
      controls.listenToKeyEvents(this.canvas);
      controls.addEventListener('change', () => this.requestRender());
      controls.addEventListener('start', () => { this.moved = true; });
      this.controls = controls;
      // Without panning the arrow keys have nothing to do in OrbitControls (it turns only with Shift):
      // they turn the view, as the view's accessible text says.
      if (!options.orbit.pan) this.canvas.addEventListener('keydown', (e) => this.turnByKey(e));
    }

    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(container);
  }

  /** True once the user turned or zoomed the view since the last lookFrom() (a resize then keeps their view). */
  get userMoved(): boolean {
    return this.moved;
  }

  /**
   * Puts the camera `distance` from `target` along `dir` (unit, towards the camera), looking at it, with
   * near = distance / 100 (at least 1 cm), the given far plane and zoom limits; marks the view framed and draws.
   */
  lookFrom(target: THREE.Vector3, dir: THREE.Vector3, distance: number, limits: { far: number; minDistance: number; maxDistance: number }): void {
    this.moved = false;
    this.camera.near = Math.max(0.01, distance / 100);
    this.camera.far = limits.far;
    this.camera.updateProjectionMatrix();
    this.camera.position.copy(target).addScaledVector(dir, distance);
    this.camera.lookAt(target);
    if (this.controls) {
      this.controls.target.copy(target);
      this.controls.minDistance = limits.minDistance;
      this.controls.maxDistance = limits.maxDistance;
      this.controls.update();
    }
    this.renderNow();
  }

  /** The tangents of half the vertical and horizontal fields of view (for frameView). */
  get tanHalfFov(): { v: number; h: number } {
    const v = Math.tan(THREE.MathUtils.degToRad(this.camera.fov) / 2);
    return { v, h: v * this.camera.aspect };
  }

  /** Sets the canvas's accessible text. */
  describe(text: string): void {
    this.canvas.setAttribute('aria-label', text);
  }

  /** Renders synchronously (tests can read the canvas straight after). */
  renderNow(): void {
    if (this.shared) {
      if (this.environmentIntensity > 0) {
        this.scene.environment = this.shared.environment();  // made again after a lost context came back; null on software GL
        this.scene.environmentIntensity = this.environmentIntensity;
      }
      this.shared.draw(this.scene, this.camera, this.canvas, this.clearColour);
    } else this.renderer.render(this.scene, this.camera);
  }

  /** Draws again (the page's renderer calls it after a lost WebGL context came back). */
  redraw(): void {
    this.renderNow();
  }

  /** Sets the background colour (any CSS colour three.js reads) and draws again. */
  setClearColour(colour: string): void {
    const before = this.clearColour.getHex();
    this.clearColour.set(colour);
    if (!this.shared) this.renderer.setClearColor(this.clearColour, 1);
    if (this.clearColour.getHex() !== before) this.requestRender();
  }

  /** Renders at the next animation frame (once, however often it is asked for before). */
  requestRender(): void {
    if (this.frameRequested) return;
    this.frameRequested = true;
    requestAnimationFrame(() => {
      this.frameRequested = false;
      this.controls?.update();  // dispatches 'change' (and so another frame) while damping is still moving
      this.renderNow();
    });
  }

  /**
   * Parses a GLB (three.js GLTFLoader) into a scene. Resolves null, the scene disposed, when another
   * parse or dropParses() came meanwhile: a slow parse of an older GLB must not replace something newer.
   */
  async parseGlb(glb: Uint8Array): Promise<THREE.Group | null> {
    const ticket = this.parses.take();
    const buffer = glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength) as ArrayBuffer;
    const gltf = await GLTF_LOADER.parseAsync(buffer, '');
    if (!ticket()) { disposeTree(gltf.scene); return null; }
    return gltf.scene;
  }

  /** Any parse still running is dropped when it finishes (something else is shown now). */
  dropParses(): void {
    this.parses.supersede();
  }

  /** WebGL renderer string, for tests and for the page. */
  describeGpu(): string {
    if (this.shared) return this.shared.describeGpu();
    const gl = this.renderer.getContext();
    const ext = gl.getExtension('WEBGL_debug_renderer_info');
    return String(ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
  }

  /**
   * Frees the renderer (an own one; a shared one stays for the other views, which is why the caller
   * disposes the scene's geometries, materials and textures) and the controls, and takes the canvas out.
   */
  dispose(): void {
    this.resizeObserver.disconnect();
    this.dropParses();
    this.controls?.dispose();
    if (this.shared) {
      this.shared.unregister(this);
      this.canvas.width = 0;  // gives the picture's memory back at once
      this.canvas.height = 0;
    } else {
      this.renderer.dispose();
    }
    this.canvas.remove();
  }

  /** An arrow key turns the view 15° about the target (left/right) or tilts it (up/down), within the polar limit. */
  private turnByKey(e: KeyboardEvent): void {
    const controls = this.controls;
    const step = THREE.MathUtils.degToRad(15);
    const turn: Record<string, [number, number]> = { ArrowLeft: [step, 0], ArrowRight: [-step, 0], ArrowUp: [0, -step], ArrowDown: [0, step] };
    const d = turn[e.key];
    if (!controls || !d || e.shiftKey || e.ctrlKey || e.metaKey || e.altKey) return;
    e.preventDefault();
    const offset = this.camera.position.clone().sub(controls.target);
    const sph = new THREE.Spherical().setFromVector3(offset);
    sph.theta += d[0];
    sph.phi = THREE.MathUtils.clamp(sph.phi + d[1], 0.05, controls.maxPolarAngle);
    this.camera.position.copy(controls.target).add(new THREE.Vector3().setFromSpherical(sph));
    this.camera.lookAt(controls.target);
    this.moved = true;
    controls.update();
    this.requestRender();
  }

  /** Sizes the drawing buffer to the container and the camera to its aspect, then calls onResize. */
  resize(): void {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    if (this.shared) {
      const ratio = Math.min(window.devicePixelRatio || 1, 2);
      const pw = Math.round(w * ratio), ph = Math.round(h * ratio);
      if (this.canvas.width !== pw) this.canvas.width = pw;
      if (this.canvas.height !== ph) this.canvas.height = ph;
    } else {
      this.renderer.setSize(w, h, false);
    }
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.onResize();  // resizing clears the canvas: draw again before the next paint
  }

  private addLights(lights: StageLights): THREE.DirectionalLight {
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0xb9b2a6, lights.hemisphere));
    const key = new THREE.DirectionalLight(0xffffff, lights.key.intensity);
    if (lights.key.position) key.position.set(...lights.key.position);
    const shadow = lights.key.shadow;
    if (shadow) {
      this.renderer.shadowMap.enabled = true;
      this.renderer.shadowMap.type = THREE.PCFShadowMap;  // r187: PCFSoftShadowMap is gone; PCF with shadow.radius blurs
      key.castShadow = true;
      key.shadow.mapSize.set(shadow.mapSize, shadow.mapSize);
      key.shadow.bias = shadow.bias;
      if (shadow.normalBias !== undefined) key.shadow.normalBias = shadow.normalBias;
      key.shadow.radius = shadow.radius;
    }
    const fill = new THREE.DirectionalLight(0xdfe8ff, lights.fill.intensity);
    fill.position.set(...lights.fill.position);
    if (lights.followCamera) {
      this.camera.add(key, fill);
      this.scene.add(this.camera);
    } else {
      this.scene.add(key, key.target, fill);
    }
    return key;
  }
}
