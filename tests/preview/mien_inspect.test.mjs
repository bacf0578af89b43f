// `mien preview --inspect`: the model made visible, in headless Chromium. A synthetic head (an
// ellipsoid) with two linear units of the paper's form, AU12_L at the mouth's corner and AU1_L
// at the brow, against true shapes that differ from the model; the page must load quietly and
// offline, draw the head, show a different heat map per unit, move the face by phi * Psi * tau at
// the slider, and list exactly the figures `mien validate --json` computes. Five Chromium starts.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { THREE_DIR, image, diffStats, MIEN_BIN as MIEN, renderMienStill as renderStill, mienTestOptions as opts } from './common.mjs';

// The head: an ellipsoid in cm (7 wide, 9 high, 8 deep half-axes) looking down +z, 48 rings of
// 72 vertices plus the two poles (3,386 vertices).
const RINGS = 48, SEGMENTS = 72, RADII = [7, 9, 8];
function headMesh() {
  const v = [[0, RADII[1], 0]];
  for (let r = 1; r < RINGS; r++) {
    const polar = Math.PI * r / RINGS;
    for (let s = 0; s < SEGMENTS; s++) {
      const az = 2 * Math.PI * s / SEGMENTS;  // 0 at +z (the face), towards +x (the subject's left).
      v.push([RADII[0] * Math.sin(polar) * Math.sin(az), RADII[1] * Math.cos(polar), RADII[2] * Math.sin(polar) * Math.cos(az)]);
    }
  }
  v.push([0, -RADII[1], 0]);
  const f = [];
  const at = (r, s) => 1 + (r - 1) * SEGMENTS + (s % SEGMENTS);
  // Counter-clockwise seen from outside (the bundle's contract): down a ring, then across.
  for (let s = 0; s < SEGMENTS; s++) f.push([0, at(1, s), at(1, s + 1)]);
  for (let r = 1; r + 1 < RINGS; r++)
    for (let s = 0; s < SEGMENTS; s++) f.push([at(r, s), at(r + 1, s), at(r + 1, s + 1), at(r, s + 1)]);
  const last = v.length - 1;
  for (let s = 0; s < SEGMENTS; s++) f.push([last, at(RINGS - 1, s + 1), at(RINGS - 1, s)]);
  return { v, f };
}

// Two linear units: displacement(v) = Psi(v) phi(v) tau, Psi from [a b] = A v + c (A = 0 here),
// phi = eta exp(-(v - m)^T B (v - m) / 2).
const UNITS = [
  { au: 12, side: 'L', c: [0.6, 0.5], eta: 0.8, m: [2.6, -3.6, 7.0], sigma: 1.6 },   // mouth corner, out and up
  { au: 1, side: 'L', c: [Math.PI / 2, 1.2], eta: 0.6, m: [2.2, 3.4, 7.2], sigma: 1.4 }, // inner brow, up
];
const direction = ([a, b]) => [Math.cos(a) * Math.cos(b), Math.sin(b), Math.sin(a) * Math.cos(b)];
const density = (u, p) => u.eta * Math.exp(-((p[0] - u.m[0]) ** 2 + (p[1] - u.m[1]) ** 2 + (p[2] - u.m[2]) ** 2) / (2 * u.sigma ** 2));
const modelJson = () => JSON.stringify({
  format: 'mien-au-model', version: 2, units: 'cm', mm_per_unit: 10,
  aus: UNITS.map((u) => ({ au: u.au, side: u.side, form: 'linear', psi: { A: [[0, 0, 0], [0, 0, 0]], c: u.c },
    phi: { eta: u.eta, m: u.m, B: [[1 / u.sigma ** 2, 0, 0], [0, 1 / u.sigma ** 2, 0], [0, 0, 1 / u.sigma ** 2]] },
    fit: { method: 'hand' } })),
});
const obj = ({ v, f }) => v.map((p) => `v ${p.map((x) => x.toFixed(6)).join(' ')}`).join('\n') + '\n' + f.map((q) => `f ${q.map((i) => i + 1).join(' ')}`).join('\n') + '\n';

