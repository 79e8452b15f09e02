// Core handles (wasm/js/chairfit.js): a chair analysed once and a body built once, tried on as often as
// needed. tryOn gives fitChair's report for the same chair, body and options; it builds only the outputs
// asked for; a disposed handle is refused; and a loop of create / try on / dispose frees what it takes.
import { describe, it, expect, beforeAll } from 'vitest';
import { loadChairfitWithBodies, ChairHandle, BodyHandle, ChairfitError } from '../../wasm/js/node.js';

const MAN = { sex: 'male', stature_m: 1.756, mass_kg: 85.5 };
const WOMAN = { sex: 'female', stature_m: 1.628, mass_kg: 68 };

// The report without what differs from run to run (timings) and without what differs between the two
// entry points by design (fitChair's timings_ms.chairAndBody).
function comparable(report) {
  const { timings_ms, ...rest } = report;
  const strip = (o) => (o && typeof o === 'object'
    ? Array.isArray(o) ? o.map(strip) : Object.fromEntries(Object.entries(o).filter(([k]) => k !== 'timings_ms' && k !== 'ms').map(([k, v]) => [k, strip(v)]))
    : o);
  return strip(rest);
}

let core;
let officeGlb;
beforeAll(async () => {
  core = await loadChairfitWithBodies();
  officeGlb = core.generateChair(core.defaultChairDesign('office')).glb;
});

describe('handles', () => {
  it('tryOn on handles reports what fitChair reports, for two bodies on one analysed chair', () => {
    const chair = core.analyseChairHandle(officeGlb, 'office.glb');
    expect(chair).toBeInstanceOf(ChairHandle);
    expect(chair.seatCount).toBe(1);
    expect(chair.report.file).toBe('office.glb');
    for (const params of [MAN, WOMAN]) {
      const body = core.buildBodyHandle(params);
      expect(body).toBeInstanceOf(BodyHandle);
      expect(body.report.anthropometry.stature_m).toBeCloseTo(params.stature_m, 2);
      const onHandles = core.tryOn(chair, body, { material: 'medium-foam' });
      const direct = core.fitChair(officeGlb, 'office.glb', {}, { params }, { material: 'medium-foam' });
      expect(comparable(onHandles.report)).toEqual(comparable(direct.report));
      expect(onHandles.report.pressure.material).toBe('medium-foam');
      // The same body tried on again gives the same answer (the skinner kept in the handle is reused).
      expect(comparable(core.tryOn(chair, body, { material: 'medium-foam' }).report)).toEqual(comparable(direct.report));
      body.dispose();
    }
    chair.dispose();
  });

  it('builds nothing the caller did not ask for', () => {
    const chair = core.analyseChairHandle(officeGlb, 'office.glb');
    const body = core.buildBodyHandle(MAN);
    const bare = core.tryOn(chair, body, { deform: false });
    expect(bare.glb).toBeNull();
    expect(bare.chairMesh).toBeNull();
    expect(bare.bodyPressure_kPa).toBeNull();
    expect(bare.pressureMap).toBeNull();
    const full = core.tryOn(chair, body, { posedGlb: true, chairMesh: true, bodyPressure: true, pressureMap: true });
    expect(new TextDecoder().decode(full.glb.subarray(0, 4))).toBe('glTF');
    expect(full.chairMesh.positions.length).toBe(chair.mesh().positions.length);
    expect(full.chairMesh.indices.length).toBe(3 * chair.triangles);
    expect(full.chairMesh.pressure_kPa.length).toBe(full.chairMesh.positions.length / 3);
    expect(full.bodyPressure_kPa.length).toBe(body.vertices);
    expect(full.pressureMap.units).toBe('kPa');
    expect(new TextDecoder().decode(body.restGlb().subarray(0, 4))).toBe('glTF');
    chair.dispose();
    body.dispose();
  });

  it('imports an avatar file into a handle', () => {
    const { glb } = core.buildBody(WOMAN);
    const body = core.importAvatarHandle(glb, 'woman.glb');
    expect(body.report.source).toBe('rigged');
    expect(body.report.file).toBe('woman.glb');
    expect(body.vertices).toBeGreaterThan(1000);
    body.dispose();
  });

  it('refuses disposed handles, wrong arguments and bad files with a ChairfitError naming the problem', () => {
    const chair = core.analyseChairHandle(officeGlb, 'office.glb');
    const body = core.buildBodyHandle(MAN);
    chair.dispose();
    chair.dispose();  // twice is harmless
    expect(chair.disposed).toBe(true);
    expect(() => core.tryOn(chair, body)).toThrow(/chair handle was disposed/);
    expect(() => chair.report).toThrow(ChairfitError);
    expect(() => core.tryOn(body, body)).toThrow(/must be a ChairHandle/);
    body.dispose();
    let error;
    try { core.analyseChairHandle(new Uint8Array([1, 2, 3, 4]), 'broken.glb'); } catch (e) { error = e; }
    expect(error).toBeInstanceOf(ChairfitError);
    expect(error.code).toBe('invalid-input');
    expect(error.message).toMatch(/^chairfit chair: broken\.glb: /);
    expect(() => core.buildBodyHandle({ sex: 'male', stature_m: 17.5, mass_kg: 80 })).toThrow(/^chairfit avatar: /);
  });

  it('a loop of create, try on and dispose does not grow the heap', () => {
    const cycle = () => {
      const chair = core.analyseChairHandle(officeGlb, 'office.glb');
      const body = core.buildBodyHandle(MAN);
      core.tryOn(chair, body, { posedGlb: true, chairMesh: true });
      body.dispose();
      chair.dispose();
    };
    cycle();  // warm-up: the core's one-time tables
    const before = core.heapStats();
    const chair = core.analyseChairHandle(officeGlb, 'office.glb');
    const held = core.heapStats().usedBytes - before.usedBytes;
    chair.dispose();
    expect(held).toBeGreaterThan(100_000);  // a chair handle holds its mesh: the measure below can see one
    for (let i = 0; i < 4; ++i) cycle();
    const after = core.heapStats();
    expect(after.usedBytes).toBe(before.usedBytes);
    expect(after.heapBytes).toBe(before.heapBytes);
  });
});
