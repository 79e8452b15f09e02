// chairfit kendall A.json B.json: Kendall's tau between two rankings (`chairfit rank --json` outputs).
import { basename } from 'node:path';
import { Session } from '../../lib/session.js';
import { readJsonFile } from '../../lib/json-files.js';
import { printJson } from '../common.mjs';
import { UsageError } from '../args.mjs';

export default {
  name: 'kendall',
  order: 11,
  summary: "Kendall's tau between two rankings (chairfit rank --json outputs; the paper's measure)",
  usage: ['kendall A.json B.json [--json]'],
  positionals: { max: 2 },
  options: {
    json: { type: 'boolean', help: 'print {"tau", "items"} instead of text' },
  },
  async run({ values, positionals }) {
    const [a, b] = positionals;
    if (!a || !b) throw new UsageError('kendall: give two rankings (chairfit rank --json outputs)');
    const read = (p) => {
      const j = readJsonFile(p, 'kendall', 'not a chairfit rank --json output');
      if (!Array.isArray(j?.ranking)) throw new UsageError(`kendall: ${p}: not a chairfit rank --json output`);
      return new Map(j.ranking.map((r) => [basename(String(r.name)), r.total]));
    };
    const ra = read(a), rb = read(b);
    const names = [...ra.keys()].filter((n) => rb.has(n));
    if (names.length < 2) throw new UsageError('kendall: the two rankings share fewer than two items');
    const core = await new Session().core({ bodies: false });
    const tau = core.kendallTau(names.map((n) => ra.get(n)), names.map((n) => rb.get(n)));
    if (values.json) printJson({ tau, items: names.length });
    else process.stdout.write(`Kendall's tau ${tau.toFixed(3)} over ${names.length} items\n`);
  },
};
