// The element's results to keep: the picture (snapshot.ts, the app's own layout: the view as drawn with a
// caption band, the score and the verdict) and a printable one-page report (an HTML document with a print
// stylesheet: the body's numbers, the chair's parameters, the score, the reasons, the pressure map), both
// made in the page from what the fit measured, in the card's language. Printing goes through a frame of
// its own, so the shop's page itself is not printed; nothing leaves the device.
import type { BodyParams, ChairReport } from '../../../wasm/js/chairfit.js';
import { pressureOf, scoresOf, type FitResultReport } from '../fitReport';
import { PRESSURE_RAMP, pressureColour, pressureScaleTop } from '../pressureColours';
import type { ChairMeshData } from '../protocol';
import { drawSnapshot, snapshotPng } from '../snapshot';
import type { Measures } from '../words/Measures';
import type { ReportRowKey, Words } from '../words/Words';

/** What the picture and the report are made of. */
export interface ResultContext {
  words: Words;
  measures: Measures;
  productName: string;
  /** "A woman of 165.0 cm, 65.0 kg seated on Halden" */
  title: string;
  chair: ChairReport | null;
  fit: { params: BodyParams; report: FitResultReport; pressure: { chair: Float32Array; body: Float32Array } | null; chairMesh: ChairMeshData } | null;
  /** the sentences the card shows */
  summary: string[];
}

const escape = (s: string): string => s.replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' })[c] as string);

/** A copy of the view's canvas as it is now (null without one, or when it is empty). */
function viewImage(canvas: HTMLCanvasElement | null): { image: CanvasImageSource; width: number; height: number } | null {
  if (!canvas || canvas.width === 0 || canvas.height === 0) return null;
  return { image: canvas, width: canvas.width, height: canvas.height };
}

/** The PNG picture: the view with the caption band (the score and the verdict, who sat on what, three lines). */
export async function fitPicture(canvas: HTMLCanvasElement | null, c: ResultContext): Promise<Blob> {
  const scores = c.fit ? scoresOf(c.fit.report) : null;
  const verdict = scores ? c.words.verdict(scores.verdict) : null;
  const picture = drawSnapshot(viewImage(canvas), {
    title: c.title, score: scores?.total ?? null, verdict, lines: c.summary.slice(0, 3),
    footer: `chairfit · ${new Date().toLocaleDateString(c.measures.locale, { dateStyle: 'long' })}`,
  });
  return snapshotPng(picture);
}

async function dataUrl(blob: Blob): Promise<string> {
  const bytes = new Uint8Array(await blob.arrayBuffer());
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return `data:${blob.type || 'image/png'};base64,${btoa(s)}`;
}

/**
 * The seat's pressure seen from above: the fit's deformed chair mesh projected on the floor plane, each
 * triangle in the colour of its mean pressure (the app's ramp), unloaded ones in grey, the loaded region
 * framed with a margin. Null without a pressure map.
 */
export function pressureMapCanvas(mesh: ChairMeshData, kPa: Float32Array, top: number, size = 360): HTMLCanvasElement | null {
  const n = kPa.length;
  if (n * 3 !== mesh.positions.length) return null;
  const p = mesh.positions;
  let x0 = Infinity, x1 = -Infinity, z0 = Infinity, z1 = -Infinity;
  for (let i = 0; i < n; i++) {
    if (!(kPa[i] > 0.5)) continue;
    x0 = Math.min(x0, p[3 * i]); x1 = Math.max(x1, p[3 * i]);
    z0 = Math.min(z0, p[3 * i + 2]); z1 = Math.max(z1, p[3 * i + 2]);
  }
  if (!(x1 > x0) || !(z1 > z0)) return null;
  const margin = 0.25 * Math.max(x1 - x0, z1 - z0);
  x0 -= margin; x1 += margin; z0 -= margin; z1 += margin;
  const scale = size / Math.max(x1 - x0, z1 - z0);
  const canvas = document.createElement('canvas');
  canvas.width = Math.round((x1 - x0) * scale);
  canvas.height = Math.round((z1 - z0) * scale);
  const ctx = canvas.getContext('2d');
  if (!ctx) return null;
  ctx.fillStyle = '#ffffff';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  // Lower triangles first, so that the seat's top covers what is under it.
  const tris: { y: number; i: number }[] = [];
  for (let t = 0; t < mesh.indices.length; t += 3) {
    const a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
    tris.push({ y: (p[3 * a + 1] + p[3 * b + 1] + p[3 * c + 1]) / 3, i: t });
  }
  tris.sort((u, v) => u.y - v.y);
  for (const { i } of tris) {
    const [a, b, c] = [mesh.indices[i], mesh.indices[i + 1], mesh.indices[i + 2]];
    ctx.beginPath();
    // Seen from above with the sitter facing down the picture: +x to the right, +z downwards.
    ctx.moveTo((p[3 * a] - x0) * scale, (p[3 * a + 2] - z0) * scale);
    ctx.lineTo((p[3 * b] - x0) * scale, (p[3 * b + 2] - z0) * scale);
    ctx.lineTo((p[3 * c] - x0) * scale, (p[3 * c + 2] - z0) * scale);
    ctx.closePath();
    ctx.fillStyle = `#${pressureColour((kPa[a] + kPa[b] + kPa[c]) / 3, top).getHexString()}`;
    ctx.fill();
  }
  return canvas;
}

