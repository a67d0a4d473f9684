// Load a .glb/.gltf with three.js's GLTFLoader (in node, no WebGL) and play a chosen set of its clips
// together in one AnimationMixer, each with its weight and blend mode; print every node's local TRS and
// world matrix at the given times (objects by extras.animeditor.id, joints as "<armature>/<bone>"):
// {"clips": [names], "objects": {"<id>": {"position": [...], "quaternion": [[x, y, z, w], ...], "scale": [...],
//  "matrixWorld": [[16, column-major], ...]}}}
// Usage: node three_actions.mjs FILE TIMES PLAN
//   TIMES: seconds separated by commas; PLAN: JSON list of {"clip": name, "weight": w, "additive": bool}.
//   A clip plays once and holds its last frame (LoopOnce, clampWhenFinished); an additive clip is made
//   with AnimationUtils.makeClipAdditive (relative to its first frame) and AdditiveAnimationBlendMode.
import { readFile } from "node:fs/promises";
import path from "node:path";

globalThis.self ??= globalThis;
globalThis.window ??= globalThis;
const warnings = [];
console.warn = (...args) => warnings.push(args.join(" "));

const THREE = await import("three");
const { GLTFLoader } = await import("three/examples/jsm/loaders/GLTFLoader.js");
THREE.ImageBitmapLoader.prototype.load = function (url, onLoad) {
  const image = { width: 1, height: 1, close() {} };
  setTimeout(() => onLoad(image), 0);
  return image;
};
globalThis.createImageBitmap ??= async () => ({ width: 1, height: 1, close() {} });

const [file, timesText, planText] = process.argv.slice(2);
const bytes = await readFile(file);
const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
const gltf = await new Promise((resolve, reject) =>
  new GLTFLoader().parse(buffer, path.dirname(path.resolve(file)) + "/", resolve, reject));
const times = timesText.split(",").map(Number);
const plan = JSON.parse(planText);

const scene = gltf.scene;
const nodes = [];
scene.traverse((o) => {
  const mine = o.userData?.animeditor;
  if (mine?.id !== undefined) nodes.push([mine.id, o]);
  else if (mine?.bone !== undefined) nodes.push([`${mine.armature}/${mine.bone}`, o]);
});
const mixer = new THREE.AnimationMixer(scene);
for (const { clip: name, weight, additive } of plan) {
  let clip = gltf.animations.find((c) => c.name === name);
  if (!clip) throw new Error(`no clip ${name}; the file has ${gltf.animations.map((c) => c.name)}`);
  if (additive) clip = THREE.AnimationUtils.makeClipAdditive(clip.clone());
  const action = mixer.clipAction(clip, undefined, additive ? THREE.AdditiveAnimationBlendMode : THREE.NormalAnimationBlendMode);
  action.setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  action.setEffectiveWeight(weight);
  action.play();
}
const objects = {};
for (const [id] of nodes) objects[id] = { position: [], quaternion: [], scale: [], matrixWorld: [] };
for (const t of times) {
  mixer.setTime(t);
  scene.updateMatrixWorld(true);
  for (const [id, o] of nodes) {
    const entry = objects[id];
    entry.position.push(o.position.toArray());
    entry.quaternion.push(o.quaternion.toArray());
    entry.scale.push(o.scale.toArray());
    entry.matrixWorld.push(Array.from(o.matrixWorld.elements));
  }
}
process.stdout.write(JSON.stringify({ clips: gltf.animations.map((c) => c.name), warnings, objects }) + "\n");
