// The plots (uPlot): joint position, velocity and acceleration over time, and the TCP speed
// with the gripper state; the joints' limits as dashed lines in the joint's colour (velocity
// and acceleration scales always include them); acceleration drawn as steps (the planner's
// profiles change it at the samples, a line between two samples would draw a spike). One
// compact legend for all plots. The playback time is a red line; a click seeks there; the mouse
// wheel zooms the time axis about the cursor (every plot alike), a double click shows it all.
// A plot of a document that no longer plans is marked stale (setStale).
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { el } from './ui.js';

import { JOINT_COLORS } from './colors.js';
const MAX_POINTS = 1500;
const HEIGHT = 120;
const WHEEL_ZOOM = 1.25; // per wheel notch

export class Plots {
  constructor(container, onSeek) {
    this.container = container;
    this.onSeek = onSeek;
    this.plots = [];
    this.time = 0;
    this.window = null; // [t0, t1] shown, or null for the whole cycle
    container.append(
      el('div', { class: 'empty', text: 'plots of q, qd, qdd appear once a program is planned' }),
    );
    // Resized on the next frame, and only for a new width: the plots' own height changes the
    // page's layout, which a resize inside the observer's callback would report again (the
    // browser's "ResizeObserver loop" error).
    this.width = 0;
    new ResizeObserver(() => {
      const w = container.clientWidth;
      if (w === this.width) return;
      this.width = w;
      requestAnimationFrame(() => this.resize());
    }).observe(container);
  }

  /// t [s]; series [{title, unit, lines: [{label, color, values, dash?}], limits: [{value,
  /// color}], stepped, includeLimits, scale2?}]; values already in display units.
  setData(t, series) {
    this.container.textContent = '';
    this.container.classList.remove('stale');
    this.plots = [];
    this.window = null;
    if (!t || t.length < 2) {
      this.container.append(el('div', { class: 'empty', text: 'no plan' }));
      return;
    }
    this.duration = t[t.length - 1];
    const stride = Math.max(1, Math.ceil(t.length / MAX_POINTS));
    const pick = (a) => a.filter((_, i) => i % stride === 0 || i === a.length - 1);
    const tt = pick(t);
    this.container.append(this.legend(series));
    const row = el('div', { class: 'plot-row' });
    this.container.append(row);
    for (const s of series) {
      const box = el('div', { class: 'plot', dataset: { plot: s.key } });
      row.append(box);
      const plot = new uPlot(this.options(s), [tt, ...s.lines.map((l) => pick(l.values))], box);
      plot.over.addEventListener('click', (e) => {
        const rect = plot.over.getBoundingClientRect();
        this.onSeek?.(plot.posToVal(e.clientX - rect.left, 'x'));
      });
      plot.over.addEventListener('wheel', (e) => this.zoom(plot, e), { passive: false });
      plot.over.addEventListener('dblclick', () => this.setWindow(null));
      this.plots.push(plot);
    }
  }

  /// One line for every plot: the joints' colours, the dashed limits, the other lines.
  legend(series) {
    const box = el('div', { class: 'plot-legend' });
    const seen = new Set();
    for (const s of series) {
      for (const l of s.lines) {
        if (seen.has(l.label)) continue;
        seen.add(l.label);
        box.append(
          el('span', { class: 'key' }, el('i', { style: `background:${l.color}` }), l.label),
        );
      }
    }
    box.append(el('span', { class: 'key limit', text: '- - limit' }));
    box.append(el('span', { class: 'hint', text: 'wheel: zoom · double click: all' }));
    return box;
  }

  options(s) {
    const self = this;
    const limits = s.limits ?? [];
    const scales = {
      x: { time: false, range: (u, min, max) => self.window ?? [min, max] },
      y: {
        range: (u, min, max) => {
          let lo = min,
            hi = max;
          if (s.includeLimits)
            for (const l of limits) ((lo = Math.min(lo, l.value)), (hi = Math.max(hi, l.value)));
          if (s.fixedRange) [lo, hi] = s.fixedRange;
          const pad = (hi - lo) * 0.06 || 1;
          return [lo - pad, hi + pad];
        },
      },
    };
    if (s.scale2) scales.g = { range: s.scale2.range };
    const stepped = s.stepped ? uPlot.paths.stepped({ align: 1 }) : undefined;
    const axes = [{ size: 26 }, { size: 46 }];
    if (s.scale2) axes.push({ scale: 'g', side: 1, size: 30, grid: { show: false } });
    return {
      title: `${s.title} [${s.unit}]`,
      width: this.plotWidth(),
      height: HEIGHT,
      scales,
      legend: { show: false },
      cursor: { drag: { x: false, y: false } },
      series: [
        {},
        ...s.lines.map((l) => ({
          label: l.label,
          stroke: l.color,
          width: 1.25,
          scale: l.scale ?? 'y',
          paths: l.scale ? uPlot.paths.stepped({ align: 1 }) : stepped,
        })),
      ],
      axes,
      hooks: {
        draw: [
          (u) => {
            const ctx = u.ctx;
            ctx.save();
            ctx.setLineDash([5, 4]);
            ctx.lineWidth = 1;
            for (const l of limits) {
              const y = u.valToPos(l.value, 'y', true);
              if (y < u.bbox.top || y > u.bbox.top + u.bbox.height) continue;
              ctx.strokeStyle = l.color;
              ctx.beginPath();
              ctx.moveTo(u.bbox.left, y);
              ctx.lineTo(u.bbox.left + u.bbox.width, y);
              ctx.stroke();
            }
            ctx.setLineDash([]);
            const x = u.valToPos(self.time, 'x', true);
            ctx.strokeStyle = '#d6336c';
            ctx.lineWidth = 2;
            ctx.beginPath();
            ctx.moveTo(x, u.bbox.top);
            ctx.lineTo(x, u.bbox.top + u.bbox.height);
            ctx.stroke();
            ctx.restore();
          },
        ],
      },
    };
  }

  /// The wheel zooms the time axis of every plot about the time under the cursor.
  zoom(plot, e) {
    e.preventDefault();
    const rect = plot.over.getBoundingClientRect();
    const at = plot.posToVal(e.clientX - rect.left, 'x');
    const [t0, t1] = this.window ?? [0, this.duration];
    const factor = e.deltaY < 0 ? 1 / WHEEL_ZOOM : WHEEL_ZOOM;
    let a = at - (at - t0) * factor,
      b = at + (t1 - at) * factor;
    if (b - a >= this.duration) return this.setWindow(null);
    if (a < 0) ((b -= a), (a = 0));
    if (b > this.duration) ((a -= b - this.duration), (b = this.duration));
    this.setWindow([Math.max(0, a), b]);
  }

  setWindow(window) {
    this.window = window;
    for (const p of this.plots) p.setScale('x', { min: 0, max: this.duration ?? 1 });
  }

  /// The shown plots belong to a document that no longer plans (or planned again: false).
  setStale(stale) {
    this.container.classList.toggle('stale', stale);
  }

  plotWidth() {
    const w = this.container.clientWidth || 900;
    const n = this.plots.length || 4;
    const columns = w >= 900 ? Math.min(4, n) : w >= 440 ? Math.min(2, n) : 1;
    return Math.max(200, Math.floor(w / columns) - 6);
  }

  resize() {
    for (const p of this.plots) p.setSize({ width: this.plotWidth(), height: HEIGHT });
  }

  setTime(t) {
    this.time = t;
    for (const p of this.plots) p.redraw(false, false);
  }
}
