// The "Your body" checks of the e2e run (tests/e2e/run.mjs calls them with its page and check()):
// the first body drawn, the units toggle, making a body (the measured stature on the page follows),
// validation, an own measurement, saved bodies (add, rename, select), persistence across a reload,
// a malformed avatar file dropped (readable message, previous body kept), a height-normalised scan (asks for
// the height), keyboard reachability with labels, text contrast; and the 375 px view of the panel.
import { join } from 'node:path';
import { junkBytes } from './support/junk.mjs';
import { canvasPixels, lowestContrast } from './support/page.mjs';

const anthro = (page, key) => page.locator(`[data-anthro="${key}"] td`).textContent().then((t) => (t ?? '').trim()).catch(() => '');
const bodyState = (page) => page.evaluate(() => ({ ...window.__app.body, updates: window.__app.bodyUpdates, busy: window.__app.bodyBusy, error: window.__app.bodyError }));

/** Waits until a body update after `after` updates has been drawn and nothing is pending. */
async function waitBody(page, after, timeout = 30_000) {
  await page.waitForFunction((n) => window.__app.bodyUpdates > n && !window.__app.bodyBusy, after, { timeout }).catch(() => {});
  return bodyState(page);
}

/** Shares of the body preview's pixels: drawn (not the clear colour) and body (warm: the clay body). */
async function previewDrawn(page) {
  const p = await canvasPixels(page, 'canvas.body-preview-canvas');
  return p && { drawn: p.drawn, body: p.warm };
}

/** An OBJ of a body built by the core in node, scaled to height 1 (as some scanners write it). */
async function normalisedScanObj() {
  const { loadChairfitWithBodies } = await import('../../wasm/js/node.js');
  const { GLTFLoader } = await import('three/examples/jsm/loaders/GLTFLoader.js');
  const core = await loadChairfitWithBodies();
  const { glb } = core.buildBody({ sex: 'male', stature_m: 1.75, mass_kg: 75 });
  const gltf = await new GLTFLoader().parseAsync(glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength), '');
  let mesh = null;
  gltf.scene.traverse((o) => { if (o.isSkinnedMesh) mesh = o; });
  const p = mesh.geometry.attributes.position.array, idx = mesh.geometry.index.array;
  const lines = [];
  for (let i = 0; i < p.length; i += 3) lines.push(`v ${(p[i] / 1.75).toFixed(5)} ${(p[i + 1] / 1.75).toFixed(5)} ${(p[i + 2] / 1.75).toFixed(5)}`);
  for (let i = 0; i < idx.length; i += 3) lines.push(`f ${idx[i] + 1} ${idx[i + 1] + 1} ${idx[i + 2] + 1}`);
  return Buffer.from(lines.join('\n'));
}

/** Drops files on an element the way a browser does (dragenter, dragover, drop with a DataTransfer). */
async function dropFiles(page, selector, files) {
  const dt = await page.evaluateHandle((list) => {
    const d = new DataTransfer();
    for (const f of list) d.items.add(new File([new Uint8Array(f.bytes)], f.name));
    return d;
  }, files.map((f) => ({ name: f.name, bytes: [...f.buffer] })));
  for (const type of ['dragenter', 'dragover', 'drop']) await page.dispatchEvent(selector, type, { dataTransfer: dt });
}

