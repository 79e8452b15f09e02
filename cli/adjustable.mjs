// The adjustable-seat flag of `fit` and `accommodate`: --seat-height-range-cm LO-HI, in centimetres as a
// product states it, passed on in metres.
import { UsageError } from './args.mjs';

export const SEAT_HEIGHT_RANGE_OPTION = {
  'seat-height-range-cm': { type: 'string', value: 'LO-HI', help: 'an adjustable seat (e.g. 42-53): rated at the setting best for the body' },
};

/** [lo, hi] in metres from --seat-height-range-cm, or null when not given. */
export function seatHeightRangeFrom(values, command) {
  const text = values['seat-height-range-cm'];
  if (text === undefined) return null;
  const m = /^\s*(\d+(?:\.\d+)?)\s*-\s*(\d+(?:\.\d+)?)\s*$/.exec(text);
  const lo = m ? Number(m[1]) : NaN, hi = m ? Number(m[2]) : NaN;
  if (!m || !(lo > 0) || !(hi >= lo) || hi > 150)
    throw new UsageError(`${command}: --seat-height-range-cm must be LOW-HIGH in centimetres (e.g. 42-53), not '${text}'`);
  return [lo / 100, hi / 100];
}
