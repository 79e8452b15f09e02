// The app on a laptop and a phone, for everyone (tests/e2e/run.mjs calls these with its page and check()):
// at 1280 x 800 the score card and its reasons are read by scrolling the page (no box of their own that
// scrolls), the card is brought up beside the 3D view after Try it and the view stays in sight; on a
// 375 x 812 phone the chair and "Try it" are within the first screen and the result follows the 3D view;
// an axe-core audit (injected from node_modules, never fetched) finds no serious or critical violation on
// either; in forced colours (chromium's emulation) the key text keeps its contrast, measured on the pixels
// drawn; a multi-file glTF (the .gltf, its .bin in a subfolder, a texture) chosen as files, as a folder, and
// dropped at once, is analysed.
// Screenshots: layout-laptop-1280x800.png, layout-phone-375x812-top.png, layout-phone-375x812-result.png,
// layout-forced-colors.png, layout-forced-colors-phone.png.
//   Alone, against a running server:  E2E_URL=http://127.0.0.1:5182/ node tests/e2e/layout.mjs
import { mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = join(fileURLToPath(new URL('.', import.meta.url)), '..', '..');
const AXE = createRequire(import.meta.url).resolve('axe-core/axe.min.js');
const frames = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
const rect = (page, sel) => page.evaluate((s) => { const e = document.querySelector(s); if (!e) return null; const r = e.getBoundingClientRect(); return { top: r.top, bottom: r.bottom, left: r.left, right: r.right, height: r.height }; }, sel);

async function tryIt(page, timeout = 180_000) {
  const before = await page.evaluate(() => window.__app.fit.results);
  await page.locator('#try-it').click();
  await page.waitForFunction((n) => (window.__app.fit.state === 'done' && window.__app.fit.results > n) || ['failed', 'cancelled'].includes(window.__app.fit.state),
    before, { timeout, polling: 50 }).catch(() => {});
  await page.waitForTimeout(700);  // the page's smooth scroll to the result
  return page.evaluate(() => window.__app.fit.state);
}

/** Ancestors of `sel` (and itself) that scroll their own content (a box with a scroll bar), page excluded. */
const scrollBoxes = (page, sel) => page.evaluate((s) => {
  const out = [];
  for (let e = document.querySelector(s); e && e !== document.documentElement && e !== document.body; e = e.parentElement) {
    const cs = getComputedStyle(e);
    if (/(auto|scroll)/.test(cs.overflowY) && e.scrollHeight > e.clientHeight + 1) out.push(`${e.tagName.toLowerCase()}.${e.className} (${e.clientHeight} px)`);
  }
  return out;
}, sel);

/** axe-core's audit of the page as it is: violations by impact. */
async function axeAudit(page) {
  if (!(await page.evaluate(() => typeof window.axe === 'object'))) await page.addScriptTag({ path: AXE });
  return page.evaluate(async () => {
    const r = await window.axe.run(document, { resultTypes: ['violations'] });
    return r.violations.map((v) => ({ id: v.id, impact: v.impact, help: v.help, nodes: v.nodes.length, where: v.nodes.slice(0, 3).map((n) => n.target.join(' ')) }));
  });
}

/**
 * The contrast of what is drawn in an element's box: its most common colour (the background) against the
 * pixel farthest from it in luminance (the text), as a WCAG ratio.
 */
async function drawnContrast(page, selector) {
  const loc = page.locator(selector).first();
  if (!(await loc.isVisible().catch(() => false))) return null;
  const png = await loc.screenshot();
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.naturalWidth; c.height = img.naturalHeight;
    const ctx = c.getContext('2d');
    ctx.drawImage(img, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    const lum = (r, g, b) => { const f = (x) => { x /= 255; return x <= 0.03928 ? x / 12.92 : ((x + 0.055) / 1.055) ** 2.4; }; return 0.2126 * f(r) + 0.7152 * f(g) + 0.0722 * f(b); };
    const counts = new Map();
    for (let i = 0; i < d.length; i += 4) { const k = (d[i] << 16) | (d[i + 1] << 8) | d[i + 2]; counts.set(k, (counts.get(k) ?? 0) + 1); }
    const bg = [...counts].sort((a, b) => b[1] - a[1])[0][0];
    const lb = lum(bg >> 16, (bg >> 8) & 255, bg & 255);
    let best = 1;
    for (const [k, n] of counts) {
      if (n < 3) continue;  // a stray anti-aliased pixel is not the text's colour
      const l = lum(k >> 16, (k >> 8) & 255, k & 255);
      best = Math.max(best, (Math.max(l, lb) + 0.05) / (Math.min(l, lb) + 0.05));
    }
    return best;
  }, png.toString('base64'));
}

