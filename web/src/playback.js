// Playback of a plan: play/pause, speed, scrub, step, loop. Interpolates the joint samples,
// tracks the stage, and shows the gripper and the objects as the plan's gripper timeline has
// them (an object rides in the gripper between the grip that attaches it and its release).
// Animation frames run only while playing.
import { linkFrames, matrixFromRows } from './kinematics.js';
import { $, fmt } from './ui.js';

const STEP_S = 0.05;

export class Playback {
  constructor({ onFrame }) {
    this.onFrame = onFrame;
    this.plan = null;
    this.time = 0;
    this.playing = false;
    this.attached = true; // false while the user jogs: the arm is not at the plan's pose
    this.play = $('#play');
    this.scrub = $('#scrub');
    this.speed = $('#speed');
    this.loop = $('#loop');
    this.label = $('#time');
    this.play.addEventListener('click', () => this.toggle());
    $('#step-back').addEventListener('click', () => this.step(-1));
    $('#step-fwd').addEventListener('click', () => this.step(1));
    this.scrub.addEventListener('input', () => {
      this.pause();
      this.seek((Number(this.scrub.value) / 1000) * this.duration());
    });
    document.addEventListener('keydown', (e) => {
      if (e.code === 'Space' && e.target === document.body) {
        e.preventDefault();
        this.toggle();
      }
    });
    this.updateControls();
  }

  duration() {
    return this.plan?.duration ?? 0;
  }

  setPlan(plan) {
    this.plan = plan;
    this.robot = plan.robot;
    this.buildObjectTimeline();
    this.time = Math.min(this.time, this.duration());
    // A replan while the user jogs or solves IK leaves the arm where the user put it.
    if (this.attached) this.emit();
    else this.updateControls();
  }

  /// The server's gripper timeline (docs/planning.md): per gripper event when it moves, how far
  /// closed it is before and after, what is held afterwards with which grasp X_TO, and where a
  /// released object stays. The page applies no attach rule of its own: it only interpolates.
  buildObjectTimeline() {
    this.gripperTimeline = (this.plan.answer?.gripper_timeline ?? []).map((a) => ({
      start: a.start_s,
      end: a.end_s,
      closedStart: a.closed_start,
      closedEnd: a.closed_end,
      held: a.held,
      grasp: a.grasp ? matrixFromRows(a.grasp.matrix) : null,
      released: a.released,
      releasedPose: a.released ? matrixFromRows(a.pose.matrix) : null,
      object: a.attached ?? a.released ?? a.object, // whose width the fingers close to
    }));
  }

  /// The index of the last gripper event done by t (-1 before the first).
  lastDoneAt(t) {
    const timeline = this.gripperTimeline;
    let i = -1;
    while (i + 1 < timeline.length && timeline[i + 1].end <= t + 1e-12) i++;
    return i;
  }

