// The printable one-page report of a fit: the picture, the score and its reasons (the checklist), the
// body's numbers, the chair's measured parameters, how the body sits and the pressure map. Filled into a
// section the print stylesheet shows alone (styles.css, @media print); on screen it stays hidden. Every
// number is the fit report's, in the user's units.
import { ANTHROPOMETRY_ROWS } from './AnthropometryTable';
import type { BodyValues } from './bodyProfile';
import { MEASUREMENTS } from './bodyProfile';
import { PARAMETER_ROWS, formatDeg } from './constants';
import { el } from './dom';
import { PRESSURE_RAMP, pressureScaleTop } from './pressureColours';
import { checklistGrade, describeFit, pressureOf, scoresOf, verdictLabel, type FitResultReport } from './fitReport';
import { formatLength, formatMass, type UnitSystem } from './units';

/** What the report shows. */
export interface PrintReportData {
  /** "Me on Office chair" */
  title: string;
  bodyName: string;
  chairTitle: string;
  report: FitResultReport;
  /** the numbers the body was made from, or null for the user's own avatar file */
  values: BodyValues | null;
  /** the avatar file's name when the body is the user's own file */
  avatarFile: string | null;
  units: UnitSystem;
  /** data: URLs of the picture of the fit and of the pressure map (null: none to show) */
  picture: string | null;
  pressureMap: string | null;
  /** the link that opens this fit, or why there is none */
  link: { url: string } | { why: string };
  made: Date;
}

const GRADE_WORD = { good: 'Good', fair: 'Fair', poor: 'Poor' } as const;

function row(label: string, value: string): HTMLTableRowElement {
  const tr = el('tr');
  const th = el('th', undefined, label);
  th.scope = 'row';
  tr.append(th, el('td', undefined, value));
  return tr;
}

function table(caption: string, rows: HTMLTableRowElement[]): HTMLTableElement {
  const t = el('table', 'report-table');
  t.appendChild(el('caption', undefined, caption));
  const body = el('tbody');
  body.append(...rows);
  t.appendChild(body);
  return t;
}

export class PrintReport {
  constructor(private readonly host: HTMLElement) {
    host.classList.add('print-report');
  }

  /** Replaces the report with this fit's. */
  fill(d: PrintReportData): void {
    const { report } = d;
    const scores = scoresOf(report);
    const description = describeFit(report);
    const parts: HTMLElement[] = [];

    const head = el('header', 'report-head');
    head.append(el('p', 'report-brand', 'chairfit · fit report'), el('h1', undefined, d.title),
      el('p', 'report-date', `Made on this device on ${d.made.toLocaleString(undefined, { dateStyle: 'long', timeStyle: 'short' })}; nothing was sent anywhere.`));
    parts.push(head);

    const top = el('section', 'report-top');
    if (d.picture) {
      const img = el('img', 'report-picture');
      img.src = d.picture;
      img.alt = `${d.bodyName} seated on ${d.chairTitle}`;
      top.appendChild(img);
    }
    const score = el('div', 'report-score');
    if (scores) {
      const big = el('p', `report-total verdict-${scores.verdict.toLowerCase()}`);
      big.append(el('span', 'report-number', String(Math.round(scores.total))), el('span', 'report-of', ' / 100'));
      score.append(el('p', 'report-label', 'Overall score E'), big, el('p', 'report-verdict', verdictLabel(scores.verdict)));
      const terms = el('dl', 'report-terms');
      for (const [name, v] of [['Position', scores.position], ['Pressure', scores.pressure], ['Support', scores.support]] as const) {
        terms.append(el('dt', undefined, name), el('dd', undefined, String(Math.round(v))));
      }
      score.appendChild(terms);
    } else {
      score.append(el('p', 'report-label', 'No score'), el('p', undefined, 'This fit was not rated.'));
    }
    const sits = el('ul', 'report-support');
    for (const s of description.support) sits.appendChild(el('li', s.ok ? 'yes' : 'no', `${s.ok ? '✓' : '✗'} ${s.text}`));
    score.appendChild(sits);
    top.appendChild(score);
    const pressure = pressureOf(report);
    if (pressure) {
      const section = el('section', 'report-pressure');
      section.appendChild(el('h2', undefined, 'Pressure'));
      if (d.pressureMap) {
        const img = el('img', 'report-map');
        img.src = d.pressureMap;
        img.alt = 'Pressure map of the seat from above and of the backrest from the front';
        section.appendChild(img);
      }
      const scaleTop = pressureScaleTop(pressure);
      const ramp = el('div', 'report-ramp');
      ramp.style.background = `linear-gradient(to right, ${PRESSURE_RAMP.join(', ')})`;
      const ticks = el('div', 'report-ticks');
      for (const f of [0, 0.5, 1]) ticks.appendChild(el('span', undefined, `${(scaleTop * f).toFixed(1)} kPa`));
      const facts = [`seat peak ${pressure.seatPeak_kPa.toFixed(1)} kPa`];
      if (typeof pressure.seatMean_kPa === 'number') facts.push(`mean ${pressure.seatMean_kPa.toFixed(1)} kPa`);
      if (typeof pressure.seatContact_m2 === 'number') facts.push(`over ${Math.round(pressure.seatContact_m2 * 1e4)} cm²`);
      const back = Number(pressure.backPeak_kPa);
      if (Number.isFinite(back) && back > 0) facts.push(`backrest peak ${back.toFixed(1)} kPa`);
      section.append(ramp, ticks, el('p', 'report-facts', `${facts.join(', ')}. Grey: no contact.`));
      top.appendChild(section);
    }

    parts.push(top);

    if (scores && scores.checklist.length > 0) {
      const reasons = el('section', 'report-reasons');
      reasons.appendChild(el('h2', undefined, 'Why: the checklist'));
      const list = el('ul');
      for (const item of scores.checklist) {
        const grade = checklistGrade(item.score);
        const li = el('li', grade);
        li.append(el('span', `grade grade-${grade}`, GRADE_WORD[grade]), el('span', 'report-reason', item.message));
        if (item.target) li.appendChild(el('span', 'report-target', `Target: ${item.target}`));
        list.appendChild(li);
      }
      reasons.appendChild(list);
      parts.push(reasons);
    }

    const columns = el('section', 'report-columns');
    columns.append(this.bodyTable(d), this.chairTable(d), this.poseTable(description));
    parts.push(columns);

    const foot = el('footer', 'report-foot');
    foot.appendChild('url' in d.link ? el('p', 'report-link', `Open this fit again: ${d.link.url}`) : el('p', undefined, d.link.why));
    parts.push(foot);
    this.host.replaceChildren(...parts);
  }

