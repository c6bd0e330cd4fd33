#!/usr/bin/env node
// A stand-in for `anima serve` that speaks docs/SERVER.md well enough to develop the viewer
// against: the page and its bundle, a GLB, the hello, 30 fps pose frames (the file's rest pose,
// the right upper arm raised through each gesture's phases), plans, feedback at the planned
// times, a REPLACE that ends what runs, a speech's audio (a tone). It is no oracle of the real
// server's timing; the browser test runs against the real one.
//
// Usage: node tests/js/viewer/mock_server.mjs --html viewer/index.html --bundle BUNDLE.js --glb CHAR.glb [--port 0]
import fs from 'node:fs';
import http from 'node:http';
import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const require = createRequire(path.join(path.dirname(fileURLToPath(import.meta.url)), '../package.json'));
const { WebSocketServer } = require('ws');

const args = Object.fromEntries(process.argv.slice(2).reduce((pairs, a, i, all) =>
  (a.startsWith('--') ? [...pairs, [a.slice(2), all[i + 1]]] : pairs), []));
const glb = fs.readFileSync(args.glb);
const html = fs.readFileSync(args.html, 'utf8');
const bundle = fs.readFileSync(args.bundle);
const ns = 'xmlns="http://www.bml-initiative.org/bml/bml-1.0"';
const t0 = performance.now();
const now = () => (performance.now() - t0) / 1000;

// The character as the hello describes it, from the GLB's JSON chunk.
const gltf = JSON.parse(glb.subarray(20, 20 + glb.readUInt32LE(12)).toString());
const human = gltf.extensions?.VRMC_vrm?.humanoid?.humanBones ?? {};
const bones = Object.keys(human);
const character = {
  index: 0, id: 'anima', position: [0, 0, 0], bones,
  nodes: bones.map((b) => gltf.nodes[human[b].node].name),
  meshes: gltf.nodes.filter((n) => n.mesh !== undefined && gltf.meshes[n.mesh].extras?.targetNames)
    .map((n) => ({ node: n.name, targets: gltf.meshes[n.mesh].extras.targetNames })),
};
const rest = bones.map((b) => gltf.nodes[human[b].node].rotation ?? [0, 0, 0, 1]);
const hipsRest = gltf.nodes[human.hips?.node ?? 0].translation ?? [0, 0, 0];
const morphCount = character.meshes.reduce((n, m) => n + m.targets.length, 0);

const audio = new Map();
const blocks = [];  // { plan, timers, client }
let nextAudio = 1;

const server = http.createServer((req, res) => {
  const url = new URL(req.url, 'http://x');
  const send = (type, body) => { res.writeHead(200, { 'content-type': type }); res.end(body); };
  if (url.pathname === '/') return send('text/html; charset=utf-8', html);
  if (url.pathname === '/viewer.js') return send('text/javascript', bundle);
  if (url.pathname === '/character.glb') return send('model/gltf-binary', glb);
  if (url.pathname === '/health') return send('text/plain', 'ok');
  const wav = /^\/audio\/(\d+)\.wav$/.exec(url.pathname);
  if (wav && audio.has(Number(wav[1]))) return send('audio/wav', audio.get(Number(wav[1])));
  res.writeHead(404); res.end();
});
const wss = new WebSocketServer({ server });
const clients = new Set();

wss.on('connection', (ws) => {
  const client = { ws, poses: false, plans: false, feedback: 'own' };
  clients.add(client);
  ws.on('close', () => clients.delete(client));
  ws.send(JSON.stringify({ type: 'hello', anima: 'serve/1', version: 'mock', time: now(), fps: 30,
                           character_url: '/character.glb', characters: [character] }));
  ws.on('message', (data, binary) => {
    const text = binary ? '' : data.toString();
    if (text.trimStart().startsWith('{')) {
      const m = JSON.parse(text);
      if (m.subscribe) Object.assign(client, m.subscribe);
      if ('ping' in m) ws.send(JSON.stringify({ type: 'pong', pong: m.ping, time: now() }));
    } else if (text.trimStart().startsWith('<')) {
      submit(client, text);
    } else {
      ws.send(JSON.stringify({ type: 'error', error: 'not markup or JSON', code: 'BAD_FRAME' }));
    }
  });
});

function attr(text, name) { return new RegExp(`\\s${name}="([^"]*)"`).exec(text)?.[1]; }

