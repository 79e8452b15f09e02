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

/** A new `tag` element with its properties set (`class` for the class name) and its children appended. */
export function h<K extends keyof HTMLElementTagNameMap>(tag: K, props: Partial<HTMLElementTagNameMap[K]> & { class?: string } = {},
  ...children: (Node | string)[]): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  const { class: cls, ...rest } = props;
  if (cls) e.className = cls;
  Object.assign(e, rest);
  e.append(...children);
  return e;
}
