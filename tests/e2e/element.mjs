// End-to-end test of <chair-fit> as a developer uses it, in Debian's chromium (scripts/test.mjs runs it
// after shop.mjs):   npx vite build --config vite.config.js && node tests/e2e/element.mjs
// On the example product page with its own cards written into it, checks:
//   1. attributes reflected as properties (el.chair = url loads it), the load, progress and error events
//      (not bubbling) and their details;
//   2. alt text (given, and by default from product-name), lang="de" and a lang inherited from the page
//      (German words and decimal commas through Intl.NumberFormat), units="imperial";
//   3. styling from the page: --chairfit-* custom properties (the accent, the view's background, drawn by
//      WebGL) and ::part() rules;
//   4. the parts attribute lays the part colours over the product;
//   5. a chair on another site (a second server on another port, standing in for a CDN with CORS): refused
//      without a request unless the card has crossorigin, loaded by CORS without cookies with it;
//   6. a textured product, the KayKit chair of ../shared/corpus (skipped when it is absent): drawn with its
//      texture (screenshot element-textured.png);
//   7. after a fit: the pressure map (Show pressure), the PNG picture (toBlob and the download of Save a
//      picture: element-picture.png) and the printable report (reportHtml printed to PDF by chromium: one
//      A4 page; element-report.pdf and element-report.png).
// No console errors; no request outside the origin except to the CDN stand-in, and only when opted in.
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { createServer } from 'node:http';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { CHROMIUM, checkRun, freePort, serveApp } from './support/checks.mjs';
import { canvasPixels } from './support/page.mjs';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const OUT = join(ROOT, 'tests', 'e2e', 'out');
const KAYKIT = join(ROOT, '..', 'shared', 'corpus', 'chairs', 'kaykit');
const HARD_TIMEOUT_MS = 300_000;
const EMBED_CLEAR = '#f1f3f6';
process.chdir(ROOT);

const { check, skip, secs, finish } = checkRun(HARD_TIMEOUT_MS);
const { chromium } = await import('playwright-core');

/** A stand-in for a shop's CDN: another origin serving the catalogue's dining chair with CORS for `allow`. */
async function cdnServer(allow) {
  const port = await freePort();
  const requests = [];
  const glb = readFileSync(join(ROOT, 'public', 'catalogue', 'dining.glb'));
  const server = createServer((req, res) => {
    requests.push({ url: req.url, cookie: req.headers.cookie ?? null, origin: req.headers.origin ?? null });
    res.writeHead(200, { 'Content-Type': 'model/gltf-binary', 'Access-Control-Allow-Origin': allow, 'Content-Length': glb.length });
    res.end(glb);
  });
  await new Promise((r) => server.listen(port, '127.0.0.1', r));
  return { url: `http://127.0.0.1:${port}/`, origin: `http://127.0.0.1:${port}`, requests, close: () => new Promise((r) => server.close(r)) };
}

/** Writes cards into the page (its rude global styles stay) and waits until each is ready or failed. */
async function cards(page, html, ids, timeout = 60_000) {
  // (#store-fit: the example page's own score listener writes there)
  await page.evaluate((markup) => { document.querySelector('main').innerHTML = `${markup}<p id="store-fit" hidden></p>`; }, html);
  await page.waitForFunction((list) => list.every((id) => ['ready', 'error', 'fitted'].includes(document.getElementById(id)?.state)), ids, { timeout }).catch(() => {});
  return page.evaluate((list) => Object.fromEntries(list.map((id) => { const e = document.getElementById(id); return [id, { state: e.state, error: e.error }]; })), ids);
}

const shadow = (page, id, sel, prop = 'textContent') => page.evaluate(([i, s, p]) => document.getElementById(i)?.shadowRoot?.querySelector(s)?.[p] ?? null, [id, sel, prop]);

let server = null;
let cdn = null;
let browser = null;
const timings = {};

