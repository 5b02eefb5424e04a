// The timeline under the playback slider: the plan's stages as coloured bands with their
// names, and marks for the gripper's events (the plan), the point of least manipulability, the
// plan's collisions, and the simulation's warnings and violations; a click on a band or a mark seeks there. The
// current stage's name is shown over the 3D view (#stage-name).
// Marks: button.mark[data-kind=gripper|singularity|collision|warning|violation][data-t] (t in
// s); collision: the plan's collisions at their deepest point.
import { $, el, fmt } from './ui.js';

// Stage kinds' colours (a band of every other stage a shade lighter, so neighbours differ).
const STAGE_COLORS = {
  ptp: '#a5d8ff',
  lin: '#b2f2bb',
  grip: '#ffd8a8',
  release: '#ffd8a8',
  wait: '#e9ecef',
};
const FALLBACK = '#d0bfff';

export class Timeline {
  constructor({ seek }) {
    this.seek = seek;
    this.box = $('#timeline');
    this.stageName = $('#stage-name');
    this.plan = null;
    this.run = null;
  }

  setPlan(plan) {
    this.plan = plan;
    this.run = null; // a new plan: the last run's events belong to another
    this.draw();
  }

  /// The simulation's events (warnings, violations) as marks.
  setRun(run) {
    this.run = run;
    this.draw();
  }

  marks() {
    const plan = this.plan;
    const marks = [];
    for (const e of plan.answer?.gripper_events ?? [])
      marks.push({
        kind: 'gripper',
        t: e.start_s,
        text: `${e.event}${e.object ? ` ${e.object}` : ''} ${fmt(e.start_s, 3)} s`,
      });
    const a = plan.answer ?? {};
    if (Number.isFinite(a.min_manipulability_t) && Number.isFinite(a.min_manipulability))
      marks.push({
        kind: 'singularity',
        t: a.min_manipulability_t,
        text: `least manipulability ${a.min_manipulability.toExponential(2)} m³ at ${fmt(a.min_manipulability_t, 3)} s`,
      });
    for (const c of plan.collisions ?? [])
      marks.push({
        kind: 'collision',
        t: c.t_s,
        text: `collision ${fmt(c.t_s, 3)} s: ${c.part} hits ${c.obstacle} (${fmt(c.depth_m * 1000, 1)} mm)`,
      });
    for (const e of this.run?.events ?? []) {
      if (e.event !== 'warning' && e.event !== 'violation') continue;
      marks.push({ kind: e.event, t: e.t, text: `${e.event} ${fmt(e.t, 3)} s: ${e.message}` });
    }
    return marks;
  }

  draw() {
    const box = this.box;
    box.textContent = '';
    const plan = this.plan;
    const d = plan?.duration;
    if (!(d > 0)) return;
    const at = (t) => `${Math.min(100, Math.max(0, (t / d) * 100))}%`;
    plan.stages.forEach((s, i) => {
      const color = STAGE_COLORS[s.kind] ?? FALLBACK;
      box.append(
        el(
          'div',
          {
            class: `band ${i % 2 ? 'odd' : ''}`,
            style: `left:${at(s.t0)};width:${((s.t1 - s.t0) / d) * 100}%;background:${color}`,
            title: `${s.name} ${fmt(s.t0, 2)}–${fmt(s.t1, 2)} s`,
            dataset: { stage: String(i) },
            onclick: () => this.seek(s.t0),
          },
          el('span', { text: s.name }),
        ),
      );
    });
    for (const m of this.marks()) {
      box.append(
        el('button', {
          class: `mark ${m.kind}`,
          style: `left:${at(m.t)}`,
          title: m.text,
          'aria-label': m.text,
          dataset: { kind: m.kind, t: String(m.t) },
          onclick: (e) => {
            e.stopPropagation();
            this.seek(m.t);
          },
        }),
      );
    }
  }

  /// The current stage (index into the plan's stages), its name over the 3D view.
  setStage(index) {
    const s = this.plan?.stages?.[index];
    this.stageName.textContent = s ? s.name : '';
    this.stageName.hidden = !s;
    this.stageName.dataset.stage = s ? String(index) : '';
    for (const b of this.box.querySelectorAll('.band.current')) b.classList.remove('current');
    this.box.querySelector(`.band[data-stage="${index}"]`)?.classList.add('current');
  }
}
