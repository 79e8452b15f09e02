// End-to-end test of the built site in Debian's chromium (TOOLCHAIN.md sec 7).
//   npx vite build --config vite.config.js && node tests/e2e/run.mjs
// Builds dist/ itself only when it is missing. Serves it with vite's preview() on 127.0.0.1 at a free port (or uses
// E2E_URL), loads the page, and checks: the demo chair is analysed and drawn with its parts coloured, the
// parameters are listed, the catalogue shows its thumbnails, "Your body" (tests/e2e/body.mjs: a body made
// and drawn, units, typing a height, validation, saved bodies, a reload, a malformed avatar dropped, a
// normalised scan, keyboard and labels, contrast), "Try it" (tests/e2e/fit.mjs: the mean man seated on a
// catalogue chair, the seated body drawn, the result read, stale marking, the comparison, cancel, a fit
// error), a second catalogue chair replaces the first, a malformed
// file shows a readable error while the previous chair stays, a .gltf opens with its .bin (and says so when
// the .bin is missing), Draco- and meshopt-compressed chairs open (the decoders are fetched from the origin,
// only then) and a corrupt Draco file gives a readable error, the page fits 375 px, a fit on every chair of
// ../shared/corpus/chairs (screenshots fit-<name>.png; numbers recorded, not asserted), no console errors,
// no request outside the origin; the app on a laptop and a phone with an axe-core audit and forced colours
// (tests/e2e/layout.mjs); results that travel: links, the picture, the printed report (tests/e2e/share.mjs).
// Screenshots go to tests/e2e/out/. Prints one line per check and "N passed, N failed"; exit 1 on failure.
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { junkBytes } from './support/junk.mjs';
import { CHROMIUM, DESKTOP, checkRun, serveApp } from './support/checks.mjs';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const OUT = join(ROOT, 'tests', 'e2e', 'out');
const HARD_TIMEOUT_MS = 600_000;
process.chdir(ROOT);  // vite.config.js uses paths relative to the repository root

const { check, secs, finish } = checkRun(HARD_TIMEOUT_MS);

const { bodyChecks, narrowBodyChecks } = await import('./body.mjs');
const { fitChecks, corpusFits } = await import('./fit.mjs');
const { chromium } = await import('playwright-core');

let server = null;  // serveApp's: the app under test
/** seconds, reported (not asserted): page load to the first chair drawn, typing to the body updated, Try it to the result */
const timings = {};
let context = null;
const profile = mkdtempSync(join(tmpdir(), 'chairfit-e2e-'));

