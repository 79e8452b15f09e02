#!/usr/bin/env node
// chairfit command line: the same wasm core as the browser, driven from node.
//   chairfit chair <file.glb|file.gltf> [--json]
//   chairfit avatar --sex female|male --stature-cm N --mass-kg N [--age N] [measurements] [-o body.glb] [--json]
// Exit codes: 0 success, 2 bad input (one line on stderr naming the file and the problem), 1 internal error.
import { readFileSync, statSync, writeFileSync } from 'node:fs';
import { dirname, join, basename } from 'node:path';
import { loadChairfitNode, loadChairfitWithBodies, ChairfitError } from '../wasm/js/node.js';
import { needsDecompression, decompressGltf } from '../wasm/js/decompress.js';
import { formatChairReport, formatAvatarReport, formatFitReport } from './format.mjs';

const USAGE = `usage:
  chairfit chair <file.glb|file.gltf> [--json]   find seats, back, arms; measure the design parameters
                 [--scale auto|F | --real-seat-height-cm N]   the model's scale (as drawn unless given)
  chairfit avatar --sex female|male --stature-cm N --mass-kg N [--age N] [-o body.glb] [--json]
                  [--popliteal-cm N] [--buttock-popliteal-cm N] [--hip-breadth-cm N] [--elbow-rest-cm N]
                                                 a body from your numbers (and measurements, if you know them)
  chairfit avatar <file.glb|.gltf|.obj|.ply> [--stature-cm N] [-o body.glb] [--json]
                                                 your own avatar: rigged glTF, or a scan rigged from its shape
  chairfit fit --chair C.glb (--avatar A.glb | --sex S --stature-cm N --mass-kg N [--age N]) [--seat i]
               [--posed out.glb] [--json]        sit the body on the chair (paper Sec 5.2)
               [--optimizer hill-climbing|pattern-search]   the paper's solver (default) or Hooke-Jeeves
               [--scale auto|F | --real-seat-height-cm N]   a model drawn at another scale (game assets):
                                                 the suggested factor, a factor, or the seat height the
                                                 product states; without one such a chair is refused
  chairfit mpjpe A.json B.json                   mean per-joint position error (paper eq. 8) between two
                                                 poses: fit JSON files, or {joint: [x, y, z]} maps
  chairfit rank (--sex S --stature-cm N --mass-kg N | --avatar A.glb) [--material M] [--top k] chairs... [--json]
                                                 one body on many chairs, best first ([--scale auto|F]
                                                 applies to every chair)
  chairfit rank --chair C.glb --family family.json [--json]
                                                 many bodies on one chair (family.json: [{"name", "sex",
                                                 "stature_cm", "mass_kg", "age"?} | {"name", "avatar": path}])
  chairfit kendall A.json B.json                 Kendall's tau between two rankings (rank --json outputs)`;

// Options that take a value.
const VALUED = new Set(['sex', 'stature-cm', 'mass-kg', 'age', 'popliteal-cm', 'buttock-popliteal-cm', 'hip-breadth-cm',
  'elbow-rest-cm', 'o', 'out', 'chair', 'avatar', 'seat', 'posed', 'material', 'pressure-map', 'family', 'top',
  'optimizer', 'scale', 'real-seat-height-cm']);

const MAX_BYTES = 512 * 1024 * 1024;

class InputError extends Error {}

function parseArgs(argv) {
  const flags = new Set();
  const values = new Map();
  const positional = [];
  for (let i = 0; i < argv.length; ++i) {
    const a = argv[i];
    const name = a.startsWith('--') ? a.slice(2) : a === '-o' ? 'o' : null;
    if (name === null) { positional.push(a); continue; }
    if (VALUED.has(name)) {
      if (i + 1 >= argv.length) throw new InputError(`--${name} needs a value`);
      values.set(name === 'out' ? 'o' : name, argv[++i]);
    } else {
      flags.add(name);
    }
  }
  return { flags, values, positional };
}

function numberOption(args, name, { required = false, scale = 1 } = {}) {
  if (!args.values.has(name)) {
    if (required) throw new InputError(`avatar: give --${name}`);
    return undefined;
  }
  const text = args.values.get(name);
  const v = Number(text);
  if (!Number.isFinite(v) || v <= 0) throw new InputError(`avatar: --${name} must be a positive number, not '${text}'`);
  return v * scale;
}

