// The viewer page: three.js drawing of the surfaces the decode worker posts
// (decode_worker.mjs), with the controls of index.html. window.isozViewer is
// the page's API for scripts and tests (tests/web/check_page.mjs).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const $ = (id) => document.getElementById(id);
const canvas = $('view');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x20232a);
const camera = new THREE.PerspectiveCamera(40, 1, 0.001, 1000);
const controls = new OrbitControls(camera, canvas);
scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 1.2));
const light = new THREE.DirectionalLight(0xffffff, 1.6);
camera.add(light);  // lit from the viewer's side wherever it orbits
light.position.set(1, 1, 2);
scene.add(camera);
const material = new THREE.MeshStandardMaterial({ color: 0xd8c8a8, roughness: 0.6, metalness: 0.0 });
const mesh = new THREE.Mesh(new THREE.BufferGeometry(), material);
scene.add(mesh);
let framed = false;  // the camera is placed on the first surface of a file, then left to the user

function resize() {
  const w = canvas.clientWidth;
  const h = canvas.clientHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
}
// Drawn on demand (a new surface, orbiting, a resize), not every frame: the
// page stays light while the worker decodes, even on a software renderer.
let drawPending = false;
function draw() {
  if (drawPending) return;
  drawPending = true;
  requestAnimationFrame(() => {
    drawPending = false;
    renderer.render(scene, camera);
  });
}
controls.addEventListener('change', draw);
new ResizeObserver(() => (resize(), draw())).observe(canvas);
resize();

function show(surface) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(surface.positions, 3));
  g.setAttribute('normal', new THREE.BufferAttribute(surface.normals, 3));
  g.setIndex(new THREE.BufferAttribute(surface.indices, 1));
  g.computeBoundingSphere();
  mesh.geometry.dispose();
  mesh.geometry = g;
  if (!framed && surface.info.vertices > 0) {
    const { center, radius } = g.boundingSphere;
    controls.target.copy(center);
    camera.near = radius / 100;
    camera.far = radius * 100;
    camera.position.copy(center).add(new THREE.Vector3(0.6, 0.4, 1).normalize().multiplyScalar(radius * 3));
    camera.updateProjectionMatrix();
    controls.update();
    framed = true;
  }
  draw();
}

// ---------------------------------------------------------------- status line

const state = { id: 0, received: 0, total: null, info: null, frame: null, frameCount: 0, error: '', done: false,
  history: [] };  // per surface shown of the current load: {received, total, complete, vertices, label}
const number = (n) => n.toLocaleString('en-US');
const size = (n) => (n < 10000 ? `${number(n)} B` : n < 1e7 ? `${(n / 1e3).toFixed(1)} kB` : `${(n / 1e6).toFixed(1)} MB`);

function updateStatus() {
  const parts = [];
  parts.push(state.total ? `${size(state.received)} of ${size(state.total)}` : `${size(state.received)}`);
  const i = state.info;
  if (i) {
    if (state.frame !== null) parts.push(`frame ${state.frame + 1} of ${state.frameCount}`);
    else parts.push(`octree level ${i.levelsComplete} of ${i.levels}`);
    parts.push(`${number(i.vertices)} vertices`, `${number(i.faces)} faces`);
    if (i.normalsDecoded && !i.complete) parts.push(`geometry ${number(i.normalsDecoded)} normals`);
    if (i.complete && state.done) parts.push('complete');
  }
  $('label').textContent = parts.join(' · ');
  $('fill').style.width = state.total ? `${(100 * state.received) / state.total}%` : '0%';
  $('error').textContent = state.error;
}

// ---------------------------------------------------------------- the worker

const worker = new Worker(new URL('./decode_worker.mjs', import.meta.url), { type: 'module' });
const waiting = new Map();  // id -> {resolve, reject} of the promise of a load, frame or prefixes request
let nextId = 1;

worker.onmessage = (e) => {
  const m = e.data;
  const ownLoad = m.id === state.id;
  if (m.type === 'progress' && ownLoad) {
    state.received = m.received;
    state.total = m.total;
  } else if (m.type === 'surface' && (ownLoad || waiting.has(m.id))) {
    if (m.received !== undefined) state.received = m.received, (state.total = m.total);
    state.info = m.surface.info;
    if (m.frame !== undefined) {
      state.frame = m.frame;
      state.frameCount = m.frameCount;
      $('sequence').hidden = false;
      $('frame').max = String(m.frameCount - 1);
      $('frame').value = String(m.frame);
    }
    show(m.surface);
    updateStatus();
    state.history.push({ received: state.received, total: state.total, complete: m.surface.info.complete,
      vertices: m.surface.info.vertices, label: $('label').textContent });
    if (m.frame !== undefined && waiting.has(m.id) && !ownLoad) finish(m.id, null, m.surface.info);
  } else if (m.type === 'done') {
    if (ownLoad) state.done = true;
    finish(m.id, null, state.info);
  } else if (m.type === 'warning' && ownLoad) {
    state.error = m.message;  // shown, but the surface stands
  } else if (m.type === 'error') {
    if (ownLoad || waiting.has(m.id)) state.error = m.message;
    finish(m.id, new Error(m.message));
  } else if (m.type === 'prefixes') {
    finish(m.id, null, m.results);
  }
  updateStatus();
};

