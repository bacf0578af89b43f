#!/usr/bin/env node
// Renders a Mien preview page to a WebM video: frame i is the page's still at time i / fps (the
// same hash interface and the same renderer as render_still.mjs), piped as PNGs into ffmpeg, which
// encodes VP9 and, when given the speech WAV, muxes it as Opus. The same strict rules as a still:
// any console error, page error or non-local request fails the video.
//
//   node render_video.mjs PAGE.html -o OUT.webm --fps 30 --frames 102 [--wav SPEECH.wav]
//        [--hash 'still=1&camera=front&size=512x512'] [--ffmpeg /usr/bin/ffmpeg] [--max-bytes N]
//        [--timeout 60000] [--retries 2] [--chromium /usr/bin/chromium]
import { spawn } from 'node:child_process';
import { existsSync, rmSync, statSync } from 'node:fs';
import { resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import {
  CHROMIUM, RenderError, StallError, asStall, canvasSize, launchPage, logProblems, stagePng, waitReady,
} from './render_still.mjs';

// ffmpeg's arguments for a PNG stream on standard input (and the WAV) to `out`. VP9 (profile 0,
// 4:2:0, which every browser plays) at constant quality 20 with the realtime deadline: the encoder
// is never what a frame waits for, next to the 300-450 ms SwiftShader takes to draw and capture
// it. 4:2:0 needs even sides, hence the pad (one row or column of black at most). The pixels are
// converted with BT.709 and the stream says so (sRGB transfer, limited range): untagged, Chromium
// and ffmpeg decode with different matrices. -fs stops ffmpeg at the byte limit, reported as too
// large.
export function ffmpegArgs({ fps, wav, out, maxBytes }) {
  const args = ['-hide_banner', '-nostdin', '-loglevel', 'error', '-f', 'image2pipe', '-c:v', 'png',
    '-framerate', String(fps), '-i', 'pipe:0'];
  if (wav) args.push('-i', wav);
  args.push('-map', '0:v');
  if (wav) args.push('-map', '1:a');
  args.push('-vf', 'pad=ceil(iw/2)*2:ceil(ih/2)*2,scale=out_color_matrix=bt709:out_range=tv,format=yuv420p',
    '-colorspace', 'bt709', '-color_primaries', 'bt709', '-color_trc', 'iec61966-2-1', '-color_range', 'tv',
    '-c:v', 'libvpx-vp9', '-crf', '20',
    '-b:v', '0', '-deadline', 'realtime', '-cpu-used', '8', '-row-mt', '1');
  if (wav) args.push('-c:a', 'libopus', '-b:a', '64k', '-ar', '48000');
  if (maxBytes) args.push('-fs', String(maxBytes));
  args.push('-f', 'webm', out);
  return args;
}

// ffmpeg stopped at --max-bytes (-fs) before the last frame: the video would be larger.
export class SizeLimitError extends RenderError {}

// Starts ffmpeg; returns { write(buffer) -> Promise, finish() -> Promise<void> }. finish() closes
// the stream and rejects with ffmpeg's own message when it exits with a failure.
function startEncoder(ffmpeg, options) {
  const child = spawn(ffmpeg, ffmpegArgs(options), { stdio: ['pipe', 'ignore', 'pipe'] });
  let stderr = '';
  child.stderr.on('data', (d) => { if (stderr.length < 8192) stderr += d; });
  const exited = new Promise((res) => {
    child.on('error', (e) => res({ code: -1, error: e.message }));
    child.on('close', (code, signal) => res({ code: code === null ? 128 : code, signal }));
  });
  // A write after ffmpeg has gone fails with EPIPE; the exit status says why.
  child.stdin.on('error', () => {});
  const fail = async () => {
    const r = await exited;
    // With -fs ffmpeg ends, successfully, when the file reaches the limit: before the last frame
    // that means the video does not fit.
    if (r.code === 0 && options.maxBytes) return new SizeLimitError(`the video would be larger than the limit of ${options.maxBytes} bytes`);
    return new RenderError(`ffmpeg ${r.error ? `could not start (${r.error})` : `exited with ${r.code}${r.signal ? ` (${r.signal})` : ''}`}${stderr.trim() ? `: ${stderr.trim()}` : ''}`);
  };
  return {
    write: (buffer) => new Promise((res, rej) => {
      if (child.stdin.destroyed || child.exitCode !== null) return fail().then(rej);
      if (child.stdin.write(buffer)) return res();
      const onDrain = () => { child.stdin.off('close', onClose); res(); };
      const onClose = () => { child.stdin.off('drain', onDrain); fail().then(rej); };
      child.stdin.once('drain', onDrain);
      child.stdin.once('close', onClose);
    }),
    finish: async () => {
      child.stdin.end();
      const r = await exited;
      if (r.code !== 0) throw await fail();
    },
    // True when the file ffmpeg wrote reached maxBytes (it may then lack the last frames).
    full: () => options.maxBytes > 0 && existsSync(options.out) && statSync(options.out).size >= options.maxBytes,
    kill: () => { if (child.exitCode === null) child.kill('SIGKILL'); },
    exited,
  };
}

// Renders frames 0..frames-1 of `page` (hash base plus t=i/fps) into the WebM `out`. Resolves
// with { stalls: [message] }; throws RenderError (or StallError after `retries` restarts, or
// SizeLimitError, for which the command line exits 3, when the file would pass maxBytes).
// A stall restarts Chromium at the frame that stalled: frames already encoded stay.
// onFrame(i), when given, is called after each frame is encoded (progress).
export async function renderVideo({ page: pagePath, out, fps, frames, wav = null, hash = 'still=1', ffmpeg = 'ffmpeg',
  maxBytes = 0, timeoutMs = 60000, retries = 2, chromium = CHROMIUM, onFrame = null }) {
  if (!(fps > 0) || !Number.isInteger(frames) || frames < 1) throw new RenderError(`need fps > 0 and frames >= 1 (got ${fps}, ${frames})`);
  hash = hash.replace(/^#/, '').split('&').filter((p) => p && !/^t=/.test(p)).join('&');
  if (!/(^|&)still=1(&|$)/.test(hash)) hash = `still=1${hash ? `&${hash}` : ''}`;
  const [width, height] = canvasSize(hash);
  const base = pathToFileURL(resolve(pagePath)).href;
  const encoder = startEncoder(ffmpeg, { fps, wav, out, maxBytes });
  const stalls = [];
  let next = 0;
  try {
    while (next < frames) {
      const log = { consoleErrors: [], requests: [], badRequests: [], pageErrors: [] };
      let browser = null;
      try {
        // A launch that stalls is retried like a frame that does.
        browser = await launchPage({ width, height, chromium, timeoutMs, log });
        const frameHash = (i) => `${hash}&t=${(i / fps).toFixed(6)}`;
        await browser.page.goto(`${base}#${frameHash(next)}`, { waitUntil: 'domcontentloaded', timeout: timeoutMs });
        for (; next < frames; next++) {
          const label = `${pagePath}#${frameHash(next)}`;
          // The page's hashchange handler resets its ready title until that view is drawn; the
          // event is queued, so wait for it (a listener added later runs after the page's).
          if (browser.page.url() !== `${base}#${frameHash(next)}`) {
            await browser.page.evaluate((h) => new Promise((res) => {
              window.addEventListener('hashchange', () => res(), { once: true });
              location.hash = h;
            }), frameHash(next));
          }
          await waitReady(browser.page, label, timeoutMs, log);
          const png = await stagePng(browser.page, timeoutMs);
          const problem = logProblems(label, log);
          if (problem) throw problem;
          await encoder.write(png);
          if (onFrame) onFrame(next);
        }
      } catch (e) {
        const err = asStall(e, `${pagePath} frame ${next}`);
        if (!(err instanceof StallError) || stalls.length >= retries) {
          if (stalls.length) err.message += ` (after ${stalls.length} stalled ${stalls.length === 1 ? 'try' : 'tries'}: ${stalls.join('; ')})`;
          throw err;
        }
        stalls.push(err.message);
      } finally {
        if (browser) await browser.close();
      }
    }
    await encoder.finish();
    if (encoder.full()) throw new SizeLimitError(`the video would be larger than the limit of ${maxBytes} bytes`);
  } catch (e) {
    // A video cut short is not left behind as if it were whole.
    encoder.kill();
    await encoder.exited;
    rmSync(out, { force: true });
    throw e;
  }
  return { stalls };
}

function usage(msg) {
  if (msg) process.stderr.write(`render_video.mjs: ${msg}\n`);
  process.stderr.write('usage: node render_video.mjs PAGE.html -o OUT.webm --fps F --frames N [--wav W] [--hash HASH] [--ffmpeg PATH] [--max-bytes N] [--timeout MS] [--retries N] [--chromium PATH]\n');
  process.exit(2);
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const a = process.argv.slice(2);
  const opt = { hash: 'still=1', timeoutMs: 60000, chromium: CHROMIUM, ffmpeg: 'ffmpeg' };
  for (let i = 0; i < a.length; i++) {
    const need = () => (i + 1 < a.length ? a[++i] : usage(`${a[i]} needs a value`));
    if (a[i] === '-o') opt.out = need();
    else if (a[i] === '--fps') opt.fps = Number(need());
    else if (a[i] === '--frames') opt.frames = Number(need());
    else if (a[i] === '--wav') opt.wav = need();
    else if (a[i] === '--hash') opt.hash = need();
    else if (a[i] === '--ffmpeg') opt.ffmpeg = need();
    else if (a[i] === '--max-bytes') opt.maxBytes = Number(need());
    else if (a[i] === '--timeout') opt.timeoutMs = Number(need());
    else if (a[i] === '--retries') opt.retries = Number(need());
    else if (a[i] === '--chromium') opt.chromium = need();
    else if (!opt.page && !a[i].startsWith('-')) opt.page = a[i];
    else usage(`unknown argument ${a[i]}`);
  }
  if (!opt.page || !opt.out || !opt.fps || !opt.frames) usage('a page, -o, --fps and --frames are required');
  try {
    const { stalls } = await renderVideo(opt);
    for (const st of stalls) process.stderr.write(`render_video.mjs: retried after: ${st}\n`);
  } catch (e) {
    process.stderr.write(`render_video.mjs: ${e instanceof RenderError ? e.message : e.stack || e}\n`);
    process.exit(e instanceof SizeLimitError ? 3 : 1);
  }
}
