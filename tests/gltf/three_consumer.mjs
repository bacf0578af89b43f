// three.js's GLTFLoader, in Node, as the consumer of mien's glTF exports (issue 14):
//   node three_consumer.mjs plain|rig MIEN SOURCE_ROOT WORK_DIR THREE_PREFIX
// plain: samples/hello.mien compiled (without visemes, so each morph target is one channel) and
//   exported as .glb on the built-in face; the loader's morph target names must be the timeline's
//   channels, the clip as long as the timeline, and the weights an AnimationMixer plays at frame
//   times and between them equal to the compiled CSV's values (6 decimals; LINEAR between frames).
// rig: a small avatar this script builds (two meshes with ARKit-named targets, one skinned, a
//   Head joint in a hierarchy, two materials with an extension, an animation of its own) is
//   animated with `mien export --rig`, as .glb and .gltf; the clip must play the ARKit export's
//   weights on both meshes and the Live Link export's head angles on the Head joint, composed with
//   its rest pose, while the original nodes, meshes, materials and animation are all still there.
// THREE_PREFIX holds node_modules/three (the build's npm ci for the preview, tools/preview).
// Exits 77 (ctest's skip) when three is not installed there.
import {execFileSync} from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import {pathToFileURL} from 'node:url';

const [mode, mien, root, work, prefix] = process.argv.slice(2);
const threeDir = path.join(prefix || '', 'node_modules', 'three');
if (!fs.existsSync(path.join(threeDir, 'build', 'three.module.js'))) {
  console.log(`SKIP: three is not installed under ${path.resolve(prefix || '.')} (build the target mien_preview_three)`);
  process.exit(77);
}
// three's FileLoader, which GLTFLoader uses for a .gltf's data: URIs, reports progress with the DOM's
// ProgressEvent, which Node 20 lacks (it has Event): the same event, as browsers define it.
if (typeof globalThis.ProgressEvent === 'undefined') {
  globalThis.ProgressEvent = class ProgressEvent extends Event {
    constructor(type, init = {}) {
      super(type);
      Object.assign(this, {lengthComputable: false, loaded: 0, total: 0, ...init});
    }
  };
}
const THREE = await import(pathToFileURL(path.join(threeDir, 'build', 'three.module.js')).href);
const {GLTFLoader} = await import(pathToFileURL(path.join(threeDir, 'examples', 'jsm', 'loaders', 'GLTFLoader.js')).href);

let failures = 0;
function check(ok, what) {
  if (!ok) {
    failures++;
    console.log(`FAIL: ${what}`);
  }
}
function near(a, b, tol, what) {
  check(Math.abs(a - b) <= tol, `${what}: ${a} vs ${b} (tolerance ${tol})`);
}
function run(...args) {
  return execFileSync(mien, args, {cwd: work, env: {...process.env, MIEN_STDLIB: path.join(root, 'stdlib')}, encoding: 'utf8',
                                    stdio: ['ignore', 'pipe', 'pipe']});
}
function load(file) {
  const bytes = fs.readFileSync(path.join(work, file));
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  return new Promise((resolve, reject) => new GLTFLoader().parse(buffer, '', resolve, reject));
}
function csv(file) {
  const [header, ...rows] = fs.readFileSync(path.join(work, file), 'utf8').trim().split('\n');
  const names = header.split(',');
  return rows.map((row) => Object.fromEntries(row.split(',').map((v, i) => [names[i], Number(v)])));
}
function byName(object, name) {
  let found = null;
  object.traverse((o) => { if (o.name === name && !found) found = o; });
  return found;
}

fs.rmSync(work, {recursive: true, force: true});
fs.mkdirSync(work, {recursive: true});

