// chairfit accommodate CHAIR: the share of a population the chair fits (verdict good or better), the share
// failing each checklist item and the stature range accommodated, from a seeded sample of ANSUR II bodies.
import { accommodate } from '../../lib/accommodate.js';
import { defaultWorkers } from '../../lib/batch.js';
import { FIT_OPTIONS, fitOptionsFrom, numberOption, printJson } from '../common.mjs';
import { UsageError } from '../args.mjs';
import { Progress } from '../progress.mjs';
import { seatHeightRangeFrom, SEAT_HEIGHT_RANGE_OPTION } from '../adjustable.mjs';

const ITEM_WORDS = {
  seatHeight: 'seat height', seatDepth: 'seat depth', seatWidth: 'seat width', backrestHeight: 'backrest height',
  lumbarSupport: 'lumbar support', armrestHeight: 'armrest height', seatAngle: 'seat angle',
  seatToBackAngle: 'seat-to-back angle', feetOnFloor: 'feet on the floor', backSupport: 'back support',
};

export default {
  name: 'accommodate',
  order: 7,
  summary: 'the share of a population a chair fits, and the checklist items that fail the rest',
  usage: ['accommodate CHAIR [--population ansur-women|ansur-men|ansur] [--sample N] [--seed S] [--seat-height-range-cm 42-53] [--json]'],
  notes: [
    'Bodies are drawn from a summary of ANSUR II (data/populations.json: stature, mass and the seated measures per',
    'sex); "ansur" is half women, half men. Accommodated: a verdict of good or excellent. The same seed gives the',
    'same answer. With --seat-height-range-cm each body is rated at the setting best for it.',
  ],
  positionals: { max: 1 },
  options: {
    population: { type: 'string', value: 'NAME', help: 'ansur-women, ansur-men or ansur (half and half; default)' },
    sample: { type: 'string', value: 'N', help: 'bodies to draw (default 100)' },
    seed: { type: 'string', value: 'S', help: 'the sample\'s seed (default 1)' },
    ...SEAT_HEIGHT_RANGE_OPTION,
    seat: FIT_OPTIONS.seat,
    material: FIT_OPTIONS.material,
    workers: { type: 'string', value: 'N', help: `worker threads (default ${defaultWorkers()})` },
    json: { type: 'boolean', help: 'one JSON object on stdout instead of text' },
  },
  async run({ values, positionals }) {
    const chair = positionals[0];
    if (!chair) throw new UsageError('accommodate: give the chair (a .glb or .gltf)');
    const sample = numberOption(values, 'sample', { command: 'accommodate', integer: true }) ?? 100;
    const seedText = values.seed ?? '1';
    const seed = Number(seedText);
    if (!Number.isInteger(seed) || seed < 0) throw new UsageError(`accommodate: --seed must be a whole number from 0, not '${seedText}'`);
    const workers = numberOption(values, 'workers', { command: 'accommodate', integer: true }) ?? defaultWorkers();
    const progress = new Progress(sample, { label: 'bodies', one: 'body' });
    const r = await accommodate({
      chair, population: values.population ?? 'ansur', sample, seed, workers, ...fitOptionsFrom(values, 'accommodate'),
      seatHeightRange_m: seatHeightRangeFrom(values, 'accommodate'), onProgress: () => progress.tick(),
    });
    progress.end();
    if (values.json) printJson(r);
    else process.stdout.write(formatAccommodation(r));
  },
};

const pct = (v) => `${Math.round(v * 100)}%`;

function formatAccommodation(r) {
  const lines = [`${r.chair} for ${r.population} (${r.fitted} bodies fitted of ${r.sample}, seed ${r.seed}): ` +
    `${pct(r.accommodated)} accommodated (verdict good or better)`];
  lines.push(r.statureRange_m ? `  statures accommodated: ${(r.statureRange_m[0] * 100).toFixed(0)}-${(r.statureRange_m[1] * 100).toFixed(0)} cm`
    : '  nobody in the sample is accommodated');
  const items = Object.entries(r.items).filter(([, v]) => v > 0).sort((a, b) => b[1] - a[1]);
  if (items.length) {
    lines.push('  fails (outside its range and tolerance) for:');
    for (const [id, v] of items) lines.push(`    ${(ITEM_WORDS[id] ?? id).padEnd(20)} ${pct(v).padStart(4)}`);
  }
  if (r.seatHeightRange_m) {
    const cm = (m) => (m * 100).toFixed(0);
    lines.push(`  adjustable seat ${cm(r.seatHeightRange_m[0])}-${cm(r.seatHeightRange_m[1])} cm, each body at its best setting: ` +
      `${cm(r.settings_m.low)}-${cm(r.settings_m.high)} cm used (median ${cm(r.settings_m.median)} cm)`);
  }
  for (const f of r.notFitted) lines.push(`  not fitted (${f.bodies} bodies): ${f.message}`);
  return lines.join('\n') + '\n';
}
