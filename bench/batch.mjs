// Batch throughput (`chairfit batch`, lib/batch.js): the same jobs (3 generated chairs x 4 bodies from
// numbers, medium foam) on 1 and on 2 worker threads, each thread holding one wasm core; the time includes
// starting the threads (loading the wasm and the body data). JSON lines {name: "batch", runtime: "wasm",
// workers, jobs, seconds, jobs_per_min} and {name: "batch", compare: "2/1 workers", ratio}.
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { runJobs } from '../lib/batch.js';

export async function benchBatch(core, emit) {
  const root = mkdtempSync(join(tmpdir(), 'chairfit-bench-batch-'));
  const chairs = ['office', 'dining', 'armchair'];
  for (const kind of chairs) writeFileSync(join(root, `${kind}.glb`), core.generateChair(core.defaultChairDesign(kind)).glb);
  const bodies = [
    { sex: 'female', stature_m: 1.525, mass_kg: 53 }, { sex: 'female', stature_m: 1.63, mass_kg: 68 },
    { sex: 'male', stature_m: 1.756, mass_kg: 85.5 }, { sex: 'male', stature_m: 1.88, mass_kg: 95 },
  ];
  const jobs = chairs.flatMap((kind) => bodies.map((body, i) => ({ job: { id: `${kind}-${i}`, chair: `${kind}.glb`, body, material: 'medium-foam' } })));
  const perMin = {};
  for (const workers of [1, 2]) {
    let failed = 0;
    const t0 = performance.now();
    await runJobs(jobs, { workers, root, onResult: (r) => { if (!r.ok) ++failed; } });
    const seconds = (performance.now() - t0) / 1000;
    if (failed) throw new Error(`bench batch: ${failed} jobs failed`);
    perMin[workers] = (jobs.length / seconds) * 60;
    emit({ name: 'batch', runtime: 'wasm', workers, jobs: jobs.length, seconds: +seconds.toFixed(2), jobs_per_min: +perMin[workers].toFixed(1) });
  }
  emit({ name: 'batch', compare: '2/1 workers', ratio: +(perMin[2] / perMin[1]).toFixed(2) });
}
