// Play an animeditor glTF in a three.js AnimationMixer as the editor plays the document: a file with
// actions has one clip per action (and the scene's own, and baked clip layers); the editor's whole
// document is every clip's tracks for the objects it is active on (extras.animeditor.active; the
// scene's clip whole), each played once and held at its end, as the editor holds keys. Other files:
// their first clip. Shared by three_sample.mjs and three_skin.mjs.
export function playDocument(THREE, gltf, scene, mixer) {
  const mine = (gltf.parser.json.animations || []).map((d) => d.extras?.animeditor);
  if (mine.some((m) => m && (m.active || m.role))) {
    gltf.animations.forEach((clip, i) => {
      const m = mine[i] || {};
      const active = new Set(m.active || []);
      const tracks = m.role === "scene" ? clip.tracks : clip.tracks.filter((track) => {
        const o = THREE.PropertyBinding.findNode(scene, THREE.PropertyBinding.parseTrackName(track.name).nodeName);
        const u = o?.userData?.animeditor || {};
        return active.has(u.id) || active.has(u.armature);
      });
      if (!tracks.length) return;
      const action = mixer.clipAction(new THREE.AnimationClip(clip.name, clip.duration, tracks));
      action.setLoop(THREE.LoopOnce, 1);
      action.clampWhenFinished = true;
      action.play();
    });
  } else if (gltf.animations[0]) mixer.clipAction(gltf.animations[0]).play();
}
