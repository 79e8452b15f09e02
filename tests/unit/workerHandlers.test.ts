// The worker's handlers with the real wasm core, in node: a generated chair gives a result with a usable
// mesh and a report; a malformed file gives an error reply (no throw); handleRequest posts progress and
// exactly one final message per request. Bodies: the body data loads, buildBody gives a transferable GLB
// and its report, importAvatar reads a rigged GLB and a normalised scan (with the stature), and refuses junk.
// Designer: defaultChairDesign, generateChair (a labelled GLB that measures as designed, an invalid design
// named) and suggestDesign (scores per body, the changes), also through CoreClient with a cancel.
import { beforeAll, describe, expect, it } from 'vitest';
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { loadChairfitNode } from '../../wasm/js/node.js';
import { readBodyData } from './support/bodyData.js';
import type { Chairfit } from '../../wasm/js/chairfit.js';
import {
  handleAnalyseChair, handleBuildBody, handleDefaultChairDesign, handleFitChair, handleGenerateChair, handleImportAvatar, handleLoadBodyData, handleRequest,
  handleSuggestDesign,
} from '../../web/src/workerHandlers';
import type { AnalyseChairRequest, FitChairRequest, SuggestDesignRequest, WorkerResponse } from '../../web/src/protocol';
import { CoreClient, CoreError } from '../../web/src/CoreClient';
import { InProcessWorker } from './support/InProcessWorker';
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
    if (reply.message.type !== 'result' || reply.message.request !== 'analyseChair') throw new Error('not a chair result');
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
    expect(posted).toEqual([{ type: 'error', id: 4, code: 'invalid-request', message: 'chairfit worker: unknown or malformed request' }]);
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
    if (a.type !== 'result' || b.type !== 'result' || a.request !== 'analyseChair' || b.request !== 'analyseChair') throw new Error('expected two chair results');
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
// ---- bodies: loadBodyData, buildBody, importAvatar ----

