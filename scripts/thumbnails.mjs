// Catalogue thumbnails: a chair mesh drawn as a small PNG in plain JavaScript (no GPU, no dependencies), so
// setup writes the same bytes on every machine and the page shows pictures without any WebGL work.
// Orthographic view from the chair's front left, as the app's 3D view opens (constants.ts VIEW_AZIMUTH_DEG,
// VIEW_ELEVATION_DEG); a z-buffer rasteriser, flat Lambert shading, 3x3 supersampling for smooth edges,
// transparent background; parts coloured as in the app's legend (constants.ts GROUP_COLOURS).
import { deflateSync } from 'node:zlib';

/** Part code (mesh.parts, PART_NAMES order) -> sRGB colour; the app's GROUP_COLOURS by PART_GROUP. */
const PART_COLOURS = [
  '#cbc5b8', // unknown
  '#e69f00', // seat
  '#0072b2', // back
  '#009e73', // arm
  '#0072b2', // headrest (drawn as back)
  '#5d6675', // footrest (drawn as other)
  '#5d6675', // other: legs, base, frame
];

const hexToLinear = (hex) => [1, 3, 5].map((i) => {
  const c = parseInt(hex.slice(i, i + 2), 16) / 255;
  return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
});
const linearToSrgb8 = (c) => {
  const x = Math.min(1, Math.max(0, c));
  return Math.round(255 * (x <= 0.0031308 ? 12.92 * x : 1.055 * x ** (1 / 2.4) - 0.055));
};
const norm = (v) => { const l = Math.hypot(v[0], v[1], v[2]) || 1; return [v[0] / l, v[1] / l, v[2] / l]; };
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

/**
 * Draws a mesh ({positions: Float32Array, indices: Uint32Array, parts: Uint8Array}, metres, Y up) seen
 * from the front left of `forward` (the sitter's facing direction). Returns RGBA pixels, size x size.
 */
