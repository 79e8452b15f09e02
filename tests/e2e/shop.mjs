// End-to-end test of many <chair-fit> cards on one page, in Debian's chromium (scripts/test.mjs runs it
// after embed.mjs): dist/shop.html, a category page with 60 products and the page's one body bar.
//   npx vite build --config vite.config.js && node tests/e2e/shop.mjs
// Scrolls the page from top to bottom, three quarters of a screen at a time, and checks:
//   - every card is drawn (its 3D view differs from the clear colour on more than 3% of its pixels) once
//     it is on screen, at every stop, and each card's time from scrolling in to drawn is recorded (the goal
//     is 1 s; a goal measured and printed, not a timed assertion);
//   - one WebGL context for the whole page (at most two allowed), never a lost context, never chromium's
//     "Too many active WebGL contexts";
//   - cards far from the screen give their views back: at each stop no more cards hold a 3D view than lie
//     within the resident band (two screens above and below, PageViewport.ts), and the pixels held by the
//     views are within that many views' worth;
//   - memory bounded (CDP Runtime.getHeapUsage after a forced GC: V8's used heap + Blink's + ArrayBuffer
//     backing stores), against bounds set from the design before measuring:
//       (1) end of scroll <= first screen + (R_max - R_first) x 3 x S_max + 8 MiB, where R is the number of
//           cards within the resident band (counted from the layout), S_max the largest chair file on the
//           page: a resident card holds its file (S) and the parsed scene (the file's buffers again, <= S),
//           and 3 S leaves S for three.js's objects and the parse's passing copies; 8 MiB for code compiled
//           on the way and V8's page granularity;
//       (2) end of scroll <= middle of the page + max(0, R_end - R_mid) x 3 x S_max + 2 MiB: the second half's
//           30 cards may add nothing beyond a larger resident set (a page that kept every card would add
//           about 30 x 2 S there);
//   - one body for the whole page: a new height in the bar is in every card's line at once, in another tab
//     through the storage event, and a fitted card fits again for the new body;
//   - the armchair's colourways (KHR_materials_variants) are drawn in their own colours;
//   - a lost WebGL context (forced) leaves the pictures on screen, and the cards draw again once it is back.
// No console errors, no request outside the origin. Screenshots: tests/e2e/out/shop-*.png.
import { mkdirSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { CHROMIUM, checkRun, serveApp } from './support/checks.mjs';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const OUT = join(ROOT, 'tests', 'e2e', 'out');
const HARD_TIMEOUT_MS = 480_000;
/** the card view's clear colour (web/src/embed/ProductView.ts EMBED_CLEAR_COLOUR) */
const EMBED_CLEAR = '#f1f3f6';
/** how long a card on screen may take to be drawn before the check fails (a failure, not the 1 s goal) */
const DRAW_TIMEOUT_MS = 40_000;
const MiB = 1024 * 1024;
process.chdir(ROOT);

const { check, secs, finish } = checkRun(HARD_TIMEOUT_MS);
const { chromium } = await import('playwright-core');

/** Counts the page's WebGL contexts and their losses (installed before any script of the page runs). */
function countContexts() {
  window.__gl = { contexts: 0, lost: 0 };
  const wrap = (proto) => {
    const original = proto.getContext;
    proto.getContext = function (type, ...rest) {
      const ctx = original.call(this, type, ...rest);
      if (ctx && /webgl/.test(String(type)) && !this.__counted) {
        this.__counted = true;
        window.__gl.contexts++;
        this.addEventListener('webglcontextlost', () => { window.__gl.lost++; });
      }
      return ctx;
    };
  };
  wrap(HTMLCanvasElement.prototype);
  if (typeof OffscreenCanvas !== 'undefined') wrap(OffscreenCanvas.prototype);
}

/**
 * The test's own watcher in the page: for each card, when it first came on screen and when its view was
 * first seen drawn (checked every animation frame), and whether it is on screen now.
 */
function installTracker(clearHex) {
  const clear = [1, 3, 5].map((i) => parseInt(clearHex.slice(i, i + 2), 16));
  const cards = [...document.querySelectorAll('chair-fit')];
  const t = { cards: cards.map((el) => ({ id: el.id, enteredAt: null, drawnAt: null, onScreen: false })) };
  const byEl = new Map(cards.map((el, i) => [el, t.cards[i]]));
  const io = new IntersectionObserver((entries) => {
    for (const e of entries) {
      const c = byEl.get(e.target);
      c.onScreen = e.isIntersecting;
      if (e.isIntersecting && c.enteredAt === null) c.enteredAt = performance.now();
    }
  });
  cards.forEach((el) => io.observe(el));
  const drawn = (el) => {
    const canvas = el.shadowRoot?.querySelector('.view canvas');
    if (!canvas || canvas.width === 0 || canvas.height === 0) return false;
    const d = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
    let n = 0, seen = 0;
    for (let i = 0; i < d.length; i += 16) {
      seen++;
      if (Math.abs(d[i] - clear[0]) > 6 || Math.abs(d[i + 1] - clear[1]) > 6 || Math.abs(d[i + 2] - clear[2]) > 6) n++;
    }
    return n / seen > 0.03;
  };
  t.drawn = drawn;
  const tick = () => {
    const now = performance.now();
    cards.forEach((el, i) => {
      const c = t.cards[i];
      if (c.drawnAt === null && c.enteredAt !== null && drawn(el)) c.drawnAt = now;
    });
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
  window.__track = t;
}

/** At a stop: the cards on screen and whether drawn, the cards holding a view, those within the resident band. */
function stopState() {
  const H = innerHeight;
  const cards = [...document.querySelectorAll('chair-fit')];
  let held = 0, heldPixels = 0, band = 0, maxViewPixels = 0;
  const onScreen = [];
  cards.forEach((el, i) => {
    const r = el.getBoundingClientRect();
    const canvas = el.shadowRoot?.querySelector('.view canvas');
    const px = canvas ? canvas.width * canvas.height : 0;
    if (px > 0) { held++; heldPixels += px; }
    maxViewPixels = Math.max(maxViewPixels, px);
    if (r.bottom > -2 * H && r.top < 3 * H) band++;
    if (r.bottom > 0 && r.top < H) onScreen.push({ i, drawn: window.__track.drawn(el), state: el.state });
  });
  return { held, heldPixels, band, maxViewPixels, onScreen, scrollY: Math.round(scrollY) };
}

async function heap(cdp) {
  await cdp.send('HeapProfiler.collectGarbage');
  const u = await cdp.send('Runtime.getHeapUsage');
  return { used: u.usedSize, blink: u.embedderHeapUsedSize ?? 0, buffers: u.backingStorageSize ?? 0, total: u.usedSize + (u.embedderHeapUsedSize ?? 0) + (u.backingStorageSize ?? 0) };
}

const mb = (x) => `${(x / MiB).toFixed(1)} MiB`;
const median = (xs) => { const s = [...xs].sort((a, b) => a - b); return s.length ? s[Math.floor(s.length / 2)] : NaN; };

let server = null;
let browser = null;
const timings = {};
const measured = { stops: [], heap: [] };

try {
  server = await serveApp(['shop.html']);
  const shopUrl = new URL('shop.html', server.url).href;
  const origin = new URL(server.url).origin;
  mkdirSync(OUT, { recursive: true });
  browser = await chromium.launch(CHROMIUM);
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1, locale: 'en-GB', serviceWorkers: 'block' });
  await context.addInitScript(countContexts);
  const log = { errors: [], contextWarnings: [], foreign: [], chairBytes: [] };
  const watchPage = (p) => {
    p.on('console', (m) => {
      if (/too many active webgl contexts|context lost|CONTEXT_LOST/i.test(m.text())) log.contextWarnings.push(m.text());
      if (m.type() === 'error') log.errors.push(m.text());
    });
    p.on('pageerror', (e) => log.errors.push(`page error: ${e.message}`));
    p.on('worker', (w) => w.on('console', (m) => { if (m.type() === 'error') log.errors.push(`worker: ${m.text()}`); }));
  };
  context.on('page', watchPage);
  context.on('request', (r) => { const u = r.url(); if (!u.startsWith('data:') && !u.startsWith('blob:') && new URL(u).origin !== origin) log.foreign.push(u); });
  context.on('response', async (r) => {
    if (/\.glb(\?|$)/.test(r.url()) && r.ok()) log.chairBytes.push((await r.body().catch(() => Buffer.alloc(0))).length);
  });

  const page = await context.newPage();
  const cdp = await context.newCDPSession(page);
  await cdp.send('HeapProfiler.enable');
  await page.goto(shopUrl, { waitUntil: 'load' });
  await page.evaluate(installTracker, EMBED_CLEAR);
  check('the page has 60 <chair-fit> cards and one body bar', await page.evaluate(() => document.querySelectorAll('chair-fit').length === 60 &&
    document.querySelectorAll('chair-fit-body').length === 1));

  // --- first screen ------------------------------------------------------------------------------------
  const firstScreen = async () => page.evaluate(stopState);
  await page.waitForFunction(() => {
    const cards = [...document.querySelectorAll('chair-fit')].filter((el) => el.getBoundingClientRect().top < innerHeight);
    return cards.length > 0 && cards.every((el) => window.__track.drawn(el));
  }, null, { timeout: DRAW_TIMEOUT_MS, polling: 100 }).catch(() => {});
  const first = await firstScreen();
  const firstDrawnAt = await page.evaluate(() => Math.min(...window.__track.cards.filter((c) => c.drawnAt !== null).map((c) => c.drawnAt)));
  timings.firstCardDrawn_s = Number((firstDrawnAt / 1000).toFixed(2));
  check('the first screen\'s cards are drawn', first.onScreen.length >= 3 && first.onScreen.every((c) => c.drawn),
    `${first.onScreen.filter((c) => c.drawn).length} of ${first.onScreen.length} on screen; the first drawn ${timings.firstCardDrawn_s} s after navigation`);
  const barLine = await page.evaluate(() => document.querySelector('#p1').shadowRoot.querySelector('.body-line').hidden === false &&
    document.querySelector('#p1').shadowRoot.querySelector('.body-form').hidden === true);
  check('with the body bar on the page, the cards show a line instead of a form each', barLine);
  await page.screenshot({ path: join(OUT, 'shop-top.png') });
  const heapFirst = await heap(cdp);
  measured.heap.push({ at: 'first screen', band: first.band, ...heapFirst });

  // --- scroll top to bottom ----------------------------------------------------------------------------
  const H = await page.evaluate(() => innerHeight);
  const scrollMaxNow = () => page.evaluate(() => document.documentElement.scrollHeight - innerHeight);
  let scrollMax = await scrollMaxNow();
  const step = Math.round(H * 0.75);
  let allDrawn = true, worstStop = null, heldOk = true, heldDetail = '', pixelsOk = true;
  let heapMid = null, bandMid = 0, stopIndex = 0;
  for (let y = step; ; y = Math.min(scrollMax, y + step)) {
    await page.evaluate((to) => window.scrollTo(0, to), y);
    const ok = await page.waitForFunction(() => {
      const cards = [...document.querySelectorAll('chair-fit')].filter((el) => { const r = el.getBoundingClientRect(); return r.bottom > 0 && r.top < innerHeight; });
      return cards.every((el) => window.__track.drawn(el));
    }, null, { timeout: DRAW_TIMEOUT_MS, polling: 100 }).then(() => true, () => false);
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const s = await page.evaluate(stopState);
    measured.stops.push({ y: s.scrollY, onScreen: s.onScreen.length, held: s.held, band: s.band, heldPixels: s.heldPixels });
    if (!ok) { allDrawn = false; worstStop ??= s; }
    if (s.held > s.band) { heldOk = false; heldDetail ||= `at y=${s.scrollY}: ${s.held} views held, ${s.band} cards within the band`; }
    if (s.heldPixels > s.band * s.maxViewPixels) pixelsOk = false;
    stopIndex++;
    if (heapMid === null && y >= scrollMax / 2) {
      heapMid = await heap(cdp);
      bandMid = s.band;
      measured.heap.push({ at: 'middle', band: s.band, ...heapMid });
      await page.screenshot({ path: join(OUT, 'shop-middle.png') });
    }
    scrollMax = await scrollMaxNow();  // the cards grow a little as their words arrive
    if (y >= scrollMax) break;
  }
  const end = await page.evaluate(stopState);
  const heapEnd = await heap(cdp);
  measured.heap.push({ at: 'end', band: end.band, ...heapEnd });
  await page.screenshot({ path: join(OUT, 'shop-bottom.png') });
  const track = await page.evaluate(() => window.__track.cards);
  const latencies = track.filter((c) => c.enteredAt !== null && c.drawnAt !== null).map((c) => Math.max(0, c.drawnAt - c.enteredAt) / 1000);
  const sorted = [...latencies].sort((a, b) => a - b);
  timings.scrollInToDrawn_s = {
    n: latencies.length, median: Number(median(latencies).toFixed(2)), p90: Number((sorted[Math.floor(sorted.length * 0.9)] ?? NaN).toFixed(2)),
    max: Number((sorted[sorted.length - 1] ?? NaN).toFixed(2)), within1s: latencies.filter((x) => x <= 1).length,
  };
  check('every card is drawn once it is on screen, at every stop of the scroll', allDrawn && track.every((c) => c.drawnAt !== null),
    `${track.filter((c) => c.drawnAt !== null).length} of 60 drawn over ${stopIndex} stops` +
    `${track.some((c) => c.drawnAt === null) ? ` (not seen drawn: ${track.filter((c) => c.drawnAt === null).map((c) => `${c.id}${c.enteredAt === null ? ' never on screen' : ''}`).join(', ')})` : ''}${worstStop ? `; not all drawn at y=${worstStop.scrollY}: ${JSON.stringify(worstStop.onScreen)}` : ''}`);
  console.log(`goal (not asserted): a card drawn within 1 s of scrolling in: ${timings.scrollInToDrawn_s.within1s} of ${latencies.length}; ` +
    `median ${timings.scrollInToDrawn_s.median} s, 90th percentile ${timings.scrollInToDrawn_s.p90} s, max ${timings.scrollInToDrawn_s.max} s`);

  const gl = await page.evaluate(() => window.__gl);
  check('one WebGL context for the whole page (at most two)', gl.contexts >= 1 && gl.contexts <= 2, `${gl.contexts} created`);
  check('no WebGL context lost, no "Too many active WebGL contexts"', gl.lost === 0 && log.contextWarnings.length === 0,
    `${gl.lost} lost${log.contextWarnings.length ? `; ${log.contextWarnings.slice(0, 2).join(' | ')}` : ''}`);
  const maxHeld = Math.max(...measured.stops.map((s) => s.held)), maxBand = Math.max(...measured.stops.map((s) => s.band));
  check('cards far from the screen give their 3D views back (views held <= cards within the resident band)', heldOk && pixelsOk,
    heldDetail || `at most ${maxHeld} views held at a stop, the band held up to ${maxBand} cards; ${end.held} held at the bottom`);

  // Memory, against the bounds set above.
  const sMax = Math.max(...log.chairBytes);
  const rMax = Math.max(first.band, ...measured.stops.map((s) => s.band));
  const bound1 = heapFirst.total + Math.max(0, rMax - first.band) * 3 * sMax + 8 * MiB;
  const bound2 = (heapMid?.total ?? Infinity) + Math.max(0, end.band - bandMid) * 3 * sMax + 2 * MiB;
  check('memory bounded over the scroll: end <= first screen + (R_max - R_first) x 3 S_max + 8 MiB', heapEnd.total <= bound1,
    `first screen ${mb(heapFirst.total)} (heap ${mb(heapFirst.used)}, Blink ${mb(heapFirst.blink)}, buffers ${mb(heapFirst.buffers)}); end ${mb(heapEnd.total)} ` +
    `(heap ${mb(heapEnd.used)}, Blink ${mb(heapEnd.blink)}, buffers ${mb(heapEnd.buffers)}); bound ${mb(bound1)} (R ${first.band} -> ${rMax}, S_max ${(sMax / 1024).toFixed(0)} KiB)`);
  check('memory bounded over the scroll: the second half adds nothing beyond its resident set (end <= middle + 2 MiB)', heapEnd.total <= bound2,
    `middle ${mb(heapMid?.total ?? NaN)}, end ${mb(heapEnd.total)}, bound ${mb(bound2)} (R ${bandMid} -> ${end.band})`);

  // --- colourways ----------------------------------------------------------------------------------------
  const colours = await page.evaluate(async () => {
    const out = {};
    for (const id of ['p13', 'p23', 'p33', 'p43']) {
      const el = document.getElementById(id);
      el.scrollIntoView({ block: 'center' });
      const deadline = performance.now() + 30000;
      while (performance.now() < deadline && !window.__track.drawn(el)) await new Promise((r) => setTimeout(r, 100));
      await new Promise((r) => setTimeout(r, 300));
      const canvas = el.shadowRoot.querySelector('.view canvas');
      const d = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
      let r = 0, g = 0, b = 0, n = 0;
      for (let i = 0; i < d.length; i += 4) {
        const max = Math.max(d[i], d[i + 1], d[i + 2]), min = Math.min(d[i], d[i + 1], d[i + 2]);
        if (max - min < 18) continue;  // greys: the floor, the background, the legs
        r += d[i]; g += d[i + 1]; b += d[i + 2]; n++;
      }
      out[id] = { variant: el.getAttribute('variant'), variants: el.variants, rgb: n ? [r / n, g / n, b / n].map(Math.round) : null, coloured: n };
    }
    return out;
  });
  const hueOf = ([r, g, b]) => { const max = Math.max(r, g, b), min = Math.min(r, g, b); if (max === min) return 0; const h = max === r ? ((g - b) / (max - min)) % 6 : max === g ? (b - r) / (max - min) + 2 : (r - g) / (max - min) + 4; return (h * 60 + 360) % 360; };
  const c = (id) => colours[id]?.rgb;
  check('the armchair\'s four colourways (KHR_materials_variants) are listed and drawn in their own colours',
    colours.p13?.variants?.length === 4 && c('p13') && c('p23') && c('p33') && c('p43') &&
    hueOf(c('p13')) > 180 && hueOf(c('p13')) < 260 &&   // slate felt: blue-grey
    hueOf(c('p23')) > 20 && hueOf(c('p23')) < 60 &&     // ochre wool
    hueOf(c('p33')) > 90 && hueOf(c('p33')) < 180 &&    // forest velvet: green
    hueOf(c('p43')) > 10 && hueOf(c('p43')) < 40,       // tan leather
  Object.entries(colours).map(([id, v]) => `${id} ${v.variant}: rgb(${v.rgb}) hue ${v.rgb ? hueOf(v.rgb).toFixed(0) : '-'}`).join('; '));
  await page.locator('#p23').scrollIntoViewIfNeeded();
  await page.waitForFunction(() => ['p20', 'p21', 'p22', 'p23', 'p24'].every((id) => window.__track.drawn(document.getElementById(id))), null, { timeout: DRAW_TIMEOUT_MS }).catch(() => {});
  await page.screenshot({ path: join(OUT, 'shop-colourways.png') });

  // --- one body for the whole page -----------------------------------------------------------------------
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.evaluate(() => new Promise((r) => setTimeout(r, 500)));
  await page.locator('#p1').scrollIntoViewIfNeeded();
  const tFit = Date.now();
  await page.locator('#p1 .try').click();
  await page.waitForFunction(() => window.__scores.length >= 1, null, { timeout: 120_000 }).catch(() => {});
  timings.shopTryIt_s = Number(secs(tFit));
  const fit1 = await page.evaluate(() => window.__scores[0] ?? null);
  check('Try it on a card of the shop seats the page\'s body', !!fit1 && Object.keys(fit1.pose.joints).length === 18 && Math.abs(fit1.body.stature_m - 1.65) < 0.005,
    fit1 ? `${fit1.chair.file}, ${fit1.body.stature_m} m, ${timings.shopTryIt_s} s` : 'no score');
  const bar = page.locator('chair-fit-body input#height-cm');
  await bar.fill('181');
  const lines = await page.evaluate(() => [...document.querySelectorAll('chair-fit')].filter((el) => /181\.0 cm/.test(el.shadowRoot.querySelector('.body-text').textContent)).length);
  check('a new height in the bar is in every card\'s line at once', lines === 60, `${lines} of 60 cards say 181.0 cm in the same task`);
  await page.waitForFunction(() => window.__scores.some((s) => Math.abs(s.body.stature_m - 1.81) < 0.005), null, { timeout: 120_000 }).catch(() => {});
  const refit = await page.evaluate(() => window.__scores.find((s) => Math.abs(s.body.stature_m - 1.81) < 0.005) ?? null);
  check('the fitted card fits again for the new body', !!refit && refit.chair.file === fit1?.chair.file, refit ? `${refit.chair.file}, ${refit.body.stature_m} m` : 'no refit');
  const other = await context.newPage();
  await other.goto(shopUrl, { waitUntil: 'load' });
  await other.locator('chair-fit-body input#weight').fill('72');
  await page.waitForFunction(() => /72\.0 kg/.test(document.querySelector('#p1').shadowRoot.querySelector('.body-text').textContent), null, { timeout: 5_000 }).catch(() => {});
  const fromOther = await page.evaluate(() => ({
    card: document.querySelector('#p1').shadowRoot.querySelector('.body-text').textContent,
    bar: document.querySelector('chair-fit-body').shadowRoot.querySelector('#weight').value,
  }));
  check('a change in another tab reaches this page (the storage event)', /181\.0 cm, 72\.0 kg/.test(fromOther.card) && fromOther.bar === '72', JSON.stringify(fromOther));
  await other.close();

  // --- a lost context --------------------------------------------------------------------------------------
  const lost = await page.evaluate(async () => {
    const pr = globalThis[Symbol.for('chairfit.PageRenderer')];
    const el = document.querySelector('#p2');
    const ext = pr.renderer.getContext().getExtension('WEBGL_lose_context');
    ext.loseContext();
    await new Promise((r) => setTimeout(r, 300));
    const keptPicture = window.__track.drawn(el);
    ext.restoreContext();
    await new Promise((r) => setTimeout(r, 800));
    const canvas = el.shadowRoot.querySelector('.view canvas');
    const before = canvas.toDataURL();
    canvas.dispatchEvent(new KeyboardEvent('keydown', { key: 'ArrowLeft', code: 'ArrowLeft', keyCode: 37, bubbles: true }));
    await new Promise((r) => setTimeout(r, 600));
    return { keptPicture, redrawn: canvas.toDataURL() !== before && window.__track.drawn(el), contextLost: pr.contextLost };
  });
  check('a lost WebGL context keeps the pictures, and the cards draw again once it is back', lost.keptPicture && lost.redrawn && !lost.contextLost, JSON.stringify(lost));

  check('no console errors', log.errors.length === 0, log.errors.slice(0, 5).join(' | '));
  check('no request outside the origin', log.foreign.length === 0, log.foreign.slice(0, 5).join(' | '));
  writeFileSync(join(OUT, 'shop-log.json'), JSON.stringify({ timings, measured, gl, chairFiles: log.chairBytes.length, sMax }, null, 1));
  console.log(`timings: ${JSON.stringify(timings)}`);
  await context.close();
} catch (err) {
  check('shop e2e run completed', false, err instanceof Error ? err.stack ?? err.message : String(err));
} finally {
  await browser?.close().catch(() => {});
  await server?.close();
}

finish();