export async function bodyChecks({ page, check, OUT, url, timings }) {
  // --- the first body -------------------------------------------------------------------------------
  let b = await waitBody(page, 0, 45_000);
  check('a body is made and drawn on load', b.updates >= 1 && !!b.name && b.stature_m > 1, `${b.name}, ${b.source}, ${b.stature_m} m`);
  const p0 = await previewDrawn(page);
  check('body preview is drawn (the body covers > 3% of it)', !!p0 && p0.body > 0.03, p0 ? `drawn ${(p0.drawn * 100).toFixed(1)}%, body ${(p0.body * 100).toFixed(1)}%` : 'no canvas');
  const hashOf = async () => (await canvasPixels(page, 'canvas.body-preview-canvas'))?.hash;
  const before = await hashOf();
  await page.locator('canvas.body-preview-canvas').focus();
  await page.keyboard.press('ArrowRight');
  await page.waitForTimeout(150);
  const turned = await hashOf();
  await page.keyboard.press('Home');
  await page.waitForTimeout(150);
  check('the arrow keys turn the body in the preview, Home turns it back', turned !== before && (await hashOf()) === before);
  const rows = await page.locator('[data-testid="anthropometry"] tr').count();
  check('the measured anthropometry is listed', rows >= 10, `${rows} rows`);

  // --- units ------------------------------------------------------------------------------------------
  await page.locator('label[for="body-units-metric"]').click();
  const metric = {
    cm: await page.locator('#body-height-cm').inputValue(), kg: await page.locator('#body-weight').inputValue(),
    stature: await anthro(page, 'stature_m'), unit: await page.locator('#body-weight-unit').textContent(),
  };
  check('metric units: height in cm, weight in kg, table in cm', /^\d{3}(\.\d)?$/.test(metric.cm) && metric.unit === 'kg' && / cm$/.test(metric.stature) &&
    (await page.locator('#body-height-ft').isHidden()), JSON.stringify(metric));
  const updatesBeforeToggle = (await bodyState(page)).updates;
  await page.locator('label[for="body-units-imperial"]').click();
  await page.waitForTimeout(300);
  const imperial = {
    ft: await page.locator('#body-height-ft').inputValue(), in: await page.locator('#body-height-in').inputValue(),
    lb: await page.locator('#body-weight').inputValue(), stature: await anthro(page, 'stature_m'), caption: await page.locator('[data-testid="body-caption"]').textContent(),
  };
  const cmBack = (Number(imperial.ft) * 12 + Number(imperial.in)) * 2.54;
  check('imperial units: the same body in ft + in and lb, not rebuilt', Math.abs(cmBack - Number(metric.cm)) <= 1.3 &&
    Math.abs(Number(imperial.lb) * 0.45359237 - Number(metric.kg)) < 0.1 && / ft .* in$/.test(imperial.stature) && /lb/.test(imperial.caption ?? '') &&
    (await bodyState(page)).updates === updatesBeforeToggle, JSON.stringify(imperial));
  await page.locator('label[for="body-units-metric"]').click();

  // --- make a body ----------------------------------------------------------------------------------
  const pBefore = await previewDrawn(page);
  const n0 = (await bodyState(page)).updates;
  const tType = Date.now();
  await page.locator('#body-height-cm').fill('182');
  await page.locator('#body-weight').fill('84');
  b = await waitBody(page, n0);
  timings.bodyUpdate_s = (Date.now() - tType) / 1000;
  const stature = await anthro(page, 'stature_m');
  const caption = await page.locator('[data-testid="body-caption"]').textContent();
  check('typing a height and weight updates the preview and the measured stature', Math.abs(b.stature_m - 1.82) < 0.003 && Math.abs(b.mass_kg - 84) < 0.5 &&
    stature === '182.0 cm' && /182\.0 cm/.test(caption ?? ''), `${stature}, "${caption}", ${timings.bodyUpdate_s.toFixed(1)} s after typing`);
  const pAfter = await previewDrawn(page);
  check('the preview shows the taller body (more body pixels)', !!pAfter && !!pBefore && pAfter.body > pBefore.body * 1.03,
    pAfter && pBefore ? `${(pBefore.body * 100).toFixed(2)}% -> ${(pAfter.body * 100).toFixed(2)}%` : 'no canvas');
  await page.screenshot({ path: join(OUT, 'desktop-body.png') });

  // --- validation -----------------------------------------------------------------------------------
  const n1 = (await bodyState(page)).updates;
  await page.locator('#body-height-cm').fill('300');
  await page.waitForTimeout(600);
  const err = (await page.locator('#body-height-cm-error').textContent())?.trim() ?? '';
  const invalid = await page.locator('#body-height-cm').getAttribute('aria-invalid');
  check('an impossible height says why and builds nothing', /between 120 and 220 cm/.test(err) && invalid === 'true' &&
    (await bodyState(page)).updates === n1 && (await anthro(page, 'stature_m')) === '182.0 cm', JSON.stringify(err));
  await page.locator('#body-weight').fill('190');
  await page.locator('#body-height-cm').fill('150');
  await page.waitForTimeout(400);
  const bmiErr = (await page.locator('#body-weight-error').textContent())?.trim() ?? '';
  check('a weight the body model cannot make at that height names the BMI range', /BMI of \d+\.\d; the body model covers a BMI of 12 to 70/.test(bmiErr), JSON.stringify(bmiErr));
  await page.locator('#body-height-cm').fill('182');
  await page.locator('#body-weight').fill('84');
  await page.waitForTimeout(400);
  check('fixing the field clears the message', (await page.locator('#body-height-cm-error').isHidden()) && (await page.locator('#body-weight-error').isHidden()));

  // --- an own measurement -----------------------------------------------------------------------------
  await page.locator('details.measurements summary').click();
  const n2 = (await bodyState(page)).updates;
  await page.locator('#body-poplitealHeight').fill('47');
  await waitBody(page, n2);
  const pop = await anthro(page, 'poplitealHeight_m');
  check('a popliteal height I give is used and marked as mine', /yours/.test(pop) && Math.abs(parseFloat(pop) - 47) < 1.5, JSON.stringify(pop));

  // --- saved bodies ---------------------------------------------------------------------------------
  const n3 = (await bodyState(page)).updates;
  await page.locator('#body-add').click();
  b = await waitBody(page, n3);
  const names = await page.locator('#body-select option').allTextContents();
  check('"Add" makes a second body, selected and drawn', names.length === 2 && names[1] === 'Partner' && b.name === 'Partner' && Math.abs(b.stature_m - 1.78) < 0.003,
    `${names.join(', ')}; shown ${b.name} ${b.stature_m} m`);
  await page.locator('#body-rename').click();
  await page.locator('#body-name').fill('Sam');
  await page.locator('#body-name').press('Enter');
  const renamed = await page.locator('#body-select option').allTextContents();
  check('renaming it', renamed[1] === 'Sam' && /^Sam ·/.test((await page.locator('[data-testid="body-caption"]').textContent()) ?? ''), renamed.join(', '));
  const n4 = (await bodyState(page)).updates;
  await page.locator('#body-select').selectOption({ label: 'Me' });
  b = await waitBody(page, n4);
  check('selecting "Me" again brings back its numbers', b.name === 'Me' && (await page.locator('#body-height-cm').inputValue()) === '182' && Math.abs(b.stature_m - 1.82) < 0.003,
    `${b.name} ${b.stature_m} m`);

  // --- persistence ----------------------------------------------------------------------------------
  await page.reload({ waitUntil: 'load' });
  await page.waitForFunction(() => window.__app && window.__app.ready, null, { timeout: 45_000 });
  b = await waitBody(page, 0, 45_000);
  const after = {
    names: await page.locator('#body-select option').allTextContents(),
    selected: await page.locator('#body-select option:checked').textContent(),
    cm: await page.locator('#body-height-cm').inputValue(),
    pop: await page.locator('#body-poplitealHeight').inputValue(),
    metric: await page.locator('#body-units-metric').isChecked(),
    stature: await anthro(page, 'stature_m'),
  };
  check('bodies, selection, units and measurements survive a reload', after.names.join() === 'Me,Sam' && after.selected === 'Me' && after.cm === '182' &&
    after.pop === '47' && after.metric && after.stature === '182.0 cm' && b.name === 'Me', JSON.stringify(after));

  // --- a malformed avatar file, dropped ---------------------------------------------------------------
  const chairBefore = await page.evaluate(() => window.__app.chair);
  const bodyBefore = await bodyState(page);
  const pPrev = await previewDrawn(page);
  await dropFiles(page, '.avatar-drop .drop-zone', [{ name: 'broken.glb', buffer: junkBytes(300) }]);
  const box = page.locator('[data-testid="avatar-error"]');
  await box.waitFor({ state: 'visible', timeout: 20_000 }).catch(() => {});
  const boxText = (await box.isVisible()) ? (await box.innerText()).replace(/\s+/g, ' ').trim() : '';
  check('a malformed avatar file shows a readable message', boxText.includes('broken.glb') && /not a file chairfit can read/.test(boxText) &&
    /still used/.test(boxText) && !/undefined|\[object|NaN|OBJ: no vertices/.test(boxText), JSON.stringify(boxText));
  const kept = await bodyState(page);
  const pKept = await previewDrawn(page);
  check('the previous body stays after the bad file', kept.name === bodyBefore.name && kept.stature_m === bodyBefore.stature_m && kept.updates === bodyBefore.updates &&
    !!kept.error && (await anthro(page, 'stature_m')) === '182.0 cm' && !!pKept && Math.abs(pKept.body - pPrev.body) < 0.002, `${kept.name} ${kept.stature_m} m`);
  check('the dropped avatar went to the avatar, not to the chair', (await page.evaluate(() => window.__app.chair)) === chairBefore &&
    (await page.locator('#panel .error-box').isHidden()));
  await page.screenshot({ path: join(OUT, 'desktop-avatar-error.png') });

  // --- a scan normalised to height 1: asks for the height ---------------------------------------------
  const obj = await normalisedScanObj();
  await page.setInputFiles('#avatar-file', { name: 'scan.obj', mimeType: 'text/plain', buffer: obj });
  const prompt = page.locator('.stature-prompt');
  await prompt.waitFor({ state: 'visible', timeout: 30_000 }).catch(() => {});
  const promptText = (await prompt.isVisible()) ? (await prompt.innerText()).replace(/\s+/g, ' ') : '';
  check('a height-normalised scan asks for the height', /scaled to a height of 1/.test(promptText) && (await page.locator('#avatar-stature-cm').isVisible()), JSON.stringify(promptText.slice(0, 120)));
  const n5 = (await bodyState(page)).updates;
  await page.locator('#avatar-stature-cm').fill('170');
  await page.locator('.stature-prompt button[type="submit"]').click();
  b = await waitBody(page, n5, 40_000);
  check('...and is used at that height', b.source === 'scan' && Math.abs(b.stature_m - 1.70) < 0.01 && (await anthro(page, 'stature_m')) === '170.0 cm' &&
    (await page.locator('.avatar-banner').isVisible()), `${b.name}, ${b.source}, ${b.stature_m} m`);
  await page.screenshot({ path: join(OUT, 'desktop-scan.png') });
  const n6 = (await bodyState(page)).updates;
  await page.locator('#body-use-numbers').click();
  b = await waitBody(page, n6);
  check('"Use the body from my numbers" goes back to the saved body', b.name === 'Me' && b.source === 'parametric' && Math.abs(b.stature_m - 1.82) < 0.003 &&
    (await page.locator('.avatar-banner').isHidden()), `${b.name} ${b.stature_m} m`);

  // --- keyboard and labels --------------------------------------------------------------------------
  const unlabelled = await page.evaluate(() => {
    const bad = [];
    for (const e of document.querySelectorAll('input, select, button, summary, textarea, canvas[tabindex]')) {
      const style = getComputedStyle(e);
      if (e.closest('[hidden]') || style.display === 'none') continue;
      const labels = e.labels ? [...e.labels].map((l) => l.textContent).join(' ') : '';
      const name = (e.getAttribute('aria-label') || labels || e.textContent || '').trim();
      if (!name) bad.push(e.id || e.className || e.tagName);
    }
    return bad;
  });
  check('every control has a label', unlabelled.length === 0, unlabelled.join(', '));
  await page.locator('.skip-link').focus();
  const reached = new Set();
  for (let i = 0; i < 120; i++) {
    await page.keyboard.press('Tab');
    const id = await page.evaluate(() => { const a = document.activeElement; return a ? (a.id || [...a.classList].join('.') || a.tagName) : ''; });
    reached.add(id);
  }
  const want = ['body-select', 'body-add', 'body-rename', 'body-units-metric', 'body-sex-female', 'body-height-cm', 'body-weight', 'body-age',
    'avatar-file', 'chair-file', 'catalogue-button', 'reset-view', 'body-preview-canvas', 'viewer-canvas'];
  const missing = want.filter((w) => ![...reached].some((r) => r === w || r.split('.').includes(w)));
  check('the controls are reachable with the Tab key', missing.length === 0, missing.length ? `not reached: ${missing.join(', ')}` : `${reached.size} stops`);

  // --- contrast -------------------------------------------------------------------------------------
  const contrast = await lowestContrast(page, 'body');
  check('text contrast is at least 4.5:1 (WCAG AA)', contrast.ratio >= 4.5, `lowest ${contrast.ratio.toFixed(2)}: ${contrast.text}`);
  void url;
}

/** At 375 px: the body panel fits, and is pictured. */
export async function narrowBodyChecks({ page, check, OUT }) {
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const fits = await page.evaluate(() => {
    const out = [];
    for (const e of document.querySelectorAll('.body-column *')) {
      const r = e.getBoundingClientRect();
      if (r.width > 0 && r.right > document.documentElement.clientWidth + 0.5) out.push(e.id || e.className || e.tagName);
    }
    return out;
  });
  check('the body panel fits 375 px', fits.length === 0, fits.slice(0, 5).join(', '));
  const p = await previewDrawn(page);
  check('body preview is drawn at 375 px', !!p && p.body > 0.03, p ? `body ${(p.body * 100).toFixed(1)}%` : 'no canvas');
  await page.screenshot({ path: join(OUT, 'mobile-375-body.png') });
}
