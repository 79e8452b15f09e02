// The "Try it" checks of the e2e run (tests/e2e/run.mjs calls them with its page and check()): make a
// body (the mean man), pick a chair, Try it, wait for the result, the seated body drawn (skin-coloured
// pixels the chair alone does not have), the result read on the page; the result marked stale when the
// body changes, and fresh again when it changes back; a second chair and the ranked comparison;
// a fit cancelled mid-way (the UI recovers); a fit the core refuses (a broken chair file put into the
// request) says why and keeps the previous result; scores and a pressure summary put into the worker's
// answer by the test (the core has none yet) are shown on the score card and rank the comparison. corpusFits: a fit on every chair of
// ../shared/corpus/chairs with the mean man, a screenshot each, and the sitting rules checked on each pose. Times from Try it to the result drawn go to `timings` (reported, not asserted).
//   Alone, against a running server:  E2E_URL=http://127.0.0.1:5181/ node tests/e2e/fit.mjs [--corpus]
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { basename, dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { canvasPixels } from './support/page.mjs';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
export const CORPUS_CHAIRS = join(ROOT, '..', 'shared', 'corpus', 'chairs');
/** The mean man of ANSUR II: the default body of the corpus fits. */
export const MEAN_MAN = { sex: 'male', stature_cm: '175.6', mass_kg: '85.5' };

const fitState = (page) => page.evaluate(() => ({ ...window.__app.fit, report: undefined }));

/** Shares of the main viewer's pixels (support/page.mjs canvasPixels: drawn, skin, hash). */
export const viewerPixels = (page) => canvasPixels(page, 'canvas.viewer-canvas');

/** Sets the body's numbers (metric) and waits for the preview to show it. */
async function setBody(page, { sex, stature_cm, mass_kg }) {
  await page.locator('label[for="body-units-metric"]').click();
  await page.locator(`label[for="body-sex-${sex}"]`).click();
  await page.locator('details.measurements').evaluate((d) => { d.open = true; });
  for (const input of await page.locator('details.measurements input').all()) if ((await input.inputValue()) !== '') await input.fill('');
  await page.locator('#body-height-cm').fill(stature_cm);
  await page.locator('#body-weight').fill(mass_kg);
  await page.waitForTimeout(250);  // the debounce
  await page.waitForFunction(([s, m]) => window.__app.body && Math.abs(window.__app.body.stature_m - s) < 0.002 &&
    Math.abs(window.__app.body.mass_kg - m) < 0.3 && !window.__app.bodyBusy, [Number(stature_cm) / 100, Number(mass_kg)], { timeout: 30_000 }).catch(() => {});
  return page.evaluate(() => window.__app.body);
}

/** Clicks a catalogue chair by its index and waits until it is shown. */
async function pickCatalogue(page, index) {
  const b = page.locator('.catalogue-button').nth(index);
  const name = (await b.innerText()).trim();
  await b.click();
  await page.waitForFunction((n) => window.__app.chair === n && !window.__app.busy, name, { timeout: 30_000 }).catch(() => {});
  return name;
}

/**
 * Clicks Try it and waits for the fit to end (done, failed or cancelled). Returns the state and the
 * seconds from the click to the result drawn.
 */
async function tryIt(page, timeout = 90_000) {
  const before = (await fitState(page)).results;
  const t = Date.now();
  await page.locator('#try-it').click();
  await page.waitForFunction((n) => (window.__app.fit.state === 'done' && window.__app.fit.results > n) ||
    window.__app.fit.state === 'failed' || window.__app.fit.state === 'cancelled', before, { timeout, polling: 20 }).catch(() => {});
  const s = await fitState(page);
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  return { ...s, seconds: (Date.now() - t) / 1000 };
}

const clean = (t) => (t ?? '').replace(/\s+/g, ' ').trim();

export async function fitChecks({ page, check, OUT, timings }) {
  // --- make a body, pick a chair --------------------------------------------------------------------
  const body = await setBody(page, MEAN_MAN);
  check('the body for the fit is made: the mean man, 175.6 cm, 85.5 kg', !!body && Math.abs(body.stature_m - 1.756) < 0.002 && Math.abs(body.mass_kg - 85.5) < 0.3,
    body ? `${body.name}, ${body.stature_m} m, ${body.mass_kg} kg` : 'no body');
  const dining = await pickCatalogue(page, 1);
  const alone = await viewerPixels(page);
  const tryLabel = clean(await page.locator('#try-it').innerText());
  const target = clean(await page.locator('#try-it-target').innerText());
  check('"Try it" is a labelled, enabled button that says what it will fit', tryLabel === 'Try it' && (await page.locator('#try-it').isEnabled()) &&
    target.includes(dining) && target.includes(body?.name ?? '?'), `"${tryLabel}": "${target}"`);
  check('no result card before the first fit', await page.locator('#fit').isHidden());

  // --- Try it -----------------------------------------------------------------------------------------
  const first = await tryIt(page);
  timings.tryIt_s = first.seconds;
  timings.tryItPage_ms = first.roundTrip_ms !== null ? Math.round(first.roundTrip_ms) : null;
  check('Try it runs the fit and shows the result', first.state === 'done' && first.shown?.chair === dining && !first.stale && first.error === null,
    `${first.state} in ${first.seconds.toFixed(1)} s (page: ${timings.tryItPage_ms} ms), ${first.shown?.body} on ${first.shown?.chair}${first.error ? `, ${first.error}` : ''}`);
  const seated = await viewerPixels(page);
  check('the seated body is drawn (skin pixels the chair alone does not have)', !!alone && !!seated && seated.skin > 0.02 && alone.skin < 0.002 && seated.hash !== alone.hash,
    alone && seated ? `skin ${(alone.skin * 100).toFixed(2)}% -> ${(seated.skin * 100).toFixed(2)}%` : 'no canvas');
  const report = await page.evaluate(() => window.__app.fit.report?.pose);
  const card = clean(await page.locator('[data-testid="fit-result"]').innerText());
  const feetText = clean(await page.locator('[data-support="feet"]').innerText());
  const feetOk = report ? (report.support.feetOnFloor ? /Your feet rest on the (floor|footrest)\./.test(feetText) : feetText === '✗ Your feet do not reach the floor.') : false;
  check('the result card says where the body rests, as the fit found', feetOk && /back/i.test(card) && /forearms|armrests/i.test(card), `"${feetText}"; converged ${report?.converged}`);
  const knees = clean(await page.locator('[data-angle="knees"] td').innerText());
  const kneeWant = report ? Math.round((report.angles_deg.l_knee + report.angles_deg.r_knee) / 2) : NaN;
  check('the card lists the knee, hip, elbow and trunk angles', (await page.locator('[data-testid="fit-angles"] tr').count()) === 4 &&
    !!report && (knees.includes(`${kneeWant}°`) || knees.includes(`${Math.round(report.angles_deg.l_knee)}°`)), `knees "${knees}" (report ${kneeWant}°)`);
  const buttocks = clean(await page.locator('[data-contact="buttocks-seat"] td').innerText());
  const buttocksWant = report ? Math.round(report.contacts_m2['buttocks-seat'] * 1e4) : NaN;
  check('the card gives the contact areas in cm²', buttocks === (buttocksWant > 0 ? `${buttocksWant} cm²` : 'none'), `buttocks on the seat: "${buttocks}"`);
  const time = clean(await page.locator('[data-testid="fit-time"]').innerText().catch(() => ''));
  check('the card says how long the fit took', /Fitted on this device in [\d.]+ (ms|s); [\d.]+ (ms|s) from Try it to the picture\./.test(time), `"${time}"`);
  const hasScores = await page.evaluate(() => !!window.__app.fit.report?.scores);
  const scoreShown = await page.locator('[data-testid="score-card"]').count();
  check(hasScores ? 'the score card is shown (the report has scores)' : 'no score card without scores in the report (nothing made up)',
    hasScores ? scoreShown === 1 : scoreShown === 0 && !/score/i.test(card), hasScores ? clean(await page.locator('[data-testid="score-card"]').innerText()).slice(0, 120) : 'report has no scores');
  const hasPressure = await page.evaluate(() => !!window.__app.fit.report?.pressure);
  check(hasPressure ? 'the pressure legend is shown' : 'no pressure legend without pressure in the report', (await page.locator('[data-testid="pressure-legend"]').count()) === (hasPressure ? 1 : 0));
  await page.screenshot({ path: join(OUT, 'desktop-fit.png') });
  if (hasPressure) {
    // The pressure overlay: the toggle shows the deformed seat and the body in the legend's colours.
    // Pixels in the ramp's blue range (its navy low end, seen through the see-through body) that were not
    // blue before the toggle: the part colours' blue backrest turns grey, the loaded seat turns navy.
    const bluish = () => page.evaluate(() => {
      const c = document.querySelector('#viewer canvas');
      const copy = document.createElement('canvas');
      copy.width = c.width; copy.height = c.height;
      const ctx = copy.getContext('2d');
      ctx.drawImage(c, 0, 0);
      const d = ctx.getImageData(0, 0, c.width, c.height).data;
      const mask = new Uint8Array(c.width * c.height);
      for (let i = 0; i < d.length; i += 4) {
        const r = d[i], g = d[i + 1], b = d[i + 2];
        if (b > r + 15 && b >= g && r < 130) mask[i >> 2] = 1;
      }
      return Array.from(mask);
    });
    const before = await bluish();
    await page.locator('#pressure-toggle').click();
    await page.waitForTimeout(400);
    const afterMask = await bluish();
    let fresh = 0;
    for (let i = 0; i < afterMask.length; i++) if (afterMask[i] && !before[i]) fresh++;
    const after = fresh / afterMask.length;
    const shown = await page.evaluate(() => window.__app.fit.pressureShown === true);
    check('the pressure overlay is drawn on the seat and the body (the colour map appears)', shown && after > 0.003,
      `pixels newly in the map's colours: ${(after * 100).toFixed(2)}% of the view`);
    await page.screenshot({ path: join(OUT, 'desktop-pressure.png') });
    await page.locator('#pressure-toggle').click();
    await page.waitForFunction(() => window.__app.fit.pressureShown === false, null, { timeout: 5_000 }).catch(() => {});
    await page.waitForTimeout(400);  // the next frame, with the body in its own colour again
  }

  // --- the body changes: the result is stale; back to the same numbers: shown again from memory ---------
  const shownBefore = first.results;
  await page.locator('#body-weight').fill('95');
  await page.waitForFunction(() => window.__app.fit.stale, null, { timeout: 5_000 }).catch(() => {});
  const staleText = clean(await page.locator('[data-testid="fit-stale"]').innerText().catch(() => ''));
  const faded = await viewerPixels(page);
  check('changing the body marks the result stale and offers Try it again', (await fitState(page)).stale && /changed the body/.test(staleText) &&
    (await page.locator('#fit-again').isVisible()) && !!faded && faded.skin < (seated?.skin ?? 0) * 0.5, `"${staleText}"; skin ${(faded?.skin * 100).toFixed(2)}%`);
  await page.locator('#body-weight').fill(MEAN_MAN.mass_kg);
  await page.waitForFunction(() => !window.__app.fit.stale, null, { timeout: 5_000 }).catch(() => {});
  const back = await fitState(page);
  const solid = await viewerPixels(page);
  check('back to the same body: its fit counts again, drawn solid, without running it', !back.stale && back.results === shownBefore && back.state === 'done' &&
    (await page.locator('[data-testid="fit-stale"]').isHidden()) && !!solid && Math.abs(solid.skin - (seated?.skin ?? 0)) < 0.002,
    `skin ${(solid?.skin * 100).toFixed(2)}%`);

  // --- a second chair: the first result goes stale; Try it; the comparison list ------------------------
  const stool = await pickCatalogue(page, 4);
  const afterPick = await fitState(page);
  const pickStale = clean(await page.locator('[data-testid="fit-stale"]').innerText().catch(() => ''));
  check('another chair marks the result stale', afterPick.stale && pickStale.includes(dining) && pickStale.includes(stool), `"${pickStale}"`);
  // The longest gap between two animation frames while the worker fits (the page must stay responsive).
  await page.evaluate(() => {
    const w = window;
    w.__frames = { maxGap: 0, frames: 0, last: 0, first: 0, end: 0, on: true };
    const tick = (t) => {
      const f = w.__frames;
      if (!f.on) return;
      if (w.__app.fit.state === 'running' && /^Seating/.test(w.__app.fit.stage)) {
        if (f.last) f.maxGap = Math.max(f.maxGap, t - f.last);
        else if (!f.first) f.first = t;
        f.frames++;
        f.last = t;
        f.end = t;
      } else f.last = 0;
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
  const second = await tryIt(page);
  timings.tryItSecond_s = second.seconds;
  const frames = await page.evaluate(() => { window.__frames.on = false; return window.__frames; });
  timings.longestFrameWhileFitting_ms = Math.round(frames.maxGap);
  const phase = frames.end - frames.first;
  check('Try it on the second chair', second.state === 'done' && second.shown?.chair === stool && !second.stale, `${second.state} in ${second.seconds.toFixed(1)} s`);
  // A fit on the main thread would leave one gap as long as the fit; on this shared 2-core machine the
  // software renderer and the worker compete for the cores, so gaps of a few hundred ms still happen.
  check('the page stays responsive while the worker fits (frames keep coming)', frames.frames >= 3 && frames.maxGap < 0.8 * phase,
    `${frames.frames} frames over ${Math.round(phase)} ms of fitting, longest gap ${Math.round(frames.maxGap)} ms`);
  const rows = await page.locator('.compare-row').allInnerTexts();
  const hasRowScores = await page.locator('.compare-score').count();
  // With the core's scores the comparison ranks by E (best first); without, newest first and no score shown.
  const order = hasScores ? rows.length === 2 && rows.some((r) => r.includes(stool)) && rows.some((r) => r.includes(dining)) &&
    hasRowScores === 2 && Number((rows[0].match(/(\d+) ·/) ?? [])[1]) >= Number((rows[1].match(/(\d+) ·/) ?? [])[1])
    : rows.length === 2 && rows[0].includes(stool) && rows[1].includes(dining) && hasRowScores === 0;
  check(hasScores ? 'the chairs tried are compared, ranked by their score E' : 'the chairs tried are compared (newest first without scores, no score made up)',
    order && rows.every((r) => /knees \d+°/.test(r)), rows.map(clean).join(' | '));
  await page.locator(`.compare-row:has-text("${dining}")`).click();
  await page.waitForFunction((n) => window.__app.chair === n && !window.__app.busy && window.__app.fit.shown?.chair === n && !window.__app.fit.stale, dining, { timeout: 30_000 }).catch(() => {});
  const again = await fitState(page);
  const againPixels = await viewerPixels(page);
  check('a row of the comparison shows that chair with its fit again', again.shown?.chair === dining && !again.stale && !!againPixels && againPixels.skin > 0.02,
    `${again.shown?.chair}, skin ${(againPixels?.skin * 100).toFixed(2)}%`);

  // The next worker (started by the cancel below) gets its answers through this wrapper, which can put
  // scores and a pressure summary into fit results, shaped as ergonomic_rating.h writes them: the core
  // does not make them yet, and the card must show them once it does.
  await page.evaluate(() => {
    const desc = Object.getOwnPropertyDescriptor(Worker.prototype, 'onmessage');
    Object.defineProperty(Worker.prototype, 'onmessage', {
      configurable: true,
      get() { return desc.get.call(this); },
      set(fn) {
        desc.set.call(this, fn && ((event) => {
          const d = event.data;
          const inject = window.__injectScores;
          if (inject && d && d.type === 'result' && d.request === 'fitChair') Object.assign(d.report, inject(d.report));
          fn.call(this, event);
        }));
      },
    });
  });

  // --- cancel a fit mid-way ---------------------------------------------------------------------------
  const beforeCancel = await fitState(page);
  // In the page, so that Cancel is clicked while the worker fits: when the stage line shows the worker's
  // "fitting" progress (the second "Seating…" after the page's own), the wasm fit is running.
  const running = await page.evaluate(() => new Promise((resolve) => {
    const stageEl = document.getElementById('fit-stage');
    const cancel = document.getElementById('fit-cancel');
    const t0 = performance.now();
    let seating = 0;
    let settled = false;
    const finish = (why) => {
      if (settled) return;
      settled = true;
      observer.disconnect();
      const seen = {
        why, state: window.__app.fit.state, stage: stageEl.textContent ?? '', tryDisabled: document.getElementById('try-it').disabled,
        cancelShown: cancel.offsetParent !== null, progressbar: document.querySelectorAll('.fit-progress:not([hidden]) [role="progressbar"]').length,
        after_ms: Math.round(performance.now() - t0),
      };
      cancel.click();
      resolve(seen);
    };
    const observer = new MutationObserver(() => {
      if (/^Seating/.test(stageEl.textContent ?? '') && ++seating >= 2) finish('worker fitting');
    });
    observer.observe(stageEl, { childList: true, characterData: true, subtree: true });
    document.getElementById('try-it').click();
    setTimeout(() => finish('timeout'), 15_000);
  }));
  const stageText = clean(running.stage);
  const tryDisabled = running.tryDisabled;
  timings.cancelClickedAfter_ms = running.after_ms;
  await page.waitForFunction(() => window.__app.fit.state === 'cancelled', null, { timeout: 10_000 }).catch(() => {});
  const cancelled = await fitState(page);
  const note = clean(await page.locator('[data-testid="fit-note"]').innerText().catch(() => ''));
  check('while fitting: a progress bar with the stage, Try it disabled, a Cancel button', running.state === 'running' && tryDisabled && stageText.length > 5 &&
    running.cancelShown && running.progressbar === 1 && running.why === 'worker fitting',
    `"${stageText}", Cancel clicked ${running.after_ms} ms after Try it${running.state !== 'running' ? `, ${JSON.stringify(running)}` : ''}`);
  check('Cancel stops the fit; the previous result stays', cancelled.state === 'cancelled' && cancelled.results === beforeCancel.results &&
    cancelled.shown?.chair === beforeCancel.shown?.chair && (await page.locator('.fit-progress').isHidden()) && /cancelled/i.test(note), `"${note}"`);
  await page.waitForFunction(() => !window.__app.bodyBusy && !window.__app.busy, null, { timeout: 30_000 }).catch(() => {});
  const recovered = await tryIt(page);
  check('after a cancel the UI recovers: Try it works again', recovered.state === 'done' && recovered.results > cancelled.results, `${recovered.state} in ${recovered.seconds.toFixed(1)} s`);

  // --- a fit the core refuses: a broken chair file put into the request by the test ----------------------
  const beforeError = await fitState(page);
  const skinBefore = (await viewerPixels(page))?.skin ?? 0;
  await page.evaluate(() => {
    const post = Worker.prototype.postMessage;
    Worker.prototype.postMessage = function (message, transfer) {
      if (message && message.type === 'fitChair') {
        Worker.prototype.postMessage = post;
        const junk = new Uint8Array(200);
        for (let i = 0; i < junk.length; i++) junk[i] = (i * 73 + 11) & 255;
        return post.call(this, { ...message, bytes: junk }, [junk.buffer]);
      }
      return post.call(this, message, transfer);
    };
  });
  const failed = await tryIt(page);
  const errBox = page.locator('[data-testid="fit-error"]');
  const errText = clean(await errBox.innerText().catch(() => ''));
  check('a fit that fails says why in plain words and what to do', failed.state === 'failed' && (await errBox.isVisible()) && errText.includes(dining) &&
    /not a glTF file/i.test(errText) && /Pick another chair/.test(errText) && !/undefined|\[object|chairfit fit:/.test(errText), `"${errText}"`);
  const kept = await fitState(page);
  const skinKept = (await viewerPixels(page))?.skin ?? 0;
  check('...and the previous result stays', kept.shown?.chair === beforeError.shown?.chair && kept.results === beforeError.results &&
    (await page.locator('[data-testid="fit-result"]').isVisible()) && Math.abs(skinKept - skinBefore) < 0.002, `still ${kept.shown?.body} on ${kept.shown?.chair}`);
  await page.screenshot({ path: join(OUT, 'desktop-fit-error.png') });
  await errBox.locator('.error-close').click();

  // --- scores and pressure, when the report has them (put in by the test: the core has none yet) ----------
  await page.evaluate(() => {
    window.__injectScores = (report) => {
      const stool = /stool/i.test(report.chair.file);
      const total = stool ? 41.2 : 72.4;
      return {
        scores: {
          position: stool ? 30 : 80, pressure: stool ? 55 : 60, support: stool ? 50 : 69.6, total, verdict: stool ? 'fair' : 'good', paper: {},
          checklist: [
            { id: 'seatHeight', score: 20, body: 0.44, chair: 0.46, unit: 'm', target: '0.38-0.48 m (test)', message: 'The seat height suits your legs: feet flat, thighs level.' },
            { id: 'backSupport', score: stool ? -10 : 20, body: null, chair: null, unit: '', target: 'back on the backrest', message: stool ? 'There is no backrest to lean on.' : 'Your back rests on the backrest.' },
          ],
        },
        pressure: { seatPeak_kPa: stool ? 9.4 : 6.2, seatMean_kPa: stool ? 3.1 : 2.4, seatContact_m2: 0.061 },
      };
    };
  });
  const scored = await tryIt(page);
  const scoreCard = clean(await page.locator('[data-testid="score-card"]').innerText().catch(() => ''));
  const legend = clean(await page.locator('[data-testid="pressure-legend"]').innerText().catch(() => ''));
  check('with scores in the report (put in by the test), the score card shows E, the three terms, the verdict and the checklist',
    scored.state === 'done' && /Overall score E 72 \/ 100 Good/i.test(scoreCard) && /Position.*80/.test(scoreCard) && /Pressure.*60/.test(scoreCard) &&
    /Support.*70/.test(scoreCard) && scoreCard.includes('The seat height suits your legs: feet flat, thighs level.') && /Good.*Target: 0\.38-0\.48 m/.test(scoreCard), `"${scoreCard.slice(0, 200)}…"`);
  check('...and the pressure legend in kPa', /Pressure on the seat/i.test(legend) && /6\.2 kPa/.test(legend) && /peak 6\.2 kPa, mean 2\.4 kPa, over 610 cm²/.test(legend), `"${legend}"`);
  await page.screenshot({ path: join(OUT, 'desktop-fit-scores.png') });
  const size = page.viewportSize();
  await page.setViewportSize({ width: size.width, height: 1500 });
  await page.locator('#fit').screenshot({ path: join(OUT, 'fit-card-scores.png') }).catch(() => {});
  await page.setViewportSize(size);
  await pickCatalogue(page, 4);
  await tryIt(page);
  const ranked = (await page.locator('.compare-row').allInnerTexts()).map(clean);
  check('with scores, the comparison ranks the chairs by E', ranked.length === 2 && ranked[0].startsWith(dining) && /72 · Good/.test(ranked[0]) && /41 · Fair/.test(ranked[1]),
    ranked.join(' | '));
  await page.evaluate(() => { window.__injectScores = null; });

  // --- keyboard: Try it is reached with Tab and runs with Enter ----------------------------------------
  await page.locator('.catalogue-button').nth(4).focus();
  let reached = false;
  for (let i = 0; i < 40 && !reached; i++) {
    await page.keyboard.press('Shift+Tab');
    reached = await page.evaluate(() => document.activeElement?.id === 'try-it');
  }
  const viaKey = await fitState(page);
  if (reached) await page.keyboard.press('Enter');
  await page.waitForFunction((n) => window.__app.fit.results > n && window.__app.fit.state === 'done', viaKey.results, { timeout: 60_000 }).catch(() => {});
  check('Try it is reachable with the keyboard and runs with Enter', reached && (await fitState(page)).results > viaKey.results);

  // Leave the page as run.mjs expects it: the first demo chair, no fit for it with this body.
  await pickCatalogue(page, 0);
}

/** The corpus chairs: .glb files, and .gltf files with the files they name (the .bin). */
export function corpusChairs(dir = CORPUS_CHAIRS) {
  const out = [];
  const walk = (d) => {
    for (const f of readdirSync(d, { withFileTypes: true }).sort((a, b) => a.name.localeCompare(b.name))) {
      const p = join(d, f.name);
      if (f.isDirectory()) walk(p);
      else if (/\.glb$/i.test(f.name)) out.push({ name: f.name.replace(/\.glb$/i, ''), files: [{ name: f.name, buffer: readFileSync(p) }] });
      else if (/\.gltf$/i.test(f.name)) {
        const json = JSON.parse(readFileSync(p, 'utf8'));
        const files = [{ name: f.name, buffer: readFileSync(p) }];
        for (const b of json.buffers ?? []) if (b.uri && !b.uri.startsWith('data:')) files.push({ name: basename(b.uri), buffer: readFileSync(join(d, decodeURIComponent(b.uri))) });
        out.push({ name: `${basename(d)}_${f.name.replace(/\.gltf$/i, '')}`, files });
      }
    }
  };
  walk(dir);
  return out;
}

/**
 * A fit on each corpus chair with the mean man, as the app fits it (the file as it is): a screenshot of
 * the 3D view each (fit-<name>.png), and per chair the sitting rules checked on the pose the worker
 * returned (the bounds are the native acceptance's, tests/native/fit/sitting_rules.h, from the
 * literature): the buttocks on the seat (100 cm2 or more, a fifth of the measured rear seat contact), the
 * deepest penetration under 2 cm, the feet on the floor when the popliteal height plus 2.5 cm of thigh
 * compression and a 2.5 cm shoe heel reaches the seat's front height by 2 cm or more and off it (or on a rung) when it falls 2 cm
 * or more short, the legs not lying along a seat that is not a chaise (no corpus chair is one), the fit
 * saying a chair is suspect-scale exactly when the analysis flags it.
 */
export async function corpusFits({ page, check, OUT, timings }) {
  if (!existsSync(CORPUS_CHAIRS)) {
    console.log(`SKIP corpus fits: ${CORPUS_CHAIRS} is absent (../shared/corpus)`);
    return [];
  }
  const body = await setBody(page, MEAN_MAN);
  if (!body || Math.abs(body.stature_m - 1.756) > 0.002) check('corpus fits: the mean man is made', false, JSON.stringify(body));
  const rows = [];
  const seconds = [];
  for (const chair of corpusChairs()) {
    const main = chair.files[0].name;
    await page.setInputFiles('#chair-file', chair.files.map((f) => ({ name: f.name, mimeType: 'application/octet-stream', buffer: f.buffer })));
    await page.waitForFunction((n) => (window.__app.chair === n && !window.__app.busy) || (window.__app.error && window.__app.error.includes(n)), main, { timeout: 60_000 }).catch(() => {});
    const opened = await page.evaluate(() => ({ chair: window.__app.chair, error: window.__app.error, busy: window.__app.busy }));
    if (opened.chair !== main) {
      check(`corpus ${chair.name}: the chair opens or says why`, !!opened.error, `not opened: ${opened.error ?? 'no message'}`);
      rows.push({ name: chair.name, opened: false, error: opened.error });
      continue;
    }
    // A model that does not look drawn in metres is asked about first: the suggested scale (issue: never
    // fitted as is without saying so).
    if (await page.locator('.scale:not([hidden]) .apply').count()) {
      await page.locator('.scale:not([hidden]) .apply').click();
      await page.waitForFunction(() => !window.__app.busy && !document.querySelector('.scale:not([hidden])'), null, { timeout: 60_000 }).catch(() => {});
    }
    const r = await tryIt(page, 120_000);
    const report = await page.evaluate(() => window.__app.fit.report ?? null);
    const pose = report?.pose ?? null;
    const chairReport = await page.evaluate(() => window.__app.report);
    if (r.state !== 'done' || !pose) {
      const msg = clean(await page.locator('[data-testid="fit-error"]').innerText().catch(() => ''));
      check(`corpus ${chair.name}: the fit shows a result or says why`, r.state === 'failed' && msg.length > 20, `${r.state}: "${msg}"`);
      rows.push({ name: chair.name, opened: true, state: r.state, error: msg });
      await page.locator('[data-testid="fit-error"] .error-close').click().catch(() => {});
      continue;
    }
    seconds.push(r.seconds);
    await page.waitForTimeout(100);
    await page.locator('#viewer').screenshot({ path: join(OUT, `fit-${chair.name}.png`) });
    const buttocks = pose.contacts_m2['buttocks-seat'];
    const seat = chairReport?.seats?.[pose.seat];
    const row = {
      name: chair.name, opened: true, state: r.state, seconds: r.seconds, seat: pose.seat, seats: chairReport?.seats?.length ?? 0,
      seatHeight_m: seat?.designParameters?.seatHeight_m ?? null, forward: chairReport?.forward,
      buttocksSeat_cm2: Math.round(buttocks * 1e4), buttocksTouch: buttocks > 0, maxPenetration_m: pose.maxPenetration_m, penetrationOk: pose.maxPenetration_m < 0.02,
      converged: pose.converged, support: pose.support, knees: Math.round((pose.angles_deg.l_knee + pose.angles_deg.r_knee) / 2),
      pelvis: pose.joints.pelvis, warnings: (chairReport?.warnings ?? []).map((w) => w.code), scale: chairReport?.scale?.factor ?? 1,
    };
    rows.push(row);
    const ph = report?.avatar?.anthropometry?.poplitealHeight_m;
    const hs = row.seatHeight_m;
    const reach = typeof ph === 'number' && typeof hs === 'number' ? ph + 0.025 + 0.025 : null;
    const feetRule = reach === null ? false : reach >= hs + 0.02 ? row.support.feetOnFloor
      : reach < hs - 0.02 ? (!row.support.feetOnFloor || row.support.feetOnFootrest) : true;
    const ankles = ['l_ankle', 'r_ankle'].map((j) => pose.joints[j]?.[1] ?? 0);
    const legsOk = !pose.rules?.legsOnSeat && ankles.every((y) => typeof hs === 'number' && y < hs - 0.10);
    const scaleOk = !!pose.scale?.suspect === row.warnings.includes('suspectScale');
    const detail = `seat ${row.seat + 1}/${row.seats} (height ${hs?.toFixed(3)} m), buttocks ${row.buttocksSeat_cm2} cm², ` +
      `max penetration ${(row.maxPenetration_m * 100).toFixed(1)} cm, converged ${row.converged}, ` +
      `feet ${row.support.feetOnFootrest ? 'on a rest' : row.support.feetOnFloor ? 'on the floor' : 'off the floor'} (popliteal ${ph?.toFixed?.(3)} m), ` +
      `back ${row.support.backOnBackrest ? 'on the backrest' : 'free'}, knees ${row.knees}°, legs along the seat ${!!pose.rules?.legsOnSeat}, ${r.seconds.toFixed(1)} s` +
      `${row.warnings.length ? `, warnings: ${row.warnings.join(' ')}` : ''}${row.scale !== 1 ? `, scaled x ${row.scale.toFixed(3)}` : ''}`;
    check(`corpus ${chair.name}: buttocks on the seat`, buttocks >= 0.01, detail);
    check(`corpus ${chair.name}: penetration under 2 cm`, row.penetrationOk, detail);
    check(`corpus ${chair.name}: feet on the floor exactly when they reach it`, feetRule, detail);
    check(`corpus ${chair.name}: legs not along a seat that is not a chaise`, legsOk, detail);
    check(`corpus ${chair.name}: the fit says whether the chair is suspect-scale`, scaleOk, detail);
  }
  if (seconds.length) {
    const sorted = [...seconds].sort((a, b) => a - b);
    timings.corpusTryIt_s = { n: seconds.length, median: Number(sorted[Math.floor(sorted.length / 2)].toFixed(2)), max: Number(sorted[sorted.length - 1].toFixed(2)) };
  }
  return rows;
}

// Alone: E2E_URL=http://127.0.0.1:5181/ node tests/e2e/fit.mjs [--corpus]
if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  const { runAlone } = await import('./support/alone.mjs');
  const { writeFileSync } = await import('node:fs');
  await runAlone('fit', process.env.E2E_URL ?? 'http://127.0.0.1:5181/', async (ctx) => {
    if (!process.argv.includes('--corpus')) return fitChecks(ctx);
    const rows = await corpusFits(ctx);
    writeFileSync(join(ctx.OUT, 'corpus-fits.json'), JSON.stringify(rows, null, 2));
  });
}
