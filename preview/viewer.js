// Mien preview viewer: reads the preview bundle (docs/preview-bundle.md) from the page, shows the
// face animated by the bundle's per-frame morph weights, the script with the current word and
// active emblems, the AU curves and the diagnostics. It does no AU maths: the compiler already
// turned the timeline into morph weights, so what the page shows is what `mien render` renders.
import * as THREE from 'three';

const READY_TITLE = 'mien-ready';
const BUSY_TITLE = 'mien preview';

// ---------------------------------------------------------------------------------------------
// Bundle decoding and checking. Every error names the member, so a bad bundle from the C++ side
// shows what is wrong instead of a blank canvas.

class BundleError extends Error {}

function fail(path, what) { throw new BundleError(`bundle: ${path}: ${what}`); }

function bytesOf(b64, path) {
  if (typeof b64 !== 'string') fail(path, 'expected a base64 string');
  let bin;
  try { bin = atob(b64); } catch (e) { fail(path, 'not valid base64'); }
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

// Typed views assume a little-endian host, which every browser that runs WebGL 2 is.
function typed(Kind, b64, path, count) {
  const bytes = bytesOf(b64, path);
  if (bytes.byteLength % Kind.BYTES_PER_ELEMENT) fail(path, `byte length ${bytes.byteLength} is not a multiple of ${Kind.BYTES_PER_ELEMENT}`);
  const arr = new Kind(bytes.buffer);
  if (count !== undefined && arr.length !== count) fail(path, `has ${arr.length} values, expected ${count}`);
  return arr;
}

function num(v, path, lo = -Infinity, hi = Infinity) {
  if (typeof v !== 'number' || !Number.isFinite(v) || v < lo || v > hi) fail(path, `expected a number in [${lo}, ${hi}], got ${JSON.stringify(v)}`);
  return v;
}

function int(v, path, lo = 0, hi = Number.MAX_SAFE_INTEGER) {
  if (!Number.isInteger(v) || v < lo || v > hi) fail(path, `expected an integer in [${lo}, ${hi}], got ${JSON.stringify(v)}`);
  return v;
}

function str(v, path) {
  if (typeof v !== 'string') fail(path, `expected a string, got ${JSON.stringify(v)}`);
  return v;
}

function arr(v, path) {
  if (!Array.isArray(v)) fail(path, 'expected an array');
  return v;
}

function range(v, path) {
  if (v === undefined) return null;
  if (!Array.isArray(v) || v.length !== 2) fail(path, 'expected [begin, end]');
  const b = int(v[0], path + '[0]'), e = int(v[1], path + '[1]');
  if (e < b) fail(path, 'end before begin');
  return [b, e];
}

const ROLES = ['skin', 'eye', 'cornea', 'teeth', 'mouth', 'cavity', 'lashes', 'hidden'];

export function decodeBundle(b) {
  if (!b || b.format !== 'mien-preview-bundle') fail('format', 'expected "mien-preview-bundle"');
  if (b.version !== 1) fail('version', `this page reads version 1, got ${JSON.stringify(b.version)}`);
  const fps = num(b.fps, 'fps', 1e-6, 1000);
  const duration = num(b.duration, 'duration', 0, 86400);
  const frames = int(b.frames, 'frames', 1);
  if (frames !== Math.floor(duration * fps + 1e-9) + 1) fail('frames', `expected floor(duration * fps) + 1 = ${Math.floor(duration * fps + 1e-9) + 1}, got ${frames}`);

  const m = b.mesh || fail('mesh', 'missing');
  const nv = int(m.vertices, 'mesh.vertices', 1);
  const positions = typed(Float32Array, m.positions, 'mesh.positions', nv * 3);
  const indices = typed(Uint32Array, m.indices, 'mesh.indices');
  if (indices.length % 3) fail('mesh.indices', 'length is not a multiple of 3');
  for (let i = 0; i < indices.length; i++) if (indices[i] >= nv) fail('mesh.indices', `index ${indices[i]} at ${i} is not below mesh.vertices = ${nv}`);
  const mesh = { vertices: nv, positions, indices, parts: null, triangleParts: null, partRoles: null, uvs: null };
  if (m.uvs !== undefined) mesh.uvs = typed(Float32Array, m.uvs, 'mesh.uvs', nv * 2);
  if (m.parts !== undefined || m.triangle_parts !== undefined) {
    const roles = arr(m.part_roles, 'mesh.part_roles');
    mesh.partRoles = roles.map((r, i) => {
      str(r, `mesh.part_roles[${i}]`);
      if (!ROLES.includes(r)) fail(`mesh.part_roles[${i}]`, `unknown role "${r}" (known: ${ROLES.join(', ')})`);
      return r;
    });
    const checkIds = (ids, path) => { for (let i = 0; i < ids.length; i++) if (ids[i] >= roles.length) fail(path, `part ${ids[i]} at ${i} has no entry in mesh.part_roles`); return ids; };
    if (m.parts !== undefined) mesh.parts = checkIds(typed(Uint8Array, m.parts, 'mesh.parts', nv), 'mesh.parts');
    if (m.triangle_parts !== undefined) mesh.triangleParts = checkIds(typed(Uint8Array, m.triangle_parts, 'mesh.triangle_parts', indices.length / 3), 'mesh.triangle_parts');
  }

  const morphs = arr(b.morphs || [], 'morphs').map((t, k) => {
    const p = `morphs[${k}]`;
    const name = str(t.name, p + '.name');
    if (t.indices !== undefined) {
      const idx = typed(Uint32Array, t.indices, p + '.indices');
      for (let i = 0; i < idx.length; i++) if (idx[i] >= nv) fail(p + '.indices', `vertex ${idx[i]} is not below ${nv}`);
      return { name, indices: idx, deltas: typed(Float32Array, t.deltas, p + '.deltas', idx.length * 3) };
    }
    return { name, indices: null, deltas: typed(Float32Array, t.deltas, p + '.deltas', nv * 3) };
  });

  const tracks = arr(b.tracks, 'tracks').map((tr, ti) => {
    const p = `tracks[${ti}]`;
    const words = arr(tr.words || [], p + '.words').map((w, i) => ({
      text: str(w.text, `${p}.words[${i}].text`),
      start: num(w.start, `${p}.words[${i}].start`), end: num(w.end, `${p}.words[${i}].end`),
      source: range(w.source, `${p}.words[${i}].source`),
    }));
    const emblems = arr(tr.emblems || [], p + '.emblems').map((e, i) => {
      const q = `${p}.emblems[${i}]`;
      const o = { name: str(e.name, q + '.name'), start: num(e.start, q + '.start'), apex: num(e.apex, q + '.apex'),
        relax: e.relax === undefined ? null : num(e.relax, q + '.relax'), end: num(e.end, q + '.end'), source: range(e.source, q + '.source') };
      if (!(o.start <= o.apex && o.apex <= o.end)) fail(q, 'expected start <= apex <= end');
      return o;
    });
    const channels = arr(tr.channels || [], p + '.channels').map((c, i) => {
      const q = `${p}.channels[${i}]`;
      const side = c.side === undefined ? '' : str(c.side, q + '.side');
      if (!['', 'L', 'R'].includes(side)) fail(q + '.side', 'expected "", "L" or "R"');
      const instances = arr(c.instances || [], q + '.instances').map((x, j) => {
        int(x, `${q}.instances[${j}]`, 0, emblems.length - 1);
        return x;
      });
      return { au: int(c.au, q + '.au', 0, 999), side, samples: typed(Float32Array, c.samples, q + '.samples', frames), instances };
    });
    const weights = morphs.length ? typed(Float32Array, tr.weights, p + '.weights', frames * morphs.length) : new Float32Array(0);
    return { speaker: tr.speaker === undefined ? `track ${ti + 1}` : str(tr.speaker, p + '.speaker'), words, emblems, channels, weights };
  });
  if (!tracks.length) fail('tracks', 'needs at least one track');

  const script = b.script ? { file: b.script.file === undefined ? '' : str(b.script.file, 'script.file'), text: str(b.script.text, 'script.text') } : null;
  const diagnostics = arr(b.diagnostics || [], 'diagnostics').map((d, i) => {
    const q = `diagnostics[${i}]`;
    const o = { severity: str(d.severity, q + '.severity'), code: d.code === undefined ? '' : str(d.code, q + '.code'), message: str(d.message, q + '.message'),
      file: d.file === undefined ? '' : str(d.file, q + '.file'), line: d.line === undefined ? null : int(d.line, q + '.line', 1),
      column: d.column === undefined ? null : int(d.column, q + '.column', 1),
      endLine: d.end_line === undefined ? null : int(d.end_line, q + '.end_line', 1), endColumn: d.end_column === undefined ? null : int(d.end_column, q + '.end_column', 1) };
    if (!['error', 'warning', 'note'].includes(o.severity)) fail(q + '.severity', 'expected "error", "warning" or "note"');
    return o;
  });
  let audio = null;
  if (b.audio !== undefined) {
    const mime = str(b.audio.mime, 'audio.mime');
    audio = { mime, bytes: bytesOf(b.audio.data, 'audio.data') };
  }
  const inspect = b.inspect === undefined ? null : decodeInspect(b.inspect, nv);
  return { title: b.title === undefined ? (script && script.file) || 'mien preview' : str(b.title, 'title'), fps, duration, frames, mesh, morphs, tracks, script, diagnostics, audio, inspect };
}

// The model made visible (docs/preview-bundle.md, "inspect"): per unit phi (V) and Psi (V x 3)
// as the runtime computed them, the arrow vertices, and the true shapes' errors and figures.
function decodeInspect(x, nv) {
  const units = arr(x.units, 'inspect.units').map((u, k) => {
    const p = `inspect.units[${k}]`;
    const o = { name: str(u.name, p + '.name'), form: str(u.form, p + '.form'), method: u.method === undefined ? '' : str(u.method, p + '.method'),
      phi: typed(Float32Array, u.phi, p + '.phi', nv), psi: typed(Float32Array, u.psi, p + '.psi', nv * 3), arrows: typed(Uint32Array, u.arrows, p + '.arrows') };
    for (let i = 0; i < o.arrows.length; i++) if (o.arrows[i] >= nv) fail(p + '.arrows', `vertex ${o.arrows[i]} is not below ${nv}`);
    o.maxPhi = 0;
    for (let i = 0; i < nv; i++) { if (!(o.phi[i] >= 0)) fail(p + '.phi', `value ${o.phi[i]} at ${i} is not >= 0`); if (o.phi[i] > o.maxPhi) o.maxPhi = o.phi[i]; }
    o.truths = arr(u.truths || [], p + '.truths').map((t, j) => {
      const q = `${p}.truths[${j}]`;
      if (!t.row || typeof t.row !== 'object') fail(q + '.row', 'missing');
      const e = { row: t.row, vertices: null, errors: null, maxError: 0 };
      if (t.vertices !== undefined) {
        e.vertices = typed(Uint32Array, t.vertices, q + '.vertices');
        e.errors = typed(Float32Array, t.errors, q + '.errors', e.vertices.length);
        for (let i = 0; i < e.vertices.length; i++) {
          if (e.vertices[i] >= nv) fail(q + '.vertices', `vertex ${e.vertices[i]} is not below ${nv}`);
          if (e.errors[i] > e.maxError) e.maxError = e.errors[i];
        }
      }
      return e;
    });
    return o;
  });
  if (!units.length) fail('inspect.units', 'needs at least one unit');
  return { lengthUnit: x.length_unit === undefined ? '' : str(x.length_unit, 'inspect.length_unit'),
    mmPerUnit: x.mm_per_unit === undefined ? 0 : num(x.mm_per_unit, 'inspect.mm_per_unit', 0), units, validation: x.validation || null };
}

// ---------------------------------------------------------------------------------------------
// Hash parameters: the automation interface (render_still.mjs, the tests, `mien preview --still`).

export function parseHash(hash) {
  // Values stay encoded until lists are split, so a label can hold an encoded comma (%2C).
  const dec = (x) => { try { return decodeURIComponent(x); } catch (e) { return x; } };
  const raw = {};
  for (const part of hash.replace(/^#/, '').split('&')) {
    if (!part) continue;
    const eq = part.indexOf('=');
    raw[dec(eq < 0 ? part : part.slice(0, eq))] = eq < 0 ? '' : part.slice(eq + 1);
  }
  const q = Object.fromEntries(Object.entries(raw).map(([k, v]) => [k, dec(v)]));
  const list = (k) => raw[k].split(',').map(dec);
  const out = { t: null, camera: null, still: q.still === '1', sheet: null, labels: [], track: null, size: null, wireframe: q.wireframe === '1' };
  if (q.t !== undefined && q.t !== '') out.t = Number(q.t);
  if (q.camera) out.camera = q.camera;
  if (q.track !== undefined) out.track = Number(q.track);
  if (q.sheet) out.sheet = list('sheet').map(Number);
  if (q.labels) out.labels = list('labels');
  out.cameras = q.cameras ? list('cameras') : [];
  // Each cell's track (a contact sheet of a dialogue shows each emblem on its speaker's face).
  out.tracks = q.tracks ? list('tracks').map(Number) : [];
  // Inspect mode: the unit (index or name), the intensity, what the colours show, the arrows.
  out.unit = q.unit === undefined ? null : q.unit;
  out.tau = q.tau === undefined || q.tau === '' ? null : Number(q.tau);
  out.show = q.show === 'error' || q.show === 'density' ? q.show : null;
  out.arrows = q.arrows === undefined ? null : q.arrows !== '0';
  if (q.size) {
    const m = /^(\d+)x(\d+)$/.exec(q.size);
    if (m) out.size = [Number(m[1]), Number(m[2])];
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Text offsets: the bundle gives UTF-8 byte offsets (what the compiler has) and diagnostics give
// 1-based line and column in code points (docs/diagnostics.md); JavaScript strings index UTF-16
// units. These tables convert both.

function byteToUnitTable(text) {
  const table = [];
  for (let i = 0; i < text.length;) {
    const cp = text.codePointAt(i);
    const n = cp < 0x80 ? 1 : cp < 0x800 ? 2 : cp < 0x10000 ? 3 : 4;
    for (let k = 0; k < n; k++) table.push(i);
    i += cp > 0xffff ? 2 : 1;
  }
  table.push(text.length);
  return table;
}

function lineColumnToUnit(text, line, column) {
  let i = 0;
  for (let l = 1; l < line; l++) {
    const nl = text.indexOf('\n', i);
    if (nl < 0) return text.length;
    i = nl + 1;
  }
  for (let c = 1; c < column && i < text.length && text[i] !== '\n'; c++) i += text.codePointAt(i) > 0xffff ? 2 : 1;
  return i;
}

// ---------------------------------------------------------------------------------------------
// The face.

const MATERIALS = {
  // Colours are sRGB; roughness and sheen chosen on the ICT-FaceKit head so folds and the nasolabial
  // line read under the three-point rig without the plastic look of a low roughness.
  skin: { color: 0xd29c80, roughness: 0.62, sheen: 0.35, sheenColor: 0xffd6c4, sheenRoughness: 0.6, clearcoat: 0.06, clearcoatRoughness: 0.5 },
  // The eyeball is coloured per vertex (sclera, iris, pupil; see eyeColours); the cornea is a
  // clear shell whose only job is the highlight that makes an eye look wet.
  eye: { color: 0xffffff, roughness: 0.3, vertexColors: true },
  cornea: { color: 0xffffff, roughness: 0.04, transparent: true, opacity: 0.12, depthWrite: false, clearcoat: 1, clearcoatRoughness: 0.02 },
  teeth: { color: 0xe6dccb, roughness: 0.4 },
  mouth: { color: 0x6e3434, roughness: 0.6 },
  cavity: { color: 0x1f0d0c, roughness: 0.95 },
  lashes: { color: 0x1d1612, roughness: 0.9 },
};

class Face {
  constructor(bundle) {
    const { mesh, morphs } = bundle;
    this.bundle = bundle;
    this.base = mesh.positions;
    this.morphs = morphs;
    this.position = new Float32Array(this.base);
    const g = new THREE.BufferGeometry();
    this.positionAttr = new THREE.BufferAttribute(this.position, 3);
    this.positionAttr.setUsage(THREE.DynamicDrawUsage);
    g.setAttribute('position', this.positionAttr);
    if (mesh.uvs) g.setAttribute('uv', new THREE.BufferAttribute(mesh.uvs, 2));

    // One draw group per role, so each role gets its material; a triangle takes its role from
    // triangle_parts, else from its vertices when they agree, else from its first vertex.
    const tris = mesh.indices.length / 3;
    const roleOf = new Array(tris);
    const roles = mesh.partRoles || ['skin'];
    for (let t = 0; t < tris; t++) {
      let id = 0;
      if (mesh.triangleParts) id = mesh.triangleParts[t];
      else if (mesh.parts) id = mesh.parts[mesh.indices[3 * t]];
      roleOf[t] = roles[id];
    }
    const order = ['skin', 'mouth', 'cavity', 'teeth', 'eye', 'lashes', 'cornea'];
    // Clear and thin parts cast no shadow (a cornea would shade the lids, lash cards would streak
    // the cheeks), and shadow casting is per object, so they are drawn by a second mesh sharing
    // the attributes; the first still indexes them, so their normals are computed with the rest.
    const noShadow = new Set(['cornea', 'lashes']);
    const index = new Uint32Array(mesh.indices.length);
    const g2 = new THREE.BufferGeometry();
    let n = 0;
    this.materials = [];
    const skipped = new THREE.MeshBasicMaterial({ visible: false });
    const mats1 = [], mats2 = [], ranges2 = [];
    this.roleCentre = {};
    for (const role of order) {
      const start = n;
      for (let t = 0; t < tris; t++) if (roleOf[t] === role) { index.set(mesh.indices.subarray(3 * t, 3 * t + 3), n); n += 3; }
      if (n === start) continue;
      const spec = MATERIALS[role];
      const mat = new THREE.MeshPhysicalMaterial({ ...spec, color: new THREE.Color(spec.color), sheenColor: new THREE.Color(spec.sheenColor || 0) });
      this.materials.push(mat);
      if (noShadow.has(role)) {
        g.addGroup(start, n - start, mats1.length); mats1.push(skipped);
        ranges2.push([start, n - start, mats2.length]); mats2.push(mat);
      } else {
        g.addGroup(start, n - start, mats1.length); mats1.push(mat);
      }
      this.roleCentre[role] = this.centreOf(mesh.indices, roleOf, role);
    }
    if (this.roleCentre.eye) g.setAttribute('color', new THREE.BufferAttribute(eyeColours(mesh, this.base, mesh.indices, roleOf), 3));
    const indexAttr = new THREE.BufferAttribute(index.subarray(0, n), 1);
    g.setIndex(indexAttr);
    g.computeVertexNormals();
    g.computeBoundingBox();
    g.computeBoundingSphere();
    this.geometry = g;
    const main = new THREE.Mesh(g, mats1);
    main.castShadow = main.receiveShadow = true;
    this.object = new THREE.Group();
    this.object.add(main);
    if (ranges2.length) {
      // Same attribute objects, so the per-frame position and normal updates reach both meshes.
      for (const name of ['position', 'normal', 'color']) if (g.getAttribute(name)) g2.setAttribute(name, g.getAttribute(name));
      g2.setIndex(indexAttr);
      for (const [a, c, m] of ranges2) g2.addGroup(a, c, m);
      g2.boundingBox = g.boundingBox; g2.boundingSphere = g.boundingSphere;
      this.geometry2 = g2;
      const second = new THREE.Mesh(g2, mats2);
      second.receiveShadow = true;
      this.object.add(second);
    }
    this.weights = new Float32Array(morphs.length);
  }

  centreOf(indices, roleOf, role) {
    const seen = new Set();
    const c = new THREE.Vector3();
    const box = new THREE.Box3();
    const v = new THREE.Vector3();
    for (let t = 0; t < roleOf.length; t++) {
      if (roleOf[t] !== role) continue;
      for (let k = 0; k < 3; k++) {
        const i = indices[3 * t + k];
        if (seen.has(i)) continue;
        seen.add(i);
        v.fromArray(this.base, 3 * i);
        c.add(v);
        box.expandByPoint(v);
      }
    }
    return { centre: c.multiplyScalar(1 / Math.max(1, seen.size)), box };
  }

  // Sets the morph weights (one per bundle morph) and recomputes positions and normals on the
  // CPU: normals from the deformed surface are what make folds and creases visible, which
  // GPU morphing without per-target normal deltas would not show.
  setWeights(w) {
    let same = true;
    for (let k = 0; k < w.length; k++) if (w[k] !== this.weights[k]) { same = false; break; }
    if (same && this.applied) return;
    this.weights.set(w);
    this.applied = true;
    const p = this.position;
    p.set(this.base);
    for (let k = 0; k < this.morphs.length; k++) {
      const wk = w[k];
      if (wk === 0) continue;
      const { indices, deltas } = this.morphs[k];
      if (indices) {
        for (let j = 0; j < indices.length; j++) {
          const o = 3 * indices[j];
          p[o] += wk * deltas[3 * j]; p[o + 1] += wk * deltas[3 * j + 1]; p[o + 2] += wk * deltas[3 * j + 2];
        }
      } else {
        for (let j = 0; j < deltas.length; j++) p[j] += wk * deltas[j];
      }
    }
    this.positionAttr.needsUpdate = true;
    this.geometry.computeVertexNormals();
  }

  setWireframe(on) { for (const m of this.materials) m.wireframe = on; }
}

// Per-vertex colours that paint an iris and pupil on each eyeball: bundles carry no textures, and
// a white eyeball reads as a blind statue. Each eye is the set of eye-role vertices on one side of
// the eyes' common centre; its gaze is +z (the contract's forward). Angles are those of a human
// eye: iris half-angle about 0.5 rad (11.7 mm across on a 12 mm radius), pupil about 0.17 rad.
function eyeColours(mesh, base, indices, roleOf) {
  const colours = new Float32Array(mesh.vertices * 3).fill(1);
  const isEye = new Uint8Array(mesh.vertices);
  for (let t = 0; t < roleOf.length; t++) if (roleOf[t] === 'eye') for (let k = 0; k < 3; k++) isEye[indices[3 * t + k]] = 1;
  let mx = 0, n = 0;
  for (let i = 0; i < mesh.vertices; i++) if (isEye[i]) { mx += base[3 * i]; n++; }
  mx /= n;
  const boxes = [new THREE.Box3(), new THREE.Box3()];
  const v = new THREE.Vector3();
  for (let i = 0; i < mesh.vertices; i++) if (isEye[i]) boxes[base[3 * i] < mx ? 0 : 1].expandByPoint(v.fromArray(base, 3 * i));
  const centres = boxes.map((b) => b.getCenter(new THREE.Vector3()));
  const c = new THREE.Color();
  const sclera = new THREE.Color(0xe8e1d8), iris = new THREE.Color(0x6b4a2e), limbus = new THREE.Color(0x2e2118), pupil = new THREE.Color(0x0a0807);
  for (let i = 0; i < mesh.vertices; i++) {
    if (!isEye[i]) continue;
    const d = v.fromArray(base, 3 * i).sub(centres[base[3 * i] < mx ? 0 : 1]).normalize();
    const a = Math.acos(Math.min(1, Math.max(-1, d.z)));
    if (a < 0.17) c.copy(pupil);
    else if (a < 0.43) c.copy(iris).lerp(limbus, ((a - 0.17) / 0.26) ** 3);
    else if (a < 0.5) c.copy(limbus).lerp(sclera, (a - 0.43) / 0.07);
    else c.copy(sclera);
    colours.set([c.r, c.g, c.b], 3 * i);
  }
  return colours;
}

// Morph weights at time t, linear between the two nearest frames so a still at any t is defined.
function weightsAt(bundle, track, t, out) {
  const m = bundle.morphs.length;
  const f = Math.min(Math.max(t * bundle.fps, 0), bundle.frames - 1);
  const f0 = Math.floor(f), f1 = Math.min(f0 + 1, bundle.frames - 1), u = f - f0;
  const w = track.weights;
  for (let k = 0; k < m; k++) out[k] = w[f0 * m + k] * (1 - u) + w[f1 * m + k] * u;
  return out;
}

function sampleAt(bundle, samples, t) {
  const f = Math.min(Math.max(t * bundle.fps, 0), bundle.frames - 1);
  const f0 = Math.floor(f), f1 = Math.min(f0 + 1, bundle.frames - 1), u = f - f0;
  return samples[f0] * (1 - u) + samples[f1] * u;
}

// ---------------------------------------------------------------------------------------------
// Lighting and cameras.

function buildScene(face) {
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x2b2e33);
  scene.add(face.object);
  const box = face.geometry.boundingBox;
  const size = box.getSize(new THREE.Vector3());
  const r = Math.max(size.x, size.y, size.z);
  const centre = box.getCenter(new THREE.Vector3());
  // Three-point rig: a warm key high on the subject's right (camera left), a cool, weaker fill on
  // the other side, and a rim from behind that separates the head from the background. The low
  // hemisphere term keeps the shadow side from going black without flattening the folds.
  const key = new THREE.DirectionalLight(0xfff1e0, 2.4);
  key.position.set(centre.x - 0.6 * r, centre.y + 0.8 * r, centre.z + 1.5 * r);
  const fill = new THREE.DirectionalLight(0xdfe8ff, 1.0);
  fill.position.set(centre.x + 1.4 * r, centre.y + 0.1 * r, centre.z + 0.9 * r);
  const rim = new THREE.DirectionalLight(0xffffff, 1.4);
  rim.position.set(centre.x + 0.3 * r, centre.y + 1.0 * r, centre.z - 1.5 * r);
  for (const l of [key, fill, rim]) { l.target.position.copy(centre); scene.add(l, l.target); }
  // Only the key casts shadows: enough to darken the mouth's and eye sockets' insides (which
  // nothing else occludes, there being no ambient occlusion) and to ground the nose and lids.
  key.castShadow = true;
  key.shadow.mapSize.set(2048, 2048);
  const sc = key.shadow.camera;
  sc.left = -0.7 * r; sc.right = 0.7 * r; sc.top = 0.7 * r; sc.bottom = -0.7 * r;
  sc.near = 0.5 * r; sc.far = 4 * r;
  key.shadow.bias = -0.0004;
  key.shadow.normalBias = 0.004 * r;
  key.shadow.radius = 4;

  scene.add(new THREE.HemisphereLight(0xf4f1ee, 0x3a302c, 0.55));
  return scene;
}

// Camera presets, derived from the mesh's bounds and its parts. The face looks down +z with +y up
// (the contract); eyes and mouth are found from their parts, else guessed from the head's box.
function presets(face, aspect, fovDeg) {
  const box = (face.roleCentre.skin ? face.roleCentre.skin.box : face.geometry.boundingBox).clone();
  const size = box.getSize(new THREE.Vector3());
  const centre = box.getCenter(new THREE.Vector3());
  const tan = Math.tan(THREE.MathUtils.degToRad(fovDeg) / 2);
  const fit = (h, w) => Math.max(h / 2 / tan, w / 2 / (tan * aspect));
  const eyeRole = face.roleCentre.eye;
  const eyes = eyeRole ? eyeRole.centre.clone() : new THREE.Vector3(centre.x, centre.y + 0.15 * size.y, box.max.z - 0.2 * size.z);
  const eyesW = eyeRole ? eyeRole.box.getSize(new THREE.Vector3()).x : 0.5 * size.x;
  const mouthSrc = face.roleCentre.teeth || face.roleCentre.mouth;
  const mouth = mouthSrc ? mouthSrc.centre.clone() : new THREE.Vector3(centre.x, centre.y - 0.25 * size.y, box.max.z - 0.1 * size.z);
  // The face's front plane: eyes and mouth targets sit on it so close-ups look at the surface.
  const front = box.max.z;
  const faceCentre = new THREE.Vector3(centre.x, (eyes.y + mouth.y) / 2, centre.z);
  const faceH = Math.min(size.y, 2.6 * Math.abs(eyes.y - mouth.y) + 0.3 * size.y);
  const d = fit(faceH * 1.25, size.x * 1.15);
  const orbit = (target, dist, azDeg, elDeg) => {
    const az = THREE.MathUtils.degToRad(azDeg), el = THREE.MathUtils.degToRad(elDeg);
    const pos = new THREE.Vector3(Math.sin(az) * Math.cos(el), Math.sin(el), Math.cos(az) * Math.cos(el)).multiplyScalar(dist).add(target);
    return { target, position: pos };
  };
  return {
    front: orbit(faceCentre, d, 0, 0),
    'three-quarter': orbit(faceCentre, d, 35, 6),
    profile: orbit(faceCentre, d, 90, 0),
    eyes: orbit(new THREE.Vector3(eyes.x, eyes.y, front - 0.15 * size.z), fit(eyesW * 0.4, eyesW * 1.2), 0, 0),
    mouth: orbit(new THREE.Vector3(mouth.x, mouth.y, front - 0.1 * size.z), fit(0.2 * size.y, 0.36 * size.x), 0, -4),
  };
}

// Drag to orbit, wheel to dolly, shift- or right-drag to pan: enough for looking at a face, and
// one file less to inline than three's OrbitControls.
class Orbit {
  constructor(camera, dom, onChange) {
    this.camera = camera; this.target = new THREE.Vector3(); this.onChange = onChange;
    let last = null, mode = null;
    dom.addEventListener('contextmenu', (e) => e.preventDefault());
    dom.addEventListener('pointerdown', (e) => { last = [e.clientX, e.clientY]; mode = e.button === 2 || e.shiftKey ? 'pan' : 'rotate'; dom.setPointerCapture(e.pointerId); });
    dom.addEventListener('pointerup', () => { last = null; });
    dom.addEventListener('pointermove', (e) => {
      if (!last) return;
      const dx = e.clientX - last[0], dy = e.clientY - last[1];
      last = [e.clientX, e.clientY];
      const off = camera.position.clone().sub(this.target);
      if (mode === 'rotate') {
        const s = new THREE.Spherical().setFromVector3(off);
        s.theta -= dx * 0.008;
        s.phi = Math.min(Math.max(s.phi - dy * 0.008, 0.05), Math.PI - 0.05);
        camera.position.copy(this.target).add(new THREE.Vector3().setFromSpherical(s));
      } else {
        const scale = off.length() * 0.0015;
        const right = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 0).multiplyScalar(-dx * scale);
        const up = new THREE.Vector3().setFromMatrixColumn(camera.matrix, 1).multiplyScalar(dy * scale);
        camera.position.add(right).add(up); this.target.add(right).add(up);
      }
      camera.lookAt(this.target); onChange();
    });
    dom.addEventListener('wheel', (e) => {
      e.preventDefault();
      const off = camera.position.clone().sub(this.target).multiplyScalar(Math.exp(e.deltaY * 0.001));
      camera.position.copy(this.target).add(off); camera.lookAt(this.target); onChange();
    }, { passive: false });
  }
  set(p) { this.camera.position.copy(p.position); this.target.copy(p.target); this.camera.lookAt(this.target); this.onChange(); }
}

// ---------------------------------------------------------------------------------------------
// The page.

const AU_COLOURS = ['#e6194b', '#3cb44b', '#ffe119', '#4363d8', '#f58231', '#911eb4', '#46f0f0', '#f032e6', '#bcf60c', '#fabebe', '#008080', '#e6beff'];

class Viewer {
  constructor(bundle) {
    this.b = bundle;
    this.t = 0;
    this.playing = false;
    this.speed = 1;
    this.trackIndex = 0;
    this.selection = null;
    this.cameraName = 'front';
    this.$ = (id) => document.getElementById(id);
    this.canvas = this.$('view');
    // preserveDrawingBuffer keeps the last frame readable (toDataURL, screenshots between frames).
    this.renderer = new THREE.WebGLRenderer({ canvas: this.canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    this.renderer.outputColorSpace = THREE.SRGBColorSpace;
    this.renderer.toneMapping = THREE.NeutralToneMapping;
    this.renderer.shadowMap.enabled = true;
    this.renderer.shadowMap.type = THREE.PCFShadowMap; // PCFSoftShadowMap is gone in r187; radius softens PCF
    this.face = new Face(bundle);
    this.scene = buildScene(this.face);
    this.camera = new THREE.PerspectiveCamera(24, 1, 0.1, 1000);
    const r = this.face.geometry.boundingSphere.radius;
    this.camera.near = r * 0.02; this.camera.far = r * 20;
    this.orbit = new Orbit(this.camera, this.canvas, () => this.requestRender());
    this.weights = new Float32Array(bundle.morphs.length);
    this.audio = null;
    this.buildText();
    this.buildDiagnostics();
    this.buildControls();
    this.inspector = bundle.inspect ? new Inspector(this) : null;
    this.dirty = true;
    this.readyPending = false;
    window.addEventListener('resize', () => this.layout());
    window.addEventListener('hashchange', () => this.applyHash());
    this.applyHash();
  }

  // Frames are drawn only when something changed or while playing: an idle page then costs
  // nothing, and Chromium's --virtual-time-budget sees a page that settles (docs/preview-bundle.md).
  get dirty() { return this._dirty; }
  set dirty(v) { this._dirty = v; if (v) this.schedule(); }
  schedule() {
    if (this.scheduled) return;
    this.scheduled = true;
    requestAnimationFrame((now) => { this.scheduled = false; this.frame(now); });
  }

  // The audio element exists only once the page is interactive: stills and sheets need no sound,
  // and a media element in a headless Chromium without a sound device is the one part of the
  // page that has been seen to stall a load there.
  attachAudio() {
    if (this.audio || !this.b.audio) return;
    this.audio = new Audio();
    this.audio.preload = 'auto';
    this.audio.id = 'mien-audio';
    this.audio.src = URL.createObjectURL(new Blob([this.b.audio.bytes], { type: this.b.audio.mime }));
    document.body.appendChild(this.audio);
  }

  get track() { return this.b.tracks[this.trackIndex]; }

  // Canvas pixel (x right, y down, CSS pixels) of a mesh-space point [x, y, z] under the current
  // camera, for tests that look at image regions by anatomy.
  project(p) {
    const v = new THREE.Vector3(...p).project(this.camera);
    const w = this.grid ? this.grid.cw : this.canvas.clientWidth, h = this.grid ? this.grid.ch : this.canvas.clientHeight;
    return [(v.x + 1) / 2 * w, (1 - v.y) / 2 * h];
  }

  // --- text ---------------------------------------------------------------------------------
  buildText() {
    const pre = this.$('script');
    this.wordPieces = new Map();
    this.emblemPieces = new Map();
    this.diagPieces = new Map();
    const s = this.b.script;
    if (!s) { pre.textContent = '(no script in the bundle)'; return; }
    this.$('script-title').textContent = s.file || 'script';
    const text = s.text;
    const b2u = byteToUnitTable(text);
    const unit = (byte) => b2u[Math.min(byte, b2u.length - 1)];
    const spans = [];
    this.b.tracks.forEach((tr, ti) => {
      tr.words.forEach((w, i) => { if (w.source) spans.push({ kind: 'word', key: `${ti}:${i}`, a: unit(w.source[0]), z: unit(w.source[1]) }); });
      tr.emblems.forEach((e, i) => { if (e.source) spans.push({ kind: 'emblem', key: `${ti}:${i}`, a: unit(e.source[0]), z: unit(e.source[1]) }); });
    });
    this.b.diagnostics.forEach((d, i) => {
      if (d.line === null || (d.file && s.file && d.file !== s.file)) return;
      const a = lineColumnToUnit(text, d.line, d.column || 1);
      let z = d.endLine !== null ? lineColumnToUnit(text, d.endLine, d.endColumn || 1) : a + 1;
      if (z <= a) z = Math.min(text.length, a + 1);
      spans.push({ kind: 'diag', key: String(i), a, z });
    });
    // Cut the text at every span boundary, so each piece is covered by a fixed set of spans and
    // highlighting a word, emblem or diagnostic is adding a class to its pieces.
    const cuts = new Set([0, text.length]);
    for (const sp of spans) { cuts.add(sp.a); cuts.add(sp.z); }
    const sorted = [...cuts].sort((x, y) => x - y);
    const maps = { word: this.wordPieces, emblem: this.emblemPieces, diag: this.diagPieces };
    pre.textContent = '';
    for (let i = 0; i + 1 < sorted.length; i++) {
      const a = sorted[i], z = sorted[i + 1];
      if (z <= a) continue;
      const el = document.createElement('span');
      el.className = 'piece';
      el.textContent = text.slice(a, z);
      const cover = spans.filter((sp) => sp.a <= a && z <= sp.z);
      for (const sp of cover) {
        el.classList.add(sp.kind);
        if (!maps[sp.kind].has(sp.key)) maps[sp.kind].set(sp.key, []);
        maps[sp.kind].get(sp.key).push(el);
        el.dataset[sp.kind] = el.dataset[sp.kind] ? el.dataset[sp.kind] + ' ' + sp.key : sp.key;
      }
      const emb = cover.find((sp) => sp.kind === 'emblem');
      if (emb) {
        const [ti, ei] = emb.key.split(':').map(Number);
        const e = this.b.tracks[ti].emblems[ei];
        el.title = `${e.name}: ${e.start.toFixed(3)}–${e.end.toFixed(3)} s (click to seek)`;
        el.addEventListener('click', () => { this.setTrack(ti); this.pause(); this.seek(e.start); });
      } else {
        const wd = cover.find((sp) => sp.kind === 'word');
        if (wd) {
          const [ti, wi] = wd.key.split(':').map(Number);
          const w = this.b.tracks[ti].words[wi];
          el.title = `${w.text}: ${w.start.toFixed(3)}–${w.end.toFixed(3)} s`;
          el.addEventListener('click', () => { this.setTrack(ti); this.pause(); this.seek(w.start); });
        }
      }
      pre.appendChild(el);
    }
  }

  buildDiagnostics() {
    const ul = this.$('diagnostics');
    ul.textContent = '';
    if (!this.b.diagnostics.length) { const li = document.createElement('li'); li.className = 'none'; li.textContent = 'none'; ul.appendChild(li); return; }
    this.b.diagnostics.forEach((d, i) => {
      const li = document.createElement('li');
      li.className = `diagnostic ${d.severity}`;
      li.dataset.diag = String(i);
      const where = d.line === null ? d.file : `${d.file}:${d.line}:${d.column || 1}`;
      li.textContent = `${where}: ${d.severity}: ${d.message}${d.code ? ` [${d.code}]` : ''}`;
      li.addEventListener('click', () => this.showDiagnostic(i));
      ul.appendChild(li);
    });
  }

  showDiagnostic(i) {
    for (const el of document.querySelectorAll('.piece.diag-focus, .diagnostic.focus')) el.classList.remove('diag-focus', 'focus');
    const li = document.querySelector(`.diagnostic[data-diag="${i}"]`);
    if (li) li.classList.add('focus');
    const pieces = this.diagPieces.get(String(i)) || [];
    for (const el of pieces) el.classList.add('diag-focus');
    if (pieces.length) pieces[0].scrollIntoView({ block: 'center', behavior: 'instant' });
  }

  // --- controls -----------------------------------------------------------------------------
  buildControls() {
    this.$('play').addEventListener('click', () => (this.playing ? this.pause() : this.play()));
    const scrub = this.$('scrub');
    scrub.max = String(this.b.duration);
    scrub.addEventListener('input', () => { this.pause(); this.seek(Number(scrub.value)); });
    this.$('speed').addEventListener('change', (e) => { this.speed = Number(e.target.value); if (this.audio) this.audio.playbackRate = this.speed; });
    this.$('wireframe').addEventListener('change', (e) => { this.face.setWireframe(e.target.checked); this.requestRender(); });
    for (const btn of document.querySelectorAll('[data-camera]')) btn.addEventListener('click', () => this.setCamera(btn.dataset.camera));
    const sel = this.$('track');
    this.b.tracks.forEach((tr, i) => { const o = document.createElement('option'); o.value = String(i); o.textContent = tr.speaker; sel.appendChild(o); });
    this.$('track-label').hidden = this.b.tracks.length < 2;
    sel.addEventListener('change', () => this.setTrack(Number(sel.value)));
    document.addEventListener('keydown', (e) => {
      if (e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement) return;
      if (e.code === 'Space') { e.preventDefault(); this.playing ? this.pause() : this.play(); }
    });
    this.buildPlot();
  }

  setTrack(i) {
    if (i === this.trackIndex || !(i >= 0 && i < this.b.tracks.length)) return;
    this.trackIndex = i;
    this.$('track').value = String(i);
    this.dirty = true;
    this.drawPlot();
  }

  setCamera(name) {
    const aspect = this.canvas.width / this.canvas.height || 1;
    const p = presets(this.face, aspect, this.camera.fov)[name];
    if (!p) { console.warn(`mien preview: unknown camera "${name}"`); return; }
    this.cameraName = name;
    this.orbit.set(p);
    for (const btn of document.querySelectorAll('[data-camera]')) btn.classList.toggle('on', btn.dataset.camera === name);
  }

  play() {
    // Playing from the end starts again; with the loop on, playing from outside it starts at it.
    if (this.t >= this.loopEnd() - 1e-6 || this.t < this.loopStart()) this.seek(this.loopStart());
    this.playing = true;
    this.clockT = this.t; this.clockNow = performance.now();
    this.schedule();
    if (this.audio && this.t < this.audio.duration) {
      this.audio.currentTime = this.t; this.audio.playbackRate = this.speed;
      this.audio.play().catch(() => {});
    }
    this.$('play').innerHTML = '&#10074;&#10074;';
  }

  pause() {
    this.playing = false;
    if (this.audio) this.audio.pause();
    this.$('play').innerHTML = '&#9654;';
  }

  seek(t) {
    this.t = Math.min(Math.max(t, 0), this.b.duration);
    this.clockT = this.t; this.clockNow = performance.now();
    if (this.audio && this.audio.readyState > 0) this.audio.currentTime = Math.min(this.t, this.audio.duration || 0);
    this.dirty = true;
  }

  loopStart() { return this.selection && this.$('loop').checked ? this.selection[0] : 0; }
  loopEnd() { return this.selection && this.$('loop').checked ? this.selection[1] : this.b.duration; }

  // --- hash ---------------------------------------------------------------------------------
  applyHash() {
    const h = parseHash(location.hash);
    document.title = BUSY_TITLE;
    document.documentElement.removeAttribute('data-mien-ready');
    this.hash = h;
    document.body.classList.toggle('still', h.still || !!h.sheet);
    if (!h.still && !h.sheet) this.attachAudio();
    if (h.track !== null && h.track >= 0 && h.track < this.b.tracks.length) { this.trackIndex = -1; this.setTrack(h.track); }
    if (h.wireframe) { this.$('wireframe').checked = true; this.face.setWireframe(true); }
    this.layout();
    this.setCamera(h.camera || this.cameraName);
    if (h.t !== null && Number.isFinite(h.t)) { this.pause(); this.seek(h.t); }
    if (this.inspector) this.inspector.applyHash(h);
    this.readyPending = true;
    this.dirty = true;
  }

  layout() {
    const h = this.hash || parseHash('');
    let w, ht;
    const labels = this.$('labels');
    labels.textContent = '';
    if (h.sheet) {
      const n = h.sheet.length, cols = Math.ceil(Math.sqrt(n)), rows = Math.ceil(n / cols);
      const [cw, ch] = h.size || [320, 320];
      this.grid = { cols, rows, cw, ch };
      w = cols * cw; ht = rows * ch;
      h.sheet.forEach((t, i) => {
        const d = document.createElement('div');
        d.className = 'label';
        d.style.left = `${(i % cols) * cw}px`; d.style.top = `${Math.floor(i / cols) * ch}px`;
        d.textContent = h.labels[i] !== undefined ? h.labels[i] : `t = ${t.toFixed(3)} s`;
        labels.appendChild(d);
      });
    } else if (h.still) {
      this.grid = null;
      [w, ht] = h.size || [512, 512];
    } else {
      this.grid = null;
      const stage = this.$('stage');
      w = Math.max(200, stage.clientWidth); ht = Math.max(200, Math.round(w * 0.8));
    }
    this.renderer.setSize(w, ht, true);
    const aspect = this.grid ? this.grid.cw / this.grid.ch : w / ht;
    this.camera.aspect = aspect;
    this.camera.updateProjectionMatrix();
    if (this.cameraName && this.hash) this.setCamera(this.cameraName);
    this.drawPlot();
    this.dirty = true;
  }

  requestRender() { this.dirty = true; }

  // --- rendering ----------------------------------------------------------------------------
  render() {
    const r = this.renderer;
    if (this.grid) {
      const { cols, cw, ch } = this.grid;
      const H = this.grid.rows * ch;
      // Clear the whole canvas first: a grid with an empty last cell shows background there.
      r.setScissorTest(false);
      r.setClearColor(this.scene.background);
      r.clear();
      r.setScissorTest(true);
      const all = presets(this.face, cw / ch, this.camera.fov);
      const saved = { position: this.camera.position.clone(), target: this.orbit.target.clone() };
      this.hash.sheet.forEach((t, i) => {
        const x = (i % cols) * cw, y = H - (Math.floor(i / cols) + 1) * ch;
        r.setViewport(x, y, cw, ch); r.setScissor(x, y, cw, ch);
        const cam = all[this.hash.cameras[i]];
        if (cam) { this.camera.position.copy(cam.position); this.camera.lookAt(cam.target); }
        else { this.camera.position.copy(saved.position); this.camera.lookAt(saved.target); }
        const ti = this.hash.tracks[i];
        const track = Number.isInteger(ti) && ti >= 0 && ti < this.b.tracks.length ? this.b.tracks[ti] : this.track;
        this.face.setWeights(weightsAt(this.b, track, t, this.weights));
        r.render(this.scene, this.camera);
      });
      r.setScissorTest(false);
      this.camera.position.copy(saved.position); this.camera.lookAt(saved.target);
    } else {
      if (this.inspector) this.inspector.apply();
      else this.face.setWeights(weightsAt(this.b, this.track, this.t, this.weights));
      r.render(this.scene, this.camera);
    }
  }

  frame(now) {
    if (this.playing) {
      let t;
      if (this.audio && !this.audio.paused && !this.audio.ended && this.audio.currentTime < this.audio.duration) t = this.audio.currentTime;
      else t = this.clockT + (now - this.clockNow) / 1000 * this.speed;
      const end = this.loopEnd();
      if (t >= end) {
        if (this.$('loop').checked) { this.seek(this.loopStart()); if (this.audio) this.audio.play().catch(() => {}); }
        else { this.seek(end); this.pause(); }
      } else {
        this.t = t; this.dirty = true;
      }
    }
    if (this.dirty) {
      this.dirty = false;
      this.render();
      this.updateUi();
      if (this.readyPending) {
        this.readyPending = false;
        // Ready two frames later: by then the frame drawn above has been composited, so a
        // screenshot taken on the signal shows it.
        requestAnimationFrame(() => requestAnimationFrame(() => {
          if (!this.readyPending && !this.dirty) { document.documentElement.setAttribute('data-mien-ready', '1'); document.title = READY_TITLE; }
          else this.readyPending = true;
        }));
      }
    }
    if (this.playing) this.schedule();
  }

  updateUi() {
    const t = this.t;
    this.$('time').textContent = `${t.toFixed(3)} s`;
    const scrub = this.$('scrub');
    if (document.activeElement !== scrub) scrub.value = String(t);
    for (const el of document.querySelectorAll('.piece.current, .piece.active')) el.classList.remove('current', 'active');
    this.b.tracks.forEach((tr, ti) => {
      tr.words.forEach((w, i) => {
        if (w.start <= t && t < w.end) for (const el of this.wordPieces.get(`${ti}:${i}`) || []) el.classList.add('current');
      });
      tr.emblems.forEach((e, i) => {
        if (e.start <= t && t < e.end) for (const el of this.emblemPieces.get(`${ti}:${i}`) || []) el.classList.add('active');
      });
    });
    this.drawPlot();
  }

  // --- AU curves ----------------------------------------------------------------------------
  buildPlot() {
    const c = this.$('curves');
    const tip = this.$('tooltip');
    let drag = null;
    const timeAt = (e) => { const r = c.getBoundingClientRect(); return Math.min(Math.max((e.clientX - r.left - this.plotX0) / (r.width - this.plotX0 - 8) * this.b.duration, 0), this.b.duration); };
    c.addEventListener('pointerdown', (e) => {
      c.setPointerCapture(e.pointerId);
      if (e.shiftKey) drag = timeAt(e); else { drag = null; this.pause(); this.seek(timeAt(e)); }
    });
    c.addEventListener('pointermove', (e) => {
      if (e.buttons && drag !== null) { const t = timeAt(e); this.selection = [Math.min(drag, t), Math.max(drag, t)]; this.showSelection(); this.drawPlot(); return; }
      if (e.buttons) { this.seek(timeAt(e)); return; }
      const hit = this.plotHit(e);
      if (!hit) { tip.hidden = true; return; }
      tip.hidden = false;
      tip.textContent = hit;
      const r = c.getBoundingClientRect();
      tip.style.left = `${Math.min(e.clientX - r.left + 12, r.width - 220)}px`;
      tip.style.top = `${e.clientY - r.top + 12}px`;
    });
    c.addEventListener('pointerleave', () => { tip.hidden = true; });
    c.addEventListener('pointerup', () => { if (drag !== null && this.selection && this.selection[1] - this.selection[0] > 0.01) { this.$('loop').checked = true; } drag = null; });
  }

  showSelection() {
    this.$('selection').textContent = this.selection ? `${this.selection[0].toFixed(2)}–${this.selection[1].toFixed(2)} s` : '';
  }

  // The plot draws one lane per track (the current one first and taller); each lane overlays its
  // channels' samples, coloured by channel, with the emblem spans shaded behind.
  plotLayout() {
    const lanes = this.b.tracks.map((tr, i) => ({ tr, i })).sort((a, b) => (a.i === this.trackIndex ? -1 : b.i === this.trackIndex ? 1 : a.i - b.i));
    let y = 4;
    for (const l of lanes) { l.y = y; l.h = l.i === this.trackIndex ? 120 : 48; y += l.h + 18; }
    return { lanes, height: y };
  }

  drawPlot() {
    const c = this.$('curves');
    if (!c || document.body.classList.contains('still')) return;
    const { lanes, height } = this.plotLayout();
    const w = Math.max(200, c.parentElement.clientWidth);
    if (c.width !== w || c.height !== height) { c.width = w; c.height = height; }
    const g = c.getContext('2d');
    const x0 = (this.plotX0 = 70), x1 = w - 8, D = this.b.duration || 1;
    const X = (t) => x0 + (t / D) * (x1 - x0);
    g.clearRect(0, 0, w, height);
    g.font = '11px sans-serif';
    if (this.selection) { g.fillStyle = 'rgba(120,160,255,0.15)'; g.fillRect(X(this.selection[0]), 0, X(this.selection[1]) - X(this.selection[0]), height); }
    for (const { tr, i, y, h } of lanes) {
      g.fillStyle = i === this.trackIndex ? '#ddd' : '#888';
      g.fillText(tr.speaker, 4, y + 12);
      g.strokeStyle = '#444'; g.strokeRect(x0, y, x1 - x0, h);
      for (const e of tr.emblems) { g.fillStyle = 'rgba(255,255,255,0.05)'; g.fillRect(X(e.start), y, X(e.end) - X(e.start), h); }
      tr.channels.forEach((ch, k) => {
        g.strokeStyle = AU_COLOURS[k % AU_COLOURS.length];
        g.lineWidth = i === this.trackIndex ? 1.6 : 1;
        g.beginPath();
        for (let f = 0; f < this.b.frames; f++) {
          const px = X(f / this.b.fps), py = y + h - ch.samples[f] * (h - 4) - 2;
          f ? g.lineTo(px, py) : g.moveTo(px, py);
        }
        g.stroke();
        if (i === this.trackIndex) { g.fillStyle = g.strokeStyle; g.fillText(`AU${ch.au}${ch.side ? ' ' + ch.side : ''}`, 4, y + 28 + 13 * k); }
      });
    }
    g.strokeStyle = '#fff'; g.lineWidth = 1;
    g.beginPath(); g.moveTo(X(this.t) + 0.5, 0); g.lineTo(X(this.t) + 0.5, height); g.stroke();
  }

  plotHit(e) {
    const c = this.$('curves');
    const r = c.getBoundingClientRect();
    const px = e.clientX - r.left, py = e.clientY - r.top;
    const { lanes } = this.plotLayout();
    const lane = lanes.find((l) => py >= l.y && py <= l.y + l.h);
    if (!lane || px < this.plotX0) return null;
    const t = (px - this.plotX0) / (c.width - this.plotX0 - 8) * this.b.duration;
    let best = null;
    for (const ch of lane.tr.channels) {
      const v = sampleAt(this.b, ch.samples, t);
      const d = Math.abs(lane.y + lane.h - v * (lane.h - 4) - 2 - py);
      if (!best || d < best.d) best = { d, ch, v };
    }
    if (!best) return `${lane.tr.speaker} · ${t.toFixed(3)} s`;
    const { ch, v } = best;
    const drivers = ch.instances.map((k) => lane.tr.emblems[k]);
    const active = drivers.filter((em) => em.start <= t && t <= em.end);
    const names = (active.length ? active : drivers).map((em) => `${em.name} ${em.start.toFixed(2)}–${em.end.toFixed(2)} s`).join(', ');
    return `${lane.tr.speaker} · AU${ch.au}${ch.side ? ' ' + ch.side : ''} = ${v.toFixed(3)} at ${t.toFixed(3)} s${names ? ' · ' + names : ''}`;
  }
}

// ---------------------------------------------------------------------------------------------
// Inspect mode: one unit of the model on the face. The bundle carries phi and Psi per vertex as
// the runtime evaluates them; the page moves the mesh by phi * Psi * tau (the unit's displacement
// at the slider's intensity, exact for the linear form), paints phi or the error at each scored
// vertex as vertex colours and draws Psi as line segments at the bundle's arrow vertices.

// Dark blue, blue, teal, yellow, red: the ramp of #inspect-ramp in style.css, in linear RGB.
const RAMP = [[0x0d, 0x0d, 0x59], [0x1a, 0x66, 0xe6], [0x1a, 0xcc, 0x99], [0xf2, 0xd9, 0x1a], [0xd9, 0x1a, 0x1a]].map((c) => new THREE.Color(c[0] / 255, c[1] / 255, c[2] / 255).convertSRGBToLinear());
const UNSCORED = new THREE.Color(0.35, 0.35, 0.35).convertSRGBToLinear();

function ramp(u, out) {
  const x = Math.min(Math.max(u, 0), 1) * (RAMP.length - 1);
  const i = Math.min(Math.floor(x), RAMP.length - 2);
  return out.copy(RAMP[i]).lerp(RAMP[i + 1], x - i);
}

class Inspector {
  constructor(viewer) {
    this.v = viewer;
    this.data = viewer.b.inspect;
    this.unit = 0; this.tau = 1; this.show = 'density'; this.arrowsOn = true;
    const face = viewer.face;
    const nv = viewer.b.mesh.vertices;
    this.colours = new Float32Array(nv * 3);
    this.colourAttr = new THREE.BufferAttribute(this.colours, 3);
    face.geometry.setAttribute('color', this.colourAttr);
    if (face.geometry2) face.geometry2.setAttribute('color', this.colourAttr);
    // The colours carry the information: a white, rough, sheen-free material shows them as they are.
    for (const m of face.materials) { m.vertexColors = true; m.color.set(0xffffff); m.sheen = 0; m.clearcoat = 0; m.roughness = 0.8; m.needsUpdate = true; }
    let most = 0;
    for (const u of this.data.units) most = Math.max(most, u.arrows.length);
    this.arrowPos = new Float32Array(Math.max(1, most) * 6);
    const lg = new THREE.BufferGeometry();
    this.arrowAttr = new THREE.BufferAttribute(this.arrowPos, 3);
    this.arrowAttr.setUsage(THREE.DynamicDrawUsage);
    lg.setAttribute('position', this.arrowAttr);
    this.lines = new THREE.LineSegments(lg, new THREE.LineBasicMaterial({ color: 0xffffff }));
    this.lines.frustumCulled = false;
    viewer.scene.add(this.lines);
    // The longest arrow (at the largest phi) is 8 % of the head's radius: long enough to read a
    // direction, short enough not to cover the face.
    this.arrowLength = 0.08 * face.geometry.boundingSphere.radius;
    document.body.classList.add('inspecting');
    const $ = viewer.$;
    $('inspect').hidden = false;
    const sel = $('inspect-unit');
    this.data.units.forEach((u, i) => { const o = document.createElement('option'); o.value = String(i); o.textContent = u.name + (u.truths.length ? ' *' : ''); sel.appendChild(o); });
    sel.addEventListener('change', () => this.set({ unit: Number(sel.value) }));
    $('inspect-show').addEventListener('change', (e) => this.set({ show: e.target.value }));
    $('inspect-tau').addEventListener('input', (e) => this.set({ tau: Number(e.target.value) }));
    $('inspect-arrows').addEventListener('change', (e) => this.set({ arrows: e.target.checked }));
    this.updatePanel();
  }

  get current() { return this.data.units[this.unit]; }
  // The true shape of the current unit that has per-vertex errors, or null.
  get truth() { return this.current.truths.find((t) => t.errors) || null; }

  applyHash(h) {
    const change = {};
    if (h.unit !== null) {
      const byName = this.data.units.findIndex((u) => u.name === h.unit);
      const k = byName >= 0 ? byName : /^\d+$/.test(h.unit) ? Number(h.unit) : -1;
      if (k >= 0 && k < this.data.units.length) change.unit = k;
      else console.warn(`mien preview: no unit "${h.unit}"`);
    }
    if (h.tau !== null && Number.isFinite(h.tau)) change.tau = Math.min(Math.max(h.tau, 0), 1);
    if (h.show) change.show = h.show;
    if (h.arrows !== null) change.arrows = h.arrows;
    this.set(change);
  }

  set({ unit, tau, show, arrows }) {
    if (unit !== undefined) this.unit = unit;
    if (tau !== undefined) this.tau = tau;
    if (show !== undefined) this.show = show;
    if (arrows !== undefined) this.arrowsOn = arrows;
    this.updatePanel();
    this.v.dirty = true;
  }

  apply() {
    const u = this.current, face = this.v.face;
    const p = face.position, base = face.base, n = base.length / 3, tau = this.tau;
    for (let i = 0; i < n; i++) {
      const s = u.phi[i] * tau;
      p[3 * i] = base[3 * i] + s * u.psi[3 * i];
      p[3 * i + 1] = base[3 * i + 1] + s * u.psi[3 * i + 1];
      p[3 * i + 2] = base[3 * i + 2] + s * u.psi[3 * i + 2];
    }
    face.positionAttr.needsUpdate = true;
    face.geometry.computeVertexNormals();
    const c = new THREE.Color();
    const truth = this.show === 'error' ? this.truth : null;
    if (truth) {
      for (let i = 0; i < n; i++) this.colours.set([UNSCORED.r, UNSCORED.g, UNSCORED.b], 3 * i);
      const top = truth.maxError || 1;
      for (let j = 0; j < truth.vertices.length; j++) { ramp(truth.errors[j] / top, c); this.colours.set([c.r, c.g, c.b], 3 * truth.vertices[j]); }
    } else {
      const top = u.maxPhi || 1;
      for (let i = 0; i < n; i++) { ramp(u.phi[i] / top, c); this.colours.set([c.r, c.g, c.b], 3 * i); }
    }
    this.colourAttr.needsUpdate = true;
    // Arrows start at the displaced vertex, slightly off the surface along its normal so the
    // surface does not hide them, and are as long as phi is large.
    const normals = face.geometry.getAttribute('normal').array;
    const lift = 0.004 * face.geometry.boundingSphere.radius;
    const k = this.arrowsOn ? u.arrows.length : 0;
    for (let j = 0; j < k; j++) {
      const i = u.arrows[j];
      const len = this.arrowLength * (u.maxPhi > 0 ? u.phi[i] / u.maxPhi : 0);
      for (let d = 0; d < 3; d++) {
        const a = p[3 * i + d] + lift * normals[3 * i + d];
        this.arrowPos[6 * j + d] = a;
        this.arrowPos[6 * j + 3 + d] = a + len * u.psi[3 * i + d];
      }
    }
    this.lines.geometry.setDrawRange(0, 2 * k);
    this.arrowAttr.needsUpdate = true;
    this.lines.visible = k > 0;
  }

  // The figures of `mien validate` for the current unit, each cell's exact value in data-value.
  updatePanel() {
    const $ = this.v.$;
    const u = this.current, d = this.data;
    $('inspect-unit').value = String(this.unit);
    $('inspect-show').value = this.show;
    $('inspect-tau').value = String(this.tau);
    $('inspect-tau-value').textContent = this.tau.toFixed(2);
    $('inspect-arrows').checked = this.arrowsOn;
    const truth = this.show === 'error' ? this.truth : null;
    const len = (x) => `${x.toPrecision(3)} ${d.lengthUnit}${d.mmPerUnit > 0 ? ` (${(x * d.mmPerUnit).toPrecision(3)} mm)` : ''}`;
    $('inspect-legend-low').textContent = truth ? 'error 0' : 'phi 0';
    $('inspect-legend-high').textContent = truth ? len(truth.maxError) : `${u.maxPhi.toPrecision(3)}${u.form === 'linear' ? '' : ' ' + d.lengthUnit}`;
    $('inspect-form').textContent = `${u.name}: ${u.form} form${u.method ? `, fitted by ${u.method}` : ''}; ${u.arrows.length} arrows` +
      (u.form === 'linear' ? '' : ' (no density in this form: the colours show the displacement at tau = 1, the mesh moves along its chord)');
    const table = $('inspect-numbers');
    table.textContent = '';
    if (!u.truths.length) {
      const tr = document.createElement('tr'); tr.className = 'none';
      const td = document.createElement('td'); td.textContent = d.validation ? 'no true shape for this unit' : 'no true shapes given (--target, --ict-dir)';
      tr.appendChild(td); table.appendChild(tr);
    }
    const fields = [['unit', 'shape', null], ['scored', 'scored vertices', null], ['mean_error', 'mean error', len], ['max_error', 'max error', len],
      ['mean_movement', 'mean movement', len], ['max_movement', 'max movement', len],
      ['mean_error_over_max_movement', 'mean error / max movement', (x) => x.toFixed(3)], ['max_error_over_max_movement', 'max error / max movement', (x) => x.toFixed(3)]];
    u.truths.forEach((t, j) => {
      for (const [key, label, format] of fields) {
        if (t.row[key] === undefined) continue;
        const tr = document.createElement('tr');
        const th = document.createElement('th'); th.textContent = label;
        const td = document.createElement('td');
        td.dataset.truth = String(j); td.dataset.key = key; td.dataset.value = JSON.stringify(t.row[key]);
        td.textContent = format && typeof t.row[key] === 'number' ? format(t.row[key]) : String(t.row[key]);
        tr.append(th, td); table.appendChild(tr);
      }
    });
    const v = d.validation;
    $('inspect-summary').textContent = v ? `Scored: ${v.vertices}, threshold ${v.threshold}. All shapes: ${v.summary && v.summary.line ? v.summary.line : ''}` : '';
  }
}

// ---------------------------------------------------------------------------------------------

function showError(message) {
  document.title = 'mien-error';
  document.documentElement.setAttribute('data-mien-error', message);
  const m = document.getElementById('message');
  m.hidden = false;
  m.textContent = message;
  console.error(`mien preview: ${message}`);
}

function main() {
  const el = document.getElementById('mien-bundle');
  let bundle;
  try {
    bundle = decodeBundle(JSON.parse(el.textContent));
  } catch (e) {
    showError(e instanceof BundleError ? e.message : `bundle: not valid JSON: ${e.message}`);
    return;
  }
  try {
    window.mien = new Viewer(bundle);
  } catch (e) {
    showError(`viewer: ${e.message}`);
  }
}

if (document.documentElement.getAttribute('data-mien-error') === null) main();
