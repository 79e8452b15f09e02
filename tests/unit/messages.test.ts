// The core's messages as sentences, and the avatar problems explained.
import { describe, expect, it } from 'vitest';
import { avatarProblem, readableMessage } from '../../web/src/messages';

describe('readableMessage', () => {
  it('drops the component and file prefix and makes a sentence', () => {
    expect(readableMessage(new Error('chairfit chair: a.glb: no seat found'), 'a.glb')).toBe('No seat found.');
    expect(readableMessage(new Error('chairfit avatar: body: stature 0.50 m is outside the supported 1.0-2.3 m'), '')).toBe('Body: stature 0.50 m is outside the supported 1.0-2.3 m.');
    expect(readableMessage('plain', 'x')).toBe('Plain.');
    expect(readableMessage(new Error(''), 'x')).toBe('Unknown error.');
  });
});

describe('avatarProblem', () => {
  const err = (file: string, m: string) => new Error(`chairfit avatar: ${file}: ${m}`);
  it('asks for the height of a normalised scan or one in unknown units', () => {
    for (const m of ['the scan is normalised to height 1: give your stature', 'cannot tell the units (height 0.35 in file units is no plausible stature in m, dm, cm, mm or inches): give stature_m']) {
      const p = avatarProblem(err('scan.obj', m), 'scan.obj');
      expect(p.needsStature).toBe(true);
      expect(p.detail).toMatch(/height/);
    }
  });
  it('says that junk named .glb is not a readable file, not "OBJ: no vertices"', () => {
    for (const m of ['OBJ: no vertices', 'OBJ: binary data, not an OBJ text file', 'OBJ: bad coordinate "\u0001" (line 1)']) {
      const p = avatarProblem(err('broken.glb', m), 'broken.glb');
      expect(p.title).toBe('broken.glb is not a file chairfit can read');
      expect(p.detail).not.toMatch(/OBJ:/);
      expect(p.needsStature).toBe(false);
    }
    // Named .obj, the OBJ reader's words are the right ones.
    expect(avatarProblem(err('b.obj', 'OBJ: binary data, not an OBJ text file'), 'b.obj').detail).toMatch(/not an OBJ text file/);
  });
  it('explains a chair, two people, a person lying down, and passes other messages on', () => {
    expect(avatarProblem(err('c.glb', 'this does not look like a standing person (no two legs below and one head above)'), 'c.glb').detail).toMatch(/not a chair/);
    expect(avatarProblem(err('two.obj', 'two people in one file: rig one person per scan'), 'two.obj').title).toMatch(/more than one person/);
    expect(avatarProblem(err('l.obj', 'the person is lying down: rig a standing scan'), 'l.obj').title).toMatch(/lying down/);
    const t = avatarProblem(err('t.glb', 'truncated GLB: header says 914476 bytes but the file has 200 bytes'), 't.glb');
    expect(t).toEqual({ title: 'Could not read t.glb', detail: 'Truncated GLB: header says 914476 bytes but the file has 200 bytes.', needsStature: false });
  });
});
