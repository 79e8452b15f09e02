// The chairfit CLI: `chairfit furniture` as a user runs it: a hand-built table with known sizes, the corpus
// furniture and chairs (skipped when ../shared/corpus is absent), --scale, and bad input (exit 2, one line).
import { describe, it, expect, beforeAll } from 'vitest';
import { mkdtempSync, writeFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chairfit, oneErrorLine, CORPUS } from './support/cli.js';
import { packGlb } from '../unit/support/glb.js';

const HAS_CORPUS = existsSync(join(CORPUS, 'furniture', 'office_desk.glb'));

/** A GLB of axis-aligned boxes [[x0, y0, z0, x1, y1, z1], ...] in one mesh (optionally scaled). */
function boxesGlb(boxes, scale = 1) {
  const pos = [], idx = [];
  const faces = [[4, 5, 6, 7], [1, 0, 3, 2], [5, 1, 2, 6], [0, 4, 7, 3], [7, 6, 2, 3], [0, 1, 5, 4]];
  for (const [x0, y0, z0, x1, y1, z1] of boxes) {
    const c = [[x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0], [x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]];
    for (const f of faces) {
      const base = pos.length / 3;
      for (const i of f) pos.push(...c[i].map((v) => v * scale));
      idx.push(base, base + 1, base + 2, base, base + 2, base + 3);
    }
  }
  return meshGlb(pos, idx);
}

function meshGlb(pos, idx) {
  const p = new Float32Array(pos), i = new Uint32Array(idx);
  const bin = new Uint8Array(p.byteLength + i.byteLength);
  bin.set(new Uint8Array(p.buffer), 0);
  bin.set(new Uint8Array(i.buffer), p.byteLength);
  const min = [0, 1, 2].map((k) => Math.min(...pos.filter((_, j) => j % 3 === k)));
  const max = [0, 1, 2].map((k) => Math.max(...pos.filter((_, j) => j % 3 === k)));
  const json = {
    asset: { version: '2.0' }, scene: 0, scenes: [{ nodes: [0] }], nodes: [{ mesh: 0, name: 'piece' }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 }, indices: 1 }] }],
    accessors: [{ bufferView: 0, componentType: 5126, count: pos.length / 3, type: 'VEC3', min, max },
      { bufferView: 1, componentType: 5125, count: idx.length, type: 'SCALAR' }],
    bufferViews: [{ buffer: 0, byteOffset: 0, byteLength: p.byteLength }, { buffer: 0, byteOffset: p.byteLength, byteLength: i.byteLength }],
    buffers: [{ byteLength: bin.byteLength }],
  };
  return packGlb(json, bin);
}

// A dining table: top 1.6 x 0.9 m, 0.75 m high, 3 cm thick, four 5 cm legs at the corners.
const TABLE = [[-0.8, 0.72, -0.45, 0.8, 0.75, 0.45],
  [-0.8, 0, -0.45, -0.75, 0.72, -0.4], [0.75, 0, -0.45, 0.8, 0.72, -0.4], [-0.8, 0, 0.4, -0.75, 0.72, 0.45], [0.75, 0, 0.4, 0.8, 0.72, 0.45]];

let dir;
const write = (name, bytes) => {
  const p = join(dir, name);
  writeFileSync(p, bytes);
  return p;
};

beforeAll(() => {
  dir = mkdtempSync(join(tmpdir(), 'chairfit-furniture-'));
});

