// Draco- and meshopt-compressed copies of a GLB, made at test time with glTF Transform and the encoders
// of draco3dgltf and meshoptimizer (never committed), and broken ones. Used by the vitest tests and the
// browser e2e test.
import { WebIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS, KHRDracoMeshCompression, EXTMeshoptCompression } from '@gltf-transform/extensions';
import draco3d from 'draco3dgltf';
import { MeshoptEncoder } from 'meshoptimizer/encoder';
import { unpackGlb, packGlb } from './glb.js';

let io = null;
async function encoderIO() {
  if (!io) {
    io = (async () => {
      await MeshoptEncoder.ready;
      return new WebIO().registerExtensions(ALL_EXTENSIONS).registerDependencies({
        'draco3d.encoder': await draco3d.createEncoderModule(),
        'meshopt.encoder': MeshoptEncoder,
      });
    })();
  }
  return io;
}

/**
 * `glb` with its geometry compressed: kind 'draco' (KHR_draco_mesh_compression, default quantisation:
 * 14-bit positions), 'meshopt' (EXT_meshopt_compression, lossless) or 'meshopt-filter' (with meshopt's
 * lossy filters). The extension is marked required, as exporters do.
 */
export async function compressGlb(glb, kind) {
  const writer = await encoderIO();
  const doc = await writer.readBinary(new Uint8Array(glb));
  if (kind === 'draco') doc.createExtension(KHRDracoMeshCompression).setRequired(true);
  else if (kind === 'meshopt' || kind === 'meshopt-filter')
    doc.createExtension(EXTMeshoptCompression).setRequired(true).setEncoderOptions({ method: kind === 'meshopt' ? 'quantize' : 'filter' });
  else throw new Error(`compressGlb: unknown kind '${kind}'`);
  return writer.writeBinary(doc);
}

/** A Draco GLB with the compressed data of its first primitive scrambled after the Draco header. */
export function corruptDraco(dracoGlb) {
  const { json, bin } = unpackGlb(dracoGlb);
  const ext = json.meshes[0].primitives[0].extensions.KHR_draco_mesh_compression;
  const bv = json.bufferViews[ext.bufferView];
  const out = bin.slice();
  for (let i = 16, x = 1; i < bv.byteLength; ++i) {
    x = (x * 1103515245 + 12345) >>> 0;
    out[(bv.byteOffset || 0) + i] = x >>> 24;
  }
  return packGlb(json, out);
}

/** A GLB as a .gltf (JSON bytes) naming `binName` for its buffer, and the .bin bytes. */
export function glbToGltf(glb, binName) {
  const { json, bin } = unpackGlb(glb);
  json.buffers[0].uri = binName;
  return { gltf: new TextEncoder().encode(JSON.stringify(json)), bin };
}
