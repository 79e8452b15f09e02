// `chairfit avatar`: a body from four numbers, its JSON, its bad inputs, and the
// written GLB, which three.js GLTFLoader must load as a SkinnedMesh over the 18 joints.
import { describe, it, expect, beforeAll } from 'vitest';
import { mkdtempSync, readFileSync, writeFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chairfit, ROOT } from './support/cli.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { loadChairfitWithBodies } from '../../wasm/js/node.js';

const JOINTS = ['pelvis', 'chest', 'neck', 'head', 'l_shoulder', 'l_elbow', 'l_wrist', 'r_shoulder', 'r_elbow', 'r_wrist',
  'l_hip', 'l_knee', 'l_ankle', 'l_toe', 'r_hip', 'r_knee', 'r_ankle', 'r_toe'];


let core;
beforeAll(async () => { core = await loadChairfitWithBodies(); });

describe('chairfit avatar (a body from numbers)', () => {
  it('prints the fixed JSON fields and meets the stature and mass', () => {
    const r = chairfit('avatar', '--sex', 'female', '--stature-cm', '163', '--mass-kg', '68', '--age', '40', '--json');
    expect(r.code, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    expect(j.source).toBe('parametric');
    expect(Object.keys(j.joints).sort()).toEqual([...JOINTS].sort());
    for (const k of ['stature_m', 'mass_kg', 'sittingHeight_m', 'poplitealHeight_m', 'buttockPoplitealLength_m', 'hipBreadthSitting_m',
      'sittingElbowHeight_m', 'shoulderBreadth_m', 'kneeHeight_m', 'thighThickness_m']) expect(j.anthropometry[k]).toBeGreaterThan(0);
    expect(j.anthropometry.stature_m).toBeCloseTo(1.63, 2);
    expect(j.anthropometry.mass_kg).toBeCloseTo(68, 0);
    expect(j.rig).toHaveProperty('unmapped');
    expect(Array.isArray(j.warnings)).toBe(true);
    // Anatomical order: head over chest over pelvis over knees over ankles; the person's left at +x.
    expect(j.joints.head[1]).toBeGreaterThan(j.joints.chest[1]);
    expect(j.joints.chest[1]).toBeGreaterThan(j.joints.pelvis[1]);
    expect(j.joints.l_knee[1]).toBeLessThan(j.joints.l_hip[1]);
    expect(j.joints.l_ankle[1]).toBeLessThan(j.joints.l_knee[1]);
    expect(j.joints.l_hip[0]).toBeGreaterThan(0);
  });

  it('honours a measurement the user gives', () => {
    const plain = JSON.parse(chairfit('avatar', '--sex', 'male', '--stature-cm', '180', '--mass-kg', '80', '--json').stdout);
    const given = JSON.parse(chairfit('avatar', '--sex', 'male', '--stature-cm', '180', '--mass-kg', '80', '--popliteal-cm', '42', '--json').stdout);
    expect(Math.abs(given.anthropometry.poplitealHeight_m - 0.42)).toBeLessThan(Math.abs(plain.anthropometry.poplitealHeight_m - 0.42));
  });

  const bad = {
    'no sex': [['--stature-cm', '163', '--mass-kg', '68'], /--sex/],
    'an unknown sex': [['--sex', 'x', '--stature-cm', '163', '--mass-kg', '68'], /female or male/],
    'no stature': [['--sex', 'male', '--mass-kg', '68'], /--stature-cm/],
    'a stature in metres by mistake': [['--sex', 'male', '--stature-cm', '1.75', '--mass-kg', '68'], /stature/],
    'a mass that is not a number': [['--sex', 'male', '--stature-cm', '175', '--mass-kg', 'heavy'], /--mass-kg/],
    'an impossible BMI': [['--sex', 'male', '--stature-cm', '175', '--mass-kg', '300'], /mass|BMI/],
  };
  for (const [what, [args, pattern]] of Object.entries(bad)) {
    it(`refuses ${what} with exit code 2 and one line`, () => {
      const r = chairfit('avatar', ...args);
      expect(r.code).toBe(2);
      expect(r.stderr.trim().split('\n').length).toBe(1);
      expect(r.stderr).toMatch(pattern);
    });
  }
});

describe('the written GLB', () => {
  it('loads in three.js GLTFLoader as a SkinnedMesh over the 18 joints', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'chairfit-avatar-'));
    const file = join(dir, 'body.glb');
    const r = chairfit('avatar', '--sex', 'male', '--stature-cm', '175.6', '--mass-kg', '85.5', '-o', file);
    expect(r.code, r.stderr).toBe(0);
    const bytes = readFileSync(file);
    const gltf = await new Promise((resolve, reject) =>
      new GLTFLoader().parse(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength), '', resolve, reject));
    const skinned = [];
    gltf.scene.traverse((o) => { if (o.isSkinnedMesh) skinned.push(o); });
    expect(skinned.length).toBe(1);
    const mesh = skinned[0];
    expect(mesh.skeleton.bones.map((b) => b.name)).toEqual(JOINTS);
    expect(mesh.geometry.attributes.skinIndex.count).toBe(mesh.geometry.attributes.position.count);
    mesh.geometry.computeBoundingBox();
    const size = mesh.geometry.boundingBox.max.y - mesh.geometry.boundingBox.min.y;
    expect(size).toBeCloseTo(1.756, 2);
  });
});

