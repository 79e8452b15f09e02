// npm run bench: benchmarks as JSON lines {name, runtime, median_ms, runs, ...}, separate from tests.
// Each benchmark warms up, then takes the median of its runs; a final line per pair gives the
// wasm / native ratio measured in the same process run. Every line carries load1, the machine's
// one-minute load average when it was written (the machine is shared: read a median beside its load).
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { loadavg, tmpdir } from 'node:os';
import { join } from 'node:path';
import { ROOT } from '../scripts/lib.mjs';
import { loadChairfitNode, loadChairfitWithBodies } from '../wasm/js/node.js';
import { benchBatch } from './batch.mjs';

const RUNS = Number(process.env.BENCH_RUNS || 15);
// `npm run bench -- try-on bvh` runs only those groups (chair-analysis, fit, try-on, bvh, body, avatar).
const ONLY = process.argv.slice(2);
const want = (group) => ONLY.length === 0 || ONLY.includes(group);
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const emit = (o) => console.log(JSON.stringify({ ...o, load1: +loadavg()[0].toFixed(2) }));

function timeRuns(fn, runs = RUNS, warmup = 2) {
  return timeRunsCpu(fn, runs, warmup).wall;
}

// Medians of the wall time and of the process's CPU time (user + system) per run, ms.
function timeRunsCpu(fn, runs = RUNS, warmup = 2) {
  for (let i = 0; i < warmup; ++i) fn();
  const wall = [], cpu = [];
  for (let i = 0; i < runs; ++i) {
    const c0 = process.cpuUsage();
    const t0 = performance.now();
    fn();
    wall.push(performance.now() - t0);
    const c = process.cpuUsage(c0);
    cpu.push((c.user + c.system) / 1000);
  }
  return { wall: median(wall), cpu: median(cpu) };
}

// The generator's office chair with its detail raised until it has at least 40,000 triangles (46,172).
function officeChair(core, options) {
  const design = { ...core.defaultChairDesign('office') };
  let chair;
  for (let detail = 1; detail <= 8; detail += 0.1) {
    chair = core.generateChair({ ...design, detail: +detail.toFixed(1) }, options);
    if (chair.triangles >= 40000) break;
  }
  return chair;
}

function ensureNative() {
  const dir = join(ROOT, 'build', 'native');
  if (!existsSync(join(dir, 'build.ninja')))
    spawnSync('cmake', ['-S', ROOT, '-B', dir, '-G', 'Ninja', '-DCMAKE_BUILD_TYPE=Release'], { stdio: 'ignore' });
  const r = spawnSync('cmake', ['--build', dir, '--target', 'chairfit_native'], { stdio: 'ignore' });
  return r.status === 0 ? join(dir, 'chairfit_native') : null;
}

const core = await loadChairfitNode();
const tmp = mkdtempSync(join(tmpdir(), 'chairfit-bench-'));

// Chair analysis: load + segment + measure of a ~40k-triangle generated office chair,
// unlabelled (one merged mesh), so the automatic segmentation runs.
if (want('chair-analysis')) {
  const chair = officeChair(core, { labelled: false });
  const file = join(tmp, 'office-40k.glb');
  writeFileSync(file, chair.glb);
  const wasmMs = timeRuns(() => core.analyseChair(chair.glb, 'office-40k.glb'));
  emit({ name: 'chair-analysis', runtime: 'wasm', triangles: chair.triangles, median_ms: +wasmMs.toFixed(3), runs: RUNS });
  const native = ensureNative();
  if (native) {
    const r = spawnSync(native, ['bench-chair', file, String(RUNS)], { encoding: 'utf8' });
    const line = JSON.parse(r.stdout.trim());
    emit(line);
    emit({ name: 'chair-analysis', compare: 'wasm/native', ratio: +(wasmMs / line.median_ms).toFixed(2) });
  }
}

