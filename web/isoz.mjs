// isoz in JavaScript: the WebAssembly decoder's API (types: isoz.d.ts; docs/USAGE.md, "Browser viewer").
//
//   import * as isoz from './isoz.mjs';
//   const dec = await isoz.createStreamDecoder();
//   dec.append(uint8Array);              // bytes as they arrive, any chunking
//   const s = dec.current();             // the surface of every byte so far (watertight)
//   s.positions, s.indices, s.normals, s.info.vertices ...
//   dec.delete();                        // frees its WebAssembly memory
//
// Runs in browsers (page or module worker) and in Node (web/cli.mjs). The
// module (isoz_wasm.js + isoz_wasm.wasm, built by web/build.sh) is loaded once,
// on the first call, from init()'s options or the defaults below.
// Decoding errors are the decoder's own messages: thrown by current() and
// frame(), rejected by the promises of decode() and decodeFrame().

const isNode = typeof process === 'object' && process.versions != null && process.versions.node != null;

let modulePromise = null;

// Where the module is: options.dir (a URL or, in Node, a folder) holding
// isoz_wasm.js and isoz_wasm.wasm. Default: web/build-wasm/web/ next to this
// file, or in Node $ISOZ_WASM_DIR when it is set.
export function init(options = {}) {
  if (!modulePromise) modulePromise = load(options);
  return modulePromise;
}

async function load(options) {
  if (isNode) {
    const { createRequire } = await import('node:module');
    const { readFileSync } = await import('node:fs');
    const path = await import('node:path');
    const { fileURLToPath } = await import('node:url');
    const here = path.dirname(fileURLToPath(import.meta.url));
    const dir = options.dir || process.env.ISOZ_WASM_DIR || path.join(here, 'build-wasm', 'web');
    const factory = createRequire(import.meta.url)(path.resolve(dir, 'isoz_wasm.js'));
    // Node 18+ has fetch(), which the glue would try on a file path: hand it the bytes.
    return factory({ wasmBinary: readFileSync(path.resolve(dir, 'isoz_wasm.wasm')) });
  }
  const dir = new URL(options.dir || './build-wasm/web/', import.meta.url);
  let factory = globalThis.createIsozModule;  // loaded by a <script> already
  if (!factory) {
    // The glue is a classic script; a module (page or worker) evaluates its text.
    const response = await fetch(new URL('isoz_wasm.js', dir));
    if (!response.ok) throw new Error(`isoz: cannot load ${response.url}: HTTP ${response.status}`);
    factory = new Function(`${await response.text()}\nreturn createIsozModule;`)();
  }
  return factory({ locateFile: (file) => new URL(file, dir).href });
}

// The info array's entries (web/src/isoz_wasm.cpp, enum Info).
const INFO = ['bytes', 'levelsComplete', 'levels', 'normalsDecoded', 'complete', 'vertices', 'faces', 'triangles',
  'headerReceived'];

function lastError(M) {
  return new Error(M.UTF8ToString(M._isoz_last_error()));
}

// Copies a decoded surface out of the WebAssembly heap (views of the heap
// would go stale when it grows).
function readSurface(M, ptr) {
  const info = {};
  const base = M._isoz_surface_info(ptr) / 8;
  INFO.forEach((name, i) => {
    info[name] = M.HEAPF64[base + i];
  });
  info.complete = info.complete === 1;
  info.headerReceived = info.headerReceived === 1;
  const v = info.vertices;
  const t = info.triangles;
  const f32 = (p, n) => new Float32Array(M.HEAPF32.buffer, p, n).slice();
  return {
    positions: v ? f32(M._isoz_surface_positions(ptr), 3 * v) : new Float32Array(0),
    normals: v ? f32(M._isoz_surface_normals(ptr), 3 * v) : new Float32Array(0),
    indices: t ? new Uint32Array(M.HEAPU32.buffer, M._isoz_surface_indices(ptr), 3 * t).slice() : new Uint32Array(0),
    info,
  };
}

