// Page measurements shared by the e2e checks (tests/e2e/*.mjs): what a canvas shows, and the lowest
// text contrast in a part of the page.

/**
 * Shares of a canvas's pixels, read two animation frames after the call (a view draws on the next frame
 * after a change): `drawn`, those that differ from the app's clear colour; `skin`, the clay of the bodies
 * (hue 8-36°, saturation 0.15-0.5: the seat's orange is far more saturated); `warm`, red well above blue
 * (the body preview's plain test); a `hash` of a pixel sample; the canvas's size `w`, `h` and whether it is
 * `visible`. null when there is no such canvas. Options: `shadowHost`, the selector of an element whose
 * shadow root holds the canvas (the <chair-fit> embed); `clear`, the view's clear colour as "#rrggbb"
 * (default the app's, window.__app.clearColour).
 */
export async function canvasPixels(page, selector, { shadowHost = null, clear = null } = {}) {
  await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => resolve()))));
  return page.evaluate(([sel, host, clearHex]) => {
    const root = host ? document.querySelector(host)?.shadowRoot : document;
    const c = root?.querySelector(sel);
    if (!c) return null;
    const copy = document.createElement('canvas');
    copy.width = c.width; copy.height = c.height;
    const ctx = copy.getContext('2d');
    ctx.drawImage(c, 0, 0);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    const hex = clearHex ?? window.__app.clearColour;
    const clear = [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
    let drawn = 0, skin = 0, warm = 0, hash = 0;
    for (let i = 0; i < d.length; i += 4) {
      const r = d[i], g = d[i + 1], b = d[i + 2];
      if (Math.abs(r - clear[0]) > 6 || Math.abs(g - clear[1]) > 6 || Math.abs(b - clear[2]) > 6) drawn++;
      if (r > b + 25 && r > 90) warm++;
      if ((i & 63) === 0) hash = (hash * 31 + r + 7 * g + 13 * b) >>> 0;
      const max = Math.max(r, g, b), min = Math.min(r, g, b);
      if (max < 60 || max === min || max !== r) continue;
      const sat = (max - min) / max;
      const hue = 60 * (((g - b) / (max - min) + 6) % 6);
      if (sat >= 0.15 && sat <= 0.5 && hue >= 8 && hue <= 36) skin++;
    }
    const n = c.width * c.height;
    return { drawn: drawn / n, skin: skin / n, warm: warm / n, hash, w: c.width, h: c.height, visible: getComputedStyle(c).display !== 'none' };
  }, [selector, shadowHost, clear]);
}

/** The lowest text contrast (WCAG 2 ratio) inside the elements `root` selects, with the text it is for. */
export function lowestContrast(page, root) {
  return page.evaluate((sel) => {
    const lum = ([r, g, b]) => {
      const f = (c) => { c /= 255; return c <= 0.03928 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4; };
      return 0.2126 * f(r) + 0.7152 * f(g) + 0.0722 * f(b);
    };
    const rgb = (s) => (s.match(/[\d.]+/g) || []).map(Number);
    const bgOf = (e) => {
      for (let x = e; x; x = x.parentElement) {
        const c = rgb(getComputedStyle(x).backgroundColor);
        if (c.length === 3 || (c.length === 4 && c[3] > 0.9)) return c.slice(0, 3);
      }
      return [255, 255, 255];
    };
    let worst = { ratio: 99, text: '' };
    for (const host of document.querySelectorAll(sel)) {
      const walker = document.createTreeWalker(host, NodeFilter.SHOW_TEXT);
      for (let n = walker.nextNode(); n; n = walker.nextNode()) {
        const e = n.parentElement;
        if (!e || !n.textContent.trim() || e.closest('[hidden], .visually-hidden, .skip-link, script, style, option')) continue;
        const r = e.getBoundingClientRect();
        if (r.width === 0 || r.height === 0) continue;
        const s = getComputedStyle(e);
        if (s.visibility === 'hidden' || Number(s.opacity) < 0.5) continue;
        const bg = bgOf(e);
        const [hi, lo] = [lum(rgb(s.color)), lum(bg)].sort((a, b) => b - a);
        const ratio = (hi + 0.05) / (lo + 0.05);
        if (ratio < worst.ratio) worst = { ratio, text: `${n.textContent.trim().slice(0, 30)} (${s.color} on rgb(${bg.join(',')}))` };
      }
    }
    return worst;
  }, root);
}
