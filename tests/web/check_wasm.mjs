// The WebAssembly decoder against the native one (isoz-decode):
//   node check_wasm.mjs NATIVE WASM_DIR STREAM SEQUENCE
// - prefixes of 1%, 5%, 20%, 60% and 100% of STREAM through the stream
//   decoder (bytes appended in pieces, as they would arrive): vertex, face and
//   triangle counts, completeness and levels equal the native decoder's;
// - the whole stream (isoz.decode): positions equal the native ones
//   (checksum), normals are unit length, triangle corners are vertices;
// - a one-shot decode({maxBytes}) of a prefix equals the stream decoder's;
// - every frame of SEQUENCE (isoz.decodeFrame and a sequence decoder in
//   order): counts and position checksums equal the native ones;
// - a corrupt stream is rejected with the native decoder's message, and a
//   cut one too; deleted decoders refuse further use.
import { execFileSync, spawnSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import * as isoz from '../../web/isoz.mjs';

const [native, wasmDir, streamFile, sequenceFile] = process.argv.slice(2);
let failures = 0;
function check(ok, what) {
  if (!ok) {
    failures++;
    console.error(`FAILED: ${what}`);
  }
}
function nativeInfo(file, ...options) {
  return JSON.parse(execFileSync(native, ['info', file, '--json', '--checksums', ...options], { encoding: 'utf8' }));
}
function nativeError(file) {
  const r = spawnSync(native, ['info', file], { encoding: 'utf8' });
  return { status: r.status, message: r.stderr.replace(/^isoz: error: /, '').trim() };
}

await isoz.init({ dir: wasmDir });
const bytes = new Uint8Array(readFileSync(streamFile));

for (const fraction of [0.01, 0.05, 0.2, 0.6, 1]) {
  const n = Math.floor(fraction * bytes.length);
  const want = nativeInfo(streamFile, '--bytes', String(n));
  const dec = await isoz.createStreamDecoder();
  for (let at = 0; at < n; at += 997) dec.append(bytes.subarray(at, Math.min(n, at + 997)));
  const s = dec.current();
  check(dec.current() === s, `${fraction}: current() twice without new bytes returns the same surface`);
  dec.delete();
  const i = s.info;
  const what = `prefix ${n} of ${bytes.length} bytes (${fraction * 100}%)`;
  check(i.vertices === want.vertices && i.faces === want.faces,
    `${what}: ${i.vertices} vertices ${i.faces} faces, native ${want.vertices} ${want.faces}`);
  check(i.complete === want.complete && i.levelsComplete === want.levels_complete && i.bytes === n,
    `${what}: complete ${i.complete} levels ${i.levelsComplete}, native ${want.complete} ${want.levels_complete}`);
  check(s.positions.length === 3 * i.vertices && s.normals.length === 3 * i.vertices &&
        s.indices.length === 3 * i.triangles && i.triangles >= i.faces, `${what}: array lengths`);
  check(isoz.checksum(s.positions) === want.checksum_positions, `${what}: positions differ from the native ones`);
  if (fraction < 1) {
    const once = await isoz.decode(bytes, { maxBytes: n });
    check(once.info.vertices === i.vertices && isoz.checksum(once.positions) === want.checksum_positions,
      `${what}: decode({maxBytes}) differs from the stream decoder`);
  }
  console.log(`${what}: ${i.vertices} vertices, ${i.faces} faces, levels ${i.levelsComplete}/${i.levels} as native`);
}

const whole = await isoz.decode(bytes);
const want = nativeInfo(streamFile);
check(whole.info.complete && isoz.checksum(whole.positions) === want.checksum_positions,
  `whole stream: positions ${isoz.checksum(whole.positions)}, native ${want.checksum_positions}`);
check(whole.info.faces === want.faces && whole.info.triangles >= whole.info.faces,
  `whole stream: ${whole.info.faces} faces as ${whole.info.triangles} triangles, native ${want.faces} faces`);
let unit = true;
for (let v = 0; v < whole.info.vertices; v++) {
  const [x, y, z] = whole.normals.subarray(3 * v, 3 * v + 3);
  if (Math.abs(Math.hypot(x, y, z) - 1) > 1e-4) unit = false;
}
check(unit, 'whole stream: every normal has unit length');
let inRange = true;
for (const k of whole.indices) if (k >= whole.info.vertices) inRange = false;
check(inRange, 'whole stream: triangle corners are vertices');

const seqBytes = new Uint8Array(readFileSync(sequenceFile));
const seqWant = nativeInfo(sequenceFile);
const seq = await isoz.createSequenceDecoder(seqBytes);
check(seq.frameCount === seqWant.frames.length, `sequence: ${seq.frameCount} frames, native ${seqWant.frames.length}`);
for (let k = 0; k < seq.frameCount; k++) {
  const f = seq.frame(k);
  const w = seqWant.frames[k];
  check(f.info.vertices === w.vertices && f.info.faces === w.faces && isoz.checksum(f.positions) === w.checksum_positions,
    `sequence frame ${k}: ${f.info.vertices} vertices ${f.info.faces} faces, native ${w.vertices} ${w.faces}`);
  check(seq.isKey(k) === w.key, `sequence frame ${k}: key ${seq.isKey(k)}, native ${w.key}`);
}
seq.delete();
const last = await isoz.decodeFrame(seqBytes, seqWant.frames.length - 1);
check(isoz.checksum(last.positions) === seqWant.frames.at(-1).checksum_positions, 'decodeFrame(last) differs');
await isoz.decodeFrame(seqBytes, 99).then(() => check(false, 'frame 99 of 3 decoded'), () => {});
console.log(`sequence: ${seq.frameCount} frames as native`);

// Corrupt: bytes of the first level chunk overwritten, so its CRC fails.
const { writeFileSync, mkdtempSync } = await import('node:fs');
const { tmpdir } = await import('node:os');
const dir = mkdtempSync(`${tmpdir()}/isoz-wasm-`);
const corrupt = bytes.slice();
corrupt.fill(0xff, 120, 130);
writeFileSync(`${dir}/corrupt.isoz`, corrupt);
const wantError = nativeError(`${dir}/corrupt.isoz`);
check(wantError.status === 1 && wantError.message.length > 0, `native decoder on the corrupt stream: ${wantError.message}`);
await isoz.decode(corrupt).then(
  () => check(false, 'a corrupt stream decoded'),
  (e) => check(e.message === wantError.message, `corrupt stream: '${e.message}', native '${wantError.message}'`));
const dec = await isoz.createStreamDecoder();
dec.append(corrupt);
let thrown = null;
try {
  dec.current();
} catch (e) {
  thrown = e.message;
}
check(thrown === wantError.message, `stream decoder on the corrupt stream: '${thrown}'`);
dec.delete();
let afterDelete = false;
try {
  dec.append(bytes);
} catch (e) {
  afterDelete = true;
}
check(afterDelete, 'a deleted stream decoder refuses bytes');
writeFileSync(`${dir}/cut.isoz`, bytes.subarray(0, 100));
const cutError = nativeError(`${dir}/cut.isoz`);
await isoz.decode(bytes.subarray(0, 100)).then(
  () => check(false, 'a cut stream decoded whole'),
  (e) => check(e.message === cutError.message, `cut stream: '${e.message}', native '${cutError.message}'`));
console.log(`corrupt stream rejected: ${wantError.message}`);

if (failures) {
  console.error(`${failures} checks failed`);
  process.exit(1);
}
console.log('WebAssembly decoder: every check passed');
