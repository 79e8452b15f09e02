// The page's one WebGL renderer for views that share it (every <chair-fit> card): a single context on a
// canvas that is never in the page, which draws one view at a time into the lower-left corner of its
// drawing buffer and copies the picture into the view's own 2D canvas. Browsers allow about 16 WebGL
// contexts per page and drop the oldest beyond that ("Too many active WebGL contexts"), so a shop page
// with 60 cards must not give each card its own; a 2D canvas per card costs no context, keeps its
// picture while nothing changes, and keeps it even when the WebGL context is lost (the cards are drawn
// again when it is restored). three.js's own "multiple views, one renderer" arrangement, with the views
// as 2D canvases rather than scissor rectangles of a full-page canvas, so that each card stays an ordinary
// element of the page (scrolling, stacking, its shadow DOM).
import * as THREE from 'three';
import { RoomEnvironment } from 'three/examples/jsm/environments/RoomEnvironment.js';

/** Where the page's one renderer is kept: on globalThis, so that two copies of the script share it. */
const PAGE_RENDERER = Symbol.for('chairfit.PageRenderer');

/** What the renderer needs of a view to draw it again after the context came back. */
export interface SharedView {
  /** draws the view now (called after a context restore) */
  redraw(): void;
}

export class PageRenderer {
  readonly renderer: THREE.WebGLRenderer;
  private readonly canvas: HTMLCanvasElement;
  private readonly views = new Set<SharedView>();
  private lost = false;
  /** the room PBR materials reflect (made on first use, again after a context restore: it lives on the GPU) */
  private room: THREE.Texture | null = null;
  /** whether the context is a software renderer (found on first use) */
  private software: boolean | null = null;
  /** how many pictures were drawn (tests and diagnostics) */
  draws = 0;

  private constructor() {
    this.canvas = document.createElement('canvas');
    // preserveDrawingBuffer is not needed: each picture is copied out in the task that drew it.
    this.renderer = new THREE.WebGLRenderer({ canvas: this.canvas, antialias: true, alpha: false, preserveDrawingBuffer: false });
    this.renderer.setPixelRatio(1);  // views pass their sizes in device pixels
    this.renderer.setScissorTest(true);
    this.canvas.addEventListener('webglcontextlost', () => { this.lost = true; });
    this.canvas.addEventListener('webglcontextrestored', () => {
      this.lost = false;
      this.room = null;
      for (const v of this.views) v.redraw();
    });
  }

  /** The page's one shared renderer, made on first use. */
  static shared(): PageRenderer {
    const page = globalThis as { [PAGE_RENDERER]?: PageRenderer };
    page[PAGE_RENDERER] ??= new PageRenderer();
    return page[PAGE_RENDERER];
  }

  /** True once the page's shared renderer exists (tests count contexts with it). */
  static exists(): boolean {
    return (globalThis as { [PAGE_RENDERER]?: PageRenderer })[PAGE_RENDERER] !== undefined;
  }

  /** True while the WebGL context is lost (views keep the pictures they have). */
  get contextLost(): boolean {
    return this.lost;
  }

  /** A view to draw again when a lost context is restored. */
  register(view: SharedView): void {
    this.views.add(view);
  }

  unregister(view: SharedView): void {
    this.views.delete(view);
  }

  /** Number of views registered now. */
  get viewCount(): number {
    return this.views.size;
  }

  /**
   * Draws `scene` through `camera` at the size of `target` (device pixels) with `clearColour` behind it,
   * and copies the picture into `target`'s 2D context. False when nothing could be drawn (context lost,
   * a zero-sized target): the target keeps what it showed.
   */
  draw(scene: THREE.Scene, camera: THREE.Camera, target: HTMLCanvasElement, clearColour: THREE.Color): boolean {
    const w = target.width, h = target.height;
    if (this.lost || w === 0 || h === 0) return false;
    const ctx = target.getContext('2d');
    if (!ctx) return false;
    this.fit(w, h);
    this.renderer.setClearColor(clearColour, 1);
    this.renderer.setViewport(0, 0, w, h);
    this.renderer.setScissor(0, 0, w, h);
    this.renderer.render(scene, camera);
    // The drawing buffer's origin is its lower-left corner: the picture is its bottom w x h.
    ctx.drawImage(this.canvas, 0, this.canvas.height - h, w, h, 0, 0, w, h);
    this.draws++;
    return true;
  }

  /**
   * A neutral room (three.js RoomEnvironment, prefiltered) for scene.environment: metallic PBR materials
   * look as their makers meant only with light from all around. One texture for every view. Null on a
   * software renderer (SwiftShader, llvmpipe: prefiltering the room there takes 25-40 s of a 2-core machine,
   * measured, and blocks every card meanwhile); the views' lights alone light the materials then.
   */
  environment(): THREE.Texture | null {
    if (this.software === null) this.software = /swiftshader|llvmpipe|softpipe|software/i.test(this.describeGpu());
    if (this.software) return null;
    if (!this.room) {
      const pmrem = new THREE.PMREMGenerator(this.renderer);
      const room = new RoomEnvironment();
      this.room = pmrem.fromScene(room, 0.04).texture;
      room.dispose();
      pmrem.dispose();
    }
    return this.room;
  }

  /** The WebGL renderer string (SwiftShader in the tests). */
  describeGpu(): string {
    const gl = this.renderer.getContext();
    const ext = gl.getExtension('WEBGL_debug_renderer_info');
    return String(ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
  }

  /** Grows the drawing buffer to hold a w x h picture (never shrinks: resizing reallocates it). */
  private fit(w: number, h: number): void {
    const size = this.renderer.getSize(new THREE.Vector2());
    if (size.x >= w && size.y >= h) return;
    this.renderer.setSize(Math.max(size.x, w), Math.max(size.y, h), false);
  }
}
