// Shared pieces of the browser tests: Debian's Chromium headless through puppeteer-core (no browser download),
// pixel reading from screenshots, checks that report what they found.
import puppeteer from 'puppeteer-core';
import { existsSync, mkdirSync } from 'node:fs';
import { spawn } from 'node:child_process';

export const CHROMIUM = process.env.RMPKIT_CHROMIUM || '/usr/bin/chromium';

let failures = 0;
/// Records a failed check (the test goes on, and exits 1 at the end).
export function check(ok, what, found = '') {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}${found !== '' ? ` (found ${found})` : ''}`);
  if (!ok) ++failures;
}
export function finish() {
  console.log(failures ? `${failures} checks failed` : 'all checks passed');
  process.exit(failures ? 1 : 0);
}

export async function launch() {
  if (!existsSync(CHROMIUM)) {
    console.log(`FAIL no Chromium at ${CHROMIUM} (tools/install_dependencies.sh --tests installs Debian's chromium)`);
    process.exit(1);
  }
  // Software WebGL (SwiftShader: no GPU here) and no throttling of a page headless Chromium thinks is not watched.
  return puppeteer.launch({
    executablePath: CHROMIUM, headless: true,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--window-size=1280,800',
           '--disable-background-timer-throttling', '--disable-renderer-backgrounding',
           '--disable-backgrounding-occluded-windows'],
  });
}

/// A page with its console errors collected.
export async function openPage(browser, url) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 800 });
  const errors = [];
  page.on('pageerror', (e) => errors.push('page error: ' + e.message));
  page.on('console', (m) => { if (m.type() === 'error') errors.push('console: ' + m.text()); });
  await page.goto(url);
  return { page, errors };
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/// Waits (polling, up to seconds) until fn() in the page gives a truthy value; returns it, or null.
export async function waitInPage(page, fn, seconds, arg) {
  for (let i = 0; i < seconds * 10; ++i) {
    const value = await page.evaluate(fn, arg).catch(() => null);
    if (value) return value;
    await sleep(100);
  }
  return null;
}

/// The page's canvas pixels as {width, height, data: RGBA}, read in the page (WebGL keeps its drawing buffer).
export async function canvasPixels(page, selector) {
  return page.evaluate((sel) => {
    const source = document.querySelector(sel);
    const copy = document.createElement('canvas');
    copy.width = source.width;
    copy.height = source.height;
    const ctx = copy.getContext('2d');
    ctx.drawImage(source, 0, 0);
    return { width: copy.width, height: copy.height, scale: source.width / source.clientWidth,
             data: Array.from(ctx.getImageData(0, 0, copy.width, copy.height).data) };
  }, selector);
}

/// Pixels that differ from colour rgb by more than tolerance per channel.
export function countUnlike(pixels, rgb, tolerance = 12) {
  let n = 0;
  for (let i = 0; i < pixels.data.length; i += 4)
    if (Math.abs(pixels.data[i] - rgb[0]) > tolerance || Math.abs(pixels.data[i + 1] - rgb[1]) > tolerance ||
        Math.abs(pixels.data[i + 2] - rgb[2]) > tolerance) ++n;
  return n;
}

/// Whether a pixel of the given kind lies within radius (canvas CSS px) of (x, y).
export function anyNear(pixels, x, y, radius, isKind) {
  const s = pixels.scale;
  for (let dy = -radius; dy <= radius; ++dy)
    for (let dx = -radius; dx <= radius; ++dx) {
      const px = Math.round((x + dx) * s), py = Math.round((y + dy) * s);
      if (px < 0 || py < 0 || px >= pixels.width || py >= pixels.height) continue;
      const i = (py * pixels.width + px) * 4;
      if (isKind(pixels.data[i], pixels.data[i + 1], pixels.data[i + 2])) return true;
    }
  return false;
}

/// The robot's collision bodies' orange, lit and shaded.
export const isRobotColour = (r, g, b) => r > 110 && r > g + 30 && g > b + 15;

export function artifactDir(dir) {
  mkdirSync(dir, { recursive: true });
  return dir;
}

/// Runs a command to its end; resolves {code, stdout, stderr}.
export function run(command, args) {
  return new Promise((resolve) => {
    const child = spawn(command, args);
    let stdout = '', stderr = '';
    child.stdout.on('data', (d) => { stdout += d; });
    child.stderr.on('data', (d) => { stderr += d; });
    child.on('close', (code) => resolve({ code, stdout, stderr }));
  });
}

/// Starts `rmpkit live ... --serve` and resolves {child, url, output()} once it prints where the session is.
export function startLive(rmpkit, args) {
  return new Promise((resolve, reject) => {
    const child = spawn(rmpkit, ['live', ...args]);
    let stdout = '', stderr = '';
    const timer = setTimeout(() => reject(new Error('rmpkit live printed no URL in 30 s:\n' + stdout + stderr)), 30000);
    child.stderr.on('data', (d) => { stderr += d; });
    child.stdout.on('data', (d) => {
      stdout += d;
      const m = stdout.match(/the session is at (http:\/\/\S+)/);
      if (m && timer) {
        clearTimeout(timer);
        resolve({ child, url: m[1], output: () => ({ stdout, stderr }),
                  exited: new Promise((r) => child.on('close', (code) => r(code))) });
      }
    });
    child.on('error', reject);
  });
}
