#!/usr/bin/env node
// Bundles the viewer (src/main.js with three.js and @pixiv/three-vrm from node_modules) into one
// ES module, which the build embeds into `anima serve` (viewer/embed_assets.cmake). Nothing is
// fetched at run time.
//
// Usage: node viewer/build.mjs [OUT.js]   (default: viewer/dist/viewer.js)
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import * as esbuild from 'esbuild';

const here = path.dirname(fileURLToPath(import.meta.url));
const out = path.resolve(process.argv[2] ?? path.join(here, 'dist/viewer.js'));

try {
  await esbuild.build({
    entryPoints: [path.join(here, 'src/main.js')],
    outfile: out,
    bundle: true,
    format: 'esm',
    target: ['es2020'],
    minify: true,
    // ASCII only: the bundle goes into C++ raw string literals chunk by chunk, and a chunk
    // boundary must never split a UTF-8 sequence.
    charset: 'ascii',
    legalComments: 'none',
    logLevel: 'warning',
  });
} catch {
  process.exit(1);  // esbuild has printed the errors
}
