// Loads a GLB with three.js in plain Node (GLTFLoader.parse on an ArrayBuffer, no browser) and
// samples its first animation with an AnimationMixer at the given times. Prints one JSON line:
// {"duration":s,"samples":[{"time":t,"rotations":{NODE:[x,y,z,w]},"translations":{NODE:[x,y,z]},
//  "weights":{NODE:[w...]}}]} with NODE the glTF node index (three.js renames nodes, so names are
// not compared). Usage: node three_sample.mjs FILE.glb T1 T2 ...
import fs from 'node:fs';
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

const [file, ...times] = process.argv.slice(2);
if (!file || times.length === 0) {
  console.error('usage: node three_sample.mjs FILE.glb T1 [T2 ...]');
  process.exit(2);
}
const b = fs.readFileSync(file);
const gltf = await new GLTFLoader().parseAsync(b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength), '');
if (gltf.animations.length === 0) {
  console.error(`${file}: no animation`);
  process.exit(1);
}
const clip = gltf.animations[0];
const assoc = gltf.parser.associations;
const nodeOf = (o) => {
  for (let x = o; x; x = x.parent) {
    const a = assoc.get(x);
    if (a && a.nodes !== undefined) return a.nodes;
  }
  return undefined;
};
const mixer = new THREE.AnimationMixer(gltf.scene);
const action = mixer.clipAction(clip);
action.setLoop(THREE.LoopOnce, 1);
action.clampWhenFinished = true;
action.play();
const samples = [];
for (const t of times.map(Number)) {
  mixer.setTime(t);
  const s = { time: t, rotations: {}, translations: {}, weights: {} };
  gltf.scene.traverse((o) => {
    const a = assoc.get(o);
    if (a && a.nodes !== undefined) {
      s.rotations[a.nodes] = o.quaternion.toArray();
      s.translations[a.nodes] = o.position.toArray();
    }
    if (o.morphTargetInfluences && o.morphTargetInfluences.length > 0) {
      const n = nodeOf(o);
      if (n !== undefined && s.weights[n] === undefined) s.weights[n] = Array.from(o.morphTargetInfluences);
    }
  });
  samples.push(s);
}
console.log(JSON.stringify({ duration: clip.duration, samples }));
