// rmpkit's viewer: the 3-D scene of a run (replay) or of a live session, with the plots of the mission policies'
// weights α and likelihoods P and of the operator's input u_H, all on one clock. The page's data (its format:
// web/README.md) is a JSON script element written by `rmpkit view` or served by `rmpkit live --serve`.
import { buildScene } from './scene3d.js';
import { Plots } from './plots.js';
import { Replay } from './replay.js';
import { LiveSession } from './live.js';

function element(tag, attributes = {}, text = '') {
  const e = document.createElement(tag);
  for (const [key, value] of Object.entries(attributes)) e.setAttribute(key, value);
  if (text) e.textContent = text;
  return e;
}

function layout(data) {
  const app = document.getElementById('rmpkit-app');
  app.innerHTML = '';
  const header = element('div', { id: 'rmpkit-header' });
  header.appendChild(element('b', {}, data.title || 'rmpkit'));
  const view = element('div', { id: 'rmpkit-view' });
  const canvas = element('canvas', { id: 'rmpkit-canvas' });
  view.appendChild(canvas);
  view.appendChild(element('div', { id: 'rmpkit-hud' }));
  const plots = element('div', { id: 'rmpkit-plots' });
  const timeline = element('div', { id: 'rmpkit-timeline' });
  app.append(header, view, plots, timeline);
  return { header, view, canvas, hud: view.lastChild, plots, timeline };
}

/// A checkbox in the header; onChange(checked).
function toggle(header, id, label, checked, onChange, disabledNote = '') {
  const wrapper = element('label', disabledNote ? { title: disabledNote } : {});
  const box = element('input', { type: 'checkbox', id });
  box.checked = checked;
  box.disabled = !!disabledNote;
  box.addEventListener('change', () => onChange(box.checked));
  wrapper.append(box, document.createTextNode(label));
  header.appendChild(wrapper);
  return box;
}

function start() {
  let data;
  try {
    data = JSON.parse(document.getElementById('rmpkit-data').textContent);
  } catch (error) {
    document.getElementById('rmpkit-app').textContent = 'rmpkit viewer: the page holds no readable data: ' + error;
    return;
  }
  const ui = layout(data);
  const scene = buildScene(ui.canvas, data.scene);
  const robot = data.scene.robot;
  const hasVisuals = robot && robot.has_visuals;
  if (robot) {
    toggle(ui.header, 'rmpkit-show-visual', 'visual', hasVisuals, (on) => scene.showVisual(on),
           hasVisuals ? '' : 'the URDF has no <visual> elements');
    toggle(ui.header, 'rmpkit-show-collision', 'collision bodies', !hasVisuals, (on) => scene.showCollision(on));
  }
  toggle(ui.header, 'rmpkit-show-path', 'tool path', true, (on) => scene.showPath(on));
  const plots = new Plots(ui.plots, data.scene);
  const hooks = data.mode === 'live' ? new LiveSession(ui, scene, plots, data) : new Replay(ui, scene, plots, data);
  // What the browser tests read (web/tests): the clock, seeking, and where a link is drawn.
  window.rmpkit = {
    mode: data.mode,
    seek: (t) => hooks.seek(t),
    time: () => hooks.time(),
    duration: () => hooks.duration(),
    linkWorldPosition: (name) => scene.linkWorldPosition(name),
    linkScreenPosition: (name) => scene.linkScreenPosition(name),
    weights: () => hooks.weights(),
    stats: () => hooks.stats(),
    ready: true,
  };
}

start();
