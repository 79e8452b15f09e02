// End-to-end test of the embed and of offline use, in Debian's chromium (scripts/test.mjs runs it after run.mjs):
//   npx vite build --config vite.config.js && node tests/e2e/embed.mjs
// Serves dist/ with vite's preview() on 127.0.0.1 at a free port (or uses E2E_URL) and checks:
//   1. the example product page: <chair-fit> draws the chair (pixels), the shop's rude global styles do not
//      reach inside it (a button's background is not red, fonts, inputs, canvas) and it does not change the
//      shop's own; the body form shows the stored body; "Try it" gives a `score` event whose pose has 18
//      joints (with the core's scores), the seated body is drawn and the fit said in words;
//      a new height is saved; a new chair attribute reruns the fit; units="imperial"; a 404, a non-chair,
//      a bad body attribute and another site's chair show readable messages inside the element.
//   2. offline: the app loaded once (the service worker installs and precaches), the browser context set
//      offline, reloaded: the app still loads and analyses the demo chair, builds the body; the example
//      page still fits.
// No console errors, no request outside the origin. Screenshots: tests/e2e/out/embed-*.png, offline.png.
// Prints one line per check and "N passed, N failed"; exit 1 on failure.
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { CHROMIUM, DESKTOP, checkRun, serveApp } from './support/checks.mjs';
import { canvasPixels } from './support/page.mjs';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const OUT = join(ROOT, 'tests', 'e2e', 'out');
const HARD_TIMEOUT_MS = 240_000;
/** the embed view's clear colour (web/src/embed/ProductView.ts EMBED_CLEAR_COLOUR) */
const EMBED_CLEAR = '#f1f3f6';
process.chdir(ROOT);

const { check, secs, finish } = checkRun(HARD_TIMEOUT_MS);

const { chromium } = await import('playwright-core');

/** The element's canvas pixels (support/page.mjs canvasPixels); `body` is the clay body (red well above blue). */
async function embedPixels(page, selector = 'chair-fit') {
  const p = await canvasPixels(page, 'canvas', { shadowHost: selector, clear: EMBED_CLEAR });
  return p && { ...p, body: p.warm };
}
const pct = (x) => `${(x * 100).toFixed(1)}%`;
const elState = (page, sel = 'chair-fit') => page.evaluate((s) => { const e = document.querySelector(s); return e ? { state: e.state, error: e.error } : null; }, sel);
async function waitState(page, states, sel = 'chair-fit', timeout = 60_000) {
  await page.waitForFunction(([s, st]) => st.includes(document.querySelector(s)?.state), [sel, states], { timeout }).catch(() => {});
  return elState(page, sel);
}
const shadowText = (page, sel, inner) => page.evaluate(([s, i]) => document.querySelector(s)?.shadowRoot?.querySelector(i)?.textContent ?? '', [sel, inner]);

/** Records console errors of the pages and workers, requests outside the origin, failed requests. */
function watch(context, origin, expectedFailures = () => false) {
  const log = { consoleErrors: [], foreign: [], failedRequests: [] };
  const onPage = (page) => {
    page.on('console', (m) => {
      if (m.type() !== 'error') return;
      if (expectedFailures(m.location()?.url ?? '', m.text())) return;
      log.consoleErrors.push(m.text());
    });
    page.on('pageerror', (e) => log.consoleErrors.push(`page error: ${e.message}`));
    page.on('worker', (w) => w.on('console', (m) => { if (m.type() === 'error') log.consoleErrors.push(`worker: ${m.text()}`); }));
  };
  context.pages().forEach(onPage);
  context.on('page', onPage);
  context.on('serviceworker', (w) => w.on('console', (m) => { if (m.type() === 'error') log.consoleErrors.push(`service worker: ${m.text()}`); }));
  context.on('request', (r) => {
    const u = r.url();
    if (u.startsWith('data:') || u.startsWith('blob:')) return;
    if (new URL(u).origin !== origin) log.foreign.push(u);
  });
  context.on('requestfailed', (r) => { if (!expectedFailures(r.url(), r.failure()?.errorText ?? '')) log.failedRequests.push(`${r.url()}: ${r.failure()?.errorText}`); });
  context.on('response', (r) => { if (r.status() >= 400 && !expectedFailures(r.url(), String(r.status()))) log.failedRequests.push(`${r.url()}: HTTP ${r.status()}`); });
  return log;
}

