// The DOM helpers the page's panels share.

/** A new `tag` element with an optional class and text. */
export function el<K extends keyof HTMLElementTagNameMap>(tag: K, className?: string, text?: string): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  if (className) e.className = className;
  if (text !== undefined) e.textContent = text;
  return e;
}

/** A table header cell for a row or a column (its `scope`, which screen readers follow). */
export function headerCell(scope: 'row' | 'col', className?: string, text?: string): HTMLTableCellElement {
  const th = el('th', className, text);
  th.scope = scope;
  return th;
}
