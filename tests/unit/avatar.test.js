// A body from four numbers through the JS API (the CLI's `chairfit avatar` is tested in tests/cli).
import { describe, it, expect, beforeAll } from 'vitest';
import { loadChairfitWithBodies } from '../../wasm/js/node.js';

let core;
beforeAll(async () => { core = await loadChairfitWithBodies(); });

describe('buildBody', () => {
  it('meets the stature and writes a skinned GLB', () => {
    const { report, glb } = core.buildBody({ sex: 'female', stature_m: 1.525, mass_kg: 53 });
    expect(report.anthropometry.stature_m).toBeCloseTo(1.525, 3);
    expect(glb.length).toBeGreaterThan(100000);
  });
});
