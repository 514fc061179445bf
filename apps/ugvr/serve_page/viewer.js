// The ugvr viewer page (docs/viewer.md): the scene is kept here as scene-file JSON, every change is sent to
// POST /api/render, and the image shown is what the server rendered for exactly that scene. While the camera
// moves, frames are asked for at a reduced size chosen to keep at least 15 frames per second; once it is still,
// at full size. Plain JavaScript, no libraries, nothing fetched but this server's API.
'use strict';

const TARGET_PREVIEW_MS = 1000 / 15;  // the whole round trip of a preview frame
const STILL_AFTER_MS = 150;           // no input for this long: the camera is still
const HISTOGRAM_EDGE = 8;             // pixels around the opacity editor's plot

const clientId = 'page-' + Math.random().toString(36).slice(2, 10);
const $ = (id) => document.getElementById(id);

const viewer = {
  info: null,
  scene: null,          // the scene being shown, as sent
  startScene: null,     // as /api/info gave it (Reset view, "the scene's colours")
  version: 0,           // bumped on every change of the scene
  previewScale: 0.5,    // preview size over full size (both sides)
  fullFrames: 0,        // full-size frames shown
  previewFrames: 0,
  lastFull: null,       // {version, sceneJson, blob}: the full-size frame on screen
  lastMs: 0,
  error: '',
};
window.ugvrViewer = viewer;  // read by the end-to-end test and handy in the console

// ---- vectors ----
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const mul = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm = (a) => Math.sqrt(dot(a, a));
const unit = (a) => mul(a, 1 / norm(a));
// Rodrigues: v turned by `deg` about the unit axis.
function rotate(v, axis, deg) {
  const t = deg * Math.PI / 180, c = Math.cos(t), s = Math.sin(t);
  return add(add(mul(v, c), mul(cross(axis, v), s)), mul(axis, dot(axis, v) * (1 - c)));
}

// ---- the camera (scene keys position, focal_point, view_up, view_angle_deg, parallel, parallel_scale) ----
const PARAVIEW_NAMES = { CameraPosition: 'position', CameraFocalPoint: 'focal_point', CameraViewUp: 'view_up',
  CameraViewAngle: 'view_angle_deg', CameraParallelProjection: 'parallel', CameraParallelScale: 'parallel_scale' };
function normaliseCamera(camera) {
  for (const [pv, key] of Object.entries(PARAVIEW_NAMES))
    if (pv in camera) { camera[key] = key === 'parallel' ? Boolean(camera[pv]) : camera[pv]; delete camera[pv]; }
  if (!camera.view_up) camera.view_up = [0, 1, 0];
  if (!camera.view_angle_deg) camera.view_angle_deg = 30;
  return camera;
}
function orthogonalUp(camera) {
  const d = unit(sub(camera.focal_point, camera.position));
  camera.view_up = unit(sub(camera.view_up, mul(d, dot(d, camera.view_up))));
}
// Turns about view_up (azimuth) and about the image's horizontal axis (elevation), through the focal point.
function orbit(camera, azimuthDeg, elevationDeg) {
  orthogonalUp(camera);
  const up = camera.view_up;
  let offset = rotate(sub(camera.position, camera.focal_point), up, azimuthDeg);
  const right = unit(cross(mul(offset, -1), up));
  offset = rotate(offset, right, elevationDeg);
  camera.position = add(camera.focal_point, offset);
  camera.view_up = rotate(up, right, elevationDeg);
  orthogonalUp(camera);
}
function zoom(camera, factor) {
  if (camera.parallel) camera.parallel_scale = (camera.parallel_scale || 1) / factor;
  else camera.position = add(camera.focal_point, mul(sub(camera.position, camera.focal_point), 1 / factor));
}
// Moves eye and focal point together by (dx, dy) screen pixels of a view `heightPx` tall.
function pan(camera, dx, dy, heightPx) {
  orthogonalUp(camera);
  const toFocal = sub(camera.focal_point, camera.position);
  const worldHeight = camera.parallel ? 2 * (camera.parallel_scale || 1)
                                      : 2 * norm(toFocal) * Math.tan(camera.view_angle_deg * Math.PI / 360);
  const perPixel = worldHeight / heightPx;
  const right = unit(cross(toFocal, camera.view_up));
  const move = add(mul(right, -dx * perPixel), mul(camera.view_up, dy * perPixel));
  camera.position = add(camera.position, move);
  camera.focal_point = add(camera.focal_point, move);
}