/** A .gltf of a catalogue chair with its buffer in buffers/ and a texture in textures/ (the material names it). */
function multiFileChair(dir) {
  const glb = readFileSync(join(ROOT, 'dist', 'catalogue', 'dining.glb'));
  const jsonLen = glb.readUInt32LE(12);
  const json = JSON.parse(glb.subarray(20, 20 + jsonLen).toString());
  const binStart = 20 + jsonLen;
  const bin = glb.subarray(binStart + 8, binStart + 8 + glb.readUInt32LE(binStart));
  json.buffers = [{ uri: 'buffers/dining%20chair.bin', byteLength: bin.length }];
  // A 1x1 PNG texture on every material, as a product file would have.
  const png = Buffer.from('89504e470d0a1a0a0000000d4948445200000001000000010802000000907753de0000000c4944415408d763f8cfc0000003010100c9fe92ef0000000049454e44ae426082', 'hex');
  json.images = [{ uri: 'textures/wood.png' }];
  json.textures = [{ source: 0 }];
  for (const m of json.materials ?? []) m.pbrMetallicRoughness = { ...(m.pbrMetallicRoughness ?? {}), baseColorTexture: { index: 0 } };
  const gltf = Buffer.from(JSON.stringify(json));
  mkdirSync(join(dir, 'buffers'), { recursive: true });
  mkdirSync(join(dir, 'textures'), { recursive: true });
  writeFileSync(join(dir, 'dining chair.gltf'), gltf);
  writeFileSync(join(dir, 'buffers', 'dining chair.bin'), bin);
  writeFileSync(join(dir, 'textures', 'wood.png'), png);
  return { gltf, bin, png };
}

async function waitChair(page, name) {
  await page.waitForFunction((n) => (window.__app.chair === n && !window.__app.busy) || window.__app.error, name, { timeout: 60_000 }).catch(() => {});
  return page.evaluate(() => ({ chair: window.__app.chair, error: window.__app.error, seats: window.__app.report?.seats?.length ?? 0, parts: window.__app.report?.labelsFrom }));
}

