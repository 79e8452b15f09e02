// chairfit avatar: a body from your numbers (and measurements), or your own avatar file measured.
import { Session } from '../../lib/session.js';
import { formatAvatarReport } from '../format.mjs';
import { BODY_OPTIONS, bodyParamsFrom, numberOption, printJson, writeOutput } from '../common.mjs';

export default {
  name: 'avatar',
  order: 2,
  summary: 'a body from your numbers, or your own avatar file (rigged glTF, or a scan rigged from its shape)',
  usage: [
    'avatar --sex female|male --stature-cm N --mass-kg N [--age N] [measurements] [-o body.glb] [--json]',
    'avatar FILE.glb|.gltf|.obj|.ply [--stature-cm N] [-o body.glb] [--json]',
  ],
  positionals: { max: 1 },
  options: {
    ...BODY_OPTIONS,
    out: { type: 'string', short: 'o', value: 'FILE.glb', help: 'write the skinned body (18 joints) as GLB' },
    json: { type: 'boolean', help: 'one JSON object on stdout instead of text' },
  },
  async run({ values, positionals }) {
    const session = new Session();
    const file = positionals[0];
    const { report, glb } = file
      ? await session.importAvatar(file, numberOption(values, 'stature-cm', { command: 'avatar', scale: 0.01 }) ?? 0)
      : await session.buildBody(bodyParamsFrom(values, 'avatar', 'a model file'));
    if (values.out !== undefined) writeOutput(values.out, glb);
    if (values.json) printJson(report);
    else process.stdout.write(formatAvatarReport(report, values.out));
  },
};
