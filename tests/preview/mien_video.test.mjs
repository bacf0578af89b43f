// `mien preview --video`: a WebM of the script on the default head, read back by ffprobe and
// ffmpeg (its frame count, rate, size and codecs, the speech's length) and played by Chromium, the
// program a user opens it in; each decoded frame is the page's still at its time, within what the
// VP9 encoding changes, and the smile's apex shows in the mouth and not on the forehead.
// Also render_video.mjs's byte limit. Five Chromium starts (about 27 s on the 2-core machine).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { THREE_DIR, image, diffStats, MIEN_BIN as MIEN, mienTestOptions } from './common.mjs';
import { launchPage } from '../../tools/preview/render_still.mjs';

const FFMPEG = process.env.MIEN_FFMPEG || 'ffmpeg';
const haveFfmpeg = spawnSync(FFMPEG, ['-version']).status === 0 && spawnSync('ffprobe', ['-version']).status === 0;
// Skipped locally without ffmpeg (Debian package ffmpeg, which tools/deps.sh installs).
const opts = mienTestOptions.skip || haveFfmpeg ? mienTestOptions : { skip: `${FFMPEG} or ffprobe not found (apt-get install ffmpeg)` };
const SCRIPT = 'Hello there, [smile] my good friend.\n';
const FPS = 5, SIZE = 192;
let dir, video, bundle, speech, frames;

const probe = (file) => JSON.parse(execFileSync('ffprobe', ['-v', 'error', '-count_frames', '-show_streams', '-show_format', '-of', 'json', file], { encoding: 'utf8' }));
// Every frame of the video decoded by ffmpeg, as { width, height, rgba } images.
function decodeAll(file) {
  const raw = execFileSync(FFMPEG, ['-v', 'error', '-i', file, '-map', '0:v', '-f', 'rawvideo', '-pix_fmt', 'rgba', 'pipe:1'], { maxBuffer: 1 << 30 });
  const n = SIZE * SIZE * 4, out = [];
  for (let off = 0; off + n <= raw.length; off += n) out.push({ width: SIZE, height: SIZE, rgba: new Uint8Array(raw.subarray(off, off + n)) });
  return out;
}

before(() => {
  if (opts.skip) return;
  dir = mkdtempSync(join(tmpdir(), 'mien-preview-video-'));
  writeFileSync(join(dir, 'hi.mien'), SCRIPT);
  video = join(dir, 'hi.webm');
  const run = (sp) => execFileSync(MIEN, ['preview', join(dir, 'hi.mien'), '--three', THREE_DIR, '--speech', sp, '--video', video,
    '--video-fps', String(FPS), '--size', `${SIZE}x${SIZE}`, '--bundle', join(dir, 'hi.json')], { encoding: 'utf8' });
  // espeak-ng's speech when this build has it (the video then carries it), else the text model.
  let out;
  speech = 'espeak';
  try { out = run(speech); } catch (e) { speech = 'text'; out = run(speech); }
  bundle = JSON.parse(readFileSync(join(dir, 'hi.json'), 'utf8'));
  frames = Math.floor(bundle.duration * FPS + 1e-9) + 1;
  assert.equal(out, `video: ${video} (${frames} frames at ${FPS} fps, ${(frames / FPS).toFixed(3)} s${bundle.audio ? ', with speech' : ''})\n`);
});

after(() => { if (dir) rmSync(dir, { recursive: true, force: true }); });

test('ffprobe reads a WebM of VP9 with one frame per 1/fps and the speech in Opus', opts, () => {
  const p = probe(video);
  assert.match(p.format.format_name, /webm/);
  const v = p.streams.find((s) => s.codec_type === 'video');
  assert.equal(v.codec_name, 'vp9');
  assert.equal(v.width, SIZE); assert.equal(v.height, SIZE);
  assert.equal(v.r_frame_rate, `${FPS}/1`);
  assert.equal(Number(v.nb_read_frames), frames);
  const a = p.streams.filter((s) => s.codec_type === 'audio');
  if (!bundle.audio) { assert.equal(a.length, 0); return; }
  assert.equal(a.length, 1);
  assert.equal(a[0].codec_name, 'opus');
  // The speech is padded to the timeline's end; Opus packets are 20 ms, the encoder's delay 6.5 ms.
  const audioSeconds = Number(execFileSync(FFMPEG, ['-v', 'error', '-i', video, '-map', '0:a', '-f', 's16le', '-ac', '1', '-ar', '48000', 'pipe:1'], { maxBuffer: 1 << 28 }).length) / 2 / 48000;
  assert.ok(Math.abs(audioSeconds - bundle.duration) < 0.03, `the speech decodes to ${audioSeconds} s, the timeline lasts ${bundle.duration} s`);
});

