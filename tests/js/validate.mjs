// Runs the Khronos glTF validator (npm gltf-validator) on one GLB and prints a one-line JSON
// summary: {"errors":N,"warnings":N,"infos":N,"hints":N,"messages":[{"severity","code","pointer","message"}]}.
// Exit status 0 when the file has no errors, 1 when it has, 2 when it could not be read.
// Usage: node validate.mjs FILE.glb
import fs from 'node:fs';
import validator from 'gltf-validator';

const file = process.argv[2];
if (!file) {
  console.error('usage: node validate.mjs FILE.glb');
  process.exit(2);
}
let bytes;
try {
  bytes = new Uint8Array(fs.readFileSync(file));
} catch (e) {
  console.error(`${file}: ${e.message}`);
  process.exit(2);
}
const report = await validator.validateBytes(bytes, { maxIssues: 1000 });
const issues = report.issues;
const messages = issues.messages.map((m) => ({
  severity: m.severity, code: m.code, pointer: m.pointer ?? '', message: m.message,
}));
console.log(JSON.stringify({
  errors: issues.numErrors, warnings: issues.numWarnings, infos: issues.numInfos, hints: issues.numHints, messages,
}));
// exitCode, not exit(): exit() would cut off stdout when it is a pipe.
process.exitCode = issues.numErrors > 0 ? 1 : 0;