// ---- sizes ----
function fullSize() {
  const view = $('view'), ratio = window.devicePixelRatio || 1, limits = viewer.info.limits;
  let w = Math.max(16, Math.round(view.clientWidth * ratio)), h = Math.max(16, Math.round(view.clientHeight * ratio));
  const side = Math.min(limits.max_image_side, 4096), scale = Math.min(1, side / w, side / h);
  return [Math.max(1, Math.round(w * scale)), Math.max(1, Math.round(h * scale))];
}

// ---- rendering ----
let inflight = null;      // {kind, version}
let wanted = null;        // 'preview' | 'full' | null
let stillTimer = 0;
let pointerActive = false;

function sceneJson(scene) { return JSON.stringify(scene, null, 2); }

function changed(kind) {
  viewer.version += 1;
  if (viewer.onChanged) viewer.onChanged(viewer.version, performance.now());  // bench/serve_latency.cjs
  clearTimeout(stillTimer);
  if (kind === 'preview') {
    stillTimer = setTimeout(() => { if (!pointerActive) request('full'); }, STILL_AFTER_MS);
  }
  request(kind);
}

function request(kind) {
  wanted = kind;
  pump();
}

function pump() {
  if (!wanted) return;
  // One request at a time, except that a preview need not wait behind a full-size frame (the server drops the
  // older one if it has not started: latest wins).
  if (inflight && !(inflight.kind === 'full' && wanted === 'preview')) return;
  const kind = wanted;
  wanted = null;
  send(kind);
}

async function send(kind) {
  const [fw, fh] = fullSize();
  const scene = JSON.parse(JSON.stringify(viewer.scene));
  const s = kind === 'preview' ? viewer.previewScale : 1;
  scene.width = Math.max(16, Math.round(fw * s));
  scene.height = Math.max(16, Math.round(fh * s));
  if (kind === 'full') {
    viewer.scene.width = scene.width;
    viewer.scene.height = scene.height;
  }
  const body = sceneJson(scene);
  const me = { kind, version: viewer.version };
  inflight = me;
  const t0 = performance.now();
  try {
    const url = kind === 'preview' ? '/api/render?format=jpeg&quality=80' : '/api/render';
    const res = await fetch(url, { method: 'POST', body, headers: { 'Content-Type': 'application/json', 'X-Ugvr-Client': clientId } });
    if (res.status === 409) return;  // superseded by our own newer request
    if (!res.ok) { showError(await res.text()); return; }
    const blob = await res.blob();
    const ms = Number(res.headers.get('X-Ugvr-Frame-Ms'));
    const roundTrip = performance.now() - t0;
    if (kind === 'preview') adaptPreview(roundTrip);
    if (me.version !== viewer.version && kind === 'full') return;  // stale: the scene changed meanwhile
    await show(blob);
    if (viewer.onShown) viewer.onShown(kind, me.version, performance.now());
    showError('');
    viewer.lastMs = ms;
    showStats(ms, scene, kind, roundTrip);
    if (kind === 'full') {
      viewer.fullFrames += 1;
      viewer.lastFull = { version: me.version, sceneJson: body, blob };
    } else {
      viewer.previewFrames += 1;
    }
  } catch (e) {
    showError(String(e));
  } finally {
    if (inflight === me) inflight = null;
    // The scene changed while this frame was made: the next one, small while the input goes on.
    if (!wanted && me.version !== viewer.version)
      wanted = pointerActive || Date.now() - lastInput < STILL_AFTER_MS ? 'preview' : 'full';
    pump();
  }
}

// The preview's size follows the measured round trip: pixels scale with the side squared.
function adaptPreview(roundTrip) {
  const ideal = viewer.previewScale * Math.sqrt(TARGET_PREVIEW_MS / Math.max(1, roundTrip));
  viewer.previewScale = Math.min(1, Math.max(0.1, 0.7 * viewer.previewScale + 0.3 * ideal));
}

