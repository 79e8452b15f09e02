// The worker's `variant` field (protocol ChairScaleChoice): a KHR_materials_variants variant, by name (any
// case) or 0-based index, whose materials the core reads: the chair report names it and the seat material
// its name says ("leather": upholstery), and the fit deforms the seat in that material. An unknown variant
// is an error reply listing the file's variants; isWorkerRequest refuses a variant that is not a string.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadChairfitNode } from '../../wasm/js/node.js';
import { readBodyData } from './support/bodyData.js';
import type { Chairfit } from '../../wasm/js/chairfit.js';
import { handleAnalyseChair, handleFitChair, handleLoadBodyData } from '../../web/src/workerHandlers';
import { isWorkerRequest, type AnalyseChairRequest } from '../../web/src/protocol';
import { unpackGlb, packGlb } from './support/glb.js';
import { variantOptionFrom } from '../../cli/common.mjs';

let core: Chairfit;
let product: Uint8Array;

// The generated dining chair with every primitive mapped to "Tan leather" in the variant of that name and
// to its own material in "Natural".
beforeAll(async () => {
  core = await loadChairfitNode();
  const dining = core.generateChair(core.defaultChairDesign('dining'), { labelled: false });
  const { json, bin } = unpackGlb(dining.glb);
  json.materials = json.materials ?? [];
  json.materials.push({ name: 'Tan leather' });
  const leather = json.materials.length - 1;
  for (const mesh of json.meshes)
    for (const prim of mesh.primitives) prim.extensions = { ...prim.extensions, KHR_materials_variants: { mappings: [{ material: leather, variants: [1] }] } };
  json.extensions = { ...json.extensions, KHR_materials_variants: { variants: [{ name: 'Natural' }, { name: 'Tan leather' }] } };
  json.extensionsUsed = [...(json.extensionsUsed ?? []), 'KHR_materials_variants'];
  product = packGlb(json, bin);
  const { pack, calibration } = readBodyData();
  handleLoadBodyData(core, { type: 'loadBodyData', id: 0, pack, calibration });
});

const analyse = (extra: Partial<AnalyseChairRequest>): AnalyseChairRequest =>
  ({ type: 'analyseChair', id: 1, bytes: product.slice(), fileName: 'product.glb', externals: {}, ...extra });

describe('variant in worker requests', () => {
  it('analyseChair with a variant: named in the report with the seat material it gives', () => {
    const m = handleAnalyseChair(core, analyse({ variant: 'tan LEATHER' })).message;
    if (m.type !== 'result' || m.request !== 'analyseChair') throw new Error(JSON.stringify(m));
    const report = m.report;
    expect(report.materialVariant).toBe('Tan leather');
    expect(report.materialVariants).toEqual(['Natural', 'Tan leather']);
    expect(report.seatMaterial).toMatchObject({ preset: 'upholstery', from: 'material', name: 'Tan leather', variant: 'Tan leather' });
  });

  it('analyseChair by index and without a variant', () => {
    const byIndex = handleAnalyseChair(core, analyse({ variant: '1' })).message;
    if (byIndex.type !== 'result' || byIndex.request !== 'analyseChair') throw new Error(JSON.stringify(byIndex));
    expect(byIndex.report.materialVariant).toBe('Tan leather');
    const own = handleAnalyseChair(core, analyse({})).message;
    if (own.type !== 'result' || own.request !== 'analyseChair') throw new Error(JSON.stringify(own));
    expect(own.report.materialVariant).toBeNull();
    expect(own.report.seatMaterial?.name).not.toBe('Tan leather');
  });

  it('an unknown variant: an error reply listing the variants', () => {
    const m = handleAnalyseChair(core, analyse({ variant: 'Crimson silk' })).message;
    expect(m.type).toBe('error');
    if (m.type === 'error') expect(m.message).toMatch(/'Crimson silk'.*0 'Natural', 1 'Tan leather'/);
  });

  it('fitChair with a variant: the seat deformed in the material it names', () => {
    const m = handleFitChair(core, {
      type: 'fitChair', id: 2, bytes: product.slice(), fileName: 'product.glb', externals: {},
      body: { params: { sex: 'female', stature_m: 1.629, mass_kg: 67.8 } }, variant: 'Tan leather',
    }).message;
    if (m.type !== 'result' || m.request !== 'fitChair') throw new Error(JSON.stringify(m).slice(0, 300));
    const report = m.report as unknown as Record<string, any>;
    expect(report.seatMaterial).toMatchObject({ preset: 'upholstery', from: 'material' });
    expect(report.pressure.material).toBe('upholstery');
  });

  it('the core\'s fitChair with a variant and a material (the CLI\'s --variant and --material): the material named wins', () => {
    const { report } = core.fitChair(product.slice(), 'product.glb', {}, { params: { sex: 'female', stature_m: 1.629, mass_kg: 67.8 } },
      { variant: 'Tan leather', material: 'firm-foam' }) as unknown as { report: Record<string, any> };
    expect(report.seatMaterial).toMatchObject({ preset: 'firm-foam', from: 'override', variant: 'Tan leather' });
    expect(report.pressure.material).toBe('firm-foam');
    expect(report.chair.seatMaterial).toMatchObject({ preset: 'upholstery', name: 'Tan leather' });
  });

  it('isWorkerRequest refuses a variant that is not a string', () => {
    expect(isWorkerRequest(analyse({ variant: 'Natural' }))).toBe(true);
    expect(isWorkerRequest({ ...analyse({}), variant: 3 })).toBe(false);
  });

  it('the CLI takes --variant NAME as the core option', () => {
    expect(variantOptionFrom({}, 'chair')).toEqual({});
    expect(variantOptionFrom({ variant: 'Tan leather' }, 'chair')).toEqual({ variant: 'Tan leather' });
    expect(() => variantOptionFrom({ variant: ' ' }, 'chair')).toThrow(/--variant/);
  });
});
