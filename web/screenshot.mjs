#!/usr/bin/env node
// node web/screenshot.mjs PAGE_URL OUT.png [--file data/X.isoz] [--rate BITS_PER_S] [--at FRACTION]
// A picture of the viewer mid-stream in headless Chromium (puppeteer-core,
// `npm ci` here): streams the file at the simulated link rate, the link
// stalling after FRACTION of its bytes, and takes the picture of that prefix
// (what README.md shows). Serve the page first: node web/serve.mjs DIR.
import path from 'node:path';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import puppeteer from 'puppeteer-core';

const args = process.argv.slice(2);
const opt = (name, fallback) => (args.includes(name) ? args[args.indexOf(name) + 1] : fallback);
const [url, out] = args;
if (!url || !out) {
  console.error('isoz: error: usage: node web/screenshot.mjs PAGE_URL OUT.png [--file F] [--rate R] [--at FRACTION]');
  process.exit(1);
}
const file = opt('--file', 'data/bonsai.isoz');
const rate = Number(opt('--rate', '256000'));
const at = Number(opt('--at', '0.3'));
const profile = mkdtempSync(path.join(tmpdir(), 'isoz-shot-'));
const browser = await puppeteer.launch({
  executablePath: process.env.ISOZ_CHROMIUM || '/usr/bin/chromium', headless: true, userDataDir: profile,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'],
});
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1000, height: 640 });
  await page.goto(url);
  await page.waitForFunction(() => window.isozViewer !== undefined);
  const total = await page.evaluate(async (f) => (await (await fetch(f)).arrayBuffer()).byteLength, file);
  await page.evaluate((f, r, n) => window.isozViewer.load(f, { bitsPerSecond: r, stopAfter: n }), file, rate,
    Math.floor(at * total));
  await new Promise((r) => setTimeout(r, 200));  // the surface drawn
  await page.screenshot({ path: out });
  console.log(`${out}: ${await page.$eval('#label', (e) => e.textContent)}`);
} finally {
  await browser.close();
  rmSync(profile, { recursive: true, force: true });
}
