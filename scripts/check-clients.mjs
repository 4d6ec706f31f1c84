// Reads exported BVH files with three.js's BVHLoader and checks them against what Synergy Studio
// knows of the same walks (run by scripts/check-clients, which says how):
//   node check-clients.mjs MODEL.synergy.json DIR [SCALE]
// DIR holds avatar_<i>.bvh (metres) and paths.csv of `synergy simulate --out`, or the BVH files
// of `synergy synthesize` (no paths.csv: their Hips path is not checked). Checks, per file:
// three.js's frame count and rate are the file's; every bone's length in every frame is the
// model skeleton's (times SCALE, the avatars' size, default 1) within 1e-6 m; where DIR has a
// paths.csv, the Hips path over the floor (x, -z) is its (x_m, y_m) within 1e-4 m (the CSV's 4
// decimals); no joint or End Site goes below the floor (y = 0) by more than 1 cm. Prints one
// line per file and exits 1 on the first failure.
import fs from 'node:fs';
import path from 'node:path';
import * as THREE from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';

const [modelPath, dir, scaleArg] = process.argv.slice(2);
if (!modelPath || !dir) {
  console.error('usage: node check-clients.mjs MODEL.synergy.json DIR [SCALE]');
  process.exit(2);
}
const scale = scaleArg ? Number(scaleArg) : 1;
const model = JSON.parse(fs.readFileSync(modelPath, 'utf8'));
const unitsPerM = 100;  // the bundled model is in centimetres (SimulationOptions::units_per_m)
const boneLength = new Map();  // joint name -> length of the bone from its parent, metres
for (const j of model.skeleton.joints)
  if (j.parent >= 0 && model.skeleton.joints[j.parent].parent >= 0)  // not from the left-out joint_Root
    boneLength.set(j.name, Math.hypot(...j.offset) * scale / unitsPerM);

function fail(message) {
  console.error(`check-clients: FAILED: ${message}`);
  process.exit(1);
}

// paths.csv rows by avatar: [time_s, x_m, y_m]
function readPaths(file) {
  const rows = new Map();
  const lines = fs.readFileSync(file, 'utf8').trim().split('\n');
  for (const line of lines.slice(1)) {
    const [t, a, x, y] = line.split(',').map(Number);
    if (!rows.has(a)) rows.set(a, []);
    rows.get(a).push([t, x, y]);
  }
  return rows;
}

function check(file, path2d) {
  const text = fs.readFileSync(file, 'utf8');
  const { skeleton, clip } = new BVHLoader().parse(text);
  const frames = Number(/Frames:\s*(\d+)/.exec(text)[1]);
  const frameTime = Number(/Frame Time:\s*([0-9.eE+-]+)/.exec(text)[1]);
  const root = skeleton.bones[0];
  const mixer = new THREE.AnimationMixer(root);
  const action = mixer.clipAction(clip);
  action.setLoop(THREE.LoopOnce);  // the last frame is the clip's end, not its start again
  action.clampWhenFinished = true;
  action.play();
  const times = clip.tracks[0].times;
  if (times.length !== frames) fail(`${file}: three.js reads ${times.length} frames, the file says ${frames}`);
  if (Math.abs(times[1] - times[0] - frameTime) > 1e-6)  // three.js keeps times as float32
    fail(`${file}: three.js's frame time ${times[1] - times[0]}, the file's ${frameTime}`);
  if (path2d && path2d.length !== frames) fail(`${file}: ${frames} frames, paths.csv has ${path2d.length} rows`);
  const p = new THREE.Vector3(), q = new THREE.Vector3();
  let worstBone = 0, worstPath = 0, lowest = Infinity;
  for (let f = 0; f < frames; ++f) {
    mixer.setTime(f * frameTime);
    root.updateMatrixWorld(true);
    for (const bone of skeleton.bones) {
      bone.getWorldPosition(p);
      lowest = Math.min(lowest, p.y);
      const expected = boneLength.get(bone.name);
      if (expected === undefined || !bone.parent || !bone.parent.isBone) continue;
      bone.parent.getWorldPosition(q);
      worstBone = Math.max(worstBone, Math.abs(p.distanceTo(q) - expected));
    }
    if (path2d) {
      root.getWorldPosition(p);
      const [, x, y] = path2d[f];
      worstPath = Math.max(worstPath, Math.hypot(p.x - x, -p.z - y));
    }
  }
  const missing = [...boneLength.keys()].filter((n) => !skeleton.bones.some((b) => b.name === n));
  if (missing.length) fail(`${file}: three.js has no bone ${missing.join(', ')}`);
  if (worstBone > 1e-6) fail(`${file}: a bone's length is ${worstBone} m off the model's`);
  if (path2d && worstPath > 1e-4) fail(`${file}: the Hips path is ${worstPath} m off paths.csv`);
  if (lowest < -0.01) fail(`${file}: a joint goes ${-lowest} m below the floor`);
  console.log(`${path.basename(file)}: ${skeleton.bones.length} bones (${boneLength.size + 1} joints and the End Sites), ` +
              `${frames} frames at ${(1 / frameTime).toFixed(3)} fps; bone lengths within ${worstBone.toExponential(1)} m, ` +
              `Hips path within ${path2d ? worstPath.toExponential(1) : '-'} m; lowest point ${lowest.toFixed(4)} m`);
}

const files = fs.readdirSync(dir).filter((f) => f.endsWith('.bvh')).sort();
if (!files.length) fail(`${dir}: no .bvh files`);
const paths = fs.existsSync(path.join(dir, 'paths.csv')) ? readPaths(path.join(dir, 'paths.csv')) : null;
for (const f of files) {
  const m = /^avatar_(\d+)\.bvh$/.exec(f);
  check(path.join(dir, f), paths && m ? paths.get(Number(m[1])) : null);
}
