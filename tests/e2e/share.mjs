// The "results that travel" checks of the e2e run (tests/e2e/run.mjs calls them with its page and check()):
// a fit's link (the body and the chair after "#", nothing in the query) opened by someone else (a fresh
// browser profile) gives the same fit, number for number, with the body saved as "From a link"; a designed
// chair travels by its design and opens in designer mode on the same fit; a chair file of one's own cannot
// travel and the page says so; a link that cannot be read says why; the picture (PNG: the size it says, the
// seated body in it, the score band drawn), the printed report (chromium's page.pdf: one A4 page; in print
// media only the report shows, with the score, every checklist reason, the body's numbers, the chair's
// parameters and the pressure map), the seated body as GLB and the result as JSON.
// Screenshots and files in tests/e2e/out/: share-reopened.png, share-design-reopened.png, share-picture.png,
// share-report.pdf, share-report-print.png, share-file-chair.png.
//   Alone, against a running server:  E2E_URL=http://127.0.0.1:5182/ node tests/e2e/share.mjs
import { mkdtempSync, readFileSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { CHROMIUM, DESKTOP } from './support/checks.mjs';

const clean = (t) => (t ?? '').replace(/\s+/g, ' ').trim();
const state = (page, key) => page.evaluate((k) => JSON.parse(JSON.stringify(window.__app[k])), key);

/** The numbers two fits must share to be "the same fit": the pose, the contacts, the scores, the pressure. */
const fitNumbers = (page) => page.evaluate(() => {
  const r = window.__app.fit.report;
  return r && { seat: r.pose.seat, angles: r.pose.angles_deg, contacts: r.pose.contacts_m2, support: r.pose.support, joints: r.pose.joints,
    scores: r.scores ?? null, pressure: r.pressure ? { seatPeak_kPa: r.pressure.seatPeak_kPa, seatMean_kPa: r.pressure.seatMean_kPa } : null,
    chair: r.chair.seats.map((s) => s.designParameters) };
});

async function waitFit(page, before, timeout = 180_000) {
  await page.waitForFunction((n) => (window.__app.fit.state === 'done' && window.__app.fit.results > n) || ['failed', 'cancelled'].includes(window.__app.fit.state),
    before, { timeout, polling: 50 }).catch(() => {});
  return state(page, 'fit');
}

/** Clicks a button that offers a download; returns the file's bytes and name. */
async function download(page, selector, OUT, saveAs) {
  const [d] = await Promise.all([page.waitForEvent('download', { timeout: 30_000 }), page.locator(selector).click()]);
  const path = join(OUT, saveAs ?? d.suggestedFilename());
  await d.saveAs(path);
  return { name: d.suggestedFilename(), bytes: readFileSync(path), path };
}

/** Shares of a PNG's pixels in its top part (the view) and its bottom band, read by the page's decoder. */
function pngStats(page, bytes, bandHeight) {
  return page.evaluate(async ([b64, band]) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.naturalWidth; c.height = img.naturalHeight;
    const ctx = c.getContext('2d');
    ctx.drawImage(img, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    let skin = 0, view = 0, ink = 0, bandPx = 0;
    const bandTop = c.height - band;
    for (let y = 0; y < c.height; y++) for (let x = 0; x < c.width; x++) {
      const i = 4 * (y * c.width + x), r = d[i], g = d[i + 1], bl = d[i + 2];
      if (y < bandTop) {
        view++;
        const max = Math.max(r, g, bl), min = Math.min(r, g, bl);
        if (max >= 60 && max === r && max > min) {
          const sat = (max - min) / max, hue = 60 * (((g - bl) / (max - min) + 6) % 6);
          if (sat >= 0.15 && sat <= 0.5 && hue >= 8 && hue <= 36) skin++;
        }
      } else {
        bandPx++;
        if (r + g + bl < 200) ink++;
      }
    }
    return { w: c.width, h: c.height, skin: skin / Math.max(1, view), ink: ink / Math.max(1, bandPx) };
  }, [bytes.toString('base64'), bandHeight]);
}

/** Two designs with the same fields and the same 32-bit floats (the core's precision; the link writes the shortest digits). */
const sameFloats = (a, b) => !!a && !!b && Object.keys(a).length === Object.keys(b).length &&
  Object.keys(a).every((k) => (typeof a[k] === 'number' ? Math.fround(a[k]) === Math.fround(b[k]) : a[k] === b[k]));

/** Pages in a PDF chromium wrote (its page objects, not the page tree). */
const pdfPages = (bytes) => (bytes.toString('latin1').match(/\/Type\s*\/Page(?![a-z])/g) ?? []).length;

export async function shareChecks({ page, check, OUT, timings }) {
  const { chromium } = await import('playwright-core');
  await page.setViewportSize({ width: 1280, height: 800 });
  await page.locator('#tab-catalogue').click().catch(() => {});
  await page.waitForFunction(() => !window.__app.busy && !window.__app.bodyBusy && window.__app.fit.state !== 'running', null, { timeout: 60_000 }).catch(() => {});
  // A body of its own (not a default one a fresh profile has too), in metric, fitted on the office chair.
  await page.locator('label[for="body-units-metric"]').click();
  await page.locator('#body-weight').fill('71.5');
  await page.waitForTimeout(300);
  await page.waitForFunction(() => !window.__app.bodyBusy && Math.abs(window.__app.body?.mass_kg - 71.5) < 0.3, null, { timeout: 60_000 }).catch(() => {});
  await page.locator('.catalogue-button[data-chair="office"]').click();
  await page.waitForFunction(() => window.__app.chair === 'Office chair' && !window.__app.busy, null, { timeout: 30_000 }).catch(() => {});
  if ((await state(page, 'fit')).stale || !(await state(page, 'fit')).shown) {
    const before = (await state(page, 'fit')).results;
    await page.locator('#try-it').click();
    await waitFit(page, before);
  }
  const original = await fitNumbers(page);
  const shownBody = (await state(page, 'fit')).shown?.body;

  // --- the link --------------------------------------------------------------------------------------------
  const note = clean(await page.locator('#share-link-note').innerText().catch(() => ''));
  check('under the result: "Keep or share this fit" with a link, a picture, the report, GLB and JSON', await page.locator('#keep').isVisible() &&
    (await page.locator('#keep button').count()) === 5 && /never send that part to a server/.test(note), `"${note.slice(0, 90)}…"`);
  await page.locator('#share-link').click();
  await page.waitForFunction(() => window.__app.share.link, null, { timeout: 5_000 }).catch(() => {});
  const link = await page.locator('#share-url').inputValue().catch(() => '');
  const u = link ? new URL(link) : null;
  const sent = u ? `${u.origin}${u.pathname}${u.search}` : '';
  check('the link holds the body and the chair after "#" only (a server sees no body numbers)', !!u && u.search === '' && /^#fit=1&/.test(u.hash) &&
    /stature_m=/.test(u.hash) && /chair=office/.test(u.hash) && !/stature|mass|chair=/.test(sent), link.slice(0, 160));

  // Someone else opens it: a fresh profile, no saved bodies.
  const profile = mkdtempSync(join(tmpdir(), 'chairfit-e2e-share-'));
  const other = await chromium.launchPersistentContext(profile, { ...CHROMIUM, ...DESKTOP });
  const errors = [];
  try {
    const p2 = other.pages()[0] ?? (await other.newPage());
    p2.on('pageerror', (e) => errors.push(e.message));
    p2.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    const t = Date.now();
    await p2.goto(link, { waitUntil: 'load' });
    await p2.waitForFunction(() => window.__app?.share?.opened && window.__app.share.opened.state !== 'opening', null, { timeout: 240_000 }).catch(() => {});
    timings.shareReopen_s = (Date.now() - t) / 1000;
    const opened = await state(p2, 'share');
    const reopened = await fitNumbers(p2);
    const bodies = (await p2.locator('#body-select option').allTextContents()).map(clean);
    const same = JSON.stringify(reopened) === JSON.stringify(original);
    if (!same) for (const k of Object.keys(original ?? {})) if (JSON.stringify(original[k]) !== JSON.stringify(reopened?.[k])) console.log(`  differs: ${k}: ${JSON.stringify(original[k]).slice(0, 300)} | ${JSON.stringify(reopened?.[k]).slice(0, 300)}`);
    check('the link opened elsewhere: the same chair, the same body (saved as "From a link") and the same fit, number for number', opened.opened?.state === 'done' &&
      same && bodies.includes('From a link') && (await p2.evaluate(() => window.__app.chair)) === 'Office chair' && (await p2.evaluate(() => location.hash)) === '',
      `${opened.opened?.state}${opened.opened?.error ? `: ${opened.opened.error}` : ''} in ${timings.shareReopen_s.toFixed(1)} s; bodies ${bodies.join(', ')}; score ${reopened?.scores?.total} vs ${original?.scores?.total}; knees ${reopened?.angles?.l_knee} vs ${original?.angles?.l_knee}`);
    await p2.screenshot({ path: join(OUT, 'share-reopened.png') });

    // A link that cannot be read says why, and the page goes on.
    await p2.evaluate(() => { location.hash = 'fit=1&sex=female&stature_m=3&mass_kg=65&age_years=35&chair=office&seat=0'; });
    await p2.waitForFunction(() => window.__app.share.opened?.state === 'failed', null, { timeout: 10_000 }).catch(() => {});
    const bad = clean(await p2.locator('#link-notice').innerText().catch(() => ''));
    check('a link with impossible numbers says what is wrong (and the fit shown stays)', /could not be opened: The body in the link cannot be used: the height must be 1\.2–2\.2 m/.test(bad) &&
      (await state(p2, 'fit')).state === 'done', `"${bad}"`);

    // --- a designed chair travels by its design -----------------------------------------------------------
    await page.locator('#tab-designer').click();
    await page.waitForSelector('#design-seatHeight_m', { timeout: 10_000 }).catch(() => {});
    const d0 = await state(page, 'designer');
    await page.locator('#design-seatHeight_m').fill('0.44');
    await page.waitForFunction((n) => (window.__app.designer.state === 'done' && window.__app.designer.refits > n) || window.__app.designer.state === 'failed', d0.refits, { timeout: 120_000 }).catch(() => {});
    const designed = await fitNumbers(page);
    const design = (await state(page, 'designer')).design;
    await page.locator('#share-link').click();
    await page.waitForFunction((old) => window.__app.share.link && window.__app.share.link !== old, link, { timeout: 5_000 }).catch(() => {});
    const designLink = await page.locator('#share-url').inputValue().catch(() => '');
    check('a designed chair\'s link carries its design', /chair=design/.test(designLink) && /d\.kind=office/.test(designLink) && /d\.seatHeight_m=0\.44(&|$)/.test(designLink), designLink.slice(0, 140));
    const t2 = Date.now();
    await p2.goto(designLink, { waitUntil: 'load' });
    await p2.waitForFunction(() => window.__app?.share?.opened && window.__app.share.opened.state !== 'opening', null, { timeout: 240_000 }).catch(() => {});
    timings.shareDesignReopen_s = (Date.now() - t2) / 1000;
    const d2 = await state(p2, 'designer');
    const designedAgain = await fitNumbers(p2);
    const slider = await p2.locator('#design-seatHeight_m').inputValue().catch(() => '');
    for (const k of Object.keys(designed ?? {})) if (JSON.stringify(designed[k]) !== JSON.stringify(designedAgain?.[k])) console.log(`  differs: ${k}: ${JSON.stringify(designed[k]).slice(0, 300)} | ${JSON.stringify(designedAgain?.[k]).slice(0, 300)}`);
    check('the design link opens designer mode on the same design and the same fit', (await state(p2, 'share')).opened?.state === 'done' && d2.active &&
      sameFloats(d2.design, design) && Math.abs(Number(slider) - 0.44) < 1e-6 && JSON.stringify(designedAgain) === JSON.stringify(designed),
      `slider ${slider}; score ${designedAgain?.scores?.total} vs ${designed?.scores?.total} in ${timings.shareDesignReopen_s.toFixed(1)} s`);
    await p2.screenshot({ path: join(OUT, 'share-design-reopened.png') });
    check('no errors in the page that opened the links', errors.length === 0, errors.slice(0, 3).join(' | '));
  } finally {
    await other.close();
    rmSync(profile, { recursive: true, force: true });
  }

  // --- the picture, the report, the downloads (of the design fit shown) --------------------------------
  const fitShown = await state(page, 'fit');
  const pic = await download(page, '#save-picture', OUT, 'share-picture.png');
  const info = (await state(page, 'share')).lastPicture;
  const stats = info ? await pngStats(page, pic.bytes, Math.round(132 * info.width / 800)) : null;
  const sig = pic.bytes.subarray(0, 8).toString('hex') === '89504e470d0a1a0a';
  const w = pic.bytes.readUInt32BE(16), h = pic.bytes.readUInt32BE(20);
  check('"Save a picture" gives a PNG of the seated body on the chair, the score band under it', sig && !!info && w === info.width && h === info.height && w >= 720 &&
    /^chairfit-.+\.png$/.test(pic.name) && !!stats && stats.skin > 0.02 && stats.ink > 0.005 && info.caption.score === fitShown.report?.scores?.total,
    `${pic.name}, ${w}x${h}, ${(pic.bytes.length / 1024).toFixed(0)} KB, skin ${(stats?.skin * 100).toFixed(1)}% of the view, ink ${(stats?.ink * 100).toFixed(1)}% of the band, score ${info?.caption?.score} "${info?.caption?.verdict}"`);

  await page.evaluate(() => { window.__printed = 0; window.print = () => { window.__printed++; }; });
  await page.locator('#print-the-report').click();
  const printed = await page.evaluate(() => window.__printed);
  const rep = (await state(page, 'share')).report;
  await page.emulateMedia({ media: 'print' });
  const printView = await page.evaluate(() => {
    const r = document.getElementById('print-report');
    const visible = (e) => !!e && getComputedStyle(e).display !== 'none' && e.getBoundingClientRect().height > 0;
    const others = [...document.body.children].filter((e) => e !== r && e.tagName !== 'SCRIPT' && visible(e)).map((e) => e.className || e.tagName);
    const imgs = [...r.querySelectorAll('img')].map((i) => ({ cls: i.className, ok: i.complete && i.naturalWidth > 0 }));
    return { shown: visible(r), others, height: r.getBoundingClientRect().height, text: r.innerText, imgs, reasons: r.querySelectorAll('.report-reasons li').length };
  });
  const checklist = fitShown.report?.scores?.checklist?.length ?? 0;
  check('in print only the report shows: the score, every reason, the body\'s numbers, the chair\'s parameters, the pressure map', printed === 1 && printView.shown &&
    printView.others.length === 0 && printView.reasons === checklist && checklist > 0 && /Overall score E/i.test(printView.text) && /Height/.test(printView.text) &&
    /Seat height/.test(printView.text) && /seat peak [\d.]+ kPa/.test(printView.text) && printView.imgs.length === 2 && printView.imgs.every((i) => i.ok) &&
    rep?.pressureMap?.length >= 1,
    `${printView.reasons} reasons of ${checklist}; images ${printView.imgs.map((i) => `${i.cls} ${i.ok}`).join(', ')}; map panels ${rep?.pressureMap?.map((p) => `${p.title} (${p.triangles} tris, ${p.peak_kPa.toFixed(1)} kPa)`).join('; ')}; others shown: ${printView.others.join(', ')}`);
  await page.screenshot({ path: join(OUT, 'share-report-print.png'), fullPage: true });
  const pdfPath = join(OUT, 'share-report.pdf');
  await page.pdf({ path: pdfPath, format: 'A4', printBackground: true, preferCSSPageSize: true });
  await page.emulateMedia({ media: 'screen' });
  const pdf = readFileSync(pdfPath);
  check('the report prints on one A4 page (chromium page.pdf)', pdf.subarray(0, 5).toString() === '%PDF-' && pdfPages(pdf) === 1,
    `${pdfPages(pdf)} page(s), ${(statSync(pdfPath).size / 1024).toFixed(0)} KB`);

  const glb = await download(page, '#download-glb', OUT);
  const glbJson = glb.bytes.readUInt32LE(0) === 0x46546c67 ? JSON.parse(glb.bytes.subarray(20, 20 + glb.bytes.readUInt32LE(12)).toString()) : null;
  check('"Seated body (.glb)" gives the posed, skinned body as a GLB', !!glbJson && glbJson.skins?.length === 1 && glbJson.meshes?.length >= 1 && /\.glb$/.test(glb.name),
    `${glb.name}, ${(glb.bytes.length / 1024).toFixed(0)} KB, ${glbJson?.nodes?.length} nodes`);
  const json = await download(page, '#download-json', OUT);
  const result = JSON.parse(json.bytes.toString());
  check('"Result (.json)" gives the fit report with the body and the chair it is for', result.chairfit === 'fit-result' && result.chair?.design?.kind === 'office' &&
    JSON.stringify(result.report?.pose?.angles_deg) === JSON.stringify(fitShown.report?.pose?.angles_deg) && result.body?.numbers?.stature_m > 1 && /#fit=1&/.test(result.link ?? ''),
    `${json.name}: ${Object.keys(result).join(', ')}`);

  // --- a chair file of one's own cannot travel ---------------------------------------------------------
  await page.locator('#tab-catalogue').click();
  const stool = readFileSync(join(fileURLToPath(new URL('../../dist/catalogue/stool.glb', import.meta.url))));
  await page.setInputFiles('#chair-file', { name: 'my-stool.glb', mimeType: 'model/gltf-binary', buffer: stool });
  await page.waitForFunction(() => window.__app.chair === 'my-stool.glb' && !window.__app.busy, null, { timeout: 30_000 }).catch(() => {});
  const before = (await state(page, 'fit')).results;
  await page.locator('#try-it').click();
  await waitFit(page, before);
  const fileNote = clean(await page.locator('#share-link-note').innerText().catch(() => ''));
  check('a fit on a chair file of one\'s own: no link, and the page says why (the picture and downloads still work)', await page.locator('#share-link').isDisabled() &&
    /cannot carry your own chair file \(my-stool\.glb\)/.test(fileNote) && await page.locator('#save-picture').isEnabled(), `"${fileNote}"`);
  await page.locator('#keep').scrollIntoViewIfNeeded();
  await page.screenshot({ path: join(OUT, 'share-file-chair.png') });
  if (shownBody) await page.locator('.catalogue-button[data-chair="office"]').click();
  await page.waitForFunction(() => !window.__app.busy, null, { timeout: 30_000 }).catch(() => {});
}

// Alone: E2E_URL=http://127.0.0.1:5182/ node tests/e2e/share.mjs
if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  const { runAlone } = await import('./support/alone.mjs');
  await runAlone('share', process.env.E2E_URL ?? 'http://127.0.0.1:5182/', shareChecks);
}
