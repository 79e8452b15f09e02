// Open a chair of your own: drop a .glb (or a .gltf together with its .bin files) or choose it with the
// file button. Files are read in the browser and handed to the worker; they are never uploaded.
import { MAX_FILE_BYTES } from './constants';

export interface ChairFile {
  fileName: string;
  bytes: Uint8Array;
  /** buffer URI as written in the .gltf -> bytes */
  externals: Record<string, Uint8Array>;
}

const lower = (s: string): string => s.toLowerCase();
const isModel = (f: File): boolean => /\.(glb|gltf)$/i.test(f.name);
const baseName = (uri: string): string => {
  let u = uri.split(/[?#]/)[0];
  try { u = decodeURIComponent(u); } catch { /* keep as written */ }
  return u.split(/[\\/]/).pop() ?? u;
};

/**
 * Buffer URIs (not data:) named in a .gltf's JSON; [] if it does not parse (the core will say why). A
 * meshopt fallback buffer is left out: it is never read, and exporters often do not write it.
 */
export function externalUrisOf(gltfBytes: Uint8Array): string[] {
  try {
    const json = JSON.parse(new TextDecoder().decode(gltfBytes)) as
      { buffers?: { uri?: unknown; extensions?: { EXT_meshopt_compression?: { fallback?: unknown } } }[] };
    return (json.buffers ?? [])
      .filter((b) => !b.extensions?.EXT_meshopt_compression?.fallback)
      .map((b) => b.uri)
      .filter((u): u is string => typeof u === 'string' && !u.startsWith('data:'));
  } catch {
    return [];
  }
}

/**
 * Reads the chosen files into one ChairFile. Throws an Error with a readable message when no model is
 * among them, a file is too big, or a .gltf's .bin is missing.
 */
export async function readChairFiles(files: File[]): Promise<ChairFile> {
  const model = files.find(isModel);
  if (!model) {
    const names = files.map((f) => f.name).join(', ') || 'nothing';
    throw new Error(`${names}: not a chair model. Choose a .glb file, or a .gltf file together with its .bin files.`);
  }
  for (const f of files) {
    if (f.size > MAX_FILE_BYTES) throw new Error(`${f.name} is ${(f.size / 1048576).toFixed(0)} MB; the largest file the analyser takes is ${MAX_FILE_BYTES / 1048576} MB.`);
  }
  const bytes = new Uint8Array(await model.arrayBuffer());
  const externals: Record<string, Uint8Array> = {};
  if (/\.gltf$/i.test(model.name)) {
    const others = files.filter((f) => f !== model);
    const missing: string[] = [];
    for (const uri of externalUrisOf(bytes)) {
      const want = lower(baseName(uri));
      const match = others.find((f) => lower(f.name) === want);
      if (match) externals[uri] = new Uint8Array(await match.arrayBuffer());
      else missing.push(baseName(uri));
    }
    if (missing.length > 0) {
      throw new Error(`${model.name} keeps its geometry in ${missing.join(', ')}. Choose or drop ${missing.length > 1 ? 'those files' : 'that file'} together with the .gltf.`);
    }
  }
  return { fileName: model.name, bytes, externals };
}

export class ChairDrop {
  readonly input: HTMLInputElement;
  private readonly zone: HTMLElement;
  private dragDepth = 0;

  constructor(root: HTMLElement, private readonly onFile: (file: ChairFile) => void,
    private readonly onError: (fileName: string, message: string) => void) {
    root.classList.add('chair-drop');
    const h = document.createElement('h2');
    h.textContent = 'Your own chair';
    this.zone = document.createElement('div');
    this.zone.className = 'drop-zone';
    this.input = document.createElement('input');
    this.input.type = 'file';
    this.input.id = 'chair-file';
    this.input.multiple = true;
    this.input.accept = '.glb,.gltf,.bin,model/gltf-binary,model/gltf+json';
    this.input.className = 'visually-hidden-input';
    this.input.setAttribute('aria-describedby', 'chair-file-help');
    const label = document.createElement('label');
    label.htmlFor = this.input.id;
    label.className = 'button primary';
    label.textContent = 'Choose a .glb or .gltf file';
    const help = document.createElement('p');
    help.id = 'chair-file-help';
    help.className = 'muted small';
    const dropText = document.createElement('span');
    dropText.className = 'drop-only';
    dropText.textContent = 'Or drop it here (a .gltf together with its .bin files). ';
    help.append(dropText, 'Files stay on this device: they are analysed in this page and never uploaded.');
    this.zone.append(this.input, label, help);
    root.append(h, this.zone);

    this.input.addEventListener('change', () => {
      const files = [...(this.input.files ?? [])];
      this.input.value = '';  // choosing the same file again fires 'change' again
      if (files.length) void this.accept(files);
    });
    // The whole window accepts a drop; the zone lights up while something is dragged over the page.
    window.addEventListener('dragenter', (e) => { if (this.hasFiles(e)) { e.preventDefault(); this.dragDepth++; this.zone.classList.add('dragging'); } });
    window.addEventListener('dragover', (e) => { if (this.hasFiles(e)) { e.preventDefault(); if (e.dataTransfer) e.dataTransfer.dropEffect = 'copy'; } });
    window.addEventListener('dragleave', () => { if (--this.dragDepth <= 0) this.endDrag(); });
    window.addEventListener('drop', (e) => {
      if (!this.hasFiles(e)) return;
      e.preventDefault();
      this.endDrag();
      const files = [...(e.dataTransfer?.files ?? [])];
      if (files.length) void this.accept(files);
    });
  }

  private hasFiles(e: DragEvent): boolean {
    return !!e.dataTransfer && [...e.dataTransfer.types].includes('Files');
  }

  private endDrag(): void {
    this.dragDepth = 0;
    this.zone.classList.remove('dragging');
  }

  private async accept(files: File[]): Promise<void> {
    const name = (files.find(isModel) ?? files[0]).name;
    try {
      this.onFile(await readChairFiles(files));
    } catch (err) {
      this.onError(name, err instanceof Error ? err.message : String(err));
    }
  }
}