// Sitting pose fit: a 13k-vertex calibrated mean man (175.6 cm, 85.5 kg) on a ~40k-triangle
// office chair: fitSittingPose alone (chair analysed and body built once), median in wasm; goal under 1 s.
if (want('fit')) {
  const bodies = await loadChairfitWithBodies();
  const chair = officeChair(bodies);
  const params = JSON.stringify({ sex: 'male', stature_m: 1.756, mass_kg: 85.5 });
  const runs = Math.min(RUNS, 7);
  const wasmMs = bodies.core.fitTimed(chair.glb, params, runs, 'hill-climbing');
  emit({ name: 'fit', runtime: 'wasm', vertices: 13380, triangles: chair.triangles, median_ms: +wasmMs.toFixed(3), runs });
  // The Hooke-Jeeves pattern search beside the paper's hill climbing (FitOptions::optimizer).
  const patternMs = bodies.core.fitTimed(chair.glb, params, runs, 'pattern-search');
  emit({ name: 'fit', runtime: 'wasm', optimizer: 'pattern-search', vertices: 13380, triangles: chair.triangles,
    median_ms: +patternMs.toFixed(3), runs });
  emit({ name: 'fit', compare: 'pattern-search/hill-climbing', ratio: +(patternMs / wasmMs).toFixed(2) });
  const native = ensureNative();
  if (native) {
    const file = join(tmp, 'office-fit-40k.glb');
    writeFileSync(file, chair.glb);
    const r = spawnSync(native, ['fit', file, join(ROOT, 'public/data/body-pack.bin'), join(ROOT, 'data/body-calibration.json'), 'male',
      '1.756', '85.5', '-', String(runs)], { encoding: 'utf8' });
    const line = JSON.parse(r.stdout.trim());
    emit(line);
    emit({ name: 'fit', compare: 'wasm/native', ratio: +(wasmMs / line.median_ms).toFixed(2) });
  }
}

// The whole try-on (tryChair: the fit, the paper's alternation of seat deformation and fine-level fit,
// the rating) of the mean man (175.6 cm, 85.5 kg) on the 46k-triangle office chair in medium foam, on a
// chair analysed once and a body built once (the core's handles), no posed GLB: wall and CPU medians in
// wasm and natively; goal under 1 s in wasm and wasm/native at most 1.5. "deform": the last round's
// deformSeat inside those try-ons, as the core timed it.
if (want('try-on')) {
  const bodies = await loadChairfitWithBodies();
  const chair = officeChair(bodies);
  const handle = bodies.analyseChairHandle(chair.glb, 'office-46k.glb');
  const body = bodies.buildBodyHandle({ sex: 'male', stature_m: 1.756, mass_kg: 85.5 });
  const runs = Math.min(RUNS, 9);
  const deformMs = [];
  let report;
  const t = timeRunsCpu(() => {
    report = bodies.tryOn(handle, body, { material: 'medium-foam' }).report;
    deformMs.push(report.timings_ms.deformation);
  }, runs, 1);
  const deform = median(deformMs.slice(1));
  const parts = { triangles: chair.triangles, vertices: body.vertices, material: 'medium-foam' };
  emit({ name: 'try-on', runtime: 'wasm', ...parts, median_ms: +t.wall.toFixed(1), cpu_median_ms: +t.cpu.toFixed(1), runs,
    alternations: report.pressure.alternations, total: report.scores.total });
  emit({ name: 'deform', runtime: 'wasm', ...parts, median_ms: +deform.toFixed(1), runs });
  const native = ensureNative();
  if (native) {
    const file = join(tmp, 'office-try-on-46k.glb');
    writeFileSync(file, chair.glb);
    const r = spawnSync(native, ['try-on', file, join(ROOT, 'public/data/body-pack.bin'), join(ROOT, 'data/body-calibration.json'),
      'male', '1.756', '85.5', String(runs), '--material', 'medium-foam'], { encoding: 'utf8' });
    if (r.status !== 0) throw new Error(`chairfit_native try-on failed: ${r.stderr}`);
    const [tryOn, deformNative] = r.stdout.trim().split('\n').map((l) => JSON.parse(l));
    emit({ ...tryOn, chair: 'office-46k.glb' });
    emit({ ...deformNative, chair: 'office-46k.glb' });
    emit({ name: 'try-on', compare: 'wasm/native', ratio: +(t.wall / tryOn.median_ms).toFixed(2), cpu_ratio: +(t.cpu / tryOn.cpu_median_ms).toFixed(2) });
    emit({ name: 'deform', compare: 'wasm/native', ratio: +(deform / deformNative.median_ms).toFixed(2) });
  }
  handle.dispose();
  body.dispose();
}

