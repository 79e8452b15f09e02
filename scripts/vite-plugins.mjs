// The build's own Vite plugins (vite.config.js):
//   embedEntry()    the dev server answers /chairfit-embed.js (the embed's one script, a fixed name in the
//                   build) from web/src/embed/chairfit-embed.ts, so pages use the same tag in both
//   embedTypes()    the build puts the embed's custom-elements.json and chairfit-embed.d.ts beside
//                   chairfit-embed.js, for the editors and frameworks of the shops that copy dist/
//   serviceWorker() after the build, writes dist/sw.js: web/sw/sw.js with the list of every file written
//                   (dist/ minus sw.js and source maps) and a version hashed from their contents; the
//                   glTF decoders are listed apart, cached when first used rather than on install
import { createHash } from 'node:crypto';
import { readdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { join, relative, resolve, sep } from 'node:path';

export const EMBED_SCRIPT = 'chairfit-embed.js';

/** Serves /chairfit-embed.js from the embed's TypeScript entry in the dev server. */
export function embedEntry(source = '/src/embed/chairfit-embed.ts') {
  return {
    name: 'chairfit-embed-entry',
    apply: 'serve',
    configureServer(server) {
      server.middlewares.use((req, _res, next) => {
        if (req.url && req.url.split('?')[0].endsWith(`/${EMBED_SCRIPT}`)) req.url = source;
        next();
      });
    },
  };
}

/** Emits custom-elements.json and the embed's types (web/types/chairfit-embed.d.ts) into the build. */
export function embedTypes(root) {
  return {
    name: 'chairfit-embed-types',
    apply: 'build',
    generateBundle() {
      for (const [fileName, from] of [['custom-elements.json', 'custom-elements.json'], ['chairfit-embed.d.ts', 'web/types/chairfit-embed.d.ts']]) {
        this.emitFile({ type: 'asset', fileName, source: readFileSync(join(root, from), 'utf8') });
      }
    },
  };
}

function listFiles(dir) {
  const out = [];
  for (const name of readdirSync(dir).sort()) {
    const p = join(dir, name);
    if (statSync(p).isDirectory()) out.push(...listFiles(p));
    else out.push(p);
  }
  return out;
}

/**
 * Files the page loads only when a Draco or meshopt file arrives (web/src/decoders.ts, wasm/js/decompress.js):
 * a visitor who never opens one never downloads them, so the service worker caches them on first use.
 */
export const ON_DEMAND = /^assets\/(decompress_gltf|draco_decoder_gltf|draco_decoder_gltf_nodejs|meshopt_decoder)-[\w-]+\.(js|wasm)$/;

/**
 * The files of a built site (paths relative to its root, '/'-separated): `files` to precache, `onDemand`
 * to cache when first fetched, and a version hashed from all of them.
 */
export function precacheManifest(outDir, { exclude = (path) => path === 'sw.js' || path.endsWith('.map'), onDemand = ON_DEMAND } = {}) {
  const hash = createHash('sha256');
  const files = [];
  const lazy = [];
  for (const p of listFiles(outDir)) {
    const path = relative(outDir, p).split(sep).join('/');
    if (exclude(path)) continue;
    (onDemand.test(path) ? lazy : files).push(path);
    hash.update(path).update('\0').update(readFileSync(p)).update('\0');
  }
  return { files, onDemand: lazy, version: hash.digest('hex').slice(0, 16) };
}

/** sw.js's text: the template after the version and the two lists. */
export function serviceWorkerSource(template, { files, onDemand, version }) {
  return `// Written by the build (scripts/vite-plugins.mjs): ${files.length} files precached, ${onDemand.length} on demand.\n` +
    `const VERSION = ${JSON.stringify(version)};\nconst PRECACHE = ${JSON.stringify(files, null, 1)};\n` +
    `const ON_DEMAND = ${JSON.stringify(onDemand, null, 1)};\n` + template;
}

/** Writes sw.js into the build from `template` (web/sw/sw.js), with the precache list and version. */
export function serviceWorker(template) {
  let outDir = 'dist';
  return {
    name: 'chairfit-service-worker',
    apply: 'build',
    configResolved(config) { outDir = resolve(config.root, config.build.outDir); },
    writeBundle: {
      sequential: true,
      order: 'post',
      handler() {
        writeFileSync(join(outDir, 'sw.js'), serviceWorkerSource(readFileSync(template, 'utf8'), precacheManifest(outDir)));
      },
    },
  };
}
