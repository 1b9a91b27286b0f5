// A live session driven from the browser: `rmpkit live --serve` on the free flyer's inspection mission, the page
// opened in headless Chromium, Enter to arm, then 'w' held (up the tank's wall): the task above, task 3, is the one
// meant, and its weight α must rise and lead. Ctrl-C (SIGINT) ends the session cleanly.
//   node live.test.mjs RMPKIT SOURCE_DIR WORK_DIR
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { artifactDir, check, finish, launch, openPage, sleep, startLive, waitInPage } from './browser.mjs';

const [rmpkit, source, work] = process.argv.slice(2);
const out = join(work, 'live');
// A page under a loaded machine may stall: the input's timeout is generous here (the default is 0.3 s).
const session = await startLive(rmpkit, [join(source, 'configs/inspection/free_flyer.yaml'), '--serve', '0', '--duration', '120',
                                         '--no-realtime', '--quiet', '--out', out, '--set', 'input.params.timeout=2']);
check(/^http:\/\/127\.0\.0\.1:\d+\/$/.test(session.url), 'it serves on the loopback without a token', session.url);
const browser = await launch();
const { page, errors } = await openPage(browser, session.url);
const connected = await waitInPage(page, () => window.rmpkit && window.rmpkit.stats().frames > 5, 60);
check(!!connected, 'the page connects and receives frames');
await page.focus('body');
await page.keyboard.press('Enter');  // arm: a session starts in the safe state until the operator arms it
await page.keyboard.down('w');
const task = '/tree/chart/task3';
const rose = await waitInPage(page, (node) => {
  const w = window.rmpkit.weights();
  const others = Object.entries(w).filter(([n]) => n.startsWith('/tree/chart/') && n !== node).map(([, v]) => v);
  return w[node] > 0.5 && others.every((v) => v < w[node]) ? w : null;
}, 60, task);
check(!!rose, `holding 'w' raises α of ${task} above 0.5, the largest of the position tasks`, JSON.stringify(rose));
await page.screenshot({ path: join(artifactDir(join(work, 'artifacts')), 'live.png') });
await page.keyboard.up('w');
await sleep(300);
const stats = await page.evaluate(() => window.rmpkit.stats());
check(stats.sent > 10, 'the page sent its input at its rate', JSON.stringify(stats));
check(errors.length === 0, 'no errors in the page', errors.join('; '));
await browser.close();
session.child.kill('SIGINT');
const code = await session.exited;
check(code === 0, 'Ctrl-C ends the session with exit 0', code + '\n' + session.output().stderr);
const web = JSON.parse(readFileSync(join(out, 'web.json'), 'utf8'));
check(web.accepted > 10 && web.connections === 1, 'web.json counts the page and its input', JSON.stringify(web));
const summary = JSON.parse(readFileSync(join(out, 'summary.json'), 'utf8'));
check(summary.status === 'ok', 'the session\'s summary says ok', summary.status);
finish();
