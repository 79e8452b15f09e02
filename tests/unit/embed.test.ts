// The embed's parts in node: the body attribute read and checked; the fit handler and dispatcher with the
// real wasm core (a fit of a generated office chair: 18 joints, progress, junk and a Draco chair); the fit
// in words and the `score` event's detail (scores null unless the core reports them); EmbedCore against a
// fake worker (transfer lists, the body data sent once, progress, errors, a crash).
import { beforeAll, describe, expect, it } from 'vitest';
import { loadChairfitNode } from '../../wasm/js/node.js';
import type { Chairfit } from '../../wasm/js/chairfit.js';
import { readBodyData } from './support/bodyData.js';
import { compressGlb } from './support/compress.js';
import { CoreError } from '../../web/src/CoreClient';
import { parseBodyAttribute } from '../../web/src/embed/embedBody';
import { handleEmbedRequest, handleFitChair } from '../../web/src/embed/fitHandlers';
import { isEmbedRequest, isFitChairRequest, type EmbedRequest, type EmbedResponse, type FitChairRequest, type FitResultReport } from '../../web/src/embed/fitProtocol';
import { describeBody, describeFit, scoreDetail } from '../../web/src/embed/fitSummary';
import { EmbedCore, type EmbedWorkerLike } from '../../web/src/embed/EmbedCore';

const params = { sex: 'female' as const, stature_m: 1.65, mass_kg: 62 };
let core: Chairfit;
let officeGlb: Uint8Array;
let fit: FitResultReport;

const fitRequest = (id: number, bytes: Uint8Array, fileName = 'office.glb'): FitChairRequest =>
  ({ type: 'fitChair', id, bytes, fileName, externals: {}, body: { params } });

beforeAll(async () => {
  core = await loadChairfitNode();
  const { pack, calibration } = readBodyData();
  core.loadBodyData(pack, calibration);
  officeGlb = core.generateChair(core.defaultChairDesign('office')).glb;
});

describe('parseBodyAttribute', () => {
  it('reads the documented form and the optional age and measurements', () => {
    expect(parseBodyAttribute('{"sex":"female","stature_m":1.65,"mass_kg":62}')).toEqual({ ok: true, params });
    const r = parseBodyAttribute('{"sex":"male","stature_m":1.8,"mass_kg":80,"age_years":50,"poplitealHeight_m":0.45}');
    expect(r).toEqual({ ok: true, params: { sex: 'male', stature_m: 1.8, mass_kg: 80, age_years: 50, poplitealHeight_m: 0.45 } });
  });
  it('says what is wrong, in one sentence naming the field', () => {
    const msg = (t: string): string => { const r = parseBodyAttribute(t); if (r.ok) throw new Error('accepted'); return r.message; };
    expect(msg('{sex: female}')).toMatch(/not JSON/);
    expect(msg('[1]')).toMatch(/JSON object/);
    expect(msg('{"stature_m":1.7,"mass_kg":70}')).toMatch(/"sex"/);
    expect(msg('{"sex":"female","stature_m":165,"mass_kg":62}')).toMatch(/stature_m of 165.*between 1.2 and 2.2 metres/);
    expect(msg('{"sex":"female","stature_m":1.65}')).toMatch(/mass_kg/);
    expect(msg('{"sex":"female","stature_m":1.3,"mass_kg":190}')).toMatch(/BMI of 112.4/);
    expect(msg('{"sex":"female","stature_m":1.65,"mass_kg":62,"age_years":5}')).toMatch(/age_years/);
    expect(msg('{"sex":"female","stature_m":1.65,"mass_kg":62,"hipBreadthSitting_m":2}')).toMatch(/hipBreadthSitting_m/);
  });
});