export async function layoutChecks({ page, check, OUT, timings }) {
  // --- a laptop: 1280 x 800 ------------------------------------------------------------------------------
  await page.setViewportSize({ width: 1280, height: 800 });
  await page.locator('#tab-catalogue').click().catch(() => {});
  await page.locator('.catalogue-button[data-chair="armchair"]').click();
  await page.waitForFunction(() => window.__app.chair === 'Armchair' && !window.__app.busy && !window.__app.bodyBusy, null, { timeout: 60_000 }).catch(() => {});
  await page.evaluate(() => window.scrollTo(0, 0));
  const t = Date.now();
  const state = await tryIt(page);
  timings.layoutTryIt_s = (Date.now() - t) / 1000;
  const card = await rect(page, '[data-testid="score-card"]');
  const first = await rect(page, '[data-testid="checklist"] li');
  const view = await rect(page, '#viewer');
  const boxes = await scrollBoxes(page, '[data-testid="checklist"]');
  check('at 1280x800 after Try it: the score card and its first reason in sight beside the 3D view, in no scroll box of their own', state === 'done' &&
    !!card && card.top >= 40 && card.top < 300 && !!first && first.bottom <= 800 && !!view && view.top >= 0 && view.bottom <= 800 && view.right <= card.left && boxes.length === 0,
    `card at ${card?.top?.toFixed(0)} px, first reason ends at ${first?.bottom?.toFixed(0)}, view ${view?.top?.toFixed(0)}-${view?.bottom?.toFixed(0)}; scroll boxes: ${boxes.join(', ') || 'none'}`);
  await page.screenshot({ path: join(OUT, 'layout-laptop-1280x800.png') });
  // Read to the last reason: the page scrolls, the 3D view stays.
  await page.locator('[data-testid="checklist"] li').last().scrollIntoViewIfNeeded();
  await frames(page);
  const last = await rect(page, '[data-testid="checklist"] li:last-child');
  const viewAfter = await rect(page, '#viewer');
  check('reading down to the last reason scrolls the page; the 3D view stays in sight beside it', !!last && last.bottom <= 800 && last.top >= 0 && !!viewAfter &&
    viewAfter.top >= 0 && viewAfter.bottom <= 800 && (await page.evaluate(() => window.scrollY)) > 0,
    `last reason ${last?.top?.toFixed(0)}-${last?.bottom?.toFixed(0)}, view ${viewAfter?.top?.toFixed(0)}-${viewAfter?.bottom?.toFixed(0)}, page scrolled ${await page.evaluate(() => Math.round(window.scrollY))} px`);

  const axeLaptop = await axeAudit(page);
  const badLaptop = axeLaptop.filter((v) => v.impact === 'serious' || v.impact === 'critical');
  check('axe-core at 1280x800 with a result shown: no serious or critical violation', badLaptop.length === 0,
    `${axeLaptop.length} violation(s): ${axeLaptop.map((v) => `${v.id} (${v.impact}, ${v.nodes}: ${v.where.join(' ; ')})`).join(' | ') || 'none'}`);

  // --- forced colours --------------------------------------------------------------------------------------
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.emulateMedia({ forcedColors: 'active' });
  await frames(page);
  await page.screenshot({ path: join(OUT, 'layout-forced-colors.png') });
  const keys = ['#try-it', '.fit-title', '[data-testid="score-card"] .score-number', '[data-testid="checklist"] li .check-text', '.catalogue-button[aria-pressed="true"]',
    '#body-heading', '.segmented-row input:checked + label', '.legend', '#fit-target, #try-it-target'];
  const drawn = [];
  for (const k of keys) drawn.push([k, await drawnContrast(page, k)]);
  // As drawn: chromium's computed colours do not always say what forced colours paint.
  check('in forced colours the key text has contrast: at least 4.5:1 as drawn', drawn.every(([, r]) => r !== null && r >= 4.5),
    drawn.map(([k, r]) => `${k} ${r === null ? 'not shown' : r.toFixed(1)}`).join(', '));
  const selectedMarked = await page.evaluate(() => {
    const b = document.querySelector('.catalogue-button[aria-pressed="true"]');
    return !!b && getComputedStyle(b).outlineStyle !== 'none' && parseFloat(getComputedStyle(b).outlineWidth) >= 2;
  });
  check('in forced colours the chair picked is still marked (an outline, not a colour alone)', selectedMarked);
  await page.emulateMedia({ forcedColors: 'none' });

  // --- a phone: 375 x 812 -----------------------------------------------------------------------------------
  await page.setViewportSize({ width: 375, height: 812 });
  await frames(page);
  await page.evaluate(() => window.scrollTo(0, 0));
  await frames(page);
  const tryTop = await rect(page, '#try-it');
  const tile = await rect(page, '.catalogue-button');
  const wide = await page.evaluate(() => document.documentElement.scrollWidth);
  check('at 375x812, on the first screen: the chairs to pick and "Try it" (a bar kept in sight)', !!tryTop && tryTop.top >= 0 && tryTop.bottom <= 812 && !!tile && tile.top >= 0 &&
    tile.bottom <= 812 && wide <= 375, `Try it ${tryTop?.top?.toFixed(0)}-${tryTop?.bottom?.toFixed(0)}, first chair ${tile?.top?.toFixed(0)}-${tile?.bottom?.toFixed(0)}, page width ${wide}`);
  await page.screenshot({ path: join(OUT, 'layout-phone-375x812-top.png') });
  await page.locator('.catalogue-button[data-chair="dining"]').click();
  await page.waitForFunction(() => window.__app.chair === 'Dining chair' && !window.__app.busy, null, { timeout: 60_000 }).catch(() => {});
  const phoneState = await tryIt(page);
  const viewer = await rect(page, '#viewer');
  const result = await rect(page, '#fit');
  check('on the phone the result follows the 3D view and is brought into sight after Try it', phoneState === 'done' && !!viewer && !!result && result.top >= viewer.bottom - 1 &&
    result.top < 812 && result.bottom > 0, `view ends ${viewer?.bottom?.toFixed(0)}, result at ${result?.top?.toFixed(0)}`);
  await page.screenshot({ path: join(OUT, 'layout-phone-375x812-result.png') });
  const axePhone = await axeAudit(page);
  const badPhone = axePhone.filter((v) => v.impact === 'serious' || v.impact === 'critical');
  check('axe-core at 375x812 with a result shown: no serious or critical violation', badPhone.length === 0,
    `${axePhone.length} violation(s): ${axePhone.map((v) => `${v.id} (${v.impact}, ${v.nodes}: ${v.where.join(' ; ')})`).join(' | ') || 'none'}`);
  await page.emulateMedia({ forcedColors: 'active' });
  await frames(page);
  await page.screenshot({ path: join(OUT, 'layout-forced-colors-phone.png') });
  const phoneTry = await drawnContrast(page, '#try-it');
  check('in forced colours on the phone "Try it" has contrast as drawn', phoneTry !== null && phoneTry >= 4.5, `${phoneTry?.toFixed(1)}`);
  await page.emulateMedia({ forcedColors: 'none' });
  await page.setViewportSize({ width: 1280, height: 800 });
  await frames(page);

  // --- a multi-file glTF: chosen as files, as a folder, dropped at once ---------------------------------------
  const dir = mkdtempSync(join(tmpdir(), 'chairfit-e2e-gltf-'));
  try {
    const { gltf, bin, png } = multiFileChair(join(dir, 'dining'));
    await page.setInputFiles('#chair-file', [
      { name: 'dining chair.gltf', mimeType: 'model/gltf+json', buffer: gltf },
      { name: 'dining chair.bin', mimeType: 'application/octet-stream', buffer: bin },
      { name: 'wood.png', mimeType: 'image/png', buffer: png },
    ]);
    const asFiles = await waitChair(page, 'dining chair.gltf');
    check('a .gltf chosen with its .bin and its texture at once is analysed', asFiles.chair === 'dining chair.gltf' && asFiles.error === null && asFiles.seats >= 1, JSON.stringify(asFiles));
    await page.locator('.catalogue-button[data-chair="office"]').click();
    await waitChair(page, 'Office chair');
    await page.setInputFiles('#chair-file-folder', join(dir, 'dining'));
    const asFolder = await waitChair(page, 'dining chair.gltf');
    check('a folder chosen (the .gltf, buffers/, textures/) is analysed', asFolder.chair === 'dining chair.gltf' && asFolder.error === null && asFolder.seats >= 1, JSON.stringify(asFolder));
    await page.locator('.catalogue-button[data-chair="office"]').click();
    await waitChair(page, 'Office chair');
    // Several files dropped on the page at once (a DataTransfer of files: a folder cannot be made up in a test;
    // reading a dropped folder's entries is tested in tests/unit/FileZone.test.ts).
    await page.evaluate(([g, b, p]) => {
      const dt = new DataTransfer();
      const bytes = (h) => Uint8Array.from(atob(h), (c) => c.charCodeAt(0));
      dt.items.add(new File([bytes(p)], 'wood.png', { type: 'image/png' }));
      dt.items.add(new File([bytes(g)], 'dining chair.gltf', { type: 'model/gltf+json' }));
      dt.items.add(new File([bytes(b)], 'dining chair.bin'));
      const target = document.querySelector('.viewer');
      for (const type of ['dragenter', 'dragover', 'drop']) target.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
    }, [gltf.toString('base64'), bin.toString('base64'), png.toString('base64')]);
    const dropped = await waitChair(page, 'dining chair.gltf');
    check('a .gltf, its .bin and its texture dropped at once are analysed', dropped.chair === 'dining chair.gltf' && dropped.error === null && dropped.seats >= 1, JSON.stringify(dropped));
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
  await page.locator('.catalogue-button[data-chair="office"]').click();
  await waitChair(page, 'Office chair');
}

// Alone: E2E_URL=http://127.0.0.1:5182/ node tests/e2e/layout.mjs
if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  const { runAlone } = await import('./support/alone.mjs');
  await runAlone('layout', process.env.E2E_URL ?? 'http://127.0.0.1:5182/', layoutChecks);
}