// The BVH under the fit's contact queries: build over the try-on's 46k-triangle office chair, and
// 13,000 closest-point queries at points within 5 cm of its surface (area-weighted random surface
// points moved by up to 5 cm, uniform in the ball, fixed seed), in wasm, natively and with
// three-mesh-bvh's closestPointToPoint (the peer a three.js developer would pick; default build
// options) on the same mesh and points; the distances must agree.
if (want('bvh')) {
  const bodies = await loadChairfitWithBodies();
  const handle = bodies.analyseChairHandle(officeChair(bodies).glb, 'office-46k.glb');
  const mesh = handle.mesh();
  handle.dispose();
  const queries = pointsNearSurface(mesh.positions, mesh.indices, 13000, 0.05, 2026);
  const nq = queries.length / 3;
  const triangles = mesh.indices.length / 3;
  const runs = Math.min(RUNS, 9);
  const core = new bodies.core.BvhBench(mesh.positions, mesh.indices);
  const buildMs = timeRuns(() => core.build(), runs);
  emit({ name: 'bvh-build', runtime: 'wasm', triangles, depth: core.depth(), median_ms: +buildMs.toFixed(3), runs });
  let coreDistances;
  const coreMs = timeRuns(() => { coreDistances = core.closestDistances(queries); }, runs);
  core.delete();
  emit({ name: 'bvh-closest-point', runtime: 'wasm', triangles, queries: nq, within_m: 0.05, median_ms: +coreMs.toFixed(3),
    per_query_us: +(coreMs * 1000 / nq).toFixed(3), runs });

  const { MeshBVH } = await import('three-mesh-bvh');
  const { BufferAttribute, BufferGeometry, Vector3 } = await import('three');
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(mesh.positions, 3));
  geometry.setIndex(new BufferAttribute(mesh.indices.slice(), 1));  // MeshBVH reorders the index in place
  const tmbBuildMs = timeRuns(() => new MeshBVH(geometry), runs);
  const tmb = new MeshBVH(geometry);
  const point = new Vector3(), hit = {};
  const tmbDistances = new Float32Array(nq);
  const tmbMs = timeRuns(() => {
    for (let i = 0; i < nq; ++i) {
      point.set(queries[3 * i], queries[3 * i + 1], queries[3 * i + 2]);
      tmbDistances[i] = tmb.closestPointToPoint(point, hit) ? hit.distance : -1;
    }
  }, runs);
  let maxDifference = 0;
  for (let i = 0; i < nq; ++i) maxDifference = Math.max(maxDifference, Math.abs(tmbDistances[i] - coreDistances[i]));
  const { version } = JSON.parse(readFileSync(join(ROOT, 'node_modules/three-mesh-bvh/package.json'), 'utf8'));
  emit({ name: 'bvh-build', runtime: 'three-mesh-bvh', version, triangles, median_ms: +tmbBuildMs.toFixed(3), runs });
  emit({ name: 'bvh-closest-point', runtime: 'three-mesh-bvh', version, triangles, queries: nq, within_m: 0.05,
    median_ms: +tmbMs.toFixed(3), per_query_us: +(tmbMs * 1000 / nq).toFixed(3), runs, maxDistanceDifference_m: maxDifference });
  emit({ name: 'bvh-closest-point', compare: 'three-mesh-bvh/wasm', ratio: +(tmbMs / coreMs).toFixed(2) });

  const native = ensureNative();
  if (native) {
    const file = join(tmp, 'bvh-input.bin');
    writeFileSync(file, bvhBenchInput(mesh, queries));
    const r = spawnSync(native, ['bvh', file, String(RUNS)], { encoding: 'utf8' });
    if (r.status !== 0) throw new Error(`chairfit_native bvh failed: ${r.stderr}`);
    const lines = r.stdout.trim().split('\n').map((l) => JSON.parse(l));
    for (const line of lines) emit(line);
    const nativeQuery = lines.find((l) => l.name === 'bvh-closest-point');
    emit({ name: 'bvh-closest-point', compare: 'wasm/native', ratio: +(coreMs / nativeQuery.median_ms).toFixed(2) });
  }
}