export function renderChair(mesh, forward = [0, 0, 1], { size = 128, supersample = 3, margin = 0.06,
  azimuthDeg = 40, elevationDeg = 22 } = {}) {
  const { positions, indices, parts } = mesh;
  const up = [0, 1, 0];
  const fwd = norm([forward[0], 0, forward[2]]);
  const left = norm(cross(up, fwd));
  const az = (azimuthDeg * Math.PI) / 180, el = (elevationDeg * Math.PI) / 180;
  const dir = norm([0, 1, 2].map((i) => fwd[i] * Math.cos(az) * Math.cos(el) + left[i] * Math.sin(az) * Math.cos(el) + up[i] * Math.sin(el)));
  const right = norm(cross(up, dir));
  const camUp = cross(dir, right);
  // Light from above, in front and to the left of the view (as the viewer's key light), plus sky and ground.
  const light = norm([0, 1, 2].map((i) => 0.55 * dir[i] + 0.35 * left[i] + 0.9 * up[i] - 0.25 * right[i]));

  const n = positions.length / 3;
  const sx = new Float64Array(n), sy = new Float64Array(n), sz = new Float64Array(n);
  let xmin = Infinity, xmax = -Infinity, ymin = Infinity, ymax = -Infinity;
  for (let i = 0; i < n; i++) {
    const p = [positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]];
    sx[i] = dot(p, right); sy[i] = dot(p, camUp); sz[i] = dot(p, dir);
    xmin = Math.min(xmin, sx[i]); xmax = Math.max(xmax, sx[i]); ymin = Math.min(ymin, sy[i]); ymax = Math.max(ymax, sy[i]);
  }
  const S = size * supersample;
  const scale = (S * (1 - 2 * margin)) / Math.max(xmax - xmin, ymax - ymin, 1e-6);
  const cx = (xmin + xmax) / 2, cy = (ymin + ymax) / 2;
  for (let i = 0; i < n; i++) {
    sx[i] = S / 2 + (sx[i] - cx) * scale;
    sy[i] = S / 2 - (sy[i] - cy) * scale;  // screen y down
  }

  const depth = new Float64Array(S * S).fill(-Infinity);
  const colour = new Float32Array(S * S * 3);
  const base = PART_COLOURS.map(hexToLinear);
  const triCount = indices.length / 3;
  for (let t = 0; t < triCount; t++) {
    const a = indices[3 * t], b = indices[3 * t + 1], c = indices[3 * t + 2];
    const pa = [positions[3 * a], positions[3 * a + 1], positions[3 * a + 2]];
    const pb = [positions[3 * b], positions[3 * b + 1], positions[3 * b + 2]];
    const pc = [positions[3 * c], positions[3 * c + 1], positions[3 * c + 2]];
    let nrm = norm(cross([pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]], [pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2]]));
    if (dot(nrm, dir) < 0) nrm = [-nrm[0], -nrm[1], -nrm[2]];  // double-sided, like the viewer
    const diffuse = Math.max(0, dot(nrm, light));
    const sky = 0.5 + 0.5 * nrm[1];
    const shade = 0.28 + 0.22 * sky + 0.62 * diffuse;
    const code = t < parts.length ? parts[t] : 0;
    const rgb = (base[code] ?? base[0]).map((v) => v * shade);

    const x0 = sx[a], y0 = sy[a], x1 = sx[b], y1 = sy[b], x2 = sx[c], y2 = sy[c];
    const area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
    if (Math.abs(area) < 1e-12) continue;
    const minX = Math.max(0, Math.floor(Math.min(x0, x1, x2))), maxX = Math.min(S - 1, Math.ceil(Math.max(x0, x1, x2)));
    const minY = Math.max(0, Math.floor(Math.min(y0, y1, y2))), maxY = Math.min(S - 1, Math.ceil(Math.max(y0, y1, y2)));
    for (let y = minY; y <= maxY; y++) {
      const py = y + 0.5;
      for (let x = minX; x <= maxX; x++) {
        const px = x + 0.5;
        const w0 = ((x1 - px) * (y2 - py) - (x2 - px) * (y1 - py)) / area;
        const w1 = ((x2 - px) * (y0 - py) - (x0 - px) * (y2 - py)) / area;
        const w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const z = w0 * sz[a] + w1 * sz[b] + w2 * sz[c];
        const k = y * S + x;
        if (z <= depth[k]) continue;
        depth[k] = z;
        colour[3 * k] = rgb[0]; colour[3 * k + 1] = rgb[1]; colour[3 * k + 2] = rgb[2];
      }
    }
  }

  // Box-filter down to size x size: alpha is the covered share, colour the covered samples' mean.
  const out = new Uint8Array(size * size * 4);
  for (let y = 0; y < size; y++) {
    for (let x = 0; x < size; x++) {
      let r = 0, g = 0, bl = 0, covered = 0;
      for (let j = 0; j < supersample; j++) {
        for (let i = 0; i < supersample; i++) {
          const k = (y * supersample + j) * S + x * supersample + i;
          if (depth[k] === -Infinity) continue;
          covered++;
          r += colour[3 * k]; g += colour[3 * k + 1]; bl += colour[3 * k + 2];
        }
      }
      const o = 4 * (y * size + x);
      if (covered === 0) continue;
      out[o] = linearToSrgb8(r / covered);
      out[o + 1] = linearToSrgb8(g / covered);
      out[o + 2] = linearToSrgb8(bl / covered);
      out[o + 3] = Math.round((255 * covered) / (supersample * supersample));
    }
  }
  return out;
}

const CRC_TABLE = (() => {
  const t = new Uint32Array(256);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    t[n] = c >>> 0;
  }
  return t;
})();

function crc32(bytes) {
  let c = 0xffffffff;
  for (const b of bytes) c = CRC_TABLE[(c ^ b) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

function chunk(type, data) {
  const out = Buffer.alloc(12 + data.length);
  out.writeUInt32BE(data.length, 0);
  out.write(type, 4, 'ascii');
  Buffer.from(data).copy(out, 8);
  out.writeUInt32BE(crc32(out.subarray(4, 8 + data.length)), 8 + data.length);
  return out;
}

/** RGBA pixels (width x height) as a PNG file (8-bit RGBA, no filter, deflate level 9). */
export function encodePng(rgba, width, height) {
  const raw = Buffer.alloc((width * 4 + 1) * height);
  for (let y = 0; y < height; y++) {
    raw[y * (width * 4 + 1)] = 0;
    Buffer.from(rgba.buffer, rgba.byteOffset + y * width * 4, width * 4).copy(raw, y * (width * 4 + 1) + 1);
  }
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(width, 0);
  ihdr.writeUInt32BE(height, 4);
  ihdr[8] = 8; ihdr[9] = 6; ihdr[10] = 0; ihdr[11] = 0; ihdr[12] = 0;
  const signature = Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
  return Buffer.concat([signature, chunk('IHDR', ihdr), chunk('IDAT', deflateSync(raw, { level: 9 })), chunk('IEND', Buffer.alloc(0))]);
}

/** The thumbnail PNG of an analysed chair (core.analyseChair's mesh and report.forward). */
export function chairThumbnail(mesh, forward, size = 128) {
  return encodePng(renderChair(mesh, forward, { size }), size, size);
}
