#!/usr/bin/env node
// node web/serve.mjs DIR [--port P] [--wasm-dir W]
// Serves the viewer (this folder) on http://localhost:P/ and the .isoz and
// .isozs files of DIR under /data/ (their list at /files.json), then prints
// the URL. Every response carries the COOP/COEP headers that make the page
// cross-origin isolated (SharedArrayBuffer, for a threaded decoder).
// --port 0 picks a free port. --wasm-dir: where isoz_wasm.js/.wasm are
// (default web/build-wasm/web, what web/build.sh makes), served as /wasm/.
import { createReadStream, readdirSync, statSync } from 'node:fs';
import { createServer } from 'node:http';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const usage = 'usage: node web/serve.mjs DIR [--port P] [--wasm-dir W]';
const args = process.argv.slice(2);
let dir = null;
let port = 8000;
let wasmDir = path.join(here, 'build-wasm', 'web');
for (let i = 0; i < args.length; i++) {
  if (args[i] === '--port' && i + 1 < args.length) port = Number(args[++i]);
  else if (args[i] === '--wasm-dir' && i + 1 < args.length) wasmDir = path.resolve(args[++i]);
  else if (args[i] === '--help' || args[i] === '-h') {
    console.log(usage);
    process.exit(0);
  } else if (!args[i].startsWith('-') && dir === null) dir = path.resolve(args[i]);
  else {
    console.error(`isoz: error: ${usage}`);
    process.exit(1);
  }
}
if (dir === null || !Number.isInteger(port) || port < 0 || port > 65535) {
  console.error(`isoz: error: ${usage}`);
  process.exit(1);
}
try {
  if (!statSync(dir).isDirectory()) throw new Error('not a folder');
} catch (e) {
  console.error(`isoz: error: ${dir}: ${e.message}`);
  process.exit(1);
}

const types = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.mjs': 'text/javascript', '.css': 'text/css',
  '.wasm': 'application/wasm', '.json': 'application/json', '.png': 'image/png', '.svg': 'image/svg+xml',
};

function streamFiles() {
  return readdirSync(dir).filter((f) => /\.isozs?$/.test(f)).sort()
    .map((f) => ({ name: f, url: `data/${encodeURIComponent(f)}`, bytes: statSync(path.join(dir, f)).size }));
}

// The file a URL path names, inside its root only (no '..' escapes).
function resolveIn(root, rel) {
  const file = path.resolve(root, `.${path.posix.normalize(`/${rel}`)}`);
  return file === root || file.startsWith(root + path.sep) ? file : null;
}

const server = createServer((req, res) => {
  res.setHeader('Cross-Origin-Opener-Policy', 'same-origin');
  res.setHeader('Cross-Origin-Embedder-Policy', 'require-corp');
  res.setHeader('Cache-Control', 'no-store');
  let url;
  try {
    url = decodeURIComponent(new URL(req.url, 'http://localhost').pathname);
  } catch {
    res.writeHead(400).end('bad request');
    return;
  }
  if (url === '/files.json') {
    res.writeHead(200, { 'Content-Type': 'application/json' }).end(JSON.stringify(streamFiles()));
    return;
  }
  let file;
  if (url.startsWith('/data/')) file = resolveIn(dir, url.slice(6));
  else if (url.startsWith('/wasm/')) file = resolveIn(wasmDir, url.slice(6));
  else file = resolveIn(here, url === '/' ? 'index.html' : url.slice(1));
  let size = -1;
  try {
    if (file && statSync(file).isFile()) size = statSync(file).size;
  } catch {
    size = -1;
  }
  if (size < 0) {
    res.writeHead(404, { 'Content-Type': 'text/plain' }).end(`not found: ${url}`);
    return;
  }
  res.writeHead(200, {
    'Content-Type': types[path.extname(file)] || 'application/octet-stream',
    'Content-Length': size,  // the viewer's progress bar needs the total
  });
  createReadStream(file).pipe(res);
});
server.listen(port, '127.0.0.1', () => {
  const { port: p } = server.address();
  console.log(`isoz viewer: http://localhost:${p}/ (serving ${streamFiles().length} streams of ${dir}; Ctrl-C stops)`);
});
