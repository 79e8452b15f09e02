// The worker's handlers with the real wasm core, in node: a generated chair gives a result with a usable
// mesh and a report; a malformed file gives an error reply (no throw); handleRequest posts progress and
// exactly one final message per request.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadChairfitNode } from '../../wasm/js/node.js';
import type { Chairfit } from '../../wasm/js/chairfit.js';
import { handleAnalyseChair, handleRequest } from '../../web/src/workerHandlers';
import type { AnalyseChairRequest, WorkerResponse } from '../../web/src/protocol';
import { compressGlb, corruptDraco } from './support/compress.js';

let core: Chairfit;
let officeGlb: Uint8Array;
let expected: Record<string, unknown>;

/** Deterministic junk (xorshift32, seed logged in the test name). */
function junk(n: number, seed: number): Uint8Array {
  const out = new Uint8Array(n);
  let s = seed >>> 0;
  for (let i = 0; i < n; i++) {
    s ^= s << 13; s >>>= 0; s ^= s >>> 17; s ^= s << 5; s >>>= 0;
    out[i] = s & 0xff;
  }
  return out;
}

function request(id: number, bytes: Uint8Array, fileName: string): AnalyseChairRequest {
  return { type: 'analyseChair', id, bytes, fileName, externals: {} };
}

beforeAll(async () => {
  core = await loadChairfitNode();
  const generated = core.generateChair(core.defaultChairDesign('office'));
  officeGlb = generated.glb;
  expected = generated.expected;
});

describe('handleAnalyseChair', () => {
  it('returns a result with a report and a part-labelled mesh for a generated office chair', () => {
    const reply = handleAnalyseChair(core, request(7, officeGlb.slice(), 'office.glb'));
    expect(reply.message.type).toBe('result');
    if (reply.message.type !== 'result') return;
    const { report, mesh, id, elapsed_ms } = reply.message;
    expect(id).toBe(7);
    expect(elapsed_ms).toBeGreaterThanOrEqual(0);

    expect(mesh.positions).toBeInstanceOf(Float32Array);
    expect(mesh.indices).toBeInstanceOf(Uint32Array);
    expect(mesh.parts).toBeInstanceOf(Uint8Array);
    const vertices = mesh.positions.length / 3;
    const triangles = mesh.indices.length / 3;
    expect(Number.isInteger(vertices) && vertices > 0).toBe(true);
    expect(Number.isInteger(triangles) && triangles > 0).toBe(true);
    expect(mesh.parts.length).toBe(triangles);
    expect(Math.max(...mesh.indices)).toBeLessThan(vertices);
    expect(Math.max(...mesh.parts)).toBeLessThan(7);
    const codes = new Set(mesh.parts);
    expect(codes.has(1)).toBe(true);  // seat
    expect(codes.has(2)).toBe(true);  // back

    expect(report.seats.length).toBeGreaterThanOrEqual(1);
    const p = report.seats[0].designParameters;
    for (const k of ['seatHeight_m', 'seatWidth_m', 'seatDepth_m', 'seatAngle_deg', 'seatToBackAngle_deg'] as const) {
      expect(Number.isFinite(p[k]), k).toBe(true);
    }
    expect(p.seatHeight_m).toBeGreaterThan(0.2);
    expect(p.seatHeight_m).toBeLessThan(0.8);
    if (typeof expected.seatHeight_m === 'number') expect(Math.abs(p.seatHeight_m - expected.seatHeight_m)).toBeLessThan(0.03);
    expect(['extras', 'OMI_seat', 'names', 'auto']).toContain(report.labelsFrom);
    expect(Array.isArray(report.warnings)).toBe(true);
    expect(report.forward).toHaveLength(3);

    // The three mesh buffers are transferred, each owned by its own array.
    expect(reply.transfer).toHaveLength(3);
    expect(new Set(reply.transfer).size).toBe(3);
    for (const a of [mesh.positions, mesh.indices, mesh.parts]) {
      expect(reply.transfer).toContain(a.buffer);
      expect(a.byteOffset).toBe(0);
      expect(a.byteLength).toBe(a.buffer.byteLength);
    }
    // ...and the message survives a structured clone with that transfer list (as postMessage does it).
    const cloned = structuredClone(reply.message, { transfer: reply.transfer });
    expect(cloned.type).toBe('result');
  });

  it('returns an error reply, not a throw, for 100 bytes of junk (seed 12345)', () => {
    const reply = handleAnalyseChair(core, request(8, junk(100, 12345), 'broken.glb'));
    expect(reply.transfer).toEqual([]);
    expect(reply.message.type).toBe('error');
    if (reply.message.type !== 'error') return;
    expect(reply.message.id).toBe(8);
    expect(reply.message.code).toMatch(/^[a-z-]+$/);
    expect(reply.message.message).toContain('broken.glb');
    expect(reply.message.message.length).toBeGreaterThan(20);
  });

  it('returns an error reply for an empty file', () => {
    const reply = handleAnalyseChair(core, request(9, new Uint8Array(0), 'empty.glb'));
    expect(reply.message.type).toBe('error');
  });

  it('accepts a view into a larger buffer', () => {
    const big = new Uint8Array(officeGlb.length + 16);
    big.set(officeGlb, 8);
    const reply = handleAnalyseChair(core, request(10, big.subarray(8, 8 + officeGlb.length), 'office.glb'));
    expect(reply.message.type).toBe('result');
  });
});

