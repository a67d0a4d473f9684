// Load a .glb/.gltf with three.js's GLTFLoader (in node, no WebGL) and play its first animation
// clip (an animeditor file with actions: every clip on the objects it is active on) with an AnimationMixer; print what three.js computes for every node at the given times:
// {"clips": [{"name", "duration", "tracks"}], "warnings": [...],
//  "objects": {"<extras.animeditor.id or name>": {"position": [[x, y, z], ...], "quaternion": [[x, y, z, w], ...],
//              "scale": [...], "matrixWorld": [[16 numbers, column-major], ...], "morph": [[w0, w1, ...], ...]}}}
// Usage: node three_sample.mjs FILE TIMES   (TIMES: seconds separated by commas)
import { readFile } from "node:fs/promises";
import path from "node:path";
import { playDocument } from "./play_document.mjs";

// GLTFLoader touches a few browser globals; node has none of them.
globalThis.self ??= globalThis;
globalThis.window ??= globalThis;
const warnings = [];
console.warn = (...args) => warnings.push(args.join(" "));

const THREE = await import("three");
const { GLTFLoader } = await import("three/examples/jsm/loaders/GLTFLoader.js");

// Textures: node cannot decode images through the DOM; a 1 x 1 stand-in keeps the loader going
// (the test compares transforms and morph weights, not pixels).
THREE.ImageBitmapLoader.prototype.load = function (url, onLoad) {
  const image = { width: 1, height: 1, close() {} };
  setTimeout(() => onLoad(image), 0);
  return image;
};
THREE.TextureLoader.prototype.load = function (url, onLoad) {
  const texture = new THREE.Texture();
  setTimeout(() => onLoad && onLoad(texture), 0);
  return texture;
};
globalThis.createImageBitmap ??= async () => ({ width: 1, height: 1, close() {} });

const [file, timesText] = process.argv.slice(2);
const bytes = await readFile(file);
const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
const loader = new GLTFLoader();
const gltf = await new Promise((resolve, reject) =>
  loader.parse(buffer, path.dirname(path.resolve(file)) + "/", resolve, reject));
const times = timesText.split(",").map(Number);

const scene = gltf.scene;
const nodes = [];
scene.traverse((o) => {
  const id = o.userData?.animeditor?.id;
  if (id !== undefined) nodes.push([id, o]);
});
const mixer = new THREE.AnimationMixer(scene);
playDocument(THREE, gltf, scene, mixer);   // as the editor plays it (play_document.mjs)

const objects = {};
for (const [id] of nodes) objects[id] = { position: [], quaternion: [], scale: [], matrixWorld: [], morph: [] };
for (const t of times) {
  mixer.setTime(t);
  scene.updateMatrixWorld(true);
  for (const [id, o] of nodes) {
    const entry = objects[id];
    entry.position.push(o.position.toArray());
    entry.quaternion.push(o.quaternion.toArray());
    entry.scale.push(o.scale.toArray());
    entry.matrixWorld.push(Array.from(o.matrixWorld.elements));
    let influences = o.morphTargetInfluences;
    if (!influences) o.traverse((c) => { if (!influences && c.morphTargetInfluences) influences = c.morphTargetInfluences; });
    entry.morph.push(influences ? Array.from(influences) : []);
  }
}
const clips = gltf.animations.map((c) => ({ name: c.name, duration: c.duration, tracks: c.tracks.map((k) => k.name) }));
process.stdout.write(JSON.stringify({ clips, warnings, objects }) + "\n");