// Batch throughput at 1 and 2 worker threads (bench/batch.mjs).
await benchBatch(core, emit);

// A body from four numbers: the MakeHuman blend with the stature/mass solve (the 50 ms goal),
// and the whole calibrated body (calibration Newton steps with seated measurement, GLB written).
if (want('body')) {
  const bodies = await loadChairfitWithBodies();
  const params = JSON.stringify({ sex: 'male', stature_m: 1.756, mass_kg: 85.5 });
  const blend = timeRuns(() => { if (bodies.core.blendBodyOnly(params) < 0) throw new Error('blend failed'); });
  emit({ name: 'body-from-numbers-blend-solve', runtime: 'wasm', vertices: 13380, median_ms: +blend.toFixed(3), runs: RUNS });
  const full = timeRuns(() => bodies.buildBody({ sex: 'male', stature_m: 1.756, mass_kg: 85.5 }), Math.min(RUNS, 7), 1);
  emit({ name: 'body-from-numbers-calibrated', runtime: 'wasm', median_ms: +full.toFixed(3), runs: Math.min(RUNS, 7) });
  // Natively: the same two, the body pack's parse, and the skinner on that body (its optimised centres of
  // rotation, built once per body before its first fit) with one seated deform by each method.
  const native = ensureNative();
  if (native) {
    const r = spawnSync(native, ['body-bench', join(ROOT, 'public/data/body-pack.bin'), join(ROOT, 'data/body-calibration.json'),
      'male', '1.756', '85.5', String(RUNS)], { encoding: 'utf8' });
    if (r.status !== 0) throw new Error(`chairfit_native body-bench failed: ${r.stderr}`);
    const lines = r.stdout.trim().split('\n').map((l) => JSON.parse(l));
    for (const line of lines) emit(line);
    const nativeMs = (name) => lines.find((l) => l.name === name).median_ms;
    emit({ name: 'body-from-numbers-blend-solve', compare: 'wasm/native', ratio: +(blend / nativeMs('body-from-numbers-blend-solve')).toFixed(2) });
    emit({ name: 'body-from-numbers-calibrated', compare: 'wasm/native', ratio: +(full / nativeMs('body-from-numbers-calibrated')).toFixed(2) });
  }
}

// Avatar import: a rigged glTF (the parametric body written as a skinned GLB: 13,380
// vertices) and an unrigged scan (the same body as OBJ, every triangle split in two at its longest edge:
// 53,512 triangles). Both include the seated measurement.
if (want('avatar')) {
  const bodies = await loadChairfitWithBodies();
  const { glb } = bodies.buildBody({ sex: 'male', stature_m: 1.756, mass_kg: 85.5 });
  const rigged = timeRuns(() => bodies.importAvatar(glb, 'body.glb'), 7, 1);
  emit({ name: 'avatar-import-rigged', runtime: 'wasm', vertices: 13380, median_ms: +rigged.toFixed(3), runs: 7 });
  // The size: a 30k-vertex rigged avatar (the same body, every triangle split at its longest edge;
  // a new vertex takes the skin weights of the split edge's first end).
  const big = await splitSkinnedGlb(glb);
  const riggedBig = timeRuns(() => bodies.importAvatar(big.glb, 'body-30k.glb'), 5, 1);
  emit({ name: 'avatar-import-rigged', runtime: 'wasm', vertices: big.vertices, median_ms: +riggedBig.toFixed(3), runs: 5 });
  const scan = scanObj(glb);
  const rigScan = timeRuns(() => bodies.importAvatar(scan.bytes, 'scan.obj'), 5, 1);
  emit({ name: 'avatar-import-scan', runtime: 'wasm', triangles: scan.triangles, median_ms: +rigScan.toFixed(3), runs: 5 });
  // Natively, the same three files.
  const native = ensureNative();
  if (native) {
    for (const [name, file, bytes, wasmMs] of [['avatar-import-rigged', 'body.glb', glb, rigged], ['avatar-import-rigged', 'body-30k.glb', big.glb, riggedBig],
      ['avatar-import-scan', 'scan.obj', scan.bytes, rigScan]]) {
      writeFileSync(join(tmp, file), bytes);
      const r = spawnSync(native, ['import-avatar', join(tmp, file), name, '5'], { encoding: 'utf8' });
      if (r.status !== 0) throw new Error(`chairfit_native import-avatar failed: ${r.stderr}`);
      const line = JSON.parse(r.stdout.trim());
      emit(line);
      emit({ name, file, compare: 'wasm/native', ratio: +(wasmMs / line.median_ms).toFixed(2) });
    }
  }
}

