// npm run fuzz [-- --cases 10000 --seed 1 [--native]]: seeded mutation fuzzing of the chair analysis and the
// avatar import (outside npm test). Seeds: every generated chair kind (labelled and not, centimetres,
// Z-up), a body from numbers as a skinned GLB, the same body as an OBJ and a PLY scan, and a .gltf whose
// buffer is a data: URI. Each case mutates one seed (bit flips, byte runs, truncation, GLB header fields,
// glTF JSON values, NaN and huge floats in the BIN chunk, OBJ/PLY numbers) and runs it through the wasm core
// in this process. A case passes when the core returns a result or a one-line ChairfitError; it fails on
// any other exception (a wasm trap, an abort), a message of more than one line, or a run over 20 s.
// --native also runs every case through tools/fuzz_driver.cpp built with AddressSanitizer and UBSan
// (build/sanitize, made by npm run test:sanitize): a sanitizer report fails the case.
// Prints one JSON line per 1,000 cases and a summary line; exits 1 when a case failed.
import { mkdtempSync, writeFileSync, rmSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { spawnSync } from 'node:child_process';
import { ROOT } from './lib.mjs';
import { loadChairfitWithBodies, ChairfitError } from '../wasm/js/node.js';
import { mulberry32 } from '../lib/population.js';

const arg = (name, dflt) => { const i = process.argv.indexOf(`--${name}`); return i > 0 ? process.argv[i + 1] : dflt; };
const CASES = Number(arg('cases', 10000));
const SEED = Number(arg('seed', 1));
const NATIVE = process.argv.includes('--native');
const SLOW_MS = 20000;

// mulberry32 (lib/population.js): a small seeded generator, so that a case is reproduced from (seed, case number).
const rng = mulberry32;

// ---- seeds ---------------------------------------------------------------------------------------

function unpackGlb(glb) {
  const dv = new DataView(glb.buffer, glb.byteOffset, glb.byteLength);
  const jl = dv.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(glb.subarray(20, 20 + jl)));
  const bo = 20 + jl;
  const bin = bo + 8 <= glb.length ? glb.slice(bo + 8, bo + 8 + dv.getUint32(bo, true)) : new Uint8Array(0);
  return { json, bin };
}

function packGlb(json, bin) {
  const pad = (n) => (4 - (n % 4)) % 4;
  let j = new TextEncoder().encode(JSON.stringify(json));
  const jl = j.length + pad(j.length);
  const bl = bin.length + pad(bin.length);
  const out = new Uint8Array(12 + 8 + jl + (bl ? 8 + bl : 0));
  const dv = new DataView(out.buffer);
  dv.setUint32(0, 0x46546c67, true); dv.setUint32(4, 2, true); dv.setUint32(8, out.length, true);
  dv.setUint32(12, jl, true); dv.setUint32(16, 0x4e4f534a, true);
  out.fill(0x20, 20, 20 + jl); out.set(j, 20);
  if (bl) { dv.setUint32(20 + jl, bl, true); dv.setUint32(24 + jl, 0x004e4942, true); out.set(bin, 28 + jl); }
  return out;
}

function meshOfGlb(glb) {
  const { json, bin } = unpackGlb(glb);
  const prim = json.meshes[0].primitives[0];
  const view = (a, Type, comps) => {
    const acc = json.accessors[a];
    const bv = json.bufferViews[acc.bufferView];
    return new Type(bin.buffer.slice(bin.byteOffset + (bv.byteOffset || 0) + (acc.byteOffset || 0)), 0, acc.count * comps);
  };
  return { pos: view(prim.attributes.POSITION, Float32Array, 3), idx: view(prim.indices, Uint32Array, 1) };
}