/** Counts canvas pixels that differ from the clear colour, and those in each part's hue band. */
async function canvasStats(page) {
  return page.evaluate(() => {
    const c = document.querySelector('canvas.viewer-canvas');
    if (!c) return null;
    const w = c.width, h = c.height;
    const copy = document.createElement('canvas');
    copy.width = w; copy.height = h;
    const ctx = copy.getContext('2d');
    ctx.drawImage(c, 0, 0);
    const d = ctx.getImageData(0, 0, w, h).data;
    const hex = window.__app.clearColour;
    const clear = [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
    const bands = { seat: [25, 55], back: [190, 215], arm: [150, 178] };
    const counts = { drawn: 0, seat: 0, back: 0, arm: 0 };
    for (let i = 0; i < d.length; i += 4) {
      const r = d[i], g = d[i + 1], b = d[i + 2];
      if (Math.abs(r - clear[0]) > 6 || Math.abs(g - clear[1]) > 6 || Math.abs(b - clear[2]) > 6) counts.drawn++;
      const max = Math.max(r, g, b), min = Math.min(r, g, b);
      if (max < 40 || (max - min) / max < 0.35) continue;
      let hue;
      if (max === r) hue = 60 * (((g - b) / (max - min) + 6) % 6);
      else if (max === g) hue = 60 * ((b - r) / (max - min) + 2);
      else hue = 60 * ((r - g) / (max - min) + 4);
      for (const [k, [lo, hi]] of Object.entries(bands)) if (hue >= lo && hue <= hi) counts[k]++;
    }
    const n = w * h;
    return { w, h, drawn: counts.drawn / n, seat: counts.seat / n, back: counts.back / n, arm: counts.arm / n };
  });
}
/** Splits a GLB into a .gltf (JSON naming `binName` as its buffer) and the .bin bytes. */
function splitGlb(glb, binName) {
  const dv = new DataView(glb.buffer, glb.byteOffset, glb.byteLength);
  const jsonLen = dv.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(glb.subarray(20, 20 + jsonLen)));
  const binStart = 20 + jsonLen;
  const binLen = dv.getUint32(binStart, true);
  const bin = Buffer.from(glb.subarray(binStart + 8, binStart + 8 + binLen));
  json.buffers[0].uri = binName;
  return { gltf: Buffer.from(JSON.stringify(json)), bin };
}
/** Draco- and meshopt-compressed copies of a GLB, and a Draco copy with its compressed data scrambled. */
async function compressedCopies(glb) {
  const { compressGlb, corruptDraco } = await import('../unit/support/compress.js');
  const draco = await compressGlb(glb, 'draco');
  return { draco: Buffer.from(draco), meshopt: Buffer.from(await compressGlb(glb, 'meshopt')), corrupt: Buffer.from(corruptDraco(draco)) };
}
const pct = (x) => `${(x * 100).toFixed(1)}%`;
const panelText = (page) => page.locator('[data-testid="parameters"]').innerText();
const seatHeightText = (page) => page.locator('[data-param="seatHeight_m"] td[data-seat="0"]').innerText();