let shownUrl = '';
function show(blob) {
  return new Promise((resolve) => {
    const img = $('frame'), url = URL.createObjectURL(blob);
    img.onload = img.onerror = () => { if (shownUrl) URL.revokeObjectURL(shownUrl); shownUrl = url; resolve(); };
    img.src = url;
  });
}

function showError(text) { viewer.error = text.trim(); $('message').textContent = viewer.error; }

function showStats(ms, scene, kind, roundTrip) {
  const tetsPerSecond = ms > 0 ? viewer.info.mesh.tets / (ms / 1000) : 0;
  $('stats').textContent = `${ms.toFixed(1)} ms/frame · ${(tetsPerSecond / 1e6).toPrecision(3)} M tets/s · ${scene.width}×${scene.height}` +
    (kind === 'preview' ? ` (preview) · ${Math.round(1000 / roundTrip)} fps` : '');
}

// ---- the camera controls: pointer (mouse, touch, pen) and wheel ----
let lastInput = 0;
const pointers = new Map();  // id -> {x, y}

function cameraMoved() { lastInput = Date.now(); changed('preview'); }

function setupView() {
  const view = $('view');
  view.addEventListener('contextmenu', (e) => e.preventDefault());
  view.addEventListener('pointerdown', (e) => {
    view.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, { x: e.clientX, y: e.clientY, button: e.button, shift: e.shiftKey });
    pointerActive = true;
    view.classList.add('dragging');
  });
  view.addEventListener('pointermove', (e) => {
    const p = pointers.get(e.pointerId);
    if (!p) return;
    const dx = e.clientX - p.x, dy = e.clientY - p.y;
    const camera = viewer.scene.camera;
    if (pointers.size === 1) {
      if (p.button === 2 || p.button === 1 || p.shift) pan(camera, dx, dy, view.clientHeight);
      else orbit(camera, -dx * 0.4, dy * 0.4);
    } else if (pointers.size === 2) {
      const [a, b] = [...pointers.values()];
      const other = a === p ? b : a;
      const before = Math.hypot(p.x - other.x, p.y - other.y);
      const after = Math.hypot(e.clientX - other.x, e.clientY - other.y);
      if (before > 0 && after > 0) zoom(camera, after / before);
      pan(camera, dx / 2, dy / 2, view.clientHeight);
    }
    p.x = e.clientX;
    p.y = e.clientY;
    cameraMoved();
  });
  const up = (e) => {
    pointers.delete(e.pointerId);
    if (pointers.size === 0) {
      pointerActive = false;
      view.classList.remove('dragging');
      clearTimeout(stillTimer);
      stillTimer = setTimeout(() => request('full'), STILL_AFTER_MS);
    }
  };
  view.addEventListener('pointerup', up);
  view.addEventListener('pointercancel', up);
  view.addEventListener('wheel', (e) => {
    e.preventDefault();
    zoom(viewer.scene.camera, Math.pow(1.0015, -e.deltaY));
    cameraMoved();
  }, { passive: false });
  window.addEventListener('resize', () => changed('full'));
  // h: hide or show the controls (the whole window for the image).
  document.addEventListener('keydown', (e) => {
    if (e.key === 'h' && !e.ctrlKey && !e.metaKey && !e.altKey && !/^(INPUT|SELECT|TEXTAREA)$/.test(e.target.tagName))
      $('panel').hidden = !$('panel').hidden;
  });
}

// ---- fields and colour maps ----
function currentField() {
  const f = viewer.info.fields;
  return f.find((x) => x.name === viewer.scene.field && x.association === 'point') || f.find((x) => x.name === viewer.scene.field);
}

function fieldRange() {
  const f = currentField();
  return f ? f.range : [0, 1];
}