async function makeSeeds(core) {
  const seeds = [];
  for (const kind of ['office', 'dining', 'armchair', 'lounge', 'stool', 'bench', 'sofa2', 'sofa3', 'chaise', 'child']) {
    const design = core.defaultChairDesign(kind);
    seeds.push({ name: `${kind}.glb`, target: 'chair', bytes: core.generateChair(design).glb });
  }
  const office = core.defaultChairDesign('office');
  seeds.push({ name: 'office-unlabelled.glb', target: 'chair', bytes: core.generateChair(office, { labelled: false }).glb });
  seeds.push({ name: 'office-cm-zup.glb', target: 'chair', bytes: core.generateChair(office, { centimetres: true, zUpRoot: true }).glb });
  const dining = core.generateChair(core.defaultChairDesign('dining')).glb;
  const { json, bin } = unpackGlb(dining);
  json.buffers = [{ byteLength: bin.length, uri: `data:application/octet-stream;base64,${Buffer.from(bin).toString('base64')}` }];
  seeds.push({ name: 'dining-data-uri.gltf', target: 'chair', bytes: new TextEncoder().encode(JSON.stringify(json)) });
  const body = core.buildBody({ sex: 'female', stature_m: 1.63, mass_kg: 62 }).glb;
  seeds.push({ name: 'body.glb', target: 'avatar', bytes: body });
  const { pos, idx } = meshOfGlb(body);
  let obj = '';
  for (let i = 0; i < pos.length; i += 3) obj += `v ${pos[i]} ${pos[i + 1]} ${pos[i + 2]}\n`;
  for (let i = 0; i < idx.length; i += 3) obj += `f ${idx[i] + 1} ${idx[i + 1] + 1} ${idx[i + 2] + 1}\n`;
  seeds.push({ name: 'scan.obj', target: 'avatar', bytes: new TextEncoder().encode(obj) });
  let ply = `ply\nformat ascii 1.0\nelement vertex ${pos.length / 3}\nproperty float x\nproperty float y\nproperty float z\nelement face ${idx.length / 3}\nproperty list uchar int vertex_indices\nend_header\n`;
  for (let i = 0; i < pos.length; i += 3) ply += `${pos[i]} ${pos[i + 1]} ${pos[i + 2]}\n`;
  for (let i = 0; i < idx.length; i += 3) ply += `3 ${idx[i]} ${idx[i + 1]} ${idx[i + 2]}\n`;
  seeds.push({ name: 'scan.ply', target: 'avatar', bytes: new TextEncoder().encode(ply) });
  return seeds;
}

// ---- mutations -----------------------------------------------------------------------------------

const SPECIAL_NUMBERS = [0, -1, 1, 2, 3, 255, 256, 65535, 65536, 2 ** 31 - 1, 2 ** 31, 2 ** 32 - 1, 2 ** 32, -(2 ** 31), 1e9, 1e30, -1e30, 1e-30, 0.5, 5120, 5121, 5123, 5125, 5126, 34962];
const SPECIAL_VALUES = [null, '', 'NaN', [], {}, true, [1, 2], { a: 1 }, 'KHR_draco_mesh_compression'];

function leafPaths(node, path = [], out = []) {
  if (node && typeof node === 'object') {
    for (const k of Object.keys(node)) leafPaths(node[k], [...path, k], out);
    if (path.length) out.push(path);
  } else out.push(path);
  return out;
}

function setAt(root, path, value) {
  let o = root;
  for (const k of path.slice(0, -1)) o = o[k];
  if (value === undefined) { if (Array.isArray(o)) o.splice(Number(path.at(-1)), 1); else delete o[path.at(-1)]; }
  else o[path.at(-1)] = value;
}

const pick = (r, list) => list[Math.floor(r() * list.length)];

