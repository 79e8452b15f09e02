// CoreClient against fake workers: requests and their transfer lists, progress, errors, cancelling
// (terminate + respawn, pending promises rejected with "cancelled", the body data sent again, late answers
// of the old worker ignored), AbortSignal, a crashing worker; the body data loaded once for the page
// (ensureBodyData), the page's one client, and requests sent again after a cancel. Then through the real
// handlers and the real wasm core in an in-process "worker" that answers asynchronously, as a Worker would.
import { beforeAll, describe, expect, it } from 'vitest';
import { CoreClient, CoreError, isCancelled, resendWhenCancelled, type WorkerLike } from '../../web/src/CoreClient';
import type { WorkerRequest, WorkerResponse } from '../../web/src/protocol';
import { loadChairfitNode } from '../../wasm/js/node.js';
import type { Chairfit } from '../../wasm/js/chairfit.js';
import { readBodyData } from './support/bodyData.js';
import { InProcessWorker } from './support/InProcessWorker';

/** A worker that records what it is sent; the test answers by hand. */
class FakeWorker implements WorkerLike {
  onmessage: ((event: MessageEvent<WorkerResponse>) => void) | null = null;
  onerror: ((event: ErrorEvent) => void) | null = null;
  readonly sent: { message: WorkerRequest; transfer: Transferable[] }[] = [];
  terminated = false;
  postMessage(message: WorkerRequest, transfer: Transferable[]): void {
    if (this.terminated) throw new Error('posted to a terminated worker');
    this.sent.push({ message, transfer });
  }
  terminate(): void { this.terminated = true; }
  answer(message: WorkerResponse): void { this.onmessage?.({ data: message } as MessageEvent<WorkerResponse>); }
  crash(text: string): void { this.onerror?.({ message: text, preventDefault() {} } as ErrorEvent); }
  last(): WorkerRequest { return this.sent[this.sent.length - 1].message; }
}

function fakeClient(): { client: CoreClient; workers: FakeWorker[] } {
  const workers: FakeWorker[] = [];
  const client = new CoreClient(() => { const w = new FakeWorker(); workers.push(w); return w; });
  return { client, workers };
}

const tick = (): Promise<void> => new Promise((r) => setTimeout(r, 0));
const glbBytes = (): Uint8Array => new TextEncoder().encode('glTF....');
const report = { source: 'parametric', joints: {}, anthropometry: { stature_m: 1.7 }, rig: { mappedFrom: null, unmapped: [] }, parts: {}, vertices: 1, triangles: 1, warnings: [] };
const params = { sex: 'male' as const, stature_m: 1.7, mass_kg: 70 };