describe('chairfit furniture', () => {
  it('names a table and measures it within the stated tolerances (1 cm top, 3 cm knee space)', () => {
    const r = chairfit('furniture', write('table.glb', boxesGlb(TABLE)), '--json');
    expect(r.code, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    for (const k of ['file', 'kind', 'evidence', 'forward', 'size_m', 'warnings', 'parameters']) expect(j).toHaveProperty(k);
    expect(j.kind).toBe('table');
    expect(j.evidence.length).toBeGreaterThan(0);
    expect(j.parameters.topHeight_m).toBeCloseTo(0.75, 1);
    expect(Math.abs(j.parameters.topHeight_m - 0.75)).toBeLessThanOrEqual(0.01);
    expect(Math.abs(j.parameters.topThickness_m - 0.03)).toBeLessThanOrEqual(0.01);
    expect(Math.abs(j.parameters.kneeClearanceHeight_m - 0.72)).toBeLessThanOrEqual(0.03);
    expect(Math.abs(j.parameters.kneeClearanceDepth_m - 0.9)).toBeLessThanOrEqual(0.03);
    expect(j.warnings).toEqual([]);
  });

  it('prints text without --json', () => {
    const r = chairfit('furniture', write('table2.glb', boxesGlb(TABLE)));
    expect(r.code, r.stderr).toBe(0);
    expect(r.stdout).toMatch(/: table\n/);
    expect(r.stdout).toMatch(/knee space: 7\d cm high/);
  });

  it('warns about a piece drawn 1.5x real, measures it as drawn, and --scale auto restores it', () => {
    const p = write('big-table.glb', boxesGlb(TABLE, 1.5));
    const asDrawn = JSON.parse(chairfit('furniture', p, '--json').stdout);
    expect(asDrawn.kind).toBe('table');
    const w = asDrawn.warnings.find((x) => x.code === 'suspectScale');
    expect(w?.suggestedFactor).toBeGreaterThan(0);
    expect(Math.abs(asDrawn.parameters.topHeight_m - 1.125)).toBeLessThanOrEqual(0.015);
    expect(asDrawn.evidence.join(' ')).toMatch(/suggested scale factor/);
    const r = chairfit('furniture', p, '--scale', 'auto', '--json');
    expect(r.code, r.stderr).toBe(0);
    const scaled = JSON.parse(r.stdout);
    expect(scaled.scale.factor).toBeCloseTo(w.suggestedFactor, 4);
    expect(Math.abs(scaled.parameters.topHeight_m - 1.125 * w.suggestedFactor)).toBeLessThanOrEqual(0.015);
    const f = JSON.parse(chairfit('furniture', p, '--scale', String(1 / 1.5), '--json').stdout);
    expect(Math.abs(f.parameters.topHeight_m - 0.75)).toBeLessThanOrEqual(0.01);
  });

  it('refuses what is not furniture with exit 2 and one line', () => {
    const plane = meshGlb([0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1], [0, 2, 1, 0, 3, 2]);
    expect(oneErrorLine(chairfit('furniture', write('plane.glb', plane)), expect)).toMatch(/plane\.glb.*flat/);
    const pos = [], idx = [];
    const nu = 24, nv = 12;
    for (let i = 0; i <= nv; i++) for (let k = 0; k < nu; k++) {
      const th = Math.PI * i / nv, ph = 2 * Math.PI * k / nu;
      pos.push(0.4 * Math.sin(th) * Math.cos(ph), 0.4 * (1 + Math.cos(th)), 0.4 * Math.sin(th) * Math.sin(ph));
    }
    for (let i = 0; i < nv; i++) for (let k = 0; k < nu; k++) {
      const a = i * nu + k, b = i * nu + (k + 1) % nu;
      idx.push(a, a + nu, b, b, a + nu, b + nu);
    }
    expect(oneErrorLine(chairfit('furniture', write('ball.glb', meshGlb(pos, idx))), expect)).toMatch(/ball\.glb.*no flat/);
    // a bed-sized piece whose top slopes like a roof: no flat top to lie on
    const roof = meshGlb([-0.45, 0.3, -1, 0.45, 0.3, -1, 0, 0.7, -1, -0.45, 0.3, 1, 0.45, 0.3, 1, 0, 0.7, 1],
      [0, 2, 1, 3, 4, 5, 0, 3, 5, 0, 5, 2, 1, 2, 5, 1, 5, 4, 0, 1, 4, 0, 4, 3]);
    expect(oneErrorLine(chairfit('furniture', write('roof-bed.glb', roof)), expect)).toMatch(/roof-bed\.glb.*no flat/);
    expect(oneErrorLine(chairfit('furniture', write('empty.glb', new Uint8Array(0))), expect)).toMatch(/empty\.glb/);
    const nan = meshGlb([0, 0, 0, NaN, 1, 0, 0, 1, 1], [0, 1, 2]);
    expect(oneErrorLine(chairfit('furniture', write('nan.glb', nan)), expect)).toMatch(/nan\.glb/);
    expect(oneErrorLine(chairfit('furniture', join(dir, 'missing.glb')), expect)).toMatch(/missing\.glb/);
    expect(oneErrorLine(chairfit('furniture', write('t.glb', boxesGlb(TABLE)), '--scale', 'big'), expect)).toMatch(/--scale/);
  });
});

describe.skipIf(!HAS_CORPUS)('chairfit furniture on the corpus (../shared/corpus)', () => {
  const EXPECTED = {
    'office_desk.glb': 'desk', 'square_table.glb': 'table', 'filing_cabinet.glb': 'cabinet', 'chest_of_drawers_01.glb': 'cabinet',
    'kenney_bedSingle.glb': 'bed', 'kenney_desk.glb': 'desk', 'kenney_kitchenCabinet.glb': 'cabinet', 'kaykit/bed_single_A.gltf': 'bed',
  };
  for (const [file, kind] of Object.entries(EXPECTED)) {
    it(`${file} is a ${kind}`, () => {
      const r = chairfit('furniture', join(CORPUS, 'furniture', file), '--json');
      expect(r.code, r.stderr).toBe(0);
      const j = JSON.parse(r.stdout);
      expect(j.kind, r.stdout).toBe(kind);
      if (kind === 'cabinet' && file.startsWith('filing')) {
        expect(j.parameters.handles).toHaveLength(4);
        for (const h of j.parameters.handles) expect(h.opens).toMatch(/drawer/);
      }
      if (kind === 'bed') expect(j.warnings.some((w) => w.code === 'suspectScale')).toBe(true);  // game scale (corpus README)
    });
  }

  it('the corpus chairs are seating, never a table, with the seats `chairfit chair` gives', () => {
    for (const file of ['dining_chair_01.glb', 'office_chair.glb', 'park_bench.glb', 'pub_stool.glb', 'kenney_loungeSofa.glb']) {
      const r = chairfit('furniture', join(CORPUS, 'chairs', file), '--json');
      expect(r.code, r.stderr).toBe(0);
      const j = JSON.parse(r.stdout);
      expect(['chair', 'stool', 'bench', 'sofa', 'chaise'], `${file}: ${j.kind}`).toContain(j.kind);
      const c = JSON.parse(chairfit('chair', join(CORPUS, 'chairs', file), '--json').stdout);
      expect(j.seats).toEqual(c.seats);
    }
  });
});
