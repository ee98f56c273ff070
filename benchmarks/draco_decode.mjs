// Decode time of Draco's browser decoder (npm draco3d) inside Node, for
// benchmarks/first_picture.sh:
//   node draco_decode.mjs DRACO3D_DIR FILE.drc RUNS
// Prints "MEDIAN_MS VERTICES FACES": the median of RUNS decodes of the file
// into a mesh with its positions and triangle indices copied out of the heap
// (what a page hands to WebGL), after one warm-up decode. The module's load
// and compile are not counted, as in wasm_decode.mjs.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';

const [dir, file, runs] = process.argv.slice(2);
const draco3d = createRequire(import.meta.url)(path.resolve(dir, 'draco3d.js'));
const M = await draco3d.createDecoderModule({});
const bytes = new Uint8Array(readFileSync(file));

function decode() {
  const decoder = new M.Decoder();
  const mesh = new M.Mesh();
  const status = decoder.DecodeArrayToMesh(bytes, bytes.length, mesh);
  if (!status.ok()) throw new Error(`draco: ${status.error_msg()}`);
  const points = mesh.num_points();
  const faces = mesh.num_faces();
  const attribute = decoder.GetAttribute(mesh, decoder.GetAttributeId(mesh, M.POSITION));
  const pBytes = points * 3 * 4;
  let ptr = M._malloc(pBytes);
  decoder.GetAttributeDataArrayForAllPoints(mesh, attribute, M.DT_FLOAT32, pBytes, ptr);
  const positions = new Float32Array(M.HEAPF32.buffer, ptr, points * 3).slice();
  M._free(ptr);
  const iBytes = faces * 3 * 4;
  ptr = M._malloc(iBytes);
  decoder.GetTrianglesUInt32Array(mesh, iBytes, ptr);
  const indices = new Uint32Array(M.HEAPU32.buffer, ptr, faces * 3).slice();
  M._free(ptr);
  M.destroy(mesh);
  M.destroy(decoder);
  return { positions, indices };
}

let r = decode();
const ms = [];
for (let i = 0; i < Number(runs); i++) {
  const t = performance.now();
  r = decode();
  ms.push(performance.now() - t);
}
ms.sort((a, b) => a - b);
const n = ms.length;
const median = n % 2 ? ms[(n - 1) / 2] : (ms[n / 2 - 1] + ms[n / 2]) / 2;
console.log(`${median.toFixed(1)} ${r.positions.length / 3} ${r.indices.length / 3}`);
