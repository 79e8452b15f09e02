// The pressure map of a fit as a flat picture, as a pressure mat shows it: the seat seen from above (its
// front edge at the bottom) and the backrest seen from the front, each surface coloured by the pressure
// the fit put on it (kPa per vertex of the deformed chair, the 3D overlay's colour ramp), drawn by a small
// z-buffered rasteriser with the pressure interpolated across each triangle. For the printed report and
// anything else that needs the map without WebGL.
import { pressureColour } from './pressureColours';
import * as THREE from 'three';

/** The deformed chair and the pressure on it (a fit's chairMesh and pressure.chair). */
export interface PressureMapInput {
  positions: Float32Array;
  indices: Uint32Array;
  /** one part code per triangle (PART_CODES: 1 seat, 2 back, 4 headrest) */
  parts: Uint8Array;
  /** kPa per vertex */
  kPa: Float32Array;
  /** the colour ramp's top (kPa), as in the legend */
  top: number;
  /** the sitter's facing direction (horizontal) */
  forward: readonly [number, number, number];
}

export interface PressureMapPanel {
  title: string;
  /** the triangles drawn */
  triangles: number;
  /** the highest pressure among its vertices, kPa */
  peak_kPa: number;
}

const SEAT_CODES = new Set([1]);
const BACK_CODES = new Set([2, 4]);
const PANEL = 300;
const TITLE_H = 26;
const LABEL_H = 20;
const GAP = 24;
const FONT = 'system-ui, -apple-system, "Segoe UI", Roboto, "Noto Sans", "Liberation Sans", Arial, sans-serif';

interface Projected { u: Float32Array; v: Float32Array; depth: Float32Array }

/** The seat's frame: forward and the sitter's right, both horizontal. */
function frameOf(forward: readonly [number, number, number]): { f: THREE.Vector3; r: THREE.Vector3 } {
  const f = new THREE.Vector3(forward[0], 0, forward[2]);
  if (f.lengthSq() < 1e-8) f.set(0, 0, 1);
  f.normalize();
  const r = new THREE.Vector3().crossVectors(f, new THREE.Vector3(0, 1, 0)).normalize();  // the sitter's right
  return { f, r };
}

/**
 * Every vertex in a panel's picture axes: u to the right, v down, depth towards the viewer (bigger wins).
 * The seat from above, front at the bottom: u is the sitter's left (the viewer faces the chair), v forward,
 * depth up. The back from the front: u the sitter's left, v down, depth forward.
 */
function project(positions: Float32Array, view: 'seat' | 'back', f: THREE.Vector3, r: THREE.Vector3): Projected {
  const n = positions.length / 3;
  const u = new Float32Array(n), v = new Float32Array(n), depth = new Float32Array(n);
  for (let i = 0; i < n; i++) {
    const x = positions[3 * i], y = positions[3 * i + 1], z = positions[3 * i + 2];
    const along = x * f.x + z * f.z, side = x * r.x + z * r.z;
    u[i] = -side;
    if (view === 'seat') { v[i] = along; depth[i] = y; } else { v[i] = -y; depth[i] = along; }
  }
  return { u, v, depth };
}

