// npm run bench: benchmarks as JSON lines {name, runtime, median_ms, runs, ...}, separate from tests.
// Each benchmark warms up, then takes the median of its runs; a final line per pair gives the
// wasm / native ratio measured in the same process run.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { ROOT } from '../scripts/lib.mjs';
import { loadChairfitNode, loadChairfitWithBodies } from '../wasm/js/node.js';
import { benchBatch } from './batch.mjs';

const RUNS = Number(process.env.BENCH_RUNS || 15);
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const emit = (o) => console.log(JSON.stringify(o));

function timeRuns(fn, runs = RUNS, warmup = 2) {
  for (let i = 0; i < warmup; ++i) fn();
  const ms = [];
  for (let i = 0; i < runs; ++i) {
    const t0 = performance.now();
    fn();
    ms.push(performance.now() - t0);
  }
  return median(ms);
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
{
  const design = { ...core.defaultChairDesign('office') };
  let chair;
  for (let detail = 1; detail <= 8; detail += 0.1) {
    chair = core.generateChair({ ...design, detail: +detail.toFixed(1) }, { labelled: false });
    if (chair.triangles >= 40000) break;
  }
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
{
  const bodies = await loadChairfitWithBodies();
  const design = { ...bodies.defaultChairDesign('office') };
  let chair;
  for (let detail = 1; detail <= 8; detail += 0.1) {
    chair = bodies.generateChair({ ...design, detail: +detail.toFixed(1) });
    if (chair.triangles >= 40000) break;
  }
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

// The BVH under the fit's contact queries: build over the same ~40k-triangle office chair (generated
// natively) and 13,000 closest-point queries at points within 5 cm of its surface, with the
// seat/back/arm subset as its own tree and as a masked query. Native only: the BVH has no binding yet.
{
  const native = ensureNative();
  if (native) {
    const r = spawnSync(native, ['bvh', String(RUNS)], { encoding: 'utf8' });
    if (r.status !== 0) throw new Error(`chairfit_native bvh failed: ${r.stderr}`);
    for (const line of r.stdout.trim().split('\n')) emit(JSON.parse(line));
  }
}

// Seat deformation (paper Sec 5.3): deformSeat alone (chair, body, fit and scene made once) for the mean
// man on the generator's office chair (12 mm voxels, feet on the floor), native only (no wasm binding
// yet); goal under 300 ms.
{
  const native = ensureNative();
  if (native) {
    const r = spawnSync(native, ['deform', 'gen:office', join(ROOT, 'public/data/body-pack.bin'), join(ROOT, 'data/body-calibration.json'),
      'male', '1.756', '85.5', String(Math.min(RUNS, 7)), '--feet-on-floor'], { encoding: 'utf8' });
    if (r.status === 0) {
      const { summary, ...line } = JSON.parse(r.stdout.trim());
      emit({ ...line, seatContact_cm2: +summary.seatContact_cm2.toFixed(0), seatPeak_kPa: +summary.seatPeak_kPa.toFixed(1) });
    }
  }
}

// Batch throughput at 1 and 2 worker threads (bench/batch.mjs).
await benchBatch(core, emit);

// A body from four numbers: the MakeHuman blend with the stature/mass solve (the 50 ms goal),
// and the whole calibrated body (calibration Newton steps with seated measurement, GLB written).
{
  const bodies = await loadChairfitWithBodies();
  const params = JSON.stringify({ sex: 'male', stature_m: 1.756, mass_kg: 85.5 });
  const blend = timeRuns(() => { if (bodies.core.blendBodyOnly(params) < 0) throw new Error('blend failed'); });
  emit({ name: 'body-from-numbers-blend-solve', runtime: 'wasm', vertices: 13380, median_ms: +blend.toFixed(3), runs: RUNS });
  const full = timeRuns(() => bodies.buildBody({ sex: 'male', stature_m: 1.756, mass_kg: 85.5 }), Math.min(RUNS, 7), 1);
  emit({ name: 'body-from-numbers-calibrated', runtime: 'wasm', median_ms: +full.toFixed(3), runs: Math.min(RUNS, 7) });
}

// Avatar import: a rigged glTF (the parametric body written as a skinned GLB: 13,380
// vertices) and an unrigged scan (the same body as OBJ, every triangle split in two at its longest edge:
// 53,512 triangles). Both include the seated measurement.
{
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
