// The node library's small parts (lib/): job checking, URI confinement, the JSON value count, error
// descriptions (a wasm trap included), shards, and the nearest-word rule the CLI uses for misspellings.
import { describe, it, expect } from 'vitest';
import { jobRequest, runJob, poseSummary } from '../../lib/jobs.js';
import { uriProblem, countJsonValues } from '../../lib/files.js';
import { describeError, ChairfitError } from '../../lib/errors.js';
import { parseShard, inShard } from '../../lib/batch.js';
import { editDistance, nearest } from '../../lib/text.js';
import { Session } from '../../lib/session.js';

const BODY = { sex: 'female', stature_m: 1.63, mass_kg: 60 };

describe('jobRequest', () => {
  it('turns a job into a fit request', () => {
    expect(jobRequest({ id: 'a', chair: 'c.glb', body: BODY, seat: 1, material: 'wood' }))
      .toEqual({ id: 'a', chair: 'c.glb', body: BODY, avatar: null, options: { seat: 1, material: 'wood' } });
    expect(jobRequest({ id: 3, chair: 'c.glb', avatar: 'me.glb' }).avatar).toEqual({ file: 'me.glb', stature_m: 0 });
    expect(jobRequest({ id: 3, chair: 'c.glb', avatar: { file: 'me.glb', stature_m: 1.7 } }).avatar).toEqual({ file: 'me.glb', stature_m: 1.7 });
  });

  it.each([
    [null, /a job must be a JSON object/],
    [{ chair: 'c.glb', body: BODY }, /needs an "id"/],
    [{ id: '', chair: 'c.glb', body: BODY }, /needs an "id"/],
    [{ id: 1, body: BODY }, /needs "chair"/],
    [{ id: 1, chair: 'c.glb' }, /either "body" or "avatar"/],
    [{ id: 1, chair: 'c.glb', body: BODY, avatar: 'a.glb' }, /either "body" or "avatar"/],
    [{ id: 1, chair: 'c.glb', body: { ...BODY, sex: 'x' } }, /"sex" must be "female" or "male"/],
    [{ id: 1, chair: 'c.glb', body: { sex: 'male', mass_kg: 80 } }, /needs "stature_m"/],
    [{ id: 1, chair: 'c.glb', body: { ...BODY, stature_cm: 163 } }, /unknown field "stature_cm" \(did you mean "stature_m"\?\)/],
    [{ id: 1, chair: 'c.glb', body: BODY, seat: -1 }, /"seat" must be a seat number/],
    [{ id: 1, chair: 'c.glb', body: BODY, scale: 0 }, /"scale" must be a positive number/],
    [{ id: 1, chair: 'c.glb', body: BODY, bodyy: 1 }, /unknown field "bodyy" \(did you mean "body"\?\)/],
  ])('refuses %j', (job, message) => {
    expect(() => jobRequest(job)).toThrow(message);
    try { jobRequest(job); } catch (e) { expect(e.code).toBe('bad-job'); }
  });

  it('the pose summary drops only the per-step timings', () => {
    expect(poseSummary({ joints: { a: [0, 0, 0] }, steps: [{ ms: 3 }], converged: true })).toEqual({ joints: { a: [0, 0, 0] }, converged: true });
  });
});

describe('uriProblem (as the core: tests/native/io/gltf_hostile_test.cpp)', () => {
  it('allows files beside the model and data: URIs', () => {
    for (const u of ['chair.bin', 'sub/chair.bin', 'chair%20one.bin', 'a..b.bin', 'data:application/octet-stream;base64,AAAA']) expect(uriProblem(u), u).toBeNull();
  });
  it('refuses URLs, absolute paths and climbing out', () => {
    expect(uriProblem('../x.bin')).toMatch(/\.\./);
    expect(uriProblem('%2e%2e/x.bin')).toMatch(/\.\./);
    expect(uriProblem('a\\..\\..\\x.bin')).toMatch(/\.\./);
    expect(uriProblem('/etc/passwd')).toMatch(/absolute/);
    expect(uriProblem('%2Fetc%2Fpasswd')).toMatch(/absolute/);
    expect(uriProblem('C:\\x.bin')).toMatch(/absolute/);
    expect(uriProblem('https://example.com/x.bin')).toMatch(/URL/);
    expect(uriProblem('x%00.bin')).toMatch(/NUL/);
  });
});

