// The worker protocol's request check (web/src/protocol.ts isWorkerRequest) and ownBuffer: well-formed
// requests of each kind pass; a fit with no body, a bad seat or an unknown type does not.
import { describe, expect, it } from 'vitest';
import { isWorkerRequest, ownBuffer, type FitChairRequest } from '../../web/src/protocol';

const params = { sex: 'female' as const, stature_m: 1.65, mass_kg: 62 };
const fitRequest = (id: number, bytes: Uint8Array, fileName = 'office.glb'): FitChairRequest =>
  ({ type: 'fitChair', id, bytes, fileName, externals: {}, body: { params } });

describe('isWorkerRequest', () => {
  it('knows a fit of a body from numbers, and refuses one without a body or with a negative seat', () => {
    expect(isWorkerRequest(fitRequest(1, new Uint8Array(4)))).toBe(true);
    expect(isWorkerRequest({ ...fitRequest(1, new Uint8Array(4)), seat: 2 })).toBe(true);
    expect(isWorkerRequest({ ...fitRequest(1, new Uint8Array(4)), seat: -1 })).toBe(false);
    expect(isWorkerRequest({ ...fitRequest(1, new Uint8Array(4)), body: {} })).toBe(false);
  });

  it('knows the other requests, and refuses an unknown type or a missing id', () => {
    expect(isWorkerRequest({ type: 'analyseChair', id: 2, bytes: new Uint8Array(4), fileName: 'a.glb', externals: {} })).toBe(true);
    expect(isWorkerRequest({ type: 'analyseChair', id: 2, bytes: [1, 2], fileName: 'a.glb', externals: {} })).toBe(false);
    expect(isWorkerRequest({ type: 'loadBodyData', id: 3, pack: new Uint8Array(4), calibration: {} })).toBe(true);
    expect(isWorkerRequest({ type: 'suggestDesign', id: 4, design: { kind: 'office' }, bodies: [] })).toBe(false);
    expect(isWorkerRequest({ type: 'nonsense', id: 3 })).toBe(false);
    expect(isWorkerRequest({ type: 'buildBody', params })).toBe(false);
  });
});

describe('ownBuffer', () => {
  it('keeps a view that owns its buffer and copies one into a larger buffer', () => {
    const whole = new Uint8Array(8);
    expect(ownBuffer(whole)).toBe(whole);
    const part = new Uint8Array(16).subarray(4, 12);
    const own = ownBuffer(part);
    expect(own).not.toBe(part);
    expect(own.byteLength).toBe(8);
    expect(own.buffer.byteLength).toBe(8);
  });
});
