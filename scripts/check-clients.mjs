// Reads exported BVH and glTF files with three.js's BVHLoader and GLTFLoader, validates the
// glTF files with the Khronos glTF validator, and checks them against what Synergy Studio knows
// of the same walks (run by scripts/check-clients, which says how):
//   node check-clients.mjs MODEL.synergy.json DIR [SCALE]
// DIR holds avatar_<i>.bvh (metres) or crowd.glb / crowd.gltf, and paths.csv of `synergy simulate
// --out`, or the files of `synergy synthesize` (no paths.csv: their Hips path is not checked).
// Checks, per file: the validator reports 0 errors and 0 warnings (glTF); three.js's frame count
// and rate are the file's; every bone's length in every frame is the model skeleton's (times
// SCALE, the avatars' size, default 1) within 1e-6 m (BVH) or 1e-5 m (glTF's floats); where DIR
// has a paths.csv, each avatar's Hips path over the floor (x, -z) is its (x_m, y_m) within 1e-4 m
// (the CSV's 4 decimals); no joint or End Site goes below the floor (y = 0) by more than 1 cm.
// Prints one line per file (per avatar for glTF) and exits 1 on the first failure.
import fs from 'node:fs';
import path from 'node:path';
import * as THREE from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import validator from 'gltf-validator';

// GLTFLoader fetches a .gltf's embedded buffer (a data: URI) as a browser would; node has fetch
// but not the ProgressEvent it reports with.
globalThis.ProgressEvent ??= class ProgressEvent extends Event {
  constructor(type, init = {}) {
    super(type);
    Object.assign(this, init);
  }
};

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

// Every figure's joints carry the skeleton's names; GLTFLoader makes node names unique in its
// scene by appending _1, _2, ... to the second figure's on.
const jointName = (bone) => (boneLength.has(bone.name) ? bone.name : bone.name.replace(/_\d+$/, ''));

// Poses the figures of a glTF file at every key and measures them as check() does the BVH's.
async function checkGltf(file, paths) {
  const bytes = fs.readFileSync(file);
  const report = await validator.validateBytes(new Uint8Array(bytes), { maxIssues: 20 });
  const { numErrors, numWarnings } = report.issues;
  if (numErrors || numWarnings)
    fail(`${file}: the glTF validator reports ${numErrors} errors, ${numWarnings} warnings: ` +
         report.issues.messages.map((m) => `${m.code} ${m.message} ${m.pointer || ''}`).join('; '));
  const data = file.endsWith('.glb') ? bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length) : bytes.toString('utf8');
  const gltf = await new Promise((resolve, reject) => new GLTFLoader().parse(data, '', resolve, reject));
  const scene = gltf.scene;
  if (gltf.animations.length !== 1) fail(`${file}: ${gltf.animations.length} animations, expected one`);
  const clip = gltf.animations[0];
  const times = clip.tracks[0].times;
  const frames = times.length, frameTime = frames > 1 ? times[1] - times[0] : 0;
  const mixer = new THREE.AnimationMixer(scene);
  const action = mixer.clipAction(clip);
  action.setLoop(THREE.LoopOnce);
  action.clampWhenFinished = true;
  action.play();
  const meshes = [];
  scene.traverse((o) => { if (o.isSkinnedMesh) meshes.push(o); });
  if (!meshes.length) fail(`${file}: no skinned mesh`);
  for (const mesh of meshes) {
    const name = mesh.name.replace(/ body$/, '').replace(/_body$/, '');
    const bones = mesh.skeleton.bones;
    const root = bones[0];
    const m = /avatar_(\d+)/.exec(name);
    const path2d = paths && m ? paths.get(Number(m[1])) : null;
    if (path2d && path2d.length !== frames) fail(`${file}: ${frames} keys, paths.csv has ${path2d.length} rows for ${name}`);
    const p = new THREE.Vector3(), q = new THREE.Vector3();
    let worstBone = 0, worstPath = 0, lowest = Infinity, checked = 0;
    action.reset().play();  // the last figure's run left it finished (and clamped)
    for (let f = 0; f < frames; ++f) {
      mixer.setTime(times[f]);
      scene.updateMatrixWorld(true);
      for (const bone of bones) {
        bone.getWorldPosition(p);
        lowest = Math.min(lowest, p.y);
        const expected = boneLength.get(jointName(bone));
        if (expected === undefined || !bone.parent || !bone.parent.isBone) continue;
        bone.parent.getWorldPosition(q);
        worstBone = Math.max(worstBone, Math.abs(p.distanceTo(q) - expected));
        ++checked;
      }
      if (path2d) {
        root.getWorldPosition(p);
        const [, x, y] = path2d[f];
        worstPath = Math.max(worstPath, Math.hypot(p.x - x, -p.z - y));
      }
    }
    const missing = [...boneLength.keys()].filter((n) => !bones.some((b) => jointName(b) === n));
    if (missing.length) fail(`${file}: ${name} has no bone ${missing.join(', ')}`);
    if (!checked) fail(`${file}: ${name}: no bone of the model's skeleton measured`);
    if (worstBone > 1e-5) fail(`${file}: ${name}: a bone's length is ${worstBone} m off the model's`);
    if (path2d && worstPath > 1e-4) fail(`${file}: ${name}: the Hips path is ${worstPath} m off paths.csv`);
    if (lowest < -0.01) fail(`${file}: ${name}: a joint goes ${-lowest} m below the floor`);
    console.log(`${path.basename(file)} ${name}: valid glTF (0 errors, 0 warnings), ${bones.length} bones, ` +
                `${mesh.geometry.attributes.position.count} vertices skinned, ${frames} keys at ` +
                `${(1 / frameTime).toFixed(3)} fps; bone lengths within ${worstBone.toExponential(1)} m, ` +
                `Hips path within ${path2d ? worstPath.toExponential(1) : '-'} m; lowest point ${lowest.toFixed(4)} m`);
  }
}

const files = fs.readdirSync(dir).filter((f) => /\.(bvh|glb|gltf)$/.test(f)).sort();
if (!files.length) fail(`${dir}: no .bvh, .glb or .gltf files`);
const paths = fs.existsSync(path.join(dir, 'paths.csv')) ? readPaths(path.join(dir, 'paths.csv')) : null;
for (const f of files) {
  if (!f.endsWith('.bvh')) {
    await checkGltf(path.join(dir, f), paths);
    continue;
  }
  const m = /^avatar_(\d+)\.bvh$/.exec(f);
  check(path.join(dir, f), paths && m ? paths.get(Number(m[1])) : null);
}
