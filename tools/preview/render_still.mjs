#!/usr/bin/env node
// Renders a still (or a contact sheet) of a Mien preview page to PNG in headless Chromium, through
// the page's URL-hash interface (docs/preview-bundle.md, "Automation"). Strict by default: any
// console error, page error, or request for something other than a file:, data: or blob: URL
// fails the render with a message naming it. --record instead writes what happened as JSON (for
// tests that check the page is quiet and offline).
//
//   node render_still.mjs PAGE.html -o OUT.png [--hash 't=0.6&camera=front'] [--size 512x512]
//        [--record LOG.json] [--timeout 60000] [--retries 2] [--chromium /usr/bin/chromium]
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { createRequire } from 'node:module';

export const CHROMIUM = process.env.MIEN_CHROMIUM || '/usr/bin/chromium';

// SwiftShader gives WebGL 2 without a GPU and renders the same pixels on every machine with the
// same Chromium; the rest keeps Chromium from reaching the network on its own (updates, sync).
export const CHROMIUM_ARGS = [
  '--headless=new', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--no-sandbox',
  '--disable-gpu-sandbox', '--no-first-run', '--disable-background-networking',
  '--disable-component-update', '--disable-sync',
];

const ALLOWED = /^(file|data|blob):/;

export class RenderError extends Error {}
// Chromium did not launch, load, answer or signal ready in time: worth another try.
export class StallError extends RenderError {}

// npm installs into a scratch or build folder, never the source tree, and ES modules ignore
// NODE_PATH, so the folder holding node_modules is named by MIEN_PREVIEW_NODE_MODULES.
export async function loadPlaywright() {
  const dir = process.env.MIEN_PREVIEW_NODE_MODULES;
  try {
    const mod = dir ? await import(pathToFileURL(createRequire(join(resolve(dir), 'package.json')).resolve('playwright-core')).href)
      : await import('playwright-core');
    // playwright-core is CommonJS: its exports arrive as the default export.
    return mod.chromium ? mod : mod.default;
  } catch (e) {
    throw new RenderError(`playwright-core not found${dir ? ` under ${dir}` : ''}: run \`npm ci\` in a copy of tools/preview (package.json and package-lock.json) and set MIEN_PREVIEW_NODE_MODULES to that folder`);
  }
}

