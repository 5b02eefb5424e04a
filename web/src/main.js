// The pickplace studio: wires the 3D view, the jog and IK panels, the DH table, the program
// form, playback and plots together. State lives in `state`; every change calls one of the
// update functions, which redraw only what changed.
import './style.css';
import { api } from './api.js';
import { StudioScene } from './scene.js';
import { linkFrames, rpyFromMatrix, matrixFromXyzRpy, DEG, RAD } from './kinematics.js';
import { Plots } from './plots.js';
import { Program } from './program.js';
import { Playback } from './playback.js';
import { CartesianJog } from './cartesian_jog.js';
import { Timeline } from './timeline.js';
import { Targets } from './targets.js';
import { ReachView } from './reach.js';
import { ObstacleView } from './obstacles.js';
import { $, $$, el, showBanner, clearBanner, setStatus, fmt } from './ui.js';

window.studioStarted = true;

const state = {
  robot: null,
  q: [0, 0, 0, 0, 0, 0], // rad
  kin: null,
  target: null, // THREE.Matrix4 of the Cartesian target
  ik: null, // last /api/ik answer
};

// Errors anywhere end up in the banner, never in a blank page.
window.addEventListener('unhandledrejection', (e) => {
  showBanner(`Error: ${e.reason?.message ?? e.reason}`);
});

let scene;
let plots;
let program;
let playback;
let timeline;
let targets = null;
let reach = null;
let obstacles = null;

/// The path, plots and timeline on screen belong to the last plan, not to the document as
/// edited (its last edit did not plan): marked as stale until it plans again.
function setStale(stale) {
  scene?.setPathStale(stale);
  plots.setStale(stale);
  $('#stale-note').hidden = !stale;
  $('#view-pane').dataset.stale = String(stale);
}

async function start() {
  try {
    scene = new StudioScene($('#view'));
  } catch (e) {
    showBanner(
      `The 3D view cannot start (WebGL unavailable?): ${e.message}. The panels still work.`,
    );
    scene = null;
  }
  const robot = await api('/api/robot');
  setRobot(robot);
  $('#home').addEventListener('click', () => {
    playback?.detach();
    setJoints(state.robot.home);
  });
  $('#zero').addEventListener('click', () => {
    playback?.detach();
    setJoints([0, 0, 0, 0, 0, 0]);
  });
  buildTarget();
  bindViewTools();
  new CartesianJog({
    getJoints: () => state.q.slice(),
    frames: taskFrames,
    onMoved: (q) => {
      playback?.detach();
      setJoints(q);
    },
  });

  plots = new Plots($('#plots'), (t) => playback.seek(t));
  timeline = new Timeline({ seek: (t) => playback.seek(t) });
  playback = new Playback({
    onFrame: (frame) => {
      setJoints(frame.q, { fromPlayback: true });
      scene?.setGripper(frame.gripperOpen, frame.gripperWidth);
      for (const o of frame.objects) scene?.setObjectPose(o.name, o.matrix, o.held);
      scene?.setContacts(frame.contacts.parts);
      obstacles?.setContacts(frame.contacts.obstacles);
      plots.setTime(frame.t);
      program.highlightStage(frame.stage);
      timeline.setStage(frame.stage);
    },
  });
  program = new Program({
    robot,
    onPlanned: (plan) => {
      if (
        plan.robot.name !== state.robot.name ||
        JSON.stringify(plan.robot.tool.matrix) !== JSON.stringify(state.robot.tool.matrix)
      ) {
        setRobot(plan.robot); // the task's robot and tool
        setJoints(plan.q[0] ?? plan.robot.home);
      }
      scene?.setScene(plan.tableZ, plan.objects);
      obstacles?.set(plan.obstacles);
      scene?.setPath(plan.path);
      targets?.setPlan(plan);
      reach?.setSingularity(plan);
      updateReach();
      plots.setData(plan.t, plan.plotSeries);
      setStale(false);
      timeline.setPlan(plan);
      playback.setPlan(plan);
    },
    onStale: () => setStale(true),
    onRun: (run) => timeline.setRun(run),
    onSceneOnly: (tableZ, objects, cell) => {
      scene?.setScene(tableZ, objects);
      obstacles?.set(cell);
      targets?.labelObjects(objects);
    },
    getTcp: () => state.kin.tcp.clone(),
    getJoints: () => state.q.slice(),
    seek: (t) => playback.seek(t),
  });
  if (scene) targets = new Targets({ scene, document: program.document });
  if (scene) reach = new ReachView(scene);
  if (scene) obstacles = new ObstacleView(scene);
  setJoints(robot.home);
  await program.init();
  setStatus('ready');
  window.studio.ready = true;
}

