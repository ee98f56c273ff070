// Decode time of the WebAssembly decoder inside Node, for benchmarks/wasm.sh:
//   node wasm_decode.mjs WASM_DIR FILE RUNS
// Prints "BEST_MS VERTICES": the best of RUNS calls of isoz.decode(bytes) on
// the whole stream (decode, Dual Contouring, triangles, normals and the copy
// out of the heap), after one warm-up call. The module's load and compile are
// not counted (they happen once per page).
import { readFileSync } from 'node:fs';
import * as isoz from '../web/isoz.mjs';

const [dir, file, runs] = process.argv.slice(2);
const bytes = new Uint8Array(readFileSync(file));
await isoz.init({ dir });
let s = await isoz.decode(bytes);
let best = Infinity;
for (let i = 0; i < Number(runs); i++) {
  const t = performance.now();
  s = await isoz.decode(bytes);
  best = Math.min(best, performance.now() - t);
}
console.log(`${best.toFixed(1)} ${s.info.vertices}`);
