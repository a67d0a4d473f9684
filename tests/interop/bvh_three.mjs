// Load a BVH file with three.js's BVHLoader (in node) and play its clip with an AnimationMixer on
// the loader's skeleton; print every bone's world matrix at BVH frames 0..n-1 (time i * frameTime):
// {"frames": n, "bones": {"<name>": [[16 numbers, row-major], ...]}}  (End Site bones, all named
// "ENDSITE" by the loader, are left out).
// Usage: node bvh_three.mjs FILE.bvh
import { readFile } from "node:fs/promises";

const THREE = await import("three");
const { BVHLoader } = await import("three/examples/jsm/loaders/BVHLoader.js");

const [file] = process.argv.slice(2);
const text = await readFile(file, "utf8");
const errors = [];
console.error = (...args) => errors.push(args.join(" "));
const result = new BVHLoader().parse(text);
if (errors.length) throw new Error(errors.join("; "));
const root = result.skeleton.bones[0];
const group = new THREE.Group();
group.add(root);
const mixer = new THREE.AnimationMixer(group);
const action = mixer.clipAction(result.clip);
action.setLoop(THREE.LoopOnce);
action.clampWhenFinished = true;
action.play();
const frameTime = Number(text.match(/Frame Time:\s*(\S+)/i)[1]);
const frames = Number(text.match(/Frames:\s*(\S+)/i)[1]);
const bones = {};
for (let i = 0; i < frames; i++) {
  mixer.setTime(i * frameTime);
  group.updateMatrixWorld(true);
  for (const bone of result.skeleton.bones) {
    if (bone.name === "ENDSITE") continue;
    const e = bone.matrixWorld.elements;   // column-major
    (bones[bone.name] ??= []).push([0, 1, 2, 3].flatMap((r) => [e[r], e[r + 4], e[r + 8], e[r + 12]]));
  }
}
process.stdout.write(JSON.stringify({ frames, bones }));
