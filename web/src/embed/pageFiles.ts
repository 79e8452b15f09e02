// What <chair-fit> fetches, only ever from the page's own origin: the chair file named by its attribute
// (and, for a .gltf, the buffers it names beside it), and the body model's data from beside the embed script.
import calibration from '../../../data/body-calibration.json';
import { CoreError, type BodyData } from '../CoreClient';
import type { ModelFile } from '../modelFiles';

/** A chair file fetched for the element, with the address it came from. */
export interface PageChair extends ModelFile {
  /** the chair attribute resolved against the page */
  url: string;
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

/** One file of the page's own site; throws an Error whose message says what went wrong with `what`. */
async function fetchOwn(url: URL, what: string): Promise<Uint8Array> {
  let res: Response;
  try {
    res = await fetch(url, { credentials: 'same-origin' });
  } catch (err) {
    throw new Error(`${what} did not load (${err instanceof Error ? err.message : String(err)}).`);
  }
  if (!res.ok) throw new Error(`${what} did not load: the server answered ${res.status}${res.status === 404 ? ' (not found)' : ''}.`);
  // Servers that send their start page for any unknown path (single-page-app hosting) answer 200.
  if (/text\/html/i.test(res.headers.get('content-type') ?? '')) throw new Error(`${what} was not found: the server answered with a web page instead.`);
  return new Uint8Array(await res.arrayBuffer());
}

/** Buffer URIs of a .gltf that are files (data: URIs are read by the core itself); [] when it is a GLB or unreadable. */
function externalUris(bytes: Uint8Array): string[] {
  const isGlb = bytes.length >= 4 && bytes[0] === 0x67 && bytes[1] === 0x6c && bytes[2] === 0x54 && bytes[3] === 0x46;
  if (isGlb || bytes[0] !== 0x7b) return [];
  try {
    const json = JSON.parse(new TextDecoder().decode(bytes)) as { buffers?: { uri?: unknown }[] };
    return (json.buffers ?? []).map((b) => b.uri).filter((u): u is string => typeof u === 'string' && !u.startsWith('data:'));
  } catch {
    return [];  // the core says what is wrong with the file
  }
}

/** The chair file and, for a .gltf, the buffers it names, all from the page's own origin. */
export async function fetchChair(attr: string): Promise<PageChair> {
  let url: URL;
  try {
    url = new URL(attr, document.baseURI);
  } catch {
    throw new Error(`The chair attribute "${attr}" is not a URL.`);
  }
  const fileName = decodeURIComponent(url.pathname.split('/').pop() || '') || 'chair.glb';
  if (url.origin !== location.origin) {
    throw new Error(`The chair ${url.href} is on another site; chairfit loads chairs only from this page’s own site (${location.origin}).`);
  }
  const bytes = await fetchOwn(url, `The chair file ${fileName}`);
  const externals: Record<string, Uint8Array> = {};
  for (const uri of externalUris(bytes)) {
    const u = new URL(uri, url);
    if (u.origin !== location.origin) throw new Error(`${fileName} names a buffer on another site (${u.href}); chairfit loads only from this site.`);
    externals[uri] = await fetchOwn(u, `${fileName}’s buffer ${uri}`);
  }
  return { url: url.href, fileName, bytes, externals };
}
