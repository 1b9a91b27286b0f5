// The replay of a short run in a real browser: `rmpkit run` a mission, `rmpkit view` it, open view.html from the file
// system in headless Chromium and check that the scene renders the robot where rmpkit's kinematics puts it, that
// scrubbing changes the scene, that the plots draw and a click on one seeks, and that playing advances the clock.
//   node replay.test.mjs RMPKIT SOURCE_DIR WORK_DIR
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { anyNear, artifactDir, canvasPixels, check, countUnlike, finish, isRobotColour, launch, openPage, run,
         waitInPage } from './browser.mjs';

const [rmpkit, source, work] = process.argv.slice(2);
const runDir = join(work, 'run');
const config = join(source, 'configs/inspection/free_flyer.yaml');
const made = await run(rmpkit, ['run', config, '--out', runDir, '--quiet', '--set', 'simulation.duration=12']);
check(made.code === 0, 'rmpkit run of the free flyer mission exits 0', made.code + ' ' + made.stderr);
const viewed = await run(rmpkit, ['view', runDir]);
check(viewed.code === 0 && /wrote .*view\.html/.test(viewed.stdout), 'rmpkit view writes view.html', viewed.stdout + viewed.stderr);

// The log's configuration rows, to compare the page's kinematics with rmpkit's own (`rmpkit robot --frame`).
const lines = readFileSync(join(runDir, 'log.csv'), 'utf8').trim().split('\n');
const header = lines[0].split(',');
const qColumns = header.map((h, i) => [h, i]).filter(([h]) => h.startsWith('q/')).map(([, i]) => i);
const rowAt = (k) => lines[1 + k].split(',');
const urdf = join(source, 'robots/free_flyer/inspection_drone.urdf');
async function rmpkitPosition(row, frame) {
  const q = qColumns.map((i) => row[i]).join(',');
  const out = await run(rmpkit, ['robot', urdf, '--frame', frame, '--q', q, '--json']);
  return JSON.parse(out.stdout).position;
}

const browser = await launch();
const { page, errors } = await openPage(browser, 'file://' + join(runDir, 'view.html'));
check(!!(await waitInPage(page, () => window.rmpkit && window.rmpkit.ready, 30)), 'the page starts');
const background = [244, 245, 247];
const canvas = '#rmpkit-canvas';
const pixels0 = await canvasPixels(page, canvas);
const drawn = countUnlike(pixels0, background);
check(drawn > 0.05 * pixels0.width * pixels0.height, 'the 3-D view is not blank', `${drawn} of ${pixels0.width * pixels0.height} pixels drawn`);

const duration = await page.evaluate(() => window.rmpkit.duration());
check(Math.abs(duration - 12) < 0.1, 'the timeline spans the run', duration);
for (const fraction of [0, 0.6]) {
  const k = Math.round(fraction * (lines.length - 2));
  const t = Number(rowAt(k)[0]);
  await page.evaluate((time) => window.rmpkit.seek(time), t);
  const inPage = await page.evaluate(() => window.rmpkit.linkWorldPosition('tool_tip'));
  const expected = await rmpkitPosition(rowAt(k), 'tool_tip');
  const error = Math.hypot(...inPage.map((v, i) => v - expected[i]));
  check(error < 1e-4, `at t = ${t} s the page's tool_tip is where rmpkit's kinematics puts it`, `${error.toExponential(2)} m apart`);
  await page.waitForFunction(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => r(true)))));
  const [x, y] = await page.evaluate(() => window.rmpkit.linkScreenPosition('base_link'));
  const pixels = await canvasPixels(page, canvas);
  check(anyNear(pixels, x, y, 6, isRobotColour), `at t = ${t} s the robot's body is drawn where its pose projects`, `(${x.toFixed(0)}, ${y.toFixed(0)})`);
}

// Scrubbing: the start and the end differ, and the robot moved on the screen.
await page.evaluate(() => window.rmpkit.seek(0));
await page.waitForFunction(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => r(true)))));
const start = await canvasPixels(page, canvas);
const startAt = await page.evaluate(() => window.rmpkit.linkScreenPosition('base_link'));
await page.evaluate((d) => window.rmpkit.seek(d), duration);
await page.waitForFunction(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => r(true)))));
const end = await canvasPixels(page, canvas);
const endAt = await page.evaluate(() => window.rmpkit.linkScreenPosition('base_link'));
let changed = 0;
for (let i = 0; i < start.data.length; i += 4) if (Math.abs(start.data[i] - end.data[i]) > 24) ++changed;
check(changed > 0.002 * start.width * start.height, 'scrubbing from the start to the end changes the scene', `${changed} pixels`);
check(Math.hypot(startAt[0] - endAt[0], startAt[1] - endAt[1]) > 5, 'the robot moved on the screen', JSON.stringify([startAt, endAt]));

// The plots: each draws, and a click on the weights' plot seeks there.
const plots = await page.$$eval('.rmpkit-plot canvas', (cs) => cs.map((c) => {
  const data = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  let ink = 0;
  for (let i = 0; i < data.length; i += 4) if (data[i + 3] > 0 && (data[i] < 200 || data[i + 1] < 200 || data[i + 2] < 200)) ++ink;
  return ink;
}));
check(plots.length === 3, 'three plots: α, P and u_H', plots.length);
check(plots.every((ink) => ink > 500), 'every plot draws its curves', JSON.stringify(plots));
const over = await page.$('#rmpkit-plot-alpha .u-over');
const box = await over.boundingBox();
await page.mouse.click(box.x + box.width * 0.5, box.y + box.height * 0.5);
const clicked = await page.evaluate(() => window.rmpkit.time());
check(Math.abs(clicked - duration / 2) < 0.1 * duration, 'a click in the middle of a plot seeks to the middle', clicked);

// Playing advances the clock; the view switches to no collision bodies.
await page.select('#rmpkit-speed', '4');
await page.click('#rmpkit-play');
const advanced = await waitInPage(page, (t0) => window.rmpkit.time() > t0 + 0.5, 20, clicked);
check(!!advanced, 'play advances the time');
await page.click('#rmpkit-play');
await page.screenshot({ path: join(artifactDir(join(work, 'artifacts')), 'replay.png') });
await page.click('#rmpkit-show-collision');
await page.waitForFunction(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(() => r(true)))));
const [bx, by] = await page.evaluate(() => window.rmpkit.linkScreenPosition('base_link'));
check(!anyNear(await canvasPixels(page, canvas), bx, by, 3, isRobotColour), 'collision bodies off: the robot is not drawn');
check(errors.length === 0, 'no errors in the page', errors.join('; '));
await browser.close();
finish();
