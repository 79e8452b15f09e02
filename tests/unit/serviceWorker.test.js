// The offline parts of the build: the precache manifest of a built site (scripts/vite-plugins.mjs) and the
// service worker itself (web/sw/sw.js) run against a fake CacheStorage and fetch: install precaches every
// listed file (and fails on one missing), activate removes older versions only, pages come from the network
// first and from the cache offline, built files from the cache first, decoders cached when first used,
// and requests to other origins, outside the scope or not GET are left alone.
import { mkdtempSync, mkdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, describe, expect, it } from 'vitest';
import { precacheManifest, serviceWorkerSource } from '../../scripts/vite-plugins.mjs';

const TEMPLATE = readFileSync(new URL('../../web/sw/sw.js', import.meta.url), 'utf8');
const dirs = [];
afterAll(() => { for (const d of dirs) rmSync(d, { recursive: true, force: true }); });

function site(files) {
  const dir = mkdtempSync(join(tmpdir(), 'chairfit-sw-'));
  dirs.push(dir);
  for (const [path, text] of Object.entries(files)) {
    mkdirSync(join(dir, path, '..'), { recursive: true });
    writeFileSync(join(dir, path), text);
  }
  return dir;
}

const SITE = {
  'index.html': '<h1>app</h1>', 'example-product.html': '<h1>shop</h1>', 'chairfit-embed.js': 'embed', 'sw.js': 'old worker',
  'assets/three-AbC1.js': 'three', 'assets/three-AbC1.js.map': '{}', 'assets/chairfit_core-Xy_2.wasm': 'wasm',
  'assets/draco_decoder_gltf-Dy0AidmB.wasm': 'draco', 'assets/meshopt_decoder-DX.js': 'meshopt',
  'data/body-pack.bin': 'pack', 'catalogue/index.json': '{}', 'catalogue/office.glb': 'glb',
};

describe('precacheManifest', () => {
  it('lists every built file but sw.js and maps, the decoders apart, sorted', () => {
    const m = precacheManifest(site(SITE));
    expect(m.files).toEqual(['assets/chairfit_core-Xy_2.wasm', 'assets/three-AbC1.js', 'catalogue/index.json', 'catalogue/office.glb',
      'chairfit-embed.js', 'data/body-pack.bin', 'example-product.html', 'index.html']);
    expect(m.onDemand).toEqual(['assets/draco_decoder_gltf-Dy0AidmB.wasm', 'assets/meshopt_decoder-DX.js']);
    expect(m.version).toMatch(/^[0-9a-f]{16}$/);
  });
  it('has a new version when any file changes, the same one otherwise', () => {
    const a = precacheManifest(site(SITE)).version;
    expect(precacheManifest(site(SITE)).version).toBe(a);
    expect(precacheManifest(site({ ...SITE, 'catalogue/office.glb': 'glb2' })).version).not.toBe(a);
    expect(precacheManifest(site({ ...SITE, 'sw.js': 'another old worker' })).version).toBe(a);
  });
});

// --- a fake service worker global ---------------------------------------------------------------------

class FakeCache {
  constructor() { this.entries = new Map(); }
  async match(req) { const r = this.entries.get(typeof req === 'string' ? req : req.url); return r ? r.clone() : undefined; }
  async put(req, res) { this.entries.set(typeof req === 'string' ? req : req.url, res); }
  async addAll(requests) {
    const got = [];
    for (const r of requests) {
      const res = await this.fetch(r);
      if (!res.ok) throw new TypeError(`addAll: ${r.url} answered ${res.status}`);
      got.push([r.url, res]);
    }
    for (const [u, res] of got) this.entries.set(u, res);
  }
}

function environment(files, { origin = 'https://shop.test', path = '/app/' } = {}) {
  const scope = `${origin}${path}`;
  const server = new Map(Object.entries(files).map(([p, t]) => [`${scope}${p}`, t]));
  const net = { online: true, requests: [] };
  const fetch = async (req) => {
    const url = typeof req === 'string' ? req : req.url;
    net.requests.push({ url, cache: req.cache });
    if (!net.online) throw new TypeError('Failed to fetch');
    const u = new URL(url);
    const key = `${u.origin}${u.pathname.endsWith('/') ? `${u.pathname}index.html` : u.pathname}`;
    return server.has(key) ? new Response(server.get(key), { status: 200 }) : new Response('not found', { status: 404 });
  };
  const stores = new Map();
  const caches = {
    async open(name) { if (!stores.has(name)) { const c = new FakeCache(); c.fetch = fetch; stores.set(name, c); } return stores.get(name); },
    async keys() { return [...stores.keys()]; },
    async delete(name) { return stores.delete(name); },
    async match(url) { for (const c of stores.values()) { const r = await c.match(url); if (r) return r; } return undefined; },
  };
  const listeners = {};
  let claimed = false;
  const self = { location: { href: `${scope}sw.js` }, addEventListener: (t, f) => { listeners[t] = f; }, clients: { claim: async () => { claimed = true; } } };
  const load = (manifest) => new Function('self', 'caches', 'fetch', serviceWorkerSource(TEMPLATE, manifest))(self, caches, fetch);
  const lifecycle = async (type) => { let p; listeners[type]({ waitUntil: (x) => { p = x; } }); await p; };
  /** Dispatches a fetch event: the response, or null when the worker leaves the request alone. */
  const request = async (url, { method = 'GET', mode = 'cors' } = {}) => {
    let answer = null;
    listeners.fetch({ request: { url, method, mode, cache: 'default' }, respondWith: (p) => { answer = p; } });
    return answer ? (await answer).text() : null;
  };
  return { scope, net, stores, caches, load, lifecycle, request, claimed: () => claimed };
}