// Still size from a hash: sheet cells times the grid, or size=, or the page's 512x512 default.
export function canvasSize(hash) {
  const q = new URLSearchParams(hash.replace(/^#/, ''));
  const m = /^(\d+)x(\d+)$/.exec(q.get('size') || '');
  if (q.get('sheet')) {
    const n = q.get('sheet').split(',').length, cols = Math.ceil(Math.sqrt(n)), rows = Math.ceil(n / cols);
    const [cw, ch] = m ? [Number(m[1]), Number(m[2])] : [320, 320];
    return [cols * cw, rows * ch];
  }
  return m ? [Number(m[1]), Number(m[2])] : [512, 512];
}

// Loads page#hash, waits for the page's ready signal and returns
// { png: Buffer|null, consoleErrors: [string], requests: [url], badRequests: [url], pageErrors: [string] }.
// Throws RenderError in strict mode on any console error, page error or non-local request,
// and always when the page reports a bundle error or never becomes ready.
// evaluate, if given, is a function run in the page after the ready signal (with evaluateArg);
// its result is log.evaluated. screenshot: false skips the PNG.
// retries: how many more times to try, each with a fresh Chromium, when Chromium stalls (does not
// launch, load, answer or signal ready within timeoutMs). On the shared 2-core machine under load
// about one render in twelve stalled so, with the page's main thread not answering, in Chromium
// and not in the page's code (docs/preview-bundle.md). A stall is only ever a reason to try again,
// never to accept an image; log.stalls lists the stalls that were retried.
export async function renderStill(options) {
  const retries = options.retries === undefined ? 2 : options.retries;
  const stalls = [];
  for (let attempt = 0; ; attempt++) {
    try {
      const log = await renderOnce(options);
      log.stalls = stalls;
      return log;
    } catch (e) {
      if (!(e instanceof StallError) || attempt >= retries) {
        if (stalls.length) e.message += ` (after ${stalls.length} stalled ${stalls.length === 1 ? 'try' : 'tries'}: ${stalls.join('; ')})`;
        throw e;
      }
      stalls.push(e.message);
    }
  }
}

// Launches Chromium on a fresh profile folder with a width x height viewport, recording every
// request, console error and page error into `log` ({consoleErrors, requests, badRequests,
// pageErrors}). Returns { context, page, close }; close() shuts Chromium (waiting at most 20 s, then
// leaving it to Playwright's clean-up at exit rather than hanging the caller) and removes the profile.
export async function launchPage({ width, height, chromium = CHROMIUM, timeoutMs = 60000, log }) {
  const playwright = await loadPlaywright();
  const profile = mkdtempSync(join(tmpdir(), 'mien-chromium-'));
  let context;
  const close = async () => {
    if (context) await Promise.race([context.close().catch(() => {}), new Promise((r) => setTimeout(r, 20000).unref())]);
    rmSync(profile, { recursive: true, force: true });
  };
  try {
    context = await playwright.chromium.launchPersistentContext(profile, {
      executablePath: chromium, headless: true, args: CHROMIUM_ARGS,
      viewport: { width, height }, deviceScaleFactor: 1, timeout: Math.max(timeoutMs, 30000), // launching alone takes 2-5 s
    });
    context.on('request', (r) => {
      log.requests.push(r.url());
      if (!ALLOWED.test(r.url())) log.badRequests.push(r.url());
    });
    const page = context.pages()[0] || (await context.newPage());
    page.on('console', (m) => { if (m.type() === 'error') log.consoleErrors.push(m.text()); });
    page.on('pageerror', (e) => log.pageErrors.push(String(e && e.message || e)));
    return { context, page, close };
  } catch (e) {
    await close();
    throw asStall(e, `Chromium did not start`);
  }
}

// Waits until the page has drawn the view its hash asks for (docs/preview-bundle.md,
// "Automation"); StallError, saying what state the page is in, when it does not within timeoutMs,
// and RenderError when the page reports a bundle error. `label` names the view in the stall's
// message, `pageLabel` the page in the bundle error's (a bundle error is the page's, whatever view).
export async function waitReady(page, label, timeoutMs, log, pageLabel = label) {
  try {
    await page.waitForFunction(() => document.title === 'mien-ready' || document.title === 'mien-error', null, { timeout: timeoutMs });
  } catch (e) {
    // Say what state the page is in: a stuck animation-frame clock and a busy main thread are
    // different failures.
    const state = await Promise.race([
      page.evaluate(() => new Promise((resolve) => {
        const m = window.mien;
        const s = { title: document.title, viewer: !!m, dirty: m && m.dirty, readyPending: m && m.readyPending, scheduled: m && m.scheduled, visibility: document.visibilityState };
        let fired = false;
        requestAnimationFrame(() => { fired = true; });
        setTimeout(() => resolve({ ...s, animationFrameWithin1s: fired }), 1000);
      })),
      new Promise((r) => setTimeout(() => r('the page does not answer within 5 s'), 5000)),
    ]).catch((err) => `unknown (${err.message})`);
    throw new StallError(`${label}: the page did not signal ready within ${timeoutMs} ms (console errors: ${JSON.stringify(log.consoleErrors.concat(log.pageErrors))}; page state: ${JSON.stringify(state)})`);
  }
  const pageError = await page.evaluate(() => document.documentElement.getAttribute('data-mien-error'));
  if (pageError !== null) throw new RenderError(`${pageLabel}: the page reports: ${pageError}`);
}

// A Playwright timeout is a stall (worth another try); a RenderError stays what it is.
export function asStall(e, label) {
  if (e instanceof RenderError) return e;
  if (e && e.name === 'TimeoutError') return new StallError(`${label}: Chromium stalled: ${e.message.split('\n')[0]}`);
  return e;
}

// The strict mode's verdict on a log: a RenderError naming every console error, page error and
// non-local request, or null when there was none.
export function logProblems(label, log) {
  const problems = [
    ...log.consoleErrors.map((m) => `console error: ${m}`),
    ...log.pageErrors.map((m) => `page error: ${m}`),
    ...log.badRequests.map((u) => `network request: ${u}`),
  ];
  return problems.length ? new RenderError(`${label}: ${problems.join('; ')}`) : null;
}

// A PNG of the page's stage (the canvas, and a sheet's labels).
export function stagePng(page, timeoutMs) {
  return page.locator('#stage').screenshot({ type: 'png', animations: 'disabled', timeout: timeoutMs });
}

async function renderOnce({ page: pagePath, hash = 'still=1', strict = true, timeoutMs = 60000, chromium = CHROMIUM, evaluate = null, evaluateArg = null, screenshot = true }) {
  hash = hash.replace(/^#/, '');
  const [width, height] = canvasSize(hash);
  const url = `${pathToFileURL(resolve(pagePath)).href}#${hash}`;
  const label = `${pagePath}#${hash}`;
  const log = { png: null, consoleErrors: [], requests: [], badRequests: [], pageErrors: [] };
  const browser = await launchPage({ width, height, chromium, timeoutMs, log });
  try {
    const { page } = browser;
    // The page's own ready signal is what counts; 'load' would also wait for media elements.
    await page.goto(url, { waitUntil: 'domcontentloaded', timeout: timeoutMs });
    await waitReady(page, label, timeoutMs, log, pagePath);
    if (screenshot) log.png = await stagePng(page, timeoutMs);
    log.dom = await page.evaluate(() => ({
      currentWords: [...document.querySelectorAll('.piece.word.current')].map((e) => e.textContent),
      activeEmblems: [...document.querySelectorAll('.piece.emblem.active')].map((e) => e.textContent),
    }));
    if (evaluate) log.evaluated = await page.evaluate(evaluate, evaluateArg);
  } catch (e) {
    throw asStall(e, label);
  } finally {
    await browser.close();
  }
  if (strict) {
    const problem = logProblems(label, log);
    if (problem) throw problem;
  }
  return log;
}

function usage(msg) {
  if (msg) process.stderr.write(`render_still.mjs: ${msg}\n`);
  process.stderr.write('usage: node render_still.mjs PAGE.html -o OUT.png [--hash HASH] [--size WxH] [--record LOG.json] [--timeout MS] [--retries N] [--chromium PATH]\n');
  process.exit(2);
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const a = process.argv.slice(2);
  const opt = { hash: 'still=1', timeoutMs: 60000, chromium: CHROMIUM };
  for (let i = 0; i < a.length; i++) {
    const need = () => (i + 1 < a.length ? a[++i] : usage(`${a[i]} needs a value`));
    if (a[i] === '-o') opt.out = need();
    else if (a[i] === '--hash') opt.hash = need().replace(/^#/, '');
    else if (a[i] === '--size') opt.size = need();
    else if (a[i] === '--record') opt.record = need();
    else if (a[i] === '--timeout') opt.timeoutMs = Number(need());
    else if (a[i] === '--chromium') opt.chromium = need();
    else if (a[i] === '--retries') opt.retries = Number(need());
    else if (!opt.page && !a[i].startsWith('-')) opt.page = a[i];
    else usage(`unknown argument ${a[i]}`);
  }
  if (!opt.page || (!opt.out && !opt.record)) usage('a page and -o (or --record) are required');
  if (opt.size) {
    if (!/^\d+x\d+$/.test(opt.size)) usage('--size is WIDTHxHEIGHT');
    opt.hash = `${opt.hash.replace(/(^|&)size=[^&]*/g, '')}&size=${opt.size}`.replace(/^&/, '');
  }
  try {
    const log = await renderStill({ page: opt.page, hash: opt.hash, strict: !opt.record, timeoutMs: opt.timeoutMs, chromium: opt.chromium, retries: opt.retries });
    for (const st of log.stalls) process.stderr.write(`render_still.mjs: retried after: ${st}\n`);
    if (opt.out && log.png) writeFileSync(opt.out, log.png);
    if (opt.record) {
      const { png, ...rest } = log;
      writeFileSync(opt.record, JSON.stringify(rest, null, 1) + '\n');
    }
  } catch (e) {
    process.stderr.write(`render_still.mjs: ${e instanceof RenderError ? e.message : e.stack || e}\n`);
    process.exit(1);
  }
}