// Runs f(pointer) with `bytes` copied into the heap, then frees them.
function withBytes(M, bytes, f) {
  const u8 = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
  const p = M._isoz_alloc(u8.length);
  try {
    M.HEAPU8.set(u8, p);
    return f(p, u8.length);
  } finally {
    M._isoz_free(p);
  }
}

class StreamDecoder {
  constructor(M) {
    this.M = M;
    this.ptr = M._isoz_stream_new();
    this.surface = null;  // cached until more bytes arrive
  }

  append(bytes) {
    this.check();
    withBytes(this.M, bytes, (p, n) => this.M._isoz_stream_append(this.ptr, p, n));
    this.surface = null;
  }

  get bytesReceived() {
    this.check();
    return this.M._isoz_stream_bytes(this.ptr);
  }

  current() {
    this.check();
    if (!this.surface) {
      if (this.M._isoz_stream_update(this.ptr) !== 0) throw lastError(this.M);
      this.surface = readSurface(this.M, this.M._isoz_stream_surface(this.ptr));
    }
    return this.surface;
  }

  delete() {
    if (this.ptr) this.M._isoz_stream_delete(this.ptr);
    this.ptr = 0;
  }

  check() {
    if (!this.ptr) throw new Error('isoz: the stream decoder was deleted');
  }
}

class SequenceDecoder {
  constructor(M, ptr) {
    this.M = M;
    this.ptr = ptr;
    this.frameCount = M._isoz_sequence_frame_count(ptr);
  }

  isKey(k) {
    return this.M._isoz_sequence_is_key(this.ptr, k) === 1;
  }

  frame(k) {
    if (!this.ptr) throw new Error('isoz: the sequence decoder was deleted');
    if (this.M._isoz_sequence_frame(this.ptr, k) !== 0) throw lastError(this.M);
    return readSurface(this.M, this.M._isoz_sequence_surface(this.ptr));
  }

  delete() {
    if (this.ptr) this.M._isoz_sequence_delete(this.ptr);
    this.ptr = 0;
  }
}

export async function createStreamDecoder(options) {
  return new StreamDecoder(await init(options));
}

// The surface of a whole stream, or of its first options.maxBytes bytes.
export async function decode(bytes, options = {}) {
  const M = await init(options);
  const maxBytes = options.maxBytes == null ? -1 : options.maxBytes;
  const ptr = withBytes(M, bytes, (p, n) => M._isoz_decode(p, n, maxBytes));
  if (!ptr) throw lastError(M);
  try {
    return readSurface(M, ptr);
  } finally {
    M._isoz_surface_delete(ptr);
  }
}

// An .isozs sequence, parsed once; frame(k) decodes on from the frame before
// when it can (playing in order decodes each frame once).
export async function createSequenceDecoder(bytes, options) {
  const M = await init(options);
  const ptr = withBytes(M, bytes, (p, n) => M._isoz_sequence_new(p, n));
  if (!ptr) throw lastError(M);
  return new SequenceDecoder(M, ptr);
}

// Frame k of an .isozs sequence (one-shot: decodes from its key frame).
export async function decodeFrame(bytes, k, options) {
  const seq = await createSequenceDecoder(bytes, options);
  try {
    return seq.frame(k);
  } finally {
    seq.delete();
  }
}

// Does the buffer start like an .isozs sequence (magic "ISZS")?
export function isSequence(bytes) {
  return bytes.length >= 4 && bytes[0] === 0x49 && bytes[1] === 0x53 && bytes[2] === 0x5a && bytes[3] === 0x53;
}

// FNV-1a (32 bits, hex) of a typed array's bytes, little endian: what
// `isoz-decode info --checksums` prints for the positions (Float32Array).
export function checksum(array) {
  const u8 = new Uint8Array(array.buffer, array.byteOffset, array.byteLength);
  let h = 0x811c9dc5;
  for (let i = 0; i < u8.length; i++) h = Math.imul(h ^ u8[i], 16777619);
  return (h >>> 0).toString(16).padStart(8, '0');
}
