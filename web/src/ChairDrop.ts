// Open a chair of your own: drop a .glb (or a .gltf together with its .bin files) or choose it with the
// file button. Files are read in the browser and handed to the worker; they are never uploaded.
import { el } from './dom';
import { dragHasFiles, dropEntries, droppedFiles, fileZone } from './FileZone';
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
    const { zone, input } = fileZone({
      id: 'chair-file', accept: '.glb,.gltf,.bin,.png,.jpg,.jpeg,.webp,.ktx2,model/gltf-binary,model/gltf+json,image/*', button: 'Choose a .glb or .gltf file', buttonClass: 'button primary',
      folderButton: 'Choose a folder',
      dropText: 'Or drop it here: a .glb, or a .gltf with its .bin and texture files, or their folder. ', help: 'Files stay on this device: they are analysed in this page and never uploaded.',
    }, (files) => { void this.accept(files); });
    this.zone = zone;
    this.input = input;
    root.append(el('h3', 'subheading', 'Or your own chair'), this.zone);
    this.listenForDrops();
  }

  /** The whole window accepts a drop; the zone lights up while something is dragged over the page. */
  private listenForDrops(): void {
    window.addEventListener('dragenter', (e) => { if (dragHasFiles(e)) { e.preventDefault(); this.dragDepth++; this.zone.classList.toggle('dragging', !this.elsewhere(e.target)); } });
    window.addEventListener('dragover', (e) => {
      if (!dragHasFiles(e)) return;
      e.preventDefault();
      this.zone.classList.toggle('dragging', !this.elsewhere(e.target));
      if (e.dataTransfer && !this.elsewhere(e.target)) e.dataTransfer.dropEffect = 'copy';
    });
    window.addEventListener('dragleave', () => { if (--this.dragDepth <= 0) this.endDrag(); });
    window.addEventListener('drop', (e) => {
      if (!dragHasFiles(e)) return;
      if (this.elsewhere(e.target)) { this.endDrag(); return; }
      e.preventDefault();
      this.endDrag();
      if (!e.dataTransfer) return;
      const entries = dropEntries(e.dataTransfer);  // in the event: the browser empties the drop after it
      const list = [...e.dataTransfer.files];
      void droppedFiles(entries, list).then((files) => { if (files.length) void this.accept(files); },
        (err: unknown) => this.onError(list[0]?.name ?? 'the drop', `the folder could not be read (${err instanceof Error ? err.message : String(err)})`));
    });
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
