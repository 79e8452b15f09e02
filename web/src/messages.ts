// The core's error messages as sentences for the page: the component prefix dropped, a capital and a full
// stop, and for avatar files a plain explanation of the usual problems and what to do.

/** `err`'s message without the core's "chairfit <component>: <file>: " prefix, as a sentence. */
export function readableMessage(err: unknown, fileName: string): string {
  let m = err instanceof Error ? err.message : String(err);
  const prefixes = ['chair', 'avatar', 'body', 'generator', 'fit'].flatMap((c) => [`chairfit ${c}: ${fileName}: `, `chairfit ${c}: `]);
  for (const prefix of [...prefixes, `${fileName}: `]) {
    if (fileName === '' && prefix.includes(': : ')) continue;
    if (m.startsWith(prefix)) { m = m.slice(prefix.length); break; }
  }
  return sentence(m);
}

export function sentence(text: string): string {
  let m = text.trim() || 'unknown error';
  m = m.charAt(0).toUpperCase() + m.slice(1);
  return /[.!?]$/.test(m) ? m : `${m}.`;
}

export interface AvatarProblem {
  /** one line: "broken.glb is not a file chairfit can read" */
  title: string;
  /** what is wrong and what to do */
  detail: string;
  /** the file is fine but chairfit needs the person's height to scale it */
  needsStature: boolean;
}

/** Explains why an avatar file was refused (the message of importAvatar's error). */
export function avatarProblem(err: unknown, fileName: string): AvatarProblem {
  const core = readableMessage(err, fileName);
  const m = core.toLowerCase();
  const ext = (fileName.split('.').pop() ?? '').toLowerCase();
  const make = (title: string, detail: string, needsStature = false): AvatarProblem => ({ title, detail, needsStature });
  if (/normalised to height 1/.test(m)) {
    return make(`${fileName} needs your height`, 'This scan is scaled to a height of 1, so chairfit cannot tell how tall the person is. Enter the height of the person in the scan.', true);
  }
  if (/cannot tell the units/.test(m) || /give stature/.test(m)) {
    return make(`${fileName} needs your height`, 'chairfit cannot tell which units this scan is in. Enter the height of the person in the scan to scale it.', true);
  }
  // A file that does not start like glTF or PLY is read as OBJ text, so junk named .glb or .ply gets the
  // OBJ reader's complaint: say what the file is not, rather than quote it.
  // Bytes that start with "{" are read as glTF text; when that text does not parse, the file is damaged
  // (or is not glTF at all): say so in the same plain words.
  const unreadable = (why: string) => make(`${fileName} is not a file chairfit can read`, `${why} Export the avatar again (GLB, OBJ or PLY) and try once more.`);
  if (/^obj: /.test(m) && ext !== 'obj') return unreadable('It does not start like a GLB, glTF, OBJ or PLY file: it may be damaged or have the wrong extension.');
  if (/^bad json: /.test(m)) return unreadable('It starts like glTF text, but the text does not parse: the file may be damaged or cut short.');
  if (/two people/.test(m)) return make(`${fileName} holds more than one person`, 'Use a file with one person in it.');
  if (/lying down/.test(m)) return make(`The person in ${fileName} is lying down`, 'Use a file of a person standing (T, A or arms-down pose).');
  if (/standing person|humanoid|no two legs|legs/.test(m)) {
    return make(`${fileName} does not look like a person standing`, `${core} chairfit needs one person standing upright, such as a rigged avatar or a body scan (not a chair or another object).`);
  }
  if (/no triangles|no vertices|too few triangles/.test(m)) return make(`${fileName} has no usable surface`, `${core} Use a file with the body's triangles (a mesh, not points or lines).`);
  if (/too large|more than \d+/.test(m)) return make(`${fileName} is too large`, `${core} Simplify the mesh (fewer triangles) and try again.`);
  return make(`Could not read ${fileName}`, core);
}

export interface FitProblem {
  /** what failed: the chair, the avatar file, the body's numbers, the worker, or something else */
  kind: 'chair' | 'avatar' | 'body' | 'stopped' | 'other';
  /** one line: "No seat found on Office chair" */
  title: string;
  /** what is wrong and what to do */
  detail: string;
}

/**
 * Explains why a fit failed (the message of fitChair's error: "chairfit fit: <file>: <problem>" for the
 * chair or the avatar file, or the body model's words). `chairFile` is the chair's file name and
 * `chairTitle` its name on the page; `avatarFile` the avatar's file name when the body came from a file.
 */
export function fitProblem(err: unknown, chairFile: string, chairTitle: string, avatarFile: string | null): FitProblem {
  const raw = err instanceof Error ? err.message : String(err);
  const code = typeof err === 'object' && err !== null && typeof (err as { code?: unknown }).code === 'string' ? (err as { code: string }).code : '';
  const make = (kind: FitProblem['kind'], title: string, detail: string): FitProblem => ({ kind, title, detail });
  if (code === 'worker-failed' || code === 'core-load-failed') {
    return make('stopped', 'The fit stopped', `${readableMessage(err, '')} Press Try it to run it again; if it keeps failing, reload the page.`);
  }
  if (avatarFile && (raw.startsWith(`chairfit fit: ${avatarFile}: `) || raw.startsWith(`chairfit avatar: ${avatarFile}: `))) {
    const p = avatarProblem(new Error(raw.replace(/^chairfit fit: /, 'chairfit avatar: ')), avatarFile);
    return make('avatar', p.title, `${p.detail} Use the body from your numbers, or export the avatar again and choose it under “Your body”.`);
  }
  const chairMsg = raw.startsWith(`chairfit fit: ${chairFile}: `) || raw.startsWith(`chairfit chair: ${chairFile}: `);
  const readable = readableMessage(err, chairMsg ? chairFile : avatarFile ?? '');
  if (code === 'no-seat') {
    return make('chair', `No seat found on ${chairTitle}`, `${readable} chairfit needs a surface a person fits on (at least 12 × 12 cm). Pick another chair, or label the seat in the file (a part named “Seat”).`);
  }
  if (/seat \d+ does not exist/.test(raw)) return make('chair', `${chairTitle} has no such seat`, `${readable} Choose one of its seats and try again.`);
  if (chairMsg) return make('chair', `Could not fit ${chairTitle}`, `${readable} Pick another chair, or open the file again.`);
  if (/body data is not loaded/.test(raw)) return make('body', 'The body model has not loaded', 'The body model’s data is missing in the worker. Reload the page and try again.');
  if (/stature|mass|BMI|\bage\b|\bsex\b|body:/.test(raw)) {
    return make('body', 'This body could not be made', `${readable} Check your numbers under “Your body”.`);
  }
  return make('other', 'The fit did not work', `${readable} Try it again, or pick another chair.`);
}

/** A fit's problem as one line, "Title. Detail" (a row of the family table, the ranking, the designer). */
export function fitProblemText(err: unknown, chair: { fileName: string; title: string }): string {
  const p = fitProblem(err, chair.fileName, chair.title, null);
  return `${p.title}. ${p.detail}`;
}