async function avatarCommand(args) {
  const file = args.positional[1];
  if (file) {
    const raw = readInput(file);
    const core = await loadChairfitNode();
    const { bytes, externals } = await forCore(core, file, raw, 'avatar');
    const stature = numberOption(args, 'stature-cm', { scale: 0.01 }) || 0;
    const { report, glb } = core.importAvatar(bytes, basename(file), externals, stature);
    report.file = file;
    if (args.values.has('o')) writeFileSync(args.values.get('o'), glb);
    if (args.flags.has('json')) process.stdout.write(JSON.stringify(report) + '\n');
    else process.stdout.write(formatAvatarReport(report, args.values.get('o')));
    return;
  }
  const params = bodyParamsFrom(args, 'avatar', 'a model file');
  const core = await loadChairfitWithBodies();
  const { report, glb } = core.buildBody(params);
  if (args.values.has('o')) writeFileSync(args.values.get('o'), glb);
  if (args.flags.has('json')) process.stdout.write(JSON.stringify(report) + '\n');
  else process.stdout.write(formatAvatarReport(report, args.values.get('o')));
}

function readInput(path) {
  let st;
  try {
    st = statSync(path);
  } catch {
    throw new InputError(`${path}: no such file`);
  }
  if (st.isDirectory()) throw new InputError(`${path}: is a directory, not a glTF file`);
  if (st.size > MAX_BYTES) throw new InputError(`${path}: file is ${(st.size / 2 ** 20).toFixed(0)} MB, over the 512 MB limit`);
  return new Uint8Array(readFileSync(path));
}

function externalsFor(core, path, bytes) {
  const externals = {};
  for (const uri of core.externalBufferUris(bytes)) {
    let rel;
    try { rel = decodeURIComponent(uri); } catch { rel = uri; }
    if (rel.includes('://')) continue;  // never fetch: the core reports the buffer as missing
    try {
      externals[uri] = new Uint8Array(readFileSync(join(dirname(path), rel)));
    } catch {
      // missing: the core names it
    }
  }
  return externals;
}

/**
 * A model file and its external buffers, as the core takes them: Draco- or meshopt-compressed glTF is
 * decompressed here first (the core refuses compressed geometry), into a GLB that needs no externals.
 */
async function forCore(core, path, bytes, component) {
  const externals = externalsFor(core, path, bytes);
  if (!needsDecompression(bytes)) return { bytes, externals };
  return { bytes: await decompressGltf(bytes, externals, { fileName: basename(path), component }), externals: {} };
}

/**
 * The chair's scale from --scale auto|F or --real-seat-height-cm N, as the core's options. `fit` and
 * `rank` refuse a suspect-scale chair given neither (requireScale); `chair` only reports the warning.
 */
function scaleOptions(args, command, { require = false } = {}) {
  const hasScale = args.values.has('scale'), hasHeight = args.values.has('real-seat-height-cm');
  if (hasScale && hasHeight) throw new InputError(`${command}: give --scale or --real-seat-height-cm, not both`);
  if (hasScale) {
    const text = args.values.get('scale');
    if (text === 'auto') return { scale: 'auto' };
    const f = Number(text);
    if (!Number.isFinite(f) || f <= 0) throw new InputError(`${command}: --scale must be auto or a positive number, not '${text}'`);
    return { scale: f };
  }
  if (hasHeight) {
    const text = args.values.get('real-seat-height-cm');
    const h = Number(text);
    if (!Number.isFinite(h) || h <= 0) throw new InputError(`${command}: --real-seat-height-cm must be a positive number, not '${text}'`);
    return { realSeatHeight_m: h / 100 };
  }
  return require ? { requireScale: true } : {};
}

/** The core's one-line refusal of a suspect-scale chair, with the flags that choose a scale. */
function withScaleFlags(err) {
  if (err instanceof ChairfitError && err.code === 'suspect-scale')
    err.message = err.message.replace(/^chairfit fit: /, '').replace(/choose a scale to fit it$/, 'give --scale auto, --scale F or --real-seat-height-cm N');
  return err;
}