function setupFieldPicker() {
  const select = $('field'), seen = new Set();
  for (const f of viewer.info.fields) {
    if (seen.has(f.name)) continue;  // point data are looked up first, as the renderer does
    seen.add(f.name);
    const o = document.createElement('option');
    o.value = f.name;
    o.textContent = `${f.name} (${f.association}${f.components > 1 ? `, |${f.components} components|` : ''})`;
    select.appendChild(o);
  }
  select.value = viewer.scene.field;
  select.addEventListener('change', () => {
    const [a, b] = fieldRange();
    viewer.scene.field = select.value;
    delete viewer.scene.component;
    const [c, d] = fieldRange();
    const move = (s) => (b > a ? c + (s - a) * (d - c) / (b - a) : c);
    const tf = viewer.scene.transfer_function;
    for (const p of tf.opacity_points || []) p[0] = move(p[0]);
    for (const p of tf.color_points || []) p[0] = move(p[0]);
    if (viewer.scene.colormap && viewer.scene.colormap.range) viewer.scene.colormap = viewer.scene.colormap.name;
    drawOpacity();
    changed('full');
  });
}

function setupColormapPicker() {
  const select = $('colormap');
  for (const name of viewer.info.colormaps) {
    const o = document.createElement('option');
    o.value = o.textContent = name;
    select.appendChild(o);
  }
  const given = viewer.scene.colormap;
  select.value = typeof given === 'string' ? given : (given && given.name) || '';
  select.addEventListener('change', () => {
    const tf = viewer.scene.transfer_function;
    if (select.value) {
      viewer.scene.colormap = select.value;
      delete tf.color_points;
    } else {
      delete viewer.scene.colormap;
      tf.color_points = JSON.parse(JSON.stringify(viewer.startScene.transfer_function.color_points || [[fieldRange()[0], 1, 1, 1]]));
    }
    drawOpacity();
    changed('full');
  });
}

// ---- surfaces and legend ----
function setupToggles() {
  const surfaces = $('surfaces'), legend = $('legend');
  const given = viewer.startScene.surfaces;
  const source = typeof given === 'string' ? given : given && given.source;
  const on = given && source !== 'none' ? given : 'walls';
  surfaces.checked = Boolean(given) && source !== 'none';
  surfaces.addEventListener('change', () => {
    viewer.scene.surfaces = surfaces.checked ? JSON.parse(JSON.stringify(on)) : 'none';
    changed('full');
  });
  legend.checked = Boolean(viewer.scene.legend) && viewer.scene.legend.enabled !== false;
  legend.addEventListener('change', () => {
    // The scene's own legend, else one on the left: the controls cover the right of the view.
    const own = viewer.startScene.legend && viewer.startScene.legend.enabled !== false ? viewer.startScene.legend : null;
    if (legend.checked) viewer.scene.legend = own || { position: 'left' };
    else delete viewer.scene.legend;
    changed('full');
  });
}

// ---- the opacity editor: nodes [s, a] over the field's histogram ----
const editor = { yMax: 1, drag: -1 };

function opacityPoints() {
  const tf = viewer.scene.transfer_function;
  if (!tf.opacity_points && tf.points) {  // the shorthand split in two, so that the opacity can be edited alone
    tf.color_points = tf.points.map((p) => [p[0], p[1], p[2], p[3]]);
    tf.opacity_points = tf.points.map((p) => [p[0], p[4]]);
    delete tf.points;
  }
  if (!tf.opacity_points) tf.opacity_points = [[fieldRange()[0], 0], [fieldRange()[1], 1]];
  return tf.opacity_points;
}

function editorAxis() {
  const [lo, hi] = fieldRange(), pts = opacityPoints();
  const a = Math.min(lo, ...pts.map((p) => p[0])), b = Math.max(hi, ...pts.map((p) => p[0]));
  return b > a ? [a, b] : [a - 0.5, a + 0.5];
}

function toCanvas(p) {
  const c = $('opacity'), [a, b] = editorAxis(), w = c.width - 2 * HISTOGRAM_EDGE, h = c.height - 2 * HISTOGRAM_EDGE;
  return [HISTOGRAM_EDGE + (p[0] - a) / (b - a) * w, HISTOGRAM_EDGE + h - p[1] / editor.yMax * h];
}

function fromCanvas(x, y) {
  const c = $('opacity'), [a, b] = editorAxis(), w = c.width - 2 * HISTOGRAM_EDGE, h = c.height - 2 * HISTOGRAM_EDGE;
  const s = a + (x - HISTOGRAM_EDGE) / w * (b - a);
  const v = (HISTOGRAM_EDGE + h - y) / h * editor.yMax;
  return [Math.min(b, Math.max(a, s)), Math.min(editor.yMax, Math.max(0, v))];
}

