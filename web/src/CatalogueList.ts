// The demo catalogue (public/catalogue/index.json, written by scripts/make-catalogue.mjs) as a list of
// buttons, each with the chair's thumbnail (a PNG rendered at setup from the same generated GLB).
export interface CatalogueEntry {
  id: string;
  name: string;
  kind: string;
  /** path relative to the page, e.g. "catalogue/office.glb" */
  file: string;
  /** path of a PNG picture of the chair, relative to the page */
  thumbnail?: string;
  design?: Record<string, unknown>;
  expected?: Record<string, unknown>;
}

/** Fetches and checks the catalogue index; throws an Error with a readable message. */
export async function loadCatalogue(url = 'catalogue/index.json'): Promise<CatalogueEntry[]> {
  let res: Response;
  try {
    res = await fetch(url);
  } catch (err) {
    throw new Error(`could not load the demo catalogue (${url}): ${String(err)}`);
  }
  if (!res.ok) throw new Error(`could not load the demo catalogue (${url}): HTTP ${res.status}. Run "node scripts/setup.mjs" to generate it.`);
  const data = (await res.json()) as { chairs?: unknown };
  if (!Array.isArray(data.chairs)) throw new Error(`the demo catalogue (${url}) has no "chairs" list`);
  return data.chairs.filter((c): c is CatalogueEntry =>
    typeof c === 'object' && c !== null && typeof (c as CatalogueEntry).id === 'string' &&
    typeof (c as CatalogueEntry).file === 'string');
}

export class CatalogueList {
  private readonly list: HTMLUListElement;
  private readonly buttons = new Map<string, HTMLButtonElement>();

  constructor(root: HTMLElement, private readonly onPick: (entry: CatalogueEntry) => void) {
    root.classList.add('catalogue');
    const h = document.createElement('h2');
    h.id = 'catalogue-heading';
    h.className = 'section-heading';
    h.textContent = 'The chair';
    this.list = document.createElement('ul');
    this.list.className = 'catalogue-list';
    this.list.setAttribute('aria-labelledby', h.id);
    root.append(h, this.list);
  }

  setEntries(entries: CatalogueEntry[]): void {
    this.list.replaceChildren();
    this.buttons.clear();
    for (const entry of entries) {
      const li = document.createElement('li');
      const b = document.createElement('button');
      b.type = 'button';
      b.className = 'catalogue-button';
      b.dataset.chair = entry.id;
      if (entry.thumbnail) {
        const img = document.createElement('img');
        img.className = 'catalogue-thumb';
        img.src = entry.thumbnail;
        img.alt = '';  // the button's text names the chair
        img.width = 72;
        img.height = 72;
        img.loading = 'lazy';
        img.decoding = 'async';
        b.appendChild(img);
      }
      const name = document.createElement('span');
      name.className = 'catalogue-name';
      name.textContent = entry.name || entry.id;
      b.appendChild(name);
      b.setAttribute('aria-pressed', 'false');
      b.addEventListener('click', () => this.onPick(entry));
      li.appendChild(b);
      this.list.appendChild(li);
      this.buttons.set(entry.id, b);
    }
  }

  /** Marks the chair shown (null: a file of the user's own). */
  setSelected(id: string | null): void {
    for (const [key, b] of this.buttons) b.setAttribute('aria-pressed', String(key === id));
  }

  setBusy(busy: boolean): void {
    this.list.setAttribute('aria-busy', String(busy));
  }
}
