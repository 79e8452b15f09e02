// The fits made, kept per body (Try it, the family table, the ranking, the designer): shown again when their
// chair and body are chosen again, and listed in the comparison of the chairs tried for a body.
import type { FitResult } from './CoreClient';
import type { ComparisonEntry } from './FitComparison';
import { pressureOf } from './fitReport';
import { pressureScaleTop } from './pressureColours';
import type { ChairSource } from './controllers/ChairController';

/** The deformed chair and the pressure on it and on the body, when the fit deformed the seat. */
export interface PressureOverlay {
  positions: Float32Array;
  indices: Uint32Array;
  /** one part code per triangle (PART_CODES) */
  parts: Uint8Array;
  chairKpa: Float32Array;
  bodyKpa: Float32Array;
  /** the colour map's top (kPa): the highest peak, rounded up to 5 kPa (the legend shows the same scale) */
  top: number;
}

/** A fit made, kept for the comparison and to show it again when its chair and body are chosen again. */
export interface TriedFit extends ComparisonEntry {
  /** "<chair key>#<seat>" (chairKey); the chair itself: */
  chair: ChairSource;
  seat: number;
  bodyKey: string;
  bodyName: string;
  glb: Uint8Array;
  overlay: PressureOverlay | null;
}

/** At most this many fits are kept per body (each holds its posed GLB, about 1 MB). */
const MAX_TRIED_PER_BODY = 12;

/** The chair's title with the seat for a chair of several ("Sofa, seat 2"). */
export function seatTitle(title: string, seat: number, seats: number): string {
  return seats > 1 ? `${title}, seat ${seat + 1}` : title;
}

/** The pressure overlay of a fit's result, or null when the seat was not deformed. */
export function overlayOf(result: Pick<FitResult, 'report' | 'chairMesh' | 'pressure'>): PressureOverlay | null {
  const p = pressureOf(result.report);
  if (!result.pressure || !p) return null;
  return { positions: result.chairMesh.positions, indices: result.chairMesh.indices, parts: result.chairMesh.parts, chairKpa: result.pressure.chair, bodyKpa: result.pressure.body, top: pressureScaleTop(p) };
}

export class TriedFits {
  /** body key -> the fits for that body, by "<chair key>#<seat>", oldest first */
  private readonly byBody = new Map<string, Map<string, TriedFit>>();
  private counter = 0;

  /** Keeps a fit of `bodyKey` on seat `seat` of `chair` (the newest of a chair and seat replaces the one before). */
  remember(chair: ChairSource, bodyKey: string, bodyName: string, result: FitResult, seat: number): TriedFit {
    const s = result.report.pose.seat ?? seat;
    const entry: TriedFit = {
      chairKey: `${chair.key}#${s}`, chairTitle: seatTitle(chair.title, s, chair.report.seats.length), report: result.report, order: ++this.counter,
      chair, seat: s, bodyKey, bodyName, glb: result.glb, overlay: overlayOf(result),
    };
    let forBody = this.byBody.get(bodyKey);
    if (!forBody) { forBody = new Map(); this.byBody.set(bodyKey, forBody); }
    forBody.delete(entry.chairKey);
    forBody.set(entry.chairKey, entry);
    while (forBody.size > MAX_TRIED_PER_BODY) forBody.delete(forBody.keys().next().value as string);
    return entry;
  }

  /** The fits kept for a body, oldest first. */
  forBody(bodyKey: string): TriedFit[] {
    return [...(this.byBody.get(bodyKey)?.values() ?? [])];
  }

  get(bodyKey: string, chairKey: string): TriedFit | undefined {
    return this.byBody.get(bodyKey)?.get(chairKey);
  }

  /** The body's fit on a chair to show again: the one on `preferredSeat`, else the newest on any seat. */
  best(bodyKey: string, chairSourceKey: string, preferredSeat: number | null): TriedFit | undefined {
    const candidates = this.forBody(bodyKey).filter((e) => e.chair.key === chairSourceKey);
    return candidates.find((e) => e.seat === preferredSeat) ?? candidates.sort((a, b) => b.order - a.order)[0];
  }
}
