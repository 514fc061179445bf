// The viewer's interaction latency (docs/viewer.md, "Latency"): from a drag event to the preview it caused on
// screen, in headless Chromium driven by Playwright, on ONERA M6's full view and close-up (bench/scenes/
// onera-full.json, onera-wing.json, at their 400 x 400). A measurement, not a pass/fail test.
//
// node bench/serve_latency.cjs UGVR_BINARY MESH NODE_MODULES_DIR [SECONDS_PER_VIEW] [THREADS]
// (NODE_MODULES_DIR: build/e2e/node_modules after scripts/install-viewer-test-deps.sh build)
//
// The pointer moves at 60 events a second along a circle for SECONDS_PER_VIEW (default 10); each event changes
// the scene's version, and each preview shown is timed from the event of the version it renders. Printed per
// view: previews shown, median and 90th percentile of that latency, the median preview size and frame time.
'use strict';
const { spawn } = require('child_process');
const path = require('path');
const readline = require('readline');

const [ugvr, mesh, nodeModules, secondsArg, threadsArg] = process.argv.slice(2);
if (!ugvr || !mesh || !nodeModules) {
  console.error('usage: node bench/serve_latency.cjs UGVR_BINARY MESH NODE_MODULES_DIR [SECONDS_PER_VIEW] [THREADS]');
  process.exit(2);
}
const { chromium } = require(path.resolve(nodeModules, 'playwright-core'));
const seconds = Number(secondsArg || 10);
const views = [['full view', 'onera-full.json'], ['close-up', 'onera-wing.json']];

function startServer(scene) {
  const args = ['serve', mesh, '--scene', scene, '--port', '0', ...(threadsArg ? ['--threads', threadsArg] : [])];
  return new Promise((resolve, reject) => {
    const proc = spawn(ugvr, args, { stdio: ['ignore', 'pipe', 'inherit'] });
    readline.createInterface({ input: proc.stdout }).on('line', (line) => {
      const m = /http:\/\/[^/]+:(\d+)\//.exec(line);
      if (m) resolve({ proc, port: Number(m[1]) });
    });
    proc.on('exit', (code) => reject(new Error(`ugvr serve exited (${code})`)));
  });
}

const quantile = (sorted, p) => sorted[Math.min(sorted.length - 1, Math.floor(p * sorted.length))];

async function measure(browser, name, scene) {
  const server = await startServer(path.join(__dirname, 'scenes', scene));
  try {
    const page = await browser.newPage({ viewport: { width: 400, height: 400 }, deviceScaleFactor: 1 });
    await page.goto(`http://127.0.0.1:${server.port}/`);
    await page.waitForFunction(() => window.ugvrViewer && window.ugvrViewer.fullFrames > 0 && window.ugvrViewer.settled(),
      null, { timeout: 300000 });
    await page.evaluate(() => {
      const v = window.ugvrViewer;
      v.bench = { changedAt: new Map(), latencies: [], sizes: [], frameMs: [] };
      v.onChanged = (version, t) => v.bench.changedAt.set(version, t);
      v.onShown = (kind, version, t) => {
        if (kind !== 'preview' || !v.bench.changedAt.has(version)) return;
        v.bench.latencies.push(t - v.bench.changedAt.get(version));
        v.bench.sizes.push(Math.round(v.previewScale * 400));
        v.bench.frameMs.push(v.lastMs);
      };
    });
    await page.keyboard.press('h');  // the controls hidden: the drag goes to the image
    const cx = 200, cy = 200, r = 80;
    await page.mouse.move(cx + r, cy);
    await page.mouse.down();
    const events = Math.round(seconds * 60);
    for (let k = 1; k <= events; ++k) {
      const t = (2 * Math.PI * k) / 120;
      await page.mouse.move(cx + r * Math.cos(t), cy + r * Math.sin(t));
      await page.waitForTimeout(1000 / 60);
    }
    await page.mouse.up();
    const b = await page.evaluate(() => window.ugvrViewer.bench);
    const lat = [...b.latencies].sort((x, y) => x - y);
    if (!lat.length) throw new Error(`${name}: no preview was shown`);
    const med = (a) => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)];
    console.log(`${name}: ${lat.length} previews in ${seconds} s of dragging; drag event -> preview shown: ` +
      `median ${quantile(lat, 0.5).toFixed(1)} ms, p90 ${quantile(lat, 0.9).toFixed(1)} ms; ` +
      `median preview ${med(b.sizes)} px a side, frame ${med(b.frameMs).toFixed(1)} ms`);
    await page.close();
  } finally {
    server.proc.kill('SIGTERM');
  }
}

(async () => {
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true,
    args: ['--no-sandbox', '--no-proxy-server'] });
  try {
    for (const [name, scene] of views) await measure(browser, name, scene);
  } finally {
    await browser.close();
  }
})().catch((e) => { console.error(e.message); process.exit(1); });
