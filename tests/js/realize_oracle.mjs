// The three.js oracle for `anima realize`: does a viewer see what the timeline says?
//   node realize_oracle.mjs OUT.glb TIMELINE.json [BONES.json]
// OUT.glb and TIMELINE.json come from one `anima realize X -o OUT.glb --timeline TIMELINE.json`.
// BONES.json maps VRM humanoid bone names to glTF node names: the output of
// `anima character CHAR.glb --json` ({"bones":{VRM_NAME:NODE_NAME}}); without it the GLB's own
// VRMC_vrm extension is used, else nodes named like the VRM bones.
//
// Checks (DESIGN.md, Realized output and "Export"):
// - the Khronos glTF validator finds 0 errors;
// - every animation sampler is LINEAR; every node with a morphed mesh has a weights channel whose
//   output keys every target in every frame; every mesh with targets has mesh.extras.targetNames;
// - the animation has the timeline's frames, key i at i/fps;
// - three.js (GLTFLoader parsed from a buffer, AnimationMixer on the first animation) at t = i/fps
//   gives every humanoid bone's local quaternion (q or -q), the hips' translation and every morph
//   weight (the largest over the meshes that have the target) within 1e-4 of the timeline's frame i.
// Prints one JSON line: {"ok":bool,"frames":N,"bones":N,"morphs":N,"max_rotation":d,
// "max_translation":d,"max_weight":d,"validator":{"errors":N,"warnings":N},"failures":[...]}
// (at most 20 failures, the first of each kind with its bone or target and frame).
// Exit status 0 when every check passes, 1 when one fails, 2 when an input cannot be read.
import fs from 'node:fs';
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import validator from 'gltf-validator';

const kTolerance = 1e-4;

// No DOM in Node: images load as 1x1 stand-ins (as in motion/sample.mjs).
globalThis.self = globalThis;
const stub = function (url, onLoad) { const img = { width: 1, height: 1, close() {} }; setTimeout(() => onLoad && onLoad(img), 0); return img; };
THREE.ImageLoader.prototype.load = stub;
THREE.ImageBitmapLoader.prototype.load = stub;
THREE.TextureLoader.prototype.load = function (url, onLoad) { const t = new THREE.Texture(); t.image = { width: 1, height: 1 }; setTimeout(() => onLoad && onLoad(t), 0); return t; };

function glbJson(buf) {
  if (buf.length < 20 || buf.readUInt32LE(0) !== 0x46546C67) throw new Error('not a GLB (bad magic)');
  const len = buf.readUInt32LE(12);
  return JSON.parse(buf.subarray(20, 20 + len).toString('utf8'));
}

function parseGlb(buf) {
  const ab = buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength);
  return new Promise((resolve, reject) => new GLTFLoader().parse(ab, '', resolve, reject));
}

const failures = [];
const failedKinds = new Map();
// Records a failure; only the first few of each kind are kept, so a broken file stays readable.
function fail(kind, message) {
  const n = failedKinds.get(kind) || 0;
  failedKinds.set(kind, n + 1);
  if (n < 3 && failures.length < 20) failures.push(`${kind}: ${message}`);
}

// |a - b| over the four components, the smaller of q and -q (the same rotation).
function quatDistance(a, b) {
  let plus = 0, minus = 0;
  for (let k = 0; k < 4; ++k) {
    plus = Math.max(plus, Math.abs(a[k] - b[k]));
    minus = Math.max(minus, Math.abs(a[k] + b[k]));
  }
  return Math.min(plus, minus);
}

