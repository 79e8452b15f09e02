// npm run bench:large-files: peak memory and time of `chairfit chair` on 200 MB hostile GLBs, measured with
// /usr/bin/time -v (outside npm test; needs about 1.5 GB of free disk in the temp folder). One JSON line
// per file: {name: "large-file", file, size_MB, peak_MB, seconds, ratio (peak over the file size, after
// the baseline of a small chair), message}. The goal: peak within about 3x the file size plus the core's
// working set, or an early refusal naming the size.
//   node scripts/large-files.mjs [--cli path/to/chairfit.mjs] [--keep]
import { mkdtempSync, writeFileSync, rmSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { spawnSync } from 'node:child_process';
import { ROOT } from './lib.mjs';
import { loadChairfitNode } from '../wasm/js/node.js';

const arg = (name, dflt) => { const i = process.argv.indexOf(`--${name}`); return i > 0 ? process.argv[i + 1] : dflt; };
const CLI = arg('cli', join(ROOT, 'cli', 'chairfit.mjs'));
const MB = 2 ** 20;
const SIZE = 200 * MB;

function glb(json, bin) {
  const pad = (n) => (4 - (n % 4)) % 4;
  let jb = Buffer.from(JSON.stringify(json));
  jb = Buffer.concat([jb, Buffer.alloc(pad(jb.length), 0x20)]);
  const binLen = bin ? bin.length + pad(bin.length) : 0;
  const total = 12 + 8 + jb.length + (bin ? 8 + binLen : 0);
  const out = Buffer.alloc(total);
  out.writeUInt32LE(0x46546c67, 0); out.writeUInt32LE(2, 4); out.writeUInt32LE(total, 8);
  out.writeUInt32LE(jb.length, 12); out.writeUInt32LE(0x4e4f534a, 16); jb.copy(out, 20);
  if (bin) { const o = 20 + jb.length; out.writeUInt32LE(binLen, o); out.writeUInt32LE(0x004e4942, o + 4); bin.copy(out, o + 8); }
  return out;
}

const asset = { version: '2.0' };
const oneMesh = (count, bin, extra = {}) => glb({ asset, buffers: [{ byteLength: bin.length }], bufferViews: [{ buffer: 0, byteLength: count * 12 }],
  accessors: [{ bufferView: 0, componentType: 5126, count, type: 'VEC3', min: [0, 0, 0], max: [1, 0, 0] }],
  meshes: [{ primitives: [{ attributes: { POSITION: 0 }, ...extra }] }], nodes: [{ mesh: 0 }], scenes: [{ nodes: [0] }] }, bin);

// Each file: a 200 MB GLB the core must refuse or find nothing in.
const FILES = {
  // 17 million points (mode 0): no triangles.
  'points.glb': () => {
    const n = Math.floor(SIZE / 12);
    const bin = Buffer.alloc(n * 12);
    for (let i = 0; i < n; i++) bin.writeFloatLE(i * 1e-6, i * 12);
    return oneMesh(n, bin, { mode: 0 });
  },
  // 3.9 million zero-area triangles (under the 4 million limit), not indexed: read, then nothing left.
  'zero-area.glb': () => oneMesh(3_900_000 * 3, Buffer.alloc(SIZE)),
  // 11 million vertices and 16 million indices: more than 4 million triangles.
  'too-many-triangles.glb': () => {
    const nv = 11_000_000, pos = Buffer.alloc(nv * 12);
    const ni = Math.floor((SIZE - pos.length) / 12) * 3, idx = Buffer.alloc(ni * 4);
    for (let i = 0; i < ni; i++) idx.writeUInt32LE(i % nv, i * 4);
    const bin = Buffer.concat([pos, idx]);
    return glb({ asset, buffers: [{ byteLength: bin.length }],
      bufferViews: [{ buffer: 0, byteLength: pos.length }, { buffer: 0, byteOffset: pos.length, byteLength: idx.length }],
      accessors: [{ bufferView: 0, componentType: 5126, count: nv, type: 'VEC3', min: [0, 0, 0], max: [0, 0, 0] },
        { bufferView: 1, componentType: 5125, count: ni, type: 'SCALAR' }],
      meshes: [{ primitives: [{ attributes: { POSITION: 0 }, indices: 1 }] }], nodes: [{ mesh: 0 }], scenes: [{ nodes: [0] }] }, bin);
  },
  // A 150 MB JSON chunk: two million nodes.
  'two-million-nodes.glb': () => {
    const nodes = Array.from({ length: 2_000_000 }, (_, i) => ({ name: `n${i}`, translation: [0, 0, 0], rotation: [0, 0, 0, 1], scale: [1, 1, 1] }));
    return glb({ asset, nodes, scenes: [{ nodes: [] }] }, null);
  },
  // A 200 MB buffer that nothing uses.
  'unused-buffer.glb': () => glb({ asset, buffers: [{ byteLength: SIZE }], nodes: [{}], scenes: [{ nodes: [0] }] }, Buffer.alloc(SIZE, 1)),
};

function measure(file) {
  const r = spawnSync('/usr/bin/time', ['-v', process.execPath, CLI, 'chair', file], { encoding: 'utf8', maxBuffer: 64 * MB });
  const peak = Number((/Maximum resident set size \(kbytes\): (\d+)/.exec(r.stderr) || [])[1]) / 1024;
  const wall = (/Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (?:(\d+):)?(\d+):([\d.]+)/.exec(r.stderr) || []);
  const seconds = Number(wall[1] || 0) * 3600 + Number(wall[2] || 0) * 60 + Number(wall[3] || 0);
  const message = r.stderr.split('\n').filter((l) => l.startsWith('chairfit:')).join(' | ').slice(0, 200);
  return { peak_MB: Math.round(peak), seconds: +seconds.toFixed(1), exit: r.status === null ? null : Number((/Exit status: (\d+)/.exec(r.stderr) || [])[1]), message };
}

if (!existsSync('/usr/bin/time')) {
  console.error('large-files: /usr/bin/time is missing (Debian package "time")');
  process.exit(1);
}
const dir = mkdtempSync(join(tmpdir(), 'chairfit-large-'));
const core = await loadChairfitNode();
writeFileSync(join(dir, 'small.glb'), core.generateChair(core.defaultChairDesign('dining')).glb);
const base = measure(join(dir, 'small.glb'));
console.log(JSON.stringify({ name: 'large-file', file: 'small.glb (baseline)', cli: CLI, ...base }));
for (const [name, make] of Object.entries(FILES)) {
  const file = join(dir, name);
  const bytes = make();
  writeFileSync(file, bytes);
  const m = measure(file);
  rmSync(file);
  const size = bytes.length / MB;
  console.log(JSON.stringify({ name: 'large-file', file: name, size_MB: Math.round(size), ...m, ratio: +((m.peak_MB - base.peak_MB) / size).toFixed(2) }));
}
if (!process.argv.includes('--keep')) rmSync(dir, { recursive: true, force: true });
