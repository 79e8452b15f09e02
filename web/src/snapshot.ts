// A picture of a fit to keep or send: the 3D view as it was drawn (the seated body on the chair) with a
// caption band under it: the overall score E out of 100 and the verdict in words when the fit was rated,
// who sat on what, and a few short lines. Plain 2D canvas drawing, no three.js and no app state, so that
// the app and the <chair-fit> element make the same picture from their own view. The caption's words are
// the caller's (they come from the fit report); this module only lays them out.

/** What the caption band says. */
export interface SnapshotCaption {
  /** e.g. "Me on Office chair" */
  title: string;
  /** the overall score E (0-100), or null when the fit has no scores */
  score: number | null;
  /** the verdict as the core gives it ("excellent", "good", "fair", "poor", "bad"), or null */
  verdict: string | null;
  /** short lines under the title (the first three are drawn) */
  lines: readonly string[];
  /** small print at the bottom right (e.g. where and when it was made) */
  footer?: string;
}

/** A picture to draw in: anything a 2D context can draw, with its size in pixels. */
export interface SnapshotSource {
  image: CanvasImageSource;
  width: number;
  height: number;
}

export interface SnapshotLayout {
  width: number;
  height: number;
  /** the view's rectangle (scaled to the picture's width) */
  view: { x: number; y: number; width: number; height: number };
  /** the caption band below it */
  band: { y: number; height: number };
  /** pixels per CSS pixel of the base design (text sizes scale with it) */
  scale: number;
}

/** The picture's width bounds: narrow views (a phone) are drawn wider; the largest stays a shareable size. */
export const SNAPSHOT_MIN_WIDTH = 720;
export const SNAPSHOT_MAX_WIDTH = 2048;
/** The caption band's height at the base width of 800 px. */
const BAND_BASE_HEIGHT = 132;
const BASE_WIDTH = 800;

/** Colours of the band, one per verdict (the app's grade colours: dark text on a light tint, WCAG AA). */
const VERDICT_COLOURS: Record<string, { fg: string; bg: string }> = {
  excellent: { fg: '#0f5c2e', bg: '#dff3e6' },
  good: { fg: '#0f5c2e', bg: '#dff3e6' },
  fair: { fg: '#5c4300', bg: '#fff1c7' },
  poor: { fg: '#7a1a11', bg: '#f3e3e1' },
  bad: { fg: '#7a1a11', bg: '#f3e3e1' },
};
const INK = '#1b2230';
const MUTED = '#4f5968';
const BAND_BG = '#ffffff';
const RULE = '#d8dde5';
const FONT = 'system-ui, -apple-system, "Segoe UI", Roboto, "Noto Sans", "Liberation Sans", Arial, sans-serif';

/** Where everything goes for a view of `viewWidth` x `viewHeight` pixels (null: a caption-only picture). */
export function snapshotLayout(viewWidth: number | null, viewHeight: number | null): SnapshotLayout {
  const hasView = viewWidth !== null && viewHeight !== null && viewWidth > 0 && viewHeight > 0;
  const width = Math.round(hasView ? Math.min(SNAPSHOT_MAX_WIDTH, Math.max(SNAPSHOT_MIN_WIDTH, viewWidth)) : BASE_WIDTH);
  const scale = width / BASE_WIDTH;
  const vh = hasView ? Math.round((viewHeight / viewWidth) * width) : 0;
  const bandHeight = Math.round(BAND_BASE_HEIGHT * scale);
  return { width, height: vh + bandHeight, view: { x: 0, y: 0, width, height: vh }, band: { y: vh, height: bandHeight }, scale };
}

/** A file name for the picture: "chairfit-me-on-office-chair.png". */
export function snapshotFileName(title: string, extension = 'png'): string {
  const slug = title.normalize('NFKD').replace(/[\u0300-\u036f]/g, '').toLowerCase().replace(/[^a-z0-9]+/g, '-').replace(/^-+|-+$/g, '').slice(0, 60);
  return `chairfit${slug ? `-${slug}` : ''}.${extension}`;
}

/** The score as drawn: a whole number, "–" without one. */
export function scoreText(score: number | null): string {
  return score !== null && Number.isFinite(score) ? String(Math.round(Math.max(0, Math.min(100, score)))) : '–';
}

/** The verdict with a capital, as drawn ("Good"); "" without one. */
export function verdictText(verdict: string | null): string {
  const v = (verdict ?? '').trim();
  return v ? v.charAt(0).toUpperCase() + v.slice(1) : '';
}

type Context2D = CanvasRenderingContext2D | OffscreenCanvasRenderingContext2D;

function makeCanvas(width: number, height: number): HTMLCanvasElement | OffscreenCanvas {
  if (typeof document !== 'undefined') {
    const c = document.createElement('canvas');
    c.width = width;
    c.height = height;
    return c;
  }
  return new OffscreenCanvas(width, height);
}

