#!/usr/bin/env node
// node web/cli.mjs FILE [--bytes N] [--frame K] [--checksums] [--wasm-dir DIR]
// Decodes FILE (.isoz, or frame K of an .isozs) with the WebAssembly decoder
// and prints the surface's info as JSON: vertices, faces, triangles, bytes,
// complete, levels_complete, levels, normals_decoded (and with --checksums
// checksum_positions, as `isoz-decode info --checksums`).
// --bytes N decodes the first N bytes through the stream decoder, as a
// browser receiving them would. Errors: "isoz: error: ..." on stderr, exit 1.
import { readFileSync } from 'node:fs';
import * as isoz from './isoz.mjs';

const usage = 'usage: node web/cli.mjs FILE [--bytes N] [--frame K] [--checksums] [--wasm-dir DIR]';

function parse(argv) {
  const a = { file: null, bytes: null, frame: null, checksums: false, dir: undefined };
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i];
    const value = () => {
      if (i + 1 >= argv.length) throw new Error(`${arg} needs a value`);
      return argv[++i];
    };
    const count = () => {
      const v = value();
      if (!/^\d+$/.test(v)) throw new Error(`${arg} takes a non-negative whole number, got '${v}'`);
      return Number(v);
    };
    if (arg === '--bytes') a.bytes = count();
    else if (arg === '--frame') a.frame = count();
    else if (arg === '--checksums') a.checksums = true;
    else if (arg === '--wasm-dir') a.dir = value();
    else if (arg === '--help' || arg === '-h') {
      console.log(usage);
      process.exit(0);
    } else if (arg.startsWith('-')) throw new Error(`unknown option ${arg}`);
    else if (a.file === null) a.file = arg;
    else throw new Error(usage);
  }
  if (a.file === null) throw new Error(usage);
  return a;
}

async function main() {
  const a = parse(process.argv.slice(2));
  const bytes = new Uint8Array(readFileSync(a.file));
  await isoz.init({ dir: a.dir });
  let s;
  if (isoz.isSequence(bytes)) {
    if (a.frame === null) throw new Error(`${a.file} is a sequence: give --frame K`);
    s = await isoz.decodeFrame(bytes, a.frame);
  } else if (a.bytes !== null) {
    const dec = await isoz.createStreamDecoder();
    try {
      dec.append(bytes.subarray(0, Math.min(a.bytes, bytes.length)));
      s = dec.current();
    } finally {
      dec.delete();
    }
  } else {
    s = await isoz.decode(bytes);
  }
  const i = s.info;
  const out = {
    vertices: i.vertices,
    faces: i.faces,
    triangles: i.triangles,
    bytes: i.bytes,
    complete: i.complete,
    levels_complete: i.levelsComplete,
    levels: i.levels,
    normals_decoded: i.normalsDecoded,
  };
  if (a.checksums) {
    out.checksum_positions = isoz.checksum(s.positions);
  }
  console.log(JSON.stringify(out, null, 2));
}

main().catch((e) => {
  console.error(`isoz: error: ${e.message}`);
  process.exit(1);
});
