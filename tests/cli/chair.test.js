// The chairfit CLI (cli/chairfit.mjs): `chairfit chair` on generated chairs, the corpus, and every
// malformed input (exit code 2, one line on stderr naming the file and the problem).
import { describe, it, expect, beforeAll } from 'vitest';
import { mkdtempSync, writeFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chairfit, ROOT } from './support/cli.js';
import { loadChairfitNode } from '../../wasm/js/node.js';
import { unpackGlb, packGlb } from '../unit/support/glb.js';

const CORPUS = join(ROOT, '..', 'shared', 'corpus', 'chairs');


let dir;
let goodGlb;
beforeAll(async () => {
  dir = mkdtempSync(join(tmpdir(), 'chairfit-cli-'));
  const core = await loadChairfitNode();
  goodGlb = core.generateChair(core.defaultChairDesign('dining')).glb;
  writeFileSync(join(dir, 'dining.glb'), goodGlb);
  writeFileSync(join(dir, 'stool.glb'), core.generateChair(core.defaultChairDesign('stool')).glb);
});

function write(name, bytes) {
  const p = join(dir, name);
  writeFileSync(p, bytes);
  return p;
}

function broken(mutate) {
  const { json, bin } = unpackGlb(goodGlb);
  const out = mutate(json, bin);
  return out instanceof Uint8Array ? out : packGlb(json, bin);
}

