// Vite: the app lives in web/, static files (the generated catalogue) in public/, the site goes to dist/.
import { defineConfig } from 'vite';

export default defineConfig({
  root: 'web',
  publicDir: '../public',
  base: './',
  build: {
    outDir: '../dist', emptyOutDir: true, target: 'es2022', chunkSizeWarningLimit: 1000,
    rolldownOptions: {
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
