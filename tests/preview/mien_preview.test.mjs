// `mien preview`'s own page of a script on the default head, in headless Chromium: quiet and
// offline, the face drawn, the smile's apex changes the mouth and not the forehead, the word at
// a time is highlighted, the speech lasts the timeline, and `mien preview --still` gives the
// page's still byte for byte (and --stills), `mien dict show --still` pictures the entry, and a
// contact sheet shows each speaker's emblem on their own track. Eight Chromium
// starts in all (about 105 s on the loaded 2-core machine).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { THREE_DIR, image, diffStats, MIEN_BIN as MIEN, renderMienStill as renderStill, mienTestOptions as opts } from './common.mjs';
const SCRIPT = 'Hello there, [smile] my good friend.\n';
let dir, page, bundle, speech;

// The hash `mien preview --still T` uses (preview_support.cpp StillHash).
const stillHash = (t) => `still=1&t=${t.toFixed(6)}&camera=front`;

before(() => {
  if (opts.skip) return;
  dir = mkdtempSync(join(tmpdir(), 'mien-preview-page-'));
  execFileSync('sh', ['-c', `printf '%s' "$1" > "$2"`, 'sh', SCRIPT, join(dir, 'hi.mien')]);
  // espeak-ng's speech when this build has it (the page then carries the WAV), else the text model.
  speech = 'espeak';
  const run = (extra) => execFileSync(MIEN, ['preview', join(dir, 'hi.mien'), '--three', THREE_DIR, '--speech', speech, ...extra], { encoding: 'utf8' });
  try { run(['-o', join(dir, 'hi.html'), '--bundle', join(dir, 'hi.json')]); } catch (e) {
    speech = 'text';
    run(['-o', join(dir, 'hi.html'), '--bundle', join(dir, 'hi.json')]);
  }
  page = join(dir, 'hi.html');
  bundle = JSON.parse(readFileSync(join(dir, 'hi.json'), 'utf8'));
});

after(() => { if (dir) rmSync(dir, { recursive: true, force: true }); });