describe('chairfit chair', () => {
  it('prints one JSON object with the fixed field names', () => {
    const r = chairfit('chair', join(dir, 'dining.glb'), '--json');
    expect(r.code, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    for (const k of ['file', 'labelsFrom', 'forward', 'seats', 'parts', 'warnings', 'timings_ms']) expect(j).toHaveProperty(k);
    expect(j.labelsFrom).toBe('extras');
    const p = j.seats[0].designParameters;
    for (const k of ['seatHeight_m', 'seatWidth_m', 'seatDepth_m', 'seatAngle_deg', 'seatToBackAngle_deg', 'backrestTop_m', 'lumbarHeight_m', 'armrestHeight_m'])
      expect(p).toHaveProperty(k);
    expect(p.armrestHeight_m).toBeNull();
    expect(j.parts.seat).toBeGreaterThan(0);
    expect(j.parts.back).toBeGreaterThan(0);
  });

  it('prints readable text by default', () => {
    const r = chairfit('chair', join(dir, 'dining.glb'));
    expect(r.code, r.stderr).toBe(0);
    expect(r.stdout).toMatch(/seat height\s+\d+\.\d cm/);
    expect(r.stdout).toMatch(/armrest height\s+none/);
  });

  it('prints readable text for a chair without a back (no angle to print)', () => {
    const r = chairfit('chair', join(dir, 'stool.glb'));
    expect(r.code, r.stderr).toBe(0);
    expect(r.stdout).toMatch(/seat-to-back\s+none \(no backrest\)/);
    expect(r.stdout).toMatch(/backrest top\s+none\n/);
    expect(r.stdout).not.toMatch(/-0\.0 deg/);
  });

  const gltf = join(CORPUS, 'kaykit', 'chair_A.gltf');
  it.skipIf(!existsSync(gltf))('reads a .gltf with its external buffer', () => {
    const r = chairfit('chair', gltf, '--json');
    expect(r.code, r.stderr).toBe(0);
    expect(JSON.parse(r.stdout).seats.length).toBe(1);
  });

  const kenney = join(CORPUS, 'kenney_chair.glb');
  it.skipIf(!existsSync(kenney))('warns about game-scale models without rescaling them', () => {
    const f = kenney;
    const j = JSON.parse(chairfit('chair', f, '--json').stdout);
    const w = j.warnings.find((x) => x.code === 'suspectScale');
    expect(w).toBeTruthy();
    expect(w.suggestedFactor).toBeGreaterThan(0.5);
    expect(w.suggestedFactor).toBeLessThan(0.8);
    expect(j.seats[0].designParameters.seatHeight_m).toBeGreaterThan(0.65);
  });
});

describe('chairfit chair on bad input: exit 2, one line naming the file and the problem', () => {
  const cases = {
    'an empty file': ['empty.glb', () => new Uint8Array(0), /empty/],
    'a truncated GLB': ['truncated.glb', () => goodGlb.slice(0, goodGlb.length >> 1), /truncated/],
    'a header claiming 2 GB': ['huge.glb', () => { const b = goodGlb.slice(); new DataView(b.buffer).setUint32(8, 2 ** 31, true); return b; }, /2\.0 GB/],
    'bad JSON': ['bad.gltf', () => new TextEncoder().encode('{"asset": {"version": "2.0"}, "nodes": [,]'), /JSON/],
    'a zip': ['chair.zip', () => Uint8Array.from([0x50, 0x4b, 3, 4, ...new Array(60).fill(0)]), /zip/],
    'a .gltf naming a missing buffer': ['missing.gltf', () => {
      const { json } = unpackGlb(goodGlb);
      json.buffers = [{ byteLength: 100, uri: 'nowhere.bin' }];
      return new TextEncoder().encode(JSON.stringify(json));
    }, /missing buffer file 'nowhere\.bin'/],
    'an accessor larger than its buffer': ['accessor.glb', () => broken((j) => { j.accessors[0].count *= 1000; }), /larger than its bufferView/],
    'an index out of range': ['index.glb', () => broken((j, bin) => {
      const prim = j.meshes[0].primitives[0];
      const acc = j.accessors[prim.indices];
      const bv = j.bufferViews[acc.bufferView];
      const off = (bv.byteOffset || 0) + (acc.byteOffset || 0);
      const dv = new DataView(bin.buffer, bin.byteOffset);
      if (acc.componentType === 5125) dv.setUint32(off, 0xffffff, true); else dv.setUint16(off, 0xffff, true);
    }), /index out of range/],
    'NaN positions': ['nan.glb', () => broken((j, bin) => {
      const acc = j.accessors[j.meshes[0].primitives[0].attributes.POSITION];
      const bv = j.bufferViews[acc.bufferView];
      new DataView(bin.buffer, bin.byteOffset).setFloat32((bv.byteOffset || 0) + (acc.byteOffset || 0), NaN, true);
    }), /NaN/],
    'a node cycle': ['cycle.glb', () => broken((j) => {
      const n = j.nodes.length;
      j.nodes.push({ children: [n + 1] }, { children: [n] });
      j.scenes[0].nodes.push(n);
    }), /cycle|twice|two parents/],
    'a file with no triangles': ['lines.glb', () => broken((j) => { for (const m of j.meshes) for (const p of m.primitives) p.mode = 1; }), /no triangles/],
    'a model with nothing to sit on': ['pole.glb', () => broken((j, bin) => {
      // Keep only the first leg (a thin vertical box): triangles, but no seat.
      const leg = j.nodes.findIndex((n) => /leg/.test(n.name || ''));
      j.scenes[0].nodes = [leg >= 0 ? leg : 0];
      for (const n of j.nodes) delete n.children;
    }), /sit on/],
    'not a 3D file at all': ['notes.glb', () => new TextEncoder().encode('hello, this is not a chair'), /not a glTF/],
  };
  for (const [what, [name, make, pattern]] of Object.entries(cases)) {
    it(what, () => {
      const file = write(name, make());
      const r = chairfit('chair', file, '--json');
      expect(r.code).toBe(2);
      expect(r.stdout).toBe('');
      const lines = r.stderr.trim().split('\n');
      expect(lines.length, r.stderr).toBe(1);
      expect(lines[0]).toContain(name);
      expect(lines[0]).toMatch(pattern);
    });
  }

  it('a file that does not exist', () => {
    const r = chairfit('chair', join(dir, 'nope.glb'));
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(/nope\.glb: no such file/);
  });
});
