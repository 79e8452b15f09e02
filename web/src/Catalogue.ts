// The demo catalogue as the page uses it: its entries once index.json is read, and the chair files fetched
// so far (picking a chair, the ranking and the designer share them; the worker always gets copies).
import { loadCatalogue, type CatalogueEntry } from './CatalogueList';
import { Signal } from './Signal';

export class Catalogue {
  /** dispatched once the entries are read */
  readonly loaded = new Signal<readonly CatalogueEntry[]>();
  private list: CatalogueEntry[] = [];
  private readonly files = new Map<string, Uint8Array>();

  get entries(): readonly CatalogueEntry[] {
    return this.list;
  }

  /** Reads index.json (throws an Error with a readable message). */
  async load(): Promise<readonly CatalogueEntry[]> {
    this.list = await loadCatalogue();
    this.loaded.dispatch(this.list);
    return this.list;
  }

  byId(id: string): CatalogueEntry | undefined {
    return this.list.find((e) => e.id === id);
  }

  /** The first entry of a chair kind ("office", "stool", ...). */
  byKind(kind: string): CatalogueEntry | undefined {
    return this.list.find((e) => e.kind === kind);
  }

  /** The kinds of chair in the catalogue, each once, with the name of its first entry: [kind, name]. */
  kinds(): [string, string][] {
    const seen = new Map<string, string>();
    for (const e of this.list) if (e.kind && !seen.has(e.kind)) seen.set(e.kind, e.name);
    return [...seen];
  }

  /** The file name of an entry's GLB ("office.glb"). */
  fileName(entry: CatalogueEntry): string {
    return entry.file.split('/').pop() || `${entry.id}.glb`;
  }

  /** An entry's GLB: fetched the first time, a copy of the kept bytes after. Throws with the HTTP status. */
  async bytes(entry: CatalogueEntry): Promise<Uint8Array> {
    const kept = this.files.get(entry.id);
    if (kept) return kept.slice();
    const res = await fetch(entry.file);
    if (!res.ok) throw new Error(`HTTP ${res.status}`);
    const bytes = new Uint8Array(await res.arrayBuffer());
    this.files.set(entry.id, bytes.slice());
    return bytes;
  }
}
