// The viewer page end to end in a real browser: Playwright (playwright-core) driving Debian's chromium headless
// against `ugvr serve`. Opens the page, waits for the first image, drags to orbit (the image changes, and once
// still the page's full-size image is exactly what /api/render gives for the camera the page reports), drags an
// opacity node (the image changes again), then the colour map, the field, the surfaces and the legend (each a new
// image, the same as /api/render's), checks "Copy scene JSON" and "Download PNG" against the frame on screen, and
// saves a screenshot.
//
// node viewer_e2e.cjs UGVR_BINARY MESH NODE_MODULES_DIR CHROMIUM OUT_DIR
'use strict';
const { spawn } = require('child_process');
const fs = require('fs');
const http = require('http');
const path = require('path');
const readline = require('readline');

const [ugvr, mesh, nodeModules, chromiumPath, outDir] = process.argv.slice(2);
const { chromium } = require(path.resolve(nodeModules, 'playwright-core'));

function fail(message) {
  throw new Error(message);
}

// `ugvr serve MESH --port 0`: resolves to {proc, port} once it prints its URL.
function startServer() {
  return new Promise((resolve, reject) => {
    const proc = spawn(ugvr, ['serve', mesh, '--port', '0', '--threads', '2'], { stdio: ['ignore', 'pipe', 'inherit'] });
    const lines = readline.createInterface({ input: proc.stdout });
    const timer = setTimeout(() => reject(new Error('ugvr serve printed no URL within 180 s')), 180000);
    lines.on('line', (line) => {
      const m = /http:\/\/[^/]+:(\d+)\//.exec(line);
      if (m) { clearTimeout(timer); resolve({ proc, port: Number(m[1]) }); }
    });
    proc.on('exit', (code) => reject(new Error(`ugvr serve exited (${code}) before listening`)));
  });
}

function postScene(port, body) {
  return new Promise((resolve, reject) => {
    const req = http.request({ host: '127.0.0.1', port, path: '/api/render', method: 'POST',
      headers: { 'Content-Type': 'application/json' } }, (res) => {
      const chunks = [];
      res.on('data', (c) => chunks.push(c));
      res.on('end', () => resolve({ status: res.statusCode, body: Buffer.concat(chunks) }));
    });
    req.on('error', reject);
    req.end(body);
  });
}

async function settledFrame(page, after) {
  await page.waitForFunction((n) => window.ugvrViewer && window.ugvrViewer.fullFrames > n && window.ugvrViewer.settled(),
    after, { timeout: 120000, polling: 100 });
  const sceneJson = await page.evaluate(() => window.ugvrViewer.lastFull.sceneJson);
  const png = Buffer.from(await page.evaluate(() => window.ugvrViewer.lastFullBase64()), 'base64');
  const frames = await page.evaluate(() => window.ugvrViewer.fullFrames);
  const error = await page.evaluate(() => window.ugvrViewer.error);
  if (error) fail(`the page shows an error: ${error}`);
  return { sceneJson, png, frames };
}

async function expectSameAsApi(port, frame, what) {
  const api = await postScene(port, frame.sceneJson);
  if (api.status !== 200) fail(`${what}: /api/render answered ${api.status}: ${api.body}`);
  if (!api.body.equals(frame.png))
    fail(`${what}: the page's image (${frame.png.length} bytes) is not /api/render's (${api.body.length} bytes) for the scene it reports`);
}