let dir, page, bundle, validation, mesh;
const stillHash = (extra) => `still=1&t=0&camera=front&size=400x400&${extra}`;

before(() => {
  if (opts.skip) return;
  dir = mkdtempSync(join(tmpdir(), 'mien-inspect-page-'));
  mesh = headMesh();
  writeFileSync(join(dir, 'neutral.obj'), obj(mesh));
  writeFileSync(join(dir, 'm.json'), modelJson());
  // The true shapes: 20 % more than the model, and turned a little, so every error is known to
  // be non-zero where the unit moves.
  const targets = [];
  UNITS.forEach((u, k) => {
    const d = direction([u.c[0] + 0.2, u.c[1] - 0.1]);
    const moved = { v: mesh.v.map((p) => { const s = 1.2 * density(u, p); return p.map((x, c) => x + s * d[c]); }), f: mesh.f };
    writeFileSync(join(dir, `t${k}.obj`), obj(moved));
    targets.push('--target', `${u.au}=${join(dir, `t${k}.obj`)}:${u.side}`);
  });
  const truth = ['--neutral', join(dir, 'neutral.obj'), ...targets];
  execFileSync(MIEN, ['validate', '--model', join(dir, 'm.json'), ...truth, '--json', join(dir, 'v.json')], { encoding: 'utf8' });
  validation = JSON.parse(readFileSync(join(dir, 'v.json'), 'utf8'));
  page = join(dir, 'inspect.html');
  const out = execFileSync(MIEN, ['preview', '--inspect', '--model', join(dir, 'm.json'), '--mesh', join(dir, 'neutral.obj'), ...truth,
    '--three', THREE_DIR, '-o', page, '--bundle', join(dir, 'inspect.json')], { encoding: 'utf8' });
  assert.match(out, /^inspect page: .*inspect\.html \([0-9.]+ MB; 2 units on 3386 vertices, 2 true shapes\)\n$/);
  bundle = JSON.parse(readFileSync(join(dir, 'inspect.json'), 'utf8'));
});

after(() => { if (dir) rmSync(dir, { recursive: true, force: true }); });

const numbers = () => [...document.querySelectorAll('#inspect-numbers td[data-key]')].map((td) => [td.dataset.key, JSON.parse(td.dataset.value)]);