// ---- avatar files: the user's own avatar, and what bad input gets ----

async function bodyTriangles(params) {
  const { glb } = core.buildBody(params);
  const gltf = await new Promise((resolve, reject) =>
    new GLTFLoader().parse(glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength), '', resolve, reject));
  let mesh;
  gltf.scene.traverse((o) => { if (o.isSkinnedMesh) mesh = o; });
  return { positions: Array.from(mesh.geometry.attributes.position.array), indices: Array.from(mesh.geometry.index.array) };
}

function toObj(parts) {
  let v = '', f = '', base = 0;
  for (const { positions, indices, transform = (p) => p } of parts) {
    for (let i = 0; i < positions.length; i += 3) v += `v ${transform([positions[i], positions[i + 1], positions[i + 2]]).join(' ')}\n`;
    for (let i = 0; i < indices.length; i += 3) f += `f ${indices[i] + base + 1} ${indices[i + 1] + base + 1} ${indices[i + 2] + base + 1}\n`;
    base += positions.length / 3;
  }
  return v + f;
}

describe('chairfit avatar <file>', () => {
  let dir;
  beforeAll(() => { dir = mkdtempSync(join(tmpdir(), 'chairfit-avatar-files-')); });
  const write = (name, data) => { const p = join(dir, name); writeFileSync(p, data); return p; };

  it('rigs a standing body given as an unrigged OBJ scan', async () => {
    const body = await bodyTriangles({ sex: 'male', stature_m: 1.756, mass_kg: 85.5 });
    const r = chairfit('avatar', write('scan.obj', toObj([body])), '--json');
    expect(r.code, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    expect(j.source).toBe('scan');
    expect(j.anthropometry.stature_m).toBeCloseTo(1.756, 2);
    expect(j.joints.head[1]).toBeGreaterThan(j.joints.pelvis[1]);
  });

  it('rigs a scan normalised to height 1 and centred, with the stature given', async () => {
    const body = await bodyTriangles({ sex: 'female', stature_m: 1.63, mass_kg: 60 });
    const ys = body.positions.filter((_, i) => i % 3 === 1);
    const h = Math.max(...ys) - Math.min(...ys);
    const mid = (Math.max(...ys) + Math.min(...ys)) / 2;
    const file = write('height1.obj', toObj([{ ...body, transform: ([x, y, z]) => [x / h, (y - mid) / h, z / h] }]));
    const refused = chairfit('avatar', file);
    expect(refused.code).toBe(2);
    expect(refused.stderr).toMatch(/normalised to height 1: give your stature/);
    const r = chairfit('avatar', file, '--stature-cm', '163', '--json');
    expect(r.code, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    expect(j.source).toBe('scan');
    expect(j.anthropometry.stature_m).toBeCloseTo(1.63, 3);
    // The body at its true size: the knees about 0.27 of the stature up (Drillis & Contini 0.285).
    expect(j.joints.l_knee[1]).toBeGreaterThan(0.22 * 1.63);
    expect(j.joints.l_knee[1]).toBeLessThan(0.32 * 1.63);
    expect(j.joints.head[1]).toBeGreaterThan(j.joints.neck[1]);
  });

  const cesium = join(ROOT, '..', 'shared', 'corpus', 'avatars', 'CesiumMan.glb');
  it.skipIf(!existsSync(cesium))('reads the corpus avatars (rigged glTF)', () => {
    const f = cesium;
    const j = JSON.parse(chairfit('avatar', f, '--json').stdout);
    expect(j.source).toBe('rigged');
    expect(Object.keys(j.joints).length).toBe(18);
    expect(j.anthropometry.stature_m).toBeGreaterThan(1.49);
    expect(j.anthropometry.stature_m).toBeLessThan(1.53);
  });

  const badFiles = {
    'an unreadable file': async () => ['noise.glb', Uint8Array.from({ length: 300 }, (_, i) => (i * 7919) % 251), /not a glTF|JSON|binary|OBJ|PLY/],
    'a file with no triangles': async () => ['points.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\n', /no triangles/],
    'a chair given as an avatar': async () => ['chair.glb', core.generateChair(core.defaultChairDesign('dining')).glb, /person|humanoid|standing/],
    'two people in one file': async () => {
      const a = await bodyTriangles({ sex: 'female', stature_m: 1.63, mass_kg: 60 });
      return ['two.obj', toObj([a, { ...a, transform: ([x, y, z]) => [x + 1.2, y, z] }]), /two people/];
    },
    'a person lying down': async () => {
      const a = await bodyTriangles({ sex: 'female', stature_m: 1.63, mass_kg: 60 });
      // Head along +X: horizontal whether the file is read Y-up or Z-up (a Z-up scan is standing).
      return ['lying.obj', toObj([{ ...a, transform: ([x, y, z]) => [y, -x, z] }]), /lying/];
    },
  };
  for (const [what, make] of Object.entries(badFiles)) {
    it(`refuses ${what} with exit code 2 and one line`, async () => {
      const [name, data, pattern] = await make();
      const r = chairfit('avatar', write(name, data));
      expect(r.code, r.stdout).toBe(2);
      expect(r.stderr.trim().split('\n').length).toBe(1);
      expect(r.stderr).toMatch(pattern);
    });
  }
});