test('the page of a script loads quietly, offline, and draws the head', opts, async () => {
  const log = await renderStill({ page, hash: stillHash(0), strict: false });
  assert.deepEqual(log.consoleErrors, []);
  assert.deepEqual(log.pageErrors, []);
  assert.deepEqual(log.badRequests, []);
  assert.equal(log.requests[0], `file://${page}`);
  for (const u of log.requests.slice(1)) assert.match(u, /^blob:null\//);
  const im = image(log.png);
  const bg = im.rgba.subarray(0, 3);  // The top left corner is background.
  let head = 0;
  for (let i = 0; i < im.width * im.height; i++) {
    const p = im.rgba.subarray(4 * i, 4 * i + 3);
    if (Math.abs(p[0] - bg[0]) + Math.abs(p[1] - bg[1]) + Math.abs(p[2] - bg[2]) > 30) head++;
  }
  const fraction = head / (im.width * im.height);
  assert.ok(fraction > 0.2 && fraction < 0.8, `the head covers ${fraction.toFixed(3)} of the still`);
});

test("the smile's apex changes the mouth and not the forehead; --still is the page's still", opts, async () => {
  const smile = bundle.tracks[0].emblems.find((e) => e.name === 'smile');
  assert.ok(smile, 'the bundle has the smile');
  // One Chromium at a time: two on two shared cores stall more often.
  const neutral = (await renderStill({ page, hash: stillHash(0) })).png;
  const apex = (await renderStill({ page, hash: stillHash(smile.apex) })).png;
  const a = image(neutral), b = image(apex);
  const [W, H] = [a.width, a.height];
  // Boxes in the 512x512 front still of the default head (see docs/preview-bundle.md, "Tests").
  const MOUTH = [0.37 * W, 0.54 * H, 0.63 * W, 0.66 * H], FOREHEAD = [0.38 * W, 0.18 * H, 0.62 * W, 0.28 * H];
  const mouth = diffStats(a, b, MOUTH), forehead = diffStats(a, b, FOREHEAD);
  console.log(`mouth: mean ${mouth.mean.toFixed(2)}, ${(100 * mouth.overFraction).toFixed(1)} % over 8; forehead: max ${forehead.max}, mean ${forehead.mean.toFixed(3)}`);
  assert.ok(mouth.mean > 4 && mouth.overFraction > 0.15, `mouth: mean ${mouth.mean}, over 8: ${mouth.overFraction}`);
  assert.ok(forehead.max <= 2 && forehead.mean < 0.5, `forehead: max ${forehead.max}, mean ${forehead.mean}`);
  const still = join(dir, 'apex.png');
  execFileSync(MIEN, ['preview', join(dir, 'hi.mien'), '--three', THREE_DIR, '--speech', speech, '--still', String(smile.apex), '-o', still]);
  assert.ok(readFileSync(still).equals(apex), '`mien preview --still` differs from the page\'s still at the same time');
  // --stills: one file per time, named by the time, each the page's still.
  const stills = join(dir, 'stills');
  execFileSync(MIEN, ['preview', join(dir, 'hi.mien'), '--three', THREE_DIR, '--speech', speech, '--stills', `0,${smile.apex}`, '-o', stills]);
  assert.ok(readFileSync(join(stills, 'still_0.000.png')).equals(neutral), 'still_0.000.png is not the page\'s still at 0');
  assert.ok(readFileSync(join(stills, `still_${smile.apex.toFixed(3)}.png`)).equals(apex), 'the apex still differs');
  // `mien dict show surprise --still`: the same head and camera, the jaw dropped and brows raised.
  const surprise = join(dir, 'surprise.png');
  execFileSync(MIEN, ['dict', 'show', 'surprise', '--still', surprise, '--three', THREE_DIR]);
  const s = image(readFileSync(surprise));
  const open = diffStats(a, s, MOUTH), brow = diffStats(a, s, [0.30 * W, 0.30 * H, 0.70 * W, 0.40 * H]);
  console.log(`dict show surprise: mouth mean ${open.mean.toFixed(2)}, brows mean ${brow.mean.toFixed(2)}`);
  assert.ok(open.mean > 4 && brow.mean > 1, `surprise against neutral: mouth ${open.mean}, brows ${brow.mean}`);
  // A contact sheet shows each emblem on its own speaker's face: BEN's surprise comes after ANNA's
  // smile has ended, so on ANNA's track that cell would be the neutral face.
  const two = join(dir, 'two.mien'), sheet = join(dir, 'sheet.png'), twoJson = join(dir, 'two.json');
  execFileSync('sh', ['-c', `printf '%s' "$1" > "$2"`, 'sh',
    'ANNA: [smile] Hi.\nBEN: Well, well, well, that is quite a thing to say, [surprise] really.\n', two]);
  execFileSync(MIEN, ['preview', two, '--three', THREE_DIR, '--speech', 'text', '-o', join(dir, 'two.html'), '--bundle', twoJson]);
  const tb = JSON.parse(readFileSync(twoJson, 'utf8'));
  assert.ok(tb.tracks[0].emblems[0].end < tb.tracks[1].emblems[0].apex, 'ANNA\'s smile must be over at BEN\'s apex');
  execFileSync(MIEN, ['preview', two, '--three', THREE_DIR, '--speech', 'text', '--contact-sheet', '--size', '512x512', '-o', sheet]);
  const sh = image(readFileSync(sheet));
  assert.equal(sh.width, 1024); assert.equal(sh.height, 512);
  const cell = { width: 512, height: 512, rgba: new Uint8Array(512 * 512 * 4) };
  for (let y = 0; y < 512; y++) cell.rgba.set(sh.rgba.subarray(4 * (y * 1024 + 512), 4 * (y * 1024 + 1024)), 4 * y * 512);
  const ben = diffStats(a, cell, MOUTH);
  console.log(`sheet: BEN's surprise cell against the neutral still: mouth mean ${ben.mean.toFixed(2)}`);
  assert.ok(ben.mean > 4, `BEN's cell is not his surprise: mouth mean ${ben.mean}`);
});

test('the word spoken at a time is highlighted, and the speech lasts the timeline', opts, async () => {
  const word = bundle.tracks[0].words.find((w) => w.text === 'good');
  assert.ok(word && word.source, 'the bundle has the word "good" with its source');
  const log = await renderStill({
    page, hash: `t=${((word.start + word.end) / 2).toFixed(6)}`, screenshot: false,
    evaluate: () => new Promise((resolve) => {
      const a = document.getElementById('mien-audio');
      if (!a) return resolve(null);
      const done = () => resolve({ duration: a.duration, timeline: window.mien.b.duration });
      if (a.readyState > 0) done(); else a.addEventListener('loadedmetadata', done);
    }),
  });
  assert.deepEqual(log.dom.currentWords, ['good']);
  if (!bundle.audio) {
    assert.equal(speech, 'text');
    console.log('no espeak-ng in this build: the page has no speech to time');
    return;
  }
  // The speech is padded with silence to the timeline's end; a sample is 1/22050 s.
  assert.ok(Math.abs(log.evaluated.duration - bundle.duration) < 1e-4,
    `the speech lasts ${log.evaluated.duration} s, the timeline ${bundle.duration} s`);
});
