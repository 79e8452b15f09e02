// Draco- and meshopt-compressed glTF (wasm/js/decompress.js): made plain in JavaScript before the core,
// which refuses compressed geometry. Compressed copies of a generated chair are made here with glTF
// Transform's encoders. (`chairfit chair|avatar` on compressed files: tests/cli/decompress.test.js.)
import { describe, it, expect, beforeAll } from 'vitest';
import { mkdtempSync, writeFileSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { loadChairfitNode } from '../../wasm/js/node.js';
import { needsDecompression, compressionExtensionsOf, decompressGltf } from '../../wasm/js/decompress.js';
import { unpackGlb, packGlb } from './support/glb.js';
import { compressGlb, corruptDraco, glbToGltf } from './support/compress.js';

const KINDS = ['draco', 'meshopt', 'meshopt-filter'];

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
