// Decode time of the WebAssembly decoder's JavaScript API inside Node, for
// benchmarks/wasm.sh:
//   node wasm_decode.mjs WASM_DIR FILE RUNS
// Prints "MEDIAN_MS VERTICES": the median of RUNS calls of isoz.decode(bytes)
// on the whole stream (decode, Dual Contouring, triangles, normals and the
// copy out of the heap), after one warm-up call. The module's load and
// compile are not counted (they happen once per page).
import { readFileSync } from 'node:fs';
import * as isoz from '../web/isoz.mjs';

const [dir, file, runs] = process.argv.slice(2);
const bytes = new Uint8Array(readFileSync(file));
await isoz.init({ dir });
let s = await isoz.decode(bytes);
const ms = [];
for (let i = 0; i < Number(runs); i++) {
  const t = performance.now();
  s = await isoz.decode(bytes);
  ms.push(performance.now() - t);
}
ms.sort((a, b) => a - b);
const n = ms.length;
const median = n % 2 ? ms[(n - 1) / 2] : (ms[n / 2 - 1] + ms[n / 2]) / 2;
console.log(`${median.toFixed(1)} ${s.info.vertices}`);
