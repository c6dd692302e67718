#!/usr/bin/env node
// Loads a .vrma with three.js's GLTFLoader and pixiv's VRMAnimationLoaderPlugin (npm packages
// three, @pixiv/three-vrm-animation: what three-vrm uses to play VRM animation on an avatar) and
// prints the humanoid tracks it found; exits 1 when it finds none or warns (e.g. not a T-pose).
//   node scripts/vrma-three-check.mjs DIR/node_modules FILE.vrma...
// Install with: npm install --prefix DIR three @pixiv/three-vrm-animation
import fs from 'fs';
import path from 'path';
import { pathToFileURL } from 'url';

const [modules, ...files] = process.argv.slice(2);
if (!modules || files.length === 0) {
  console.error('usage: vrma-three-check.mjs DIR/node_modules FILE.vrma...');
  process.exit(2);
}
const url = (p) => pathToFileURL(path.join(path.resolve(modules), p)).href;
let GLTFLoader, VRMAnimationLoaderPlugin;
try {
  ({ GLTFLoader } = await import(url('three/examples/jsm/loaders/GLTFLoader.js')));
  ({ VRMAnimationLoaderPlugin } = await import(url('@pixiv/three-vrm-animation/lib/three-vrm-animation.module.js')));
} catch (e) {
  console.error('vrma-three-check: three / @pixiv/three-vrm-animation not found: ' + e.message);
  process.exit(2);
}
const warnings = [];
console.warn = (...a) => warnings.push(a.join(' '));
let failed = false;
for (const file of files) {
  const buf = fs.readFileSync(file);
  const ab = buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength);
  const loader = new GLTFLoader();
  loader.register((parser) => new VRMAnimationLoaderPlugin(parser));
  warnings.length = 0;
  const gltf = await new Promise((resolve, reject) => loader.parse(ab, '', resolve, reject));
  const a = (gltf.userData.vrmAnimations || [])[0];
  if (!a) {
    console.log(`${file}: no VRM animation found`);
    failed = true;
    continue;
  }
  const hips = a.humanoidTracks.translation.get('hips');
  console.log(`${file}: three-vrm-animation duration=${a.duration.toFixed(3)} rotation_tracks=${a.humanoidTracks.rotation.size} ` +
              `translation_tracks=${a.humanoidTracks.translation.size} hips_keys=${hips ? hips.times.length : 0} ` +
              `rest_hips_y=${a.restHipsPosition.y.toFixed(3)} warnings=${warnings.length}`);
  for (const w of warnings) console.log('  warning ' + w);
  if (warnings.length > 0 || a.humanoidTracks.rotation.size === 0) failed = true;
}
process.exit(failed ? 1 : 0);