describe('CoreClient with a fake worker', () => {
  it('sends analyseChair with its buffers in the transfer list, copying a view into a larger buffer', async () => {
    const { client, workers } = fakeClient();
    const big = new Uint8Array(64);
    const view = big.subarray(8, 40);
    const bin = new Uint8Array(16);
    const progress: string[] = [];
    const done = client.analyseChair(view, 'chair.gltf', { 'chair.bin': bin }, { onProgress: (p) => progress.push(p.stage) });
    const { message, transfer } = workers[0].sent[0];
    if (message.type !== 'analyseChair') throw new Error(message.type);
    expect(message.bytes.byteLength).toBe(32);
    expect(message.bytes.buffer).not.toBe(big.buffer);
    expect(transfer).toEqual([message.bytes.buffer, bin.buffer]);
    workers[0].answer({ type: 'progress', id: message.id, stage: 'analysing', message: 'Analysing…' });
    const mesh = { positions: new Float32Array(9), indices: new Uint32Array(3), parts: new Uint8Array(1) };
    workers[0].answer({ type: 'result', request: 'analyseChair', id: message.id, report: { seats: [] } as never, mesh, elapsed_ms: 5 });
    const r = await done;
    expect(r.mesh).toBe(mesh);
    expect(progress).toEqual(['analysing']);
  });

  it('buildBody and importAvatar resolve with the report and GLB; errors reject as CoreError with the code', async () => {
    const { client, workers } = fakeClient();
    const w = workers[0];
    const built = client.buildBody(params);
    const req = w.last();
    expect(req).toMatchObject({ type: 'buildBody', params });
    expect(w.sent[0].transfer).toEqual([]);
    const glb = glbBytes();
    w.answer({ type: 'result', request: 'buildBody', id: req.id, report: report as never, glb, elapsed_ms: 3 });
    expect((await built).glb).toBe(glb);

    const file = new Uint8Array(10);
    const imported = client.importAvatar(file, 'scan.obj', {}, 1.6);
    const imp = w.last();
    expect(imp).toMatchObject({ type: 'importAvatar', fileName: 'scan.obj', stature_m: 1.6 });
    expect(w.sent[1].transfer).toEqual([file.buffer]);
    w.answer({ type: 'error', id: imp.id, code: 'invalid-input', message: 'chairfit avatar: scan.obj: the file has no triangles' });
    const err = await imported.catch((e: unknown) => e);
    expect(err).toBeInstanceOf(CoreError);
    expect((err as CoreError).code).toBe('invalid-input');
    expect(isCancelled(err)).toBe(false);
  });

  it('fitChair sends the chair and the avatar file with their buffers in the transfer list, and the seat', async () => {
    const { client, workers } = fakeClient();
    const chair = new Uint8Array(12);
    const bin = new Uint8Array(4);
    const avatar = new Uint8Array(64).subarray(8, 24);
    const done = client.fitChair({ bytes: chair, fileName: 'sofa.gltf', externals: { 'sofa.bin': bin } },
      { bytes: avatar, fileName: 'me.glb', externals: {}, stature_m: 1.7 }, { seat: 1 });
    const { message, transfer } = workers[0].sent[0];
    if (message.type !== 'fitChair' || !('bytes' in message.body)) throw new Error(message.type);
    expect(message).toMatchObject({ fileName: 'sofa.gltf', seat: 1, body: { fileName: 'me.glb', stature_m: 1.7 } });
    expect(message.body.bytes.byteLength).toBe(16);
    expect(transfer).toEqual([chair.buffer, bin.buffer, message.body.bytes.buffer]);
    const chairMesh = { positions: new Float32Array(9), indices: new Uint32Array(3), parts: new Uint8Array(1) };
    const glb = glbBytes();
    workers[0].answer({ type: 'result', request: 'fitChair', id: message.id, report: { pose: {} } as never, glb, chairMesh, elapsed_ms: 9 });
    const r = await done;
    expect(r.glb).toBe(glb);
    expect(r.chairMesh).toBe(chairMesh);
    // A body from numbers sends nothing but the chair; no seat given, none sent.
    void client.fitChair({ bytes: new Uint8Array(4), fileName: 'c.glb' }, { params });
    const second = workers[0].sent[1];
    expect(second.message).toMatchObject({ type: 'fitChair', body: { params } });
    expect('seat' in second.message).toBe(false);
    expect(second.transfer).toHaveLength(1);
  });

  it('refuses a result of the wrong kind', async () => {
    const { client, workers } = fakeClient();
    const built = client.buildBody(params);
    workers[0].answer({ type: 'result', request: 'loadBodyData', id: workers[0].last().id, elapsed_ms: 1 });
    await expect(built).rejects.toMatchObject({ code: 'internal' });
  });

  it('cancel() terminates the worker, rejects every pending request with "cancelled" and starts a new worker', async () => {
    const { client, workers } = fakeClient();
    const a = client.buildBody(params);
    const b = client.analyseChair(new Uint8Array(8), 'chair.glb');
    const oldIds = workers[0].sent.map((s) => s.message.id);
    expect(client.pendingCount).toBe(2);
    expect(client.cancel()).toBe(2);
    const [ea, eb] = await Promise.all([a.catch((e: unknown) => e), b.catch((e: unknown) => e)]);
    for (const e of [ea, eb]) {
      expect(e).toBeInstanceOf(CoreError);
      expect((e as CoreError).code).toBe('cancelled');
      expect(isCancelled(e)).toBe(true);
    }
    expect(workers).toHaveLength(2);
    expect(workers[0].terminated).toBe(true);
    expect(workers[0].onmessage).toBeNull();  // a late answer from the old worker goes nowhere
    expect(client.workersStarted).toBe(2);
    expect(client.pendingCount).toBe(0);

    // New requests go to the new worker, with ids never used before; a stale id is ignored.
    const c = client.buildBody(params);
    const req = workers[1].last();
    expect(oldIds).not.toContain(req.id);
    workers[1].answer({ type: 'result', request: 'buildBody', id: oldIds[0], report: report as never, glb: glbBytes(), elapsed_ms: 1 });
    expect(client.pendingCount).toBe(1);
    workers[1].answer({ type: 'result', request: 'buildBody', id: req.id, report: report as never, glb: glbBytes(), elapsed_ms: 1 });
    await expect(c).resolves.toMatchObject({ elapsed_ms: 1 });
    expect(client.cancel()).toBe(0);  // nothing in flight: still a fresh worker, nothing rejected
  });

  it('sends the body data again to the worker started after a cancel; loadBodyData resolves once a worker has it', async () => {
    const { client, workers } = fakeClient();
    const pack = new Uint8Array([1, 2, 3]);
    let loaded = false;
    const load = client.loadBodyData(pack, '{"sexes":{}}').then(() => { loaded = true; });
    expect(workers[0].last()).toMatchObject({ type: 'loadBodyData', pack, calibration: '{"sexes":{}}' });
    expect(workers[0].sent[0].transfer).toEqual([]);  // copied, not transferred: the client keeps it
    client.cancel();
    expect(workers[1].sent.map((s) => s.message.type)).toEqual(['loadBodyData']);
    await Promise.resolve();
    expect(loaded).toBe(false);
    workers[1].answer({ type: 'result', request: 'loadBodyData', id: workers[1].last().id, elapsed_ms: 1 });
    await load;
    expect(loaded).toBe(true);
    // ...and after each later cancel too, before any new request.
    client.cancel();
    const built = client.buildBody(params);
    expect(workers[2].sent.map((s) => s.message.type)).toEqual(['loadBodyData', 'buildBody']);
    client.cancel();
    await expect(built).rejects.toMatchObject({ code: 'cancelled' });
  });

  it('an aborted AbortSignal cancels its request; an already aborted one sends nothing', async () => {
    const { client, workers } = fakeClient();
    const ctrl = new AbortController();
    const p = client.buildBody(params, { signal: ctrl.signal });
    ctrl.abort();
    await expect(p).rejects.toMatchObject({ code: 'cancelled' });
    expect(workers).toHaveLength(2);
    const sentBefore = workers[1].sent.length;
    await expect(client.buildBody(params, { signal: ctrl.signal })).rejects.toMatchObject({ code: 'cancelled' });
    expect(workers[1].sent.length).toBe(sentBefore);
    // Aborting after the answer changes nothing.
    const ctrl2 = new AbortController();
    const q = client.buildBody(params, { signal: ctrl2.signal });
    workers[1].answer({ type: 'result', request: 'buildBody', id: workers[1].last().id, report: report as never, glb: glbBytes(), elapsed_ms: 1 });
    await q;
    ctrl2.abort();
    expect(workers).toHaveLength(2);
  });

  it('a worker that crashes rejects what waits with "worker-failed" and is replaced; one that never starts is not retried forever', async () => {
    const { client, workers } = fakeClient();
    const first = client.buildBody(params);
    workers[0].answer({ type: 'progress', id: workers[0].last().id, stage: 'building-body', message: '' });
    workers[0].crash('out of memory');
    await expect(first).rejects.toMatchObject({ code: 'worker-failed', message: expect.stringContaining('out of memory') });
    expect(workers).toHaveLength(2);
    // The replacement fails before answering anything, and so does the next: then the client gives up.
    workers[1].crash('script failed to load');
    expect(workers).toHaveLength(3);
    workers[2].crash('script failed to load');
    expect(workers).toHaveLength(3);
    await expect(client.buildBody(params)).rejects.toMatchObject({ code: 'worker-failed' });
  });

  it('fitChair of a .gltf from numbers transfers the chair and its buffer, reports progress, resolves with the mesh', async () => {
    const { client, workers } = fakeClient();
    const chair = new Uint8Array(32);
    const bin = new Uint8Array(8);
    const progress: string[] = [];
    const done = client.fitChair({ bytes: chair, fileName: 'c.gltf', externals: { 'c.bin': bin } }, { params }, { onProgress: (p) => progress.push(p.message) });
    const req = workers[0].last();
    if (req.type !== 'fitChair') throw new Error(req.type);
    expect(req.body).toEqual({ params });
    expect(workers[0].sent[0].transfer).toEqual([chair.buffer, bin.buffer]);
    workers[0].answer({ type: 'progress', id: req.id, stage: 'fitting', message: 'Seating…' });
    const mesh = { positions: new Float32Array(9), indices: new Uint32Array(3), parts: new Uint8Array(1) };
    workers[0].answer({ type: 'result', request: 'fitChair', id: req.id, report: { pose: {} } as never, glb: new Uint8Array(4), chairMesh: mesh, elapsed_ms: 9 });
    const r = await done;
    expect(r.chairMesh).toBe(mesh);
    expect(r.pressure).toBeNull();
    expect(progress).toEqual(['Seating…']);
  });

  it('ensureBodyData loads the body data once, even when asked twice at the same time', async () => {
    const { client, workers } = fakeClient();
    let loads = 0;
    const load = async () => { loads++; return { pack: new Uint8Array(16), calibration: {} }; };
    const a = client.ensureBodyData(load);
    const b = client.ensureBodyData(load);
    await tick();
    expect(loads).toBe(1);
    const req = workers[0].last();
    expect(req.type).toBe('loadBodyData');
    workers[0].answer({ type: 'result', request: 'loadBodyData', id: req.id, elapsed_ms: 1 });
    await Promise.all([a, b]);
    await client.ensureBodyData(load);
    expect(loads).toBe(1);
    expect(workers[0].sent).toHaveLength(1);
    // After a cancel the new worker gets the data again; ensureBodyData then waits for that copy.
    client.cancel();
    let ready = false;
    const again = client.ensureBodyData(load).then(() => { ready = true; });
    await tick();
    expect(ready).toBe(false);
    expect(loads).toBe(1);
    workers[1].answer({ type: 'result', request: 'loadBodyData', id: workers[1].last().id, elapsed_ms: 1 });
    await again;
  });

  it('ensureBodyData: a failed load (the fetch, or the worker refusing the data) is tried again next time', async () => {
    const { client, workers } = fakeClient();
    let loads = 0;
    const failing = async (): Promise<never> => { loads++; throw new CoreError('body-data', 'HTTP 404'); };
    await expect(client.ensureBodyData(failing)).rejects.toThrow('HTTP 404');
    await expect(client.ensureBodyData(failing)).rejects.toThrow('HTTP 404');
    expect(loads).toBe(2);
    const junk = async () => { loads++; return { pack: new Uint8Array(4), calibration: {} }; };
    const refused = client.ensureBodyData(junk);
    await tick();
    workers[0].answer({ type: 'error', id: workers[0].last().id, code: 'invalid-input', message: 'chairfit body: the body pack is not one' });
    await expect(refused).rejects.toMatchObject({ code: 'invalid-input' });
    void client.ensureBodyData(junk);
    await tick();
    expect(loads).toBe(4);
  });

  it('resendWhenCancelled asks again after a cancel while still wanted, and not otherwise', async () => {
    const { client, workers } = fakeClient();
    let wanted = true;
    const built = resendWhenCancelled(() => client.buildBody(params), () => wanted);
    client.cancel();
    await tick();
    expect(workers).toHaveLength(2);
    expect(workers[1].last().type).toBe('buildBody');
    workers[1].answer({ type: 'result', request: 'buildBody', id: workers[1].last().id, report: report as never, glb: glbBytes(), elapsed_ms: 1 });
    await expect(built).resolves.toMatchObject({ elapsed_ms: 1 });
    const dropped = resendWhenCancelled(() => client.buildBody(params), () => wanted);
    wanted = false;
    client.cancel();
    await expect(dropped).rejects.toMatchObject({ code: 'cancelled' });
    // Other errors are not sent again.
    const bad = resendWhenCancelled(() => client.buildBody(params), () => true);
    workers[2].answer({ type: 'error', id: workers[2].last().id, code: 'invalid-input', message: 'no' });
    await expect(bad).rejects.toMatchObject({ code: 'invalid-input' });
    expect(workers[2].sent).toHaveLength(1);
  });

  it('shared() is one client for the whole page', () => {
    const started: number[] = [];
    const g = globalThis as { Worker?: unknown };
    const had = g.Worker;
    g.Worker = class { constructor() { started.push(1); } postMessage(): void {} terminate(): void {} };
    try {
      const a = CoreClient.shared();
      expect(CoreClient.shared()).toBe(a);
      expect(started).toHaveLength(1);
      a.dispose();
    } finally {
      g.Worker = had;
      delete (globalThis as Record<symbol, unknown>)[Symbol.for('chairfit.CoreClient')];
    }
  });

  it('dispose() rejects pending requests with "disposed"', async () => {
    const { client, workers } = fakeClient();
    const p = client.buildBody(params);
    client.dispose();
    await expect(p).rejects.toMatchObject({ code: 'disposed' });
    expect(workers[0].terminated).toBe(true);
  });
});

