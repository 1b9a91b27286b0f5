// The live page's WebSocket as untrusted input: wrong JSON, a huge message, NaN and Infinity, wrong dimensions, a flood,
// a client that connects and never reads. The server stays up, the session runs to its end, every message it did not
// use is counted under why; and off the loopback the page and the socket need the printed access token.
//   node websocket.test.mjs RMPKIT SOURCE_DIR WORK_DIR
import { readFileSync } from 'node:fs';
import { connect } from 'node:net';
import { join } from 'node:path';
import WebSocket from 'ws';
import { check, finish, sleep, startLive } from './browser.mjs';

const [rmpkit, source, work] = process.argv.slice(2);
const config = join(source, 'configs/inspection/free_flyer.yaml');
const out = join(work, 'websocket');
const duration = 14;
const session = await startLive(rmpkit, [config, '--serve', '127.0.0.1:0', '--duration', String(duration), '--no-realtime',
                                         '--quiet', '--out', out]);
const socketUrl = session.url.replace('http:', 'ws:').replace(/\/$/, '/ws');

function open(url = socketUrl) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, { maxPayload: 1 << 20 });
    ws.frames = 0;
    ws.closed = new Promise((r) => ws.on('close', () => r(true)));
    ws.on('message', () => { ++ws.frames; });
    ws.on('open', () => resolve(ws));
    ws.on('error', reject);
  });
}

// Garbage from the page that has control once it sends a good message.
const a = await open();
const good = JSON.stringify({ type: 'input', u: [0, 0, 0, 0, 0], arm: 0, hold: false });
a.send(good);
const bad = {
  malformed: ['not json', '{"type":"input","u":[0,0,0,0,0]', '{"type":"input","u":[0,0,0,0,0],"extra":1}', '[1,2,3]',
              '{"type":"output","u":[0,0,0,0,0]}', '{"type":"input","type":"input","u":[0,0,0,0,0]}', '\u0000\u0001'],
  wrong_dimension: ['{"type":"input","u":[1,0]}', '{"type":"input","u":[]}', '{"type":"input","u":[0,0,0,0,0,0]}'],
  non_finite: ['{"type":"input","u":[NaN,0,0,0,0]}', '{"type":"input","u":[1e999,0,0,0,0]}',
               '{"type":"input","u":[null,0,0,0,0]}', '{"type":"input","u":[-Infinity,0,0,0,0]}',
               '{"type":"input","u":[2,0,0,0,0]}'],
};
for (const texts of Object.values(bad)) for (const text of texts) { a.send(text); await sleep(10); }

// A message far over the limit: that socket is closed.
const b = await open();
b.send('{"type":"input","u":[' + '0,'.repeat(50000) + '0]}');
const bClosed = await Promise.race([b.closed, sleep(5000).then(() => false)]);
check(bClosed, 'a 100 kB message closes its socket');

// A flood from another page: over the rate, and not in control.
const c = await open();
for (let i = 0; i < 3000; ++i) c.send(good);

// A client that upgrades and then never reads (nor answers a ping).
const silent = connect(Number(new URL(session.url).port), '127.0.0.1');
silent.on('connect', () => silent.write(
  'GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n' +
  'Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n'));
silent.pause();
silent.on('error', () => {});

// The server still serves a fresh page its frames while all that goes on.
await sleep(2000);
const d = await open();
await sleep(2000);
check(d.frames >= 5, 'a page that connects after the garbage gets its frames', d.frames);
for (const ws of [a, c, d]) ws.close();
const code = await session.exited;
silent.destroy();
check(code === 0, 'the session runs to its end and exits 0', code + '\n' + session.output().stderr);
const web = JSON.parse(readFileSync(join(out, 'web.json'), 'utf8'));
check(web.accepted >= 1, 'the good message is used', web.accepted);
check(web.malformed === bad.malformed.length, 'every malformed message is counted', web.malformed);
check(web.wrong_dimension === bad.wrong_dimension.length, 'every message of another dimension is counted', web.wrong_dimension);
check(web.non_finite === bad.non_finite.length, 'every NaN, Infinity, null and out-of-range number is counted', web.non_finite);
check(web.too_large === 1, 'the huge message is counted', web.too_large);
check(web.rate_limited > 2000, 'the flood is cut at the rate', web.rate_limited);
check(web.not_in_control > 0, 'a second page does not take over the input', web.not_in_control);
check(web.clients_timed_out >= 1, 'the client that never reads is closed', web.clients_timed_out);
const summary = JSON.parse(readFileSync(join(out, 'summary.json'), 'utf8'));
check(summary.status === 'ok' && Math.abs(summary.t_end - duration) < 1e-9, 'the loop ran every tick to the end', `${summary.status} ${summary.t_end}`);

// Off the loopback: a warning, and a token in the URL that the page and the socket need.
const open2 = await startLive(rmpkit, [config, '--serve', '0.0.0.0:0', '--duration', '4', '--no-realtime', '--quiet',
                                       '--out', join(work, 'token')]);
const token = new URL(open2.url).searchParams.get('token') || '';
check(/^[0-9a-f]{32}$/.test(token), 'a random access token is in the URL', open2.url);
check(/warning: serving on 0\.0\.0\.0, not only to this machine/.test(open2.output().stderr), 'a warning is printed', open2.output().stderr);
const base = open2.url.split('?')[0];
const without = await fetch(base);
check(without.status === 403, 'the page without the token is refused', without.status);
const withToken = await fetch(open2.url);
check(withToken.status === 200 && (await withToken.text()).includes('rmpkit-data'), 'the page with the token is served', withToken.status);
const refused = await open(base.replace('http:', 'ws:') + 'ws').then(() => false, () => true);
check(refused, 'the socket without the token is refused');
check(await open2.exited === 0, 'that session ends with exit 0');
const web2 = JSON.parse(readFileSync(join(work, 'token', 'web.json'), 'utf8'));
check(web2.rejected_token === 2, 'both refusals are counted', web2.rejected_token);
finish();