  indexAt(t) {
    const ts = this.plan.t;
    let lo = 0,
      hi = ts.length - 1;
    if (t <= ts[0]) return [0, 0];
    if (t >= ts[hi]) return [hi, 0];
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (ts[mid] <= t) lo = mid;
      else hi = mid;
    }
    return [lo, (t - ts[lo]) / (ts[lo + 1] - ts[lo] || 1)];
  }

  qAt(t) {
    const [i, f] = this.indexAt(t);
    const q = this.plan.q;
    if (f === 0 || i + 1 >= this.plan.t.length) return q[i].slice();
    return q[i].map((v, j) => v + (q[i + 1][j] - v) * f);
  }

  stageAt(t) {
    const stages = this.plan.stages;
    for (let i = 0; i < stages.length; i++) {
      if (t < stages[i].t1 || i === stages.length - 1)
        return t >= stages[i].t0 - 1e-12 ? i : Math.max(0, i - 1);
    }
    return -1;
  }

  frameAt(t) {
    const q = this.qAt(t);
    const stageIndex = this.stageAt(t);
    const X_WT = linkFrames(this.robot, q).tcp;
    const timeline = this.gripperTimeline;
    const done = this.lastDoneAt(t);
    // Objects: where the task puts them, then where each release left them; the held one at
    // TCP * X_TO.
    const resting = new Map(this.plan.objects.map((o) => [o.name, o.matrix]));
    for (let i = 0; i <= done; i++) {
      if (timeline[i].released) resting.set(timeline[i].released, timeline[i].releasedPose);
    }
    const last = done >= 0 ? timeline[done] : null;
    const held = last?.grasp ? last.held : null;
    const objects = [...resting].map(([name, matrix]) =>
      name === held
        ? { name, matrix: X_WT.clone().multiply(last.grasp), held: true }
        : { name, matrix: matrix.clone(), held: false },
    );
    // Gripper: how far closed after the last event, linear while the next one moves.
    let closed = last ? last.closedEnd : 0;
    let widthOf = held;
    const next = timeline[done + 1];
    if (next && t >= next.start - 1e-12 && next.end > next.start) {
      const f = Math.min(1, Math.max(0, (t - next.start) / (next.end - next.start)));
      closed = next.closedStart + (next.closedEnd - next.closedStart) * f;
      widthOf = next.object ?? held;
    }
    const size = this.plan.objects.find((o) => o.name === widthOf)?.size;
    const width = size ? size[1] : 0.03;
    const contacts = this.contactsAt(t);
    return {
      t,
      q,
      stage: stageIndex,
      gripperOpen: 1 - closed,
      gripperWidth: width,
      objects,
      contacts,
    };
  }

  /// The plan's collisions in contact at t (from the first to the last contact found, half a
  /// sample either side so that a contact of one sample shows): {parts, obstacles} (Sets).
  contactsAt(t) {
    const parts = new Set();
    const obstacles = new Set();
    const n = this.plan.t.length;
    const pad = n > 1 ? (0.5 * this.duration()) / (n - 1) : 0;
    for (const c of this.plan.collisions ?? []) {
      if (t < c.from - pad || t > c.to + pad) continue;
      parts.add(c.part);
      obstacles.add(c.obstacle);
    }
    return { parts, obstacles };
  }

  emit() {
    if (!this.plan) {
      this.updateControls();
      return;
    }
    this.onFrame(this.frameAt(this.time));
    this.updateControls();
  }

  updateControls() {
    const d = this.duration();
    this.play.textContent = this.playing ? '❚❚ pause' : '▶ play';
    this.play.classList.toggle('active', this.playing);
    if (document.activeElement !== this.scrub)
      this.scrub.value = String(d > 0 ? Math.round((this.time / d) * 1000) : 0);
    this.label.textContent = `${fmt(this.time, 3)} / ${fmt(d, 3)} s`;
    this.label.dataset.time = String(this.time);
    this.label.dataset.duration = String(d);
    this.label.dataset.atEnd = String(d > 0 && this.time >= d);
  }

  seek(t) {
    if (!this.plan) return;
    this.time = Math.min(this.duration(), Math.max(0, t));
    this.attached = true;
    this.emit();
  }

  step(direction) {
    this.pause();
    if (!this.plan) return;
    this.seek(this.time + direction * STEP_S);
  }

  /// The user moved the arm by hand: playback pauses and shows the plan again on the next seek.
  detach() {
    this.pause();
    this.attached = false;
  }

  toggle() {
    if (this.playing) this.pause();
    else this.start();
  }

  start() {
    if (!this.plan || this.duration() <= 0) return;
    if (this.time >= this.duration()) this.time = 0;
    this.playing = true;
    this.attached = true;
    this.last = performance.now();
    const tick = (now) => {
      if (!this.playing) return;
      const dt = Math.min(0.1, (now - this.last) / 1000) * Number(this.speed.value);
      this.last = now;
      let t = this.time + dt;
      if (t >= this.duration()) {
        if (this.loop.checked) t = 0;
        else {
          t = this.duration();
          this.playing = false;
        }
      }
      this.time = t;
      this.emit();
      if (this.playing) requestAnimationFrame(tick);
    };
    this.updateControls();
    requestAnimationFrame(tick);
  }

  pause() {
    if (!this.playing) return;
    this.playing = false;
    this.updateControls();
  }
}