function colorAt(s) {
  const pts = viewer.scene.transfer_function.color_points;
  if (!pts || !pts.length) return 'rgb(150,150,150)';
  let k = 0;
  while (k + 1 < pts.length && pts[k + 1][0] <= s) ++k;
  const p = pts[k], q = pts[Math.min(k + 1, pts.length - 1)];
  const t = q[0] > p[0] ? Math.min(1, Math.max(0, (s - p[0]) / (q[0] - p[0]))) : 0;
  const ch = (i) => Math.round(255 * (p[i] + t * (q[i] - p[i])));
  return `rgb(${ch(1)},${ch(2)},${ch(3)})`;
}

function drawOpacity() {
  const c = $('opacity'), g = c.getContext('2d'), f = currentField(), [a, b] = editorAxis();
  g.clearRect(0, 0, c.width, c.height);
  if (f) {  // the histogram, counts on a logarithmic scale, each bar in the transfer function's colour
    const counts = f.histogram.counts, top = Math.log1p(Math.max(...counts, 1));
    const h = c.height - 2 * HISTOGRAM_EDGE, lo = f.histogram.lo, hi = f.histogram.hi;
    const width = (hi - lo) / Math.max(1, counts.length);
    counts.forEach((n, k) => {
      const s0 = lo + k * width, s1 = s0 + width;
      const x0 = toCanvas([s0, 0])[0], x1 = toCanvas([hi > lo ? s1 : s0 + (b - a), 0])[0];
      const bar = Math.log1p(n) / top * h;
      g.fillStyle = colorAt(0.5 * (s0 + s1));
      g.globalAlpha = 0.55;
      g.fillRect(x0, HISTOGRAM_EDGE + h - bar, Math.max(1, x1 - x0 - 0.5), bar);
    });
    g.globalAlpha = 1;
  }
  const pts = opacityPoints();
  g.strokeStyle = '#fff';
  g.lineWidth = 1.5;
  g.beginPath();
  pts.forEach((p, k) => { const [x, y] = toCanvas(p); if (k) g.lineTo(x, y); else g.moveTo(x, y); });
  g.stroke();
  for (const p of pts) {
    const [x, y] = toCanvas(p);
    g.fillStyle = '#fff';
    g.beginPath();
    g.arc(x, y, 4, 0, 2 * Math.PI);
    g.fill();
  }
}

function nodeAt(x, y) {
  const pts = opacityPoints();
  let best = -1, bestD = 8;
  pts.forEach((p, k) => { const [px, py] = toCanvas(p); const d = Math.hypot(px - x, py - y); if (d < bestD) { best = k; bestD = d; } });
  return best;
}

function canvasXY(e) {
  const c = $('opacity'), r = c.getBoundingClientRect();
  return [(e.clientX - r.left) * c.width / r.width, (e.clientY - r.top) * c.height / r.height];
}

function removeNode(k) {
  const pts = opacityPoints();
  if (k < 0 || pts.length <= 1) return;
  pts.splice(k, 1);
  drawOpacity();
  changed('full');
}

function setupOpacityEditor() {
  const c = $('opacity');
  editor.yMax = Math.max(1e-6, ...opacityPoints().map((p) => p[1])) * 1.25;
  c.addEventListener('pointerdown', (e) => {
    const [x, y] = canvasXY(e);
    editor.drag = e.button === 0 ? nodeAt(x, y) : -1;
    if (editor.drag >= 0) c.setPointerCapture(e.pointerId);
  });
  c.addEventListener('pointermove', (e) => {
    if (editor.drag < 0) return;
    const pts = opacityPoints(), k = editor.drag, [x, y] = canvasXY(e);
    const [s, v] = fromCanvas(x, y);
    const lo = k > 0 ? pts[k - 1][0] : -Infinity, hi = k + 1 < pts.length ? pts[k + 1][0] : Infinity;
    pts[k] = [Math.min(hi, Math.max(lo, s)), v];  // kept in order: the scene wants the points sorted by s
    drawOpacity();
    lastInput = Date.now();
    changed('preview');
  });
  c.addEventListener('pointerup', () => {
    if (editor.drag >= 0) { clearTimeout(stillTimer); stillTimer = setTimeout(() => request('full'), STILL_AFTER_MS); }
    editor.drag = -1;
  });
  c.addEventListener('dblclick', (e) => {
    const [x, y] = canvasXY(e), k = nodeAt(x, y);
    if (k >= 0) return removeNode(k);
    const pts = opacityPoints(), p = fromCanvas(x, y);
    let at = 0;
    while (at < pts.length && pts[at][0] < p[0]) ++at;
    pts.splice(at, 0, p);
    drawOpacity();
    changed('full');
  });
  c.addEventListener('contextmenu', (e) => {
    e.preventDefault();
    const [x, y] = canvasXY(e);
    removeNode(nodeAt(x, y));
  });
  drawOpacity();
}

