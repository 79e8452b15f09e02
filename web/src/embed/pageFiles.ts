// What <chair-fit> fetches, and from where: the chair file its attribute names and, for a .gltf, the
// buffers and images it names beside it, from the page's own origin; with the crossorigin attribute (the
// store's opt-in for a CDN that allows the page by CORS) also from the chair's own origin, never from a
// third. Nothing else is requested: an address outside those is refused before any request. The body
// model's data comes from beside the embed script. Problems are typed (FileProblem), so the element says
// them in its language.
import calibration from '../../../data/body-calibration.json';
import { CoreError, type BodyData } from '../CoreClient';
import type { Words } from '../words/Words';
import type { ProductFile } from './productModel';

/** A chair file fetched for the element, with the address it came from. */
export interface PageChair extends ProductFile {
  /** the chair attribute resolved against the page */
  url: string;
}

/** The store's CORS opt-in (the crossorigin attribute); null: the page's own site only. */
export type CrossOrigin = 'anonymous' | 'use-credentials' | null;

/** Which file a problem is about: the chair itself, or one it names. */
export type FileRole = { fileName: string; uri?: string };

export type FileProblem =
  | { kind: 'not-a-url'; attr: string }
  | { kind: 'other-site'; href: string; origin: string }
  | { kind: 'resource-other-site'; fileName: string; href: string }
  | { kind: 'network'; file: FileRole; reason: string }
  | { kind: 'status'; file: FileRole; status: number }
  | { kind: 'web-page'; file: FileRole };

export class PageFileError extends Error {
  constructor(readonly problem: FileProblem) {
    super(`chairfit embed: ${problem.kind}`);
    this.name = 'PageFileError';
  }
}

/** A problem in the words of `w`. */
export function describeFileProblem(p: FileProblem, w: Words): string {
  const what = (f: FileRole): string => (f.uri ? w.chairResource(f.fileName, f.uri) : w.chairFile(f.fileName));
  switch (p.kind) {
    case 'not-a-url': return w.notAUrl(p.attr);
    case 'other-site': return w.otherSite(p.href, p.origin);
    case 'resource-other-site': return w.bufferOtherSite(p.fileName, p.href);
    case 'network': return w.didNotLoad(what(p.file), p.reason);
    case 'status': return w.serverAnswered(what(p.file), p.status);
    case 'web-page': return w.answeredWithPage(what(p.file));
  }
}

/** The body pack (data/body-pack.bin under `assetBase`) and the calibration bundled in the script. */
export async function fetchBodyData(assetBase: URL): Promise<BodyData> {
  const url = new URL('data/body-pack.bin', assetBase);
  let res: Response;
  try {
    res = await fetch(url, { credentials: 'same-origin' });
  } catch (err) {
    throw new CoreError('body-data', `the body model (${url.pathname}) did not load: ${err instanceof Error ? err.message : String(err)}`);
  }
  if (!res.ok) throw new CoreError('body-data', `the body model (${url.pathname}) did not load: HTTP ${res.status}`);
  return { pack: new Uint8Array(await res.arrayBuffer()), calibration };
}

/** How a URL on `origin` is fetched: the page's own with its cookies; the opted-in CDN by CORS. */
function requestInit(url: URL, crossOrigin: CrossOrigin): RequestInit {
  if (url.origin === location.origin) return { credentials: 'same-origin' };
  return { mode: 'cors', credentials: crossOrigin === 'use-credentials' ? 'include' : 'omit' };
}

/** One file; throws a PageFileError saying what went wrong with it. */
async function fetchFile(url: URL, file: FileRole, crossOrigin: CrossOrigin): Promise<Uint8Array> {
  let res: Response;
  try {
    res = await fetch(url, requestInit(url, crossOrigin));
  } catch (err) {
    throw new PageFileError({ kind: 'network', file, reason: err instanceof Error ? err.message : String(err) });
  }
  if (!res.ok) throw new PageFileError({ kind: 'status', file, status: res.status });
  // Servers that send their start page for any unknown path (single-page-app hosting) answer 200.
  if (/text\/html/i.test(res.headers.get('content-type') ?? '')) throw new PageFileError({ kind: 'web-page', file });
  return new Uint8Array(await res.arrayBuffer());
}

/** The buffer and image URIs of a .gltf that are files (data: URIs are inside it); none for a GLB or unreadable JSON. */
export function resourceUris(bytes: Uint8Array): { buffers: string[]; images: string[] } {
  const none = { buffers: [], images: [] };
  const isGlb = bytes.length >= 4 && bytes[0] === 0x67 && bytes[1] === 0x6c && bytes[2] === 0x54 && bytes[3] === 0x46;
  if (isGlb || bytes[0] !== 0x7b) return none;
  try {
    const json = JSON.parse(new TextDecoder().decode(bytes)) as { buffers?: { uri?: unknown }[]; images?: { uri?: unknown }[] };
    const files = (list: { uri?: unknown }[] | undefined): string[] =>
      [...new Set((list ?? []).map((b) => b.uri).filter((u): u is string => typeof u === 'string' && !u.startsWith('data:')))];
    return { buffers: files(json.buffers), images: files(json.images) };
  } catch {
    return none;  // the core says what is wrong with the file
  }
}

/**
 * The chair file and, for a .gltf, the buffers and images it names, from the page's own origin (or, with
 * `crossOrigin`, from the chair's own origin by CORS). Throws a PageFileError.
 */
export async function fetchChair(attr: string, crossOrigin: CrossOrigin = null): Promise<PageChair> {
  let url: URL;
  try {
    url = new URL(attr, document.baseURI);
  } catch {
    throw new PageFileError({ kind: 'not-a-url', attr });
  }
  if (url.protocol !== 'http:' && url.protocol !== 'https:' && url.origin !== location.origin) throw new PageFileError({ kind: 'not-a-url', attr });
  const fileName = decodeURIComponent(url.pathname.split('/').pop() || '') || 'chair.glb';
  const allowed = new Set([location.origin, ...(crossOrigin ? [url.origin] : [])]);
  if (!allowed.has(url.origin)) throw new PageFileError({ kind: 'other-site', href: url.href, origin: location.origin });
  const bytes = await fetchFile(url, { fileName }, crossOrigin);
  const { buffers, images } = resourceUris(bytes);
  const fetchAll = async (uris: string[]): Promise<Record<string, Uint8Array>> => {
    const out: Record<string, Uint8Array> = {};
    for (const uri of uris) {
      const u = new URL(uri, url);
      if (!allowed.has(u.origin) || (u.origin !== url.origin && u.origin !== location.origin)) {
        throw new PageFileError({ kind: 'resource-other-site', fileName, href: u.href });
      }
      out[uri] = await fetchFile(u, { fileName, uri }, crossOrigin);
    }
    return out;
  };
  const externals = await fetchAll(buffers);
  return { url: url.href, fileName, bytes, externals, images: await fetchAll(images) };
}