describe('countJsonValues', () => {
  const count = (s) => countJsonValues(new TextEncoder().encode(s));
  it('counts elements and members, not what is inside strings', () => {
    expect(count('{}')).toBe(2);            // the object, and the count's "one more" for a container
    expect(count('[1,2,3]')).toBe(4);
    expect(count('{"a":[1,2],"b":"x,y[{"}')).toBe(5);
    expect(count('{"a":"\\",[,"}')).toBe(2);
  });
});

describe('describeError', () => {
  it('names the file for filesystem errors, wasm traps and out-of-memory', () => {
    expect(describeError(Object.assign(new Error('x'), { code: 'EACCES', path: 'c.glb' }))).toEqual({ code: 'file-error', message: 'c.glb: permission denied' });
    expect(describeError(new WebAssembly.RuntimeError('unreachable'), ['c.glb'])).toEqual({ code: 'core-failure', message: 'c.glb: the core failed on this input (unreachable)' });
    expect(describeError(new RangeError('out of memory (2.0 GB wasm heap)'), ['c.glb', 'me.glb']).message).toMatch(/^c\.glb with me\.glb: ran out of memory/);
    expect(describeError(new ChairfitError('no-seat', 'chairfit fit: c.glb: nothing to sit on'), ['c.glb'])).toEqual({ code: 'no-seat', message: 'c.glb: nothing to sit on' });
  });

  it('a wasm trap in a job is an ok: false result, and the session loads a fresh core', async () => {
    const session = new Session();
    let loads = 0;
    session.core = async () => {
      ++loads;
      return { analyseChairHandle: () => ({}), buildBodyHandle: () => ({}), tryOn: () => { throw new WebAssembly.RuntimeError('memory access out of bounds'); } };
    };
    session.model = async (path) => ({ bytes: new Uint8Array(4), externals: {}, fileName: path, path });
    const reset = [];
    const realReset = session.reset.bind(session);
    session.reset = () => { reset.push(true); realReset(); };
    const r = await runJob(session, { id: 'x', chair: 'c.glb', body: BODY });
    expect(r).toEqual({ id: 'x', ok: false, error: { code: 'core-failure', message: 'c.glb: the core failed on this input (memory access out of bounds)' } });
    expect(reset).toHaveLength(1);
    expect(loads).toBe(1);
  });
});

describe('shards', () => {
  it('parses i/N and puts every id in exactly one shard', () => {
    expect(parseShard('2/4')).toEqual({ index: 1, count: 4 });
    for (const bad of ['0/4', '5/4', '1/0', 'x', '1-4']) expect(() => parseShard(bad)).toThrow(/--shard must be i\/N/);
    const shards = [0, 1, 2].map((index) => ({ index, count: 3 }));
    for (let id = 0; id < 300; ++id) expect(shards.filter((s) => inShard(`job-${id}`, s))).toHaveLength(1);
    const sizes = shards.map((s) => Array.from({ length: 300 }, (_, id) => inShard(`job-${id}`, s)).filter(Boolean).length);
    for (const n of sizes) expect(n).toBeGreaterThan(60);  // 100 expected; a hash this uneven would be broken
  });
});

describe('nearest', () => {
  it('is the smallest edit distance, a swap counting once', () => {
    expect(editDistance('jsn', 'json')).toBe(1);
    expect(editDistance('jsno', 'json')).toBe(1);
    expect(nearest('--jsn', ['--chair', '--json', '--seat'])).toBe('--json');
    expect(nearest('--matrial', ['--material', '--mass-kg'])).toBe('--material');
  });
});