/** Draws one panel into `img` (RGBA, `size` x `size`) and returns its peak; false when it has no triangles. */
function rasterise(input: PressureMapInput, codes: Set<number>, p: Projected, img: ImageData): { triangles: number; peak: number } {
  const tris: number[] = [];
  const count = Math.floor(input.indices.length / 3);
  for (let t = 0; t < count; t++) if (codes.has(input.parts[t] ?? 0)) tris.push(t);
  if (tris.length === 0) return { triangles: 0, peak: 0 };
  let umin = Infinity, umax = -Infinity, vmin = Infinity, vmax = -Infinity, peak = 0;
  for (const t of tris) for (let k = 0; k < 3; k++) {
    const i = input.indices[3 * t + k];
    umin = Math.min(umin, p.u[i]); umax = Math.max(umax, p.u[i]);
    vmin = Math.min(vmin, p.v[i]); vmax = Math.max(vmax, p.v[i]);
    peak = Math.max(peak, input.kPa[i] || 0);
  }
  const W = img.width, H = img.height;
  const span = Math.max(umax - umin, vmax - vmin, 1e-3);
  const scale = (Math.min(W, H) - 8) / span;
  const ox = (W - (umax - umin) * scale) / 2 - umin * scale, oy = (H - (vmax - vmin) * scale) / 2 - vmin * scale;
  const zbuf = new Float32Array(W * H).fill(-Infinity);
  const colour = new THREE.Color();
  const data = img.data;
  for (const t of tris) {
    const a = input.indices[3 * t], b = input.indices[3 * t + 1], c = input.indices[3 * t + 2];
    const ax = p.u[a] * scale + ox, ay = p.v[a] * scale + oy;
    const bx = p.u[b] * scale + ox, by = p.v[b] * scale + oy;
    const cx = p.u[c] * scale + ox, cy = p.v[c] * scale + oy;
    const area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    if (Math.abs(area) < 1e-9) continue;
    const x0 = Math.max(0, Math.floor(Math.min(ax, bx, cx))), x1 = Math.min(W - 1, Math.ceil(Math.max(ax, bx, cx)));
    const y0 = Math.max(0, Math.floor(Math.min(ay, by, cy))), y1 = Math.min(H - 1, Math.ceil(Math.max(ay, by, cy)));
    for (let y = y0; y <= y1; y++) {
      for (let x = x0; x <= x1; x++) {
        const px = x + 0.5, py = y + 0.5;
        const w0 = ((bx - px) * (cy - py) - (by - py) * (cx - px)) / area;
        const w1 = ((cx - px) * (ay - py) - (cy - py) * (ax - px)) / area;
        const w2 = 1 - w0 - w1;
        if (w0 < -1e-6 || w1 < -1e-6 || w2 < -1e-6) continue;
        const z = w0 * p.depth[a] + w1 * p.depth[b] + w2 * p.depth[c];
        const o = y * W + x;
        if (z <= zbuf[o]) continue;
        zbuf[o] = z;
        const kPa = w0 * (input.kPa[a] || 0) + w1 * (input.kPa[b] || 0) + w2 * (input.kPa[c] || 0);
        pressureColour(kPa, input.top, colour);
        data[4 * o] = Math.round(colour.r * 255);
        data[4 * o + 1] = Math.round(colour.g * 255);
        data[4 * o + 2] = Math.round(colour.b * 255);
        data[4 * o + 3] = 255;
      }
    }
  }
  return { triangles: tris.length, peak };
}

/**
 * The map: the seat panel, and the backrest panel when the chair has one, side by side with their titles
 * and the sides named. Returns the canvas and what each panel holds; null when the chair has no seat
 * triangles or the pressure does not match the mesh.
 */
export function drawPressureMap(input: PressureMapInput): { canvas: HTMLCanvasElement; panels: PressureMapPanel[] } | null {
  if (input.kPa.length * 3 !== input.positions.length) return null;
  const { f, r } = frameOf(input.forward);
  const views: { title: string; codes: Set<number>; view: 'seat' | 'back'; bottom: string }[] = [
    { title: 'Seat, from above', codes: SEAT_CODES, view: 'seat', bottom: 'front edge' },
    { title: 'Backrest, from the front', codes: BACK_CODES, view: 'back', bottom: 'seat' },
  ];
  const drawn: { title: string; bottom: string; img: ImageData; triangles: number; peak: number }[] = [];
  const scratch = document.createElement('canvas').getContext('2d');
  if (!scratch) return null;
  for (const v of views) {
    const img = scratch.createImageData(PANEL, PANEL);
    const { triangles, peak } = rasterise(input, v.codes, project(input.positions, v.view, f, r), img);
    if (triangles > 0) drawn.push({ title: v.title, bottom: v.bottom, img, triangles, peak });
  }
  if (drawn.length === 0 || drawn[0].title !== views[0].title) return null;
  const canvas = document.createElement('canvas');
  canvas.width = drawn.length * PANEL + (drawn.length - 1) * GAP;
  canvas.height = TITLE_H + PANEL + LABEL_H;
  const ctx = canvas.getContext('2d');
  if (!ctx) return null;
  ctx.fillStyle = '#ffffff';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  drawn.forEach((d, i) => {
    const x = i * (PANEL + GAP);
    ctx.fillStyle = '#1b2230';
    ctx.font = `600 15px ${FONT}`;
    ctx.textAlign = 'left';
    ctx.textBaseline = 'top';
    ctx.fillText(d.title, x, 4);
    ctx.fillStyle = '#f4f6f9';
    ctx.fillRect(x, TITLE_H, PANEL, PANEL);
    const tile = document.createElement('canvas');
    tile.width = PANEL; tile.height = PANEL;
    tile.getContext('2d')?.putImageData(d.img, 0, 0);
    ctx.drawImage(tile, x, TITLE_H);
    ctx.fillStyle = '#4f5968';
    ctx.font = `400 12px ${FONT}`;
    ctx.textBaseline = 'top';
    ctx.textAlign = 'center';
    ctx.fillText(d.bottom, x + PANEL / 2, TITLE_H + PANEL + 4);
    ctx.textAlign = 'left';
    ctx.fillText('your right', x, TITLE_H + PANEL + 4);
    ctx.textAlign = 'right';
    ctx.fillText('your left', x + PANEL, TITLE_H + PANEL + 4);
  });
  return { canvas, panels: drawn.map((d) => ({ title: d.title, triangles: d.triangles, peak_kPa: d.peak })) };
}
