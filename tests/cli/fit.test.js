// `chairfit fit` and `chairfit mpjpe`: the JSON names the README documents, the posed GLB, seats of
// a sofa, avatars from files, and bad input (exit 2, one stderr line naming the problem).
import { describe, it, expect, beforeAll } from 'vitest';
import { mkdtempSync, writeFileSync, readFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chairfit, ROOT } from './support/cli.js';
import { loadChairfitWithBodies } from '../../wasm/js/node.js';

const CORPUS_AVATAR = join(ROOT, '..', 'shared', 'corpus', 'avatars', 'RiggedFigure.glb');


let dir;
let core;
const MAN = ['--sex', 'male', '--stature-cm', '175.6', '--mass-kg', '85.5'];
beforeAll(async () => {
  dir = mkdtempSync(join(tmpdir(), 'chairfit-fit-'));
  core = await loadChairfitWithBodies();
  for (const kind of ['office', 'sofa3', 'stool'])
    writeFileSync(join(dir, `${kind}.glb`), core.generateChair(core.defaultChairDesign(kind)).glb);
});

describe('chairfit fit', () => {
  it('prints one JSON object with the fixed names, and writes the posed body', () => {
    const posed = join(dir, 'posed.glb');
    const r = chairfit('fit', '--chair', join(dir, 'office.glb'), ...MAN, '--json', '--posed', posed);
    expect(r.code, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    expect(Object.keys(j)).toEqual(expect.arrayContaining(['chair', 'avatar', 'pose', 'timings_ms']));
    expect(j.chair.seats).toHaveLength(1);
    expect(j.avatar.source).toBe('parametric');
    const p = j.pose;
    expect(Object.keys(p.joints)).toHaveLength(18);
    expect(Object.keys(p.angles_deg).sort()).toEqual(
      ['l_elbow', 'l_hipFlexion', 'l_knee', 'r_elbow', 'r_hipFlexion', 'r_knee', 'thighSpread', 'trunkRecline'].sort());
    expect(Object.keys(p.contacts_m2).sort()).toEqual(
      ['back-backrest', 'buttocks-seat', 'feet-floor', 'forearms-armrest', 'thighs-seat'].sort());
    for (const k of ['maxPenetration_m', 'iterations']) expect(typeof p[k]).toBe('number');
    expect(p.converged).toBe(true);
    expect(Object.keys(p.energy)).toEqual(expect.arrayContaining(['contact', 'collision', 'joint', 'total']));
    expect(p.maxPenetration_m).toBeLessThan(0.01);
    expect(p.contacts_m2['buttocks-seat']).toBeGreaterThan(0);
    expect(p.support.backOnBackrest).toBe(true);
    // The pelvis sits above the seat, between its front and the SRP.
    const seat = j.chair.seats[0];
    expect(p.joints.pelvis[1]).toBeGreaterThan(seat.referencePoint[1]);
    expect(p.joints.pelvis[2]).toBeGreaterThan(seat.referencePoint[2] - 0.05);
    expect(p.joints.pelvis[2]).toBeLessThan(seat.frontPoint[2]);
    const glb = readFileSync(posed);
    expect(glb.readUInt32LE(0)).toBe(0x46546c67);  // 'glTF'
  });

  it('prints readable text by default', () => {
    const r = chairfit('fit', '--chair', join(dir, 'stool.glb'), ...MAN);
    expect(r.code, r.stderr).toBe(0);
    expect(r.stdout).toMatch(/knees \d+ \/ \d+ deg/);
    // The mean man cannot reach the floor from the stool's 0.65 m seat: his feet rest on its foot ring
    // (Fig 13's hanging feet, carried by a rung where the frame has one).
    expect(r.stdout).toMatch(/feet (do not reach the floor|on the floor|on the footrest)/);
  });

  it('sits on the chosen seat of a sofa', () => {
    const xs = [0, 1, 2].map((seat) => {
      const r = chairfit('fit', '--chair', join(dir, 'sofa3.glb'), ...MAN, '--seat', String(seat), '--json');
      expect(r.code, r.stderr).toBe(0);
      const j = JSON.parse(r.stdout);
      expect(j.pose.seat).toBe(seat);
      return { pelvis: j.pose.joints.pelvis[0], centre: j.chair.seats[seat].centre[0] };
    });
    for (const { pelvis, centre } of xs) expect(Math.abs(pelvis - centre)).toBeLessThan(0.05);
  });

  it('fits with the pattern search when asked, the paper hill climbing by default', () => {
    const hill = JSON.parse(chairfit('fit', '--chair', join(dir, 'stool.glb'), ...MAN, '--json').stdout);
    const r = chairfit('fit', '--chair', join(dir, 'stool.glb'), ...MAN, '--optimizer', 'pattern-search', '--json');
    expect(r.code, r.stderr).toBe(0);
    const pattern = JSON.parse(r.stdout);
    expect(hill.pose.optimizer).toBe('hill-climbing');
    expect(pattern.pose.optimizer).toBe('pattern-search');
    expect(pattern.pose.evaluations).toBeGreaterThan(0);
    expect(pattern.pose.converged).toBe(true);
    expect(pattern.pose.maxPenetration_m).toBeLessThan(0.01);
  });

  it.skipIf(!existsSync(CORPUS_AVATAR))('fits an avatar file', () => {
    const r = chairfit('fit', '--chair', join(dir, 'office.glb'), '--avatar', CORPUS_AVATAR, '--stature-cm', '175', '--json');
    expect(r.code, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    expect(j.avatar.source).toBe('rigged');
    expect(Object.keys(j.pose.joints)).toHaveLength(18);
  });

  it.each([
    [['--sex', 'male', '--stature-cm', '175', '--mass-kg', '80'], /--chair/],
    [['--chair', 'CHAIR', '--seat', '5', ...MAN], /seat 5 does not exist/],
    [['--chair', 'CHAIR', '--seat=-1', ...MAN], /--seat must be a seat number/],
    [['--chair', 'CHAIR', '--seat', '-1', ...MAN], /--seat needs a value.*--seat=-1/],
    [['--chair', 'CHAIR', '--optimizer', 'newton', ...MAN], /--optimizer must be hill-climbing or pattern-search/],
    [['--chair', 'CHAIR'], /--sex/],
    [['--chair', 'CHAIR', '--sex', 'male', '--stature-cm', 'abc', '--mass-kg', '80'], /stature-cm/],
    [['--chair', 'nonexistent.glb', ...MAN], /nonexistent.glb: no such file/],
    [['--chair', 'CHAIR', '--avatar', 'JUNK'], /junk.txt/],
  ])('bad input %j: exit 2 and one line', (args, message) => {
    const junk = join(dir, 'junk.txt');
    writeFileSync(junk, 'this is not a model');
    const r = chairfit('fit', ...args.map((a) => (a === 'CHAIR' ? join(dir, 'office.glb') : a === 'JUNK' ? junk : a)));
    expect(r.code).toBe(2);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stderr).toMatch(message);
  });
});

describe('chairfit mpjpe', () => {
  it('is 0 for a pose and itself, and the mean joint distance otherwise', () => {
    const r = chairfit('fit', '--chair', join(dir, 'stool.glb'), ...MAN, '--json');
    const a = join(dir, 'a.json');
    writeFileSync(a, r.stdout);
    const j = JSON.parse(r.stdout);
    const moved = Object.fromEntries(Object.entries(j.pose.joints).map(([k, v]) => [k, [v[0], v[1] + 0.01, v[2]]]));
    const b = join(dir, 'b.json');
    writeFileSync(b, JSON.stringify(moved));
    expect(JSON.parse(chairfit('mpjpe', a, a, '--json').stdout).mpjpe_m).toBeCloseTo(0, 6);
    expect(JSON.parse(chairfit('mpjpe', a, b, '--json').stdout).mpjpe_m).toBeCloseTo(0.01, 4);
    const bad = join(dir, 'bad.json');
    writeFileSync(bad, '{"pelvis": [0, 0, 0]}');
    const e = chairfit('mpjpe', a, bad);
    expect(e.code).toBe(2);
    expect(e.stderr).toMatch(/18 joints/);
  });
});