test("each frame is the page's still at its time; the smile shows in the mouth, not the forehead", opts, () => {
  const decoded = decodeAll(video);
  assert.equal(decoded.length, frames);
  const smile = bundle.tracks[0].emblems.find((e) => e.name === 'smile');
  const k = Math.round(smile.apex * FPS);
  const still = (t, name) => {
    const png = join(dir, name);
    execFileSync(MIEN, ['preview', join(dir, 'hi.mien'), '--three', THREE_DIR, '--speech', speech, '--still', (t).toFixed(6), '--size', `${SIZE}x${SIZE}`, '-o', png]);
    return image(readFileSync(png));
  };
  const s0 = still(0, 'first.png'), sk = still(k / FPS, 'apex.png');
  // VP9 at quality 20 in limited-range 4:2:0: each channel is quantised again and the chroma
  // halved, so the largest channel of a pixel is off by about two levels (measured at 256 and 192
  // pixels: mean 2.3-2.7, 1.6-2.9 % of pixels over 8, at edges), a tenth of the smile's change of
  // the mouth (26-27).
  const whole = [0, 0, SIZE, SIZE];
  for (const [f, s] of [[0, s0], [k, sk]]) {
    const d = diffStats(decoded[f], s, whole);
    console.log(`frame ${f} against the still at ${(f / FPS).toFixed(1)} s: mean ${d.mean.toFixed(2)}, ${(100 * d.overFraction).toFixed(2)} % over 8`);
    assert.ok(d.mean < 3.5 && d.overFraction < 0.05, `frame ${f}: mean ${d.mean}, over 8: ${d.overFraction}`);
  }
  const W = SIZE, H = SIZE;
  const MOUTH = [0.37 * W, 0.54 * H, 0.63 * W, 0.66 * H], FOREHEAD = [0.38 * W, 0.18 * H, 0.62 * W, 0.28 * H];
  const mouth = diffStats(decoded[0], decoded[k], MOUTH), forehead = diffStats(decoded[0], decoded[k], FOREHEAD);
  console.log(`frames 0 and ${k}: mouth mean ${mouth.mean.toFixed(2)}, forehead mean ${forehead.mean.toFixed(2)}`);
  assert.ok(mouth.mean > 4, `the smile's apex frame does not change the mouth: mean ${mouth.mean}`);
  assert.ok(forehead.mean < 1, `the forehead changes between frames 0 and ${k}: mean ${forehead.mean}`);
});

test('Chromium plays the video to its end, at its size and length, and shows the same frames', opts, async () => {
  const html = join(dir, 'play.html');
  // The video arrives as a blob: URL, as from a file picker: a canvas fed from a file: video is
  // tainted and cannot be read back.
  writeFileSync(html, `<!doctype html><video id="v" muted></video><canvas id="c" width="${SIZE}" height="${SIZE}"></canvas>`);
  const log = { consoleErrors: [], requests: [], badRequests: [], pageErrors: [] };
  const browser = await launchPage({ width: 600, height: 400, log });
  try {
    const { page } = browser;
    await page.goto(pathToFileURL(html).href);
    const k = Math.round(bundle.tracks[0].emblems.find((e) => e.name === 'smile').apex * FPS);
    const r = await page.evaluate(async ({ k, fps, webm }) => {
      const v = document.getElementById('v');
      const failed = new Promise((_, reject) => v.addEventListener('error', () => reject(new Error(`video error ${v.error && v.error.code}: ${v.error && v.error.message}`))));
      const event = (name) => Promise.race([failed, new Promise((res) => v.addEventListener(name, res, { once: true }))]);
      const seek = (t) => { const done = event('seeked'); v.currentTime = t; return done; };
      const bytes = Uint8Array.from(atob(webm), (c) => c.charCodeAt(0));
      const meta = event('loadedmetadata');
      v.src = URL.createObjectURL(new Blob([bytes], { type: 'video/webm' }));
      await meta;
      // The middle of frame k's display interval, so that no rounding picks its neighbour.
      await seek((k + 0.5) / fps);
      const c = document.getElementById('c').getContext('2d', { willReadFrequently: true });
      c.drawImage(v, 0, 0);
      const px = Array.from(c.getImageData(0, 0, v.videoWidth, v.videoHeight).data);
      const info = { duration: v.duration, width: v.videoWidth, height: v.videoHeight, px };
      await seek(0);
      v.playbackRate = 4;
      const ended = event('ended');
      await v.play();
      await ended;
      return { ...info, ended: true, at: v.currentTime };
    }, { k, fps: FPS, webm: readFileSync(video).toString('base64') });
    assert.equal(r.width, SIZE); assert.equal(r.height, SIZE);
    assert.ok(Math.abs(r.duration - frames / FPS) < 0.05, `Chromium says the video lasts ${r.duration} s; it has ${frames} frames at ${FPS} fps`);
    assert.ok(r.ended);
    const shown = { width: SIZE, height: SIZE, rgba: Uint8Array.from(r.px) };
    const d = diffStats(decodeAll(video)[k], shown, [0, 0, SIZE, SIZE]);
    console.log(`Chromium's frame ${k} against ffmpeg's: mean ${d.mean.toFixed(2)}, max ${d.max}`);
    // The same VP9 stream through two decoders and two YUV-to-RGB conversions, both reading the
    // stream's BT.709 tags (measured mean 1.5-1.6; untagged, Chromium's guess gave 3.7).
    assert.ok(d.mean < 2.5, `Chromium shows another picture at frame ${k}: mean ${d.mean}`);
    assert.deepEqual(log.consoleErrors.concat(log.pageErrors), []);
  } finally {
    await browser.close();
  }
});

test('render_video.mjs refuses a video past its byte limit, exit 3, and leaves no output', opts, () => {
  const page = join(dir, 'page.html');
  execFileSync(MIEN, ['preview', join(dir, 'hi.mien'), '--three', THREE_DIR, '--speech', 'text', '-o', page]);
  const out = join(dir, 'small.webm');
  const r = spawnSync('node', [new URL('../../tools/preview/render_video.mjs', import.meta.url).pathname, page, '-o', out,
    '--fps', '5', '--frames', '4', '--hash', `still=1&size=${SIZE}x${SIZE}`, '--ffmpeg', FFMPEG, '--max-bytes', '2000'], { encoding: 'utf8' });
  assert.equal(r.status, 3, r.stderr);
  assert.equal(r.stderr, 'render_video.mjs: the video would be larger than the limit of 2000 bytes\n');
  assert.ok(!existsSync(out), 'the cut video was left behind');
});
