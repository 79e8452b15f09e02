// Registers the site's service worker (dist/sw.js, written by the build: web/sw/sw.js) so that the app
// works offline after the first visit. Only in the built site: the dev server has no sw.js, and a worker
// caching the dev server's modules would serve stale code. A browser without service workers (or one that
// refuses them, e.g. some private modes) simply stays online-only.
export function registerServiceWorker(): void {
  if (!import.meta.env.PROD || !('serviceWorker' in navigator)) return;
  const register = (): void => {
    navigator.serviceWorker.register('./sw.js').catch((err: unknown) => {
      console.warn(`chairfit: offline use is not available (${err instanceof Error ? err.message : String(err)})`);
    });
  };
  // After the page's own downloads, so the precache does not compete with the first view.
  if (document.readyState === 'complete') register();
  else window.addEventListener('load', register, { once: true });
}

registerServiceWorker();