const MUTATORS = {
  bitFlips(bytes, r) {
    const b = bytes.slice();
    for (let n = 1 + Math.floor(r() * 8); n > 0; --n) { const i = Math.floor(r() * b.length); b[i] ^= 1 << Math.floor(r() * 8); }
    return b;
  },
  byteRun(bytes, r) {
    const b = bytes.slice();
    const at = Math.floor(r() * b.length), len = 1 + Math.floor(r() * 64);
    for (let i = at; i < Math.min(b.length, at + len); ++i) b[i] = Math.floor(r() * 256);
    return b;
  },
  truncate(bytes, r) {
    return bytes.slice(0, Math.floor(r() * bytes.length));
  },
  glbHeader(bytes, r) {
    if (bytes.length < 28 || new DataView(bytes.buffer, bytes.byteOffset).getUint32(0, true) !== 0x46546c67) return MUTATORS.byteRun(bytes, r);
    const b = bytes.slice();
    const dv = new DataView(b.buffer);
    const jl = dv.getUint32(12, true);
    const field = pick(r, [4, 8, 12, 16, 20 + jl, 24 + jl].filter((o) => o + 4 <= b.length));
    dv.setUint32(field, pick(r, SPECIAL_NUMBERS) >>> 0, true);
    return b;
  },
  jsonValue(bytes, r, seed) {
    let doc, bin = new Uint8Array(0), glb = seed.name.endsWith('.glb');
    try {
      if (glb) ({ json: doc, bin } = unpackGlb(bytes));
      else doc = JSON.parse(new TextDecoder().decode(bytes));
    } catch { return MUTATORS.byteRun(bytes, r); }
    for (let n = 1 + Math.floor(r() * 3); n > 0; --n) {
      const paths = leafPaths(doc).filter((p) => !(p.includes('uri') && p.length <= 3));
      const path = pick(r, paths);
      const roll = r();
      if (roll < 0.55) setAt(doc, path, pick(r, SPECIAL_NUMBERS) * (r() < 0.1 ? -1 : 1));
      else if (roll < 0.75) setAt(doc, path, pick(r, SPECIAL_VALUES));
      else if (roll < 0.85) setAt(doc, path, undefined);
      else if (roll < 0.92 && Array.isArray(doc.nodes) && doc.nodes.length > 1) {
        const a = Math.floor(r() * doc.nodes.length), c = Math.floor(r() * doc.nodes.length);
        doc.nodes[a].children = [...(doc.nodes[a].children || []), c];  // maybe a cycle or a shared node
      } else if (Array.isArray(doc.meshes)) {
        const m = pick(r, doc.meshes);
        if (m?.primitives?.[0]) m.primitives[0].mode = Math.floor(r() * 8);
      }
    }
    return glb ? packGlb(doc, bin) : new TextEncoder().encode(JSON.stringify(doc));
  },
  binFloats(bytes, r, seed) {
    if (!seed.name.endsWith('.glb')) return MUTATORS.textNumbers(bytes, r);
    const { json, bin } = unpackGlb(bytes);
    const b = bin.slice();
    const dv = new DataView(b.buffer);
    for (let n = 1 + Math.floor(r() * 16); n > 0; --n) {
      const at = 4 * Math.floor(r() * (b.length / 4));
      dv.setFloat32(at, pick(r, [NaN, Infinity, -Infinity, 1e38, -1e38, 0, 1e-40]), true);
    }
    return packGlb(json, b);
  },
  textNumbers(bytes, r) {
    const text = new TextDecoder().decode(bytes);
    const lines = text.split('\n');
    for (let n = 1 + Math.floor(r() * 6); n > 0; --n) {
      const i = Math.floor(r() * lines.length);
      lines[i] = lines[i].replace(/-?\d+(\.\d+)?(e-?\d+)?/, () => String(pick(r, ['nan', 'inf', '-1', '0', '99999999', '1e38', '4294967296', 'x', ''])));
    }
    if (r() < 0.2) lines.splice(Math.floor(r() * lines.length), 1 + Math.floor(r() * 50));
    return new TextEncoder().encode(lines.join('\n'));
  },
};
const MUTATOR_NAMES = Object.keys(MUTATORS);

// ---- the run ---------------------------------------------------------------------------------------

const loadCore = () => loadChairfitWithBodies({ print: () => {}, printErr: () => {} });
let core = await loadCore();
const seeds = await makeSeeds(core);
const t0 = Date.now();
const failures = [];
const codes = {};
const ms = [];
const caseOf = (i) => {
  const r = rng(SEED * 1_000_003 + i);
  const seed = seeds[Math.floor(r() * seeds.length)];
  const mutator = MUTATOR_NAMES[Math.floor(r() * MUTATOR_NAMES.length)];
  // One case in ten is read as the other kind of model (a chair given as an avatar and the reverse).
  const target = r() < 0.1 ? (seed.target === 'chair' ? 'avatar' : 'chair') : seed.target;
  return { i, seed, mutator, target, bytes: MUTATORS[mutator](seed.bytes, r, seed) };
};