// ---------------------------------------------------------------- jog and TCP readout

function setRobot(robot) {
  state.robot = robot;
  $('#robot-name').textContent = `robot ${robot.name} (${robot.convention} DH)`;
  scene?.setRobot(robot);
  buildJog(robot);
  buildDhTable(robot);
}

function buildJog(robot) {
  const box = $('#jog');
  box.textContent = '';
  robot.joints.forEach((j, i) => {
    const min = j.min * DEG,
      max = j.max * DEG;
    const slider = el('input', {
      type: 'range',
      min: fmt(min, 1),
      max: fmt(max, 1),
      step: '0.1',
      value: '0',
      dataset: { joint: String(i + 1) },
      'aria-label': `joint ${i + 1} [deg]`,
    });
    const number = el('input', {
      type: 'number',
      min: fmt(min, 1),
      max: fmt(max, 1),
      step: '0.1',
      value: '0',
      dataset: { jointNumber: String(i + 1) },
      'aria-label': `joint ${i + 1} value [deg]`,
    });
    slider.addEventListener('input', () => jogJoint(i, Number(slider.value)));
    number.addEventListener('change', () => {
      let v = Number(number.value);
      if (!Number.isFinite(v)) v = state.q[i] * DEG;
      jogJoint(i, Math.min(max, Math.max(min, v)));
    });
    box.append(
      el(
        'div',
        { class: 'jog-row', dataset: { row: String(i + 1) } },
        el('label', {
          text: j.name && j.name !== `j${i + 1}` ? `J${i + 1} ${j.name}` : `J${i + 1}`,
        }),
        slider,
        number,
        el('div', {
          class: 'limits',
          text: `${fmt(min, 1)} … ${fmt(max, 1)} deg, ≤ ${fmt(j.max_velocity * DEG, 0)} deg/s`,
        }),
      ),
    );
  });
}

function jogJoint(i, degrees) {
  const q = state.q.slice();
  q[i] = degrees * RAD;
  playback?.detach();
  setJoints(q);
}

/// Shows the arm at q [rad]: view, sliders, readout, DH table.
function setJoints(q, { fromPlayback = false } = {}) {
  state.q = q.slice();
  state.kin = linkFrames(state.robot, state.q);
  scene?.setArm(state.kin);
  // Red marks a contact of the plan at the playback time: the arm moved by hand has none.
  if (!fromPlayback) {
    scene?.setContacts([]);
    obstacles?.setContacts(new Set());
  }
  state.robot.joints.forEach((j, i) => {
    const deg = state.q[i] * DEG;
    const slider = $(`input[data-joint="${i + 1}"]`);
    const number = $(`input[data-joint-number="${i + 1}"]`);
    if (document.activeElement !== slider) slider.value = fmt(deg, 1);
    if (document.activeElement !== number || fromPlayback) number.value = fmt(deg, 2);
    slider
      .closest('.jog-row')
      .classList.toggle('outside', state.q[i] < j.min - 1e-9 || state.q[i] > j.max + 1e-9);
  });
  updateReadout();
  updateDhTable();
}

function updateReadout() {
  const X = state.kin.tcp;
  const e = X.elements;
  const rpy = rpyFromMatrix(X);
  const rows = [
    ['x', e[12] * 1000, 'mm'],
    ['y', e[13] * 1000, 'mm'],
    ['z', e[14] * 1000, 'mm'],
    ['roll', rpy.roll * DEG, 'deg'],
    ['pitch', rpy.pitch * DEG, 'deg'],
    ['yaw', rpy.yaw * DEG, 'deg'],
  ];
  const table = $('#tcp');
  table.textContent = '';
  table.append(el('caption', { text: 'TCP in the world' }));
  for (let r = 0; r < 3; r++) {
    const a = rows[r],
      b = rows[r + 3];
    table.append(
      el(
        'tr',
        {},
        el('td', { text: a[0] }),
        el('td', { class: 'v', dataset: { k: a[0] }, text: fmt(a[1], 3) }),
        el('td', { text: a[2] }),
        el('td', { text: b[0] }),
        el('td', { class: 'v', dataset: { k: b[0] }, text: fmt(b[1], 3) }),
        el('td', { text: b[2] }),
      ),
    );
  }
}

