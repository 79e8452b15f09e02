// Hostile files: a glTF's buffer and image URIs stay inside the model's own folder (or are data: URIs);
// '..', absolute paths, URLs and symbolic links out of the folder are refused with exit 2 and one line;
// an unreadable file, a directory, a JSON of millions of values and an absurd triangle count are one line
// naming the file, never "internal error" with a stack.
import { describe, it, expect, beforeAll } from 'vitest';
import { mkdtempSync, mkdirSync, writeFileSync, symlinkSync, chmodSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { spawnSync } from 'node:child_process';
import { chairfit, oneErrorLine, CLI } from './support/cli.js';
import { loadChairfitNode } from '../../wasm/js/node.js';
import { unpackGlb, packGlb } from '../unit/support/glb.js';

let dir, models, glb;
const asRoot = process.getuid?.() === 0 && existsSync('/usr/bin/setpriv');

beforeAll(async () => {
  dir = mkdtempSync(join(tmpdir(), 'chairfit-hostile-'));
  models = join(dir, 'models');
  mkdirSync(models);
  const core = await loadChairfitNode();
  glb = core.generateChair(core.defaultChairDesign('stool')).glb;
  const { bin } = unpackGlb(glb);
  writeFileSync(join(dir, 'secret.bin'), bin);       // outside the models' folder
  writeFileSync(join(models, 'stool.bin'), bin);
});

/** A .gltf in the models folder whose buffer (and optionally an image) has the given URI. */
function gltfWith(name, { buffer = 'stool.bin', image = null } = {}) {
  const { json } = unpackGlb(glb);
  json.buffers = [{ byteLength: json.buffers[0].byteLength, uri: buffer }];
  if (image) json.images = [{ uri: image }];
  const file = join(models, name);
  writeFileSync(file, JSON.stringify(json));
  return file;
}

describe('buffer and image URIs', () => {
  it('a buffer beside the model is read', () => {
    const r = chairfit('chair', gltfWith('plain.gltf'), '--json');
    expect(r.code, r.stderr).toBe(0);
    expect(JSON.parse(r.stdout).seats.length).toBe(1);
  });

  it.each([
    ['../secret.bin', /buffer 0 URI '\.\.\/secret\.bin' climbs out of the model's folder/],
    ['%2E%2E/secret.bin', /buffer 0 URI '%2E%2E\/secret\.bin' climbs out/],
    ['sub/../../secret.bin', /climbs out/],
    ['ABSOLUTE', /is an absolute path/],
    ['http://127.0.0.1:9/stool.bin', /is a URL \(chairfit never fetches\)/],
    ['file:///etc/passwd', /is a URL/],
  ])('a buffer URI %s is refused', (uri, pattern) => {
    const u = uri === 'ABSOLUTE' ? join(dir, 'secret.bin') : uri;
    const line = oneErrorLine(chairfit('chair', gltfWith('evil.gltf', { buffer: u }), '--json'), expect);
    expect(line).toMatch(/^chairfit: \S+evil\.gltf: /);
    expect(line).toMatch(pattern);
    expect(line).toMatch(/refused/);
  });

  it('an image URI out of the folder is refused in a GLB too', () => {
    const { json, bin } = unpackGlb(glb);
    json.images = [{ uri: '../../../../etc/passwd' }];
    const file = join(models, 'image.glb');
    writeFileSync(file, packGlb(json, bin));
    expect(oneErrorLine(chairfit('chair', file), expect)).toMatch(/image\.glb: image 0 URI '\.\.\/\.\.\/\.\.\/\.\.\/etc\/passwd' climbs out.*refused/);
  });

  it('an image beside the model is fine (images are never read)', () => {
    const r = chairfit('chair', gltfWith('textured.gltf', { image: 'textures/wood.png' }), '--json');
    expect(r.code, r.stderr).toBe(0);
  });

  it('a symbolic link out of the folder is refused', () => {
    symlinkSync(join(dir, 'secret.bin'), join(models, 'link.bin'));
    expect(oneErrorLine(chairfit('chair', gltfWith('linked.gltf', { buffer: 'link.bin' })), expect))
      .toMatch(/linked\.gltf: buffer 0 URI 'link\.bin' leads outside the model's folder \(a symbolic link\): refused/);
  });
});

describe('errors that reach the command line: exit 2, one line naming the file', () => {
  it.skipIf(!asRoot)('a file the process may not read (run as nobody)', () => {
    const file = join(dir, 'private.glb');
    writeFileSync(file, glb);
    chmodSync(file, 0o600);
    chmodSync(dir, 0o755);
    const run = spawnAsNobody(['chair', file]);
    expect(oneErrorLine(run, expect)).toBe(`chairfit: ${file}: permission denied`);
  });

  it('a directory given as the chair', () => {
    expect(oneErrorLine(chairfit('chair', models), expect)).toBe(`chairfit: ${models}: is a directory, not a file`);
  });

  it('a glTF JSON of millions of values is refused before parsing, with its size', () => {
    const { json, bin } = unpackGlb(glb);
    json.extras = { junk: new Array(2_100_000).fill(0) };
    const file = join(dir, 'values.glb');
    writeFileSync(file, packGlb(json, bin));
    expect(oneErrorLine(chairfit('chair', file), expect)).toMatch(/values\.glb: the glTF JSON \(\d+\.\d MB\) has more than 2000000 values: refused before parsing/);
  });

  it('an accessor claiming 12 million indices is refused before anything is read', () => {
    const { json, bin } = unpackGlb(glb);
    const prim = json.meshes[0].primitives[0];
    json.accessors[prim.indices].count = 12_000_003;
    const file = join(dir, 'claims.glb');
    writeFileSync(file, packGlb(json, bin));
    expect(oneErrorLine(chairfit('chair', file), expect)).toMatch(/claims\.glb: more than 4000000 triangles/);
  });

  it('an output file that cannot be written', () => {
    const out = join(dir, 'no-such-folder', 'body.glb');
    expect(oneErrorLine(chairfit('avatar', '--sex', 'male', '--stature-cm', '175', '--mass-kg', '80', '-o', out), expect))
      .toBe(`chairfit: ${out}: its folder does not exist`);
  });
});

/** The CLI run as the unprivileged user nobody (root reads every file). */
function spawnAsNobody(args) {
  const r = spawnSync('/usr/bin/setpriv', ['--reuid=65534', '--regid=65534', '--clear-groups', process.execPath, CLI, ...args], { encoding: 'utf8', timeout: 120000 });
  return { code: r.status, stdout: r.stdout, stderr: r.stderr };
}