for (let i = 0; i < CASES; ++i) {
  const c = caseOf(i);
  const t = performance.now();
  let code = 'ok';
  try {
    if (c.target === 'chair') core.analyseChair(c.bytes, c.seed.name);
    else core.importAvatar(c.bytes, c.seed.name);
  } catch (e) {
    if (e instanceof ChairfitError && !e.message.includes('\n')) code = e.code;
    else {
      failures.push({ case: i, seed: c.seed.name, mutator: c.mutator, target: c.target, error: String(e?.message ?? e).split('\n')[0] });
      code = 'FAILED';
      core = await loadCore();
    }
  }
  const dt = performance.now() - t;
  ms.push(dt);
  if (dt > SLOW_MS) failures.push({ case: i, seed: c.seed.name, mutator: c.mutator, target: c.target, error: `took ${dt.toFixed(0)} ms` });
  codes[code] = (codes[code] ?? 0) + 1;
  if ((i + 1) % 1000 === 0) console.log(JSON.stringify({ runtime: 'wasm', done: i + 1, failures: failures.length, elapsed_s: Math.round((Date.now() - t0) / 1000) }));
}
ms.sort((a, b) => a - b);
const summary = { name: 'fuzz', runtime: 'wasm', seed: SEED, cases: CASES, seeds: seeds.length, results: codes, failures: failures.length,
  median_ms: +ms[Math.floor(ms.length / 2)].toFixed(1), max_ms: +ms.at(-1).toFixed(1), elapsed_s: Math.round((Date.now() - t0) / 1000) };
console.log(JSON.stringify(summary));
for (const f of failures.slice(0, 20)) console.log(JSON.stringify({ failure: f }));

// The same cases through the sanitized native driver, in batches of files on disk.
if (NATIVE) {
  const driver = join(ROOT, 'build', 'sanitize', 'chairfit_fuzz_driver');
  if (!existsSync(driver)) {
    console.error(`fuzz: ${driver} is missing: run npm run test:sanitize first`);
    process.exit(1);
  }
  const t1 = Date.now();
  const nativeFailures = [];
  const nativeCodes = {};
  const BATCH = 250;
  for (let start = 0; start < CASES; start += BATCH) {
    const dir = mkdtempSync(join(tmpdir(), 'chairfit-fuzz-'));
    let list = '';
    const cases = [];
    for (let i = start; i < Math.min(CASES, start + BATCH); ++i) {
      const c = caseOf(i);
      const file = join(dir, `${i}-${c.seed.name}`);
      writeFileSync(file, c.bytes);
      list += `${c.target} ${file}\n`;
      cases.push(c);
    }
    let from = 0;
    while (from < cases.length) {
      writeFileSync(join(dir, 'list'), list.split('\n').slice(from).join('\n'));
      const r = spawnSync(driver, [join(dir, 'list')], { encoding: 'utf8', maxBuffer: 64 << 20, timeout: 30 * 60 * 1000,
        env: { ...process.env, ASAN_OPTIONS: 'detect_leaks=1:halt_on_error=1', UBSAN_OPTIONS: 'print_stacktrace=1:halt_on_error=1' } });
      const lines = r.stdout.trim() ? r.stdout.trim().split('\n').map((l) => JSON.parse(l)) : [];
      for (const l of lines) {
        nativeCodes[l.code] = (nativeCodes[l.code] ?? 0) + 1;
        if (!l.oneLine) nativeFailures.push({ case: cases[from + l.case].i, error: 'message of more than one line' });
      }
      from += lines.length;
      if (r.status !== 0) {
        const c = cases[from];
        nativeFailures.push({ case: c.i, seed: c.seed.name, mutator: c.mutator, target: c.target,
          error: (r.stderr.match(/(ERROR: AddressSanitizer|runtime error|ERROR: LeakSanitizer)[^\n]*/) || [r.stderr.split('\n')[0]])[0] });
        from += 1;
      }
    }
    rmSync(dir, { recursive: true, force: true });
    if ((start + BATCH) % 1000 === 0) console.log(JSON.stringify({ runtime: 'native-asan-ubsan', done: Math.min(CASES, start + BATCH), failures: nativeFailures.length, elapsed_s: Math.round((Date.now() - t1) / 1000) }));
  }
  console.log(JSON.stringify({ name: 'fuzz', runtime: 'native-asan-ubsan', seed: SEED, cases: CASES, results: nativeCodes, failures: nativeFailures.length,
    elapsed_s: Math.round((Date.now() - t1) / 1000) }));
  for (const f of nativeFailures.slice(0, 20)) console.log(JSON.stringify({ failure: f }));
  failures.push(...nativeFailures);
}
process.exit(failures.length ? 1 : 0);
