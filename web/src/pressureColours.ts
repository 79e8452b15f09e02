// Pressure colour map (kPa -> colour), shared by the 3D overlay and the legend: the FitCard ramp
// (cividis-like, perceptually even and readable with colour-vision deficiencies), linear from 0 to the
// map's top value.
import * as THREE from 'three';

export const PRESSURE_RAMP = ['#00204c', '#31446b', '#666970', '#958f78', '#cbba69', '#ffe945'];
const ramp = PRESSURE_RAMP.map((c) => new THREE.Color(c));

/** The colour of `kPa` on a scale 0..top (below 0.5 kPa, "no contact": the neutral grey of unloaded surfaces). */
export function pressureColour(kPa: number, top: number, out = new THREE.Color()): THREE.Color {
  if (!(kPa > 0.5) || !(top > 0)) return out.set('#c9ced6');
  const t = Math.min(1, kPa / top) * (ramp.length - 1);
  const i = Math.min(ramp.length - 2, Math.floor(t));
  return out.copy(ramp[i]).lerp(ramp[i + 1], t - i);
}

/** A colour attribute for `values` (kPa per vertex). */
export function pressureColourAttribute(values: Float32Array, top: number): THREE.BufferAttribute {
  const colours = new Float32Array(values.length * 3);
  const c = new THREE.Color();
  for (let i = 0; i < values.length; i++) {
    pressureColour(values[i], top, c);
    colours[3 * i] = c.r;
    colours[3 * i + 1] = c.g;
    colours[3 * i + 2] = c.b;
  }
  return new THREE.BufferAttribute(colours, 3);
}

/** The colour map's top for a fit's pressure summary: the highest seat or back peak rounded up to 5 kPa. */
export function pressureScaleTop(p: { seatPeak_kPa: number; backPeak_kPa?: unknown }): number {
  return Math.max(5, Math.ceil(Math.max(p.seatPeak_kPa, Number(p.backPeak_kPa) || 0) / 5) * 5);
}