function row(label: string, value: string): string {
  return `<tr><th scope="row">${escape(label)}</th><td>${escape(value)}</td></tr>`;
}

function bodyRows(c: ResultContext): string {
  if (!c.fit) return '';
  const { words: w, measures: m } = c;
  const a = c.fit.report.avatar.anthropometry;
  const len = (k: string): string => (typeof a[k] === 'number' ? m.length(a[k] as number) : w.notMeasured);
  const rows: [ReportRowKey, string][] = [
    ['sex', c.fit.params.sex === 'female' ? w.female : w.male], ['stature', m.length(c.fit.params.stature_m)], ['mass', m.mass(c.fit.params.mass_kg)],
    ['popliteal', len('poplitealHeight_m')], ['thigh', len('buttockPoplitealLength_m')], ['hips', len('hipBreadthSitting_m')], ['elbow', len('sittingElbowHeight_m')],
  ];
  return rows.map(([k, v]) => row(w.reportRow(k), v)).join('');
}

function chairRows(c: ResultContext): string {
  const report = c.fit?.report.chair ?? c.chair;
  const seat = report?.seats[c.fit?.report.pose.seat ?? 0] ?? report?.seats[0];
  const p = seat?.designParameters;
  if (!report || !p) return '';
  const { words: w, measures: m } = c;
  const opt = (x: number | null): string => (x === null ? w.none : m.length(x));
  const rows: [ReportRowKey, string][] = [
    ['seatHeight', m.length(p.seatHeight_m)], ['seatDepth', m.length(p.seatDepth_m)], ['seatWidth', m.length(p.seatWidth_m)],
    ['seatAngle', m.angle(p.seatAngle_deg)], ['seatToBackAngle', p.seatToBackAngle_deg === null ? w.none : m.angle(p.seatToBackAngle_deg)],
    ['backrestTop', opt(p.backrestTop_m)], ['lumbarHeight', opt(p.lumbarHeight_m)], ['armrestHeight', opt(p.armrestHeight_m)], ['seats', String(report.seatCount)],
  ];
  return rows.map(([k, v]) => row(w.reportRow(k), v)).join('');
}

const REPORT_CSS = `
@page { size: A4 portrait; margin: 12mm; }
* { box-sizing: border-box; }
body { margin: 0; font: 9.5pt/1.3 system-ui, "Noto Sans", "Liberation Sans", Arial, sans-serif; color: #1b2230; }
h1 { font-size: 16pt; margin: 0 0 3mm; }
h2 { font-size: 11pt; margin: 3mm 0 1.5mm; }
.top { display: grid; grid-template-columns: 1.15fr 1fr; gap: 5mm; align-items: start; }
.picture { width: 100%; border: 1px solid #d8dde5; border-radius: 2mm; }
.score { padding: 2mm 3mm; border-radius: 2mm; background: #eef1f5; }
.score strong { font-size: 20pt; }
table { border-collapse: collapse; width: 100%; }
th, td { text-align: left; padding: 0.7mm 1.5mm 0.7mm 0; border-bottom: 1px solid #e3e7ee; vertical-align: top; }
th { font-weight: 500; color: #4f5968; width: 60%; }
.numbers { display: grid; grid-template-columns: 1fr 1fr 0.8fr; gap: 5mm; align-items: start; }
ul { margin: 0; padding-left: 4.5mm; }
li { margin: 0 0 0.8mm; }
.pressure img { display: block; max-width: 100%; max-height: 48mm; border: 1px solid #d8dde5; }
.pressure p { margin: 1mm 0; }
.ramp { height: 2.5mm; width: 100%; background: linear-gradient(90deg, ${PRESSURE_RAMP.join(', ')}); }
footer { margin-top: 3mm; color: #4f5968; font-size: 8pt; }
@media screen { body { max-width: 186mm; margin: 8mm auto; } }
`;