  private bodyTable(d: PrintReportData): HTMLTableElement {
    const a = d.report.avatar?.anthropometry ?? {};
    const units = d.units;
    const rows: HTMLTableRowElement[] = [];
    if (d.values) {
      const v = d.values;
      rows.push(row('Sex', v.sex === 'female' ? 'Female' : 'Male'), row('Height', formatLength(v.stature_m, units)),
        row('Weight', formatMass(v.mass_kg, units)), row('Age', `${Math.round(v.age_years)} years`));
      for (const m of MEASUREMENTS) {
        const x = v.measurements[m.key];
        if (x !== undefined) rows.push(row(`${m.label} (given)`, formatLength(x, units)));
      }
    } else {
      rows.push(row('Avatar file', d.avatarFile ?? 'your own file'), row('Height, measured', formatLength(Number(a.stature_m), units)));
    }
    for (const key of ['poplitealHeight_m', 'buttockPoplitealLength_m', 'hipBreadthSitting_m', 'sittingElbowHeight_m']) {
      const info = ANTHROPOMETRY_ROWS.find((r) => r.key === key);
      const x = Number(a[key]);
      if (info && Number.isFinite(x)) rows.push(row(`${info.label}, measured`, formatLength(x, units)));
    }
    return table(`Body: ${d.bodyName}`, rows);
  }

  private chairTable(d: PrintReportData): HTMLTableElement {
    const seats = d.report.chair?.seats ?? [];
    const seat = Number.isInteger(d.report.pose?.seat) ? d.report.pose.seat : 0;
    const p = seats[seat]?.designParameters;
    const rows: HTMLTableRowElement[] = [];
    if (seats.length > 1) rows.push(row('Seat', `${seat + 1} of ${seats.length}`));
    if (p) {
      for (const r of PARAMETER_ROWS) {
        const v = p[r.key];
        rows.push(row(r.label, v === null || v === undefined ? 'none' : r.unit === 'deg' ? formatDeg(v) : formatLength(v, d.units)));
      }
    }
    const material = (d.report.pressure as { material?: unknown } | undefined)?.material;
    if (typeof material === 'string') rows.push(row('Seat material', material.replace(/-/g, ' ')));
    return table(`Chair: ${d.chairTitle}`, rows);
  }

  private poseTable(description: ReturnType<typeof describeFit>): HTMLTableElement {
    const rows = description.angles.map((a) => row(a.label, a.value));
    for (const c of description.contacts) rows.push(row(c.label, c.cm2 > 0 ? `${Math.round(c.cm2)} cm²` : 'none'));
    return table('How you sit', rows);
  }
}
