// The preview page in headless Chromium (SwiftShader), on the synthetic bundle of make_bundle.mjs:
// quiet and offline, draws the face, deforms the right region, highlights words by time, plays
// audio of the timeline's length, and renders the same still through both automation routes.
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { renderStill as renderStillDefault, RenderError, StallError, CHROMIUM, CHROMIUM_ARGS } from '../../tools/preview/render_still.mjs';
import { browserMissing, buildPages, image, diffStats } from './common.mjs';
import { HEAD, MOUTH, MOUTH_APEX_T, NEUTRAL_T, DURATION, FRAMES } from './make_bundle.mjs';

// Ready takes about 5 s here; 30 s per try keeps a stalled Chromium (retried twice) from using up
// the test's time.
const renderStill = (o) => renderStillDefault({ timeoutMs: 30000, ...o }).then((log) => {
  for (const st of log.stalls) console.log(`retried after a stall: ${st}`);
  return log;
});

const missing = browserMissing();
// A Chromium that stalls on every try fails its test instead of running into CTest's timeout.
const opts = missing ? { skip: missing } : { timeout: 400000 };
let pages, dir;

before(() => {
  if (missing) return;
  ({ pages, dir } = buildPages({
    badframes: (b) => { b.frames = FRAMES - 1; },
    badindex: (b) => { b.mesh.vertices = 3; },
    // The contract's own example, as printed in docs/preview-bundle.md.
    docexample: /```json\n([\s\S]*?)```/.exec(readFileSync(new URL('../../docs/preview-bundle.md', import.meta.url), 'utf8'))[1],
  }));
});

