// Load a .glb/.gltf with three.js's GLTFLoader (in node, no WebGL) and print its cameras' projection
// matrices and its meshes' materials: {"cameras": {"<name>": {"type", "projection": [16, column-major]}},
// "meshes": {"<name>": [{"color": [r, g, b], "opacity", "map": bool, "groups": ...}]}}
// Usage: node three_scene.mjs FILE
import { readFile } from "node:fs/promises";
import path from "node:path";

globalThis.self ??= globalThis;
globalThis.window ??= globalThis;
console.warn = () => {};
const THREE = await import("three");
const { GLTFLoader } = await import("three/examples/jsm/loaders/GLTFLoader.js");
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

const [file] = process.argv.slice(2);
const bytes = await readFile(file);
const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
const gltf = await new Promise((resolve, reject) =>
  new GLTFLoader().parse(buffer, path.dirname(path.resolve(file)) + "/", resolve, reject));
const out = { cameras: {}, meshes: {} };
for (const camera of gltf.cameras) {
  camera.updateProjectionMatrix();
  out.cameras[camera.name] = { type: camera.type, projection: Array.from(camera.projectionMatrix.elements) };
}
gltf.scene.traverse((o) => {
  if (!o.isMesh) return;
  const material = o.material;
  out.meshes[o.name] ??= [];
  out.meshes[o.name].push({ color: material.color.toArray(), opacity: material.opacity, map: !!material.map,
                            triangles: (o.geometry.index ? o.geometry.index.count : o.geometry.attributes.position.count) / 3 });
});
console.log(JSON.stringify(out));