function finish(id, error, value) {
  const w = waiting.get(id);
  if (!w) return;
  waiting.delete(id);
  if (error) w.reject(error);
  else w.resolve(value);
}

function request(message) {
  const id = nextId++;
  return { id, promise: new Promise((resolve, reject) => waiting.set(id, { resolve, reject })) };
}

// Loads a URL or an ArrayBuffer; resolves with the final info when every byte
// is decoded. options: bitsPerSecond (else the page's choice), stopAfter
// (bytes: the link stalls there, as if cut; for pictures of a prefix).
function load(source, options = {}) {
  stop();
  const bitsPerSecond = options.bitsPerSecond ?? Number($('rate').value);
  const rate = $('rate');  // show the rate in use, also one a script chose
  if (![...rate.options].some((o) => Number(o.value) === bitsPerSecond))
    rate.add(new Option(`${bitsPerSecond / 1000} kbit/s`, String(bitsPerSecond)));
  rate.value = String(bitsPerSecond);
  const { id, promise } = request();
  Object.assign(state, { id, received: 0, total: null, info: null, frame: null, frameCount: 0, error: '', done: false,
    history: [] });
  framed = false;
  $('sequence').hidden = true;
  const message = { type: 'load', id, bitsPerSecond, stopAfter: options.stopAfter };
  if (source instanceof ArrayBuffer) worker.postMessage({ ...message, buffer: source }, [source]);
  else worker.postMessage({ ...message, url: source });
  updateStatus();
  return promise;
}

function showFrame(k) {
  const { id, promise } = request();
  worker.postMessage({ type: 'frame', id, k });
  return promise;
}

// ---------------------------------------------------------------- controls

let playing = false;
function stop() {
  playing = false;
  $('play').textContent = 'Play';
}
async function play() {
  playing = !playing;
  $('play').textContent = playing ? 'Pause' : 'Play';
  while (playing && state.frameCount > 0) {
    const started = performance.now();
    try {
      await showFrame((state.frame + 1) % state.frameCount);
    } catch {
      stop();
    }
    const wait = 1000 / 24 - (performance.now() - started);  // at most 24 frames a second
    if (wait > 0) await new Promise((r) => setTimeout(r, wait));
  }
}

$('load').onclick = () => $('url').value && load($('url').value).catch(() => {});
$('url').onkeydown = (e) => e.key === 'Enter' && $('load').onclick();
$('files').onchange = () => $('files').value && load($('files').value).catch(() => {});
$('shading').onchange = () => {
  material.flatShading = $('shading').value === 'flat';
  material.needsUpdate = true;
  draw();
};
$('play').onclick = play;
$('frame').oninput = () => {
  stop();
  showFrame(Number($('frame').value)).catch(() => {});
};
document.body.ondragover = (e) => {
  e.preventDefault();
  document.body.classList.add('dragging');
};
document.body.ondragleave = () => document.body.classList.remove('dragging');
document.body.ondrop = async (e) => {
  e.preventDefault();
  document.body.classList.remove('dragging');
  const file = e.dataTransfer.files[0];
  if (file) load(await file.arrayBuffer()).catch(() => {});
};

// The server's streams (web/serve.mjs), and ?file=URL to start with one.
fetch('files.json').then((r) => (r.ok ? r.json() : [])).then((files) => {
  for (const f of files) {
    const o = document.createElement('option');
    o.value = f.url;
    o.textContent = `${f.name} (${size(f.bytes)})`;
    $('files').append(o);
  }
}).catch(() => {});
const start = new URLSearchParams(location.search).get('file');
if (start) {
  $('url').value = start;
  load(start).catch(() => {});
}

// ---------------------------------------------------------------- for scripts and tests

window.isozViewer = {
  load,
  showFrame,
  state,
  setShading(flat) {
    $('shading').value = flat ? 'flat' : 'smooth';
    $('shading').onchange();
  },
  // Decodes prefixes of a URL in the worker: [{fraction, bytes, vertices, faces, levelsComplete, complete, ...}].
  prefixes(url, fractions) {
    const { id, promise } = request();
    worker.postMessage({ type: 'prefixes', id, url, fractions });
    return promise;
  },
  // The canvas as drawn: the fraction of pixels not of the background, and how many colours.
  coverage() {
    renderer.render(scene, camera);
    const w = canvas.width;
    const h = canvas.height;
    const c = document.createElement('canvas');
    c.width = w;
    c.height = h;
    const ctx = c.getContext('2d');
    ctx.drawImage(canvas, 0, 0);
    const px = ctx.getImageData(0, 0, w, h).data;
    let covered = 0;
    const colours = new Set();
    for (let i = 0; i < px.length; i += 4) {
      if (Math.abs(px[i] - 0x20) + Math.abs(px[i + 1] - 0x23) + Math.abs(px[i + 2] - 0x2a) > 12) covered++;
      colours.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
    }
    return { covered: covered / (w * h), colours: colours.size, width: w, height: h };
  },
};
