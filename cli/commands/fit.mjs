// chairfit fit: sit a body on a chair (paper Sec 5.2), deform the seat under it (Sec 5.3) and rate the
// chair for it (Sec 5.4).
import { Session } from '../../lib/session.js';
import { formatFitReport } from '../format.mjs';
import { BODY_OPTIONS, FIT_OPTIONS, SCALE_OPTIONS, bodyRequestFrom, fitOptionsFrom, scaleOptionsFrom, printJson, writeOutput } from '../common.mjs';
import { UsageError } from '../args.mjs';
import { SEAT_HEIGHT_RANGE_OPTION, seatHeightRangeFrom } from '../adjustable.mjs';

export default {
  name: 'fit',
  order: 3,
  summary: 'sit the body on the chair, deform the seat and rate the chair (paper Sec 5.2-5.4)',
  usage: [
    'fit --chair C.glb (--avatar A.glb [--stature-cm N] | --sex S --stature-cm N --mass-kg N [--age N]) [--seat i]',
    '    [--material M] [--optimizer hill-climbing|pattern-search] [--seat-height-range-cm LO-HI] [--posed out.glb]',
    '    [--scale auto|F | --real-seat-height-cm N] [--units metric|imperial]',
    '    [--pressure-map p.json] [--json]',
  ],
  options: {
    chair: { type: 'string', value: 'FILE', help: 'the chair (.glb or .gltf)' },
    avatar: { type: 'string', value: 'FILE', help: 'your own avatar file instead of a body from numbers' },
    ...BODY_OPTIONS,
    ...FIT_OPTIONS,
    ...SEAT_HEIGHT_RANGE_OPTION,
    ...SCALE_OPTIONS,
    posed: { type: 'string', value: 'FILE.glb', help: 'write the seated, skinned body as GLB' },
    'pressure-map': { type: 'string', value: 'FILE.json', help: 'write kPa per chair vertex and per body vertex' },
    json: { type: 'boolean', help: 'one JSON object on stdout instead of text' },
  },
  async run({ values }) {
    if (values.chair === undefined) throw new UsageError('fit: give --chair C.glb (see chairfit fit --help)');
    const request = { chair: values.chair, ...bodyRequestFrom(values, 'fit'), options: { ...fitOptionsFrom(values, 'fit'), ...scaleOptionsFrom(values, 'fit', { require: true }) } };
    const range = seatHeightRangeFrom(values, 'fit');
    if (range) request.options.seatHeightRange_m = range;
    const t0 = performance.now();
    const { report, pressureMap, glb } = await new Session().fitRequest(request,
      { pressureMap: values['pressure-map'] !== undefined, posed: values.posed !== undefined });
    if (values['pressure-map'] !== undefined) {
      if (!pressureMap) throw new UsageError(`fit: ${values.chair}: no pressure map: the seat was not deformed`);
      writeOutput(values['pressure-map'], JSON.stringify(pressureMap));
    }
    report.timings_ms.cli = Math.round((performance.now() - t0) * 100) / 100;
    if (values.posed !== undefined) writeOutput(values.posed, glb);
    if (values.json) printJson(report);
    else process.stdout.write(formatFitReport(report, values.posed));
  },
};
