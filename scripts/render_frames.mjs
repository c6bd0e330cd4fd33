#!/usr/bin/env node
// Renders frames of a realized GLB as a viewer shows them: three.js (tests/js/node_modules) in
// Debian's headless Chromium, driven by playwright-core (no browser download), the file's first
// animation played by an AnimationMixer and sampled at the given times, labelled, side by side.
//
// Usage: node scripts/render_frames.mjs FILE.glb T1,T2,... OUT.png [--view front|three|side|face] [--cell PX]
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const js = path.join(root, 'tests/js');
const [glb, timesArg, out, ...rest] = process.argv.slice(2);
const opts = { view: 'front', cell: 320 };
for (let i = 0; i + 1 < rest.length; i += 2) opts[rest[i].replace(/^--/, '')] = rest[i + 1];
if (!glb || !timesArg || !out) {
  console.error('usage: node scripts/render_frames.mjs FILE.glb T1,T2,... OUT.png [--view front|three|side|face] [--cell PX]');
  process.exit(2);
}
const times = timesArg.split(',').map(Number);
const require = createRequire(path.join(js, 'package.json'));
const { chromium } = require('playwright-core');
const host = 'http://anima.invalid';
const html = `<!doctype html><html><head>
<script type="importmap">{"imports":{"three":"${host}/three.module.js","three/addons/":"${host}/addons/"}}</script>
</head><body style="margin:0"></body></html>`;
const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'anima-chromium-'));
const browser = await chromium.launchPersistentContext(userDataDir, {
  executablePath: '/usr/bin/chromium', headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
try {
  const page = browser.pages()[0] ?? await browser.newPage();
  page.on('pageerror', (e) => console.error('page error:', e.message));
  await page.route('**/*', async (route) => {
    const url = new URL(route.request().url());
    if (url.origin !== host) return route.abort();
    if (url.pathname === '/') return route.fulfill({ contentType: 'text/html', body: html });
    let file = null;
    if (url.pathname === '/three.module.js') file = path.join(js, 'node_modules/three/build/three.module.js');
    else if (url.pathname === '/three.core.js') file = path.join(js, 'node_modules/three/build/three.core.js');
    else if (url.pathname === '/file.glb') file = glb;
    else if (url.pathname.startsWith('/addons/')) file = path.join(js, 'node_modules/three/examples/jsm', url.pathname.slice(8));
    if (!file || !fs.existsSync(file)) return route.fulfill({ status: 404, body: '' });
    return route.fulfill({ contentType: file.endsWith('.js') ? 'text/javascript' : 'application/octet-stream', body: fs.readFileSync(file) });
  });
  await page.goto(`${host}/`);
  const dataUrl = await page.evaluate(async ({ times, cell, view }) => {
    const THREE = await import('three');
    const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
    const gltf = await new GLTFLoader().loadAsync('/file.glb');
    const scene = new THREE.Scene();
    scene.add(gltf.scene);
    scene.background = new THREE.Color(0x6b7280);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x554433, 1.3));
    const key = new THREE.DirectionalLight(0xffffff, 2.0);
    key.position.set(1.0, 3.0, 2.5);
    scene.add(key);
    const grid = new THREE.GridHelper(4, 8, 0x333333, 0x555555);
    scene.add(grid);
    const mixer = new THREE.AnimationMixer(gltf.scene);
    const action = gltf.animations.length ? mixer.clipAction(gltf.animations[0]) : null;
    if (action) action.play();
    const camera = new THREE.PerspectiveCamera(view === 'face' ? 14 : 30, 0.75, 0.1, 20);
    if (view === 'side') { camera.position.set(3.2, 1.2, 0.3); camera.lookAt(0, 0.95, 0.3); }
    else if (view === 'face') { camera.position.set(0, 1.6, 1.2); camera.lookAt(0, 1.58, 0); }
    else if (view === 'three') { camera.position.set(2.2, 1.5, 2.8); camera.lookAt(0, 1.0, 0.2); }
    else { camera.position.set(0.4, 1.3, 3.6); camera.lookAt(0, 0.95, 0); }
    const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    const h = Math.round(cell / 0.75);
    renderer.setSize(cell, h);
    const sheet = document.createElement('canvas');
    sheet.width = cell * times.length; sheet.height = h + 20;
    const g = sheet.getContext('2d');
    g.fillStyle = '#222'; g.fillRect(0, 0, sheet.width, sheet.height);
    g.font = '14px sans-serif'; g.textAlign = 'center'; g.fillStyle = '#eee';
    for (let i = 0; i < times.length; ++i) {
      if (action) { mixer.setTime(times[i]); }
      gltf.scene.updateMatrixWorld(true);
      renderer.render(scene, camera);
      g.drawImage(renderer.domElement, i * cell, 0);
      g.fillText(times[i].toFixed(2) + ' s', i * cell + cell / 2, h + 14);
    }
    return sheet.toDataURL('image/png');
  }, { times, cell: Number(opts.cell), view: opts.view });
  fs.writeFileSync(out, Buffer.from(dataUrl.split(',')[1], 'base64'));
  console.log(`${out}: ${times.length} frames`);
} finally {
  await browser.close();
  fs.rmSync(userDataDir, { recursive: true, force: true });
}