let server = null;  // serveApp's: the app under test
let browser = null;
const timings = {};
const logs = {};

try {
  server = await serveApp(['example-product.html', 'sw.js']);
  const url = server.url;
  const origin = new URL(url).origin;
  const exampleUrl = new URL('example-product.html', url).href;
  mkdirSync(OUT, { recursive: true });
  browser = await chromium.launch(CHROMIUM);

  // --- 1. the example product page ------------------------------------------------------------------
  {
    // en-GB: metric by default (en-US would start in ft, in and lb). No service worker: this part is about the page.
    const context = await browser.newContext({ viewport: { width: 1280, height: 900 }, deviceScaleFactor: 1, locale: 'en-GB', serviceWorkers: 'block' });
    // The error checks ask for a missing chair on purpose: its 404 is expected, nothing else.
    const log = watch(context, origin, (u, text) => /missing\.glb/.test(u) || (/404/.test(text) && /missing\.glb/.test(u)));
    logs.example = log;
    const page = await context.newPage();
    const tLoad = Date.now();
    await page.goto(exampleUrl, { waitUntil: 'load' });
    const defined = await page.evaluate(() => !!customElements.get('chair-fit'));
    check('the one script tag defines <chair-fit>', defined);
    const s0 = await waitState(page, ['ready', 'error'], 'chair-fit', 45_000);
    timings.embedChairShown_s = Number(secs(tLoad));
    check('the element analyses its chair', s0?.state === 'ready', `${s0?.state}${s0?.error ? `: ${s0.error}` : ''}, ${timings.embedChairShown_s} s after the page load`);
    const p0 = await embedPixels(page);
    check('the element draws the chair (> 3% of its view differs from the clear colour)', !!p0 && p0.drawn > 0.03 && p0.visible,
      p0 ? `${pct(p0.drawn)} of ${p0.w}x${p0.h}, canvas ${p0.visible ? 'visible' : 'hidden'}` : 'no canvas');
    const chairLine = await shadowText(page, 'chair-fit', '.chair-line');
    check('the chair\'s seat is described', /Seat \d+\.\d cm high, \d+\.\d cm deep, \d+\.\d cm wide/.test(chairLine), JSON.stringify(chairLine));

    // Host styles: none inside, and the element leaves the shop's own alone.
    const styles = await page.evaluate(() => {
      const root = document.querySelector('chair-fit').shadowRoot;
      const cs = (el) => getComputedStyle(el);
      const tryB = root.querySelector('.try');
      const input = root.querySelector('input#weight');
      const cf = root.querySelector('.cf');
      const shop = document.getElementById('add-to-basket');
      return {
        tryBg: cs(tryB).backgroundColor, tryFont: cs(tryB).fontFamily, tryBorder: cs(tryB).borderTopWidth,
        cfFont: cs(cf).fontFamily, cfSize: cs(cf).fontSize, cfBox: cs(cf).boxSizing,
        inputBorder: cs(input).borderTopStyle, canvas: cs(root.querySelector('canvas')).display,
        liLine: cs(root.querySelector('.view')).lineHeight,
        shopBg: cs(shop).backgroundColor, shopFont: cs(shop).fontFamily, bodyFont: cs(document.body).fontSize,
      };
    });
    check('host styles do not leak in: "Try it" is not red', styles.tryBg !== 'rgb(255, 0, 0)' && styles.tryBg === 'rgb(10, 88, 168)', styles.tryBg);
    check('host styles do not leak in: fonts, box model, inputs, canvas',
      !/serif/.test(styles.cfFont.replace(/sans-serif/g, '')) && styles.cfSize === '15px' && styles.cfBox === 'border-box' &&
      styles.inputBorder === 'solid' && styles.canvas === 'block' && styles.tryBorder === '1px',
      `font ${styles.cfFont.split(',')[0]} ${styles.cfSize}, ${styles.cfBox}, input border ${styles.inputBorder}, canvas ${styles.canvas}`);
    check('the element leaves the shop\'s own styles alone', styles.shopBg === 'rgb(255, 0, 0)' && /serif/.test(styles.shopFont) && styles.bodyFont === '20px',
      `shop button ${styles.shopBg}, ${styles.shopFont}, body ${styles.bodyFont}`);

    // The form: the stored body (the app's first suggestion when nothing is stored).
    const height = await page.locator('chair-fit input#height-cm').inputValue().catch(() => '');
    const weight = await page.locator('chair-fit input#weight').inputValue().catch(() => '');
    check('the body form shows the stored body', height === '165' && weight === '65', `${height} cm, ${weight} kg`);
    const labelled = await page.evaluate(() => {
      const root = document.querySelector('chair-fit').shadowRoot;
      return [...root.querySelectorAll('input, button')].every((e) => (e.labels && e.labels.length > 0) || e.getAttribute('aria-label') || e.textContent.trim());
    });
    check('every control in the element has a label', labelled);

    // Try it.
    const tTry = Date.now();
    await page.locator('chair-fit .try').click();
    await page.waitForFunction(() => window.__scores.length >= 1, null, { timeout: 90_000 }).catch(() => {});
    timings.tryToScore_s = Number(secs(tTry));
    const first = await page.evaluate(() => window.__scores[0] ?? null);
    const joints = first ? Object.values(first.pose.joints) : [];
    check('Try it dispatches a score event whose pose has 18 joints', !!first && joints.length === 18 &&
      joints.every((j) => Array.isArray(j) && j.length === 3 && j.every(Number.isFinite)),
    first ? `${joints.length} joints, ${first.chair.file}, ${timings.tryToScore_s} s after the click` : `no event after ${timings.tryToScore_s} s`);
    check('the score event names the chair and the body, and carries the core\'s scores (E, verdict, checklist)',
      !!first && first.chair.file === 'office.glb' && first.chair.url === new URL('catalogue/office.glb', exampleUrl).href &&
      first.body.sex === 'female' && Math.abs(first.body.stature_m - 1.65) < 0.005 && 'scores' in first && first.scores !== null &&
      typeof first.scores.total === 'number' && typeof first.scores.verdict === 'string' && Array.isArray(first.scores.checklist) &&
      Array.isArray(first.summary) && first.summary.length >= 3,
    first ? `${first.chair.url}, ${first.body.sex} ${first.body.stature_m} m, E ${first.scores?.total} (${first.scores?.verdict})` : '');
    const composed = await page.evaluate(() => new Promise((resolve) => {
      const el = document.querySelector('chair-fit');
      resolve(el.lastScore !== null);
    }));
    check('the element keeps the last score for late listeners', composed);
    const s1 = await elState(page);
    const summary = await page.evaluate(() => [...document.querySelector('chair-fit').shadowRoot.querySelectorAll('.summary li')].map((li) => li.textContent));
    const heading = await shadowText(page, 'chair-fit', '.summary h3');
    check('the fit is said in plain words', s1?.state === 'fitted' && summary.length >= 3 && /How it fits a woman of 165\.0 cm, 65\.0 kg/.test(heading) &&
      summary.some((l) => /^The seat is .* high at the front/.test(l)), `${heading}: ${summary.join(' | ')}`);
    const p1 = await embedPixels(page);
    check('the seated body is drawn on the chair', !!p1 && p1.body > 0.01 && p1.drawn > 0.05, p1 ? `body ${pct(p1.body)}, drawn ${pct(p1.drawn)}` : 'no canvas');
    const shopNote = await page.locator('#store-fit').innerText();
    check('the shop\'s listener got the event', /^office\.glb: feet/.test(shopNote), JSON.stringify(shopNote));
    await page.screenshot({ path: join(OUT, 'embed-example.png'), fullPage: true });

    // A new height is saved (the app's key) and a new chair attribute reruns the fit.
    await page.locator('chair-fit input#height-cm').fill('181');
    await page.locator('chair-fit input#weight').fill('80');
    await page.locator('chair-fit input#weight').press('Tab');
    const stored = await page.evaluate(() => {
      const s = JSON.parse(localStorage.getItem('chairfit.bodies') ?? 'null');
      const b = s?.bodies?.find((x) => x.id === s.selected);
      return b ? { stature_m: b.stature_m, mass_kg: b.mass_kg } : null;
    });
    check('the body typed in the element is saved under chairfit.bodies', !!stored && Math.abs(stored.stature_m - 1.81) < 1e-6 && stored.mass_kg === 80, JSON.stringify(stored));
    const tSwitch = Date.now();
    await page.selectOption('#model', 'dining');
    // The new body alone refits the office chair too (every fitted card follows the page's body); the
    // dining chair's fit is the one asked for here.
    await page.waitForFunction(() => window.__scores.some((s) => s.chair.file === 'dining.glb'), null, { timeout: 90_000 }).catch(() => {});
    const second = await page.evaluate(() => window.__scores.find((s) => s.chair.file === 'dining.glb') ?? null);
    check('a new chair attribute reruns the fit (with the new body)', !!second && second.chair.file === 'dining.glb' && Math.abs(second.body.stature_m - 1.81) < 0.005 &&
      Object.keys(second.pose.joints).length === 18, second ? `${second.chair.file}, ${second.body.stature_m} m, ${secs(tSwitch)} s` : 'no second event');

    // units="imperial": the form and the words change, nothing is refitted.
    const scoresBefore = await page.evaluate(() => window.__scores.length);
    await page.check('#imperial');
    await page.waitForFunction(() => !!document.querySelector('chair-fit').shadowRoot.querySelector('#height-ft'), null, { timeout: 5_000 }).catch(() => {});
    const imperial = await page.evaluate(() => {
      const root = document.querySelector('chair-fit').shadowRoot;
      return { ft: root.querySelector('#height-ft')?.value, inches: root.querySelector('#height-in')?.value, lb: root.querySelector('#weight')?.value,
        heading: root.querySelector('.summary h3')?.textContent ?? '', n: window.__scores.length };
    }).then((r) => ({ ...r, before: scoresBefore }));
    check('units="imperial" shows ft, in and lb and keeps the fit', imperial.ft === '5' && imperial.inches === '11.5' && imperial.lb === '176.4' &&
      /5 ft 11\.5 in, 176\.4 lb/.test(imperial.heading) && imperial.n === imperial.before, JSON.stringify(imperial));
    await page.screenshot({ path: join(OUT, 'embed-example-imperial.png'), fullPage: true });

    // Errors, each in an element of its own.
    const errors = await page.evaluate(async () => {
      const make = (attrs) => {
        const el = document.createElement('chair-fit');
        el.setAttribute('loading', 'eager');  // each says its problem without being scrolled to
        for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
        el.style.maxWidth = '420px';
        document.querySelector('.fit-box').append(el);
        return el;
      };
      const cases = {
        missing: make({ chair: 'catalogue/missing.glb', body: '{"sex":"male","stature_m":1.8,"mass_kg":80}', id: 'e-missing' }),
        notChair: make({ chair: 'catalogue/office.png', id: 'e-png' }),
        foreign: make({ chair: 'https://shop.example.com/chair.glb', id: 'e-foreign' }),
        badBody: make({ chair: 'catalogue/stool.glb', body: '{"sex":"female","stature_m":165}', id: 'e-body' }),
      };
      const deadline = Date.now() + 40_000;
      while (Date.now() < deadline && Object.values(cases).some((el) => el.state === 'loading' || el.state === 'idle')) await new Promise((r) => setTimeout(r, 100));
      cases.badBody.shadowRoot.querySelector('.try').click();
      await new Promise((r) => setTimeout(r, 200));
      return Object.fromEntries(Object.entries(cases).map(([k, el]) => [k, { state: el.state, error: el.error ?? '', shown: el.shadowRoot.querySelector('.error').hidden ? '' : el.shadowRoot.querySelector('.error').textContent, bodyLine: el.shadowRoot.querySelector('.body-line').textContent, status: el.shadowRoot.querySelector('.status').textContent }]));
    });
    const readable = (t) => t.length > 30 && !/undefined|\[object|NaN/.test(t);
    check('a missing chair (404) says so inside the element', errors.missing.state === 'error' && /missing\.glb/.test(errors.missing.shown) && /404 \(not found\)/.test(errors.missing.shown) && readable(errors.missing.shown), JSON.stringify(errors.missing.shown));
    check('a file that is not a chair says so inside the element', errors.notChair.state === 'error' && /office\.png could not be used as a chair/.test(errors.notChair.shown) && readable(errors.notChair.shown), JSON.stringify(errors.notChair.shown));
    check('a chair on another site is refused without a request', errors.foreign.state === 'error' && /another site/.test(errors.foreign.shown), JSON.stringify(errors.foreign.shown));
    check('a bad body attribute is explained and not fitted', /stature_m of 165/.test(errors.badBody.bodyLine) && errors.badBody.state === 'ready' && errors.badBody.status.length > 10,
      `${JSON.stringify(errors.badBody.bodyLine)}, on Try it: ${JSON.stringify(errors.badBody.status)}`);
    await page.locator('#e-missing').scrollIntoViewIfNeeded();
    await page.screenshot({ path: join(OUT, 'embed-errors.png'), fullPage: true });

    // A phone-sized shop page.
    await page.setViewportSize({ width: 375, height: 800 });
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const narrow = await page.evaluate(() => {
      const r = document.querySelector('#fit').getBoundingClientRect();
      return { width: r.width, right: r.right, scroll: document.documentElement.scrollWidth };
    });
    check('the element fits a 375 px page', narrow.right <= 375 && narrow.width > 250, `element ${Math.round(narrow.width)} px wide, page scrollWidth ${narrow.scroll}`);
    await page.locator('#fit').scrollIntoViewIfNeeded();
    await page.screenshot({ path: join(OUT, 'embed-example-375.png') });

    check('example page: no console errors', log.consoleErrors.length === 0, log.consoleErrors.slice(0, 5).join(' | '));
    check('example page: no request outside the origin', log.foreign.length === 0, log.foreign.slice(0, 5).join(' | '));
    check('example page: no failed request but the expected 404', log.failedRequests.length === 0, log.failedRequests.slice(0, 5).join(' | '));
    await context.close();
  }

  // --- 2. offline -----------------------------------------------------------------------------------
  {
    const context = await browser.newContext({ ...DESKTOP, locale: 'en-GB' });
    const log = watch(context, origin, (u, text) => /ERR_INTERNET_DISCONNECTED/.test(text));
    logs.offline = log;
    const page = await context.newPage();
    const sw = readFileSync(join(ROOT, 'dist', 'sw.js'), 'utf8');
    const precache = JSON.parse(/const PRECACHE = (\[[\s\S]*?\]);/.exec(sw)?.[1] ?? '[]');
    const onDemand = JSON.parse(/const ON_DEMAND = (\[[\s\S]*?\]);/.exec(sw)?.[1] ?? '[]');
    const version = /const VERSION = "([0-9a-f]+)"/.exec(sw)?.[1];
    const requested = [];
    context.on('request', (r) => requested.push(new URL(r.url()).pathname.slice(1)));
    await page.goto(url, { waitUntil: 'load' });
    await page.waitForFunction(() => window.__app && window.__app.ready, null, { timeout: 45_000 }).catch(() => {});
    const tInstall = Date.now();
    const installed = await page.evaluate(async () => {
      const reg = await navigator.serviceWorker.ready;
      if (!navigator.serviceWorker.controller) await new Promise((r) => navigator.serviceWorker.addEventListener('controllerchange', r, { once: true }));
      const names = await caches.keys();
      const cache = await caches.open(names.find((n) => n.startsWith('chairfit-precache-')) ?? 'none');
      return { scope: reg.scope, names, entries: (await cache.keys()).map((r) => new URL(r.url).pathname.slice(1)), controlled: !!navigator.serviceWorker.controller };
    }).catch((err) => ({ error: String(err) }));
    timings.serviceWorkerReady_s = Number(secs(tInstall));
    check('the service worker installs and controls the page', installed.controlled === true && installed.scope === url, `${installed.scope ?? installed.error}, ready ${timings.serviceWorkerReady_s} s after the app`);
    check('its cache is versioned and holds the whole precache list', Array.isArray(installed.names) && installed.names.join() === `chairfit-precache-${version}` &&
      precache.length > 20 && precache.every((p) => installed.entries.includes(p)) &&
      ['index.html', 'example-product.html', 'chairfit-embed.js', 'data/body-pack.bin', 'catalogue/index.json', 'catalogue/office.glb'].every((p) => precache.includes(p)) &&
      precache.some((p) => /chairfit_core-.*\.wasm$/.test(p)) && precache.some((p) => /chairfit\.worker-.*\.js$/.test(p)),
    `${installed.names?.join()}: ${installed.entries?.length} of ${precache.length} files`);

    check('the decoders are not downloaded on the first visit (cached when first used)', onDemand.length >= 2 &&
      onDemand.every((p) => /decoder|decompress/.test(p) && !precache.includes(p) && !requested.includes(p)), `${onDemand.length} on demand: ${onDemand.join(', ')}`);

    await context.setOffline(true);
    const tOffline = Date.now();
    await page.reload({ waitUntil: 'load' }).catch((err) => check('the app reloads offline', false, String(err)));
    await page.waitForFunction(() => window.__app && window.__app.ready && window.__app.bodyUpdates > 0, null, { timeout: 60_000 }).catch(() => {});
    timings.offlineReload_s = Number(secs(tOffline));
    const off = await page.evaluate(() => ({ ready: window.__app?.ready, error: window.__app?.error, chair: window.__app?.chair, seats: window.__app?.report?.seats?.length ?? 0,
      body: window.__app?.body, bodyError: window.__app?.bodyError, online: navigator.onLine, thumbs: [...document.querySelectorAll('img.catalogue-thumb')].filter((i) => i.complete && i.naturalWidth > 0).length }));
    check('offline: the app still loads and analyses the demo chair', off.online === false && off.ready === true && off.error === null && off.seats >= 1,
      `${off.chair}, ${off.seats} seat(s), ${timings.offlineReload_s} s${off.error ? `, error: ${off.error}` : ''}`);
    check('offline: the body is built from the cached body pack, thumbnails show', !!off.body && off.bodyError === null && off.thumbs >= 2,
      `${off.body?.name} ${off.body?.stature_m} m, ${off.thumbs} thumbnails${off.bodyError ? `, ${off.bodyError}` : ''}`);
    const drawn = (await canvasPixels(page, 'canvas.viewer-canvas'))?.drawn ?? 0;
    check('offline: the chair is drawn', drawn > 0.02, pct(drawn));
    await page.screenshot({ path: join(OUT, 'offline.png') });

    // The example page (same site, so under the same service worker) fits offline too.
    await page.goto(exampleUrl, { waitUntil: 'load' }).catch((err) => check('the example page loads offline', false, String(err)));
    const se = await waitState(page, ['ready', 'error'], 'chair-fit', 45_000);
    await page.locator('chair-fit .try').click().catch(() => {});
    await page.waitForFunction(() => window.__scores?.length >= 1, null, { timeout: 90_000 }).catch(() => {});
    const offScore = await page.evaluate(() => window.__scores?.[0] ?? null);
    check('offline: the example page\'s element draws and fits the chair', se?.state !== 'error' && !!offScore && Object.keys(offScore.pose.joints).length === 18,
      `${se?.state}${se?.error ? `: ${se.error}` : ''}, ${offScore ? `${offScore.chair.file} fitted` : 'no score'}`);
    await page.screenshot({ path: join(OUT, 'offline-example.png'), fullPage: true });
    await context.setOffline(false);

    check('offline run: no console errors', log.consoleErrors.length === 0, log.consoleErrors.slice(0, 5).join(' | '));
    check('offline run: no request outside the origin', log.foreign.length === 0, log.foreign.slice(0, 5).join(' | '));
    check('offline run: no failed request', log.failedRequests.length === 0, log.failedRequests.slice(0, 5).join(' | '));
    await context.close();
  }
  writeFileSync(join(OUT, 'embed-log.json'), JSON.stringify({ url, logs, timings, seconds: Number(secs()) }, null, 2));
  console.log(`timings: ${JSON.stringify(timings)}`);
} catch (err) {
  check('embed e2e run completed', false, err instanceof Error ? err.stack ?? err.message : String(err));
} finally {
  await browser?.close().catch(() => {});
  await server?.close();
}

finish();