async function main() {
  fs.mkdirSync(outDir, { recursive: true });
  const server = await startServer();
  const browser = await chromium.launch({ executablePath: chromiumPath, headless: true, args: ['--no-sandbox', '--no-proxy-server'] });
  let exitCode = null;
  try {
    const page = await browser.newPage({ viewport: { width: 900, height: 600 }, deviceScaleFactor: 1 });
    const pageErrors = [];
    page.on('pageerror', (e) => pageErrors.push(String(e)));
    page.on('console', (m) => { if (m.type() === 'error') pageErrors.push(m.text()); });
    await page.goto(`http://127.0.0.1:${server.port}/`);

    const first = await settledFrame(page, 0);
    const firstScene = JSON.parse(first.sceneJson);
    if (firstScene.width !== 900 || firstScene.height !== 600) fail(`the first frame is ${firstScene.width}x${firstScene.height}, not the view's 900x600`);
    await expectSameAsApi(server.port, first, 'the first frame');

    // Orbit: a drag across the view, in small steps as a hand makes it.
    const previewsBefore = await page.evaluate(() => window.ugvrViewer.previewFrames);
    await page.mouse.move(300, 300);
    await page.mouse.down();
    for (let k = 1; k <= 20; ++k) {
      await page.mouse.move(300 + 8 * k, 300 + 2 * k);
      await page.waitForTimeout(30);
    }
    await page.mouse.up();
    const orbited = await settledFrame(page, first.frames);
    const previews = await page.evaluate(() => window.ugvrViewer.previewFrames);
    if (previews <= previewsBefore) fail('no preview frame was shown while dragging');
    const orbitedScene = JSON.parse(orbited.sceneJson);
    if (JSON.stringify(orbitedScene.camera.position) === JSON.stringify(firstScene.camera.position)) fail('dragging did not move the camera');
    if (orbited.png.equals(first.png)) fail('the image did not change after the orbit');
    await expectSameAsApi(server.port, orbited, 'after the orbit');

    // The opacity editor: the densest node dragged down to zero.
    const k = await page.evaluate(() => {
      const pts = window.ugvrViewer.scene.transfer_function.opacity_points;
      return pts.reduce((best, p, i) => (p[1] > pts[best][1] ? i : best), 0);
    });
    const node = await page.evaluate((i) => window.ugvrViewer.opacityNodeOnPage(i), k);
    const canvas = await page.locator('#opacity').boundingBox();
    await page.mouse.move(node.x, node.y);
    await page.mouse.down();
    await page.mouse.move(node.x, canvas.y + canvas.height / 2, { steps: 5 });
    await page.mouse.move(node.x, canvas.y + canvas.height + 20, { steps: 5 });
    await page.mouse.up();
    const edited = await settledFrame(page, orbited.frames);
    const before = orbitedScene.transfer_function.opacity_points, after = JSON.parse(edited.sceneJson).transfer_function.opacity_points;
    if (!(after[k][1] === 0 && before[k][1] > 0)) fail(`the node did not move to opacity 0: ${JSON.stringify(before[k])} -> ${JSON.stringify(after[k])}`);
    if (edited.png.equals(orbited.png)) fail('the image did not change after the opacity edit');
    await expectSameAsApi(server.port, edited, 'after the opacity edit');

    // The other controls: each gives a scene the server renders (not a 400) and a new image, the page's own.
    let last = edited;
    const control = async (what, act, check) => {
      await act();
      const frame = await settledFrame(page, last.frames);
      if (frame.png.equals(last.png)) fail(`${what}: the image did not change`);
      if (check) check(JSON.parse(frame.sceneJson));
      await expectSameAsApi(server.port, frame, what);
      last = frame;
    };
    await control('colour map Viridis', () => page.selectOption('#colormap', 'Viridis'), (s) => {
      if (s.colormap !== 'Viridis' || s.transfer_function.color_points) fail(`the colour map is not in the scene: ${JSON.stringify(s.colormap)}`);
    });
    const viridis = last;
    await control('surfaces off', () => page.uncheck('#surfaces'), (s) => { if (s.surfaces !== 'none') fail(`surfaces ${s.surfaces}`); });
    await control('surfaces on again', () => page.check('#surfaces'));
    if (!last.png.equals(viridis.png)) fail('surfaces off and on again: not the image of before');
    await control('legend on', () => page.check('#legend'), (s) => { if (!s.legend || s.legend.position !== 'left') fail(`the legend is not on the left: ${JSON.stringify(s.legend)}`); });
    await page.screenshot({ path: path.join(outDir, 'viewer.png') });
    await control('field Umag', () => page.selectOption('#field', 'Umag'), (s) => { if (s.field !== 'Umag') fail(`field ${s.field}`); });
    await page.click('#copy');
    const copied = await page.locator('#sceneText').inputValue();
    if (copied !== last.sceneJson) fail('"Copy scene JSON" gave another scene than the one on screen');
    const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download')]);
    const downloaded = fs.readFileSync(await download.path());
    if (!downloaded.equals(last.png)) fail('"Download PNG" gave another image than the one on screen');

    const stats = await page.locator('#stats').textContent();
    if (!/ms\/frame .* M tets\/s/.test(stats)) fail(`the frame time and tets/s are not shown: "${stats}"`);
    fs.writeFileSync(path.join(outDir, 'viewer-scene.json'), last.sceneJson);
    if (pageErrors.length) fail(`the page reported errors: ${pageErrors.join('; ')}`);
    console.log(`viewer end to end: ok (${previews - previewsBefore} previews while dragging; screenshot ${path.join(outDir, 'viewer.png')})`);
  } finally {
    await browser.close();
    server.proc.kill('SIGTERM');
    exitCode = await new Promise((resolve) => server.proc.on('exit', (code) => resolve(code)));
  }
  if (exitCode !== 0) fail(`ugvr serve exited with ${exitCode} on SIGTERM`);
}

main().catch((e) => { console.error(`viewer end to end: FAILED: ${e.message}`); process.exit(1); });