describe('handleRequest', () => {
  const collect = () => {
    const posted: WorkerResponse[] = [];
    return { posted, post: (m: WorkerResponse) => { posted.push(m); } };
  };

  it('posts progress and then one result, waiting for a core still loading', async () => {
    const { posted, post } = collect();
    await handleRequest(Promise.resolve(core), request(1, officeGlb.slice(), 'office.glb'), post);
    expect(posted.map((m) => m.type)).toEqual(['progress', 'progress', 'result']);
    expect(posted.every((m) => m.id === 1)).toBe(true);
  });

  it('posts an error with the request id for a malformed file', async () => {
    const { posted, post } = collect();
    await handleRequest(core, request(2, junk(100, 99), 'broken.glb'), post);
    const last = posted[posted.length - 1];
    expect(last).toMatchObject({ type: 'error', id: 2 });
    expect(posted.filter((m) => m.type !== 'progress')).toHaveLength(1);
  });

  it('reports a core that failed to load', async () => {
    const { posted, post } = collect();
    const failed = Promise.reject(new Error('wasm fetch failed'));
    await handleRequest(failed, request(3, officeGlb.slice(), 'office.glb'), post);
    expect(posted[posted.length - 1]).toMatchObject({ type: 'error', id: 3, code: 'core-load-failed' });
  });

  it('rejects a message that is not a request', async () => {
    const { posted, post } = collect();
    await handleRequest(core, { type: 'nonsense', id: 4 }, post);
    expect(posted).toEqual([expect.objectContaining({ type: 'error', id: 4, code: 'invalid-request' })]);
  });
});

describe('handleRequest with compressed chairs', () => {
  const collect = () => {
    const posted: WorkerResponse[] = [];
    return { posted, post: (m: WorkerResponse) => { posted.push(m); } };
  };

  it('decompresses a Draco chair before the core and answers like for the plain one', async () => {
    const plain = collect();
    await handleRequest(core, request(20, officeGlb.slice(), 'office.glb'), plain.post);
    const draco = new Uint8Array(await compressGlb(officeGlb, 'draco'));
    const { posted, post } = collect();
    await handleRequest(core, request(21, draco, 'office-draco.glb'), post);
    expect(posted.map((m) => m.type === 'progress' ? m.stage : m.type)).toEqual(['decompressing', 'analysing', 'result']);
    const a = plain.posted[plain.posted.length - 1];
    const b = posted[posted.length - 1];
    if (a.type !== 'result' || b.type !== 'result') throw new Error('expected two results');
    expect(b.report.seatCount).toBe(a.report.seatCount);
    expect(Math.abs(b.report.seats[0].designParameters.seatHeight_m - a.report.seats[0].designParameters.seatHeight_m)).toBeLessThan(0.005);
    expect(b.mesh.indices.length).toBe(a.mesh.indices.length);
  });

  it('posts one error naming the file for corrupt Draco data', async () => {
    const bad = corruptDraco(new Uint8Array(await compressGlb(officeGlb, 'draco')));
    const { posted, post } = collect();
    await handleRequest(core, request(22, bad, 'bad-draco.glb'), post);
    expect(posted.filter((m) => m.type !== 'progress')).toEqual([
      expect.objectContaining({ type: 'error', id: 22, code: 'invalid-input', message: expect.stringMatching(/^chairfit chair: bad-draco\.glb: .*Draco.*corrupt/) }),
    ]);
  });
});
