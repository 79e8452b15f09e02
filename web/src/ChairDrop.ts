// Open a chair of your own: drop a .glb (or a .gltf together with its .bin files) or choose it with the
// file button. Files are read in the browser and handed to the worker; they are never uploaded.
import { CHAIR_FILES, findModel, readModelFiles, type ModelFile } from './modelFiles';

export type ChairFile = ModelFile;

export class ChairDrop {
  readonly input: HTMLInputElement;
  private readonly zone: HTMLElement;
  private dragDepth = 0;

  /**
   * The whole window takes a dropped chair, except where `elsewhere(target)` says another drop zone
   * (the avatar's) is under the pointer.
   */
  constructor(root: HTMLElement, private readonly onFile: (file: ChairFile) => void,
    private readonly onError: (fileName: string, message: string) => void,
    private readonly elsewhere: (target: EventTarget | null) => boolean = () => false) {
    root.classList.add('chair-drop');
    const h = document.createElement('h3');
    h.className = 'subheading';
    h.textContent = 'Or your own chair';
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
    window.addEventListener('dragenter', (e) => { if (this.hasFiles(e)) { e.preventDefault(); this.dragDepth++; this.zone.classList.toggle('dragging', !this.elsewhere(e.target)); } });
    window.addEventListener('dragover', (e) => {
      if (!this.hasFiles(e)) return;
      e.preventDefault();
      this.zone.classList.toggle('dragging', !this.elsewhere(e.target));
      if (e.dataTransfer && !this.elsewhere(e.target)) e.dataTransfer.dropEffect = 'copy';
    });
    window.addEventListener('dragleave', () => { if (--this.dragDepth <= 0) this.endDrag(); });
    window.addEventListener('drop', (e) => {
      if (!this.hasFiles(e)) return;
      if (this.elsewhere(e.target)) { this.endDrag(); return; }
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
    const name = (findModel(files, CHAIR_FILES) ?? files[0]).name;
    try {
      this.onFile(await readModelFiles(files, CHAIR_FILES));
    } catch (err) {
      this.onError(name, err instanceof Error ? err.message : String(err));
    }
  }
}
