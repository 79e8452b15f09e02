// The catalogue thumbnails (scripts/thumbnails.mjs): a valid PNG, the same bytes every time, the chair
// centred with a transparent background, and its parts in the app's colours.
import { describe, expect, it, beforeAll } from 'vitest';
import { inflateSync } from 'node:zlib';
import { chairThumbnail, encodePng, renderChair } from '../../scripts/thumbnails.mjs';
import { loadChairfitNode } from '../../wasm/js/node.js';

/** Reads back an 8-bit RGBA PNG written by encodePng (filter 0 rows). */
function decodePng(png) {
  expect([...png.subarray(0, 8)]).toEqual([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
  let o = 8, width = 0, height = 0;
  const idat = [];
  while (o < png.length) {
    const len = png.readUInt32BE(o), type = png.toString('ascii', o + 4, o + 8);
    const data = png.subarray(o + 8, o + 8 + len);
    if (type === 'IHDR') { width = data.readUInt32BE(0); height = data.readUInt32BE(4); expect([data[8], data[9]]).toEqual([8, 6]); }
    if (type === 'IDAT') idat.push(data);
    o += 12 + len;
  }
  const raw = inflateSync(Buffer.concat(idat));
  const rgba = new Uint8Array(width * height * 4);
  for (let y = 0; y < height; y++) {
    expect(raw[y * (width * 4 + 1)]).toBe(0);
    rgba.set(raw.subarray(y * (width * 4 + 1) + 1, (y + 1) * (width * 4 + 1)), y * width * 4);
  }
  return { width, height, rgba };
}

let core;
beforeAll(async () => { core = await loadChairfitNode(); });

describe('catalogue thumbnails', () => {
  it('encodes RGBA pixels as a PNG that decodes to the same pixels', () => {
    const px = new Uint8Array(3 * 2 * 4).map((_, i) => (i * 37) % 256);
    const { width, height, rgba } = decodePng(encodePng(px, 3, 2));
    expect([width, height]).toEqual([3, 2]);
    expect([...rgba]).toEqual([...px]);
  });

  it('draws a generated office chair centred on a transparent background, seat orange and back blue, the same bytes twice', () => {
    const glb = core.generateChair(core.defaultChairDesign('office')).glb;
    const { report, mesh } = core.analyseChair(glb, 'office.glb');
    const a = chairThumbnail(mesh, report.forward, 96);
    const b = chairThumbnail(mesh, report.forward, 96);
    expect(Buffer.compare(a, b)).toBe(0);
    const { width, height, rgba } = decodePng(a);
    expect([width, height]).toEqual([96, 96]);
    let opaque = 0, seat = 0, back = 0, minX = 96, maxX = 0, minY = 96, maxY = 0;
    for (let y = 0; y < 96; y++) for (let x = 0; x < 96; x++) {
      const o = 4 * (y * 96 + x);
      const [r, g, bl, al] = rgba.subarray(o, o + 4);
      if (al === 0) continue;
      if (al === 255) opaque++;
      minX = Math.min(minX, x); maxX = Math.max(maxX, x); minY = Math.min(minY, y); maxY = Math.max(maxY, y);
      if (r > g && g > bl && r - bl > 80) seat++;          // orange
      if (bl > r + 60 && bl > g) back++;                   // blue
    }
    expect(opaque / (96 * 96)).toBeGreaterThan(0.1);
    expect(rgba[3]).toBe(0);                                // a corner is transparent
    expect(seat).toBeGreaterThan(50);
    expect(back).toBeGreaterThan(50);
    // Fills the picture but keeps the margin, and is centred.
    expect(Math.max(maxX - minX, maxY - minY)).toBeGreaterThan(96 * 0.8);
    expect(Math.abs((minX + maxX) / 2 - 47.5)).toBeLessThan(3);
    expect(Math.abs((minY + maxY) / 2 - 47.5)).toBeLessThan(3);
    expect(Math.min(minX, minY)).toBeGreaterThanOrEqual(3);
  });

  it('draws a tiny hand-made triangle with anti-aliased edges', () => {
    //   one triangle, facing the camera roughly: partial coverage on its edges gives alpha between 0 and 255
    const mesh = { positions: new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0]), indices: new Uint32Array([0, 1, 2]), parts: new Uint8Array([1]) };
    const rgba = renderChair(mesh, [0, 0, 1], { size: 32 });
    const alphas = new Set();
    for (let i = 3; i < rgba.length; i += 4) alphas.add(rgba[i]);
    expect(alphas.has(0)).toBe(true);
    expect(alphas.has(255)).toBe(true);
    expect([...alphas].some((a) => a > 0 && a < 255)).toBe(true);
  });
});
