// Reproducible junk files for the malformed-file checks. Random bytes from node:crypto made the checks
// flaky: about one run in 250 the bytes began with "{" (or whitespace and "{"), so the core read them as
// glTF text and gave a different (right) message. A seeded generator gives the same bytes every run.

/** `size` bytes from a seeded xorshift32 stream; the first byte is 0x00, so no reader takes them for text. */
export function junkBytes(size, seed = 0x9e3779b9) {
  const out = Buffer.alloc(size);
  let x = seed >>> 0 || 1;
  for (let i = 0; i < size; i++) {
    x ^= x << 13; x >>>= 0;
    x ^= x >>> 17;
    x ^= x << 5; x >>>= 0;
    out[i] = x & 0xff;
  }
  out[0] = 0x00;
  return out;
}
