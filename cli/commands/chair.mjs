// chairfit chair FILE: find the seats, back and arms of a chair and measure its design parameters.
import { Session } from '../../lib/session.js';
import { formatChairReport } from '../format.mjs';
import { SCALE_OPTIONS, printJson, scaleOptionsFrom } from '../common.mjs';
import { UsageError } from '../args.mjs';

export default {
  name: 'chair',
  order: 1,
  summary: 'find seats, back, arms; measure the design parameters (paper Sec 5.1)',
  usage: ['chair FILE.glb|FILE.gltf [--scale auto|F | --real-seat-height-cm N] [--json]'],
  positionals: { max: 1 },
  options: {
    ...SCALE_OPTIONS,
    json: { type: 'boolean', help: 'one JSON object on stdout instead of text' },
  },
  async run({ values, positionals }) {
    const file = positionals[0];
    if (!file) throw new UsageError('chair: no file given');
    const session = new Session();
    const report = await session.analyse(file, scaleOptionsFrom(values, 'chair'));
    if (values.json) printJson(report);
    else process.stdout.write(formatChairReport(report));
  },
};
