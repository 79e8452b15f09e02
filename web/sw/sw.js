// chairfit's service worker: the site works offline after the first visit. Hand-written; the build
// (scripts/vite-plugins.mjs, serviceWorker()) puts before it the version, a hash of every file of the
// build, and two lists of paths relative to this file:
//   const VERSION = '3f2a…';
//   const PRECACHE = ['index.html', 'assets/three-….js', 'assets/chairfit_core-….wasm', 'data/body-pack.bin', ...];
//   const ON_DEMAND = ['assets/draco_decoder_gltf-….wasm', ...];
// Strategy:
// - install: every PRECACHE file (the app shell and the example page, the embed script, the scripts and
//   styles, the workers, the wasm, the body pack, the catalogue) into `chairfit-precache-<VERSION>`; one
//   failed download fails the install and the previous version stays in charge. ON_DEMAND files (the Draco
//   and meshopt decoders, which a visitor who never opens a compressed file never downloads) are copied
//   over from the previous version's cache when it has them.
// - activate: the other chairfit caches are deleted; open pages are taken over.
// - fetch, same origin, GET, inside this worker's scope only:
//     pages (navigations): the network first, so a new build shows as soon as it is online; the cached page
//       when the network fails;
//     PRECACHE files: the cache first (hashed names never change; the others change with VERSION);
//     ON_DEMAND files: the cache first, else the network, and the answer kept for next time;
//     anything else (other origins, POST, files not built): not touched, as if there were no worker.
// - No skipWaiting: a tab keeps the files it started with until every tab of the old version is closed.
/* global PRECACHE, ON_DEMAND, VERSION */
const CACHE_PREFIX = 'chairfit-precache-';
const CACHE = `${CACHE_PREFIX}${VERSION}`;
const scope = new URL('./', self.location.href);
const href = (path) => new URL(path, scope).href;
const precached = new Set(PRECACHE.map(href));
const onDemand = new Set(ON_DEMAND.map(href));

self.addEventListener('install', (event) => {
  event.waitUntil((async () => {
    const cache = await caches.open(CACHE);
    await cache.addAll(PRECACHE.map((p) => new Request(href(p), { cache: 'reload' })));
    for (const url of onDemand) {
      const old = await caches.match(url);
      if (old) await cache.put(url, old);
    }
  })());
});

self.addEventListener('activate', (event) => {
  event.waitUntil((async () => {
    for (const name of await caches.keys()) {
      if (name.startsWith(CACHE_PREFIX) && name !== CACHE) await caches.delete(name);
    }
    await self.clients.claim();
  })());
});

/** A URL without its query and fragment; a directory as its index.html. */
function keyOf(url) {
  const u = new URL(url);
  u.search = '';
  u.hash = '';
  if (u.pathname.endsWith('/')) u.pathname += 'index.html';
  return u.href;
}

self.addEventListener('fetch', (event) => {
  const request = event.request;
  if (request.method !== 'GET' || !request.url.startsWith(scope.href)) return;
  const key = keyOf(request.url);
  if (request.mode === 'navigate') {
    event.respondWith((async () => {
      try {
        return await fetch(request);
      } catch (err) {
        const page = await caches.open(CACHE).then((c) => c.match(key));
        if (page) return page;
        throw err;
      }
    })());
  } else if (precached.has(key)) {
    event.respondWith((async () => (await caches.open(CACHE).then((c) => c.match(key))) ?? fetch(request))());
  } else if (onDemand.has(key)) {
    event.respondWith((async () => {
      const cache = await caches.open(CACHE);
      const hit = await cache.match(key);
      if (hit) return hit;
      const response = await fetch(request);
      if (response.ok) await cache.put(key, response.clone());  // same origin: never opaque
      return response;
    })());
  }
});