describe('fitChair request', () => {
  it('is recognised, and the app\'s requests still are', () => {
    expect(isFitChairRequest(fitRequest(1, new Uint8Array(4)))).toBe(true);
    expect(isFitChairRequest({ ...fitRequest(1, new Uint8Array(4)), seat: -1 })).toBe(false);
    expect(isFitChairRequest({ ...fitRequest(1, new Uint8Array(4)), body: {} })).toBe(false);
    expect(isEmbedRequest({ type: 'analyseChair', id: 2, bytes: new Uint8Array(4), fileName: 'a.glb', externals: {} })).toBe(true);
    expect(isEmbedRequest({ type: 'nonsense', id: 3 })).toBe(false);
  });

  it('handleFitChair seats the body: 18 joints, the posed GLB and the chair mesh transferred', () => {
    const reply = handleFitChair(core, fitRequest(5, officeGlb.slice()));
    if (reply.message.type !== 'result') throw new Error(reply.message.message);
    const m = reply.message;
    expect(m.id).toBe(5);
    expect(Object.keys(m.report.pose.joints)).toHaveLength(18);
    expect(m.report.chair.seats.length).toBeGreaterThanOrEqual(1);
    expect(new TextDecoder().decode(m.glb.subarray(0, 4))).toBe('glTF');
    expect(m.chairMesh.indices.length % 3).toBe(0);
    expect(reply.transfer).toEqual([m.glb.buffer, m.chairMesh.positions.buffer, m.chairMesh.indices.buffer, m.chairMesh.parts.buffer]);
    fit = m.report;
  });

  it('handleEmbedRequest posts "fitting" then one result; junk is an error reply, not a throw', async () => {
    const posted: EmbedResponse[] = [];
    await handleEmbedRequest(core, fitRequest(6, officeGlb.slice()), (m) => posted.push(m));
    expect(posted.map((m) => (m.type === 'progress' ? m.stage : m.type))).toEqual(['fitting', 'result']);
    posted.length = 0;
    await handleEmbedRequest(Promise.resolve(core), fitRequest(7, new Uint8Array(64).fill(7), 'junk.glb'), (m) => posted.push(m));
    expect(posted.map((m) => (m.type === 'progress' ? m.stage : m.type))).toEqual(['loading-core', 'fitting', 'error']);
    const err = posted[2];
    if (err.type !== 'error') throw new Error('no error');
    expect(err.code).toBe('invalid-input');
    expect(err.message).toMatch(/junk\.glb/);
  });

  it('decompresses a Draco chair before the fit', async () => {
    const draco = await compressGlb(officeGlb, 'draco');
    const posted: EmbedResponse[] = [];
    await handleEmbedRequest(core, fitRequest(8, draco, 'office-draco.glb'), (m) => posted.push(m));
    expect(posted.map((m) => (m.type === 'progress' ? m.stage : m.type))).toEqual(['decompressing', 'fitting', 'result']);
  }, 60_000);

  it('hands the app\'s requests to the app\'s handlers', async () => {
    const posted: EmbedResponse[] = [];
    await handleEmbedRequest(core, { type: 'analyseChair', id: 9, bytes: officeGlb.slice(), fileName: 'office.glb', externals: {} }, (m) => posted.push(m));
    const last = posted[posted.length - 1];
    expect(last.type === 'result' && last.request === 'analyseChair').toBe(true);
    posted.length = 0;
    await handleEmbedRequest(core, { type: 'what', id: 10 }, (m) => posted.push(m));
    expect(posted).toEqual([{ type: 'error', id: 10, code: 'invalid-request', message: 'chairfit worker: unknown or malformed request' }]);
  });
});

describe('the fit in words and the score event', () => {
  it('compares the seat with the sitter and says what the body rests on', () => {
    const lines = describeFit(fit, 'metric');
    expect(lines.length).toBeGreaterThanOrEqual(4);
    expect(lines[0]).toMatch(/^The seat is \d+\.\d cm high at the front, (\d+\.\d cm (higher|lower) than|about the same as) the backs of your knees \(\d+\.\d cm seated\)\.$/);
    expect(lines.some((l) => /^Your feet (rest on the floor|rest on the footrest|do not rest flat on the floor)\.$/.test(l))).toBe(true);
    expect(lines.some((l) => /backrest/.test(l))).toBe(true);
    for (const l of lines) expect(l).not.toMatch(/undefined|NaN|null/);
    const imperial = describeFit(fit, 'imperial');
    expect(imperial[0]).toMatch(/^The seat is \d+\.\d in high/);
    expect(describeBody(params, 'metric')).toBe('a woman of 165.0 cm, 62.0 kg');
    expect(describeBody({ sex: 'male', stature_m: 1.8, mass_kg: 80 }, 'imperial')).toBe('a man of 5 ft 11 in, 176.4 lb');
  });

  it('the detail has the chair, the body, the 18-joint pose, and scores null without report.scores', () => {
    const { scores: _scores, ...unscored } = fit as typeof fit & { scores?: unknown };
    const d = scoreDetail(unscored as typeof fit, 'https://shop.test/catalogue/office.glb', params, ['x'], 12);
    expect(d.chair).toMatchObject({ url: 'https://shop.test/catalogue/office.glb', file: 'office.glb', seat: 0, seatCount: 1 });
    expect(d.chair.designParameters?.seatHeight_m).toBeGreaterThan(0.3);
    expect(d.body).toEqual({ sex: 'female', stature_m: expect.closeTo(1.65, 2), mass_kg: expect.closeTo(62, 1) });
    expect(Object.keys(d.pose.joints)).toHaveLength(18);
    expect(d.pose.support).toEqual(fit.pose.support);
    expect(d.scores).toBeNull();
    expect(JSON.stringify(JSON.parse(JSON.stringify(d)))).toBe(JSON.stringify(d));  // plain data: a page may store or post it
    const scores = { E: 0.3, verdict: 'good' };
    expect(scoreDetail({ ...fit, scores }, 'u', params, [], 0).scores).toBe(scores);
  });
});