/// The robot, tool and base (4x4 rows, m) of the task as the page draws it: every IK and jog
/// request solves for the task's TCP, as the planner does.
function taskFrames() {
  return {
    robot: state.robot.name,
    tool: state.robot.tool.matrix,
    base: state.robot.base.matrix,
  };
}

// ---------------------------------------------------------------- DH table (the report's figure 1)

function buildDhTable(robot) {
  const modified = robot.convention === 'modified';
  const head = modified
    ? [
        'i',
        'α<sub>i−1</sub> [deg]',
        'a<sub>i−1</sub> [mm]',
        'd<sub>i</sub> [mm]',
        'θ<sub>i</sub> = q<sub>i</sub> + offset [deg]',
        'offset [deg]',
        'min',
        'max',
      ]
    : [
        'i',
        'α<sub>i</sub> [deg]',
        'a<sub>i</sub> [mm]',
        'd<sub>i</sub> [mm]',
        'θ<sub>i</sub> = q<sub>i</sub> + offset [deg]',
        'offset [deg]',
        'min',
        'max',
      ];
  const table = el('table', {});
  const tr = el('tr');
  for (const h of head) {
    const th = el('th');
    th.innerHTML = h;
    tr.append(th);
  }
  table.append(el('thead', {}, tr));
  const body = el('tbody');
  robot.joints.forEach((j, i) => {
    body.append(
      el(
        'tr',
        {},
        el('td', { text: `${i + 1} ${j.name}` }),
        el('td', { text: fmt(j.alpha * DEG, 2) }),
        el('td', { text: fmt(j.a * 1000, 2) }),
        el('td', { text: fmt(j.d * 1000, 2) }),
        el('td', { class: 'theta', dataset: { theta: String(i + 1) } }),
        el('td', { text: fmt(j.offset * DEG, 2) }),
        el('td', { text: fmt(j.min * DEG, 1) }),
        el('td', { text: fmt(j.max * DEG, 1) }),
      ),
    );
  });
  table.append(body);
  table.append(
    el('caption', {
      text: modified
        ? 'Modified (Craig) DH: row i is RotX(α_{i−1}) TransX(a_{i−1}) RotZ(θ_i) TransZ(d_i). Toggle "DH frames" to see frames {0}…{6}.'
        : 'Standard DH: row i is RotZ(θ_i) TransZ(d_i) TransX(a_i) RotX(α_i). Toggle "DH frames" to see frames {0}…{6}.',
    }),
  );
  $('#dh').textContent = '';
  $('#dh').append(table);
}

function updateDhTable() {
  state.robot.joints.forEach((j, i) => {
    const cell = $(`td[data-theta="${i + 1}"]`);
    if (cell) cell.textContent = fmt((state.q[i] + j.offset) * DEG, 2);
  });
}

// ---------------------------------------------------------------- Cartesian target and IK

const TARGET_KEYS = [
  ['x', 'mm'],
  ['y', 'mm'],
  ['z', 'mm'],
  ['roll', 'deg'],
  ['pitch', 'deg'],
  ['yaw', 'deg'],
];

function buildTarget() {
  const box = $('#target');
  for (const [k, unit] of TARGET_KEYS) {
    const input = el('input', {
      type: 'number',
      step: unit === 'mm' ? '1' : '1',
      dataset: { target: k },
      'aria-label': `target ${k} [${unit}]`,
    });
    input.addEventListener('change', () => {
      targetFromFields();
      solveTarget();
    });
    box.append(el('label', { text: `${k} [${unit}]` }), input);
  }
  $('#solve').addEventListener('click', () => {
    targetFromFields();
    solveTarget();
  });
  $('#target-from-tcp').addEventListener('click', () => {
    setTarget(state.kin.tcp.clone());
    solveTarget();
  });
}

