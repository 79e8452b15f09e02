// The embed's entry, built to dist/chairfit-embed.js (a stable name: the one script tag a store adds):
//   <script type="module" src="/chairfit-embed.js"></script>
//   <chair-fit chair="catalogue/office.glb"></chair-fit>
// Defines <chair-fit> and <chair-fit-body> (once each, even if the script is included twice). Its worker,
// wasm and the body model are fetched from beside this file, so the element works on any page of the site
// that serves it. Types: chairfit-embed.d.ts beside it; editors and frameworks: custom-elements.json.
import { ChairFitBodyElement } from './ChairFitBodyElement';
import { ChairFitElement, setAssetBase } from './ChairFitElement';

// This module is the entry chunk at the root of the site: the body pack is at ./data/ next to it. (In the
// dev server the same URL, /chairfit-embed.js, is served from the source by the embed's Vite plugin.)
setAssetBase(new URL(/* @vite-ignore */ './', import.meta.url));

if (!customElements.get('chair-fit')) customElements.define('chair-fit', ChairFitElement);
if (!customElements.get('chair-fit-body')) customElements.define('chair-fit-body', ChairFitBodyElement);

export { ChairFitBodyElement, ChairFitElement };
export type { ChairFitState, ErrorDetail, LoadDetail, ProgressDetail } from './ChairFitElement';
export type { ScoreDetail } from './fitSummary';

declare global {
  interface HTMLElementTagNameMap { 'chair-fit': ChairFitElement; 'chair-fit-body': ChairFitBodyElement }
  interface HTMLElementEventMap { score: CustomEvent<import('./fitSummary').ScoreDetail> }
}