async function chairCommand(args) {
  const file = args.positional[1];
  if (!file) throw new InputError('chair: no file given\n' + USAGE);
  const scale = scaleOptions(args, 'chair');
  const raw = readInput(file);
  const core = await loadChairfitNode();
  const { bytes, externals } = await forCore(core, file, raw, 'chair');
  const { report } = core.analyseChair(bytes, basename(file), externals, scale);
  report.file = file;
  if (args.flags.has('json')) process.stdout.write(JSON.stringify(report) + '\n');
  else process.stdout.write(formatChairReport(report));
}

/** The body's numbers from --sex, --stature-cm, --mass-kg and the optional measurements (metres, kg). */
function bodyParamsFrom(args, command, alternative = '--avatar A.glb') {
  const sex = args.values.get('sex');
  if (!sex) throw new InputError(`${command}: give --sex female or --sex male (or ${alternative})`);
  if (!['female', 'male'].includes(sex)) throw new InputError(`${command}: --sex must be female or male, not '${sex}'`);
  return {
    sex,
    stature_m: numberOption(args, 'stature-cm', { required: true, scale: 0.01 }),
    mass_kg: numberOption(args, 'mass-kg', { required: true }),
    age_years: numberOption(args, 'age'),
    poplitealHeight_m: numberOption(args, 'popliteal-cm', { scale: 0.01 }),
    buttockPoplitealLength_m: numberOption(args, 'buttock-popliteal-cm', { scale: 0.01 }),
    hipBreadthSitting_m: numberOption(args, 'hip-breadth-cm', { scale: 0.01 }),
    elbowRestHeight_m: numberOption(args, 'elbow-rest-cm', { scale: 0.01 }),
  };
}

/** The body a `fit` or `rank` sits: the user's avatar file (--avatar) or one built from their numbers,
 *  with the core loaded for it (the body pack only when it builds one). */
async function bodyFrom(args, command) {
  const avatarFile = args.values.get('avatar');
  const core = avatarFile ? await loadChairfitNode() : await loadChairfitWithBodies();
  if (!avatarFile) return { core, body: { params: bodyParamsFrom(args, command) }, avatarFile };
  const a = await forCore(core, avatarFile, readInput(avatarFile), 'avatar');
  const stature_m = numberOption(args, 'stature-cm', { scale: 0.01 }) || 0;
  return { core, body: { bytes: a.bytes, fileName: basename(avatarFile), externals: a.externals, stature_m }, avatarFile };
}

async function fitCommand(args) {
  const chairFile = args.values.get('chair');
  if (!chairFile) throw new InputError('fit: give --chair C.glb (see chairfit --help)');
  let seat;
  if (args.values.has('seat')) {
    const text = args.values.get('seat');
    seat = Number(text);
    if (!Number.isInteger(seat) || seat < 0) throw new InputError(`fit: --seat must be a seat number from 0, not '${text}'`);
  }
  const { core, body, avatarFile } = await bodyFrom(args, 'fit');
  const chair = await forCore(core, chairFile, readInput(chairFile), 'chair');
  const t0 = performance.now();
  const options = { ...fitOptions(args), ...scaleOptions(args, 'fit', { require: true }) };
  if (args.values.has('pressure-map')) options.pressureMap = true;
  const { report, glb, pressureMap } = core.fitChair(chair.bytes, basename(chairFile), chair.externals, body, options);
  if (args.values.has('pressure-map')) {
    if (!pressureMap) throw new InputError('fit: no pressure map: the seat was not deformed');
    writeFileSync(args.values.get('pressure-map'), JSON.stringify(pressureMap));
  }
  report.chair.file = chairFile;
  if (avatarFile) report.avatar.file = avatarFile;
  report.timings_ms.cli = Math.round((performance.now() - t0) * 100) / 100;
  if (args.values.has('posed')) writeFileSync(args.values.get('posed'), glb);
  if (args.flags.has('json')) process.stdout.write(JSON.stringify(report) + '\n');
  else process.stdout.write(formatFitReport(report, args.values.get('posed')));
}

function jointsOf(path) {
  let j;
  try {
    j = JSON.parse(readFileSync(path, 'utf8'));
  } catch (e) {
    throw new InputError(`mpjpe: ${path}: ${e.code === 'ENOENT' ? 'no such file' : 'not JSON'}`);
  }
  return j?.pose?.joints ?? j?.joints ?? j;
}