describe('body handlers', () => {
  let bodyCore: Chairfit;
  let pack: Uint8Array;
  let calibration: string;
  const femaleParams = { sex: 'female' as const, stature_m: 1.63, mass_kg: 68, age_years: 40 };

  beforeAll(async () => {
    bodyCore = await loadChairfitNode();  // a core of its own: the body data is per module instance
    ({ pack, calibration } = readBodyData());
  });

  it('buildBody before loadBodyData is an error reply that says the data is missing', () => {
    const reply = handleBuildBody(bodyCore, { type: 'buildBody', id: 20, params: femaleParams });
    expect(reply.message).toMatchObject({ type: 'error', id: 20, code: 'invalid-input' });
    if (reply.message.type === 'error') expect(reply.message.message).toMatch(/not loaded/);
  });

  it('loadBodyData refuses a pack that is junk (seed 777), then accepts the real pack and calibration', () => {
    const bad = handleLoadBodyData(bodyCore, { type: 'loadBodyData', id: 21, pack: junk(4096, 777), calibration });
    expect(bad.message).toMatchObject({ type: 'error', id: 21 });
    const good = handleLoadBodyData(bodyCore, { type: 'loadBodyData', id: 22, pack, calibration: JSON.parse(calibration) });
    expect(good.message).toMatchObject({ type: 'result', request: 'loadBodyData', id: 22 });
    expect(good.transfer).toEqual([]);
  });

  it('buildBody returns the report and a transferable skinned GLB of the asked stature and mass', () => {
    const reply = handleBuildBody(bodyCore, { type: 'buildBody', id: 23, params: femaleParams });
    if (reply.message.type !== 'result' || reply.message.request !== 'buildBody') throw new Error(JSON.stringify(reply.message));
    const { report, glb } = reply.message;
    expect(report.source).toBe('parametric');
    expect(report.anthropometry.stature_m).toBeCloseTo(1.63, 3);
    expect(report.anthropometry.mass_kg).toBeCloseTo(68, 0);
    expect(Object.keys(report.joints)).toHaveLength(18);
    expect(new TextDecoder().decode(glb.subarray(0, 4))).toBe('glTF');
    expect(reply.transfer).toEqual([glb.buffer]);
    expect(glb.byteOffset).toBe(0);
    expect(glb.byteLength).toBe(glb.buffer.byteLength);
    const cloned = structuredClone(reply.message, { transfer: reply.transfer });
    expect(cloned.type).toBe('result');
    expect(glb.byteLength).toBe(0);  // transferred away
  });

  it('buildBody honours a measurement the user gives (popliteal height 45 cm)', () => {
    const plain = handleBuildBody(bodyCore, { type: 'buildBody', id: 24, params: femaleParams }).message;
    const given = handleBuildBody(bodyCore, { type: 'buildBody', id: 25, params: { ...femaleParams, poplitealHeight_m: 0.45 } }).message;
    if (plain.type !== 'result' || plain.request !== 'buildBody' || given.type !== 'result' || given.request !== 'buildBody') throw new Error('no body');
    const err = (r: typeof plain) => Math.abs(Number(r.report.anthropometry.poplitealHeight_m) - 0.45);
    expect(err(given)).toBeLessThan(err(plain));
  });

  it('buildBody turns impossible numbers into an error reply naming the problem', () => {
    const cases: [Record<string, unknown>, RegExp][] = [
      [{ ...femaleParams, stature_m: 0.5 }, /stature/],
      [{ ...femaleParams, stature_m: 1.5, mass_kg: 200 }, /BMI/],
      [{ ...femaleParams, age_years: 5 }, /age/],
      [{ stature_m: 1.7, mass_kg: 70 }, /sex/],
    ];
    for (const [params, pattern] of cases) {
      const reply = handleBuildBody(bodyCore, { type: 'buildBody', id: 26, params: params as never });
      expect(reply.message.type, JSON.stringify(params)).toBe('error');
      if (reply.message.type === 'error') expect(reply.message.message).toMatch(pattern);
    }
  });

  it('importAvatar reads the built body back as a rigged avatar of the same stature', () => {
    const built = handleBuildBody(bodyCore, { type: 'buildBody', id: 27, params: { sex: 'male', stature_m: 1.8, mass_kg: 80 } }).message;
    if (built.type !== 'result' || built.request !== 'buildBody') throw new Error('no body');
    const reply = handleImportAvatar(bodyCore, { type: 'importAvatar', id: 28, bytes: built.glb, fileName: 'me.glb', externals: {}, stature_m: 0 });
    if (reply.message.type !== 'result' || reply.message.request !== 'importAvatar') throw new Error(JSON.stringify(reply.message));
    expect(reply.message.report.source).toBe('rigged');
    expect(reply.message.report.anthropometry.stature_m).toBeCloseTo(1.8, 2);
    expect(reply.transfer).toEqual([reply.message.glb.buffer]);
  });

  it('importAvatar: a scan normalised to height 1 needs the stature, and gets it from stature_m', async () => {
    const built = handleBuildBody(bodyCore, { type: 'buildBody', id: 29, params: { sex: 'female', stature_m: 1.6, mass_kg: 60 } }).message;
    if (built.type !== 'result' || built.request !== 'buildBody') throw new Error('no body');
    const obj = await objOf(built.glb, 1 / 1.6);
    const without = handleImportAvatar(bodyCore, { type: 'importAvatar', id: 30, bytes: obj.slice(), fileName: 'scan.obj', externals: {}, stature_m: 0 });
    expect(without.message).toMatchObject({ type: 'error', id: 30 });
    if (without.message.type === 'error') expect(without.message.message).toMatch(/normalised to height 1: give your stature/);
    const withStature = handleImportAvatar(bodyCore, { type: 'importAvatar', id: 31, bytes: obj, fileName: 'scan.obj', externals: {}, stature_m: 1.72 });
    if (withStature.message.type !== 'result' || withStature.message.request !== 'importAvatar') throw new Error(JSON.stringify(withStature.message));
    expect(withStature.message.report.source).toBe('scan');
    expect(withStature.message.report.anthropometry.stature_m).toBeCloseTo(1.72, 2);
  });

  it('importAvatar returns an error reply naming the file for junk (seed 4242), a chair and an empty file', () => {
    const chair = core.generateChair(core.defaultChairDesign('dining')).glb;
    const cases: [string, Uint8Array, RegExp][] = [
      ['broken.glb', junk(300, 4242), /broken\.glb/],
      ['chair.glb', chair, /standing person|person/],
      ['empty.ply', new Uint8Array(0), /empty/],
    ];
    for (const [fileName, bytes, pattern] of cases) {
      const reply = handleImportAvatar(bodyCore, { type: 'importAvatar', id: 32, bytes, fileName, externals: {}, stature_m: 0 });
      expect(reply.transfer).toEqual([]);
      expect(reply.message.type, fileName).toBe('error');
      if (reply.message.type === 'error') {
        expect(reply.message.message).toContain(fileName);
        expect(reply.message.message).toMatch(pattern);
      }
    }
  });

  it('handleRequest dispatches buildBody: a building-body progress line, then one result', async () => {
    const posted: WorkerResponse[] = [];
    await handleRequest(bodyCore, { type: 'buildBody', id: 33, params: femaleParams }, (m) => { posted.push(m); });
    expect(posted.map((m) => m.type)).toEqual(['progress', 'result']);
    expect(posted[0]).toMatchObject({ stage: 'building-body' });
    expect(posted[1]).toMatchObject({ request: 'buildBody', id: 33 });
  });

  it('handleRequest refuses malformed body requests as invalid-request', async () => {
    for (const bad of [
      { type: 'buildBody', id: 34 },
      { type: 'importAvatar', id: 35, bytes: 'not bytes', fileName: 'a.glb', externals: {}, stature_m: 0 },
      { type: 'importAvatar', id: 36, bytes: new Uint8Array(4), fileName: 'a.glb', externals: {} },
      { type: 'loadBodyData', id: 37, pack: new Uint8Array(4) },
      { type: 'analyseChair', id: 38, bytes: new Uint8Array(4), fileName: 'a.glb', externals: { 'a.bin': 'text' } },
    ]) {
      const posted: WorkerResponse[] = [];
      await handleRequest(bodyCore, bad, (m) => { posted.push(m); });
      expect(posted, JSON.stringify(bad)).toEqual([expect.objectContaining({ type: 'error', id: bad.id, code: 'invalid-request' })]);
    }
  });
});

