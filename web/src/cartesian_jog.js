// Cartesian jog, as on a teach pendant: ±X/Y/Z and ±Rx/Ry/Rz buttons (data-jog="+x" ...) move
// the TCP (the task's tool tip) one step along or about an axis of the base or the tool frame
// (select[data-jog-frame]); the step is input[data-jog-step] [mm] and
// input[data-jog-step-angle] [deg]. The server solves the step on the arm's IK branch
// (POST /api/jog) and stops at a limit or a singularity with a message, the arm left where it
// was. Holding a button repeats the step once the previous one is answered.
// #jog-status: data-state 'moving' while a step is asked, then 'moved' or 'stopped'; data-count
// counts the answers shown, data-moved those that moved the arm.
import { api } from './api.js';
import { RAD } from './kinematics.js';
import { $, $$ } from './ui.js';

// Holding a button: the first repeat this long after the press, then one step per answer
// plus this pause (what a pendant does: a held key moves on, a click moves one step).
const REPEAT_FIRST_MS = 400;
const REPEAT_NEXT_MS = 60;

export class CartesianJog {
  /// getJoints(): q [rad]; frames(): {robot, tool, base} of the task as the page shows it (the
  /// names and 4x4 row matrices /api/jog takes); onMoved(q): the arm reached q.
  constructor({ getJoints, frames, onMoved }) {
    this.getJoints = getJoints;
    this.frames = frames;
    this.onMoved = onMoved;
    this.status = $('#jog-status');
    this.count = 0;
    this.held = null; // the axis whose button is held
    this.timer = null;
    for (const button of $$('button[data-jog]')) {
      const axis = button.dataset.jog;
      button.addEventListener('pointerdown', (e) => {
        if (e.button !== 0) return;
        this.hold(axis);
      });
      for (const end of ['pointerup', 'pointerleave', 'pointercancel'])
        button.addEventListener(end, () => this.release(axis));
      // The keyboard's click (detail 0): one step; a mouse click already stepped on pointerdown.
      button.addEventListener('click', (e) => {
        if (e.detail === 0) this.step(axis);
      });
    }
  }

  hold(axis) {
    this.release(this.held);
    this.held = axis;
    this.step(axis).then(() => this.repeat(axis, REPEAT_FIRST_MS));
  }

  release(axis) {
    if (axis === null || this.held !== axis) return;
    this.held = null;
    clearTimeout(this.timer);
  }

  repeat(axis, delay) {
    if (this.held !== axis) return;
    this.timer = setTimeout(async () => {
      if (this.held !== axis) return;
      const moved = await this.step(axis);
      if (!moved) this.held = null; // a stop ends the hold
      this.repeat(axis, REPEAT_NEXT_MS);
    }, delay);
  }

  /// The step of the fields, in SI units: m for x, y, z; rad for rx, ry, rz.
  stepOf(axis) {
    const rotation = axis.includes('r');
    const field = rotation ? 'input[data-jog-step-angle]' : 'input[data-jog-step]';
    const value = Number($(field).value);
    return rotation ? value * RAD : value / 1000;
  }

  /// One step; resolves to whether the arm moved.
  async step(axis) {
    if (this.busy) return false;
    const step = this.stepOf(axis);
    const status = this.status;
    if (!(step > 0)) {
      this.show('stopped', `jog: the ${axis.includes('r') ? 'angle' : 'step'} must be > 0`);
      return false;
    }
    this.busy = true;
    status.dataset.state = 'moving';
    try {
      const { robot, tool, base } = this.frames();
      const answer = await api('/api/jog', {
        q: this.getJoints(),
        axis,
        frame: $('select[data-jog-frame]').value,
        step,
        robot,
        tool: { matrix: tool },
        base: { matrix: base },
      });
      if (answer.moved) {
        this.onMoved(answer.q);
        this.show('moved', `${axis}: branch ${answer.branch}`);
        return true;
      }
      this.show('stopped', answer.message);
      return false;
    } catch (e) {
      this.show('stopped', `jog: ${e.message}`);
      return false;
    } finally {
      this.busy = false;
    }
  }

  show(state, text) {
    const status = this.status;
    status.textContent = text;
    status.className = state === 'stopped' ? 'bad' : '';
    status.dataset.state = state;
    status.dataset.count = String(++this.count);
    if (state === 'moved') status.dataset.moved = String((this.moved = (this.moved ?? 0) + 1));
  }
}
