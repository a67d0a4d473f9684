// Load a skinned .glb/.gltf with three.js's GLTFLoader (in node, no WebGL), play its first clip with an
// AnimationMixer and print, at the given times, what three.js computes for the skeletons:
// {"nodes": {"<glTF node index>": {"name": ..., "matrixWorld": [[16 numbers, column-major], ...]}},
//  "meshes": {"<glTF node index of a skinned mesh>": {"skinned": [[[x, y, z], ...] per time],
//                                                     "matrixWorld": [[16], ...]}}}
// "skinned" is SkinnedMesh.getVertexPosition (morphs, then applyBoneTransform) before the mesh's own
// matrixWorld, every primitive of the mesh in order (the importer's vertex order). Rotations are
// normalised after the mixer sets them (see below).
// Usage: node three_skin.mjs FILE TIMES   (TIMES: seconds separated by commas)
import { readFile } from "node:fs/promises";
import path from "node:path";
import { playDocument } from "./play_document.mjs";

globalThis.self ??= globalThis;
globalThis.window ??= globalThis;
globalThis.ProgressEvent ??= class ProgressEvent { constructor(type, init = {}) { this.type = type; Object.assign(this, init); } };
console.warn = () => {};
const THREE = await import("three");
const { GLTFLoader } = await import("three/examples/jsm/loaders/GLTFLoader.js");
globalThis.createImageBitmap ??= async () => ({ width: 1, height: 1, close() {} });
THREE.ImageBitmapLoader.prototype.load = function (url, onLoad) {
  const image = { width: 1, height: 1, close() {} };
  setTimeout(() => onLoad(image), 0);
  return image;
};

const [file, timesText] = process.argv.slice(2);
const bytes = await readFile(file);
const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
const gltf = await new Promise((resolve, reject) =>
  new GLTFLoader().parse(buffer, path.dirname(path.resolve(file)) + "/", resolve, reject));
const times = timesText.split(",").map(Number);
const scene = gltf.scene;
const byNode = new Map();
scene.traverse((o) => {
  const a = gltf.parser.associations.get(o);
  if (a && a.nodes !== undefined && !byNode.has(a.nodes)) byNode.set(a.nodes, o);
});
const mixer = new THREE.AnimationMixer(scene);
playDocument(THREE, gltf, scene, mixer);   // as the editor plays it (play_document.mjs)

const nodes = {}, meshes = {};
for (const [index, o] of byNode) {
  nodes[index] = { name: o.name, matrixWorld: [] };
  const skinned = [];
  o.traverse((c) => { if (c.isSkinnedMesh) skinned.push(c); });
  if (skinned.length && (o.isSkinnedMesh || !o.isBone)) meshes[index] = { parts: skinned, skinned: [], matrixWorld: [] };
}
const v = new THREE.Vector3();
for (const t of times) {
  mixer.setTime(t);
  // glTF rotations are unit quaternions; hand-typed keys (SimpleSkin's 0.383, 0.924: norm 1 + 4e-5)
  // slerp to slightly non-unit ones, which three.js composes as they are. The editor normalises them.
  scene.traverse((o) => o.quaternion.normalize());
  scene.updateMatrixWorld(true);
  for (const [index, o] of byNode) nodes[index].matrixWorld.push(Array.from(o.matrixWorld.elements));
  for (const entry of Object.values(meshes)) {
    const frame = [];
    for (const m of entry.parts) {
      m.skeleton.update();
      const count = m.geometry.attributes.position.count;
      for (let i = 0; i < count; i++) frame.push(m.getVertexPosition(i, v).toArray());
    }
    entry.skinned.push(frame);
    entry.matrixWorld.push(Array.from(entry.parts[0].matrixWorld.elements));
  }
}
for (const entry of Object.values(meshes)) delete entry.parts;
process.stdout.write(JSON.stringify({ nodes, meshes }) + "\n");
