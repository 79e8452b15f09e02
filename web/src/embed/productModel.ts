// A product's chair as the shop made it: the glTF file drawn through three.js GLTFLoader with its own
// materials and textures (KHR_texture_transform, EXT_mesh_gpu_instancing and the other extensions the
// loader reads), and its KHR_materials_variants colourways. Every file the loader would fetch (the .gltf's
// buffers and images) was fetched before by pageFiles.ts under the page's origin rule; the loader gets
// them as blob: URLs and nothing else (an address it was not given fails instead of being requested).
// Draco- and meshopt-compressed files are made plain first by the same decoders the worker uses.
import * as THREE from 'three';
import { GLTFLoader, type GLTF, type GLTFParser } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { decompressGltf, needsDecompression } from '../../../wasm/js/decompress.js';
import { browserDecoders } from '../decoders';
import type { ModelFile } from '../modelFiles';

/** A product file with what the drawing needs besides the buffers: the images a .gltf names. */
export interface ProductFile extends ModelFile {
  /** image URI as written in the .gltf -> bytes */
  images: Record<string, Uint8Array>;
}

/** One variant mapping of a primitive (KHR_materials_variants): the material to use for these variants. */
interface VariantMapping {
  material: number;
  variants: number[];
}

/** The variants' names a glTF JSON lists (KHR_materials_variants), in file order. */
export function variantNamesOf(json: unknown): string[] {
  const ext = (json as { extensions?: { KHR_materials_variants?: { variants?: unknown } } } | null)?.extensions?.KHR_materials_variants;
  if (!ext || !Array.isArray(ext.variants)) return [];
  return ext.variants.map((v, i) => (typeof (v as { name?: unknown })?.name === 'string' ? (v as { name: string }).name : `Variant ${i + 1}`));
}

/**
 * The variant index `wanted` names: its name (exact, then ignoring case), or its 0-based index written as a
 * number; -1 for none (null or empty asks for the file's own materials), -2 when nothing matches.
 */
export function variantIndex(names: readonly string[], wanted: string | null): number {
  const w = (wanted ?? '').trim();
  if (!w) return -1;
  const exact = names.indexOf(w);
  if (exact >= 0) return exact;
  const folded = names.findIndex((n) => n.toLowerCase() === w.toLowerCase());
  if (folded >= 0) return folded;
  if (/^\d+$/.test(w) && Number(w) < names.length) return Number(w);
  return -2;
}

/** Everything a material holds on the GPU: its textures (an ImageBitmap is closed: it is not collected otherwise). */
export function disposeMaterial(material: THREE.Material): void {
  for (const value of Object.values(material)) {
    if (value instanceof THREE.Texture) {
      value.dispose();
      const image = value.image as { close?: () => void } | null;
      if (typeof ImageBitmap !== 'undefined' && image instanceof ImageBitmap) image.close?.();
    }
  }
  material.dispose();
}

export class ProductModel {
  /** the product's scene (the file's default scene), to add under a view's scale group */
  readonly root: THREE.Group;
  /** the variants the file offers, by name */
  readonly variants: readonly string[];
  /** the variant drawn now (-1: the file's own materials) */
  private current = -1;
  private readonly materials = new Set<THREE.Material>();

  private constructor(gltf: GLTF, private readonly parser: GLTFParser) {
    this.root = gltf.scene;
    this.variants = variantNamesOf(parser.json);
    this.root.traverse((o) => {
      const mesh = o as THREE.Mesh;
      if (!mesh.isMesh) return;
      mesh.userData.ownMaterial = mesh.material;
      for (const m of Array.isArray(mesh.material) ? mesh.material : [mesh.material]) this.materials.add(m);
    });
  }

  /** Reads a product file (GLB or .gltf with its buffers and images). Rejects with the loader's reason. */
  static async load(file: ProductFile): Promise<ProductModel> {
    let bytes = file.bytes;
    let resources: Record<string, Uint8Array> = { ...file.externals, ...file.images };
    if (needsDecompression(bytes)) {
      bytes = await decompressGltf(bytes, resources, { ...browserDecoders, fileName: file.fileName, component: 'view' });
      resources = {};
    }
    const urls = new Map<string, string>();
    for (const [uri, data] of Object.entries(resources)) urls.set(uri, URL.createObjectURL(new Blob([data as Uint8Array<ArrayBuffer>])));
    const manager = new THREE.LoadingManager();
    // data: and blob: URIs the file carries itself are read as they are; any other address only from what
    // was fetched under the page's rule ("data:," makes a load that was not given fail, unrequested).
    manager.setURLModifier((url) => (url.startsWith('data:') || url.startsWith('blob:') ? url : urls.get(url) ?? urls.get(decodeURI(url)) ?? 'data:,'));
    const loader = new GLTFLoader(manager);
    try {
      const isGlb = bytes.length >= 4 && bytes[0] === 0x67 && bytes[1] === 0x6c && bytes[2] === 0x54 && bytes[3] === 0x46;
      const data = isGlb ? (bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer) : new TextDecoder().decode(bytes);
      const gltf = await loader.parseAsync(data, '');
      return new ProductModel(gltf, gltf.parser);
    } finally {
      for (const url of urls.values()) URL.revokeObjectURL(url);
    }
  }

  /** The variant shown: its index, or -1 for the file's own materials. */
  get variantShown(): number {
    return this.current;
  }

  /**
   * Draws variant `index` (-1: the file's own materials): each primitive takes the material its mapping
   * names for that variant, or its own when none does.
   */
  async applyVariant(index: number): Promise<void> {
    const meshes: THREE.Mesh[] = [];
    this.root.traverse((o) => { if ((o as THREE.Mesh).isMesh) meshes.push(o as THREE.Mesh); });
    await Promise.all(meshes.map(async (mesh) => {
      const own = mesh.userData.ownMaterial as THREE.Material | THREE.Material[];
      const mappings = (mesh.userData.gltfExtensions?.KHR_materials_variants?.mappings ?? []) as VariantMapping[];
      const mapping = index >= 0 ? mappings.find((m) => Array.isArray(m.variants) && m.variants.includes(index)) : undefined;
      if (!mapping) { mesh.material = own; return; }
      const material = (await this.parser.getDependency('material', mapping.material)) as THREE.Material;
      this.materials.add(material);
      mesh.material = material;
      // The loader derives per-mesh copies (vertex colours, flat shading, skinning); the variant's needs the same.
      this.parser.assignFinalMaterial(mesh);
      for (const m of Array.isArray(mesh.material) ? mesh.material : [mesh.material]) this.materials.add(m);
    }));
    this.current = index;
  }

  /** Frees the geometries, every material made (the variants' too) and their textures. */
  dispose(): void {
    this.root.traverse((o) => {
      const mesh = o as THREE.Mesh;
      if (mesh.geometry) mesh.geometry.dispose();
      if ((o as THREE.InstancedMesh).isInstancedMesh) (o as THREE.InstancedMesh).dispose();
    });
    for (const m of this.materials) disposeMaterial(m);
    this.materials.clear();
  }
}
