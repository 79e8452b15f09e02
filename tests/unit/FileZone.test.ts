// Reading a drop (web/src/FileZone.ts): the files of dropped folders and their subfolders, breadth first,
// batches of a folder read until an empty one, at most the limit; plain files as they are.
import { describe, expect, it } from 'vitest';
import { droppedFiles, filesOfEntries, type DroppedEntry } from '../../web/src/FileZone';

const file = (name: string): DroppedEntry => ({ isFile: true, isDirectory: false, name, file: (ok) => ok(new File([name], name)) });
/** A folder whose reader gives its entries in batches of `batch` (chromium gives 100), then []. */
const folder = (name: string, children: DroppedEntry[], batch = 2): DroppedEntry => ({
  isFile: false, isDirectory: true, name,
  createReader: () => {
    let at = 0;
    return { readEntries: (ok) => { const b = children.slice(at, at + batch); at += b.length; ok(b); } };
  },
});
const names = (files: File[]) => files.map((f) => f.name);

describe('filesOfEntries', () => {
  it('reads a dropped folder and its subfolders, the shallow files first', async () => {
    const chair = folder('chair', [folder('textures', [file('wood.png'), file('fabric.jpg'), file('normal.png')]), file('chair.gltf'), folder('buffers', [file('chair.bin')])]);
    expect(names(await filesOfEntries([chair, file('readme.txt')]))).toEqual(['readme.txt', 'chair.gltf', 'wood.png', 'fabric.jpg', 'normal.png', 'chair.bin']);
  });

  it('stops at the limit', async () => {
    const many = folder('many', Array.from({ length: 50 }, (_, i) => file(`f${i}.png`)), 7);
    expect(await filesOfEntries([many], 10)).toHaveLength(10);
  });

  it('a folder that cannot be read rejects (the page says so)', async () => {
    const broken: DroppedEntry = { isFile: false, isDirectory: true, name: 'x', createReader: () => ({ readEntries: (_ok, fail) => fail(new Error('NotReadableError')) }) };
    await expect(filesOfEntries([broken])).rejects.toThrow('NotReadableError');
  });
});

describe('droppedFiles', () => {
  it('plain files (or no entries from the browser) are the drop\'s file list', async () => {
    const list = [new File(['a'], 'a.gltf'), new File(['b'], 'a.bin')];
    expect(await droppedFiles(null, list)).toBe(list);
    expect(await droppedFiles([file('a.gltf'), file('a.bin')], list)).toBe(list);
    expect(names(await droppedFiles([folder('d', [file('x.glb')])], []))).toEqual(['x.glb']);
  });
});
