// Freeing what a loaded glTF scene holds on the GPU, for the three views (the chair viewer, the body
// preview and the embed's view).
import * as THREE from 'three';

/** Disposes the geometry, materials (except `keep`, a view's shared material) and skeletons under `root`. */
export function disposeTree(root: THREE.Object3D, keep?: THREE.Material): void {
  root.traverse((o) => {
    const mesh = o as THREE.Mesh;
    if (mesh.geometry) mesh.geometry.dispose();
    const mats = mesh.material ? (Array.isArray(mesh.material) ? mesh.material : [mesh.material]) : [];
    for (const m of mats) if (m !== keep) m.dispose();
    const skinned = o as THREE.SkinnedMesh;
    if (skinned.isSkinnedMesh) skinned.skeleton.dispose();
  });
}