// ---- fits: fitChair ----

describe('fit handler', () => {
  let fitCore: Chairfit;
  /** the mean man (ANSUR II): the app's default body */
  const man = { sex: 'male' as const, stature_m: 1.756, mass_kg: 85.5 };
  const fit = (id: number, bytes: Uint8Array, fileName: string, body: FitChairRequest['body'], seat?: number): FitChairRequest =>
    ({ type: 'fitChair', id, bytes, fileName, externals: {}, body, ...(seat !== undefined ? { seat } : {}) });

  beforeAll(async () => {
    fitCore = await loadChairfitNode();
    const { pack, calibration } = readBodyData();
    fitCore.loadBodyData(pack, calibration);
  });

  it('seats a body from numbers on a generated office chair: converged, 18 joints, the GLB and mesh transferred', async () => {
    const reply = handleFitChair(fitCore, fit(40, officeGlb.slice(), 'office.glb', { params: man }));
    if (reply.message.type !== 'result' || reply.message.request !== 'fitChair') throw new Error(JSON.stringify(reply.message));
    const { report, glb, chairMesh, id } = reply.message;
    expect(id).toBe(40);
    expect(report.pose.converged).toBe(true);
    expect(Object.keys(report.pose.joints)).toHaveLength(18);
    expect(report.avatar.source).toBe('parametric');
    expect(report.avatar.anthropometry.stature_m).toBeCloseTo(1.756, 3);
    expect(report.pose.contacts_m2['buttocks-seat']).toBeGreaterThan(0);
    expect(report.chair.seats.length).toBe(1);
    expect(new TextDecoder().decode(glb.subarray(0, 4))).toBe('glTF');
    expect(chairMesh.parts.length).toBe(chairMesh.indices.length / 3);
    // The GLB, the chair's three arrays, and the pressure per chair and per body vertex (the seat deforms).
    expect(reply.message.type === 'result' && reply.message.request === 'fitChair' && reply.message.pressure).toBeTruthy();
    expect(reply.transfer).toHaveLength(6);
    for (const a of [glb, chairMesh.positions, chairMesh.indices, chairMesh.parts]) {
      expect(reply.transfer).toContain(a.buffer);
      expect(a.byteLength).toBe(a.buffer.byteLength);
    }
    // The GLB loads as a SkinnedMesh already seated: its pelvis bone is where the report puts the pelvis,
    // and the skinned body is over the seat.
    const gltf = await new GLTFLoader().parseAsync(glb.buffer.slice(0) as ArrayBuffer, '');
    gltf.scene.updateMatrixWorld(true);
    let skinned: THREE.SkinnedMesh | null = null;
    gltf.scene.traverse((o) => { if ((o as THREE.SkinnedMesh).isSkinnedMesh) skinned = o as THREE.SkinnedMesh; });
    if (!skinned) throw new Error('no skinned mesh');
    const mesh: THREE.SkinnedMesh = skinned;
    expect(mesh.skeleton.bones).toHaveLength(18);
    const pelvis = mesh.skeleton.bones.find((b) => b.name === 'pelvis');
    const at = pelvis!.getWorldPosition(new THREE.Vector3());
    const want = report.pose.joints.pelvis;
    expect(at.distanceTo(new THREE.Vector3(...want))).toBeLessThan(0.002);
    const box = new THREE.Box3();
    const v = new THREE.Vector3();
    for (let i = 0; i < mesh.geometry.attributes.position.count; i += 7) box.expandByPoint(mesh.getVertexPosition(i, v));
    const seat = report.chair.seats[0];
    expect(Math.abs((box.min.x + box.max.x) / 2 - seat.centre[0])).toBeLessThan(0.05);
    expect(box.max.y - box.min.y).toBeLessThan(1.5);  // seated, not standing (1.76 m)
    const cloned = structuredClone(reply.message, { transfer: reply.transfer });
    expect(cloned.type).toBe('result');
  });

  it('a bad chair gives one error reply naming the file, after the fitting progress line', async () => {
    const posted: WorkerResponse[] = [];
    await handleRequest(fitCore, fit(41, junk(200, 31337), 'broken.glb', { params: man }), (m) => { posted.push(m); });
    expect(posted.map((m) => m.type === 'progress' ? m.stage : m.type)).toEqual(['fitting', 'error']);
    expect(posted[1]).toMatchObject({ type: 'error', id: 41, code: 'invalid-input', message: expect.stringMatching(/^chairfit fit: broken\.glb: /) });
    // ...and with the core still loading, "loading-core" first (64 bytes of 7s: junk named .glb).
    posted.length = 0;
    await handleRequest(Promise.resolve(fitCore), fit(52, new Uint8Array(64).fill(7), 'junk.glb', { params: man }), (m) => { posted.push(m); });
    expect(posted.map((m) => m.type === 'progress' ? m.stage : m.type)).toEqual(['loading-core', 'fitting', 'error']);
    expect(posted[2]).toMatchObject({ type: 'error', id: 52, code: 'invalid-input', message: expect.stringMatching(/junk\.glb/) });
  });

  it('an unreadable avatar file is one error naming the avatar; a rigged one is seated', () => {
    const bad = handleFitChair(fitCore, fit(42, officeGlb.slice(), 'office.glb', { bytes: junk(300, 4242), fileName: 'me.glb', externals: {}, stature_m: 0 }));
    expect(bad.transfer).toEqual([]);
    expect(bad.message).toMatchObject({ type: 'error', id: 42, message: expect.stringMatching(/^chairfit fit: me\.glb: /) });
    const built = handleBuildBody(fitCore, { type: 'buildBody', id: 43, params: man }).message;
    if (built.type !== 'result' || built.request !== 'buildBody') throw new Error('no body');
    const good = handleFitChair(fitCore, fit(44, officeGlb.slice(), 'office.glb', { bytes: built.glb, fileName: 'me.glb', externals: {}, stature_m: 0 }));
    if (good.message.type !== 'result' || good.message.request !== 'fitChair') throw new Error(JSON.stringify(good.message));
    expect(good.message.report.avatar.source).toBe('rigged');
    expect(good.message.report.pose.converged).toBe(true);
  });

  it('numbers the body model cannot make, and a seat the chair lacks, are error replies', () => {
    const tall = handleFitChair(fitCore, fit(45, officeGlb.slice(), 'office.glb', { params: { ...man, stature_m: 0.5 } }));
    expect(tall.message).toMatchObject({ type: 'error', id: 45, message: expect.stringMatching(/stature/) });
    const seat = handleFitChair(fitCore, fit(46, officeGlb.slice(), 'office.glb', { params: man }, 3));
    expect(seat.message).toMatchObject({ type: 'error', id: 46, message: expect.stringMatching(/seat 3 does not exist/) });
  });

  it('sits on the chosen seat of a sofa', () => {
    const sofa = fitCore.generateChair(fitCore.defaultChairDesign('sofa3')).glb;
    const reply = handleFitChair(fitCore, fit(47, sofa, 'sofa3.glb', { params: man }, 2));
    if (reply.message.type !== 'result' || reply.message.request !== 'fitChair') throw new Error(JSON.stringify(reply.message));
    const { pose, chair } = reply.message.report;
    expect(pose.seat).toBe(2);
    expect(Math.abs(pose.joints.pelvis[0] - chair.seats[2].centre[0])).toBeLessThan(0.05);
  });

  it('handleRequest refuses malformed fit requests as invalid-request', async () => {
    for (const bad of [
      { type: 'fitChair', id: 48, bytes: officeGlb, fileName: 'office.glb', externals: {} },
      { type: 'fitChair', id: 49, bytes: officeGlb, fileName: 'office.glb', externals: {}, body: { bytes: 'x', fileName: 'a.glb', externals: {}, stature_m: 0 } },
      { type: 'fitChair', id: 50, bytes: officeGlb, fileName: 'office.glb', externals: {}, body: { params: man }, seat: -1 },
    ]) {
      const posted: WorkerResponse[] = [];
      await handleRequest(fitCore, bad, (m) => { posted.push(m); });
      expect(posted, JSON.stringify(bad.id)).toEqual([expect.objectContaining({ type: 'error', id: bad.id, code: 'invalid-request' })]);
    }
  });

  it('decompresses a Draco chair before the fit', async () => {
    const draco = new Uint8Array(await compressGlb(officeGlb, 'draco'));
    const posted: WorkerResponse[] = [];
    await handleRequest(fitCore, fit(51, draco, 'office-draco.glb', { params: man }), (m) => { posted.push(m); });
    expect(posted.map((m) => m.type === 'progress' ? m.stage : m.type)).toEqual(['decompressing', 'fitting', 'result']);
    const last = posted[2];
    if (last.type !== 'result' || last.request !== 'fitChair') throw new Error('no fit');
    expect(last.report.pose.converged).toBe(true);
  });

  it('through CoreClient: a fit in flight that is cancelled rejects with "cancelled"; the next fit works', async () => {
    const client = new CoreClient(() => new InProcessWorker(loadChairfitNode() as Promise<Chairfit>));
    const { pack, calibration } = readBodyData();
    await client.loadBodyData(pack, calibration);
    const stages: string[] = [];
    const inFlight = client.fitChair({ bytes: officeGlb.slice(), fileName: 'office.glb' }, { params: man }, { onProgress: (p) => stages.push(p.stage) });
    await new Promise((r) => setTimeout(r, 5));
    expect(client.cancel()).toBe(1);
    const err = await inFlight.catch((e: unknown) => e);
    expect(err).toBeInstanceOf(CoreError);
    expect((err as CoreError).code).toBe('cancelled');
    const again = await client.fitChair({ bytes: officeGlb.slice(), fileName: 'office.glb' }, { params: man }, { onProgress: (p) => stages.push(p.stage) });
    expect(again.report.pose.converged).toBe(true);
    expect(Object.keys(again.report.pose.joints)).toHaveLength(18);
    expect(stages).toContain('fitting');
    expect(client.workersStarted).toBe(2);
    client.dispose();
  });
});

