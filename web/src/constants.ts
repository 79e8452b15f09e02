// Shared constants of the web app: part colours, viewer look, number formats.
import type { DesignParameters, PartName } from '../../wasm/js/chairfit.js';

/** Part codes in mesh.parts, in the order of PART_NAMES (wasm/js/chairfit.js). */
export const PART_CODES: readonly PartName[] = ['unknown', 'seat', 'back', 'arm', 'headrest', 'footrest', 'other'];

/** The four groups the legend shows, plus "unknown" for unlabelled triangles. */
export type PartGroup = 'seat' | 'back' | 'arm' | 'other' | 'unknown';

/** Which legend group each part code is drawn as: headrest like back, footrest like other. */
export const PART_GROUP: Record<PartName, PartGroup> = {
  unknown: 'unknown',
  seat: 'seat',
  back: 'back',
  arm: 'arm',
  headrest: 'back',
  footrest: 'other',
  other: 'other',
};

/**
 * Group colours (sRGB). Based on the Okabe-Ito palette, which stays distinguishable for the common
 * colour-vision deficiencies; legs and frame get a neutral slate so the seat and back stand out.
 */
export const GROUP_COLOURS: Record<PartGroup, string> = {
  seat: '#e69f00',
  back: '#0072b2',
  arm: '#009e73',
  other: '#5d6675',
  unknown: '#cbc5b8',
};

/** Legend text for each group, in display order. */
export const GROUP_LABELS: readonly { group: PartGroup; label: string }[] = [
  { group: 'seat', label: 'Seat' },
  { group: 'back', label: 'Back and headrest' },
  { group: 'arm', label: 'Armrests' },
  { group: 'other', label: 'Legs, base, footrest, frame' },
  { group: 'unknown', label: 'Not recognised' },
];

/** The clay the bodies are drawn in (preview and seated); the e2e test counts its pixels. */
export const BODY_COLOUR = '#c8a58c';

/** The viewer's clear colour (sRGB); the e2e test counts canvas pixels that differ from it. */
export const CLEAR_COLOUR = '#eef1f5';
export const GRID_MINOR_COLOUR = '#d5dae2';
export const GRID_MAJOR_COLOUR = '#9aa3b1';
/** Floor grid: 10 cm squares with a darker line every metre, this many metres across. */
export const GRID_SIZE_M = 4;

/** Camera: field of view, and the view direction as angles from the chair's front (towards its left) and above. */
export const CAMERA_FOV_DEG = 35;
export const VIEW_AZIMUTH_DEG = 40;
export const VIEW_ELEVATION_DEG = 22;

/** The live body preview waits this long after the last keystroke before building. */
export const BODY_DEBOUNCE_MS = 150;
/** Designer mode: the chair is made again and the fit rerun this long after the last slider move. */
export const DESIGN_DEBOUNCE_MS = 300;
/** How many designs "Suggest" tries (the design search's budget): about 5 s for one body in wasm. */
export const SUGGEST_EVALUATIONS = 12;
/** The most bodies the design search takes at once (the core's limit). */
export const SUGGEST_MAX_BODIES = 8;

/** The MakeHuman body pack (made at setup by tools/build_body_pack.py), relative to the page. */
export const BODY_PACK_URL = 'data/body-pack.bin';

/** Largest file the app reads (the core refuses bigger ones anyway: LoadLimits.maxFileBytes). */
export const MAX_FILE_BYTES = 512 * 1024 * 1024;

type ParamKey = keyof DesignParameters;

/** The design parameters in display order, with plain labels and a short hint. */
export const PARAMETER_ROWS: readonly { key: ParamKey; label: string; hint: string; unit: 'cm' | 'deg' }[] = [
  { key: 'seatHeight_m', label: 'Seat height', hint: 'floor to the front of the seat', unit: 'cm' },
  { key: 'seatWidth_m', label: 'Seat width', hint: 'widest part, or between the armrests', unit: 'cm' },
  { key: 'seatDepth_m', label: 'Seat depth', hint: 'front edge to the backrest', unit: 'cm' },
  { key: 'seatAngle_deg', label: 'Seat tilt', hint: 'positive when the front is higher', unit: 'deg' },
  { key: 'seatToBackAngle_deg', label: 'Seat-to-back angle', hint: '90° is upright, more is reclined', unit: 'deg' },
  { key: 'backrestTop_m', label: 'Backrest top', hint: 'above the back of the seat', unit: 'cm' },
  { key: 'lumbarHeight_m', label: 'Lumbar support', hint: 'height above the back of the seat', unit: 'cm' },
  { key: 'armrestHeight_m', label: 'Armrest height', hint: 'above the back of the seat', unit: 'cm' },
];

/** Where the part labels came from, in plain words. */
export const LABEL_SOURCES: Record<string, string> = {
  extras: 'part labels stored in the file',
  OMI_seat: 'the file’s OMI_seat seat markers',
  names: 'the names of the parts in the file',
  auto: 'automatic recognition of the shape',
};

/** Formats metres as centimetres with one decimal, or "none". */
export function formatCm(metres: number | null | undefined): string {
  if (metres === null || metres === undefined || !Number.isFinite(metres)) return 'none';
  return `${(metres * 100).toFixed(1)} cm`;
}

/** Formats degrees with one decimal, or "none". */
export function formatDeg(deg: number | null | undefined): string {
  if (deg === null || deg === undefined || !Number.isFinite(deg)) return 'none';
  return `${deg.toFixed(1)}°`;
}
