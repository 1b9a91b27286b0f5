// A live session in the browser: the state streamed over a WebSocket at the display's rate, and the page as the
// operator's input device (keyboard, or a gamepad through the Gamepad API) sending u_H at a fixed rate: with every
// frame (the server's display rate), on every key event, and at 50 Hz from the page's timer.
import { hudText } from './replay.js';

const WINDOW_S = 30;  // the plots show the last 30 s
// One "+-" key pair per coordinate of H, as input/keyboard has them; the arrows also drive the first two.
const KEY_PAIRS = [['d', 'a'], ['w', 's'], ['l', 'j'], ['i', 'k'], ['o', 'u'], ['e', 'q']];
const ARROWS = { ArrowRight: [0, 1], ArrowLeft: [0, -1], ArrowUp: [1, 1], ArrowDown: [1, -1] };
const DEAD_ZONE = 0.1;

/// The direction in [-1, 1] per coordinate from the keys held now.
export function keyDirections(held, dim) {
  const u = new Array(dim).fill(0);
  for (let i = 0; i < dim && i < KEY_PAIRS.length; ++i) {
    if (held.has(KEY_PAIRS[i][0])) u[i] += 1;
    if (held.has(KEY_PAIRS[i][1])) u[i] -= 1;
  }
  for (const [key, [i, sign]] of Object.entries(ARROWS)) if (held.has(key) && i < dim) u[i] += sign;
  return u.map((v) => Math.max(-1, Math.min(1, v)));
}

/// The first connected gamepad's sticks as directions (dead zone 0.1; a stick's up is +), or null.
function gamepadDirections(dim) {
  const pads = navigator.getGamepads ? navigator.getGamepads() : [];
  for (const pad of pads) {
    if (!pad || !pad.connected) continue;
    const u = new Array(dim).fill(0);
    for (let i = 0; i < dim && i < pad.axes.length; ++i) {
      const a = Math.abs(pad.axes[i]) < DEAD_ZONE ? 0 : pad.axes[i];
      u[i] = i % 2 === 1 ? -a : a;  // the Gamepad API's y axes point down
    }
    return { u, arm: !!(pad.buttons[0] && pad.buttons[0].pressed) };
  }
  return null;
}

export class LiveSession {
  constructor(ui, scene, plots, data) {
    this.ui = ui;
    this.scene = scene;
    this.plots = plots;
    this.data = data;
    this.missions = (data.scene.missions || []).map((m) => m.node);
    this.dim = data.scene.input ? data.scene.input.dim : 0;
    this.held = new Set();
    this.arm = 0;
    this.hold = false;
    this.padArmed = false;
    this.frames = 0;
    this.sent = 0;
    this.last = null;
    this.columns = { t: [] };
    for (const n of this.missions) this.columns['weight' + n] = [], this.columns['P' + n] = [];
    for (let i = 0; i < this.dim; ++i) this.columns['u/' + i] = [];
    this.status = document.createElement('span');
    this.status.id = 'rmpkit-live-status';
    ui.header.appendChild(this.status);
    ui.timeline.textContent = 'keys: ' + KEY_PAIRS.slice(0, this.dim).map((p) => p.join('/')).join(', ') +
                              ' (arrows: the first two); space: release; Enter: arm; h: hold; or a gamepad';
    this.listenToKeys();
    this.connect();
  }

  duration() { return this.last ? this.last.t : 0; }
  time() { return this.last ? this.last.t : 0; }
  seek() {}
  stats() { return { frames: this.frames, sent: this.sent, connected: this.socket && this.socket.readyState === 1 }; }
  weights() {
    const out = {};
    if (this.last) this.missions.forEach((n, k) => { out[n] = this.last.w[k]; });
    return out;
  }

  listenToKeys() {
    window.addEventListener('keydown', (event) => {
      const key = event.key.length === 1 ? event.key.toLowerCase() : event.key;
      if (key === ' ') this.held.clear();
      else if (key === 'Enter') { if (!event.repeat) ++this.arm; }
      else if (key === 'h') { if (!event.repeat) this.hold = !this.hold; }
      else this.held.add(key);
      if (key.startsWith('Arrow') || key === ' ') event.preventDefault();
      if (!event.repeat) this.sendInput();  // at once, besides the fixed rate
    });
    window.addEventListener('keyup', (event) => {
      this.held.delete(event.key.length === 1 ? event.key.toLowerCase() : event.key);
      this.sendInput();
    });
    window.addEventListener('blur', () => this.held.clear());  // keys released while away are never seen
  }

  connect() {
    const token = new URLSearchParams(window.location.search).get('token') || '';
    const scheme = window.location.protocol === 'https:' ? 'wss:' : 'ws:';
    this.socket = new WebSocket(`${scheme}//${window.location.host}/ws?token=${encodeURIComponent(token)}`);
    this.socket.addEventListener('open', () => {
      this.setStatus('connected', true);
      const period = 1000 / (this.data.live.input_rate_hz || 50);
      this.sender = setInterval(() => this.sendInput(), period);
    });
    this.socket.addEventListener('message', (event) => this.onFrame(event.data));
    this.socket.addEventListener('close', () => {
      clearInterval(this.sender);
      this.setStatus('disconnected: the session ended or the server is gone', false);
    });
  }

  setStatus(text, ok) {
    this.status.textContent = text;
    this.status.className = ok ? 'rmpkit-live-ok' : 'rmpkit-live-safe';
  }

  sendInput() {
    if (!this.socket || this.socket.readyState !== 1) return;
    const pad = gamepadDirections(this.dim);
    let u = keyDirections(this.held, this.dim);
    if (pad && pad.u.some((v) => v !== 0)) u = pad.u;
    if (pad && pad.arm && !this.padArmed) ++this.arm;
    this.padArmed = !!(pad && pad.arm);
    this.socket.send(JSON.stringify({ type: 'input', u, arm: this.arm, hold: this.hold }));
    ++this.sent;
  }

  onFrame(text) {
    let frame;
    try {
      frame = JSON.parse(text);
    } catch {
      return;
    }
    if (frame.type !== 'frame') return;
    ++this.frames;
    // Input goes back with every frame (the server's display clock) as well as on the page's own timer, which a
    // browser slows down in a page it thinks is not watched.
    this.sendInput();
    this.last = frame;
    this.scene.setFrame(frame.q, frame.t, frame.witness || null);
    const c = this.columns;
    c.t.push(frame.t);
    this.missions.forEach((n, k) => { c['weight' + n].push(frame.w[k]); c['P' + n].push(frame.P[k]); });
    for (let i = 0; i < this.dim; ++i) c['u/' + i].push(frame.u[i]);
    while (c.t.length > 1 && c.t[c.t.length - 1] - c.t[0] > WINDOW_S) for (const key in c) c[key].shift();
    // The plots twice a second: their drawing is the page's largest cost by far (a software-rendered page that
    // redrew them with every frame fell behind the stream and was ended by the browser).
    const now = performance.now();
    if (!this.plotted || now - this.plotted > 500) {
      this.plotted = now;
      this.plots.setData(c);
      this.plots.setTime(frame.t);
    }
    const hud = { 'metric/min_clearance_m': [frame.clearance] };
    this.missions.forEach((n, j) => { hud['weight' + n] = [frame.w[j]]; });
    this.ui.hud.textContent = hudText(this.data.scene, hud, 0, frame.t) +
        (frame.safe ? `\nSAFE STATE (${frame.cause})${frame.waiting_for_arm ? ': press Enter to arm' : ''}` : '');
    this.setStatus(frame.safe ? 'safe state: ' + frame.cause : 'running', !frame.safe);
  }
}
