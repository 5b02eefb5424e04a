// Playback of a plan: play/pause, speed, scrub, step, loop. Interpolates the joint samples,
// tracks the stage, the gripper and the objects (an object rides in the gripper between its
// grip and its release). Animation frames run only while playing.
import * as THREE from 'three';
import { linkFrames } from './kinematics.js';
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
      if (e.code === 'Space' && e.target === document.body) { e.preventDefault(); this.toggle(); }
    });
    this.updateControls();
  }

  duration() { return this.plan?.duration ?? 0; }

  setPlan(plan) {
    this.plan = plan;
    this.robot = plan.robot;
    this.buildObjectTimeline();
    this.time = Math.min(this.time, this.duration());
    // A replan while the user jogs or solves IK leaves the arm where the user put it.
    if (this.attached) this.emit();
    else this.updateControls();
  }

  /// Object poses over time: every object starts where the task puts it; at the end of a grip
  /// it is fixed to the TCP; at the start of a release it stays where it is.
  buildObjectTimeline() {
    const plan = this.plan;
    this.objectEvents = [];
    const poses = new Map(plan.objects.map((o) => [o.name, o.matrix.clone()]));
    const held = new Map(); // object -> X_TG
    const events = [];
    for (const s of plan.stages) {
      if (s.kind === 'grip') events.push({ t: s.t1, kind: 'grip', object: s.object, stage: s });
      if (s.kind === 'release') events.push({ t: s.t0, kind: 'release', object: s.object, stage: s });
    }
    events.sort((a, b) => a.t - b.t);
    for (const ev of events) {
      const X_WT = this.tcpAt(ev.t);
      if (ev.kind === 'grip') {
        // The object nearest to the TCP when the gripper closes (or the named one).
        let name = ev.object;
        if (!name || !poses.has(name)) {
          let best = Infinity;
          const p = new THREE.Vector3().setFromMatrixPosition(X_WT);
          for (const [n, X] of poses) {
            const d = p.distanceTo(new THREE.Vector3().setFromMatrixPosition(X));
            if (d < best && !held.has(n)) { best = d; name = n; }
          }
        }
        if (!name) continue;
        const X_TG = X_WT.clone().invert().multiply(poses.get(name));
        held.set(name, X_TG);
        this.objectEvents.push({ t: ev.t, kind: 'grip', object: name, X_TG });
      } else {
        const names = ev.object && held.has(ev.object) ? [ev.object] : [...held.keys()];
        for (const name of names) {
          const X = X_WT.clone().multiply(held.get(name));
          poses.set(name, X);
          held.delete(name);
          this.objectEvents.push({ t: ev.t, kind: 'release', object: name, X_WG: X });
        }
      }
    }
  }

  indexAt(t) {
    const ts = this.plan.t;
    let lo = 0, hi = ts.length - 1;
    if (t <= ts[0]) return [0, 0];
    if (t >= ts[hi]) return [hi, 0];
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (ts[mid] <= t) lo = mid; else hi = mid;
    }
    return [lo, (t - ts[lo]) / (ts[lo + 1] - ts[lo] || 1)];
  }

  qAt(t) {
    const [i, f] = this.indexAt(t);
    const q = this.plan.q;
    if (f === 0 || i + 1 >= this.plan.t.length) return q[i].slice();
    return q[i].map((v, j) => v + (q[i + 1][j] - v) * f);
  }

  tcpAt(t) { return linkFrames(this.robot, this.qAt(t)).tcp; }

  stageAt(t) {
    const stages = this.plan.stages;
    for (let i = 0; i < stages.length; i++) {
      if (t < stages[i].t1 || i === stages.length - 1) return t >= stages[i].t0 - 1e-12 ? i : Math.max(0, i - 1);
    }
    return -1;
  }

  frameAt(t) {
    const q = this.qAt(t);
    const stageIndex = this.stageAt(t);
    const X_WT = linkFrames(this.robot, q).tcp;
    // Gripper: closing during a grip stage, opening during a release stage.
    let open = 1;
    let width = 0.03;
    const poses = new Map(this.plan.objects.map((o) => [o.name, { matrix: o.matrix.clone(), held: false }]));
    for (const ev of this.objectEvents) {
      if (ev.t > t + 1e-12) break;
      if (ev.kind === 'grip') poses.get(ev.object).X_TG = ev.X_TG;
      else { const p = poses.get(ev.object); p.matrix = ev.X_WG.clone(); delete p.X_TG; }
    }
    const objects = [];
    for (const [name, p] of poses) {
      if (p.X_TG) {
        p.matrix = X_WT.clone().multiply(p.X_TG);
        p.held = true;
        const size = this.plan.objects.find((o) => o.name === name)?.size;
        if (size) width = size[1];
      }
      objects.push({ name, matrix: p.matrix, held: p.held });
    }
    let gripped = false;
    for (const ev of this.objectEvents) if (ev.t <= t + 1e-12) gripped = ev.kind === 'grip';
    open = gripped ? 0 : 1;
    const stage = this.plan.stages[stageIndex];
    if (stage && (stage.kind === 'grip' || stage.kind === 'release') && stage.t1 > stage.t0) {
      const f = Math.min(1, Math.max(0, (t - stage.t0) / (stage.t1 - stage.t0)));
      open = stage.kind === 'grip' ? 1 - f : f;
      const name = stage.object ?? this.objectEvents.find((e) => e.t >= stage.t0 - 1e-9)?.object;
      const size = this.plan.objects.find((o) => o.name === name)?.size;
      if (size) width = size[1];
    }
    return { t, q, stage: stageIndex, gripperOpen: open, gripperWidth: width, objects };
  }

  emit() {
    if (!this.plan) { this.updateControls(); return; }
    this.onFrame(this.frameAt(this.time));
    this.updateControls();
  }

  updateControls() {
    const d = this.duration();
    this.play.textContent = this.playing ? '❚❚ pause' : '▶ play';
    this.play.classList.toggle('active', this.playing);
    if (document.activeElement !== this.scrub) this.scrub.value = String(d > 0 ? Math.round((this.time / d) * 1000) : 0);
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

  toggle() { if (this.playing) this.pause(); else this.start(); }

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
        else { t = this.duration(); this.playing = false; }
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