async function main() {
  const [glbFile, timelineFile, bonesFile] = process.argv.slice(2);
  if (!glbFile || !timelineFile) {
    console.error('usage: node realize_oracle.mjs OUT.glb TIMELINE.json [BONES.json]');
    process.exit(2);
  }
  let buf, timeline, boneNames = null;
  try {
    buf = fs.readFileSync(glbFile);
    timeline = JSON.parse(fs.readFileSync(timelineFile, 'utf8'));
    if (bonesFile) boneNames = JSON.parse(fs.readFileSync(bonesFile, 'utf8')).bones;
  } catch (e) {
    console.error(`cannot read the inputs: ${e.message}`);
    process.exit(2);
  }
  const fps = timeline.fps;
  // One character (top-level bones/morphs) or several ("characters": {ID: {...}}, each a copy of
  // the character under a root node named ID).
  const parts = timeline.characters
    ? Object.entries(timeline.characters).map(([id, c]) => ({ id, boneTracks: c.bones || {}, morphTracks: c.morphs || {} }))
    : [{ id: null, boneTracks: timeline.bones || {}, morphTracks: timeline.morphs || {} }];
  const firstBone = Object.values(parts[0].boneTracks)[0];
  const frames = firstBone ? firstBone.rotation.length : (Object.values(parts[0].morphTracks)[0] || []).length;
  const summary = { ok: false, frames, bones: 0, morphs: 0, max_rotation: 0, max_translation: 0, max_weight: 0 };

  // The validator.
  const report = await validator.validateBytes(new Uint8Array(buf), { maxIssues: 1000, format: 'glb' });
  summary.validator = { errors: report.issues.numErrors, warnings: report.issues.numWarnings };
  for (const m of report.issues.messages) if (m.severity === 0) fail('validator', `${m.code} ${m.pointer || ''} ${m.message}`);

  // The file's structure.
  const json = glbJson(buf);
  const accessors = json.accessors || [];
  const meshes = json.meshes || [];
  const nodes = json.nodes || [];
  const targetCount = (mesh) => (mesh.primitives && mesh.primitives[0] && mesh.primitives[0].targets || []).length;
  meshes.forEach((mesh, i) => {
    const n = targetCount(mesh);
    if (n === 0) return;
    const names = mesh.extras && mesh.extras.targetNames;
    if (!Array.isArray(names)) fail('targetNames', `mesh ${i} (${mesh.name}) has ${n} targets and no extras.targetNames`);
    else if (names.length !== n) fail('targetNames', `mesh ${i} (${mesh.name}): ${names.length} names for ${n} targets`);
  });
  const animation = (json.animations || [])[0];
  if (!animation) {
    fail('animation', 'the GLB has no animation');
  } else {
    for (const [i, s] of animation.samplers.entries()) {
      if ((s.interpolation ?? 'LINEAR') !== 'LINEAR') fail('sampler', `sampler ${i} is ${s.interpolation}, not LINEAR`);
      const input = accessors[s.input];
      if (input.count !== frames) fail('keys', `sampler ${i} has ${input.count} keys, the timeline ${frames} frames`);
      if (frames > 0 && (Math.abs(input.min[0]) > 1e-6 || Math.abs(input.max[0] - (frames - 1) / fps) > 1e-4))
        fail('keys', `sampler ${i} keys run ${input.min[0]}..${input.max[0]} s, not 0..${(frames - 1) / fps}`);
    }
    const weighted = new Set();
    for (const c of animation.channels) {
      if (c.target.path !== 'weights') continue;
      weighted.add(c.target.node);
      const mesh = meshes[nodes[c.target.node].mesh];
      const n = mesh ? targetCount(mesh) : 0;
      const s = animation.samplers[c.sampler];
      const have = accessors[s.output].count, want = accessors[s.input].count * n;
      if (have !== want) fail('weights', `node ${c.target.node}: ${have} weights for ${accessors[s.input].count} keys x ${n} targets`);
    }
    nodes.forEach((node, i) => {
      if (node.mesh !== undefined && targetCount(meshes[node.mesh]) > 0 && !weighted.has(i))
        fail('weights', `node ${i} (${node.name}) has morph targets and no weights channel`);
    });
  }

  // Humanoid bone -> node name (the first copy's names; every copy has the same).
  if (!boneNames) {
    const hb = json.extensions && json.extensions.VRMC_vrm && json.extensions.VRMC_vrm.humanoid &&
      json.extensions.VRMC_vrm.humanoid.humanBones;
    boneNames = {};
    if (hb) for (const [b, v] of Object.entries(hb)) { if (nodes[v.node]) boneNames[b] = nodes[v.node].name; }
    else for (const b of Object.keys(parts[0].boneTracks)) boneNames[b] = b;
  }
  // Nodes of one character: everything, or the subtree under the root node named by its id.
  const subtree = (id) => {
    if (id === null) return nodes.map((_, i) => i);
    const root = nodes.findIndex((n) => n.name === id);
    if (root < 0) return [];
    const out = [];
    const stack = [root];
    while (stack.length) {
      const i = stack.pop();
      out.push(i);
      for (const c of nodes[i].children || []) stack.push(c);
    }
    // Skinned mesh nodes stay scene roots; they belong to the copy whose joints skin them.
    const inside = new Set(out);
    nodes.forEach((n, i) => {
      if (n.mesh !== undefined && n.skin !== undefined && !inside.has(i)) {
        const js = (json.skins[n.skin] || {}).joints || [];
        if (js.length && inside.has(js[0])) out.push(i);
      }
    });
    return out.sort((a, b) => a - b);
  };
  // Names need not be unique (RobotExpressive has a mesh node and a bone both named Torso): a
  // skin's joint wins over another node of the same name.
  const joints = new Set((json.skins || []).flatMap((s) => s.joints));

  const gltf = await parseGlb(buf);
  const scene = gltf.scene;
  const objectOfNode = new Map();
  scene.traverse((o) => {
    const a = gltf.parser.associations.get(o);
    if (a && a.nodes !== undefined && !objectOfNode.has(a.nodes)) objectOfNode.set(a.nodes, o);
  });
  const bones = [];
  const morphs = new Map();  // "id/name" -> [[object, index]], with the track to compare
  for (const part of parts) {
    const mine = subtree(part.id);
    if (part.id !== null && mine.length === 0) fail('character', `no root node named ${part.id}`);
    const nodeIndexOf = new Map();
    for (const i of mine) {
      const n = nodes[i];
      if (n.name === undefined) continue;
      const prev = nodeIndexOf.get(n.name);
      if (prev === undefined || (!joints.has(prev) && joints.has(i))) nodeIndexOf.set(n.name, i);
    }
    const who = part.id === null ? '' : `${part.id}/`;
    for (const [b, track] of Object.entries(part.boneTracks)) {
      const node = nodeIndexOf.get(boneNames[b]);
      const o = node === undefined ? undefined : objectOfNode.get(node);
      if (!o) { fail('bone', `timeline bone ${who}${b} has no node in the GLB (${boneNames[b]})`); continue; }
      if (track.rotation.length !== frames) fail('bone', `${who}${b} has ${track.rotation.length} rotations, not ${frames}`);
      bones.push({ name: who + b, object: o, track });
    }
    for (const b of Object.keys(boneNames)) if (!part.boneTracks[b]) fail('bone', `humanoid bone ${who}${b} is not in the timeline`);
    const found = new Map();
    for (const i of mine) {
      const o = objectOfNode.get(i);
      if (!o) continue;
      o.traverse((x) => {
        if (!x.morphTargetDictionary) return;
        for (const [name, k] of Object.entries(x.morphTargetDictionary)) {
          if (!found.has(name)) found.set(name, []);
          if (!found.get(name).some(([y, j]) => y === x && j === k)) found.get(name).push([x, k]);
        }
      });
    }
    for (const name of Object.keys(part.morphTracks)) if (!found.has(name)) fail('morph', `timeline target ${who}${name} is on no mesh three.js loaded`);
    for (const [name, list] of found) {
      if (!part.morphTracks[name]) fail('morph', `target ${who}${name} is not in the timeline`);
      else morphs.set(who + name, { list, want: part.morphTracks[name] });
    }
  }
  summary.bones = bones.length;
  summary.morphs = morphs.size;

  if (gltf.animations.length > 0) {
    const clip = gltf.animations[0];
    const mixer = new THREE.AnimationMixer(scene);
    const action = mixer.clipAction(clip);
    action.setLoop(THREE.LoopOnce, 1);
    action.clampWhenFinished = true;
    action.play();
    for (let i = 0; i < frames; ++i) {
      mixer.setTime(i / fps);
      for (const { name, object, track } of bones) {
        const want = track.rotation[i];
        if (!want) continue;
        const d = quatDistance(object.quaternion.toArray(), want);
        summary.max_rotation = Math.max(summary.max_rotation, d);
        if (d > kTolerance) fail('rotation', `${name} frame ${i} (t=${(i / fps).toFixed(4)}): three.js [${object.quaternion.toArray().map((x) => x.toFixed(6))}] timeline [${want}] (|dq| ${d.toExponential(2)})`);
        if (track.translation && track.translation[i]) {
          const p = object.position.toArray(), w = track.translation[i];
          const dt = Math.max(...p.map((x, k) => Math.abs(x - w[k])));
          summary.max_translation = Math.max(summary.max_translation, dt);
          if (dt > kTolerance) fail('translation', `${name} frame ${i}: three.js [${p}] timeline [${w}]`);
        }
      }
      for (const [name, { list, want }] of morphs) {
        const have = Math.max(...list.map(([o, k]) => o.morphTargetInfluences[k] || 0));
        const d = Math.abs(have - want[i]);
        summary.max_weight = Math.max(summary.max_weight, d);
        if (d > kTolerance) fail('weight', `${name} frame ${i}: three.js ${have} timeline ${want[i]}`);
      }
    }
  }
  summary.ok = failures.length === 0;
  summary.failures = failures;
  summary.failure_counts = Object.fromEntries(failedKinds);
  console.log(JSON.stringify(summary));
  // exitCode, not exit(): exit() would cut off stdout when it is a pipe.
  process.exitCode = summary.ok ? 0 : 1;
}

main().catch((e) => {
  console.log(JSON.stringify({ ok: false, failures: [`exception: ${String(e && e.stack || e).slice(0, 400)}`] }));
  process.exitCode = 1;
});
