#!/usr/bin/env node
// node web/screenshot.mjs PAGE_URL OUT.png [--file data/X.isoz] [--rate BITS_PER_S] [--at FRACTION]
// A picture of the viewer mid-stream in headless Chromium (puppeteer-core,
// `npm ci` here): loads the file at the simulated link rate and takes the
// picture once the first surface after FRACTION of the bytes is drawn (what
// README.md shows). Serve the page first: node web/serve.mjs DIR.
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
  await page.evaluate((f, r) => { window.isozViewer.load(f, { bitsPerSecond: r }); }, file, rate);
  await page.waitForFunction((a) => {
    const s = window.isozViewer.state;
    const h = s.history[s.history.length - 1];
    return h && h.total && h.received >= a * h.total;
  }, { timeout: 120000, polling: 10 }, at);
  await new Promise((r) => setTimeout(r, 200));  // the surface drawn
  await page.screenshot({ path: out });
  console.log(`${out}: ${await page.$eval('#label', (e) => e.textContent)}`);
} finally {
  await browser.close();
  rmSync(profile, { recursive: true, force: true });
}