// ---- buttons ----
async function fullFrameBlob() {
  if (viewer.lastFull && viewer.lastFull.version === viewer.version) return viewer.lastFull.blob;
  const scene = JSON.parse(JSON.stringify(viewer.scene));
  [scene.width, scene.height] = fullSize();
  const res = await fetch('/api/render', { method: 'POST', body: sceneJson(scene), headers: { 'Content-Type': 'application/json' } });
  if (!res.ok) throw new Error(await res.text());
  return res.blob();
}

// The scene `ugvr render --scene` reproduces: the one sent for the full-size frame on screen.
function reproducibleScene() {
  if (viewer.lastFull && viewer.lastFull.version === viewer.version) return viewer.lastFull.sceneJson;
  const scene = JSON.parse(JSON.stringify(viewer.scene));
  [scene.width, scene.height] = fullSize();
  return sceneJson(scene);
}

function setupButtons() {
  $('download').addEventListener('click', async () => {
    try {
      const url = URL.createObjectURL(await fullFrameBlob());
      const a = document.createElement('a');
      a.href = url;
      a.download = `${viewer.scene.field || 'ugvr'}.png`;
      document.body.appendChild(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(url), 1000);
    } catch (e) { showError(String(e)); }
  });
  $('copy').addEventListener('click', async () => {
    const text = reproducibleScene(), box = $('sceneText');
    box.value = text;
    box.hidden = false;
    try {
      await navigator.clipboard.writeText(text);
      $('copy').textContent = 'Copied';
    } catch (e) {
      box.select();
      document.execCommand('copy');  // without clipboard access (an insecure origin): the selection
    }
    setTimeout(() => { $('copy').textContent = 'Copy scene JSON'; }, 1500);
  });
  $('reset').addEventListener('click', () => {
    viewer.scene.camera = normaliseCamera(JSON.parse(JSON.stringify(viewer.startScene.camera)));
    changed('full');
  });
}

// For tests and tools that drive the page: whether the full-size frame of the current scene is on screen, that
// frame's PNG (base64), and where node k of the opacity editor is on the page.
viewer.settled = () => Boolean(viewer.lastFull && viewer.lastFull.version === viewer.version && !inflight && !wanted);
viewer.lastFullBase64 = async () => {
  const bytes = new Uint8Array(await viewer.lastFull.blob.arrayBuffer());
  let text = '';
  for (let i = 0; i < bytes.length; i += 0x8000) text += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
  return btoa(text);
};
viewer.opacityNodeOnPage = (k) => {
  const c = $('opacity'), r = c.getBoundingClientRect(), [x, y] = toCanvas(opacityPoints()[k]);
  return { x: r.left + x * r.width / c.width, y: r.top + y * r.height / c.height };
};

async function start() {
  try {
    const res = await fetch('/api/info');
    viewer.info = await res.json();
  } catch (e) {
    showError('cannot reach the server: ' + e);
    return;
  }
  viewer.startScene = viewer.info.scene;
  viewer.scene = JSON.parse(JSON.stringify(viewer.info.scene));
  delete viewer.scene.orbit;
  delete viewer.scene.camera_path;
  normaliseCamera(viewer.scene.camera);
  $('meshName').textContent = `${viewer.info.mesh.name}: ${viewer.info.mesh.tets.toLocaleString('en')} tets`;
  setupFieldPicker();
  setupColormapPicker();
  setupToggles();
  setupOpacityEditor();
  setupButtons();
  setupView();
  changed('full');
}

start();
