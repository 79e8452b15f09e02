// The file chooser both drop zones share (the chair's, the avatar's): a visually hidden file input (several
// files at once), a label styled as a button that opens it, a second one that takes a whole folder (a
// .gltf with its .bin and texture files in subfolders), and a line of help ("Or drop it here…" is shown only
// where dropping works). A drop may hold files, folders or both: droppedFiles reads every file inside.
import { el } from './dom';

export interface FileZoneOptions {
  /** the input's id ("chair-file"); its help line is "<id>-help", the folder input "<id>-folder" */
  id: string;
  accept: string;
  button: string;
  buttonClass: string;
  /** the folder button's text ("Choose a folder") */
  folderButton: string;
  /** the sentence about dropping, shown where drag and drop works */
  dropText: string;
  help: string;
}

/** The most files read from a dropped folder (a model with its buffers and textures has a few dozen). */
export const MAX_DROPPED_FILES = 2000;

/** A drop zone with its file inputs; `files` is called with what was chosen (the input is then cleared). */
export function fileZone(o: FileZoneOptions, files: (chosen: File[]) => void): { zone: HTMLElement; input: HTMLInputElement; folderInput: HTMLInputElement } {
  const zone = el('div', 'drop-zone');
  const input = el('input');
  input.type = 'file';
  input.id = o.id;
  input.multiple = true;
  input.accept = o.accept;
  input.className = 'visually-hidden-input';
  input.setAttribute('aria-describedby', `${o.id}-help`);
  const label = el('label', o.buttonClass, o.button);
  label.htmlFor = input.id;
  const folderInput = el('input');
  folderInput.type = 'file';
  folderInput.id = `${o.id}-folder`;
  folderInput.multiple = true;
  folderInput.webkitdirectory = true;
  folderInput.className = 'visually-hidden-input';
  folderInput.setAttribute('aria-describedby', `${o.id}-help`);
  const folderLabel = el('label', 'button small-button folder-button', o.folderButton);
  folderLabel.htmlFor = folderInput.id;
  const buttons = el('div', 'file-buttons');
  buttons.append(input, label, folderInput, folderLabel);
  const help = el('p', 'muted small');
  help.id = `${o.id}-help`;
  help.append(el('span', 'drop-only', o.dropText), o.help);
  zone.append(buttons, help);
  for (const i of [input, folderInput]) {
    i.addEventListener('change', () => {
      const chosen = byDepth([...(i.files ?? [])]);
      i.value = '';  // choosing the same file again fires 'change' again
      if (chosen.length) files(chosen);
    });
  }
  return { zone, input, folderInput };
}

/** Files of a chosen folder, the shallowest first (the model at the folder's top before any in a subfolder). */
function byDepth(files: File[]): File[] {
  const depth = (f: File): number => (f.webkitRelativePath || f.name).split('/').length;
  return files.map((f, i) => ({ f, i })).sort((a, b) => depth(a.f) - depth(b.f) || a.i - b.i).map((x) => x.f);
}

/** True when a drag carries files (not text or a link). */
export function dragHasFiles(e: DragEvent): boolean {
  return !!e.dataTransfer && [...e.dataTransfer.types].includes('Files');
}

/** The parts of the File System API a drop's entries offer (FileSystemEntry and its two kinds). */
export interface DroppedEntry {
  isFile: boolean;
  isDirectory: boolean;
  name: string;
  file?: (ok: (f: File) => void, fail: (e: unknown) => void) => void;
  createReader?: () => { readEntries: (ok: (entries: DroppedEntry[]) => void, fail: (e: unknown) => void) => void };
}

/**
 * The entries of a drop. Must be called in the drop event itself (the browser empties the data after it);
 * null where the browser gives no entries (then the drop's plain file list is all there is).
 */
export function dropEntries(data: DataTransfer): DroppedEntry[] | null {
  const items = [...data.items].filter((i) => i.kind === 'file');
  if (items.length === 0 || typeof items[0].webkitGetAsEntry !== 'function') return null;
  const entries = items.map((i) => i.webkitGetAsEntry() as DroppedEntry | null).filter((e): e is DroppedEntry => e !== null);
  return entries.length === items.length ? entries : null;
}

/**
 * Every file of the dropped entries: the files, and the files inside each folder and its subfolders,
 * breadth first (a folder's own files before its subfolders'), at most `limit`.
 */
export async function filesOfEntries(entries: readonly DroppedEntry[], limit = MAX_DROPPED_FILES): Promise<File[]> {
  const out: File[] = [];
  let level: DroppedEntry[] = [...entries];
  while (level.length > 0 && out.length < limit) {
    for (const e of level) {
      if (out.length >= limit) break;
      if (e.isFile && e.file) out.push(await new Promise<File>((ok, fail) => e.file?.(ok, fail)));
    }
    const next: DroppedEntry[] = [];
    for (const d of level) {
      if (!d.isDirectory || !d.createReader) continue;
      const reader = d.createReader();
      // readEntries gives a folder in batches (100 in chromium) until an empty one.
      for (;;) {
        const batch = await new Promise<DroppedEntry[]>((ok, fail) => reader.readEntries(ok, fail));
        if (batch.length === 0) break;
        next.push(...batch);
      }
    }
    level = next;
  }
  return out;
}

/** The files of a drop, folders read through: `entries` from dropEntries (taken in the event), else the file list. */
export async function droppedFiles(entries: DroppedEntry[] | null, list: File[]): Promise<File[]> {
  if (!entries || entries.every((e) => e.isFile)) return list;
  return filesOfEntries(entries);
}
