// The embed's entry, built to dist/chairfit-embed.js (a stable name: the one script tag a store adds):
//   <script type="module" src="/chairfit-embed.js"></script>
//   <chair-fit chair="catalogue/office.glb"></chair-fit>
// Defines <chair-fit> (once, even if the script is included twice). Its worker, wasm and the body model are
// fetched from beside this file, so the element works on any page of the site that serves it.
import { ChairFitElement, setAssetBase } from './ChairFitElement';

// This module is the entry chunk at the root of the site: the body pack is at ./data/ next to it. (In the
// dev server the same URL, /chairfit-embed.js, is served from the source by the embed's Vite plugin.)
setAssetBase(new URL(/* @vite-ignore */ './', import.meta.url));

if (!customElements.get('chair-fit')) customElements.define('chair-fit', ChairFitElement);

export { ChairFitElement };
export type { ChairFitState } from './ChairFitElement';
export type { ScoreDetail } from './fitSummary';

declare global {
  interface HTMLElementTagNameMap { 'chair-fit': ChairFitElement }
  interface HTMLElementEventMap { score: CustomEvent<import('./fitSummary').ScoreDetail> }
}
