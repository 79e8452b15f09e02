// Draco- and meshopt-compressed glTF (wasm/js/decompress.js): made plain in JavaScript before the core,
// which refuses compressed geometry. Compressed copies of a generated chair and of a corpus avatar are made
// here with glTF Transform's encoders; `chairfit chair|avatar <file> --json` must measure them like the
// uncompressed file (within the quantisation: 5 mm, 0.5 deg). A corrupt Draco file exits 2 with one line.
import { describe, it, expect, beforeAll } from 'vitest';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, readFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { loadChairfitNode } from '../../wasm/js/node.js';
import { needsDecompression, compressionExtensionsOf, decompressGltf } from '../../wasm/js/decompress.js';
import { unpackGlb, packGlb } from './support/glb.js';
import { compressGlb, corruptDraco, glbToGltf } from './support/compress.js';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const CLI = join(ROOT, 'cli', 'chairfit.mjs');
const CESIUM_MAN = join(ROOT, '..', 'shared', 'corpus', 'avatars', 'CesiumMan.glb');
const KINDS = ['draco', 'meshopt', 'meshopt-filter'];
const MM5 = 0.005;

function chairfit(...args) {
  const r = spawnSync(process.execPath, [CLI, ...args], { encoding: 'utf8', timeout: 60000 });
  return { code: r.status, stdout: r.stdout, stderr: r.stderr };
}

function json(...args) {
  const r = chairfit(...args, '--json');
  expect(r.code, r.stderr).toBe(0);
  expect(r.stderr).toBe('');
  return JSON.parse(r.stdout);
}

let dir;
let core;
let chairGlb;
const chairFiles = {};
beforeAll(async () => {
  dir = mkdtempSync(join(tmpdir(), 'chairfit-decompress-'));
  core = await loadChairfitNode();
  chairGlb = core.generateChair(core.defaultChairDesign('office')).glb;  // seat, back, armrests: every parameter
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

describe('needsDecompression', () => {
  it('is false for plain GLB, .gltf, OBJ, junk and nothing', () => {
    expect(needsDecompression(chairGlb)).toBe(false);
    expect(needsDecompression(glbToGltf(chairGlb, 'office.bin').gltf)).toBe(false);
    expect(needsDecompression(new TextEncoder().encode('v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n'))).toBe(false);
    expect(needsDecompression(new Uint8Array(0))).toBe(false);
    expect(needsDecompression(Uint8Array.from({ length: 64 }, (_, i) => (i * 37) & 255))).toBe(false);
    // The name alone (in a node name, say) is not enough: it must be in extensionsUsed or extensionsRequired.
    const { json: j, bin } = unpackGlb(chairGlb);
    j.nodes[0].name = 'KHR_draco_mesh_compression';
    expect(needsDecompression(packGlb(j, bin))).toBe(false);
  });

  it('names the compression of Draco and meshopt GLBs and of a Draco .gltf', () => {
    const draco = new Uint8Array(readFileSync(chairFiles.draco));
    expect(compressionExtensionsOf(draco)).toEqual(['KHR_draco_mesh_compression']);
    expect(compressionExtensionsOf(readFileSync(chairFiles.meshopt))).toEqual(['EXT_meshopt_compression']);
    expect(needsDecompression(glbToGltf(draco, 'office.bin').gltf)).toBe(true);
  });
});

describe('the core still refuses compressed geometry from callers that skip decompression', () => {
  it('names the extension', () => {
    expect(() => core.analyseChair(readFileSync(chairFiles.draco), 'office-draco.glb')).toThrow(/KHR_draco_mesh_compression.*not supported/);
    expect(() => core.analyseChair(readFileSync(chairFiles.meshopt), 'office-meshopt.glb')).toThrow(/EXT_meshopt_compression.*not supported/);
  });
});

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
    expect(lines[0]).toMatch(/^chairfit: corrupt-draco\.glb: .*Draco.*corrupt/);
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
  it('Draco and meshopt copies measure like the plain file', async () => {
    if (!existsSync(CESIUM_MAN)) return console.log(`skipped: ${CESIUM_MAN} is absent (the shared corpus is not beside this checkout)`);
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

  it('a corrupt Draco avatar exits 2 with one stderr line', async () => {
    if (!existsSync(CESIUM_MAN)) return console.log(`skipped: ${CESIUM_MAN} is absent`);
    const file = join(dir, 'CesiumMan-corrupt.glb');
    writeFileSync(file, corruptDraco(await compressGlb(readFileSync(CESIUM_MAN), 'draco')));
    const r = chairfit('avatar', file, '--json');
    expect(r.code).toBe(2);
    expect(r.stdout).toBe('');
    const lines = r.stderr.trim().split('\n');
    expect(lines, r.stderr).toHaveLength(1);
    expect(lines[0]).toMatch(/^chairfit: CesiumMan-corrupt\.glb: .*Draco.*corrupt/);
  });
});

describe('decompressGltf', () => {
  it('returns a plain GLB and keeps extras and the extensions glTF Transform does not know', async () => {
    const { json: j, bin } = unpackGlb(new Uint8Array(await compressGlb(chairGlb, 'draco')));
    // Stand-ins for VRM / OMI_seat data, which glTF Transform would otherwise drop.
    j.extensionsUsed.push('VRMC_vrm', 'OMI_seat');
    j.extensions = { ...(j.extensions || {}), VRMC_vrm: { specVersion: '1.0', humanoid: { humanBones: { hips: { node: 1 } } } } };
    j.nodes[1].extensions = { ...(j.nodes[1].extensions || {}), OMI_seat: { back: [0, 0.5, -0.2], foot: [0, 0, 0.3], knee: [0, 0.45, 0.25] } };
    const before = j.nodes.map((n) => [n.name, n.extras]);
    const out = await decompressGltf(packGlb(j, bin), {}, { fileName: 'x.glb' });
    expect(needsDecompression(out)).toBe(false);
    const { json: o } = unpackGlb(out);
    expect(o.buffers).toHaveLength(1);
    expect(o.buffers[0].uri).toBeUndefined();
    for (const e of ['KHR_draco_mesh_compression', 'EXT_meshopt_compression']) {
      expect(o.extensionsUsed || []).not.toContain(e);
      expect(o.extensionsRequired || []).not.toContain(e);
    }
    expect(o.extensions.VRMC_vrm).toEqual(j.extensions.VRMC_vrm);
    expect(o.nodes[1].extensions.OMI_seat).toEqual(j.nodes[1].extensions.OMI_seat);
    expect(o.extensionsUsed).toEqual(expect.arrayContaining(['VRMC_vrm', 'OMI_seat']));
    expect(o.nodes.map((n) => [n.name, n.extras])).toEqual(before);
    // ... and the core reads it as it reads the original.
    expect(core.analyseChair(out, 'x.glb').report.seats.length).toBeGreaterThan(0);
  });

  it('throws a ChairfitError naming the file for corrupt Draco data, and decodes the next file fine', async () => {
    const draco = new Uint8Array(readFileSync(chairFiles.draco));
    await expect(decompressGltf(corruptDraco(draco), {}, { fileName: 'bad.glb', component: 'chair' }))
      .rejects.toMatchObject({ name: 'ChairfitError', code: 'invalid-input', message: expect.stringMatching(/^chairfit chair: bad\.glb: .*Draco.*corrupt/) });
    expect(needsDecompression(await decompressGltf(draco))).toBe(false);
  });
});
