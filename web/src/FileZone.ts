// The file chooser both drop zones share (the chair's, the avatar's): a visually hidden file input, a label
// styled as a button that opens it, and a line of help ("Or drop it here…" is shown only where dropping works).
import { el } from './dom';

export interface FileZoneOptions {
  /** the input's id ("chair-file"); its help line is "<id>-help" */
  id: string;
  accept: string;
  button: string;
  buttonClass: string;
  /** the sentence about dropping, shown where drag and drop works */
  dropText: string;
  help: string;
}

/** A drop zone with its file input; `files` is called with what was chosen (the input is then cleared). */
export function fileZone(o: FileZoneOptions, files: (chosen: File[]) => void): { zone: HTMLElement; input: HTMLInputElement } {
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
  const help = el('p', 'muted small');
  help.id = `${o.id}-help`;
  help.append(el('span', 'drop-only', o.dropText), o.help);
  zone.append(input, label, help);
  input.addEventListener('change', () => {
    const chosen = [...(input.files ?? [])];
    input.value = '';  // choosing the same file again fires 'change' again
    if (chosen.length) files(chosen);
  });
  return { zone, input };
}

/** True when a drag carries files (not text or a link). */
export function dragHasFiles(e: DragEvent): boolean {
  return !!e.dataTransfer && [...e.dataTransfer.types].includes('Files');
}
