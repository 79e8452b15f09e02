// Vite: the app lives in web/, static files (the generated catalogue, the body pack) in public/, the site
// goes to dist/. Four entries: the app (index.html), the example product page, the example 60-product
// category page (shop.html), and the embed script with a
// fixed name (dist/chairfit-embed.js, the one script tag a store adds; its chunks, worker and wasm are
// hashed in assets/). After the build, dist/sw.js is written with the list of every file (offline).
import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';
import { EMBED_SCRIPT, embedEntry, embedTypes, serviceWorker } from './scripts/vite-plugins.mjs';

const here = (p) => fileURLToPath(new URL(p, import.meta.url));

export default defineConfig({
  root: 'web',
  publicDir: '../public',
  base: './',
  // Several pages, no client-side routes: an unknown path is a 404 (in the dev server and preview too).
  appType: 'mpa',
  plugins: [embedEntry(), embedTypes(here('.')), serviceWorker(here('./web/sw/sw.js'))],
  build: {
    outDir: '../dist', emptyOutDir: true, target: 'es2022', chunkSizeWarningLimit: 1000,
    rolldownOptions: {
      input: {
        index: here('./web/index.html'),
        'example-product': here('./web/example-product.html'),
        shop: here('./web/shop.html'),
        'chairfit-embed': here('./web/src/embed/chairfit-embed.ts'),
      },
      // The embed script keeps its name (pages link to it); every other chunk is content-hashed.
      // three.js, shared by the app and the embed, is a chunk of its own.
      output: {
        entryFileNames: (chunk) => (chunk.name === 'chairfit-embed' ? EMBED_SCRIPT : 'assets/[name]-[hash].js'),
        codeSplitting: { groups: [{ name: 'three', test: /[\\/]node_modules[\\/]three[\\/]/ }] },
      },
      // draco3dgltf's decoder and glTF Transform name node's fs/path on code paths the browser never takes
      // (web/src/decoders.ts hands the decoder its wasm URL); Vite stubs them out and says so. Only that is
      // hushed. (The worker bundle's logs come through here too.)
      onLog(level, log, handler) {
        if (/externalized for browser compatibility/.test(log.message) && /draco3dgltf|@gltf-transform/.test(log.message)) return;
        handler(level, log);
      },
    },
  },
  worker: { format: 'es' },
  // The decompression chunk's dependencies, pre-bundled up front: found only when a compressed file
  // arrives, they would otherwise make the dev server re-optimise and reload the page at that moment.
  optimizeDeps: {
    include: ['@gltf-transform/core', '@gltf-transform/extensions', 'meshoptimizer/decoder', 'draco3dgltf/draco_decoder_gltf_nodejs.js'],
  },
  server: { host: '127.0.0.1', port: 5173, strictPort: true, fs: { allow: ['..'] } },
  preview: { host: '127.0.0.1', port: 4173, strictPort: true },
});
