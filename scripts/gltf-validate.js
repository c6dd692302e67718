#!/usr/bin/env node
// Runs the Khronos glTF-Validator (npm package gltf-validator) on .glb/.vrma files and prints one
// summary line per file: "FILE: errors=E warnings=W infos=I hints=H extensions=a,b" followed by the
// error and warning messages; exits 1 when any file has an error (2: the validator is missing).
//   node scripts/gltf-validate.js [--modules DIR/node_modules] FILE...
// Install the validator with: npm install --prefix DIR gltf-validator
const fs = require('fs');
const path = require('path');
let args = process.argv.slice(2);
let modules = null;
if (args[0] === '--modules') { modules = args[1]; args = args.slice(2); }
let validator;
try {
  validator = require(modules ? path.join(path.resolve(modules), 'gltf-validator') : 'gltf-validator');
} catch (e) {
  console.error('gltf-validate: gltf-validator not found (npm install --prefix DIR gltf-validator): ' + e.message);
  process.exit(2);
}
if (args.length === 0) { console.error('usage: gltf-validate.js [--modules DIR/node_modules] FILE...'); process.exit(2); }
(async () => {
  let failed = false;
  for (const file of args) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), { uri: file, maxIssues: 0 });
    const i = report.issues;
    const ext = (report.info && report.info.extensionsUsed) || [];
    console.log(`${file}: errors=${i.numErrors} warnings=${i.numWarnings} infos=${i.numInfos} hints=${i.numHints} ` +
                `extensions=${ext.join(',') || '-'} validator=${report.validatorVersion}`);
    for (const m of i.messages)
      if (m.severity <= 1) console.log(`  ${m.severity === 0 ? 'error' : 'warning'} ${m.code} ${m.pointer || ''}: ${m.message}`);
    if (i.numErrors > 0) failed = true;
  }
  process.exit(failed ? 1 : 0);
})().catch((e) => { console.error('gltf-validate: ' + e.message); process.exit(2); });
