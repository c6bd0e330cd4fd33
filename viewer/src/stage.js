// The 3D stage: the character file loaded once (GLTFLoader, with @pixiv/three-vrm's plugin for
// files with VRM extensions), one copy per character of the hello placed at its position, each
// copy's nodes bound to the hello's bone, node and mesh lists so that pose frames can be applied.

import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import * as SkeletonUtils from 'three/addons/utils/SkeletonUtils.js';
import { VRMLoaderPlugin, VRMMetaLoaderPlugin, VRMUtils } from '@pixiv/three-vrm';

// GLTFLoader names objects after their glTF nodes through this (spaces become underscores,
// reserved characters go), so the hello's node names are looked up the same way.
const sanitize = (name) => THREE.PropertyBinding.sanitizeNodeName(name);

export class Stage {
  constructor(container) {
    this.container_ = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.outputColorSpace = THREE.SRGBColorSpace;
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = THREE.PCFShadowMap;
    container.prepend(this.renderer.domElement);

    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xc9ced6);
    this.scene.fog = new THREE.Fog(0xc9ced6, 8, 26);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x6b6257, 1.6));
    const key = new THREE.DirectionalLight(0xffffff, 2.2);
    key.position.set(1.5, 4.0, 3.0);
    key.castShadow = true;
    key.shadow.mapSize.set(1024, 1024);
    Object.assign(key.shadow.camera, { left: -3, right: 3, top: 3, bottom: -1, near: 0.5, far: 12 });
    key.shadow.bias = -0.0005;
    this.scene.add(key);
    const rim = new THREE.DirectionalLight(0xdde6ff, 0.8);
    rim.position.set(-2.5, 2.0, -2.0);
    this.scene.add(rim);
    const floor = new THREE.Mesh(new THREE.CircleGeometry(40, 64),
                                 new THREE.MeshStandardMaterial({ color: 0xb9bec6, roughness: 0.95 }));
    floor.rotation.x = -Math.PI / 2;
    floor.receiveShadow = true;
    this.scene.add(floor);
    const grid = new THREE.GridHelper(8, 16, 0xa3a9b2, 0xadb3bb);
    grid.position.y = 0.001;
    this.scene.add(grid);

    this.camera = new THREE.PerspectiveCamera(30, 1, 0.05, 60);
    this.camera.position.set(0.3, 1.35, 4.2);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0, 0.95, 0);
    this.controls.enableDamping = true;
    this.controls.addEventListener('start', () => { this.user_moved_ = true; });
    this.controls.addEventListener('change', () => { this.dirty = true; });
    this.dirty = true;
    this.user_moved_ = false;

    this.template_ = null;     // the loaded scene, never shown itself
    this.characters = [];      // { info, root, binding }
    this.pending_ = [];        // characters announced before the file was loaded

    new ResizeObserver(() => this.resize_()).observe(container);
    this.resize_();
  }

  // Loads the character file; characters added before it resolves are placed once it has.
  async load(url) {
    const response = await fetch(url);
    if (!response.ok) throw new Error(`HTTP ${response.status}`);
    const bytes = await response.arrayBuffer();
    const json = gltfJson(bytes);
    const used = json?.extensionsUsed ?? [];
    this.is_vrm = used.includes('VRMC_vrm') || used.includes('VRM');
    const loader = new GLTFLoader();
    if (this.is_vrm) {
      // Human bones are not driven through three-vrm's normalized rig: pose frames set the
      // file's own nodes. The file's licence is its owner's business, not the viewer's: the
      // meta plugin is told to accept it (it otherwise refuses any but VRM's own licence URL).
      const license = json?.extensions?.VRMC_vrm?.meta?.licenseUrl;
      loader.register((parser) => new VRMLoaderPlugin(parser, {
        autoUpdateHumanBones: false,
        metaPlugin: new VRMMetaLoaderPlugin(parser, {
          acceptLicenseUrls: ['https://vrm.dev/licenses/1.0/', ...(license ? [license] : [])],
        }),
      }));
    }
    const gltf = await loader.parseAsync(bytes, new URL('.', new URL(url, location.href)).href);
    const vrm = gltf.userData.vrm;
    if (vrm && vrm.meta?.metaVersion === '0') VRMUtils.rotateVRM0(vrm);  // VRM 0.x faces -Z
    this.template_ = gltf.scene;
    for (const info of this.pending_.splice(0)) this.addCharacter(info);
  }

  // Places a copy of the character for one CHARACTER object of the protocol (index, id,
  // position, bones, nodes, meshes). A character already placed under that index is replaced.
  addCharacter(info) {
    if (!this.template_) {
      this.pending_ = this.pending_.filter((p) => p.index !== info.index);
      this.pending_.push(info);
      return;
    }
    const old = this.characters[info.index];
    if (old) this.scene.remove(old.root);
    const copy = SkeletonUtils.clone(this.template_);
    const root = new THREE.Group();
    root.name = `character:${info.id}`;
    root.add(copy);
    const [x = 0, y = 0, z = 0] = info.position ?? [];
    root.position.set(x, y, z);
    copy.traverse((o) => {
      if (o.isMesh) {
        o.castShadow = true;
        o.frustumCulled = false;  // skinned: the bind-pose bounds do not follow the pose
      }
    });
    this.scene.add(root);
    this.characters[info.index] = { info, root, binding: bind(copy, info) };
    this.dirty = true;
    if (!this.user_moved_) this.frame_();
  }

  characterCount() { return this.characters.filter(Boolean).length; }

  // Where the characters are on the canvas, in CSS pixels from the canvas's top-left: the
  // projected bounds of their meshes in the rest pose, widened by reach (arms extend past it).
  characterScreenBox() {
    const box = new THREE.Box3();
    for (const c of this.characters) if (c) box.expandByObject(c.root);
    if (box.isEmpty()) return null;
    const size = box.getSize(new THREE.Vector3());
    const reach = 0.2 * size.y;  // beyond the rest pose's extent; a T-pose's arms already span it
    box.min.x -= reach; box.max.x += reach; box.max.y += 0.1;
    const rect = this.renderer.domElement.getBoundingClientRect();
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (let i = 0; i < 8; ++i) {
      const p = new THREE.Vector3(i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y,
                                  i & 4 ? box.max.z : box.min.z).project(this.camera);
      const sx = (p.x + 1) / 2 * rect.width, sy = (1 - p.y) / 2 * rect.height;
      x0 = Math.min(x0, sx); x1 = Math.max(x1, sx); y0 = Math.min(y0, sy); y1 = Math.max(y1, sy);
    }
    const clamp = (v, hi) => Math.max(0, Math.min(hi, v));
    return { x: clamp(x0, rect.width), y: clamp(y0, rect.height),
             width: clamp(x1, rect.width) - clamp(x0, rect.width),
             height: clamp(y1, rect.height) - clamp(y0, rect.height) };
  }

  // Draws when something changed (a pose applied, the camera moved, a resize): software GL,
  // as in headless tests, cannot afford a frame per display refresh for nothing.
  render() {
    const moved = this.controls.update();
    if (!moved && !this.dirty) return false;
    this.renderer.render(this.scene, this.camera);
    this.dirty = false;
    return true;
  }

  resize_() {
    const w = Math.max(1, this.container_.clientWidth), h = Math.max(1, this.container_.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    if (!this.user_moved_) this.frame_();
    this.dirty = true;
  }

  // Points the camera so that every character fits, a little from the right and above.
  frame_() {
    const box = new THREE.Box3();
    for (const c of this.characters) if (c) box.expandByObject(c.root);
    if (box.isEmpty()) return;
    const center = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3());
    const height = Math.max(size.y, 0.5) * 1.25;
    const width = Math.max(size.x + 1.0, 0.5) * 1.1;
    const fov = THREE.MathUtils.degToRad(this.camera.fov);
    const fit_h = height / 2 / Math.tan(fov / 2);
    const fit_w = width / 2 / Math.tan(fov / 2) / this.camera.aspect;
    const distance = Math.max(fit_h, fit_w) + size.z / 2;
    this.controls.target.set(center.x, center.y, center.z);
    this.camera.position.set(center.x + 0.12 * distance, center.y + 0.12 * size.y, center.z + distance);
    this.camera.lookAt(this.controls.target);
  }
}

