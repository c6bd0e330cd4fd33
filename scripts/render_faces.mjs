#!/usr/bin/env node
// Renders a contact sheet of the default character's face: the neutral face, each ARKit 52
// blendshape and each of the 15 visemes at weight 1, and four VRM expressions (happy, angry,
// surprised, sad as the file binds them), labelled, front-on, to docs/faces.png.
//
// three.js (tests/js/node_modules) draws in Debian's headless Chromium, driven by playwright-core
// (no browser download: executablePath /usr/bin/chromium). Nothing leaves the machine: the page's
// files are served from disk through request interception on a reserved .invalid host.
//
// Usage: node scripts/render_faces.mjs [--glb FILE.glb] [--anima build/anima] [--out docs/faces.png]
//        [--cell PX] [--cols N] [--only name,name,...] [--fov DEG] [--look X,Y]  (a close-up: --fov 4 --look 0.032,1.628)
// Without --glb it runs `anima character --default -o <tmp>.glb` first.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const js = path.join(root, 'tests/js');
const args = { glb: '', anima: path.join(root, 'build/anima'), out: path.join(root, 'docs/faces.png'), cell: 200, cols: 9, only: '', fov: '15.5', look: '0,1.608' };
for (let i = 2; i < process.argv.length; i += 2) {
  const k = process.argv[i].replace(/^--/, '');
  if (!(k in args) || i + 1 >= process.argv.length) {
    console.error('usage: node scripts/render_faces.mjs [--glb F.glb] [--anima PATH] [--out F.png] [--cell PX] [--cols N] [--only a,b] [--fov DEG] [--look X,Y]');
    process.exit(2);
  }
  args[k] = process.argv[i + 1];
}
const chromiumPath = '/usr/bin/chromium';
if (!fs.existsSync(chromiumPath)) {
  console.error(`${chromiumPath} is missing: apt-get install chromium (Debian's package; no browser is downloaded)`);
  process.exit(2);
}
const require = createRequire(path.join(js, 'package.json'));
let chromium;
try {
  ({ chromium } = require('playwright-core'));
} catch {
  console.error('tests/js/node_modules/playwright-core is missing: run npm ci in tests/js');
  process.exit(2);
}

const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'anima-faces-'));
let glb = args.glb;
if (!glb) {
  glb = path.join(tmp, 'default.glb');
  execFileSync(args.anima, ['character', '--default', '-o', glb], { stdio: 'inherit' });
}

const arkit = [
  'eyeBlinkLeft', 'eyeLookDownLeft', 'eyeLookInLeft', 'eyeLookOutLeft', 'eyeLookUpLeft', 'eyeSquintLeft',
  'eyeWideLeft', 'eyeBlinkRight', 'eyeLookDownRight', 'eyeLookInRight', 'eyeLookOutRight', 'eyeLookUpRight',
  'eyeSquintRight', 'eyeWideRight', 'jawForward', 'jawLeft', 'jawRight', 'jawOpen', 'mouthClose',
  'mouthFunnel', 'mouthPucker', 'mouthLeft', 'mouthRight', 'mouthSmileLeft', 'mouthSmileRight',
  'mouthFrownLeft', 'mouthFrownRight', 'mouthDimpleLeft', 'mouthDimpleRight', 'mouthStretchLeft',
  'mouthStretchRight', 'mouthRollLower', 'mouthRollUpper', 'mouthShrugLower', 'mouthShrugUpper',
  'mouthPressLeft', 'mouthPressRight', 'mouthLowerDownLeft', 'mouthLowerDownRight', 'mouthUpperUpLeft',
  'mouthUpperUpRight', 'browDownLeft', 'browDownRight', 'browInnerUp', 'browOuterUpLeft',
  'browOuterUpRight', 'cheekPuff', 'cheekSquintLeft', 'cheekSquintRight', 'noseSneerLeft',
  'noseSneerRight', 'tongueOut'];
const visemes = ['viseme_sil', 'viseme_PP', 'viseme_FF', 'viseme_TH', 'viseme_DD', 'viseme_kk', 'viseme_CH',
  'viseme_SS', 'viseme_nn', 'viseme_RR', 'viseme_aa', 'viseme_E', 'viseme_I', 'viseme_O', 'viseme_U'];
// A cell: a label and either one morph at weight 1 or a VRM expression preset.
let cells = [{ label: 'neutral' }, ...arkit.map((m) => ({ label: m, morph: m })),
  ...visemes.map((m) => ({ label: m, morph: m })),
  ...['happy', 'angry', 'surprised', 'sad'].map((e) => ({ label: `${e} (VRM)`, expression: e }))];
if (args.only) {
  const want = new Set(args.only.split(','));
  cells = cells.filter((c) => want.has(c.label) || want.has(c.morph) || want.has(c.expression));
}