const FILES = { 'index.html': 'app', 'example-product.html': 'shop', 'assets/three-A.js': 'three', 'data/body-pack.bin': 'pack',
  'assets/draco_decoder_gltf-B.wasm': 'draco', 'notes.txt': 'not built' };
const MANIFEST = { version: 'v1', files: ['assets/three-A.js', 'data/body-pack.bin', 'example-product.html', 'index.html'], onDemand: ['assets/draco_decoder_gltf-B.wasm'] };

describe('the service worker', () => {
  it('install fetches every listed file past the HTTP cache into the versioned cache, decoders not', async () => {
    const env = environment(FILES);
    env.load(MANIFEST);
    await env.lifecycle('install');
    expect(await env.caches.keys()).toEqual(['chairfit-precache-v1']);
    expect([...env.stores.get('chairfit-precache-v1').entries.keys()].sort()).toEqual(MANIFEST.files.map((f) => `${env.scope}${f}`).sort());
    expect(env.net.requests.every((r) => r.cache === 'reload')).toBe(true);
    expect(env.net.requests.some((r) => /draco/.test(r.url))).toBe(false);
  });

  it('an install with a file missing on the server fails', async () => {
    const env = environment(FILES);
    env.load({ ...MANIFEST, files: [...MANIFEST.files, 'catalogue/gone.glb'] });
    await expect(env.lifecycle('install')).rejects.toThrow(/gone\.glb answered 404/);
  });

  it('activate removes older chairfit caches only, and takes over the open pages', async () => {
    const env = environment(FILES);
    await env.caches.open('chairfit-precache-old');
    await env.caches.open('the-shop-own-cache');
    env.load(MANIFEST);
    await env.lifecycle('install');
    await env.lifecycle('activate');
    expect((await env.caches.keys()).sort()).toEqual(['chairfit-precache-v1', 'the-shop-own-cache']);
    expect(env.claimed()).toBe(true);
  });

  it('pages: the network first, the cache offline (a directory is its index.html, the query ignored)', async () => {
    const env = environment({ ...FILES, 'index.html': 'app v2' });
    env.load(MANIFEST);
    await env.lifecycle('install');
    expect(await env.request(`${env.scope}`, { mode: 'navigate' })).toBe('app v2');
    env.net.online = false;
    expect(await env.request(`${env.scope}`, { mode: 'navigate' })).toBe('app v2');
    expect(await env.request(`${env.scope}example-product.html?colour=oak#fit`, { mode: 'navigate' })).toBe('shop');
    await expect(env.request(`${env.scope}nowhere.html`, { mode: 'navigate' })).rejects.toThrow('Failed to fetch');
  });

  it('built files come from the cache without a request; decoders are kept after their first use', async () => {
    const env = environment(FILES);
    env.load(MANIFEST);
    await env.lifecycle('install');
    const before = env.net.requests.length;
    expect(await env.request(`${env.scope}data/body-pack.bin`)).toBe('pack');
    expect(env.net.requests.length).toBe(before);
    expect(await env.request(`${env.scope}assets/draco_decoder_gltf-B.wasm`)).toBe('draco');
    expect(env.net.requests.length).toBe(before + 1);
    env.net.online = false;
    expect(await env.request(`${env.scope}assets/draco_decoder_gltf-B.wasm`)).toBe('draco');
  });

  it('a new version keeps the decoders the old one had cached', async () => {
    const env = environment(FILES);
    env.load(MANIFEST);
    await env.lifecycle('install');
    await env.request(`${env.scope}assets/draco_decoder_gltf-B.wasm`);
    env.load({ ...MANIFEST, version: 'v2' });
    await env.lifecycle('install');
    expect(await env.stores.get('chairfit-precache-v2').match(`${env.scope}assets/draco_decoder_gltf-B.wasm`)).toBeDefined();
  });

  it('leaves alone other origins, other paths of the origin, non-GET requests and files it did not build', async () => {
    const env = environment(FILES);
    env.load(MANIFEST);
    await env.lifecycle('install');
    expect(await env.request('https://cdn.example.com/three.js')).toBeNull();
    expect(await env.request('https://shop.test/checkout/index.html', { mode: 'navigate' })).toBeNull();
    expect(await env.request(`${env.scope}data/body-pack.bin`, { method: 'POST' })).toBeNull();
    expect(await env.request(`${env.scope}notes.txt`)).toBeNull();
  });
});