try {
  server = await serveApp(['example-product.html']);
  const origin = new URL(server.url).origin;
  cdn = await cdnServer(origin);
  mkdirSync(OUT, { recursive: true });
  browser = await chromium.launch(CHROMIUM);
  const context = await browser.newContext({ viewport: { width: 1280, height: 900 }, deviceScaleFactor: 1, locale: 'en-GB', serviceWorkers: 'block', acceptDownloads: true });
  const log = { errors: [], foreign: [] };
  context.on('request', (r) => { const u = r.url(); if (!u.startsWith('data:') && !u.startsWith('blob:') && new URL(u).origin !== origin) log.foreign.push(u); });
  // The corpus's KayKit chair is served as if it were the shop's own file (read from ../shared, never copied).
  await context.route('**/corpus/kaykit/*', (route) => {
    const name = decodeURIComponent(new URL(route.request().url()).pathname.split('/').pop());
    const file = join(KAYKIT, name);
    if (!existsSync(file)) return route.fulfill({ status: 404, body: 'not found' });
    const type = name.endsWith('.png') ? 'image/png' : name.endsWith('.gltf') ? 'model/gltf+json' : 'application/octet-stream';
    return route.fulfill({ status: 200, contentType: type, body: readFileSync(file) });
  });
  const page = await context.newPage();
  page.on('console', (m) => { if (m.type() === 'error' && !/missing\.glb|404/.test(m.text())) log.errors.push(m.text()); });
  page.on('pageerror', (e) => log.errors.push(`page error: ${e.message}`));
  await page.goto(new URL('example-product.html', server.url).href, { waitUntil: 'load' });
  await page.waitForFunction(() => !!customElements.get('chair-fit'));

  // --- 1. properties and events ------------------------------------------------------------------------
  await page.evaluate(() => {
    window.__events = [];
    document.querySelector('main').innerHTML = '<chair-fit id="a" loading="eager"></chair-fit><p id="store-fit" hidden></p>';
    const el = document.getElementById('a');
    for (const type of ['load', 'progress', 'error', 'score']) el.addEventListener(type, (e) => window.__events.push({ type, detail: e.detail, bubbles: e.bubbles }));
    document.addEventListener('load', (e) => { if (e.target === el) window.__events.push({ type: 'load at document' }); });
    el.chair = 'catalogue/stool.glb';
  });
  await page.waitForFunction(() => window.__events.some((e) => e.type === 'load' || e.type === 'error'), null, { timeout: 60_000 }).catch(() => {});
  const props = await page.evaluate(() => {
    const el = document.getElementById('a');
    const before = { loading: document.createElement('chair-fit').loading, eager: el.loading, parts: el.parts, variant: el.variant, realSeatHeightCm: el.realSeatHeightCm };
    el.realSeatHeightCm = 46;
    el.parts = true;
    const after = { attr: el.getAttribute('real-seat-height-cm'), parts: el.hasAttribute('parts'), prop: el.realSeatHeightCm };
    el.parts = false;
    el.realSeatHeightCm = null;
    return { chairAttr: el.getAttribute('chair'), before, after, cleared: !el.hasAttribute('parts') && !el.hasAttribute('real-seat-height-cm') };
  });
  check('attributes are reflected as properties (el.chair = url sets the attribute; booleans, numbers, null removes)',
    props.chairAttr === 'catalogue/stool.glb' && props.before.loading === 'lazy' && props.before.eager === 'eager' && props.before.parts === false && props.before.variant === null &&
    props.before.realSeatHeightCm === null && props.after.attr === '46' && props.after.parts && props.after.prop === 46 && props.cleared, JSON.stringify(props));
  const events = await page.evaluate(() => window.__events.map((e) => ({ type: e.type, bubbles: e.bubbles, stage: e.detail?.stage, seats: e.detail?.report?.seats?.length, url: e.detail?.url })));
  const load = events.find((e) => e.type === 'load');
  check('load fires once the chair is analysed and drawn, with the report; it does not bubble',
    !!load && load.seats >= 1 && /catalogue\/stool\.glb$/.test(load.url) && load.bubbles === false && !events.some((e) => e.type === 'load at document'), JSON.stringify(load));
  const stages = events.filter((e) => e.type === 'progress').map((e) => e.stage);
  check('progress events name the stages', stages.includes('fetching') && stages.includes('analysing'), stages.join(', '));
  await page.evaluate(() => { window.__events = []; document.getElementById('a').chair = 'catalogue/missing.glb'; });
  await page.waitForFunction(() => window.__events.some((e) => e.type === 'error'), null, { timeout: 30_000 }).catch(() => {});
  const err = await page.evaluate(() => window.__events.find((e) => e.type === 'error') ?? null);
  check('error fires with the sentence shown and a code', !!err && /404/.test(err.detail.message) && err.detail.code === 'status' && err.bubbles === false, JSON.stringify(err?.detail));

  // --- 2. alt text, language, units ---------------------------------------------------------------------
  const lang = await cards(page, `
    <chair-fit id="en" loading="eager" chair="catalogue/office.glb" product-name="Halden task chair"></chair-fit>
    <chair-fit id="alt" loading="eager" chair="catalogue/office.glb" alt="The Halden task chair in black mesh"></chair-fit>
    <chair-fit id="de" loading="eager" chair="catalogue/office.glb" lang="de" product-name="Halden Bürostuhl"></chair-fit>
    <div lang="de-AT"><chair-fit id="de2" loading="eager" chair="catalogue/office.glb" units="imperial"></chair-fit></div>`, ['en', 'alt', 'de', 'de2']);
  const aria = (id) => shadow(page, id, '.view canvas', 'ariaLabel');
  const labels = { en: await aria('en'), alt: await aria('alt'), de: await aria('de') };
  check('the view has alt text: the alt attribute, or "3D view of" the product name', /^3D view of Halden task chair\./.test(labels.en ?? '') &&
    /^The Halden task chair in black mesh\./.test(labels.alt ?? '') && /^3D-Ansicht von Halden Bürostuhl\./.test(labels.de ?? ''), JSON.stringify(labels));
  const de = { line: await shadow(page, 'de', '.chair-line'), button: await shadow(page, 'de', '.try'), legend: await shadow(page, 'de', 'legend'),
    imperial: await shadow(page, 'de2', '.chair-line'), title: await shadow(page, 'de2', '.title strong') };
  check('lang="de" (and a lang inherited from the page) gives German words and decimal commas', /^Sitz 45,9 cm hoch, 45,0 cm tief, 48,0 cm breit\.$/.test(de.line ?? '') &&
    de.button === 'Ausprobieren' && de.legend === 'Ihr Körper' && /^Sitz 18,1 in hoch/.test(de.imperial ?? '') && de.title === 'Diesen Stuhl ausprobieren', JSON.stringify({ ...states(lang), ...de }));

  // --- 3. styling from the page --------------------------------------------------------------------------
  await page.addStyleTag({ content: '#styled { --chairfit-accent: rgb(120, 0, 90); --chairfit-view-background: rgb(250, 235, 200); --chairfit-font: Georgia, serif; } #styled::part(try-button) { border-radius: 0px; text-transform: uppercase; }' });
  await cards(page, '<chair-fit id="styled" loading="eager" chair="catalogue/stool.glb"></chair-fit>', ['styled']);
  const styled = await page.evaluate(() => {
    const root = document.getElementById('styled').shadowRoot;
    const cs = getComputedStyle(root.querySelector('.try'));
    return { bg: cs.backgroundColor, radius: cs.borderTopLeftRadius, transform: cs.textTransform, font: getComputedStyle(root.querySelector('.cf')).fontFamily };
  });
  const corner = await page.evaluate(() => {
    const c = document.getElementById('styled').shadowRoot.querySelector('.view canvas');
    return [...c.getContext('2d').getImageData(2, 2, 1, 1).data].slice(0, 3);
  });
  check('--chairfit-* custom properties and ::part() style the card (the view\'s background is drawn by WebGL)', styled.bg === 'rgb(120, 0, 90)' &&
    styled.radius === '0px' && styled.transform === 'uppercase' && /Georgia/.test(styled.font) && Math.abs(corner[0] - 250) <= 2 && Math.abs(corner[1] - 235) <= 2 && Math.abs(corner[2] - 200) <= 2,
  `${JSON.stringify(styled)}, view corner rgb(${corner})`);

  // --- 4. the part colours -------------------------------------------------------------------------------
  await cards(page, '<chair-fit id="plain" loading="eager" chair="catalogue/office.glb"></chair-fit><chair-fit id="parts" loading="eager" parts chair="catalogue/office.glb"></chair-fit>', ['plain', 'parts']);
  await page.waitForTimeout(300);
  const seatOrange = (id) => page.evaluate((i) => {
    const c = document.getElementById(i).shadowRoot.querySelector('.view canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let k = 0; k < d.length; k += 4) if (d[k] > 150 && d[k + 1] > 90 && d[k + 1] < 190 && d[k + 2] < 80) n++;
    return n / (c.width * c.height);
  }, id);
  const orange = { plain: await seatOrange('plain'), parts: await seatOrange('parts') };
  check('parts lays the part colours over the product (the seat in the legend\'s orange)', orange.parts > 0.01 && orange.plain < 0.001, JSON.stringify(orange));
  await page.screenshot({ path: join(OUT, 'element-parts.png') });

  // --- 5. a chair on another site ------------------------------------------------------------------------
  const cdnChair = new URL('dining.glb', cdn.url).href;
  const refused = await cards(page, `<chair-fit id="cdn-no" loading="eager" chair="${cdnChair}"></chair-fit>`, ['cdn-no']);
  const requestsBefore = cdn.requests.length;
  check('a chair on another site is refused without a request when the card has no crossorigin', refused['cdn-no'].state === 'error' &&
    /another site/.test(refused['cdn-no'].error ?? '') && requestsBefore === 0 && log.foreign.length === 0, `${refused['cdn-no'].error}; ${requestsBefore} requests`);
  await page.evaluate(() => { document.cookie = 'shop_session=secret; path=/'; });
  const allowed = await cards(page, `<chair-fit id="cdn-yes" loading="eager" crossorigin="anonymous" chair="${cdnChair}"></chair-fit>`, ['cdn-yes']);
  const cdnPixels = await canvasPixels(page, '.view canvas', { shadowHost: '#cdn-yes', clear: EMBED_CLEAR });
  check('with crossorigin="anonymous" the CDN\'s chair loads by CORS, without cookies, and is drawn', allowed['cdn-yes'].state === 'ready' &&
    cdn.requests.length >= 1 && cdn.requests.every((r) => r.cookie === null && r.origin === origin) && (cdnPixels?.drawn ?? 0) > 0.03,
  `${allowed['cdn-yes'].state} ${allowed['cdn-yes'].error ?? ''}; ${cdn.requests.length} request(s) ${JSON.stringify(cdn.requests[0])}`);

  // --- 6. a textured product -----------------------------------------------------------------------------
  if (!existsSync(join(KAYKIT, 'chair_A.gltf'))) {
    skip('a textured product (the KayKit chair) is drawn with its texture', `${KAYKIT} is absent (../shared/corpus)`);
  } else {
    const tex = await cards(page, '<div style="max-width:560px"><chair-fit id="kaykit" loading="eager" chair="corpus/kaykit/chair_A.gltf" product-name="KayKit chair A"></chair-fit></div>', ['kaykit']);
    await page.waitForTimeout(300);
    const colour = await page.evaluate(() => {
      const c = document.getElementById('kaykit').shadowRoot.querySelector('.view canvas');
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      const hues = new Set();
      let saturated = 0;
      for (let k = 0; k < d.length; k += 4) {
        const max = Math.max(d[k], d[k + 1], d[k + 2]), min = Math.min(d[k], d[k + 1], d[k + 2]);
        if (max < 40 || (max - min) / max < 0.3) continue;
        saturated++;
        const h = max === d[k] ? ((d[k + 1] - d[k + 2]) / (max - min) + 6) % 6 : max === d[k + 1] ? (d[k + 2] - d[k]) / (max - min) + 2 : (d[k] - d[k + 1]) / (max - min) + 4;
        hues.add(Math.floor(h * 2));
      }
      return { saturated: saturated / (c.width * c.height), hueBands: hues.size };
    });
    check('a textured product (the KayKit chair, .gltf + .bin + .png) is drawn with its texture', tex.kaykit.state === 'ready' && colour.saturated > 0.02,
      `${tex.kaykit.state} ${tex.kaykit.error ?? ''}; ${(colour.saturated * 100).toFixed(1)}% saturated pixels in ${colour.hueBands} hue bands`);
    await page.locator('#kaykit').scrollIntoViewIfNeeded();
    await page.locator('#kaykit').screenshot({ path: join(OUT, 'element-textured.png') });
  }

  // --- 7. after a fit: pressure, picture, report ---------------------------------------------------------
  await cards(page, '<div style="max-width:560px"><chair-fit id="fit" loading="eager" chair="catalogue/armchair.glb" product-name="Halden armchair" body=\'{"sex":"male","stature_m":1.78,"mass_kg":80}\'></chair-fit></div>', ['fit']);
  const tFit = Date.now();
  await page.evaluate(() => { window.__events = []; const el = document.getElementById('fit'); el.addEventListener('score', (e) => window.__events.push(e.detail)); el.tryIt(); });
  await page.waitForFunction(() => window.__events.length > 0 || document.getElementById('fit').state === 'error', null, { timeout: 120_000 }).catch(() => {});
  timings.fit_s = Number(secs(tFit));
  await page.waitForTimeout(500);
  const before = await canvasPixels(page, '.view canvas', { shadowHost: '#fit', clear: EMBED_CLEAR });
  await page.locator('#fit .pressure').click();
  await page.waitForTimeout(300);
  const after = await canvasPixels(page, '.view canvas', { shadowHost: '#fit', clear: EMBED_CLEAR });
  const legend = await shadow(page, 'fit', '.legend');
  check('Show pressure draws the pressure map over the chair and the body, with its legend', !!before && !!after && after.hash !== before.hash &&
    /^Pressure from 0 \(dark blue\) to \d+\.\d kPa \(yellow\)\.$/.test(legend ?? ''), `legend ${JSON.stringify(legend)}`);
  await page.locator('#fit').screenshot({ path: join(OUT, 'element-pressure.png') });
  await page.locator('#fit .pressure').click();

  const png = await page.evaluate(async () => {
    const blob = await document.getElementById('fit').toBlob();
    const bytes = new Uint8Array(await blob.arrayBuffer());
    const dv = new DataView(bytes.buffer);
    let text = '';
    for (let i = 0; i < bytes.length; i += 0x8000) text += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
    return { type: blob.type, magic: [...bytes.slice(0, 4)], width: dv.getUint32(16), height: dv.getUint32(20), base64: btoa(text) };
  });
  writeFileSync(join(OUT, 'element-picture.png'), Buffer.from(png.base64, 'base64'));
  check('toBlob() makes a PNG picture of the seated body with the score', png.type === 'image/png' && png.magic.join() === '137,80,78,71' && png.width >= 720 && png.height > png.width * 0.5,
    `${png.width} x ${png.height}`);
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 15_000 }).catch(() => null), page.locator('#fit .save').click()]);
  check('Save a picture offers the PNG as a download', !!download && /^chairfit-.*\.png$/.test(download.suggestedFilename()), download?.suggestedFilename() ?? 'no download');

  const html = await page.evaluate(() => document.getElementById('fit').reportHtml());
  const reportPage = await context.newPage();
  await reportPage.setContent(html, { waitUntil: 'load' });
  const pdf = await reportPage.pdf({ format: 'A4', printBackground: true, preferCSSPageSize: true });
  writeFileSync(join(OUT, 'element-report.pdf'), pdf);
  const pages = (pdf.toString('latin1').match(/\/Type\s*\/Page[^s]/g) ?? []).length;
  const report = await reportPage.evaluate(() => ({ text: document.body.innerText, images: [...document.images].map((i) => i.naturalWidth > 0) }));
  await reportPage.setViewportSize({ width: 794, height: 1123 });
  await reportPage.screenshot({ path: join(OUT, 'element-report.png'), fullPage: true });
  await reportPage.close();
  check('the printable report is one A4 page with the body, the chair, the score, the reasons and the pressure map', pages === 1 &&
    /Height\s+178\.0 cm/.test(report.text) && /Seat height \(front\)\s+\d+\.\d cm/.test(report.text) && /\/ 100/.test(report.text) &&
    /Why/.test(report.text) && /highest pressure on the seat is \d+\.\d kPa/.test(report.text) && report.images.length === 2 && report.images.every(Boolean),
  `${pages} page(s), ${report.images.length} pictures, ${pdf.length} bytes`);

  check('no console errors', log.errors.length === 0, log.errors.slice(0, 5).join(' | '));
  check('no request outside the origin but to the CDN stand-in, and only when opted in', log.foreign.every((u) => u.startsWith(cdn.origin)) &&
    cdn.requests.length === log.foreign.length, `${log.foreign.length} to ${cdn.origin}`);
  console.log(`timings: ${JSON.stringify(timings)}`);
  await context.close();
} catch (err) {
  check('element e2e run completed', false, err instanceof Error ? err.stack ?? err.message : String(err));
} finally {
  await browser?.close().catch(() => {});
  await cdn?.close();
  await server?.close();
}

function states(list) {
  return Object.fromEntries(Object.entries(list).map(([k, v]) => [k, v.state]));
}

finish();
