// chairfit rank: one body on many chairs, or a family on one chair, best first. A chair that cannot be
// fitted is ranked last with its reason; the run fails (exit 2) only when nothing could be fitted.
import { Session } from '../../lib/session.js';
import { rankChairs, rankFamily, familyMembers } from '../../lib/rank.js';
import { readJsonFile } from '../../lib/json-files.js';
import { BODY_OPTIONS, FIT_OPTIONS, SCALE_OPTIONS, bodyRequestFrom, fitOptionsFrom, numberOption, printJson, scaleOptionsFrom } from '../common.mjs';
import { UsageError } from '../args.mjs';
import { inputError } from '../../lib/errors.js';

export default {
  name: 'rank',
  order: 4,
  summary: 'one body on many chairs, or many bodies on one chair, best first',
  usage: [
    'rank (--sex S --stature-cm N --mass-kg N | --avatar A.glb) [--material M] [--top k] [--scale auto|F] CHAIR... [--json]',
    'rank --chair C.glb --family family.json [--json]',
  ],
  notes: ['--scale applies to every chair; --real-seat-height-cm is one chair\'s (with --family, or one chair)', 'family.json: [{"name", "sex", "stature_cm", "mass_kg", "age"?} | {"name", "avatar": path}]'],
  positionals: { max: Infinity },
  options: {
    chair: { type: 'string', value: 'FILE', help: 'with --family: the one chair' },
    family: { type: 'string', value: 'FILE.json', help: 'the people to rank on --chair' },
    avatar: { type: 'string', value: 'FILE', help: 'your own avatar file instead of a body from numbers' },
    ...BODY_OPTIONS,
    ...FIT_OPTIONS,
    ...SCALE_OPTIONS,
    top: { type: 'string', value: 'k', help: 'print only the best k' },
    json: { type: 'boolean', help: 'one JSON object {"title", "ranking"} on stdout instead of text' },
  },
  async run({ values, positionals }) {
    const options = { ...fitOptionsFrom(values, 'rank'), ...scaleOptionsFrom(values, 'rank', { require: true }) };
    if (options.realSeatHeight_m !== undefined && values.family === undefined && positionals.length > 1)
      throw new UsageError('rank: --real-seat-height-cm is one chair\'s seat height: rank several chairs with --scale auto or --scale F');
    const top = numberOption(values, 'top', { command: 'rank', integer: true });
    const session = new Session();
    let rows, title;
    if (values.family !== undefined) {
      if (values.chair === undefined) throw new UsageError('rank: --family needs --chair C.glb');
      const members = familyMembers(readJsonFile(values.family, 'rank'), values.family);
      rows = await rankFamily(session, { chair: values.chair, members, options });
      title = `${values.chair} for ${rows.length} people`;
    } else {
      if (positionals.length === 0) throw new UsageError('rank: give the chairs to compare (or --chair C.glb --family family.json)');
      const body = bodyRequestFrom(values, 'rank');
      rows = await rankChairs(session, { chairs: positionals, ...body, options });
      title = `${rows.length} chairs for ${body.avatar ? body.avatar.file : `${body.body.sex}, ${bodySize(body.body, options.units)}`}`;
    }
    // A chair that looks drawn at another scale is not ranked as drawn: the whole ranking asks for a scale.
    const unscaled = rows.find((r) => r.error?.code === 'suspect-scale');
    if (unscaled) throw inputError(unscaled.error.code, unscaled.error.message);
    if (rows.every((r) => r.error)) throw inputError(rows[0].error.code, rows[0].error.message);
    printRanking(rows.slice(0, top ?? rows.length), title, values.json);
  },
};

/** The body's stature and mass in the user's units. */
function bodySize(b, units) {
  if (units !== 'imperial') return `${(b.stature_m * 100).toFixed(0)} cm, ${b.mass_kg} kg`;
  const inches = Math.round(b.stature_m / 0.0254);
  return `${Math.floor(inches / 12)} ft ${inches % 12} in, ${(b.mass_kg / 0.45359237).toFixed(0)} lb`;
}

function printRanking(rows, title, json) {
  if (json) {
    printJson({ title, ranking: rows });
    return;
  }
  const out = [title];
  const w = Math.max(6, ...rows.map((r) => r.name.length));
  out.push(`  ${'#'.padStart(2)}  ${'name'.padEnd(w)}  total  verdict    position pressure support  main issue`);
  for (const r of rows) {
    const f = (v) => (v === null ? '   -' : v.toFixed(0).padStart(4));
    const issue = r.error ? `not rated: ${r.error.message}` : r.worstIssue ?? '';
    out.push(`  ${String(r.rank).padStart(2)}  ${r.name.padEnd(w)}  ${f(r.total)}   ${(r.verdict ?? '-').padEnd(9)}  ${f(r.position)}     ${f(r.pressure)}    ${f(r.support)}  ${issue}`);
  }
  process.stdout.write(out.join('\n') + '\n');
}
