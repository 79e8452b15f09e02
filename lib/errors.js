// Errors of the node library and the CLI: every failure, whatever raised it (bad input, the filesystem,
// the wasm core's status, a wasm trap or out-of-memory), becomes one {code, message} whose message is
// one line naming the file. The CLI prints it and exits 2; a batch or queue job records it as ok: false.
import { ChairfitError } from '../wasm/js/chairfit.js';

export { ChairfitError };

/** A ChairfitError for input the library refuses before the core sees it. */
export function inputError(code, message) {
  return new ChairfitError(code, message);
}

// Filesystem error codes -> the words a user reads.
const FS_WORDS = {
  ENOENT: 'no such file',
  EACCES: 'permission denied',
  EPERM: 'permission denied',
  EISDIR: 'is a directory, not a file',
  ENOTDIR: 'a part of the path is not a directory',
  ELOOP: 'too many symbolic links',
  ENAMETOOLONG: 'the path is too long',
  EMFILE: 'too many open files',
  EIO: 'input/output error reading it',
  ENOMEM: 'out of memory reading it',
};

/** True for the errors a wasm instance does not survive (after them it must be replaced). */
export function isCoreFailure(err) {
  return err instanceof WebAssembly.RuntimeError || /^Aborted\(|Cannot enlarge memory|OOM/.test(String(err?.message ?? ''));
}

/** Strips the core wrapper's "chairfit <component>: " prefix; the CLI adds its own "chairfit: ". */
export function oneLine(message) {
  return String(message ?? '').replace(/^chairfit [a-z]+: /, '').split('\n')[0].trim();
}

/**
 * {code, message} for any error raised while working on `file` (a path, or a list of the paths involved:
 * [chair, avatar]); the message always names one of them.
 */
export function describeError(err, file = null) {
  const names = (Array.isArray(file) ? file : [file]).filter(Boolean);
  const named = (m) => (names.length && !names.some((n) => m.includes(n)) ? `${names.join(' with ')}: ${m}` : m);
  if (err instanceof ChairfitError) return { code: err.code, message: named(oneLine(err.message)) };
  if (err && typeof err.code === 'string' && /^E[A-Z]+$/.test(err.code)) {
    const where = err.path ?? (names.length ? names.join(' with ') : null);
    const words = FS_WORDS[err.code] ?? `cannot read it (${err.code})`;
    return { code: err.code === 'ENOENT' ? 'file-not-found' : 'file-error', message: where ? `${where}: ${words}` : words };
  }
  const m = String(err?.message ?? err);
  if (/OOM|Cannot enlarge memory|out of memory|Array buffer allocation failed/i.test(m) || err instanceof RangeError && /alloc|memory|length/i.test(m))
    return { code: 'out-of-memory', message: named('ran out of memory (the core is limited to 2 GB): the model is too large or too detailed') };
  if (err instanceof WebAssembly.RuntimeError || /^Aborted\(/.test(m))
    return { code: 'core-failure', message: named(`the core failed on this input (${m.split('\n')[0]})`) };
  return { code: 'internal', message: named(m.split('\n')[0]) };
}