// The skinned GLB's mesh as OBJ text with each triangle split at its longest edge (shared midpoints).
function scanObj(glb) {
  const dv = new DataView(glb.buffer, glb.byteOffset, glb.byteLength);
  const jsonLength = dv.getUint32(12, true);
  const doc = JSON.parse(new TextDecoder().decode(glb.subarray(20, 20 + jsonLength)));
  const bin = glb.subarray(20 + jsonLength + 8);
  const read = (accessorIndex, Type, comps) => {
    const a = doc.accessors[accessorIndex];
    const v = doc.bufferViews[a.bufferView];
    return new Type(bin.buffer.slice(bin.byteOffset + (v.byteOffset || 0) + (a.byteOffset || 0)), 0, a.count * comps);
  };
  const prim = doc.meshes[0].primitives[0];
  const pos = Array.from(read(prim.attributes.POSITION, Float32Array, 3));
  const idx = read(prim.indices, Uint32Array, 1);
  const mid = new Map();
  const midpoint = (a, b) => {
    const key = a < b ? `${a},${b}` : `${b},${a}`;
    if (!mid.has(key)) {
      mid.set(key, pos.length / 3);
      pos.push((pos[3 * a] + pos[3 * b]) / 2, (pos[3 * a + 1] + pos[3 * b + 1]) / 2, (pos[3 * a + 2] + pos[3 * b + 2]) / 2);
    }
    return mid.get(key);
  };
  const d2 = (a, b) => (pos[3 * a] - pos[3 * b]) ** 2 + (pos[3 * a + 1] - pos[3 * b + 1]) ** 2 + (pos[3 * a + 2] - pos[3 * b + 2]) ** 2;
  const faces = [];
  for (let t = 0; t < idx.length; t += 3) {
    let [a, b, c] = [idx[t], idx[t + 1], idx[t + 2]];
    // Rotate so that (a, b) is the longest edge, keeping the winding.
    if (d2(b, c) > d2(a, b) && d2(b, c) >= d2(c, a)) [a, b, c] = [b, c, a];
    else if (d2(c, a) > d2(a, b)) [a, b, c] = [c, a, b];
    const m = midpoint(a, b);
    faces.push([a, m, c], [m, b, c]);
  }
  let text = '';
  for (let i = 0; i < pos.length; i += 3) text += `v ${pos[i]} ${pos[i + 1]} ${pos[i + 2]}\n`;
  for (const f of faces) text += `f ${f[0] + 1} ${f[1] + 1} ${f[2] + 1}\n`;
  return { bytes: new TextEncoder().encode(text), triangles: faces.length };
}