test('the inspect page loads quietly, offline, draws the head and lists validate\'s figures per unit', opts, async () => {
  for (const [k, u] of UNITS.entries()) {
    const name = `AU${u.au}_${u.side}`;
    const log = await renderStill({ page, hash: `unit=${name}&show=error`, strict: false, evaluate: numbers, screenshot: false });
    assert.deepEqual(log.consoleErrors, []);
    assert.deepEqual(log.pageErrors, []);
    assert.deepEqual(log.badRequests, []);
    for (const url of log.requests.slice(1)) assert.match(url, /^blob:null\//);
    const row = validation.rows.find((r) => r.au === u.au && r.side === u.side);
    assert.ok(row, `validate scored ${name}`);
    // Every figure of validate's row, exactly (the page shows the numbers validate computes).
    const shown = Object.fromEntries(log.evaluated);
    assert.deepEqual(Object.keys(shown).sort(), ['unit', 'scored', 'mean_error', 'max_error', 'mean_movement', 'max_movement',
      'mean_error_over_max_movement', 'max_error_over_max_movement'].sort());
    for (const [key, value] of Object.entries(shown)) assert.equal(value, row[key], `${name}: ${key}`);
    assert.ok(row.mean_error > 0 && row.scored > 0, `${name}: ${JSON.stringify(row)}`);
  }
});

// Where on the still a unit's density centre falls (the page's own projection).
const projectCentres = (centres) => centres.map((c) => window.mien.project(c));

test('the heat map differs between the two units where their densities are', opts, async () => {
  const a = await renderStill({ page, hash: stillHash('unit=AU12_L&tau=0&arrows=0'), evaluate: projectCentres, evaluateArg: UNITS.map((u) => u.m) });
  const b = await renderStill({ page, hash: stillHash('unit=AU1_L&tau=0&arrows=0') });
  const A = image(a.png), B = image(b.png);
  const bg = A.rgba.subarray(0, 3);  // The still's top left corner is background.
  let head = 0;
  for (let i = 0; i < A.width * A.height; i++) {
    const p = A.rgba.subarray(4 * i, 4 * i + 3);
    if (Math.abs(p[0] - bg[0]) + Math.abs(p[1] - bg[1]) + Math.abs(p[2] - bg[2]) > 30) head++;
  }
  const fraction = head / (A.width * A.height);
  assert.ok(fraction > 0.2 && fraction < 0.8, `the head covers ${fraction.toFixed(3)} of the still`);
  writeFileSync(join(dir, 'au12.png'), a.png);
  if (process.env.MIEN_INSPECT_KEEP) writeFileSync(process.env.MIEN_INSPECT_KEEP, a.png);
  const box = ([x, y]) => [x - 20, y - 20, x + 20, y + 20];
  const [mouth, brow] = a.evaluated;
  const atMouth = diffStats(A, B, box(mouth)), atBrow = diffStats(A, B, box(brow));
  // Far from both (the right cheek, mirrored): both maps are at the ramp's low end there.
  const far = diffStats(A, B, box([400 - mouth[0], (mouth[1] + brow[1]) / 2]));
  console.log(`the head covers ${fraction.toFixed(3)} of the still; heat maps AU12_L vs AU1_L: mouth mean ${atMouth.mean.toFixed(1)}, brow mean ${atBrow.mean.toFixed(1)}, far mean ${far.mean.toFixed(2)}`);
  assert.ok(atMouth.mean > 40, `mouth box: ${JSON.stringify(atMouth)}`);
  assert.ok(atBrow.mean > 40, `brow box: ${JSON.stringify(atBrow)}`);
  assert.ok(far.mean < 2, `far box: ${JSON.stringify(far)}`);
  // AU12_L's map is hot (red end: R well above B) at its own centre and cold at the brow's.
  const pixel = (im, [x, y]) => im.rgba.subarray(4 * (Math.round(y) * im.width + Math.round(x)), 4 * (Math.round(y) * im.width + Math.round(x)) + 3);
  assert.ok(pixel(A, mouth)[0] > pixel(A, mouth)[2] + 60, `AU12_L at its centre: ${pixel(A, mouth)}`);
  assert.ok(pixel(A, brow)[2] > pixel(A, brow)[0], `AU12_L at the brow: ${pixel(A, brow)}`);
});

test('the slider moves the face by phi * Psi * tau: the displacement the runtime applies', opts, async () => {
  // In the page: the positions it drew at tau = 0.5 minus the neutral ones, per vertex.
  const moved = () => {
    const f = window.mien.face, out = [];
    for (let i = 0; i < f.base.length; i++) out.push(f.position[i] - f.base[i]);
    return out;
  };
  const log = await renderStill({ page, hash: stillHash('unit=AU12_L&tau=0.5&show=density'), evaluate: moved, screenshot: false });
  const u = UNITS[0], d = direction(u.c);
  let worst = 0, largest = 0;
  mesh.v.forEach((p, i) => {
    const s = 0.5 * density(u, p);
    for (let c = 0; c < 3; c++) {
      worst = Math.max(worst, Math.abs(log.evaluated[3 * i + c] - s * d[c]));
      largest = Math.max(largest, Math.abs(s * d[c]));
    }
  });
  // Float32 positions of a 9 cm head (1e-6 relative) bound the difference; the largest motion is
  // 0.28 cm (the density's centre lies 0.3 cm off the surface), so a wrong tau or unit would miss
  // by far more.
  console.log(`tau 0.5: largest displacement ${largest.toFixed(4)} cm, worst difference ${worst.toExponential(2)} cm`);
  assert.ok(largest > 0.25, `largest ${largest}`);
  assert.ok(worst < 1e-5, `worst ${worst}`);
  // The bundle carries what the page multiplied: phi and Psi per vertex, bounded arrows.
  const unit = bundle.inspect.units.find((x) => x.name === 'AU12_L');
  assert.ok(Buffer.from(unit.arrows, 'base64').length / 4 <= 400);
});
