// Writes the demo catalogue (public/catalogue/) with the project's own chair generator: one GLB per
// chair kind plus a few variants, a PNG thumbnail of each (the core's analysis of that GLB drawn by
// scripts/thumbnails.mjs: parts coloured as in the app, the same bytes on every run), and index.json listing
// them with their design and expected parameters. No copied models: everything here is generated.
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { NodeIO } from '@gltf-transform/core';
import { KHRMaterialsVariants } from '@gltf-transform/extensions';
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

// A product file as shops publish them: the armchair in four colourways (KHR_materials_variants), for the
// example pages and the embed's variant attribute. Each variant names a seat material the core knows
// (felt, wool, velvet, leather); the geometry is the generated armchair's.
export const COLOURWAYS = [
  ['Slate felt', 'felt', [0.32, 0.38, 0.48], [0.22, 0.24, 0.3]],
  ['Ochre wool', 'wool', [0.72, 0.5, 0.16], [0.55, 0.36, 0.1]],
  ['Forest velvet', 'velvet', [0.12, 0.33, 0.22], [0.08, 0.22, 0.15]],
  ['Tan leather', 'leather', [0.55, 0.33, 0.18], [0.42, 0.24, 0.12]],
];
const io = new NodeIO().registerExtensions([KHRMaterialsVariants]);
const doc = await io.readBinary(new Uint8Array(readFileSync(join(OUT, 'armchair.glb'))));
const variantsExt = doc.createExtension(KHRMaterialsVariants);
const variantMaterials = COLOURWAYS.map(([name, material, frame, cushion]) => ({
  variant: variantsExt.createVariant(name),
  frame: doc.createMaterial(material).setBaseColorFactor([...frame, 1]).setRoughnessFactor(material === 'leather' ? 0.45 : 0.9).setMetallicFactor(0),
  cushion: doc.createMaterial(`${material}-cushion`).setBaseColorFactor([...cushion, 1]).setRoughnessFactor(material === 'leather' ? 0.5 : 0.95).setMetallicFactor(0),
}));
for (const mesh of doc.getRoot().listMeshes()) {
  for (const prim of mesh.listPrimitives()) {
    const own = prim.getMaterial()?.getName();
    if (own !== 'fabric' && own !== 'medium-foam') continue;
    const list = variantsExt.createMappingList();
    for (const v of variantMaterials) list.addMapping(variantsExt.createMapping().setMaterial(own === 'fabric' ? v.frame : v.cushion).addVariant(v.variant));
    prim.setExtension('KHR_materials_variants', list);
  }
}
mkdirSync(join(OUT, 'products'), { recursive: true });
writeFileSync(join(OUT, 'products', 'armchair-colours.glb'), await io.writeBinary(doc));
console.log(`catalogue: armchair-colours.glb with ${COLOURWAYS.length} variants`);
console.log(`catalogue: ${chairs.length} chairs in ${OUT}`);