/** A worker that records what it is sent; the test answers by hand. */
class FakeWorker implements EmbedWorkerLike {
  onmessage: ((event: MessageEvent<EmbedResponse>) => void) | null = null;
  onerror: ((event: ErrorEvent) => void) | null = null;
  readonly sent: { message: EmbedRequest; transfer: Transferable[] }[] = [];
  postMessage(message: EmbedRequest, transfer: Transferable[]): void { this.sent.push({ message, transfer }); }
  terminate(): void {}
  answer(message: EmbedResponse): void { this.onmessage?.({ data: message } as MessageEvent<EmbedResponse>); }
  last(): EmbedRequest { return this.sent[this.sent.length - 1].message; }
}
const tick = (): Promise<void> => new Promise((r) => setTimeout(r, 0));

describe('EmbedCore with a fake worker', () => {
  it('transfers the chair and its buffers, reports progress, resolves the fit', async () => {
    const w = new FakeWorker();
    const ec = new EmbedCore(w);
    const chair = new Uint8Array(32);
    const bin = new Uint8Array(8);
    const progress: string[] = [];
    const done = ec.fitChair(chair, 'c.gltf', params, { 'c.bin': bin }, (m) => progress.push(m));
    const req = w.last();
    if (req.type !== 'fitChair') throw new Error(req.type);
    expect(req.body).toEqual({ params });
    expect(w.sent[0].transfer).toEqual([chair.buffer, bin.buffer]);
    w.answer({ type: 'progress', id: req.id, stage: 'fitting', message: 'Seating…' });
    const mesh = { positions: new Float32Array(9), indices: new Uint32Array(3), parts: new Uint8Array(1) };
    w.answer({ type: 'result', request: 'fitChair', id: req.id, report: fit, glb: new Uint8Array(4), chairMesh: mesh, elapsed_ms: 9 });
    const r = await done;
    expect(r.chairMesh).toBe(mesh);
    expect(progress).toEqual(['Seating…']);
  });

  it('sends the body data once, even when asked twice at the same time', async () => {
    const w = new FakeWorker();
    const ec = new EmbedCore(w);
    let loads = 0;
    const load = async () => { loads++; return { pack: new Uint8Array(16), calibration: {} }; };
    const a = ec.ensureBodyData(load);
    const b = ec.ensureBodyData(load);
    await tick();
    expect(loads).toBe(1);
    const req = w.last();
    expect(req.type).toBe('loadBodyData');
    w.answer({ type: 'result', request: 'loadBodyData', id: req.id, elapsed_ms: 1 });
    await Promise.all([a, b]);
    await ec.ensureBodyData(load);
    expect(loads).toBe(1);
    expect(w.sent).toHaveLength(1);
  });

  it('a failed body data load is tried again next time', async () => {
    const w = new FakeWorker();
    const ec = new EmbedCore(w);
    let loads = 0;
    const failing = async (): Promise<never> => { loads++; throw new CoreError('body-data', 'HTTP 404'); };
    await expect(ec.ensureBodyData(failing)).rejects.toThrow('HTTP 404');
    await expect(ec.ensureBodyData(failing)).rejects.toThrow('HTTP 404');
    expect(loads).toBe(2);
  });

  it('errors reject with the worker\'s code; a crash rejects everything, now and later', async () => {
    const w = new FakeWorker();
    const ec = new EmbedCore(w);
    const a = ec.analyseChair(new Uint8Array(4), 'a.glb');
    w.answer({ type: 'error', id: w.last().id, code: 'no-seat', message: 'chairfit chair: a.glb: nothing to sit on' });
    const e = await a.catch((x: unknown) => x);
    expect(e).toBeInstanceOf(CoreError);
    expect((e as CoreError).code).toBe('no-seat');
    const b = ec.analyseChair(new Uint8Array(4), 'b.glb');
    w.onerror?.({ message: 'boom', preventDefault() {} } as ErrorEvent);
    await expect(b).rejects.toMatchObject({ code: 'worker-failed' });
    await expect(ec.analyseChair(new Uint8Array(4), 'c.glb')).rejects.toMatchObject({ code: 'worker-failed' });
  });
});