function targetFromFields() {
  const v = Object.fromEntries(
    TARGET_KEYS.map(([k]) => [k, Number($(`input[data-target="${k}"]`).value)]),
  );
  state.target = matrixFromXyzRpy(
    v.x / 1000,
    v.y / 1000,
    v.z / 1000,
    v.roll * RAD,
    v.pitch * RAD,
    v.yaw * RAD,
  );
  scene?.setTarget(state.target, state.ik?.reachable ?? true);
}

/// The reach envelope (if shown) of the robot as the task has it, its section at the IK
/// target's height (or the TCP's without a target).
function updateReach() {
  if (!reach || !$('#show-reach').checked) return reach?.show(false);
  const z = (state.target ?? state.kin.tcp).elements[14];
  reach.show(true, state.robot, z);
}

function setTarget(matrix, { fromGizmo = false } = {}) {
  state.target = matrix;
  updateReach();
  const e = matrix.elements;
  const rpy = rpyFromMatrix(matrix);
  const values = {
    x: e[12] * 1000,
    y: e[13] * 1000,
    z: e[14] * 1000,
    roll: rpy.roll * DEG,
    pitch: rpy.pitch * DEG,
    yaw: rpy.yaw * DEG,
  };
  for (const [k] of TARGET_KEYS)
    $(`input[data-target="${k}"]`).value = fmt(values[k], k.length === 1 ? 1 : 2);
  if (!fromGizmo) scene?.setTarget(matrix, state.ik?.reachable ?? true);
}

// One solve at a time; targets that come meanwhile are solved once it is back, and its answer,
// stale by then, is not shown. #ik-status data-state: 'solving' until the answer to the latest
// target is shown, then 'solved'.
let ikInFlight = false;
let ikPending = false;

async function solveTarget() {
  if (!state.target) return;
  const status = $('#ik-status');
  status.dataset.state = 'solving';
  if (ikInFlight) {
    ikPending = true;
    return;
  }
  ikInFlight = true;
  const e = state.target.elements;
  const rows = [0, 1, 2, 3].map((r) => [0, 1, 2, 3].map((c) => e[c * 4 + r]));
  rows[3] = [0, 0, 0, 1];
  try {
    const { robot, tool, base } = taskFrames();
    const answer = await api('/api/ik', {
      pose: { matrix: rows },
      reference: state.q,
      robot,
      tool: { matrix: tool },
      base: { matrix: base },
    });
    if (ikPending) return; // a newer target waits: it is solved next (finally)
    state.ik = answer;
    scene?.setTargetReachable(answer.reachable);
    const list = $('#ik-solutions');
    list.textContent = '';
    if (answer.reachable) {
      const inside = answer.solutions.filter((s) => s.within_limits).length;
      status.className = 'good';
      status.textContent = `branch ${answer.branch} (${answer.solutions.length} solutions incl. ±360° variants, ${inside} within limits)`;
      playback?.detach();
      setJoints(answer.q);
    } else {
      status.className = 'bad';
      status.textContent = `unreachable: ${answer.message}`;
    }
    // One button per branch: of its 2 pi variants the one nearest to the arm (within limits
    // first); the nearest overall is marked.
    const byBranch = new Map();
    const distance = (s) => s.q.reduce((sum, v, j) => sum + (v - state.q[j]) ** 2, 0);
    answer.solutions.forEach((s, i) => {
      const best = byBranch.get(s.branch);
      const better =
        !best ||
        (s.within_limits && !best.s.within_limits) ||
        (s.within_limits === best.s.within_limits && distance(s) < distance(best.s));
      if (better) byBranch.set(s.branch, { s, i, variants: (best?.variants ?? 0) + 1 });
      else best.variants++;
    });
    for (const { s, i, variants } of byBranch.values()) {
      list.append(
        el('button', {
          class: `${i === answer.nearest ? 'nearest' : ''} ${s.within_limits ? '' : 'outside'}`,
          title:
            s.q.map((v) => fmt(v * DEG, 1)).join(', ') +
            (s.within_limits ? '' : ' (outside the limits)') +
            (variants > 1 ? ` (${variants} variants ±360°)` : ''),
          text: s.branch,
          dataset: { branch: s.branch },
          onclick: () => {
            playback?.detach();
            setJoints(s.q);
          },
        }),
      );
    }
    status.dataset.state = 'solved';
  } catch (err) {
    if (ikPending) return;
    status.className = 'bad';
    status.textContent = err.message;
    status.dataset.state = 'solved';
    scene?.setTargetReachable(false);
  } finally {
    ikInFlight = false;
    if (ikPending) {
      ikPending = false;
      solveTarget();
    }
  }
}

