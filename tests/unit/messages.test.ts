// The core's messages as sentences, and the avatar problems explained.
import { describe, expect, it } from 'vitest';
import { avatarProblem, fitProblem, readableMessage } from '../../web/src/messages';
import { CoreError } from '../../web/src/CoreClient';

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
    // Junk that happens to start with "{" is read as glTF text and fails as JSON: the same plain words.
    const json = avatarProblem(err('broken.glb', 'bad JSON: the glTF text does not parse'), 'broken.glb');
    expect(json.title).toBe('broken.glb is not a file chairfit can read');
    expect(json.detail).toMatch(/does not parse/);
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

describe('fitProblem', () => {
  const core = (code: string, m: string) => new CoreError(code, m);
  it('a chair without a seat: says so, names the chair, offers what to do', () => {
    const p = fitProblem(core('no-seat', 'chairfit fit: the seat pan has no top surface the body could rest on'), 'odd.glb', 'odd.glb', null);
    expect(p.kind).toBe('chair');
    expect(p.title).toBe('No seat found on odd.glb');
    expect(p.detail).toMatch(/^The seat pan has no top surface the body could rest on\. .*Pick another chair/);
  });
  it('an unreadable avatar: explained as for the avatar panel, with the way back to the numbers', () => {
    const p = fitProblem(core('invalid-input', 'chairfit fit: me.glb: OBJ: no vertices'), 'office.glb', 'Office chair', 'me.glb');
    expect(p.kind).toBe('avatar');
    expect(p.title).toBe('me.glb is not a file chairfit can read');
    expect(p.detail).toMatch(/body from your numbers/);
  });
  it('a broken chair file, numbers the body model refuses, a stopped worker, anything else', () => {
    expect(fitProblem(core('invalid-input', 'chairfit fit: c.glb: truncated GLB'), 'c.glb', 'My chair', null)).toMatchObject({ kind: 'chair', title: 'Could not fit My chair', detail: expect.stringMatching(/^Truncated GLB\. Pick another chair/) });
    expect(fitProblem(core('invalid-input', 'chairfit fit: seat 3 does not exist: the chair has 1 seat'), 'c.glb', 'Sofa', null).title).toBe('Sofa has no such seat');
    expect(fitProblem(core('invalid-input', 'body: stature 0.50 m is outside the supported 1.0-2.3 m'), 'c.glb', 'C', null)).toMatchObject({ kind: 'body', detail: expect.stringMatching(/Check your numbers/) });
    expect(fitProblem(core('worker-failed', 'chairfit worker stopped: out of memory'), 'c.glb', 'C', null)).toMatchObject({ kind: 'stopped', detail: expect.stringMatching(/out of memory.*Try it/) });
    expect(fitProblem(new Error('odd'), 'c.glb', 'C', null)).toMatchObject({ kind: 'other', title: 'The fit did not work', detail: 'Odd. Try it again, or pick another chair.' });
  });
});