/** A skinned GLB with every triangle split in two at its longest edge (gltf-transform). */
async function splitSkinnedGlb(glb) {
  const { NodeIO } = await import('@gltf-transform/core');
  const io = new NodeIO();
  const doc = await io.readBinary(glb);
  let vertices = 0;
  for (const mesh of doc.getRoot().listMeshes())
    for (const prim of mesh.listPrimitives()) {
      const semantics = prim.listSemantics();
      const attrs = Object.fromEntries(semantics.map((k) => [k, prim.getAttribute(k)]));
      const pos = attrs.POSITION;
      const n = pos.getCount();
      const data = Object.fromEntries(semantics.map((k) => [k, Array.from({ length: n }, (_, i) => attrs[k].getElement(i, []))]));
      const idx = prim.getIndices().getArray();
      const mid = new Map();
      const d2 = (a, b) => { const p = data.POSITION[a], q = data.POSITION[b]; return (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 + (p[2] - q[2]) ** 2; };
      const midpoint = (a, b) => {
        const key = a < b ? `${a},${b}` : `${b},${a}`;
        if (!mid.has(key)) {
          mid.set(key, data.POSITION.length);
          for (const k of semantics) {
            const u = data[k][a], v = data[k][b];
            data[k].push(k === 'JOINTS_0' || k === 'WEIGHTS_0' ? [...u] : u.map((x, i) => (x + v[i]) / 2));
          }
        }
        return mid.get(key);
      };
      const out = [];
      for (let t = 0; t < idx.length; t += 3) {
        let [a, b, c] = [idx[t], idx[t + 1], idx[t + 2]];
        if (d2(b, c) > d2(a, b) && d2(b, c) >= d2(c, a)) [a, b, c] = [b, c, a];
        else if (d2(c, a) > d2(a, b)) [a, b, c] = [c, a, b];
        const m = midpoint(a, b);
        out.push(a, m, c, m, b, c);
      }
      for (const k of semantics) {
        const acc = attrs[k];
        const size = acc.getElementSize();
        const Ctor = acc.getArray().constructor;
        const arr = new Ctor(data[k].length * size);
        data[k].forEach((e, i) => arr.set(e, i * size));
        acc.setArray(arr);
      }
      prim.getIndices().setArray(new Uint32Array(out));
      vertices += data.POSITION.length;
    }
  return { glb: await io.writeBinary(doc), vertices };
}

// `count` points within `radius` of the mesh's surface: area-weighted random triangles, uniform points
// on them, moved by a uniform offset in the ball of that radius (mulberry32 from `seed`): xyz Float32Array.
function pointsNearSurface(positions, indices, count, radius, seed) {
  let state = seed >>> 0;
  const random = () => {
    state = (state + 0x6d2b79f5) >>> 0;
    let t = state;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  const corner = (t, k) => { const v = indices[3 * t + k]; return [positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]]; };
  const triangles = indices.length / 3;
  const cumulative = new Float64Array(triangles);
  let area = 0;
  for (let t = 0; t < triangles; ++t) {
    const [a, b, c] = [corner(t, 0), corner(t, 1), corner(t, 2)];
    const u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]], v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    const n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    cumulative[t] = area += 0.5 * Math.hypot(...n);
  }
  const out = new Float32Array(3 * count);
  for (let i = 0; i < count; ++i) {
    const x = random() * area;
    let lo = 0, hi = triangles - 1;
    while (lo < hi) { const mid = (lo + hi) >> 1; if (cumulative[mid] < x) lo = mid + 1; else hi = mid; }
    let u = random(), v = random();
    if (u + v > 1) { u = 1 - u; v = 1 - v; }
    const [a, b, c] = [corner(lo, 0), corner(lo, 1), corner(lo, 2)];
    let o;
    do o = [2 * random() - 1, 2 * random() - 1, 2 * random() - 1]; while (o[0] ** 2 + o[1] ** 2 + o[2] ** 2 > 1);
    for (let k = 0; k < 3; ++k) out[3 * i + k] = a[k] + u * (b[k] - a[k]) + v * (c[k] - a[k]) + radius * o[k];
  }
  return out;
}

// chairfit_native bvh's input: uint32 vertex, triangle and query counts, float32 positions, uint32
// indices, uint8 parts, float32 queries (little-endian).
function bvhBenchInput(mesh, queries) {
  const nv = mesh.positions.length / 3, nt = mesh.indices.length / 3, nq = queries.length / 3;
  const out = new Uint8Array(12 + nv * 12 + nt * 13 + nq * 12);
  new Uint32Array(out.buffer, 0, 3).set([nv, nt, nq]);
  let at = 12;
  for (const part of [new Uint8Array(mesh.positions.buffer, mesh.positions.byteOffset, nv * 12),
    new Uint8Array(mesh.indices.buffer, mesh.indices.byteOffset, nt * 12), mesh.parts,
    new Uint8Array(queries.buffer, queries.byteOffset, nq * 12)]) {
    out.set(part, at);
    at += part.length;
  }
  return out;
}
