// The chair viewer's colour legend: one row per part group with its swatch; a group the chair shown has no
// triangles of is greyed out as "(none)", and "Not recognised" is listed only when some triangles are.
import { GROUP_COLOURS, GROUP_LABELS, type PartGroup } from './constants';
import { el } from './dom';

export class PartLegend {
  private readonly root: HTMLElement;

  constructor(host: HTMLElement) {
    this.root = el('div', 'legend');
    host.appendChild(this.root);
    this.show(null);
  }

  /** The legend for a chair's triangle count per group; null before any chair. */
  show(triangles: Record<PartGroup, number> | null): void {
    this.root.replaceChildren();
    const title = el('h2', 'visually-hidden', 'Colours of the parts');
    title.id = 'legend-title';
    const list = el('ul');
    list.setAttribute('aria-labelledby', title.id);
    for (const { group, label } of GROUP_LABELS) {
      const n = triangles?.[group] ?? 0;
      if (group === 'unknown' && n === 0) continue;
      const li = el('li');
      if (triangles && n === 0) li.className = 'absent';
      const swatch = el('span', 'swatch');
      swatch.style.background = GROUP_COLOURS[group];
      swatch.setAttribute('aria-hidden', 'true');
      li.append(swatch, el('span', undefined, triangles && n === 0 ? `${label} (none)` : label));
      li.dataset.group = group;
      list.appendChild(li);
    }
    this.root.append(title, list);
  }
}