test('the page loads with no console error and requests nothing but file:, data: and blob: URLs', opts, async () => {
  const labels = () => [...document.querySelectorAll('#labels .label')].map((e) => e.textContent);
  for (const hash of ['still=1&t=0', 't=0.6&track=1&wireframe=1', 'sheet=0,0.6,1.3,0.6,0.6&cameras=front,three-quarter,profile,eyes,mouth&labels=a%2Cb,c,d,e,f%20g&size=128x128']) {
    const log = await renderStill({ page: pages.synthetic, hash, strict: false, screenshot: false, evaluate: labels });
    assert.deepEqual(log.evaluated, hash.startsWith('sheet') ? ['a,b', 'c', 'd', 'e', 'f g'] : [], hash);
    assert.deepEqual(log.consoleErrors, [], hash);
    assert.deepEqual(log.pageErrors, [], hash);
    assert.deepEqual(log.badRequests, [], hash);
    // The page itself, then the three blob: modules (three.core, three.module) and the audio.
    assert.equal(log.requests[0], `file://${pages.synthetic}`);
    for (const u of log.requests.slice(1)) assert.match(u, /^blob:null\//, hash);
  }
});

test('the canvas is not blank', opts, async () => {
  const { png } = await renderStill({ page: pages.synthetic, hash: `still=1&t=${NEUTRAL_T}` });
  const im = image(png);
  assert.equal(im.width, 512); assert.equal(im.height, 512);
  // The background is #2b2e33; the head covers about a third of the default front view.
  let head = 0;
  for (let i = 0; i < im.width * im.height; i++) {
    const [r, g, b] = im.rgba.subarray(4 * i, 4 * i + 3);
    if (Math.abs(r - 0x2b) + Math.abs(g - 0x2e) + Math.abs(b - 0x33) > 30) head++;
  }
  const fraction = head / (im.width * im.height);
  assert.ok(fraction > 0.2 && fraction < 0.6, `head covers ${fraction.toFixed(3)} of the image`);
});

test('the mouth morph changes the mouth region and leaves the top of the head as it was', opts, async () => {
  const corners = {
    mouth: [[MOUTH.x - MOUTH.radius, MOUTH.y + MOUTH.radius, HEAD.rz], [MOUTH.x + MOUTH.radius, MOUTH.y - MOUTH.radius, HEAD.rz]],
    top: [[-0.6 * HEAD.rx, HEAD.ry, 0], [0.6 * HEAD.rx, 0.55 * HEAD.ry, 0]],
  };
  const project = (c) => Object.fromEntries(Object.entries(c).map(([k, ps]) => [k, ps.map((p) => window.mien.project(p))]));
  const neutral = await renderStill({ page: pages.synthetic, hash: `still=1&t=${NEUTRAL_T}`, evaluate: project, evaluateArg: corners });
  const apex = await renderStill({ page: pages.synthetic, hash: `still=1&t=${MOUTH_APEX_T}` });
  const a = image(neutral.png), b = image(apex.png);
  const { mouth, top } = neutral.evaluated;
  const box = ([[x0, y0], [x1, y1]]) => [Math.min(x0, x1), Math.min(y0, y1), Math.max(x0, x1), Math.max(y0, y1)];
  const m = diffStats(a, b, box(mouth)), t = diffStats(a, b, box(top));
  console.log(`mouth box ${box(mouth).map(Math.round)}: mean ${m.mean.toFixed(2)}, max ${m.max}, ${(100 * m.overFraction).toFixed(1)}% > 8; top box ${box(top).map(Math.round)}: mean ${t.mean.toFixed(3)}, max ${t.max}`);
  assert.ok(m.pixels > 1000, `mouth box has ${m.pixels} pixels`);
  assert.ok(m.mean > 6 && m.overFraction > 0.25, `mouth region: mean difference ${m.mean.toFixed(2)}, ${(100 * m.overFraction).toFixed(1)}% of pixels differ by more than 8`);
  assert.equal(t.max, 0, `top of the head: largest difference ${t.max}`);
});

test('a time in the hash highlights the word and emblems active then', opts, async () => {
  const dom = async (t) => (await renderStill({ page: pages.synthetic, hash: `t=${t}`, screenshot: false })).dom;
  // ANNA's "friend." (1.25-1.7 s) comes after the two-byte "é" of "café", so its UTF-8 source
  // offsets only land on it when the page converts bytes to string indices.
  assert.deepEqual(await dom(1.3), { currentWords: ['friend.'], activeEmblems: ['[brows]'] });
  assert.deepEqual(await dom(0.6), { currentWords: ['there,', 'Hm.'], activeEmblems: ['[open]', '[L2]'] });
  assert.deepEqual(await dom(1.22), { currentWords: [], activeEmblems: ['[brows]'] });
});

test("docs/preview-bundle.md's example bundle loads and shows its word", opts, async () => {
  const log = await renderStill({ page: pages.docexample, hash: 'still=1&t=0.05' });
  assert.deepEqual(log.dom, { currentWords: ['Hi'], activeEmblems: ['[jaw]'] });
  const im = image(log.png);
  let lit = 0;
  for (let i = 0; i < im.width * im.height; i++) if (Math.abs(im.rgba[4 * i] - 0x2b) > 30) lit++;
  assert.ok(lit > 0.05 * im.width * im.height, `the triangle covers ${lit} pixels`);
});

test('clicking an emblem seeks to its start; clicking a diagnostic marks its text', opts, async () => {
  const log = await renderStill({
    page: pages.synthetic, hash: 't=0', screenshot: false,
    evaluate: () => {
      document.querySelector('.piece.emblem[data-emblem="0:1"]').click();
      const t = window.mien.t;
      document.querySelector('.diagnostic[data-diag="0"]').click();
      return { t, marked: [...document.querySelectorAll('.piece.diag-focus')].map((e) => e.textContent).join(''), item: document.querySelector('.diagnostic.focus').textContent };
    },
  });
  assert.deepEqual(log.evaluated, { t: 1.0, marked: '[brows]', item: "synthetic.mien:2:27: warning: emblem 'brows' starts before 'open' ends (synthetic) [W9001]" });
});

test('hovering a curve names its AU, side, value and driving emblem; #track= switches the track', opts, async () => {
  const hover = () => {
    const m = window.mien, c = document.getElementById('curves'), r = c.getBoundingClientRect();
    const { lanes } = m.plotLayout();
    const lane = lanes[0];
    // The apex of "open" (AU27 = 1 from 0.5 s), at the top of the shown track's lane.
    const x = r.left + m.plotX0 + (0.5 / m.b.duration) * (c.width - m.plotX0 - 8), y = r.top + lane.y + 2;
    c.dispatchEvent(new PointerEvent('pointermove', { clientX: x, clientY: y, bubbles: true }));
    return document.getElementById('tooltip').textContent;
  };
  const shown = await renderStill({ page: pages.synthetic, hash: 't=0', screenshot: false, evaluate: hover });
  assert.equal(shown.evaluated, 'ANNA · AU27 = 1.000 at 0.500 s · open 0.20–1.10 s');
  const ben = await renderStill({
    page: pages.synthetic, hash: 't=0.5&track=1', screenshot: false,
    evaluate: () => ({ track: window.mien.trackIndex, select: document.getElementById('track').value, selectorShown: !document.getElementById('track-label').hidden, weights: [...window.mien.face.weights].map((w) => Math.round(w * 1000) / 1000) }),
  });
  // BEN's L2 drives only the brow morph: 0.7 at its apex (0.4-0.7 s); ANNA's mouth is not his.
  assert.deepEqual(ben.evaluated, { track: 1, select: '1', selectorShown: true, weights: [0, 0.7] });
});

test("the audio's duration is the timeline's", opts, async () => {
  const log = await renderStill({
    page: pages.synthetic, hash: 't=0', screenshot: false,
    evaluate: () => new Promise((resolve) => {
      const a = document.getElementById('mien-audio');
      const done = () => resolve({ duration: a.duration, timeline: window.mien.b.duration });
      if (a.readyState > 0) done(); else a.addEventListener('loadedmetadata', done);
    }),
  });
  assert.equal(log.evaluated.timeline, DURATION);
  assert.ok(Math.abs(log.evaluated.duration - DURATION) < 1e-6, `audio lasts ${log.evaluated.duration} s, the timeline ${DURATION} s`);
});

test('a bad bundle is reported on the page and by the renderer, with the member at fault', opts, async () => {
  await assert.rejects(renderStill({ page: pages.badframes, hash: 'still=1' }),
    (e) => e instanceof RenderError && e.message === `${pages.badframes}: the page reports: bundle: frames: expected floor(duration * fps) + 1 = ${FRAMES}, got ${FRAMES - 1}`);
  await assert.rejects(renderStill({ page: pages.badindex, hash: 'still=1' }),
    (e) => e instanceof RenderError && /the page reports: bundle: mesh\.positions: has \d+ values, expected 9$/.test(e.message));
});

test('render_still fails, naming it, on a request off the machine and on a console error', opts, async () => {
  // The page's Content-Security-Policy blocks every fetch, which Chromium logs as a console error
  // and still shows to Playwright as an (unsent) request; without the policy the image is fetched.
  // Port 9 on the loopback refuses at once, so nothing leaves the machine either way.
  const html = readFileSync(pages.synthetic, 'utf8');
  const img = '<img src="http://127.0.0.1:9/x.png" alt="">';
  const withCsp = join(dir, 'fetch-csp.html'), withoutCsp = join(dir, 'fetch-nocsp.html');
  writeFileSync(withCsp, html.replace('<div id="app">', `${img}<div id="app">`));
  writeFileSync(withoutCsp, html.replace(/<meta http-equiv="Content-Security-Policy"[^>]*>/, '').replace('<div id="app">', `${img}<div id="app">`));
  await assert.rejects(renderStill({ page: withCsp, hash: 'still=1' }),
    (e) => e instanceof RenderError && e.message === `${withCsp}#still=1: console error: Loading the image 'http://127.0.0.1:9/x.png' violates the following Content Security Policy directive: "img-src data: blob:". The action has been blocked.; network request: http://127.0.0.1:9/x.png`);
  await assert.rejects(renderStill({ page: withoutCsp, hash: 'still=1' }),
    (e) => e instanceof RenderError && e.message.includes('network request: http://127.0.0.1:9/x.png'));
  const rec = await renderStill({ page: withoutCsp, hash: 'still=1', strict: false, screenshot: false });
  assert.deepEqual(rec.badRequests, ['http://127.0.0.1:9/x.png']);
});

test('a page that never signals ready is a stall, retried with a fresh Chromium, then reported', opts, async () => {
  const never = join(dir, 'never.html');
  writeFileSync(never, '<!DOCTYPE html><title>not mien</title><div id="stage">x</div>');
  const t0 = Date.now();
  await assert.rejects(renderStillDefault({ page: never, hash: 'still=1', timeoutMs: 2000, retries: 1 }), (e) => {
    const one = `${never}#still=1: the page did not signal ready within 2000 ms (console errors: []; page state: {"title":"not mien","viewer":false,"visibility":"visible","animationFrameWithin1s":true})`;
    return e instanceof StallError && e.message === `${one} (after 1 stalled try: ${one})`;
  });
  assert.ok(Date.now() - t0 > 4000, 'two tries of 2 s each');
});

test("Chromium's own --screenshot of #still=1 is pixel-identical to render_still.mjs's", opts, async () => {
  const hash = `still=1&t=${MOUTH_APEX_T}&camera=three-quarter&size=400x300`;
  const { png } = await renderStill({ page: pages.synthetic, hash });
  const out = join(dir, 'cli.png');
  execFileSync(CHROMIUM, [...CHROMIUM_ARGS, `--user-data-dir=${join(dir, 'cli-profile')}`, `--screenshot=${out}`, '--window-size=400,300',
    '--virtual-time-budget=30000', `file://${pages.synthetic}#${hash}`], { stdio: 'ignore', timeout: 120000 });
  const a = image(png), b = image(readFileSync(out));
  const d = diffStats(a, b, undefined, 0);
  assert.equal(d.max, 0, `largest difference ${d.max}, ${(100 * d.overFraction).toFixed(2)}% of pixels differ`);
});

test('playback follows the audio clock, runs at the chosen speed and loops the selection', opts, async () => {
  const log = await renderStill({
    page: pages.synthetic, hash: 't=0', screenshot: false,
    evaluate: async () => {
      const m = window.mien, a = document.getElementById('mien-audio');
      const wait = (ms) => new Promise((r) => setTimeout(r, ms));
      // Page time and frame time read together in animation frames (after the page's own frame
      // callback, which was requested first, has set m.t): read between frames, m.t would be up
      // to a frame stale, which at the 2 frames/s of a loaded machine is most of the window.
      // Samples stop before the 2 s timeline ends (1 s of playing at 2x).
      const sample = () => new Promise((r) => {
        const s = [];
        let startedAt = null;
        const f = (ts) => {
          // Only frames in which the audio is playing: until it starts (late, under load) and
          // once it has ended, the page runs on its own clock (viewer.js frame()), which is
          // right but not what this test checks.
          // The first 100 ms of playing are left out too: the audio clock starts unevenly.
          const playing = m.t < m.b.duration - 0.05 && !a.paused && !a.ended;
          if (playing && startedAt === null) startedAt = ts;
          if (playing && ts - startedAt >= 100) s.push([ts, m.t, a.currentTime]);
          if (ts - (s.length ? s[0][0] : ts) < 500 && m.t < m.b.duration - 0.05 && !a.ended) requestAnimationFrame(f); else r(s);
        };
        requestAnimationFrame(f);
      });
      const out = {};
      const speed = document.getElementById('speed');
      speed.value = '2'; speed.dispatchEvent(new Event('change'));
      document.getElementById('play').click();
      // No timer before sampling: Chromium may throttle a headless page's timers to about a
      // second, by which time the 2 s of timeline at 2x are over (fresh-clone runs, 2026-12-17).
      let s = await sample();
      // The first play can see no frame at all while the audio plays: under a loaded test stage
      // the audio started late and its 1 s was over within one frame (a fresh-clone run,
      // 2026-12-18). Up to two more plays from the start, by the API; each is judged the same.
      out.plays = 1;
      while (s.length < 2 && out.plays < 3) {
        m.pause(); m.seek(0); m.play();
        s = await sample();
        out.plays += 1;
      }
      const [first, last] = [s[0], s[s.length - 1]];
      out.samples = s.length;
      out.fps = s.length > 1 ? (s.length - 1) / ((last[0] - first[0]) / 1000) : 0;
      out.rate = s.length > 1 ? (last[1] - first[1]) / ((last[0] - first[0]) / 1000) : NaN;
      // The lag inside the last sampled frame: read after the sampling, the audio may already
      // have reached the end of the timeline while the face waits for its next frame (a CI run
      // measured 1763 ms so, 2026-12-17).
      out.lag = s.length ? Math.abs(last[2] - last[1]) : NaN;
      out.audioRate = a.playbackRate;
      m.pause();
      m.selection = [0.5, 0.7]; document.getElementById('loop').checked = true;
      m.seek(0.5); m.play();
      await wait(900);
      out.looped = { t: m.t, playing: m.playing };
      m.pause();
      return out;
    },
  });
  const { samples, fps, rate, lag, audioRate, looped, plays } = log.evaluated;
  console.log(`playing at 2x (play ${plays} of at most 3): ${fps.toFixed(1)} frames/s, page time advances ${rate.toFixed(2)} s/s, audio ahead of the face by ${(1000 * lag).toFixed(0)} ms`);
  assert.equal(audioRate, 2);
  assert.ok(samples >= 2, `only ${samples} animation frame(s) while 1 s of timeline played at 2x, in each of ${plays} plays`);
  // The face takes its time from the audio once per frame, so it trails the audio by up to one
  // frame of the software renderer (6 frames/s measured at 512x512 under SwiftShader on 2 cores);
  // the rate, from two readings, cancels that lag out.
  assert.ok(Math.abs(rate - 2) < 0.5, `page time advanced at ${rate.toFixed(2)}x`);
  assert.ok(lag < 2 * 2 / fps + 0.02, `audio ${(1000 * lag).toFixed(0)} ms away from the face at ${fps.toFixed(1)} frames/s`);
  // 0.9 s at 2x covers the 0.2 s selection several times over; without the loop t would be 1.0 or later.
  assert.ok(looped.playing && looped.t >= 0.5 && looped.t <= 0.7, `after looping: ${JSON.stringify(looped)}`);
});