/** `text` cut to fit `maxWidth` with an ellipsis. */
function fitText(ctx: Context2D, text: string, maxWidth: number): string {
  if (ctx.measureText(text).width <= maxWidth) return text;
  let lo = 0, hi = text.length;
  while (lo < hi) {
    const mid = Math.ceil((lo + hi) / 2);
    if (ctx.measureText(`${text.slice(0, mid)}…`).width <= maxWidth) lo = mid; else hi = mid - 1;
  }
  return `${text.slice(0, lo).trimEnd()}…`;
}

/**
 * Draws the picture: `view` scaled to the layout's width (or none: the caption alone), the caption band
 * below. Returns the canvas (an OffscreenCanvas where there is no document).
 */
export function drawSnapshot(view: SnapshotSource | null, caption: SnapshotCaption): HTMLCanvasElement | OffscreenCanvas {
  const layout = snapshotLayout(view?.width ?? null, view?.height ?? null);
  const canvas = makeCanvas(layout.width, layout.height);
  const ctx = canvas.getContext('2d') as Context2D | null;
  if (!ctx) throw new Error('chairfit snapshot: no 2D canvas in this browser');
  const s = layout.scale;
  if (view && layout.view.height > 0) {
    ctx.imageSmoothingEnabled = true;
    ctx.imageSmoothingQuality = 'high';
    ctx.drawImage(view.image, layout.view.x, layout.view.y, layout.view.width, layout.view.height);
  }
  const { y: by, height: bh } = layout.band;
  ctx.fillStyle = BAND_BG;
  ctx.fillRect(0, by, layout.width, bh);
  ctx.fillStyle = RULE;
  ctx.fillRect(0, by, layout.width, Math.max(1, Math.round(s)));

  // The score block: the number, "/ 100", the verdict below, on the verdict's tint.
  const pad = 18 * s;
  const colours = VERDICT_COLOURS[(caption.verdict ?? '').toLowerCase()] ?? { fg: INK, bg: '#eef1f5' };
  const blockW = 150 * s, blockH = bh - 2 * pad;
  ctx.fillStyle = colours.bg;
  ctx.beginPath();
  if ('roundRect' in ctx) ctx.roundRect(pad, by + pad, blockW, blockH, 10 * s); else (ctx as Context2D).rect(pad, by + pad, blockW, blockH);
  ctx.fill();
  ctx.textBaseline = 'alphabetic';
  ctx.textAlign = 'left';
  const number = scoreText(caption.score);
  ctx.fillStyle = colours.fg;
  ctx.font = `700 ${Math.round(46 * s)}px ${FONT}`;
  const numberW = ctx.measureText(number).width;
  ctx.font = `500 ${Math.round(17 * s)}px ${FONT}`;
  const ofW = ctx.measureText(' / 100').width;
  const numberX = pad + (blockW - numberW - ofW) / 2;
  const numberY = by + pad + 54 * s;
  ctx.font = `700 ${Math.round(46 * s)}px ${FONT}`;
  ctx.fillText(number, numberX, numberY);
  ctx.font = `500 ${Math.round(17 * s)}px ${FONT}`;
  ctx.fillText(' / 100', numberX + numberW, numberY);
  const verdict = caption.score !== null ? verdictText(caption.verdict) : 'Not rated';
  ctx.font = `700 ${Math.round(19 * s)}px ${FONT}`;
  ctx.textAlign = 'center';
  ctx.fillText(fitText(ctx, verdict, blockW - 12 * s), pad + blockW / 2, by + pad + 82 * s);

  // The words: the title, then up to three short lines, then the small print.
  const tx = pad + blockW + 20 * s;
  const maxW = layout.width - tx - pad;
  ctx.textAlign = 'left';
  ctx.fillStyle = INK;
  ctx.font = `700 ${Math.round(21 * s)}px ${FONT}`;
  ctx.fillText(fitText(ctx, caption.title, maxW), tx, by + pad + 22 * s);
  ctx.font = `400 ${Math.round(15 * s)}px ${FONT}`;
  caption.lines.slice(0, 3).forEach((line, i) => {
    ctx.fillStyle = i === 0 ? INK : MUTED;
    ctx.fillText(fitText(ctx, line, maxW), tx, by + pad + (46 + 20 * i) * s);
  });
  if (caption.footer) {
    ctx.fillStyle = MUTED;
    ctx.font = `400 ${Math.round(12 * s)}px ${FONT}`;
    ctx.textAlign = 'right';
    ctx.fillText(fitText(ctx, caption.footer, maxW), layout.width - pad, by + bh - 10 * s);
  }
  return canvas;
}

/** The picture as PNG bytes. */
export async function snapshotPng(canvas: HTMLCanvasElement | OffscreenCanvas): Promise<Blob> {
  if ('convertToBlob' in canvas) return canvas.convertToBlob({ type: 'image/png' });
  return new Promise((resolve, reject) => {
    canvas.toBlob((b) => (b ? resolve(b) : reject(new Error('chairfit snapshot: the browser made no PNG'))), 'image/png');
  });
}

/** Offers `blob` as a download named `fileName` (a link clicked in the page: nothing leaves the device). */
export function saveBlob(blob: Blob, fileName: string): void {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = fileName;
  a.rel = 'noopener';
  a.style.display = 'none';
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}
