// The "Family, catalogue, designer" checks of the e2e run (tests/e2e/run.mjs calls them with its page and
// check()): every saved body fitted on the chair shown (a table with one row per saved body, no score made
// up, a name shows that body's fit, Cancel mid-way); the catalogue ranked for the body (k rows, all on
// request, a row shows that chair with its fit); designer mode (the tab by keyboard, labelled sliders,
// moving the seat height slider with the arrow keys changes the measured seat height after the refit, the
// latest of quick moves wins, an impossible design says why and keeps the chair, Suggest gives a change
// list that Apply puts on the sliders, Suggest cancelled); labels, contrast and 375 px. Screenshots:
// family.png, catalogue-rank.png, designer.png, designer-375.png. Times go to `timings` (reported).
//   Alone, against a running server:  E2E_URL=http://127.0.0.1:5182/ node tests/e2e/designer.mjs
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { lowestContrast } from './support/page.mjs';

const clean = (t) => (t ?? '').replace(/\s+/g, ' ').trim();
const state = (page, key) => page.evaluate((k) => JSON.parse(JSON.stringify(window.__app[k])), key);
const frames = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

/** A picture of one section, with the viewport made tall enough for all of it. */
async function sectionShot(page, selector, path) {
  const size = page.viewportSize();
  await page.setViewportSize({ width: size.width, height: 1600 });
  await frames(page);
  await page.locator(selector).screenshot({ path }).catch(() => {});
  await page.setViewportSize(size);
  await frames(page);
}

/** Controls inside `root` without an accessible name. */
function unlabelled(page, root) {
  return page.evaluate((sel) => {
    const bad = [];
    for (const e of document.querySelectorAll(`${sel} :is(input, select, button, textarea)`)) {
      if (e.closest('[hidden]') || getComputedStyle(e).display === 'none') continue;
      const labels = e.labels ? [...e.labels].map((l) => l.textContent).join(' ') : '';
      const name = (e.getAttribute('aria-label') || labels || e.textContent || '').trim();
      if (!name) bad.push(e.id || e.className || e.tagName);
    }
    return bad;
  }, root);
}

/** Elements inside `root` reaching past the right edge of the page. */
function overflowing(page, root) {
  return page.evaluate((sel) => {
    const out = [];
    const w = document.documentElement.clientWidth;
    for (const e of document.querySelectorAll(`${sel} *`)) {
      if (e.closest('.table-scroll') && !e.classList.contains('table-scroll')) continue;  // scrolls on its own
      const r = e.getBoundingClientRect();
      if (r.width > 0 && r.right > w + 0.5) out.push(e.id || e.className || e.tagName);
    }
    return out;
  }, root);
}

/** Waits for the designer's refit after `after` refits, or a failure. */
async function waitRefit(page, after, timeout = 60_000) {
  await page.waitForFunction((n) => (window.__app.designer.state === 'done' && window.__app.designer.refits > n) || window.__app.designer.state === 'failed',
    after, { timeout, polling: 20 }).catch(() => {});
  return state(page, 'designer');
}

const seatHeightText = (page) => page.locator('[data-param="seatHeight_m"] td[data-seat="0"]').innerText().catch(() => '');