try {
  // --- the site -------------------------------------------------------------------------------------
  server = await serveApp(['index.html']);
  const url = server.url;
  mkdirSync(OUT, { recursive: true });

  // --- the browser ----------------------------------------------------------------------------------
  context = await chromium.launchPersistentContext(profile, { ...CHROMIUM, ...DESKTOP });
  const page = context.pages()[0] ?? (await context.newPage());
  const origin = new URL(url).origin;
  const consoleErrors = [];
  const foreign = [];
  const badResponses = [];
  const requested = [];
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(`page error: ${e.message}`));
  page.on('worker', (w) => w.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(`worker: ${m.text()}`); }));
  context.on('request', (r) => {
    const u = r.url();
    if (u.startsWith('data:') || u.startsWith('blob:')) return;
    requested.push(u);
    if (new URL(u).origin !== origin) foreign.push(u);
  });
  context.on('requestfailed', (r) => { if (!r.url().startsWith('data:')) badResponses.push(`${r.url()}: ${r.failure()?.errorText}`); });
  context.on('response', (r) => { if (r.status() >= 400) badResponses.push(`${r.url()}: HTTP ${r.status()}`); });

  // --- 1. the demo chair ----------------------------------------------------------------------------
  const tLoad = Date.now();
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.__app && window.__app.ready, null, { timeout: 45_000 });
  timings.firstChair_s = Number(secs(tLoad));
  const first = await page.evaluate(() => ({ error: window.__app.error, chair: window.__app.chair, seats: window.__app.report?.seats?.length ?? 0, gpu: window.__app.gpu }));
  check('demo chair analysed on load', first.error === null && first.seats >= 1,
    `${first.chair}, ${first.seats} seat(s), ready after ${secs(tLoad)} s${first.error ? `, error: ${first.error}` : ''}`);
  check('WebGL available', first.gpu !== '', first.gpu);

  const s1 = await canvasStats(page);
  check('canvas is drawn (> 2% of pixels differ from the clear colour)', !!s1 && s1.drawn > 0.02, s1 ? `${pct(s1.drawn)} of ${s1.w}x${s1.h}` : 'no canvas');
  check('chair parts are coloured (seat and back colours visible)', !!s1 && s1.seat > 0.002 && s1.back > 0.002,
    s1 ? `seat ${pct(s1.seat)}, back ${pct(s1.back)}, arm ${pct(s1.arm)}` : 'no canvas');

  const legend = await page.locator('.legend li').allInnerTexts();
  check('legend lists the part colours', legend.length >= 4, legend.join(' | '));

  let h1 = '';
  try { h1 = await seatHeightText(page); } catch { /* reported below */ }
  const h1cm = parseFloat(h1);
  check('parameter panel shows the seat height in cm', /^\d{1,3}(\.\d)? cm$/.test(h1) && h1cm > 20 && h1cm < 100, `"${h1}"`);
  const firstTitle = await page.locator('[data-testid="chair-title"]').innerText().catch(() => '');
  const firstPanel = await panelText(page);
  check('panel shows labelsFrom and seat count', /Seats\s+\d+/.test(firstPanel) && /Parts recognised from/.test(firstPanel), firstTitle);
  await page.screenshot({ path: join(OUT, 'desktop-1280x800.png') });

  const thumbs = await page.evaluate(() => [...document.querySelectorAll('img.catalogue-thumb')].map((i) => ({ ok: i.complete && i.naturalWidth > 0, src: i.getAttribute('src') })));
  check('catalogue chairs have their thumbnails', thumbs.length >= 2 && thumbs.every((t) => t.ok), `${thumbs.filter((t) => t.ok).length} of ${thumbs.length} loaded`);

  // --- 1b. your body --------------------------------------------------------------------------------
  await bodyChecks({ page, check, OUT, url, timings });

  // --- 1c. Try it -----------------------------------------------------------------------------------
  await fitChecks({ page, check, OUT, timings });

  // --- 2. a second catalogue chair ------------------------------------------------------------------
  const buttons = page.locator('.catalogue-button');
  const nButtons = await buttons.count();
  check('catalogue lists several chairs', nButtons >= 2, `${nButtons} buttons`);
  let secondPanel = firstPanel;
  let secondName = '';
  if (nButtons >= 2) {
    const b = buttons.nth(1);
    secondName = (await b.innerText()).trim();
    const tPick = Date.now();
    await b.click();
    await page.waitForFunction((name) => window.__app.chair === name && !window.__app.busy, secondName, { timeout: 30_000 }).catch(() => {});
    const title = await page.locator('[data-testid="chair-title"]').innerText().catch(() => '');
    secondPanel = await panelText(page);
    const h2 = await seatHeightText(page).catch(() => '');
    check('picking a second chair updates the panel', title === secondName && secondPanel !== firstPanel && /cm$/.test(h2),
      `${firstTitle} -> ${title}, seat height ${h1} -> ${h2}, ${secs(tPick)} s`);
    check('second chair is marked as selected', (await b.getAttribute('aria-pressed')) === 'true');
    const s2 = await canvasStats(page);
    check('canvas is drawn for the second chair', !!s2 && s2.drawn > 0.02, s2 ? pct(s2.drawn) : 'no canvas');
    await page.screenshot({ path: join(OUT, 'desktop-second-chair.png') });
  }

  // --- 3. a malformed file --------------------------------------------------------------------------
  const chairBefore = await page.evaluate(() => window.__app.chair);
  await page.setInputFiles('#chair-file', { name: 'broken.glb', mimeType: 'model/gltf-binary', buffer: junkBytes(100) });
  const errorBox = page.locator('#panel .error-box');
  await errorBox.waitFor({ state: 'visible', timeout: 15_000 }).catch(() => {});
  const errText = (await errorBox.isVisible()) ? (await errorBox.innerText()).trim() : '';
  check('malformed file shows a readable error', errText.includes('broken.glb') && errText.length > 30 && !/undefined|\[object|NaN/.test(errText),
    JSON.stringify(errText.replace(/\s+/g, ' ')));
  const afterPanel = await panelText(page);
  const app = await page.evaluate(() => ({ chair: window.__app.chair, error: window.__app.error, lastError: window.__app.lastError }));
  check('previous chair stays shown after the error', afterPanel === secondPanel && app.chair === chairBefore && !!app.error && !!app.lastError,
    `still ${app.chair}`);
  const s3 = await canvasStats(page);
  check('canvas still shows the previous chair', !!s3 && s3.drawn > 0.02, s3 ? pct(s3.drawn) : 'no canvas');
  await page.screenshot({ path: join(OUT, 'desktop-error.png') });

  // --- 4. a .gltf with its .bin (made from a catalogue GLB), first without the .bin -------------------
  const glbPath = join(ROOT, 'dist', 'catalogue', 'stool.glb');
  if (existsSync(glbPath)) {
    const { gltf, bin } = splitGlb(readFileSync(glbPath), 'stool.bin');
    const gltfFile = { name: 'stool.gltf', mimeType: 'model/gltf+json', buffer: gltf };
    await page.setInputFiles('#chair-file', [gltfFile]);
    await page.waitForFunction(() => window.__app.error && window.__app.error.includes('stool.bin'), null, { timeout: 10_000 }).catch(() => {});
    const missing = await page.evaluate(() => window.__app.error);
    check('a .gltf without its .bin says which file is missing', !!missing && missing.includes('stool.bin'), JSON.stringify(missing));
    const tGltf = Date.now();
    await page.setInputFiles('#chair-file', [gltfFile, { name: 'stool.bin', mimeType: 'application/octet-stream', buffer: bin }]);
    await page.waitForFunction(() => window.__app.chair === 'stool.gltf' && !window.__app.busy, null, { timeout: 20_000 }).catch(() => {});
    const g = await page.evaluate(() => ({ chair: window.__app.chair, error: window.__app.error, seats: window.__app.report?.seats?.length ?? 0 }));
    const errorHidden = !(await errorBox.isVisible());
    check('a .gltf chosen with its .bin is analysed', g.chair === 'stool.gltf' && g.error === null && g.seats >= 1 && errorHidden,
      `${g.chair}, ${g.seats} seat(s), ${secs(tGltf)} s${g.error ? `, error: ${g.error}` : ''}`);
  } else {
    check('a .gltf with its .bin is analysed', false, `${glbPath} missing`);
  }

  // --- 4b. Draco- and meshopt-compressed chairs, and a corrupt Draco file ----------------------------
  if (existsSync(glbPath)) {
    const decoderRequests = () => requested.filter((u) => /draco_decoder|meshopt_decoder|decompress_gltf/.test(u));
    check('no decoder is fetched before a compressed file arrives', decoderRequests().length === 0, decoderRequests().join(' | '));
    const plain = await page.evaluate(() => window.__app.report?.seats?.[0]?.designParameters?.seatHeight_m ?? null);
    const { draco, meshopt, corrupt } = await compressedCopies(readFileSync(glbPath));
    for (const [name, buffer] of [['stool-draco.glb', draco], ['stool-meshopt.glb', meshopt]]) {
      const t = Date.now();
      await page.setInputFiles('#chair-file', { name, mimeType: 'model/gltf-binary', buffer });
      await page.waitForFunction((n) => (window.__app.chair === n && !window.__app.busy) || window.__app.error, name, { timeout: 30_000 }).catch(() => {});
      const r = await page.evaluate(() => ({ chair: window.__app.chair, error: window.__app.error, h: window.__app.report?.seats?.[0]?.designParameters?.seatHeight_m ?? null }));
      check(`a ${name.includes('draco') ? 'Draco' : 'meshopt'}-compressed chair is analysed like the plain one`,
        r.chair === name && r.error === null && plain !== null && r.h !== null && Math.abs(r.h - plain) < 0.005,
        `${r.chair}, seat height ${r.h} vs ${plain}, ${secs(t)} s${r.error ? `, error: ${r.error}` : ''}`);
    }
    const wasm = requested.filter((u) => /draco_decoder_gltf[\w-]*\.wasm(\?|$)/.test(u));
    check('the Draco decoder wasm comes from the page origin', wasm.length >= 1 && wasm.every((u) => new URL(u).origin === origin), wasm.join(' | '));
    await page.setInputFiles('#chair-file', { name: 'corrupt-draco.glb', mimeType: 'model/gltf-binary', buffer: corrupt });
    await page.waitForFunction(() => document.querySelector('#panel .error-box')?.textContent?.includes('corrupt-draco.glb'), null, { timeout: 15_000 }).catch(() => {});
    const bad = await page.evaluate(() => ({ box: document.querySelector('#panel .error-box')?.textContent ?? '', chair: window.__app.chair }));
    check('a corrupt Draco file shows a readable error and keeps the chair',
      bad.box.includes('corrupt-draco.glb') && /Draco.*corrupt/.test(bad.box) && bad.chair === 'stool-meshopt.glb', JSON.stringify(bad.box.replace(/\s+/g, ' ')));
    await page.screenshot({ path: join(OUT, 'desktop-draco-error.png') });
  }
  // Back to the demo chair for the narrow-screen shots.
  if (nButtons >= 1) {
    await buttons.nth(0).click();
    await page.waitForFunction((name) => window.__app.chair === name && !window.__app.busy, firstTitle, { timeout: 20_000 }).catch(() => {});
  }

  // --- 5. narrow screen -----------------------------------------------------------------------------
  if (await page.locator('#panel .error-close').isVisible()) await page.locator('#panel .error-close').click({ timeout: 2_000 });
  await page.setViewportSize({ width: 375, height: 740 });
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  await narrowBodyChecks({ page, check, OUT });
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth);
  check('page fits 375 px without sideways scrolling', overflow <= 375, `scrollWidth ${overflow}`);
  const s4 = await canvasStats(page);
  check('canvas is drawn at 375x740', !!s4 && s4.drawn > 0.02 && s4.seat > 0.002, s4 ? `${pct(s4.drawn)} of ${s4.w}x${s4.h}, seat ${pct(s4.seat)}` : 'no canvas');
  await page.screenshot({ path: join(OUT, 'mobile-375x740.png') });
  await page.screenshot({ path: join(OUT, 'mobile-375-full.png'), fullPage: true });
  await page.locator('#fit').scrollIntoViewIfNeeded().catch(() => {});
  await page.screenshot({ path: join(OUT, 'mobile-375-fit.png') });

  await (await import('./designer.mjs')).designerChecks({ page, check, OUT, timings });  // family, catalogue ranking, designer
  await (await import('./layout.mjs')).layoutChecks({ page, check, OUT, timings });  // laptop, phone, axe-core, forced colours, multi-file glTF
  await (await import('./share.mjs')).shareChecks({ page, check, OUT, timings });  // links, the picture, the printed report, GLB, JSON
  // --- 5b. a fit on each corpus chair, at the desktop size ---------------------------------------------
  await page.setViewportSize({ width: 1280, height: 800 });
  const corpus = await corpusFits({ page, check, OUT, timings });
  if (corpus.length) writeFileSync(join(OUT, 'corpus-fits.json'), JSON.stringify(corpus, null, 2));

  // --- 6. hygiene -----------------------------------------------------------------------------------
  check('no console errors', consoleErrors.length === 0, consoleErrors.slice(0, 5).join(' | '));
  check('no request outside the page origin', foreign.length === 0, foreign.slice(0, 5).join(' | '));
  check('no failed requests', badResponses.length === 0, badResponses.slice(0, 5).join(' | '));
  writeFileSync(join(OUT, 'log.json'), JSON.stringify({ url, consoleErrors, foreign, badResponses, timings, seconds: Number(secs()) }, null, 2));
  console.log(`timings: ${JSON.stringify(timings)}`);
} catch (err) {
  check('e2e run completed', false, err instanceof Error ? err.stack ?? err.message : String(err));
} finally {
  await context?.close().catch(() => {});
  await server?.close();
  rmSync(profile, { recursive: true, force: true });
}

finish();
