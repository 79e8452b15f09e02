// chairfit mpjpe A.json B.json: the mean per-joint position error (paper eq. 8) between two poses.
import { Session } from '../../lib/session.js';
import { readJsonFile } from '../../lib/json-files.js';
import { printJson } from '../common.mjs';
import { UsageError } from '../args.mjs';
import { ChairfitError } from '../../lib/errors.js';

export default {
  name: 'mpjpe',
  order: 10,
  summary: "mean per-joint position error (paper eq. 8) between two poses: fit JSON files, or {joint: [x, y, z]} maps",
  usage: ['mpjpe A.json B.json [--json]'],
  positionals: { max: 2 },
  options: {
    json: { type: 'boolean', help: 'print {"mpjpe_m"} instead of text' },
  },
  async run({ values, positionals }) {
    const [a, b] = positionals;
    if (!a || !b) throw new UsageError('mpjpe: give two pose files');
    const joints = (p) => {
      const j = readJsonFile(p, 'mpjpe');
      return j?.pose?.joints ?? j?.joints ?? j;
    };
    const ja = joints(a), jb = joints(b);
    const core = await new Session().core({ bodies: false });
    let v;
    try {
      v = core.mpjpe(ja, jb);
    } catch (e) {
      if (e instanceof ChairfitError) throw new UsageError(`mpjpe: ${a} / ${b}: each file needs the 18 joints as {name: [x, y, z]}`);
      throw e;
    }
    if (values.json) printJson({ mpjpe_m: v });
    else process.stdout.write(`MPJPE ${(v * 1000).toFixed(1)} mm\n`);
  },
};
