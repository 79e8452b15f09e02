// Writes the demo catalogue (public/catalogue/) with the project's own chair generator: one GLB per
// chair kind plus a few variants, a PNG thumbnail of each (the core's analysis of that GLB drawn by
// scripts/thumbnails.mjs: parts coloured as in the app, the same bytes on every run), and index.json listing
// them with their design and expected parameters. No copied models: everything here is generated.
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT } from './lib.mjs';
import { loadChairfitNode } from '../wasm/js/node.js';
import { chairThumbnail } from './thumbnails.mjs';

const OUT = join(ROOT, 'public', 'catalogue');

// id, display name, kind, overrides of the kind's default design, and whether the file carries part
// labels. Half are written as most shop models are (one merged, unlabelled mesh) so that the demo also
// shows the automatic segmentation.
export const CATALOGUE = [
  ['office', 'Office chair', 'office', {}, true],
  ['dining', 'Dining chair', 'dining', {}, false],
  ['armchair', 'Armchair', 'armchair', {}, true],
  ['lounge', 'Lounge chair', 'lounge', {}, false],
  ['stool', 'Kitchen stool', 'stool', {}, false],
  ['bench', 'Garden bench', 'bench', {}, true],
  ['sofa2', 'Two-seat sofa', 'sofa2', {}, true],
  ['sofa3', 'Three-seat sofa', 'sofa3', {}, false],
  ['chaise', 'Chaise longue', 'chaise', {}, true],
  ['child', "Child's chair", 'child', {}, false],
];

const core = await loadChairfitNode();
mkdirSync(OUT, { recursive: true });
const chairs = [];
for (const [id, name, kind, overrides, labelled] of CATALOGUE) {
  const design = { ...core.defaultChairDesign(kind), ...overrides };
  const { glb, expected, triangles } = core.generateChair(design, { labelled });
  writeFileSync(join(OUT, `${id}.glb`), glb);
  const { report, mesh } = core.analyseChair(glb, `${id}.glb`);
  writeFileSync(join(OUT, `${id}.png`), chairThumbnail(mesh, report.forward));
  chairs.push({ id, name, kind, file: `catalogue/${id}.glb`, thumbnail: `catalogue/${id}.png`, labelled, triangles, design, expected });
}
writeFileSync(join(OUT, 'index.json'), JSON.stringify({ generator: core.version(), chairs }, null, 1));
console.log(`catalogue: ${chairs.length} chairs in ${OUT}`);