if (mode === 'plain') {
  fs.copyFileSync(path.join(root, 'samples', 'hello.mien'), path.join(work, 'hello.mien'));
  run('compile', 'hello.mien', '-o', 'hello.json', '--no-visemes', '--no-wav');
  run('compile', 'hello.mien', '--format', 'csv', '-o', 'hello.csv', '--no-visemes', '--no-wav');
  run('export', 'hello.json', '--format', 'glb', '-o', 'hello.glb');
  const timeline = JSON.parse(fs.readFileSync(path.join(work, 'hello.json'), 'utf8'));
  const frames = csv('hello.csv');
  const gltf = await load('hello.glb');
  const speaker = timeline.tracks[0].speaker;
  let mesh = null;
  gltf.scene.traverse((o) => { if (o.isMesh && !mesh) mesh = o; });
  check(mesh && mesh.morphTargetDictionary, 'the export has a mesh with morph targets');
  const names = Object.keys(mesh.morphTargetDictionary);
  // The CSV prefixes columns with the speaker only when the timeline has several tracks.
  const column = (n) => (`${speaker}.${n}` in frames[0] ? `${speaker}.${n}` : n);
  const channels = Object.keys(frames[0]).filter((k) => k !== 'time').map((k) => k.replace(`${speaker}.`, ''));
  check(names.length > 0 && names.every((n) => channels.includes(n)),
        `morph target names ${names.join(' ')} are channels of the timeline (${channels.join(' ')})`);
  check(gltf.animations.length === 1 && gltf.animations[0].name === 'hello.mien', 'one clip, named hello.mien');
  const clip = gltf.animations[0];
  const fps = timeline.fps;
  near(clip.duration, (frames.length - 1) / fps, 1e-6, 'clip duration');
  const mixer = new THREE.AnimationMixer(gltf.scene);
  // Played once and held at its end: a repeating clip is back at its first frame at t = duration.
  mixer.clipAction(clip).setLoop(THREE.LoopOnce, 1).play().clampWhenFinished = true;
  const steps = [0, 1, Math.floor(frames.length / 3), Math.floor(frames.length / 2), frames.length - 2, frames.length - 1];
  let compared = 0;
  for (const f of steps) {
    for (const half of [0, 0.5]) {
      if (f + half > frames.length - 1) continue;
      mixer.setTime((f + half) / fps);
      for (const n of names) {
        const key = column(n);
        const expected = half ? (frames[f][key] + frames[f + 1][key]) / 2 : frames[f][key];
        // The CSV has 6 decimals, the weights are float32: 5e-7 + 6e-8 of rounding each way.
        near(mesh.morphTargetInfluences[mesh.morphTargetDictionary[n]], expected, 1.2e-6, `${n} at frame ${f + half}`);
        compared++;
      }
    }
  }
  const moving = names.filter((n) => frames.some((row) => row[column(n)] > 0.1));
  check(moving.length > 0, 'some target moves by more than 0.1 (the comparison sees motion)');
  console.log(`plain: ${names.length} targets, ${compared} weights compared over ${frames.length} frames`);
} else if (mode === 'rig') {
  // ---- the avatar: a JSON document and one binary buffer, as an exporter writes a .glb.
  const chunks = [];
  let length = 0;
  const views = [], accessors = [];
  function add(array, type, count, extra = {}) {
    const bytes = Buffer.from(array.buffer, array.byteOffset, array.byteLength);
    const pad = (4 - (length % 4)) % 4;
    if (pad) { chunks.push(Buffer.alloc(pad)); length += pad; }
    views.push({buffer: 0, byteOffset: length, byteLength: bytes.length, ...(extra.target ? {target: extra.target} : {})});
    chunks.push(bytes);
    length += bytes.length;
    const accessor = {bufferView: views.length - 1, componentType: extra.componentType || 5126, count, type};
    if (extra.min) Object.assign(accessor, {min: extra.min, max: extra.max});
    accessors.push(accessor);
    return accessors.length - 1;
  }
  function bounds(values, n) {
    const min = Array(n).fill(Infinity), max = Array(n).fill(-Infinity);
    values.forEach((v, i) => { min[i % n] = Math.min(min[i % n], Math.fround(v)); max[i % n] = Math.max(max[i % n], Math.fround(v)); });
    return {min, max};
  }
  function vec3(values, target) { return add(new Float32Array(values), 'VEC3', values.length / 3, {target, ...bounds(values, 3)}); }
  const quad = [-0.05, 1.6, 0.1, 0.05, 1.6, 0.1, 0.05, 1.7, 0.1, -0.05, 1.7, 0.1];
  const faceNames = ['jawOpen', 'mouthSmileLeft', 'MouthSmileRight', 'ARKit_eyeBlinkLeft', 'viseme_aa'];
  const facePrimitive = {
    attributes: {
      POSITION: vec3(quad, 34962),
      JOINTS_0: add(new Uint8Array([3, 0, 0, 0, 3, 0, 0, 0, 3, 0, 0, 0, 3, 0, 0, 0]), 'VEC4', 4, {componentType: 5121, target: 34962}),
      WEIGHTS_0: add(new Float32Array([1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0]), 'VEC4', 4, {target: 34962}),
    },
    indices: add(new Uint16Array([0, 1, 2, 0, 2, 3]), 'SCALAR', 6, {componentType: 5123, target: 34963, min: [0], max: [3]}),
    material: 0,
    targets: faceNames.map((_, k) => ({POSITION: vec3([0, -0.001 * (k + 1), 0, 0, 0, 0, 0, 0, 0, 0, 0.001 * (k + 1), 0], 34962)})),
  };
  const teethPrimitive = {
    attributes: {POSITION: vec3([-0.02, -0.05, 0.08, 0.02, -0.05, 0.08, 0, -0.03, 0.08], 34962)},
    material: 1,
    targets: [{POSITION: vec3([0, -0.01, 0, 0, -0.01, 0, 0, 0, 0], 34962)}],
  };
  // Inverse bind matrices of the four joints: their rest world transforms, inverted (translations only
  // matter for the test; the joints' rotations are small).
  const ibm = new Float32Array(64);
  for (let j = 0; j < 4; j++) ibm.set(new THREE.Matrix4().toArray(), j * 16);
  const ibmAccessor = add(ibm, 'MAT4', 4);
  const idleTimes = add(new Float32Array([0, 1]), 'SCALAR', 2, {min: [0], max: [1]});
  const idleValues = add(new Float32Array([0, 0, 0, 1, 0, 0.0499792, 0, 0.9987503]), 'VEC4', 2);
  const spineRest = new THREE.Quaternion().setFromEuler(new THREE.Euler(0.05, 0, 0));
  const neckRest = new THREE.Quaternion().setFromEuler(new THREE.Euler(0.1, 0.2, 0));
  const headRest = new THREE.Quaternion().setFromEuler(new THREE.Euler(-0.15, 0, 0.05));
  const armatureRest = new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(0, 1, 0), 0.3);
  const q = (x) => [x.x, x.y, x.z, x.w];
  const doc = {
    asset: {version: '2.0', generator: 'mien three_consumer.mjs'},
    extensionsUsed: ['KHR_materials_emissive_strength'],
    scene: 0,
    scenes: [{name: 'Scene', nodes: [0, 6]}],
    nodes: [
      {name: 'Armature', rotation: q(armatureRest), children: [1]},
      {name: 'Hips', translation: [0, 1.0, 0], children: [2]},
      {name: 'Spine', translation: [0, 0.3, 0], rotation: q(spineRest), children: [3]},
      {name: 'Neck', translation: [0, 0.2, 0], rotation: q(neckRest), children: [4]},
      {name: 'Head', translation: [0, 0.1, 0], rotation: q(headRest), children: [5]},
      {name: 'Teeth', mesh: 1},
      {name: 'Face', mesh: 0, skin: 0},
    ],
    meshes: [
      {name: 'FaceMesh', primitives: [facePrimitive], weights: [0, 0, 0, 0, 0.3], extras: {targetNames: faceNames}},
      {name: 'TeethMesh', primitives: [teethPrimitive], extras: {targetNames: ['jawOpen']}},
    ],
    materials: [
      {name: 'Skin', pbrMetallicRoughness: {baseColorFactor: [0.8, 0.6, 0.5, 1]}, emissiveFactor: [1, 0, 0],
       extensions: {KHR_materials_emissive_strength: {emissiveStrength: 2}}},
      {name: 'Enamel', pbrMetallicRoughness: {baseColorFactor: [1, 1, 0.95, 1], roughnessFactor: 0.2}},
    ],
    skins: [{name: 'Rig', joints: [1, 2, 3, 4], inverseBindMatrices: ibmAccessor}],
    animations: [{name: 'Idle', samplers: [{input: idleTimes, output: idleValues, interpolation: 'LINEAR'}],
                  channels: [{sampler: 0, target: {node: 2, path: 'rotation'}}]}],
    accessors,
    bufferViews: views,
  };
  const bin = Buffer.concat(chunks);
  const binPadded = Buffer.concat([bin, Buffer.alloc((4 - (bin.length % 4)) % 4)]);
  doc.buffers = [{byteLength: bin.length}];
  let json = Buffer.from(JSON.stringify(doc));
  json = Buffer.concat([json, Buffer.alloc((4 - (json.length % 4)) % 4, 0x20)]);
  const header = Buffer.alloc(12), jsonHeader = Buffer.alloc(8), binHeader = Buffer.alloc(8);
  header.writeUInt32LE(0x46546c67, 0); header.writeUInt32LE(2, 4); header.writeUInt32LE(12 + 8 + json.length + 8 + binPadded.length, 8);
  jsonHeader.writeUInt32LE(json.length, 0); jsonHeader.writeUInt32LE(0x4e4f534a, 4);
  binHeader.writeUInt32LE(binPadded.length, 0); binHeader.writeUInt32LE(0x004e4942, 4);
  fs.writeFileSync(path.join(work, 'avatar.glb'), Buffer.concat([header, jsonHeader, json, binHeader, binPadded]));

  // ---- a script that opens the jaw, smiles, blinks and turns the head.
  fs.writeFileSync(path.join(work, 'talk.mien'), 'Oh [surprise] really? [head_turn_left] Look [smile] over there.\n');
  run('compile', 'talk.mien', '-o', 'talk.json', '--no-wav');
  run('export', 'talk.json', '--format', 'arkit', '-o', 'talk.arkit.csv');
  const timeline = JSON.parse(fs.readFileSync(path.join(work, 'talk.json'), 'utf8'));
  check(timeline.fps === 30 || timeline.fps === 60, `the timeline is at a Live Link rate (${timeline.fps} fps)`);
  run('export', 'talk.json', '--format', 'livelink', '--fps', String(timeline.fps), '-o', 'talk.livelink.csv');
  let stderr = '';
  for (const ext of ['glb', 'gltf']) {
    try {
      execFileSync(mien, ['export', 'talk.json', '--format', ext, '--rig', 'avatar.glb', '-o', `animated.${ext}`],
                   {cwd: work, env: {...process.env, MIEN_STDLIB: path.join(root, 'stdlib')}, encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe']});
    } catch (e) {
      console.log(e.stdout, e.stderr);
      throw e;
    }
  }
  const weights = csv('talk.arkit.csv');
  const angles = csv('talk.livelink.csv');
  const original = await load('avatar.glb');
  for (const file of ['animated.glb', 'animated.gltf']) {
    const gltf = await load(file);
    // The original content is all there.
    for (const name of ['Armature', 'Hips', 'Spine', 'Neck', 'Head', 'Teeth', 'Face'])
      check(byName(gltf.scene, name) !== null, `${file}: node ${name} is kept`);
    const face = byName(gltf.scene, 'Face'), teeth = byName(gltf.scene, 'Teeth');
    check(face && face.isSkinnedMesh && face.skeleton.bones.map((b) => b.name).join() === 'Hips,Spine,Neck,Head',
          `${file}: Face is still skinned to Hips, Spine, Neck, Head`);
    check(face.material.name === 'Skin' && face.material.emissiveIntensity === 2,
          `${file}: material Skin keeps KHR_materials_emissive_strength (emissiveIntensity ${face.material.emissiveIntensity})`);
    check(teeth.material.name === 'Enamel' && Math.abs(teeth.material.roughness - 0.2) < 1e-9, `${file}: material Enamel kept`);
    const before = byName(original.scene, 'Face').geometry.attributes.position.array;
    check(face.geometry.attributes.position.array.every((v, i) => v === before[i]), `${file}: Face's vertices unchanged`);
    check(Object.keys(face.morphTargetDictionary).join() === faceNames.join(), `${file}: Face's target names kept`);
    const names = gltf.animations.map((a) => a.name);
    check(names.length === 2 && names[0] === 'Idle' && names[1] === 'talk.mien', `${file}: clips Idle and talk.mien (${names})`);
    const clip = gltf.animations[1];
    near(clip.duration, (weights.length - 1) / timeline.fps, 1e-6, `${file}: clip duration`);
    const mixer = new THREE.AnimationMixer(gltf.scene);
    const action = mixer.clipAction(clip).setLoop(THREE.LoopOnce, 1);
    action.clampWhenFinished = true;
    action.play();
    const head = byName(gltf.scene, 'Head');
    gltf.scene.updateMatrixWorld(true);
    const restWorld = head.getWorldQuaternion(new THREE.Quaternion());
    const parentWorld = head.parent.getWorldQuaternion(new THREE.Quaternion());
    let turned = 0, smiled = 0;
    const sampled = [];
    for (let f = 0; f < weights.length; f += Math.max(1, Math.floor(weights.length / 25))) sampled.push(f);
    sampled.push(weights.length - 1);
    for (const f of sampled) {
      mixer.setTime(f / timeline.fps);
      gltf.scene.updateMatrixWorld(true);
      const w = weights[f];
      // ARKit CSV: 6 decimals; the glTF weights float32.
      const tol = 1.2e-6;
      near(face.morphTargetInfluences[0], w.jawOpen, tol, `${file}: Face jawOpen at frame ${f}`);
      near(face.morphTargetInfluences[1], w.mouthSmileLeft, tol, `${file}: Face mouthSmileLeft at frame ${f}`);
      near(face.morphTargetInfluences[2], w.mouthSmileRight, tol, `${file}: Face MouthSmileRight at frame ${f}`);
      near(face.morphTargetInfluences[3], w.eyeBlinkLeft, tol, `${file}: Face ARKit_eyeBlinkLeft at frame ${f}`);
      near(face.morphTargetInfluences[4], 0.3, 1e-7, `${file}: viseme_aa stays at its rest weight at frame ${f}`);
      near(teeth.morphTargetInfluences[0], w.jawOpen, tol, `${file}: Teeth jawOpen at frame ${f}`);
      // The head: the Live Link angles about the scene's axes (+Y up, the face towards +Z),
      // applied to the head's rest orientation in the world.
      const a = angles[f];
      const turn = new THREE.Quaternion().setFromEuler(new THREE.Euler(a.HeadPitch, a.HeadYaw, -a.HeadRoll, 'YXZ'));
      const expected = turn.clone().multiply(restWorld);
      const actual = head.getWorldQuaternion(new THREE.Quaternion());
      near(Math.abs(actual.dot(expected)), 1, 2e-6, `${file}: head orientation at frame ${f}`);
      check(head.parent.getWorldQuaternion(new THREE.Quaternion()).angleTo(parentWorld) < 1e-6,
            `${file}: the neck is not moved by the new clip at frame ${f}`);
      if (Math.abs(a.HeadYaw) > 0.05) turned++;
      if (w.mouthSmileLeft > 0.1) smiled++;
    }
    check(turned > 0 && smiled > 0, `${file}: the sampled frames include a head turn (${turned}) and a smile (${smiled})`);
    console.log(`${file}: ${gltf.animations.length} clips, ${weights.length} frames; turned ${turned}, smiled ${smiled}`);
  }
} else {
  console.error('usage: node three_consumer.mjs plain|rig MIEN SOURCE_ROOT WORK_DIR THREE_PREFIX');
  process.exit(2);
}
if (failures) {
  console.log(`${failures} check(s) failed`);
  process.exit(1);
}
console.log('ok');