// ---- the real handlers and core behind the client ----

describe('CoreClient through the real handlers', () => {
  let cores: Promise<Chairfit>[];
  beforeAll(() => { cores = []; });
  const client = (): CoreClient => new CoreClient(() => {
    const core = loadChairfitNode() as Promise<Chairfit>;  // each worker has its own wasm instance, as in the browser
    cores.push(core);
    return new InProcessWorker(core);
  });

  it('loads the body data, builds a body, cancels a build in flight and builds again on the new worker', async () => {
    const c = client();
    const { pack, calibration } = readBodyData();
    await c.loadBodyData(pack, calibration);
    const stages: string[] = [];
    const body = await c.buildBody({ sex: 'female', stature_m: 1.6, mass_kg: 55 }, { onProgress: (p) => stages.push(p.stage) });
    expect(body.report.anthropometry.stature_m).toBeCloseTo(1.6, 3);
    expect(stages).toContain('building-body');

    const inFlight = c.buildBody({ sex: 'male', stature_m: 1.9, mass_kg: 90 });
    c.cancel();
    await expect(inFlight).rejects.toMatchObject({ code: 'cancelled' });
    // The new worker got the body data again without being asked: buildBody works straight away.
    const again = await c.buildBody({ sex: 'male', stature_m: 1.9, mass_kg: 90 });
    expect(again.report.anthropometry.stature_m).toBeCloseTo(1.9, 3);
    expect(c.workersStarted).toBe(2);
    c.dispose();
  });
});
