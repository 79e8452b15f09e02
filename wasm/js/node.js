// Loads the chairfit core in node (CLI, vitest, benchmarks): node cannot fetch file: URLs, so the wasm
// bytes are read from disk and handed over (TOOLCHAIN.md sec 6).
import { readFileSync } from 'node:fs';
import { loadChairfit } from './chairfit.js';

export const WASM_URL = new URL('../dist/chairfit_core.wasm', import.meta.url);

/** moduleOptions are emscripten's (e.g. printErr, to keep the module's own messages off stderr). */
export function loadChairfitNode(moduleOptions = {}) {
  return loadChairfit({ ...moduleOptions, wasmBinary: readFileSync(WASM_URL) });
}

export const BODY_PACK_URL = new URL('../../public/data/body-pack.bin', import.meta.url);
export const BODY_CALIBRATION_URL = new URL('../../data/body-calibration.json', import.meta.url);

/** The core with the body data loaded (for buildBody). */
export async function loadChairfitWithBodies(moduleOptions = {}) {
  const core = await loadChairfitNode(moduleOptions);
  core.loadBodyData(readFileSync(BODY_PACK_URL), readFileSync(BODY_CALIBRATION_URL, 'utf8'));
  return core;
}

export * from './chairfit.js';
