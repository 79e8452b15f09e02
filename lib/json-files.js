// Small JSON inputs (rankings, poses, family and body lists): read whole, refused with one line naming the
// file when missing, unreadable, too large or not JSON.
import { readFileLimited } from './files.js';
import { inputError } from './errors.js';

const MAX_JSON_BYTES = 64 * 1024 * 1024;

/** The parsed JSON of `path`; errors read "<what>: <path>: <problem>". */
export function readJsonFile(path, what, notJson = 'not JSON') {
  let bytes;
  try {
    bytes = readFileLimited(path, path, MAX_JSON_BYTES);
  } catch (e) {
    throw inputError(e.code, `${what}: ${e.message}`);
  }
  try {
    return JSON.parse(new TextDecoder().decode(bytes));
  } catch {
    throw inputError('invalid-input', `${what}: ${path}: ${notJson}`);
  }
}
