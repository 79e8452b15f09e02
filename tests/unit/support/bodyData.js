// The body data from disk for tests that hand it to the worker handlers themselves (the TS tests have
// no node types, so the file reading lives here).
import { readFileSync } from 'node:fs';
import { BODY_CALIBRATION_URL, BODY_PACK_URL } from '../../../wasm/js/node.js';

/** @returns {{pack: Uint8Array, calibration: string}} */
export function readBodyData() {
  return { pack: new Uint8Array(readFileSync(BODY_PACK_URL)), calibration: readFileSync(BODY_CALIBRATION_URL, 'utf8') };
}
