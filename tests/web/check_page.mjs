// The viewer page (web/) in headless Chromium, driven by puppeteer-core:
//   node check_page.mjs NATIVE WASM_DIR STREAM SEQUENCE OUT_DIR
// - prefixes of 1%, 5%, 20%, 60%, 100% of STREAM decoded in the page's worker:
//   vertex and face counts equal the native decoder's (isoz-decode), and the
//   whole stream's positions too (checksum);
// - the stream streamed at a simulated 64 kbit/s: partial surfaces are shown
//   on the way with their label (bytes of total, an octree level, vertices),
//   the native counts at the end; the picture (screenshot OUT_DIR/viewer.png)
//   covers a sensible part of the canvas (not blank, not one colour), in
//   smooth and in flat shading;
// - a sequence's frames have the native counts, and Play plays it;
// - a corrupt stream shows the decoder's message in the page, a cut one its
//   prefix with a message that says so;
// - no uncaught error in the page or its worker.
import { execFileSync, spawn, spawnSync } from 'node:child_process';
import { copyFileSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const web = path.resolve(here, '../../web');
const [native, wasmDir, streamFile, sequenceFile, outDir] = process.argv.slice(2);
let puppeteer;
try {
  puppeteer = (await import(path.join(web, 'node_modules/puppeteer-core/lib/esm/puppeteer/puppeteer-core.js'))).default;
} catch (e) {
  console.error(`puppeteer-core is not installed: run \`npm ci\` in ${web} (${e.message})`);
  process.exit(1);
}
const chromium = process.env.ISOZ_CHROMIUM || '/usr/bin/chromium';

let failures = 0;
function check(ok, what) {
  if (!ok) failures++, console.error(`FAILED: ${what}`);
}
const nativeInfo = (file, ...o) =>
  JSON.parse(execFileSync(native, ['info', file, '--json', '--checksums', ...o], { encoding: 'utf8' }));

// The served folder: the two test files and a corrupt copy of the stream.
const work = mkdtempSync(path.join(tmpdir(), 'isoz-page-'));
const data = path.join(work, 'data');
mkdirSync(data);
mkdirSync(outDir, { recursive: true });
copyFileSync(streamFile, path.join(data, 'stream.isoz'));
copyFileSync(sequenceFile, path.join(data, 'sequence.isozs'));
const corrupt = new Uint8Array(readFileSync(streamFile));
corrupt.fill(0xff, 120, 130);
writeFileSync(path.join(data, 'corrupt.isoz'), corrupt);
const original = readFileSync(streamFile);
writeFileSync(path.join(data, 'half.isoz'), original.subarray(0, original.length >> 1));
writeFileSync(path.join(data, 'tiny.isoz'), original.subarray(0, 40));
const r = spawnSync(native, ['info', path.join(data, 'corrupt.isoz')], { encoding: 'utf8' });
const corruptMessage = r.stderr.replace(/^isoz: error: /, '').trim();

const server = spawn(process.execPath, [path.join(web, 'serve.mjs'), data, '--port', '0', '--wasm-dir', wasmDir]);
const url = await new Promise((resolve, reject) => {
  let out = '';
  server.stdout.on('data', (d) => {
    out += d;
    const m = out.match(/http:\/\/localhost:\d+\//);
    if (m) resolve(m[0]);
  });
  server.on('exit', (code) => reject(new Error(`serve.mjs exited (${code}): ${out}`)));
});

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  userDataDir: path.join(work, 'profile'),
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader', '--use-angle=swiftshader',
    '--window-size=1000,700'],
});
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1000, height: 700 });
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  page.on('console', (m) => m.type() === 'error' && !/404/.test(m.text()) && pageErrors.push(m.text()));
  page.on('workercreated', (w) => w.on('console', (m) => m.type() === 'error' && pageErrors.push(`worker: ${m.text()}`)));
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.isozViewer !== undefined, { timeout: 20000 });
  check(await page.evaluate(() => window.crossOriginIsolated), 'the page is cross-origin isolated (COOP/COEP)');

  // Prefixes in the worker against the native decoder.
  const size = corrupt.length;
  const fractions = [0.01, 0.05, 0.2, 0.6, 1];
  const results = await page.evaluate((f) => window.isozViewer.prefixes('data/stream.isoz', f), fractions);
  for (const got of results) {
    const want = nativeInfo(streamFile, '--bytes', String(got.bytes));
    check(got.bytes === Math.floor(got.fraction * size), `prefix ${got.fraction}: ${got.bytes} bytes`);
    check(got.vertices === want.vertices && got.faces === want.faces,
      `prefix ${got.bytes} B: ${got.vertices} vertices ${got.faces} faces, native ${want.vertices} ${want.faces}`);
    check(got.checksumPositions === want.checksum_positions, `prefix ${got.bytes} B: positions differ from native`);
    console.log(`page prefix ${got.bytes} of ${size} B: ${got.vertices} vertices, ${got.faces} faces, as native`);
  }
  const whole = nativeInfo(streamFile);

  // Streaming at 64 kbit/s (a few seconds): a partial surface on the way, the native one at the end.
  const final = await page.evaluate(() => window.isozViewer.load('data/stream.isoz', { bitsPerSecond: 64000 }));
  const history = await page.evaluate(() => window.isozViewer.state.history);
  const partial = history.filter((h) => !h.complete && h.vertices > 0 && h.received < size);
  check(partial.length > 0, `streaming: no partial surface was shown (${JSON.stringify(history)})`);
  for (const h of partial)
    check(h.total === size && /[\d.]+ k?B of [\d.]+ kB/.test(h.label) && /octree level \d+ of \d+/.test(h.label) &&
          /[\d,]+ vertices/.test(h.label), `mid-stream label: '${h.label}'`);
  if (partial.length) console.log(`streaming: ${history.length} surfaces shown, e.g. "${partial[0].label}"`);
  check(final.complete && final.vertices === whole.vertices && final.faces === whole.faces,
    `streamed: ${final.vertices} vertices ${final.faces} faces complete ${final.complete}, native ${whole.vertices}`);
  const label = await page.$eval('#label', (e) => e.textContent);
  check(label.includes(`${whole.vertices.toLocaleString('en-US')} vertices`) && label.includes('complete'),
    `final label: '${label}'`);
  for (const flat of [false, true]) {
    await page.evaluate((f) => window.isozViewer.setShading(f), flat);
    await new Promise((res) => setTimeout(res, 300));
    const c = await page.evaluate(() => window.isozViewer.coverage());
    check(c.covered > 0.03 && c.covered < 0.95 && c.colours > 50,
      `${flat ? 'flat' : 'smooth'} picture: ${(100 * c.covered).toFixed(1)}% of the canvas covered, ${c.colours} colours`);
    console.log(`${flat ? 'flat' : 'smooth'} shading: surface on ${(100 * c.covered).toFixed(1)}% of the canvas, ${c.colours} colours`);
  }
  await page.evaluate(() => window.isozViewer.setShading(false));
  await page.screenshot({ path: path.join(outDir, 'viewer.png') });

  // A sequence.
  const seqWant = nativeInfo(sequenceFile);
  await page.evaluate(() => window.isozViewer.load('data/sequence.isozs', { bitsPerSecond: 0 }));
  for (let k = seqWant.frames.length - 1; k >= 0; k--) {
    const info = await page.evaluate((i) => window.isozViewer.showFrame(i), k);
    check(info.vertices === seqWant.frames[k].vertices && info.faces === seqWant.frames[k].faces,
      `sequence frame ${k}: ${info.vertices} vertices, native ${seqWant.frames[k].vertices}`);
  }
  // Play runs through the frames (the frame number moves on), Pause stops.
  const before = await page.evaluate(() => window.isozViewer.state.frame);
  await page.click('#play');
  await page.waitForFunction((f) => window.isozViewer.state.frame !== f, { timeout: 20000 }, before);
  await page.click('#play');
  check(await page.$eval('#play', (e) => e.textContent) === 'Play', 'Pause stops the sequence');
  console.log(`sequence: ${seqWant.frames.length} frames as native; Play moved from frame ${before}`);

  // A corrupt stream: the decoder's message in the page.
  const rejected = await page.evaluate(() => window.isozViewer.load('data/corrupt.isoz', { bitsPerSecond: 0 })
    .then(() => null, (e) => e.message));
  const shown = await page.$eval('#error', (e) => e.textContent);
  check(rejected === corruptMessage && shown === corruptMessage,
    `corrupt stream: page shows '${shown}', native '${corruptMessage}'`);
  console.log(`corrupt stream: the page shows "${shown}"`);
  // A file cut short: its prefix's surface, and a message that says so; one
  // cut inside the stream header: an error.
  const half = await page.evaluate(() => window.isozViewer.load('data/half.isoz', { bitsPerSecond: 0 }));
  const halfShown = await page.$eval('#error', (e) => e.textContent);
  check(!half.complete && half.vertices > 0 && /ends before its stream does/.test(halfShown),
    `a half file: ${half.vertices} vertices, complete ${half.complete}, page says '${halfShown}'`);
  const tiny = await page.evaluate(() => window.isozViewer.load('data/tiny.isoz', { bitsPerSecond: 0 })
    .then(() => null, (e) => e.message));
  check(/before its stream header/.test(tiny ?? ''), `a 40-byte file: '${tiny}'`);
  console.log(`cut files: "${halfShown}"; "${tiny}"`);
  // The page still works afterwards.
  const again = await page.evaluate(() => window.isozViewer.load('data/stream.isoz', { bitsPerSecond: 0 }));
  check(again.vertices === whole.vertices, 'a stream after the corrupt one decodes');
  check(pageErrors.length === 0, `errors in the page: ${pageErrors.join(' | ')}`);
} finally {
  await browser.close();
  server.kill();
  rmSync(work, { recursive: true, force: true });
}
if (failures) {
  console.error(`${failures} checks failed`);
  process.exit(1);
}
console.log(`viewer in headless Chromium: every check passed (screenshots in ${outDir})`);
