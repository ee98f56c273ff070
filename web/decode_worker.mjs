// The viewer's Web Worker: fetches a stream (optionally at a simulated link
// rate), feeds the WebAssembly stream decoder as bytes arrive, and posts each
// new surface to the page, so that decoding never blocks the page.
//
// Messages in:  {type: 'load', id, url | buffer, bitsPerSecond, stopAfter}
//                 (bitsPerSecond 0: as fast as the bytes come; stopAfter: bytes, then the link "stalls")
//               {type: 'frame', id, k}                              (a loaded sequence's frame k)
//               {type: 'prefixes', id, url, fractions}             (tests: decode these prefixes)
// Messages out: {type: 'progress', id, received, total} | {type: 'warning', id, message}
//               {type: 'surface', id, surface, received, total, frame?, frameCount?}
//               {type: 'done', id} | {type: 'error', id, message} | {type: 'prefixes', id, results}
import * as isoz from './isoz.mjs';

const wasmDir = new URL('/wasm/', self.location.href).href;  // web/serve.mjs serves the module there
let current = 0;          // the load in progress; older ones stop at their next step
let sequence = null;      // a loaded sequence's decoder
// While bytes arrive, a decode at most every 100 ms, and at most a third of
// the time: each decode starts from the stream's first byte (StreamDecoder),
// so on a large stream the bytes that come during one are taken in by the next.
const redrawMs = 100;

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

function post(message) {
  const s = message.surface;
  self.postMessage(message, s ? [s.positions.buffer, s.indices.buffer, s.normals.buffer] : []);
}

// The bytes of a URL or a buffer, in pieces as they arrive, at most
// bitsPerSecond (pieces of ~50 ms of the link), with the total when known.
async function* arrivals(source, bitsPerSecond, onTotal) {
  let reader;
  if (source.buffer) {
    onTotal(source.buffer.byteLength);
    const all = new Uint8Array(source.buffer);
    let given = false;
    reader = { read: async () => (given ? { done: true } : ((given = true), { value: all, done: false })) };
  } else {
    const response = await fetch(source.url);
    if (!response.ok) throw new Error(`cannot fetch ${source.url}: HTTP ${response.status}`);
    const length = Number(response.headers.get('Content-Length'));
    onTotal(Number.isFinite(length) && length > 0 ? length : null);
    reader = response.body.getReader();
  }
  const start = performance.now();
  let sent = 0;
  for (;;) {
    const { value, done } = await reader.read();
    if (done) return;
    if (!bitsPerSecond) {
      yield value;
      continue;
    }
    const piece = Math.max(1, Math.floor(bitsPerSecond / 8 / 20));
    for (let at = 0; at < value.length; at += piece) {
      const part = value.subarray(at, Math.min(value.length, at + piece));
      const due = start + ((sent + part.length) * 8 * 1000) / bitsPerSecond;  // when the link has carried it
      const wait = due - performance.now();
      if (wait > 0) await sleep(wait);
      sent += part.length;
      yield part;
    }
  }
}

async function load(msg) {
  const id = msg.id;
  current = id;
  if (sequence) sequence.delete(), (sequence = null);
  let total = null;
  let received = 0;
  const chunks = [];
  let dec = null;
  let nextDecode = 0;
  let isSequence = null;
  let stalled = false;  // stopAfter reached: decode what came, then stop
  let shown = null;  // the surface posted last (its arrays are transferred: never post it twice)
  try {
    for await (let part of arrivals(msg, msg.bitsPerSecond, (t) => (total = t))) {
      if (current !== id) return;  // a newer load took over
      if (msg.stopAfter != null && received + part.length >= msg.stopAfter) {
        part = part.subarray(0, Math.max(0, msg.stopAfter - received));
        stalled = true;
      }
      received += part.length;
      if (isSequence === null) isSequence = isoz.isSequence(part);  // the magic is in the first piece
      if (isSequence) {
        chunks.push(part.slice());
        post({ type: 'progress', id, received, total });
        continue;
      }
      if (!dec) dec = await isoz.createStreamDecoder({ dir: wasmDir });
      dec.append(part);
      const now = performance.now();
      if (now >= nextDecode) {
        const s = dec.current();
        const spent = performance.now() - now;
        nextDecode = performance.now() + Math.max(redrawMs, 2 * spent);
        if (s !== shown) post({ type: 'surface', id, surface: (shown = s), received, total });
      }
      post({ type: 'progress', id, received, total });
      if (stalled) break;
    }
    if (current !== id) return;
    if (isSequence) {
      const bytes = new Uint8Array(received);
      let at = 0;
      for (const c of chunks) bytes.set(c, at), (at += c.length);
      sequence = await isoz.createSequenceDecoder(bytes, { dir: wasmDir });
      post({ type: 'surface', id, surface: sequence.frame(0), received, total, frame: 0, frameCount: sequence.frameCount });
    } else {
      if (!dec) throw new Error('the file is empty');
      const s = dec.current();
      const info = s.info;  // read before the arrays are transferred
      if (s !== shown) post({ type: 'surface', id, surface: s, received, total });
      if (!info.headerReceived) throw new Error(`the file ends (${received} bytes) before its stream header does`);
      // A cut file shows its prefix's surface, and says so.
      if (!info.complete && !stalled)
        post({ type: 'warning', id, message: `the file ends before its stream does: showing the surface of its ${received} bytes` });
    }
    post({ type: 'done', id });
  } catch (e) {
    post({ type: 'error', id, message: e.message });
  } finally {
    if (dec) dec.delete();
  }
}

function frame(msg) {
  try {
    if (!sequence) throw new Error('no sequence is loaded');
    post({ type: 'surface', id: msg.id, surface: sequence.frame(msg.k), frame: msg.k, frameCount: sequence.frameCount });
  } catch (e) {
    post({ type: 'error', id: msg.id, message: e.message });
  }
}

// Tests: each prefix decoded alone, through the stream decoder (as bytes arriving).
async function prefixes(msg) {
  try {
    const response = await fetch(msg.url);
    if (!response.ok) throw new Error(`cannot fetch ${msg.url}: HTTP ${response.status}`);
    const bytes = new Uint8Array(await response.arrayBuffer());
    const results = [];
    for (const f of msg.fractions) {
      const n = Math.floor(f * bytes.length);
      const dec = await isoz.createStreamDecoder({ dir: wasmDir });
      try {
        dec.append(bytes.subarray(0, n));
        const s = dec.current();
        results.push({ fraction: f, bytes: n, ...s.info, checksumPositions: isoz.checksum(s.positions) });
      } finally {
        dec.delete();
      }
    }
    post({ type: 'prefixes', id: msg.id, results });
  } catch (e) {
    post({ type: 'error', id: msg.id, message: e.message });
  }
}

self.onmessage = (e) => {
  const msg = e.data;
  if (msg.type === 'load') load(msg);
  else if (msg.type === 'frame') frame(msg);
  else if (msg.type === 'prefixes') prefixes(msg);
};
