// chairfit furniture FILE: name the kind of one piece of furniture (chair, stool, bench, sofa, chaise, desk,
// table, bed, cabinet, shelf or unknown), say why, find its front and measure it (paper Sec 6.4).
import { Session } from '../../lib/session.js';
import { printJson } from '../common.mjs';
import { UsageError } from '../args.mjs';

/** --scale auto|F as the core's {scale} ({} as drawn). */
function furnitureScaleFrom(values) {
  if (values.scale === undefined) return {};
  if (values.scale === 'auto') return { scale: 'auto' };
  const f = Number(values.scale);
  if (values.scale.trim() === '' || !Number.isFinite(f) || f <= 0) throw new UsageError(`furniture: --scale must be auto or a positive number, not '${values.scale}'`);
  return { scale: f };
}

const cm = (m) => (typeof m === 'number' ? `${(m * 100).toFixed(0)} cm` : 'not told');

/** The report as a few lines of text. */
function formatFurnitureReport(r) {
  const p = r.parameters ?? {};
  const lines = [`${r.file}: ${r.kind}`, `  because: ${r.evidence.join('; ')}`, `  front: faces ${JSON.stringify(r.forward)}`];
  if (r.kind === 'desk' || r.kind === 'table') {
    lines.push(`  top: ${cm(p.topHeight_m)} high, ${cm(p.topThickness_m)} thick, ${cm(p.topWidth_m)} x ${cm(p.topDepth_m)}`);
    lines.push(`  knee space: ${cm(p.kneeClearanceHeight_m)} high, ${cm(p.kneeClearanceDepth_m)} deep, ${cm(p.kneeClearanceWidth_m)} wide`);
    if (p.kneeBlockedBy?.length) lines.push(`  bounded by: ${p.kneeBlockedBy.join('; ')}`);
  } else if (r.kind === 'bed') {
    lines.push(`  mattress: top ${cm(p.mattressTopHeight_m)} high, ${cm(p.length_m)} x ${cm(p.width_m)}, ${cm(p.mattressThickness_m)} thick`);
    lines.push(`  head end: ${p.headEnd ? JSON.stringify(p.headEnd) : 'not told'}`);
  } else if (r.kind === 'cabinet' || r.kind === 'shelf') {
    lines.push(`  top: ${cm(p.topHeight_m)} high; shelves at ${(p.shelfHeights_m ?? []).map(cm).join(', ') || 'none found'}`);
    for (const h of p.handles ?? []) lines.push(`  handle at ${cm(h.height_m)}${h.opens ? ` (opens ${h.opens})` : ''}`);
  } else if (r.seats) {
    for (const [i, s] of r.seats.entries()) lines.push(`  seat ${i}: ${cm(s.designParameters.seatHeight_m)} high, ${cm(s.designParameters.seatWidth_m)} wide`);
  }
  for (const w of r.warnings ?? []) lines.push(`  warning: ${w.message}${w.suggestedFactor ? ` (try --scale ${w.suggestedFactor} or --scale auto)` : ''}`);
  return lines.join('\n') + '\n';
}

export default {
  name: 'furniture',
  order: 1,
  summary: 'name a piece of furniture (desk, table, bed, cabinet, seating ...) and measure it (paper Sec 6.4)',
  usage: ['furniture FILE.glb|FILE.gltf [--scale auto|F] [--json]'],
  positionals: { max: 1 },
  options: {
    scale: { type: 'string', value: 'auto|F', help: 'the model\'s scale: auto (the factor the analysis suggests) or a factor F (every position times F)' },
    json: { type: 'boolean', help: 'one JSON object on stdout instead of text' },
  },
  async run({ values, positionals }) {
    const file = positionals[0];
    if (!file) throw new UsageError('furniture: no file given');
    const report = await new Session().analyseFurniture(file, furnitureScaleFrom(values));
    if (values.json) printJson(report);
    else process.stdout.write(formatFurnitureReport(report));
  },
};