const host = 'http://anima.invalid';
const files = {
  '/three.module.js': path.join(js, 'node_modules/three/build/three.module.js'),
  '/three.core.js': path.join(js, 'node_modules/three/build/three.core.js'),
  '/character.glb': glb,
};
const page_html = `<!doctype html><html><head>
<script type="importmap">{"imports":{"three":"${host}/three.module.js","three/addons/":"${host}/addons/"}}</script>
</head><body style="margin:0;background:#333"></body></html>`;

const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'anima-chromium-'));
// playwright passes the fresh profile as --user-data-dir.
const browser = await chromium.launchPersistentContext(userDataDir, {
  executablePath: chromiumPath,
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
try {
  const page = browser.pages()[0] ?? await browser.newPage();
  page.on('console', (m) => { if (m.type() === 'error') console.error('page:', m.text()); });
  page.on('pageerror', (e) => console.error('page error:', e.message));
  await page.route('**/*', async (route) => {
    const url = new URL(route.request().url());
    if (url.origin !== host) return route.abort();
    if (url.pathname === '/') return route.fulfill({ contentType: 'text/html', body: page_html });
    let file = files[url.pathname];
    if (!file && url.pathname.startsWith('/addons/')) {
      file = path.join(js, 'node_modules/three/examples/jsm', url.pathname.slice('/addons/'.length));
    }
    if (!file || !fs.existsSync(file)) return route.fulfill({ status: 404, body: '' });
    const type = file.endsWith('.js') ? 'text/javascript' : 'application/octet-stream';
    return route.fulfill({ contentType: type, body: fs.readFileSync(file) });
  });
  await page.goto(`${host}/`);
  const dataUrl = await page.evaluate(async ({ cells, cellPx, cols, fov, look }) => {
    const THREE = await import('three');
    const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
    const gltf = await new GLTFLoader().loadAsync('/character.glb');
    const scene = new THREE.Scene();
    scene.add(gltf.scene);
    scene.background = new THREE.Color(0x6b7280);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x554433, 1.2));
    const key = new THREE.DirectionalLight(0xffffff, 2.2);
    key.position.set(0.6, 2.4, 1.6);
    key.target.position.set(0, 1.6, 0);
    scene.add(key, key.target);
    const fill = new THREE.DirectionalLight(0xffffff, 0.8);
    fill.position.set(-1.2, 1.5, 1.0);
    fill.target.position.set(0, 1.6, 0);
    scene.add(fill, fill.target);
    const heads = [];
    scene.traverse((o) => { if (o.morphTargetDictionary && o.morphTargetDictionary.jawOpen !== undefined) heads.push(o); });
    const presets = gltf.parser.json.extensions?.VRMC_vrm?.expressions?.preset ?? {};
    const nodes = gltf.parser.json.nodes;
    const camera = new THREE.PerspectiveCamera(fov, 1, 0.1, 10);
    camera.position.set(look[0], look[1] + 0.007, 0.80);
    camera.lookAt(look[0], look[1], 0);
    const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(1);
    renderer.setSize(cellPx, cellPx);
    const rows = Math.ceil(cells.length / cols);
    const label_px = 18;
    const sheet = document.createElement('canvas');
    sheet.width = cols * cellPx;
    sheet.height = rows * (cellPx + label_px);
    const g = sheet.getContext('2d');
    g.fillStyle = '#222';
    g.fillRect(0, 0, sheet.width, sheet.height);
    g.font = '13px sans-serif';
    g.textAlign = 'center';
    g.textBaseline = 'middle';
    for (let i = 0; i < cells.length; ++i) {
      const c = cells[i];
      for (const h of heads) h.morphTargetInfluences.fill(0);
      const set = (name, w) => {
        for (const h of heads) {
          const t = h.morphTargetDictionary[name];
          if (t !== undefined) h.morphTargetInfluences[t] = Math.min(1, h.morphTargetInfluences[t] + w);
        }
      };
      if (c.morph) set(c.morph, 1);
      if (c.expression) {
        for (const b of presets[c.expression]?.morphTargetBinds ?? []) {
          const names = gltf.parser.json.meshes[nodes[b.node].mesh].extras?.targetNames ?? [];
          set(names[b.index], b.weight);
        }
      }
      renderer.render(scene, camera);
      const x = (i % cols) * cellPx, y = Math.floor(i / cols) * (cellPx + label_px);
      g.drawImage(renderer.domElement, x, y);
      g.fillStyle = '#eee';
      g.fillText(c.label, x + cellPx / 2, y + cellPx + label_px / 2);
    }
    return sheet.toDataURL('image/png');
  }, { cells, cellPx: Number(args.cell), cols: Math.min(Number(args.cols), cells.length), fov: Number(args.fov), look: args.look.split(',').map(Number) });
  fs.mkdirSync(path.dirname(args.out), { recursive: true });
  fs.writeFileSync(args.out, Buffer.from(dataUrl.split(',')[1], 'base64'));
  console.log(`${args.out}: ${cells.length} faces`);
} finally {
  await browser.close();
  fs.rmSync(userDataDir, { recursive: true, force: true });
  fs.rmSync(tmp, { recursive: true, force: true });
}
