// `chairfit chair|avatar <file> --json` on Draco- and meshopt-compressed copies of a generated chair and of
// a corpus avatar (made here with glTF Transform's encoders) must measure them like the uncompressed file
// (within the quantisation: 5 mm, 0.5 deg). A corrupt Draco file exits 2 with one line.
import { describe, it, expect, beforeAll } from 'vitest';
import { mkdtempSync, writeFileSync, readFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chairfit, ROOT } from './support/cli.js';
import { loadChairfitNode } from '../../wasm/js/node.js';
import { compressGlb, corruptDraco, glbToGltf } from '../unit/support/compress.js';

const CESIUM_MAN = join(ROOT, '..', 'shared', 'corpus', 'avatars', 'CesiumMan.glb');
const KINDS = ['draco', 'meshopt', 'meshopt-filter'];
const MM5 = 0.005;

function json(...args) {
  const r = chairfit(...args, '--json');
  expect(r.code, r.stderr).toBe(0);
  expect(r.stderr).toBe('');
  return JSON.parse(r.stdout);
}

let dir;
const chairFiles = {};
beforeAll(async () => {
  dir = mkdtempSync(join(tmpdir(), 'chairfit-decompress-'));
  const core = await loadChairfitNode();
  const chairGlb = core.generateChair(core.defaultChairDesign('office')).glb;  // seat, back, armrests: every parameter
  chairFiles.plain = join(dir, 'office.glb');
  writeFileSync(chairFiles.plain, chairGlb);
  for (const kind of KINDS) {
    chairFiles[kind] = join(dir, `office-${kind}.glb`);
    writeFileSync(chairFiles[kind], await compressGlb(chairGlb, kind));
  }
});

/** Same seats and parts, design parameters within 5 mm / 0.5 deg (null where the plain file has null). */
function expectSameChair(got, want) {
  expect(got.labelsFrom).toBe(want.labelsFrom);
  expect(got.seatCount).toBe(want.seatCount);
  for (const k of ['seat', 'back', 'arm', 'other']) expect(Math.abs(got.parts[k] - want.parts[k])).toBeLessThanOrEqual(Math.ceil(0.01 * want.parts[k]));
  for (let i = 0; i < 3; ++i) {
    expect(Math.abs(got.forward[i] - want.forward[i])).toBeLessThan(0.01);
    expect(Math.abs(got.size_m[i] - want.size_m[i])).toBeLessThan(MM5);
  }
  want.seats.forEach((seat, s) => {
    const g = got.seats[s].designParameters;
    for (const [k, v] of Object.entries(seat.designParameters)) {
      if (v === null) { expect(g[k], k).toBeNull(); continue; }
      expect(Math.abs(g[k] - v), `${k}: ${g[k]} vs ${v}`).toBeLessThan(k.endsWith('_deg') ? 0.5 : MM5);
    }
  });
}

describe('chairfit chair on compressed chairs', () => {
  let plain;
  beforeAll(() => { plain = json('chair', chairFiles.plain); });

  for (const kind of KINDS) {
    it(`a ${kind} GLB measures like the plain one`, () => {
      const got = json('chair', chairFiles[kind]);
      expect(got.file).toBe(chairFiles[kind]);
      expectSameChair(got, plain);
    });
  }

  it('a Draco .gltf with its external .bin measures like the plain one', () => {
    const { gltf, bin } = glbToGltf(readFileSync(chairFiles.draco), 'office draco.bin');
    const file = join(dir, 'office-draco.gltf');
    writeFileSync(file, gltf);
    writeFileSync(join(dir, 'office draco.bin'), bin);
    expectSameChair(json('chair', file), plain);
  });

  it('a Draco .gltf without its .bin names the missing file', () => {
    const { gltf } = glbToGltf(readFileSync(chairFiles.draco), 'nowhere.bin');
    const file = join(dir, 'lost-draco.gltf');
    writeFileSync(file, gltf);
    const r = chairfit('chair', file, '--json');
    expect(r.code).toBe(2);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stderr).toMatch(/lost-draco\.gltf: missing buffer file 'nowhere\.bin'/);
  });

  it('a corrupt Draco file exits 2 with one stderr line naming the file and the problem', () => {
    const file = join(dir, 'corrupt-draco.glb');
    writeFileSync(file, corruptDraco(readFileSync(chairFiles.draco)));
    const r = chairfit('chair', file, '--json');
    expect(r.code).toBe(2);
    expect(r.stdout).toBe('');
    const lines = r.stderr.trim().split('\n');
    expect(lines, r.stderr).toHaveLength(1);
    expect(lines[0]).toMatch(/^chairfit: \S*corrupt-draco\.glb: .*Draco.*corrupt/);
  });

  it('a truncated Draco file exits 2 with one stderr line', () => {
    const bytes = readFileSync(chairFiles.draco);
    const file = join(dir, 'short-draco.glb');
    writeFileSync(file, bytes.subarray(0, bytes.length >> 1));
    const r = chairfit('chair', file);
    expect(r.code).toBe(2);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stderr).toMatch(/short-draco\.glb: .*truncated/);
  });
});

describe('chairfit avatar on a compressed corpus avatar (CesiumMan)', () => {
  it.skipIf(!existsSync(CESIUM_MAN))('Draco and meshopt copies measure like the plain file', async () => {
    const plain = json('avatar', CESIUM_MAN);
    expect(plain.source).toBe('rigged');
    const src = readFileSync(CESIUM_MAN);
    for (const kind of KINDS) {
      const file = join(dir, `CesiumMan-${kind}.glb`);
      writeFileSync(file, await compressGlb(src, kind));
      const got = json('avatar', file);
      expect(got.source, kind).toBe(plain.source);
      expect(got.rig, kind).toEqual(plain.rig);
      expect(Object.keys(got.joints).sort()).toEqual(Object.keys(plain.joints).sort());
      for (const [k, v] of Object.entries(plain.anthropometry)) {
        if (typeof v !== 'number') { expect(got.anthropometry[k], `${kind} ${k}`).toEqual(v); continue; }
        // Stature and the seated lengths within 5 mm; the mass (kg) within 0.5%.
        const tol = k.endsWith('_kg') ? 0.005 * v : MM5;
        expect(Math.abs(got.anthropometry[k] - v), `${kind} ${k}: ${got.anthropometry[k]} vs ${v}`).toBeLessThan(tol);
      }
      for (const [name, p] of Object.entries(plain.joints))
        for (let i = 0; i < 3; ++i) expect(Math.abs(got.joints[name][i] - p[i]), `${kind} ${name}`).toBeLessThan(MM5);
    }
  });

  it.skipIf(!existsSync(CESIUM_MAN))('a corrupt Draco avatar exits 2 with one stderr line', async () => {
    const file = join(dir, 'CesiumMan-corrupt.glb');
    writeFileSync(file, corruptDraco(await compressGlb(readFileSync(CESIUM_MAN), 'draco')));
    const r = chairfit('avatar', file, '--json');
    expect(r.code).toBe(2);
    expect(r.stdout).toBe('');
    const lines = r.stderr.trim().split('\n');
    expect(lines, r.stderr).toHaveLength(1);
    expect(lines[0]).toMatch(/^chairfit: \S*CesiumMan-corrupt\.glb: .*Draco.*corrupt/);
  });
});

