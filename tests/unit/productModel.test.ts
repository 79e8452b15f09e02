// The product's own file (web/src/embed/productModel.ts, pageFiles.ts): its KHR_materials_variants names
// and the variant an attribute names; the buffers and images a .gltf names beside it.
import { describe, expect, it } from 'vitest';
import { resourceUris } from '../../web/src/embed/pageFiles';
import { variantIndex, variantNamesOf } from '../../web/src/embed/productModel';

const text = (json: unknown): Uint8Array => new TextEncoder().encode(JSON.stringify(json));

describe('variants', () => {
  const json = { extensions: { KHR_materials_variants: { variants: [{ name: 'Slate felt' }, { name: 'Ochre wool' }, {}] } } };
  it('lists the variants by name (an unnamed one by its number)', () => {
    expect(variantNamesOf(json)).toEqual(['Slate felt', 'Ochre wool', 'Variant 3']);
    expect(variantNamesOf({})).toEqual([]);
    expect(variantNamesOf(null)).toEqual([]);
  });
  it('finds the variant an attribute names: the name, the name in any case, or the 0-based number', () => {
    const names = variantNamesOf(json);
    expect(variantIndex(names, 'Ochre wool')).toBe(1);
    expect(variantIndex(names, 'ochre WOOL')).toBe(1);
    expect(variantIndex(names, '2')).toBe(2);
    expect(variantIndex(names, null)).toBe(-1);
    expect(variantIndex(names, ' ')).toBe(-1);
    expect(variantIndex(names, 'Red leather')).toBe(-2);
    expect(variantIndex(names, '3')).toBe(-2);
  });
});

describe('resourceUris', () => {
  it('lists the buffer and image files a .gltf names (once each), not data: URIs', () => {
    const gltf = text({
      buffers: [{ uri: 'chair.bin' }, { uri: 'data:application/octet-stream;base64,AAAA' }, { uri: 'chair.bin' }],
      images: [{ uri: 'tex/wood.png' }, { bufferView: 3 }, { uri: 'data:image/png;base64,AA' }],
    });
    expect(resourceUris(gltf)).toEqual({ buffers: ['chair.bin'], images: ['tex/wood.png'] });
  });
  it('lists none for a GLB or text that does not parse (the core says what is wrong)', () => {
    expect(resourceUris(new Uint8Array([0x67, 0x6c, 0x54, 0x46, 2, 0, 0, 0]))).toEqual({ buffers: [], images: [] });
    expect(resourceUris(new TextEncoder().encode('{ not json'))).toEqual({ buffers: [], images: [] });
  });
});