async function mpjpeCommand(args) {
  const [a, b] = args.positional.slice(1);
  if (!a || !b) throw new InputError('mpjpe: give two pose files\n' + USAGE);
  const core = await loadChairfitNode();
  let v;
  try {
    v = core.mpjpe(jointsOf(a), jointsOf(b));
  } catch (e) {
    if (e instanceof ChairfitError) throw new InputError(`mpjpe: ${a} / ${b}: each file needs the 18 joints as {name: [x, y, z]}`);
    throw e;
  }
  if (args.flags.has('json')) process.stdout.write(JSON.stringify({ mpjpe_m: v }) + '\n');
  else process.stdout.write(`MPJPE ${(v * 1000).toFixed(1)} mm\n`);
}

function fitOptions(args) {
  const o = {};
  if (args.values.has('seat')) {
    const text = args.values.get('seat');
    o.seat = Number(text);
    if (!Number.isInteger(o.seat) || o.seat < 0) throw new InputError(`--seat must be a seat number from 0, not '${text}'`);
  }
  if (args.values.has('material')) o.material = args.values.get('material');
  if (args.values.has('optimizer')) o.optimizer = args.values.get('optimizer');  // checked by the core
  return o;
}

/** One line of a ranking: what a shopper compares. */
function rankRow(name, report) {
  const s = report.scores;
  const worst = s ? [...s.checklist].sort((a, b) => a.score - b.score)[0] : null;
  return {
    name, total: s ? s.total : null, verdict: s ? s.verdict : null,
    position: s ? s.position : null, pressure: s ? s.pressure : null, support: s ? s.support : null,
    seatPeak_kPa: report.pressure ? report.pressure.seatPeak_kPa : null,
    worstIssue: worst && worst.score < 20 ? worst.message : null,
  };
}

function printRanking(all, title, json, top = all.length) {
  all.sort((a, b) => (b.total ?? -1) - (a.total ?? -1));
  all.forEach((r, i) => { r.rank = i + 1; });
  const rows = all.slice(0, top);
  if (json) {
    process.stdout.write(JSON.stringify({ title, ranking: rows }) + '\n');
    return;
  }
  const out = [title];
  const w = Math.max(6, ...rows.map((r) => r.name.length));
  out.push(`  ${'#'.padStart(2)}  ${'name'.padEnd(w)}  total  verdict    position pressure support  main issue`);
  for (const r of rows) {
    const f = (v) => (v === null ? '   -' : v.toFixed(0).padStart(4));
    out.push(`  ${String(r.rank).padStart(2)}  ${r.name.padEnd(w)}  ${f(r.total)}   ${(r.verdict ?? '-').padEnd(9)}  ${f(r.position)}     ${f(r.pressure)}    ${f(r.support)}  ${r.worstIssue ?? ''}`);
  }
  process.stdout.write(out.join('\n') + '\n');
}