/**
 * The one-page report as an HTML document: the view's picture, the score and its terms, the body's and the
 * chair's numbers, the reasons (the card's sentences and the rating's checklist), the pressure map.
 */
export async function fitReportHtml(canvas: HTMLCanvasElement | null, c: ResultContext): Promise<string> {
  const { words: w, measures: m } = c;
  const view = viewImage(canvas);
  let picture = '';
  if (view) {
    const copy = document.createElement('canvas');
    copy.width = view.width; copy.height = view.height;
    copy.getContext('2d')?.drawImage(view.image, 0, 0);
    picture = `<img class="picture" alt="${escape(c.title)}" src="${await dataUrl(await snapshotPng(copy))}">`;
  }
  const scores = c.fit ? scoresOf(c.fit.report) : null;
  const scoreBlock = scores
    ? `<div class="score"><strong>${Math.round(scores.total)}</strong> / 100 · ${escape(w.verdict(scores.verdict))}<br>${escape(w.reportScoreTerms(m.number(scores.position, 0, 0), m.number(scores.pressure, 0, 0), m.number(scores.support, 0, 0)))}</div>`
    : `<div class="score">${escape(w.notRated)}</div>`;
  const reasons = [...c.summary, ...(scores?.checklist ?? []).filter((i) => i.score < 20).map((i) => i.message)];
  let pressure = `<p>${escape(w.noPressure)}</p>`;
  const summary = c.fit ? pressureOf(c.fit.report) : null;
  if (c.fit?.pressure && summary) {
    const top = pressureScaleTop(summary);
    const map = pressureMapCanvas(c.fit.chairMesh, c.fit.pressure.chair, top);
    if (map) {
      const png = await dataUrl(await snapshotPng(map));
      pressure = `<img alt="${escape(w.reportPressure)}" src="${png}"><p>${escape(w.pressurePeak(m.pressure(summary.seatPeak_kPa)))}</p>` +
        `<div class="ramp"></div><p>${escape(w.pressureLegend(m.pressure(top)))}</p>`;
    }
  }
  return `<!doctype html><html lang="${w.lang}"><head><meta charset="utf-8"><title>${escape(w.reportTitle(c.productName))}</title><style>${REPORT_CSS}</style></head><body>` +
    `<h1>${escape(w.reportTitle(c.productName))}</h1>` +
    `<div class="top"><div>${picture}</div><div><h2>${escape(w.reportScore)}</h2>${scoreBlock}<h2>${escape(w.reportReasons)}</h2><ul>${reasons.slice(0, 12).map((r) => `<li>${escape(r)}</li>`).join('')}</ul></div></div>` +
    `<div class="numbers"><div><h2>${escape(w.reportBody)}</h2><table>${bodyRows(c)}</table></div><div><h2>${escape(w.reportChair)}</h2><table>${chairRows(c)}</table></div>` +
    `<div class="pressure"><h2>${escape(w.reportPressure)}</h2>${pressure}</div></div>` +
    `<footer>${escape(w.reportMadeBy(new Date().toLocaleDateString(m.locale, { dateStyle: 'long' })))}</footer></body></html>`;
}

/** Prints an HTML document from a hidden frame of its own (the page around it is not printed). */
export function printHtml(html: string): void {
  const frame = document.createElement('iframe');
  frame.setAttribute('aria-hidden', 'true');
  frame.style.cssText = 'position:fixed;right:0;bottom:0;width:0;height:0;border:0;visibility:hidden';
  frame.srcdoc = html;
  frame.addEventListener('load', () => {
    const win = frame.contentWindow;
    if (!win) { frame.remove(); return; }
    win.addEventListener('afterprint', () => frame.remove(), { once: true });
    win.focus();
    win.print();
  }, { once: true });
  document.body.append(frame);
}
