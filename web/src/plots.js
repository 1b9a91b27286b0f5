// The time series under the 3-D view (uPlot): the weight α and the likelihood P of every mission policy, and the
// operator's input u_H. A vertical line marks the viewer's time; a click on a plot seeks there.
import uPlot from 'uplot';

const COLORS = ['#1e88e5', '#43a047', '#8e24aa', '#e53935', '#00acc1', '#fdd835', '#6d4c41', '#d81b60',
                '#3949ab', '#7cb342', '#f4511e', '#5e35b1'];

function shortName(node) {
  return node.replace(/^\/tree\//, '');
}

/// The plots' series: {title, key(column prefix), names[]}.
export function plotSpecs(scene) {
  const missions = (scene.missions || []).map((m) => m.node);
  const specs = [];
  if (missions.length) {
    specs.push({ id: 'alpha', title: 'weight α of the mission policies', columns: missions.map((n) => 'weight' + n),
                 labels: missions.map(shortName) });
    specs.push({ id: 'P', title: 'likelihood P of the mission policies', columns: missions.map((n) => 'P' + n),
                 labels: missions.map(shortName) });
  }
  const input = scene.input || { dim: 0, names: [] };
  if (input.dim > 0) {
    specs.push({ id: 'u', title: 'operator input u_H', columns: input.names.map((_, i) => 'u/' + i), labels: input.names });
  }
  return specs;
}

export class Plots {
  constructor(container, scene) {
    this.container = container;
    this.specs = plotSpecs(scene);
    this.plots = [];
    this.time = 0;
    this.onSeek = null;
  }

  /// Builds the plots from columns {t: [...], name: [...]}; columns a run did not log are left out.
  setData(columns) {
    if (!this.plots.length) this.create(columns);
    for (const plot of this.plots) plot.uplot.setData(this.arrays(plot.spec, columns));
  }

  /// The plot's arrays: copies, as uPlot keeps what it is given and the live page's columns grow and shrink.
  arrays(spec, columns) {
    const t = columns.t || [];
    return [t.slice(), ...spec.present.map((c) => columns[c].slice())];
  }

  create(columns) {
    const width = Math.max(280, this.container.clientWidth - 16);
    const self = this;
    const cursorLine = {
      hooks: {
        draw: (u) => {
          const x = u.valToPos(self.time, 'x', true);
          if (!Number.isFinite(x)) return;
          const ctx = u.ctx;
          ctx.save();
          ctx.strokeStyle = '#d50000';
          ctx.lineWidth = 2;
          ctx.beginPath();
          ctx.moveTo(x, u.bbox.top);
          ctx.lineTo(x, u.bbox.top + u.bbox.height);
          ctx.stroke();
          ctx.restore();
        },
        ready: (u) => {
          u.over.addEventListener('click', (event) => {
            const t = u.posToVal(event.offsetX, 'x');
            if (self.onSeek && Number.isFinite(t)) self.onSeek(t);
          });
        },
      },
    };
    for (const spec of this.specs) {
      spec.present = spec.columns.filter((c) => c in columns);
      if (!spec.present.length) continue;
      const heading = document.createElement('h3');
      heading.textContent = spec.title;
      const holder = document.createElement('div');
      holder.className = 'rmpkit-plot';
      holder.id = 'rmpkit-plot-' + spec.id;
      this.container.append(heading, holder);
      const series = [{ label: 't (s)' }, ...spec.present.map((c) => {
        const k = spec.columns.indexOf(c);
        return { label: spec.labels[k], stroke: COLORS[k % COLORS.length], width: 1.5, points: { show: false } };
      })];
      const options = {
        width, height: 170, series, plugins: [cursorLine],
        scales: { x: { time: false } },
        axes: [{ label: 't (s)' }, {}],
        legend: { live: false },
      };
      const uplot = new uPlot(options, this.arrays(spec, columns), holder);
      this.plots.push({ spec, uplot });
    }
  }

  /// Moves the time line of every plot to t (s).
  setTime(t) {
    this.time = t;
    for (const plot of this.plots) plot.uplot.redraw(false, false);
  }
}
