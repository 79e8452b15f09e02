// The worker's scale fields (protocol ChairScaleChoice): analyseChair and fitChair requests with `scale`
// ("auto" or a factor) or `realSeatHeight_m` analyse and fit the chair at that scale and say so in the
// report; without them a suspect-scale chair is analysed as drawn with its warning. isWorkerRequest
// refuses fields of the wrong type.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadChairfitNode } from '../../wasm/js/node.js';
import { readBodyData } from './support/bodyData.js';
import type { Chairfit } from '../../wasm/js/chairfit.js';
import { handleAnalyseChair, handleFitChair, handleLoadBodyData } from '../../web/src/workerHandlers';
import { isWorkerRequest, type AnalyseChairRequest, type FitChairRequest } from '../../web/src/protocol';
import { unpackGlb, packGlb } from './support/glb.js';

let core: Chairfit;
let big: Uint8Array;
let seatHeight: number;

beforeAll(async () => {
  core = await loadChairfitNode();
  const dining = core.generateChair(core.defaultChairDesign('dining'), { labelled: false });
  seatHeight = dining.expected.seatHeight_m as number;
  const { json, bin } = unpackGlb(dining.glb);
  json.nodes.push({ scale: [1.5, 1.5, 1.5], children: json.scenes[0].nodes });
  json.scenes[0].nodes = [json.nodes.length - 1];
  big = packGlb(json, bin);
  const { pack, calibration } = readBodyData();
  handleLoadBodyData(core, { type: 'loadBodyData', id: 0, pack, calibration });
});

const analyse = (extra: Partial<AnalyseChairRequest>): AnalyseChairRequest =>
  ({ type: 'analyseChair', id: 1, bytes: big.slice(), fileName: 'big.glb', externals: {}, ...extra });

describe('scale in worker requests', () => {
  it('analyseChair without a scale: as drawn, with the warning', () => {
    const m = handleAnalyseChair(core, analyse({})).message;
    if (m.type !== 'result' || m.request !== 'analyseChair') throw new Error(JSON.stringify(m));
    expect(m.report.scale.from).toBe('as-drawn');
    expect(m.report.warnings.some((w) => w.code === 'suspectScale')).toBe(true);
  });

  it('analyseChair with realSeatHeight_m: the mesh and the report at that scale', () => {
    const m = handleAnalyseChair(core, analyse({ realSeatHeight_m: seatHeight })).message;
    if (m.type !== 'result' || m.request !== 'analyseChair') throw new Error(JSON.stringify(m));
    expect(m.report.scale.from).toBe('real-seat-height');
    expect(Math.abs(m.report.seats[0].designParameters.seatHeight_m - seatHeight)).toBeLessThan(0.005);
    let top = -Infinity;
    for (let i = 1; i < m.mesh.positions.length; i += 3) top = Math.max(top, m.mesh.positions[i]);
    expect(top).toBeCloseTo(m.report.size_m[1], 3);  // the mesh sent back is the scaled one
  });

  it('analyseChair with a bad factor: an error reply naming it', () => {
    const m = handleAnalyseChair(core, analyse({ scale: -2 })).message;
    expect(m.type).toBe('error');
    if (m.type === 'error') expect(m.message).toMatch(/scale factor/);
  });

  it('fitChair with scale "auto": fitted at the suggested factor', () => {
    const req: FitChairRequest = {
      type: 'fitChair', id: 2, bytes: big.slice(), fileName: 'big.glb', externals: {},
      body: { params: { sex: 'female', stature_m: 1.629, mass_kg: 67.8 } }, scale: 'auto',
    };
    const m = handleFitChair(core, req).message;
    if (m.type !== 'result' || m.request !== 'fitChair') throw new Error(JSON.stringify(m));
    expect(m.report.chair.scale.from).toBe('auto');
    expect(m.report.chair.scale.factor).toBeLessThan(0.75);
    expect(m.report.chair.warnings.some((w: { code: string }) => w.code === 'suspectScale')).toBe(false);
  });

  it('isWorkerRequest checks the fields\' types', () => {
    expect(isWorkerRequest(analyse({ scale: 'auto' }))).toBe(true);
    expect(isWorkerRequest(analyse({ scale: 0.66 }))).toBe(true);
    expect(isWorkerRequest({ ...analyse({}), scale: 'big' })).toBe(false);
    expect(isWorkerRequest({ ...analyse({}), realSeatHeight_m: '45' })).toBe(false);
  });
});