function submit(client, text) {
  const t = now();
  const root = /<bml\b[^>]*>/.exec(text)?.[0] ?? '';
  const id = attr(root, 'id') ?? 'bml';
  const composition = (attr(root, 'composition') ?? 'MERGE').toUpperCase();
  if (composition === 'REPLACE') for (const b of blocks) if (b.plan.end > t) interrupt(b, t);
  const behaviors = [];
  for (const [el] of text.matchAll(/<(gesture|head)\b[^>]*>/g)) {
    const num = (n, d) => (Number.isFinite(Number(attr(el, n))) ? t + Number(attr(el, n)) : d);
    const start = num('start', t + 0.2);
    const strokeStart = num('strokeStart', start + 0.3);
    const strokeEnd = num('strokeEnd', strokeStart + 0.3);
    const end = num('end', strokeEnd + 0.5);
    const relax = Math.min(end, strokeEnd + 0.1);
    behaviors.push({ id: attr(el, 'id'), type: /<(\w+)/.exec(el)[1], lexeme: attr(el, 'lexeme'),
      sync: { start, ready: start + (strokeStart - start) / 2, strokeStart,
              stroke: strokeStart + (strokeEnd - strokeStart) / 2, strokeEnd, relax, end } });
  }
  if (/<speech\b/.test(text)) {
    const n = nextAudio++;
    audio.set(n, tone(1.2));
    behaviors.push({ id: attr(/<speech\b[^>]*>/.exec(text)[0], 'id'), type: 'speech', text: 'mock speech',
                     sync: { start: t, mid: t + 0.6, end: t + 1.2 } });
    broadcast('plans', { type: 'speech', id: `${id}:s1`, character: 'anima', start: t, duration: 1.2, url: `/audio/${n}.wav` });
  }
  const end = Math.max(t, ...behaviors.map((b) => b.sync.end));
  const plan = { id, character: 'anima', composition, submitted: t, start: t, end, status: 'PENDING', behaviors };
  const block = { plan, timers: [], client };
  blocks.push(block);
  client.ws.send(JSON.stringify({ type: 'submitted', time: t, ok: true, blocks: [id], diagnostics: [] }));
  broadcast('plans', { type: 'plan', block: id, plan });
  feedback(block, `<predictionFeedback ${ns} characterId="anima"><bml id="${id}" globalStart="${t.toFixed(3)}" globalEnd="${end.toFixed(3)}"/></predictionFeedback>`);
  at(block, t, () => `<blockProgress ${ns} id="${id}:start" globalTime="${t.toFixed(3)}" characterId="anima"/>`);
  for (const b of behaviors) {
    for (const [s, time] of Object.entries(b.sync)) {
      at(block, time, () => `<syncPointProgress ${ns} id="${id}:${b.id}:${s}" time="${(time - t).toFixed(3)}" globalTime="${time.toFixed(3)}" characterId="anima"/>`);
    }
  }
  at(block, end, () => { block.plan.status = 'DONE'; return `<blockProgress ${ns} id="${id}:end" globalTime="${end.toFixed(3)}" characterId="anima"/>`; });
}

function at(block, time, line) {
  block.timers.push(setTimeout(() => feedback(block, line()), Math.max(0, (time - now()) * 1000)));
}

function interrupt(block, t) {
  for (const timer of block.timers) clearTimeout(timer);
  const end = t + 0.3;
  block.plan = { ...block.plan, end, status: 'INTERRUPTED',
    behaviors: block.plan.behaviors.map((b) => ({ ...b, sync: Object.fromEntries(Object.entries(b.sync).map(([k, v]) => [k, Math.min(v, end)])) })) };
  broadcast('plans', { type: 'plan', block: block.plan.id, plan: block.plan });
  at(block, end, () => `<blockProgress ${ns} id="${block.plan.id}:end" globalTime="${end.toFixed(3)}" characterId="anima"/>`);
}

function feedback(block, line) {
  for (const c of clients) if (c === block.client || c.feedback === 'all') c.ws.send(line);
}

function broadcast(flag, message) {
  for (const c of clients) if (c[flag]) c.ws.send(JSON.stringify(message));
}

// How far the right arm is raised at time t: 0 at a gesture's start, 1 from strokeStart to
// strokeEnd, 0 again at its end.
function raise(t) {
  let w = 0;
  for (const { plan } of blocks) {
    for (const b of plan.behaviors) {
      if (b.type !== 'gesture') continue;
      const s = b.sync;
      const ramp = (a, z) => (z > a ? Math.min(1, Math.max(0, (t - a) / (z - a))) : 1);
      if (t >= s.start && t <= s.end) w = Math.max(w, t < s.strokeStart ? ramp(s.start, s.strokeStart) : t <= s.strokeEnd ? 1 : 1 - ramp(s.strokeEnd, s.end));
    }
  }
  return w;
}

let frame = 0;
const arm = bones.indexOf('rightUpperArm');
setInterval(() => {
  const t = now();
  const size = 20 + 4 + 16 * bones.length + 12 + 4 * morphCount;
  const buf = Buffer.alloc(size);
  buf.write('APOS', 0, 'latin1');
  buf.writeUInt32LE(frame++, 4);
  buf.writeDoubleLE(t, 8);
  buf.writeUInt16LE(1, 16);
  buf.writeUInt16LE(bones.length, 20);
  buf.writeUInt16LE(morphCount, 22);
  let p = 24;
  const lift = raise(t) * 1.2;  // radians about the arm's forward axis
  bones.forEach((_, i) => {
    let q = rest[i];
    if (i === arm && lift > 0) q = multiply(q, [0, 0, Math.sin(lift / 2), Math.cos(lift / 2)]);
    for (const v of q) { buf.writeFloatLE(v, p); p += 4; }
  });
  for (const v of hipsRest) { buf.writeFloatLE(v, p); p += 4; }
  for (const c of clients) if (c.poses && c.ws.bufferedAmount < 1 << 20) c.ws.send(buf);
}, 1000 / 30);

function multiply([ax, ay, az, aw], [bx, by, bz, bw]) {
  return [aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
          aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz];
}

function tone(seconds) {
  const rate = 16000, n = Math.round(rate * seconds);
  const wav = Buffer.alloc(44 + 2 * n);
  wav.write('RIFF', 0); wav.writeUInt32LE(36 + 2 * n, 4); wav.write('WAVEfmt ', 8);
  wav.writeUInt32LE(16, 16); wav.writeUInt16LE(1, 20); wav.writeUInt16LE(1, 22);
  wav.writeUInt32LE(rate, 24); wav.writeUInt32LE(2 * rate, 28); wav.writeUInt16LE(2, 32);
  wav.writeUInt16LE(16, 34); wav.write('data', 36); wav.writeUInt32LE(2 * n, 40);
  for (let i = 0; i < n; ++i) wav.writeInt16LE(Math.round(3000 * Math.sin(2 * Math.PI * 220 * i / rate)), 44 + 2 * i);
  return wav;
}

server.listen(Number(args.port ?? 0), '127.0.0.1', () => {
  console.error(`anima: listening on http://127.0.0.1:${server.address().port}/`);
});