// The nodes of one copy that pose frames drive: node i for rotation i (null when the copy has
// no such node), the hips node for the translation, and one morph slot per target of each mesh
// (every mesh primitive under that node, since GLTFLoader splits multi-primitive meshes).
function bind(copy, info) {
  const byName = new Map();
  copy.traverse((o) => { if (o.name && !byName.has(o.name)) byName.set(o.name, o); });
  const find = (name) => byName.get(sanitize(name)) ?? byName.get(name) ?? null;
  const nodes = (info.nodes ?? []).map(find);
  const hipsIndex = (info.bones ?? []).indexOf('hips');
  const hips = hipsIndex >= 0 ? nodes[hipsIndex] : null;
  const morphs = [];
  const missing = [];
  for (const mesh of info.meshes ?? []) {
    const node = find(mesh.node);
    const meshes = [];
    node?.traverse((o) => { if (o.isMesh && o.morphTargetInfluences) meshes.push(o); });
    if (!meshes.length) missing.push(mesh.node);
    mesh.targets.forEach((_, index) => {
      morphs.push({ meshes: meshes.filter((m) => index < m.morphTargetInfluences.length), index });
    });
  }
  nodes.forEach((n, i) => { if (!n) missing.push(info.nodes[i]); });
  return { nodes, hips, morphs, missing };
}

// The JSON of a GLB (its first chunk) or of a .gltf file; null when it is neither.
function gltfJson(bytes) {
  try {
    const view = new DataView(bytes);
    if (bytes.byteLength >= 20 && view.getUint32(0, true) === 0x46546c67) {  // "glTF"
      const length = view.getUint32(12, true);
      return JSON.parse(new TextDecoder().decode(new Uint8Array(bytes, 20, length)));
    }
    return JSON.parse(new TextDecoder().decode(bytes));
  } catch {
    return null;
  }
}
