// A recorded run on a timeline: play at real speed, faster or slower, scrub, and seek from the plots.
const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 4, 10];

/// The largest index k with t[k] <= time (0 before the first row).
export function rowAt(t, time) {
  let lo = 0, hi = t.length - 1;
  if (hi < 0 || time <= t[0]) return 0;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (t[mid] <= time) lo = mid; else hi = mid - 1;
  }
  return lo;
}

/// The configuration q of row k from the columns q/<name>, in the robot's coordinate order.
function configurationAt(columns, qNames, k) {
  return qNames.map((name) => columns['q/' + name][k]);
}

/// The closest pair's witness points of row k [ax, ay, az, bx, by, bz], or null where the run logged none.
export function witnessAt(columns, k) {
  const keys = ['a_x', 'a_y', 'a_z', 'b_x', 'b_y', 'b_z'].map((s) => 'witness/min_clearance_m/' + s);
  if (!keys.every((key) => key in columns)) return null;
  const w = keys.map((key) => columns[key][k]);
  return w.every(Number.isFinite) ? w : null;
}

export function hudText(scene, columns, k, t) {
  const lines = [`t = ${t.toFixed(2)} s`];
  const clearance = columns['metric/min_clearance_m'];
  if (clearance && Number.isFinite(clearance[k])) lines.push(`closest pair: ${(clearance[k] * 1000).toFixed(1)} mm`);
  let best = null;
  for (const m of scene.missions || []) {
    const w = columns['weight' + m.node];
    if (w && (!best || w[k] > best.w)) best = { node: m.node, w: w[k] };
  }
  if (best) lines.push(`largest α: ${best.node.replace(/^\/tree\//, '')} (${best.w.toFixed(2)})`);
  return lines.join('\n');
}

export class Replay {
  constructor(ui, scene, plots, data) {
    this.ui = ui;
    this.scene = scene;
    this.plots = plots;
    this.data = data;
    this.columns = { t: data.series.t, ...data.series.columns };
    this.t = data.series.t;
    this.qNames = data.scene.robot ? data.scene.robot.q_names : [];
    this.hasQ = this.qNames.every((n) => ('q/' + n) in this.columns);
    this.current = this.t.length ? this.t[0] : 0;
    this.speed = 1;
    this.playing = false;
    this.buildTimeline();
    plots.setData(this.columns);
    plots.onSeek = (time) => this.seek(time);
    this.drawPath();
    this.seek(this.current);
  }

  duration() { return this.t.length ? this.t[this.t.length - 1] : 0; }
  time() { return this.current; }
  stats() { return { rows: this.t.length }; }
  weights() {
    const k = rowAt(this.t, this.current);
    const out = {};
    for (const m of this.data.scene.missions || []) {
      const w = this.columns['weight' + m.node];
      if (w) out[m.node] = w[k];
    }
    return out;
  }

  buildTimeline() {
    const bar = this.ui.timeline;
    this.play = document.createElement('button');
    this.play.id = 'rmpkit-play';
    this.play.textContent = '▶ play';
    this.play.addEventListener('click', () => this.toggle());
    const speed = document.createElement('select');
    speed.id = 'rmpkit-speed';
    for (const s of SPEEDS) {
      const option = document.createElement('option');
      option.value = String(s);
      option.textContent = s + '×';
      if (s === 1) option.selected = true;
      speed.appendChild(option);
    }
    speed.addEventListener('change', () => { this.speed = Number(speed.value); });
    this.slider = document.createElement('input');
    Object.assign(this.slider, { type: 'range', id: 'rmpkit-scrub', min: '0', max: String(Math.max(0, this.t.length - 1)),
                                 step: '1', value: '0' });
    this.slider.addEventListener('input', () => this.seek(this.t[Number(this.slider.value)] ?? 0));
    this.clock = document.createElement('span');
    this.clock.id = 'rmpkit-time';
    bar.append(this.play, speed, this.slider, this.clock);
  }

  /// The tool's path: the forward kinematics of every row (at most 2000 points).
  drawPath() {
    const tool = this.scene.toolLink;
    if (!tool || !this.hasQ || !this.t.length) return;
    const stride = Math.max(1, Math.ceil(this.t.length / 2000));
    const points = [];
    for (let k = 0; k < this.t.length; k += stride) {
      this.scene.setFrame(configurationAt(this.columns, this.qNames, k), this.t[k], null);
      const p = this.scene.linkWorldPosition(tool);
      if (p) points.push(...p);
    }
    this.scene.setPath(points);
  }

  seek(time) {
    const end = this.duration();
    this.current = Math.min(Math.max(time, this.t.length ? this.t[0] : 0), end);
    const k = rowAt(this.t, this.current);
    const q = this.hasQ && this.t.length ? configurationAt(this.columns, this.qNames, k) : null;
    this.scene.setFrame(q, this.current, witnessAt(this.columns, k));
    this.slider.value = String(k);
    this.clock.textContent = `${this.current.toFixed(2)} / ${end.toFixed(2)} s`;
    this.ui.hud.textContent = hudText(this.data.scene, this.columns, k, this.current);
    this.plots.setTime(this.current);
  }

  toggle() {
    if (this.playing) {
      this.playing = false;
      this.play.textContent = '▶ play';
      return;
    }
    if (this.current >= this.duration()) this.seek(0);
    this.playing = true;
    this.play.textContent = '❚❚ pause';
    let last = performance.now();
    const tick = (now) => {
      if (!this.playing) return;
      this.seek(this.current + (now - last) / 1000 * this.speed);
      last = now;
      if (this.current >= this.duration()) return this.toggle();
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }
}
