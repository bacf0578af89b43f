// Shared set-up of the preview tests: where the npm packages are, and the synthetic page built
// once per test file in a fresh temporary folder.
import { existsSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { assembleFromFiles } from '../../tools/preview/assemble.mjs';
import { CHROMIUM, renderStill } from '../../tools/preview/render_still.mjs';
import { decodePng } from './png.mjs';
import { makeBundle } from './make_bundle.mjs';

// The folder holding node_modules with three and playwright-core (npm ci of tools/preview).
export const NODE_DIR = process.env.MIEN_PREVIEW_NODE_MODULES || '';
export const THREE_DIR = join(NODE_DIR, 'node_modules', 'three');

// Why the browser tests cannot run here, or null when they can.
export function browserMissing() {
  if (!NODE_DIR || !existsSync(join(THREE_DIR, 'build', 'three.module.js'))) return 'MIEN_PREVIEW_NODE_MODULES does not name a folder with node_modules/three (run npm ci of tools/preview there)';
  if (!existsSync(join(NODE_DIR, 'node_modules', 'playwright-core'))) return `no playwright-core under ${NODE_DIR}/node_modules`;
  if (!existsSync(CHROMIUM)) return `${CHROMIUM} not found (apt-get install chromium)`;
  return null;
}

// Writes the synthetic bundle's page (and any variant's) into a fresh folder, removed when the
// test process exits (each is about 16 MB: three.js inlined into every page).
export function buildPages(variants = {}) {
  const dir = mkdtempSync(join(tmpdir(), 'mien-preview-test-'));
  process.on('exit', () => rmSync(dir, { recursive: true, force: true }));
  const pages = {};
  for (const [name, edit] of Object.entries({ synthetic: (b) => b, ...variants })) {
    const b = makeBundle();
    const json = typeof edit === 'function' ? JSON.stringify(edit(b) || b) : edit;
    pages[name] = join(dir, `${name}.html`);
    writeFileSync(pages[name], assembleFromFiles(json, THREE_DIR));
  }
  return { dir, pages };
}

export function image(png) { return decodePng(png); }

// Per-pixel largest channel difference of two same-sized images, over a box [x0, x1) x [y0, y1).
export function diffStats(a, b, [x0, y0, x1, y1] = [0, 0, a.width, a.height], threshold = 8) {
  if (a.width !== b.width || a.height !== b.height) throw new Error(`sizes differ: ${a.width}x${a.height} and ${b.width}x${b.height}`);
  let sum = 0, max = 0, over = 0, n = 0;
  for (let y = Math.max(0, Math.floor(y0)); y < Math.min(a.height, Math.ceil(y1)); y++) {
    for (let x = Math.max(0, Math.floor(x0)); x < Math.min(a.width, Math.ceil(x1)); x++) {
      const i = 4 * (y * a.width + x);
      const d = Math.max(Math.abs(a.rgba[i] - b.rgba[i]), Math.abs(a.rgba[i + 1] - b.rgba[i + 1]), Math.abs(a.rgba[i + 2] - b.rgba[i + 2]));
      sum += d; max = Math.max(max, d); if (d > threshold) over++; n++;
    }
  }
  return { mean: sum / n, max, overFraction: over / n, pixels: n };
}

// The tests of pages the mien binary makes (MIEN_BIN): renderStill with a 30 s budget per still,
// each stall it retried after reported, and the test options that skip without a browser or mien.
export const MIEN_BIN = process.env.MIEN_BIN || '';
export function renderMienStill(o) {
  return renderStill({ timeoutMs: 30000, ...o }).then((log) => {
    for (const st of log.stalls) console.log(`retried after a stall: ${st}`);
    return log;
  });
}
const mienMissing = browserMissing() || (MIEN_BIN ? null : 'MIEN_BIN does not name the mien binary');
export const mienTestOptions = mienMissing ? { skip: mienMissing } : { timeout: 400000 };