// ---- designer: defaultChairDesign, generateChair, suggestDesign ----

describe('design handlers', () => {
  let designCore: Chairfit;
  const man = { sex: 'male' as const, stature_m: 1.756, mass_kg: 85.5 };
  const woman = { sex: 'female' as const, stature_m: 1.62, mass_kg: 62 };
  const suggest = (id: number, bodies: SuggestDesignRequest['bodies'], maxEvaluations?: number): SuggestDesignRequest =>
    ({ type: 'suggestDesign', id, design: designCore.defaultChairDesign('office'), bodies, ...(maxEvaluations ? { maxEvaluations } : {}) });

  beforeAll(async () => {
    designCore = await loadChairfitNode();
    const { pack, calibration } = readBodyData();
    designCore.loadBodyData(pack, calibration);
  });

  it('defaultChairDesign: every field of a kind; an unknown kind is an error reply', () => {
    const reply = handleDefaultChairDesign(designCore, { type: 'defaultChairDesign', id: 60, kind: 'office' });
    if (reply.message.type !== 'result' || reply.message.request !== 'defaultChairDesign') throw new Error(JSON.stringify(reply.message));
    const d = reply.message.design;
    expect(d.kind).toBe('office');
    for (const k of ['seatHeight_m', 'seatDepth_m', 'seatWidth_m', 'seatAngle_deg', 'seatToBackAngle_deg', 'backrestTop_m', 'lumbarHeight_m', 'armrestHeight_m'] as const) {
      expect(Number.isFinite(d[k]), k).toBe(true);
    }
    expect(typeof d.material).toBe('string');
    const bad = handleDefaultChairDesign(designCore, { type: 'defaultChairDesign', id: 61, kind: 'throne' });
    expect(bad.message).toMatchObject({ type: 'error', id: 61, code: 'invalid-input', message: expect.stringMatching(/throne/) });
  });

  it('generateChair: a labelled GLB (transferred) that measures as designed; an invalid design says which value', () => {
    const design = { ...designCore.defaultChairDesign('office'), seatHeight_m: 0.41 };
    const reply = handleGenerateChair(designCore, { type: 'generateChair', id: 62, design });
    if (reply.message.type !== 'result' || reply.message.request !== 'generateChair') throw new Error(JSON.stringify(reply.message));
    const { glb, design: made, expected: want, triangles } = reply.message;
    expect(new TextDecoder().decode(glb.subarray(0, 4))).toBe('glTF');
    expect(reply.transfer).toEqual([glb.buffer]);
    expect(glb.byteLength).toBe(glb.buffer.byteLength);
    expect(made.seatHeight_m).toBeCloseTo(0.41, 5);
    expect(want.seatHeight_m).toBeCloseTo(0.41, 5);
    expect(triangles).toBeGreaterThan(100);
    const analysed = handleAnalyseChair(designCore, request(63, glb.slice(), 'design.glb'));
    if (analysed.message.type !== 'result' || analysed.message.request !== 'analyseChair') throw new Error('not analysed');
    expect(analysed.message.report.labelsFrom).toBe('extras');
    expect(analysed.message.report.seats[0].designParameters.seatHeight_m).toBeCloseTo(0.41, 2);

    const low = handleGenerateChair(designCore, { type: 'generateChair', id: 64, design: { ...design, seatHeight_m: 0.05 } });
    expect(low.transfer).toEqual([]);
    expect(low.message).toMatchObject({ type: 'error', id: 64, code: 'invalid-input', message: expect.stringMatching(/^chairfit generator: .*seatHeight_m/) });
  });

  it('suggestDesign: start and best with a score per body, at most the evaluations asked, the changes as lines', () => {
    const reply = handleSuggestDesign(designCore, suggest(65, [man, woman], 3));
    if (reply.message.type !== 'result' || reply.message.request !== 'suggestDesign') throw new Error(JSON.stringify(reply.message));
    const s = reply.message.suggestion;
    expect(s.evaluations).toBeGreaterThanOrEqual(1);
    expect(s.evaluations).toBeLessThanOrEqual(3);
    expect(s.start.scores).toHaveLength(2);
    expect(s.best.scores).toHaveLength(2);
    for (const x of [...s.start.scores, ...s.best.scores]) expect(x >= 0 && x <= 100).toBe(true);
    expect(s.best.meanScore).toBeGreaterThanOrEqual(s.start.meanScore);
    expect(s.best.design.kind).toBe('office');
    for (const line of s.changed) expect(line).toMatch(/^\w+ -?[\d.]+ -> -?[\d.]+$/);
    expect(s.history).toHaveLength(s.evaluations);
  });

  it('suggestDesign without the body data, or with a bad body, is an error reply', async () => {
    const bare = await loadChairfitNode();
    const noData = handleSuggestDesign(bare, suggest(66, [man], 1));
    expect(noData.message).toMatchObject({ type: 'error', id: 66, message: expect.stringMatching(/body data is not loaded/) });
    const bad = handleSuggestDesign(designCore, suggest(67, [{ ...man, stature_m: 0.4 }], 1));
    expect(bad.message).toMatchObject({ type: 'error', id: 67, message: expect.stringMatching(/stature/) });
  });

  it('handleRequest: a progress line then one result for each design request; malformed ones are invalid-request', async () => {
    const stages = async (data: unknown): Promise<string[]> => {
      const posted: WorkerResponse[] = [];
      await handleRequest(designCore, data, (m) => { posted.push(m); });
      return posted.map((m) => (m.type === 'progress' ? m.stage : m.type === 'result' ? `result:${m.request}` : `error:${m.code}`));
    };
    expect(await stages({ type: 'defaultChairDesign', id: 70, kind: 'stool' })).toEqual(['designing', 'result:defaultChairDesign']);
    expect(await stages({ type: 'generateChair', id: 71, design: designCore.defaultChairDesign('stool') })).toEqual(['generating', 'result:generateChair']);
    expect(await stages(suggest(72, [man], 1))).toEqual(['suggesting', 'result:suggestDesign']);
    for (const bad of [
      { type: 'defaultChairDesign', id: 73 },
      { type: 'generateChair', id: 74, design: { seatHeight_m: 0.4 } },
      { type: 'suggestDesign', id: 75, design: { kind: 'office' }, bodies: [] },
      { type: 'suggestDesign', id: 76, design: { kind: 'office' }, bodies: [man], maxEvaluations: 0 },
    ]) {
      expect(await stages(bad), JSON.stringify(bad)).toEqual(['error:invalid-request']);
    }
  });

  it('through CoreClient: generate, then fit on the made chair; a suggestion cancelled in flight rejects with "cancelled"', async () => {
    const client = new CoreClient(() => new InProcessWorker(loadChairfitNode() as Promise<Chairfit>));
    const { pack, calibration } = readBodyData();
    await client.loadBodyData(pack, calibration);
    const design = await client.defaultChairDesign('dining');
    const made = await client.generateChair({ ...design, seatHeight_m: 0.5 });
    expect(made.design.seatHeight_m).toBeCloseTo(0.5, 5);
    const fitted = await client.fitChair({ bytes: made.glb, fileName: 'dining-design.glb' }, { params: man });
    expect(fitted.report.chair.seats[0].designParameters.seatHeight_m).toBeCloseTo(0.5, 2);
    expect(fitted.report.pose.converged).toBe(true);
    const controller = new AbortController();
    const inFlight = client.suggestDesign(design, [man], { maxEvaluations: 12, signal: controller.signal });
    await new Promise((r) => setTimeout(r, 5));
    controller.abort();
    const err = await inFlight.catch((e: unknown) => e);
    expect((err as CoreError).code).toBe('cancelled');
    const after = await client.suggestDesign(design, [man], { maxEvaluations: 1 });
    expect(after.evaluations).toBe(1);
    expect(after.elapsed_ms).toBeGreaterThan(0);
    client.dispose();
  });
});

/** The GLB's skinned mesh as OBJ text, scaled by `scale` (a scan as a scanner would write it). */
async function objOf(glb: Uint8Array, scale: number): Promise<Uint8Array> {
  const gltf = await new GLTFLoader().parseAsync(glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength) as ArrayBuffer, '');
  let mesh: THREE.SkinnedMesh | null = null;
  gltf.scene.traverse((o) => { if ((o as THREE.SkinnedMesh).isSkinnedMesh) mesh = o as THREE.SkinnedMesh; });
  if (!mesh) throw new Error('no skinned mesh');
  const geometry = (mesh as THREE.SkinnedMesh).geometry;
  const p = geometry.attributes.position.array;
  const idx = geometry.index!.array;
  const lines: string[] = [];
  for (let i = 0; i < p.length; i += 3) lines.push(`v ${p[i] * scale} ${p[i + 1] * scale} ${p[i + 2] * scale}`);
  for (let i = 0; i < idx.length; i += 3) lines.push(`f ${idx[i] + 1} ${idx[i + 1] + 1} ${idx[i + 2] + 1}`);
  return new TextEncoder().encode(lines.join('\n'));
}
