// The build's own Vite plugins (vite.config.js):
//   embedEntry()    the dev server answers /chairfit-embed.js (the embed's one script, a fixed name in the
//                   build) from web/src/embed/chairfit-embed.ts, so pages use the same tag in both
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