// ---------------------------------------------------------------- view tools

function bindViewTools() {
  for (const b of $$('button[data-view]'))
    b.addEventListener('click', () => scene?.setView(b.dataset.view));
  $('#show-frames').addEventListener('change', (e) => scene?.setFramesVisible(e.target.checked));
  $('#show-labels').addEventListener('change', (e) => {
    scene?.setLabelsVisible(e.target.checked);
    obstacles?.setLabelsVisible(e.target.checked);
  });
  $('#show-path').addEventListener('change', (e) => scene?.setPathVisible(e.target.checked));
  $('#show-reach').addEventListener('change', () => updateReach());
  $('#show-target').addEventListener('change', (e) => {
    if (e.target.checked && !state.target) {
      setTarget(state.kin.tcp.clone());
      solveTarget();
    }
    scene?.setTargetVisible(e.target.checked);
  });
  $('#gizmo-mode').addEventListener('change', (e) => scene?.setGizmoMode(e.target.value));
  if (scene) {
    scene.onTargetMoved = (matrix) => {
      setTarget(matrix, { fromGizmo: true });
      solveTarget();
    };
  }
}

// For tests and the console: the state and a few entry points.
window.studio = {
  state,
  ready: false,
  get renderCount() {
    return scene?.renderCount ?? 0;
  },
  setJoints: (q) => setJoints(q),
  /// World position [m] of an object's grasp frame as drawn, and of the TCP.
  objectPosition: (name) => {
    const m = scene?.objectMeshes?.get(name)?.matrix.elements;
    return m ? [m[12], m[13], m[14]] : null;
  },
  /// Where the world's x, y and z axes point on screen in the current view: [right, up] per
  /// axis, a unit step from the view's centre projected (for the views' definitions).
  screenAxes: () => {
    if (!scene) return null;
    // The camera as setView left it: its world matrix is otherwise brought up to date only by
    // the next render (a frame later).
    scene.camera.updateMatrixWorld();
    const c = scene.controls.target.clone();
    const at = (p) => p.clone().project(scene.camera);
    const o = at(c);
    return Object.fromEntries(
      ['x', 'y', 'z'].map((k, i) => {
        const p = c.clone();
        p.setComponent(i, p.getComponent(i) + 0.1);
        const s = at(p);
        const dx = s.x - o.x,
          dy = s.y - o.y;
        const n = Math.hypot(dx, dy) || 1;
        return [k, [dx / n, dy / n]];
      }),
    );
  },
  /// The obstacles as drawn: [{name, kind, color (hex), position [m], extent [m] (of its
  /// geometry in its own frame), contact (red now), label (on the page)}].
  obstacles: () => obstacles?.describe() ?? [],
  /// The arm's parts drawn red now (the plan's collision part names).
  contactParts: () => scene?.contactParts ?? [],
  /// How many meshes are drawn red now and visible (a red part nobody can see is no mark).
  contactMeshes: () => scene?.contactMeshCount ?? 0,
  /// An object's colour as drawn (hex, no '#'), for the browser test.
  objectColor: (name) => scene?.objectMeshes?.get(name)?.material.color.getHexString() ?? null,
  tcpPosition: () => {
    const e = state.kin.tcp.elements;
    return [e[12], e[13], e[14]];
  },
  get program() {
    return program;
  },
  get playback() {
    return playback;
  },
  get targets() {
    return targets;
  },
  get reach() {
    return reach;
  },
};

start().catch((e) => {
  setStatus('error');
  showBanner(`The studio could not start: ${e.message}`);
});

export { clearBanner };