async function rankCommand(args) {
  const options = { ...fitOptions(args), ...scaleOptions(args, 'rank', { require: true }) };
  if (options.realSeatHeight_m !== undefined && !args.values.has('family') && args.positional.length > 2)
    throw new InputError('rank: --real-seat-height-cm is one chair\'s seat height: rank several chairs with --scale auto or --scale F');
  if (args.values.has('family')) {
    const chairFile = args.values.get('chair');
    if (!chairFile) throw new InputError('rank: --family needs --chair C.glb');
    let family;
    try {
      family = JSON.parse(readFileSync(args.values.get('family'), 'utf8'));
    } catch (e) {
      throw new InputError(`rank: ${args.values.get('family')}: ${e.code === 'ENOENT' ? 'no such file' : 'not JSON'}`);
    }
    const members = Array.isArray(family) ? family : family.members;
    if (!Array.isArray(members) || members.length === 0) throw new InputError(`rank: ${args.values.get('family')}: give a list of people`);
    const core = await loadChairfitWithBodies();
    const chair = await forCore(core, chairFile, readInput(chairFile), 'chair');
    const rows = [];
    for (const [i, m] of members.entries()) {
      const name = String(m.name ?? `person ${i + 1}`);
      let body;
      if (m.avatar) {
        const a = await forCore(core, m.avatar, readInput(m.avatar), 'avatar');
        body = { bytes: a.bytes, fileName: basename(m.avatar), externals: a.externals, stature_m: m.stature_cm ? m.stature_cm / 100 : 0 };
      } else {
        if (!['female', 'male'].includes(m.sex)) throw new InputError(`rank: ${name}: "sex" must be "female" or "male"`);
        const st = Number(m.stature_cm), ma = Number(m.mass_kg);
        if (!(st > 0) || !(ma > 0)) throw new InputError(`rank: ${name}: give "stature_cm" and "mass_kg" as positive numbers`);
        body = { params: { sex: m.sex, stature_m: st / 100, mass_kg: ma, ...(m.age ? { age_years: Number(m.age) } : {}) } };
      }
      const { report } = core.fitChair(chair.bytes, basename(chairFile), chair.externals, body, options);
      rows.push(rankRow(name, report));
    }
    printRanking(rows, `${chairFile} for ${rows.length} people`, args.flags.has('json'));
    return;
  }
  const chairs = args.positional.slice(1);
  if (chairs.length === 0) throw new InputError('rank: give the chairs to compare (or --chair C.glb --family family.json)');
  const { core, body, avatarFile } = await bodyFrom(args, 'rank');
  const rows = [];
  for (const file of chairs) {
    const chair = await forCore(core, file, readInput(file), 'chair');
    const { report } = core.fitChair(chair.bytes, basename(file), chair.externals, body, options);
    rows.push(rankRow(file, report));
  }
  let top = rows.length;
  if (args.values.has('top')) {
    top = Number(args.values.get('top'));
    if (!Number.isInteger(top) || top < 1) throw new InputError(`rank: --top must be a whole number from 1, not '${args.values.get('top')}'`);
  }
  printRanking(rows, `${rows.length} chairs for ${avatarFile ?? `${body.params.sex}, ${(body.params.stature_m * 100).toFixed(0)} cm, ${body.params.mass_kg} kg`}`,
    args.flags.has('json'), top);
}

async function kendallCommand(args) {
  const [a, b] = args.positional.slice(1);
  if (!a || !b) throw new InputError('kendall: give two rankings (chairfit rank --json outputs)');
  const read = (p) => {
    try {
      const j = JSON.parse(readFileSync(p, 'utf8'));
      if (!Array.isArray(j.ranking)) throw new Error();
      return new Map(j.ranking.map((r) => [basename(r.name), r.total]));
    } catch (e) {
      throw new InputError(`kendall: ${p}: ${e.code === 'ENOENT' ? 'no such file' : 'not a chairfit rank --json output'}`);
    }
  };
  const ra = read(a), rb = read(b);
  const names = [...ra.keys()].filter((n) => rb.has(n));
  if (names.length < 2) throw new InputError('kendall: the two rankings share fewer than two items');
  const core = await loadChairfitNode();
  const tau = core.kendallTau(names.map((n) => ra.get(n)), names.map((n) => rb.get(n)));
  if (args.flags.has('json')) process.stdout.write(JSON.stringify({ tau, items: names.length }) + '\n');
  else process.stdout.write(`Kendall's tau ${tau.toFixed(3)} over ${names.length} items\n`);
}

const COMMANDS = {
  chair: chairCommand, avatar: avatarCommand, fit: fitCommand, mpjpe: mpjpeCommand, rank: rankCommand,
  kendall: kendallCommand,
};

async function main() {
  const args = parseArgs(process.argv.slice(2));
  const command = args.positional[0];
  if (!command || args.flags.has('help')) {
    process.stdout.write(USAGE + '\n');
    return command || args.flags.has('help') ? 0 : 2;
  }
  const run = Object.hasOwn(COMMANDS, command) ? COMMANDS[command] : null;
  if (!run) throw new InputError(`unknown command '${command}'\n${USAGE}`);
  await run(args);
  return 0;
}

main().then(
  (code) => process.exit(code),
  (err) => {
    withScaleFlags(err);
    if (err instanceof InputError || err instanceof ChairfitError) {
      process.stderr.write(`chairfit: ${err.message.replace(/^chairfit (chair|avatar|body): /, '').split('\n')[0]}\n`);
      if (err instanceof InputError && err.message.includes('\n')) process.stderr.write(err.message.split('\n').slice(1).join('\n') + '\n');
      process.exit(2);
    }
    process.stderr.write(`chairfit: internal error: ${err && err.stack ? err.stack : err}\n`);
    process.exit(1);
  },
);