export async function designerChecks({ page, check, OUT, timings }) {
  await page.setViewportSize({ width: 1280, height: 800 });
  // At least two saved bodies for the family table.
  if ((await page.locator('#body-select option').count()) < 2) {
    await page.locator('#body-add').click();
    await page.waitForFunction(() => !window.__app.bodyBusy, null, { timeout: 30_000 }).catch(() => {});
  }
  await page.waitForFunction(() => !window.__app.busy && !window.__app.bodyBusy && window.__app.fit.state !== 'running', null, { timeout: 30_000 }).catch(() => {});
  const saved = (await page.locator('#body-select option').allTextContents()).map(clean);
  const chair = await page.evaluate(() => window.__app.chair);

  // --- family: every saved body on the chair shown -----------------------------------------------------
  const compare = page.locator('#family-compare');
  check('"Compare my saved bodies" is an enabled button that says what it will do', clean(await compare.innerText()) === 'Compare my saved bodies' &&
    (await compare.isEnabled()) && clean(await page.locator('#family-intro').innerText()).includes(chair), clean(await page.locator('#family-intro').innerText()));
  const tFamily = Date.now();
  await compare.click();
  const during = await page.evaluate(() => {
    const bar = document.querySelector('#family [role="progressbar"]');
    return { shown: !!bar && bar.offsetParent !== null, now: bar?.getAttribute('aria-valuenow'), max: bar?.getAttribute('aria-valuemax'),
      stage: document.getElementById('family-stage')?.textContent ?? '', cancel: document.getElementById('family-cancel')?.offsetParent !== null };
  });
  await page.waitForFunction(() => !['running', 'idle'].includes(window.__app.family.state), null, { timeout: 120_000 }).catch(() => {});
  timings.family_s = (Date.now() - tFamily) / 1000;
  check('while comparing: a progress bar counting the bodies, the body in words, a Cancel button', during.shown && during.max === String(saved.length) &&
    /^Seating .+ \(\d+ of \d+\)…$/.test(during.stage) && during.cancel, JSON.stringify(during));
  const fam = await state(page, 'family');
  const rows = await page.locator('[data-testid="family-table"] tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.children].map((c) => c.textContent.replace(/\s+/g, ' ').trim())));
  const header = (await page.locator('[data-testid="family-table"] thead th').allTextContents()).map(clean);
  check('the family table has one row per saved body, in order', fam.state === 'done' && rows.length === saved.length && rows.every((r, i) => r[0].startsWith(saved[i])),
    `${rows.length} rows for ${saved.length} bodies (${saved.join(', ')}) in ${timings.family_s.toFixed(1)} s`);
  const rated = fam.rows.some((r) => r.score !== null);
  const factsOk = fam.rows.every((r, i) => r.error === null && rows[i][1].includes(r.feetOnFloor ? 'yes' : 'no') && rows[i][2].includes(r.backSupported ? 'yes' : 'no') && rows[i][3] === r.knees);
  check(rated ? 'with scores: each row gives the score, verdict and main issue' : 'without scores: each row says feet on the floor, back supported and the knee angle (no score made up)',
    rated ? header.join() === 'Body,Score,Main issue' && rows.every((r) => /^\d+ · \w+/.test(r[1]))
      : header.join() === 'Body,Feet on the floor,Back supported,Knees' && factsOk && !/score/i.test(rows.flat().join(' ')),
    rows.map((r) => r.join(' | ')).join(' ; '));
  check('the family table\'s names are labelled buttons', (await unlabelled(page, '#family')).length === 0 &&
    (await page.locator('[data-testid="family-table"] tbody th button').count()) === saved.length);
  await sectionShot(page, '#family', join(OUT, 'family.png'));
  // A name shows that body's fit (from memory: nothing runs).
  const selectedName = clean(await page.locator('#body-select option:checked').textContent());
  const other = saved.find((n) => n !== selectedName) ?? saved[0];
  const results = (await state(page, 'fit')).results;
  await page.locator(`[data-testid="family-table"] tbody th button:text-is("${other}")`).click();
  await page.waitForFunction((n) => window.__app.fit.shown?.body === n && !window.__app.fit.stale && !window.__app.bodyBusy, other, { timeout: 30_000 }).catch(() => {});
  const shownFit = await state(page, 'fit');
  check('a name in the table selects that body and shows its fit on the chair', shownFit.shown?.body === other && shownFit.shown?.chair === chair && !shownFit.stale &&
    shownFit.results > results && (await page.locator('#body-select option:checked').textContent()) === other,
    `${shownFit.shown?.body} on ${shownFit.shown?.chair}, stale ${shownFit.stale}, results ${results} -> ${shownFit.results}`);
  // Cancel part-way: the bodies seated before stay listed.
  await compare.click();
  await page.waitForFunction(() => /\(2 of/.test(document.getElementById('family-stage')?.textContent ?? '') || window.__app.family.state !== 'running', null, { timeout: 60_000, polling: 10 }).catch(() => {});
  await page.locator('#family-cancel').click().catch(() => {});
  await page.waitForFunction(() => window.__app.family.state !== 'running', null, { timeout: 30_000 }).catch(() => {});
  const cancelled = await state(page, 'family');
  const famNote = clean(await page.locator('[data-testid="family-note"]').innerText().catch(() => ''));
  check('Cancel stops the comparison; the bodies seated before it are listed', cancelled.state === 'cancelled' && cancelled.rows.length < saved.length &&
    /Cancelled/.test(famNote) && (await page.locator('#family .job-progress').isHidden()), `"${famNote}", ${cancelled.rows.length} rows`);

  // --- the catalogue ranked for the body ---------------------------------------------------------------
  await page.waitForFunction(() => !window.__app.busy && !window.__app.bodyBusy, null, { timeout: 30_000 }).catch(() => {});
  const body = await page.evaluate(() => window.__app.body?.name);
  const nChairs = await page.locator('.catalogue-button').count();
  const tRank = Date.now();
  await page.locator('#rank-catalogue').focus();
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => /\(2 of/.test(document.getElementById('rank-stage')?.textContent ?? '') || window.__app.ranking.state !== 'running', null, { timeout: 60_000, polling: 10 }).catch(() => {});
  const rankStage = clean(await page.locator('#rank-stage').innerText().catch(() => ''));
  await page.waitForFunction(() => !['running', 'idle'].includes(window.__app.ranking.state), null, { timeout: 240_000 }).catch(() => {});
  timings.catalogueRank_s = (Date.now() - tRank) / 1000;
  const rank = await state(page, 'ranking');
  const listed = (await page.locator('[data-testid="catalogue-rank"] .compare-row').allInnerTexts()).map(clean);
  check('the ranking runs from the keyboard, counting the chairs', /^Seating you on .+ \(\d+ of \d+\)…$/.test(rankStage) && rank.state === 'done' && rank.body === body,
    `"${rankStage}", ${rank.state} in ${timings.catalogueRank_s.toFixed(1)} s`);
  check('the ranking shows the top 3 of every catalogue chair, in the ranked order', rank.rows.length === nChairs && listed.length === 3 &&
    listed.every((t, i) => t.startsWith(rank.rows[i].name)), listed.map((t) => t.split(' feet')[0]).join(' > '));
  const rankNote = clean(await page.locator('[data-testid="rank-result"]').innerText());
  check(rank.by === 'score' ? 'ranked by the score' : 'without scores the page says how it ordered the chairs (no score made up)',
    rank.by === 'score' ? rank.rows.every((r) => r.score !== null) : /carry no scores yet/.test(rankNote) && (await page.locator('[data-testid="catalogue-rank"] .compare-score').count()) === 0,
    `by ${rank.by}`);
  await page.locator('#rank-more').click();
  const all = await page.locator('[data-testid="catalogue-rank"] .compare-row').count();
  check('"Show all" lists every chair', all === nChairs && (await page.locator('#rank-more').getAttribute('aria-expanded')) === 'true', `${all} rows`);
  await sectionShot(page, '#ranking', join(OUT, 'catalogue-rank.png'));
  await page.locator('#rank-more').click();
  const pick = rank.rows[1] ?? rank.rows[0];
  const before = (await state(page, 'fit')).results;
  await page.locator(`[data-testid="catalogue-rank"] .compare-row[data-chair="${pick.id}"]`).click();
  await page.waitForFunction((n) => window.__app.chair === n && !window.__app.busy && window.__app.fit.shown?.chair?.startsWith(n) && !window.__app.fit.stale, pick.name, { timeout: 30_000 }).catch(() => {});
  const picked = await state(page, 'fit');
  check('a row of the ranking shows that chair with the body\'s fit on it (without fitting again)', picked.shown?.chair?.startsWith(pick.name) && picked.shown?.body === body &&
    !picked.stale && picked.results === before + 1 && (await page.locator(`.catalogue-button[data-chair="${pick.id}"]`).getAttribute('aria-pressed')) === 'true',
    `${picked.shown?.body} on ${picked.shown?.chair}`);

  // --- designer mode -------------------------------------------------------------------------------------
  await page.locator('.catalogue-button[data-chair="office"]').click();
  await page.waitForFunction(() => window.__app.chair === 'Office chair' && !window.__app.busy, null, { timeout: 30_000 }).catch(() => {});
  await page.locator('#tab-catalogue').focus();
  await page.keyboard.press('ArrowRight');
  await page.waitForSelector('#design-seatHeight_m', { timeout: 10_000 }).catch(() => {});
  const tab = await page.evaluate(() => ({ selected: document.getElementById('tab-designer')?.getAttribute('aria-selected'), focus: document.activeElement?.id,
    shown: !document.getElementById('designer')?.hidden, catalogueHidden: document.getElementById('picker-catalogue')?.hidden }));
  check('"Design one" is a tab reached with the arrow keys; its panel replaces the catalogue', tab.selected === 'true' && tab.focus === 'tab-designer' && tab.shown && tab.catalogueHidden,
    JSON.stringify(tab));
  const sliders = await page.locator('#designer input[type="range"]').evaluateAll((xs) => xs.map((x) => ({ id: x.id, label: x.labels?.[0]?.textContent ?? '', text: x.getAttribute('aria-valuetext') })));
  const material = await page.locator('#design-material').isVisible();
  check('the office chair\'s eight parameters are labelled sliders with their value in cm or degrees, and the material a select',
    sliders.length === 8 && sliders.every((s) => s.label.length > 3 && /^-?\d+\.\d( cm|°)$/.test(s.text)) && material && (await unlabelled(page, '#designer')).length === 0,
    sliders.map((s) => `${s.label} ${s.text}`).join(', '));
  // The seat height slider moved with the keyboard: 8 steps of 0.5 cm down.
  const d0 = await state(page, 'designer');
  const wantHeight = 0.46 - 8 * 0.005;
  const tSlide = Date.now();
  await page.locator('#design-seatHeight_m').focus();
  for (let i = 0; i < 8; i++) await page.keyboard.press('ArrowLeft');
  const d1 = await waitRefit(page, d0.refits);
  timings.designerRefit_s = (Date.now() - tSlide) / 1000;
  timings.designerRefitAfterDebounce_ms = d1.lastRefit_ms !== null ? Math.round(d1.lastRefit_ms) : null;
  const h = parseFloat(await seatHeightText(page));
  const sliderText = await page.locator('#design-seatHeight_m').getAttribute('aria-valuetext');
  check('moving the seat height slider remakes the chair and refits: the measured seat height follows', d1.state === 'done' && d1.refits === d0.refits + 1 &&
    sliderText === `${(wantHeight * 100).toFixed(1)} cm` && Math.abs(h - wantHeight * 100) < 1 && Math.abs(d1.measuredSeatHeight_m - wantHeight) < 0.01 &&
    (await state(page, 'fit')).shown?.chair?.startsWith('Your design'),
    `slider ${sliderText}, panel "${h} cm", one refit, ${timings.designerRefit_s.toFixed(1)} s from the first key (${timings.designerRefitAfterDebounce_ms} ms after the debounce)`);
  await page.waitForTimeout(150);
  await page.screenshot({ path: join(OUT, 'designer.png') });
  // Quick moves: the latest wins, the older ones are dropped.
  const dq = await state(page, 'designer');
  for (const v of ['0.44', '0.47', '0.5']) { await page.locator('#design-seatHeight_m').fill(v); await page.waitForTimeout(60); }
  const dq1 = await waitRefit(page, dq.refits);
  await page.waitForTimeout(DEBOUNCE_SLACK_MS);
  const dq2 = await state(page, 'designer');
  check('quick moves: only the latest design is fitted and shown', dq2.state === 'done' && dq2.refits === dq.refits + 1 && Math.abs(dq1.measuredSeatHeight_m - 0.5) < 0.01 &&
    Math.abs(parseFloat(await seatHeightText(page)) - 50) < 1, `${dq2.refits - dq.refits} refit(s), measured ${dq1.measuredSeatHeight_m} m`);
  // A design the generator refuses: said in words, the chair stays.
  const keep = await seatHeightText(page);
  await page.locator('#design-seatHeight_m').fill('0.25');
  await page.waitForFunction(() => window.__app.designer.state === 'failed' || (window.__app.designer.state === 'done' && window.__app.designer.design?.seatHeight_m === 0.25), null, { timeout: 30_000 }).catch(() => {});
  const bad = clean(await page.locator('[data-testid="designer-error"]').innerText().catch(() => ''));
  check('a design that cannot be made says why in words; the last chair made stays', (await state(page, 'designer')).state === 'failed' && /cannot be made/.test(bad) &&
    /seat/i.test(bad) && !/undefined|chairfit generator/.test(bad) && (await seatHeightText(page)) === keep, `"${bad}"`);
  await page.locator('#design-seatHeight_m').fill('0.5');
  await waitRefit(page, (await state(page, 'designer')).refits);

  // Suggest: the change list, then Apply moves a slider.
  const tSuggest = Date.now();
  await page.locator('#design-suggest').click();
  await page.waitForTimeout(300);
  const sDuring = await page.evaluate(() => ({ bar: !!document.querySelector('.designer-suggest .job-progress:not([hidden]) [role="progressbar"]'),
    cancel: document.getElementById('suggest-cancel')?.offsetParent !== null, stage: document.getElementById('suggest-stage')?.textContent ?? '',
    tryDisabled: document.getElementById('try-it')?.disabled }));
  await page.waitForFunction(() => window.__app.designer.suggestion && window.__app.designer.suggestion.state !== 'running', null, { timeout: 120_000 }).catch(() => {});
  timings.suggest_s = (Date.now() - tSuggest) / 1000;
  const sug = (await state(page, 'designer')).suggestion;
  const changes = (await page.locator('[data-testid="suggestion-changes"] li').allInnerTexts()).map(clean);
  const scoreLine = clean(await page.locator('[data-testid="suggestion-score"]').innerText().catch(() => ''));
  check('while suggesting: a progress bar with a Cancel button, Try it waits', sDuring.bar && sDuring.cancel && /designs for/.test(sDuring.stage) && sDuring.tryDisabled === true,
    JSON.stringify(sDuring));
  check('Suggest gives the change list and the score before and after', sug?.state === 'done' && sug.changed.length >= 1 && changes.length === sug.changed.length &&
    changes.every((c) => /: -?[\d.]+( cm|°) → -?[\d.]+( cm|°) \(/.test(c)) && /score [\d.]+ → [\d.]+ out of 100/.test(scoreLine),
    `${timings.suggest_s.toFixed(1)} s (worker ${sug?.seconds?.toFixed(1)} s): ${scoreLine}; ${changes.join('; ')}`);
  await page.locator('.designer-suggest').scrollIntoViewIfNeeded().catch(() => {});
  await page.screenshot({ path: join(OUT, 'designer-suggestion.png') });
  const first = sug?.changed?.[0]?.match(/^(\w+) (-?[\d.]+) -> (-?[\d.]+)$/);
  const dA = await state(page, 'designer');
  const sliderBefore = first ? await page.locator(`#design-${first[1]}`).inputValue().catch(() => '') : '';
  await page.locator('#suggest-apply').click().catch(() => {});
  const dA1 = await waitRefit(page, dA.refits);
  const sliderAfter = first ? await page.locator(`#design-${first[1]}`).inputValue().catch(() => '') : '';
  check('"Apply to the sliders" moves the slider the suggestion changed, and refits', !!first && Math.abs(Number(sliderAfter) - Number(first[3])) < 0.006 &&
    Math.abs(Number(sliderBefore) - Number(first[2])) < 0.006 && dA1.applied === dA.applied + 1 && dA1.state === 'done' && dA1.refits === dA.refits + 1,
    first ? `${first[1]}: ${sliderBefore} -> ${sliderAfter}` : 'no change to apply');
  // Suggest cancelled.
  const dC = await state(page, 'designer');
  await page.locator('#design-suggest').click();
  await page.waitForTimeout(800);
  await page.locator('#suggest-cancel').click().catch(() => {});
  await page.waitForFunction(() => window.__app.designer.suggestion?.state !== 'running', null, { timeout: 20_000 }).catch(() => {});
  const dC1 = await state(page, 'designer');
  const cNote = clean(await page.locator('[data-testid="suggest-note"]').innerText().catch(() => ''));
  check('Cancel stops Suggest; the sliders stay', dC1.suggestion?.state === 'cancelled' && /cancelled/i.test(cNote) && JSON.stringify(dC1.design) === JSON.stringify(dC.design) &&
    (await page.locator('#design-suggest').isEnabled()), `"${cNote}"`);

  // A chair picked while a design is being made: the pick stands, the design is not drawn over it.
  const dP = await state(page, 'designer');
  await page.locator('#design-seatHeight_m').fill('0.45');
  await page.locator('#tab-catalogue').click();
  await page.locator('.catalogue-button[data-chair="dining"]').click();
  await page.waitForFunction(() => window.__app.chair === 'Dining chair' && !window.__app.busy, null, { timeout: 30_000 }).catch(() => {});
  await page.waitForFunction(() => !['waiting', 'running'].includes(window.__app.designer.state), null, { timeout: 30_000 }).catch(() => {});
  await page.waitForTimeout(300);
  const dP1 = await state(page, 'designer');
  check('a chair picked while a design is being made stays shown', (await page.evaluate(() => window.__app.chair)) === 'Dining chair' &&
    dP1.refits === dP.refits && dP1.state === 'idle', `${await page.evaluate(() => window.__app.chair)}, designer ${dP1.state}`);
  await page.locator('#tab-designer').click();
  await page.waitForFunction(() => window.__app.designer.kind === 'dining', null, { timeout: 10_000 }).catch(() => {});
  const dining = await page.locator('#designer input[type="range"]').count();
  const missingText = clean(await page.locator('#designer .muted.small').allInnerTexts().then((t) => t.join(' ')));
  check('back in the designer, the sliders follow the chair shown (a dining chair has no armrests or lumbar pad: fewer sliders, said; the old suggestion gone)',
    dining === 6 && /no lumbar pad and no armrests/.test(missingText) && (await page.locator('[data-testid="suggestion"]').isHidden()), `${dining} sliders; "${missingText}"`);

  const contrast = await lowestContrast(page, '#designer, #family, #ranking');
  check('text contrast in the designer, family and ranking is at least 4.5:1', contrast.ratio >= 4.5, `lowest ${contrast.ratio.toFixed(2)}: ${contrast.text}`);

  // --- 375 px ----------------------------------------------------------------------------------------------
  await page.setViewportSize({ width: 375, height: 740 });
  await frames(page);
  const wide = await page.evaluate(() => document.documentElement.scrollWidth);
  const over = await overflowing(page, '#designer, #family, #ranking');
  check('at 375 px the designer, the family table and the ranking fit the width', wide <= 375 && over.length === 0, `scrollWidth ${wide}${over.length ? `; past the edge: ${over.slice(0, 5).join(', ')}` : ''}`);
  await page.locator('#designer').scrollIntoViewIfNeeded();
  await page.screenshot({ path: join(OUT, 'designer-375.png') });
  await page.locator('#family').scrollIntoViewIfNeeded();
  await page.screenshot({ path: join(OUT, 'family-375.png') });
  await page.setViewportSize({ width: 1280, height: 800 });
  await frames(page);

  // Leave the page as it was found: the catalogue tab, the first demo chair.
  await page.locator('#tab-catalogue').click();
  await page.locator('.catalogue-button').nth(0).click();
  await page.waitForFunction(() => !window.__app.busy, null, { timeout: 30_000 }).catch(() => {});
}

/** After a refit, this long without another one shows that the older moves were dropped. */
const DEBOUNCE_SLACK_MS = 900;

// Alone: E2E_URL=http://127.0.0.1:5182/ node tests/e2e/designer.mjs
if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  const { runAlone } = await import('./support/alone.mjs');
  await runAlone('designer', process.env.E2E_URL ?? 'http://127.0.0.1:5182/', designerChecks);
}
