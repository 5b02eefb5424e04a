// The plan under the form: the answer of /api/plan normalised for playback, plots and the
// view; the summary line (cycle time, or why it did not plan) and the stage list (click a stage
// to jump to it; the failing stage marked). #plan-summary carries the revision of the document
// its answer belongs to (data-revision).
import { matrixFromRows, DEG } from './kinematics.js';
import { JOINT_COLORS } from './colors.js';
import { $, $$, el, fmt } from './ui.js';
import { limitsText } from './stage_limits.js';

/// The objects of the answer's scene with their poses as matrices.
export function sceneObjects(scene) {
  return (scene?.objects ?? []).map((o) => ({
    name: o.name,
    size: o.size,
    matrix: matrixFromRows(o.matrix),
  }));
}

/// The obstacles of the answer's scene (SI units) with their poses as matrices.
export function sceneObstacles(scene) {
  return (scene?.obstacles ?? []).map((o) => ({ ...o, matrix: matrixFromRows(o.matrix) }));
}

/// The plan's collisions ([{stage, part, obstacle, t_s, first_t_s, last_t_s, depth_m}]) with
/// the span each is in contact [from, to] s.
function collisionsOf(answer) {
  return (answer.collisions ?? []).map((c) => ({
    ...c,
    from: c.first_t_s ?? c.t_s,
    to: c.last_t_s ?? c.t_s,
  }));
}

/// The plan answer of /api/plan, normalised for playback, plots and the view.
export function normalizePlan(answer, robot) {
  const samples = answer.samples ?? {};
  const t = samples.t ?? [];
  const q = samples.q ?? [];
  const qd = samples.qd ?? [];
  const qdd = samples.qdd ?? [];
  const model = answer.robot_model ?? robot;
  const plotSeries = plotSeriesOf(samples, model);
  const stages = (answer.stages ?? []).map((s, i) => ({
    index: i,
    name: s.name,
    kind: s.kind,
    t0: s.start_s,
    t1: s.end_s,
    task: s.task ?? -1,
    context: s.context ?? '',
    object: s.object || null,
    limitedBy: s.limited_by ?? [],
  }));
  const scene = answer.scene ?? { objects: [], table_z: null };
  const path = (samples.tcp ?? []).filter(
    (_, i, a) => i % Math.max(1, Math.ceil(a.length / 2000)) === 0 || i === a.length - 1,
  );
  return {
    robot: model,
    t,
    q,
    duration: answer.cycle_time_s,
    stages,
    objects: sceneObjects(scene),
    obstacles: sceneObstacles(scene),
    collisions: collisionsOf(answer),
    collides: answer.collides === true,
    collision: answer.collision ?? null,
    tableZ: scene.table_z,
    path,
    plotSeries,
    answer,
  };
}

/// The plots of a plan (plots.js): q, qd, qdd of the six joints in degrees with the joints'
/// limits, and the TCP speed [mm/s] with the gripper (0 open .. 1 closed).
export function plotSeriesOf(samples, model) {
  const t = samples.t ?? [];
  const joints = (rows) =>
    [0, 1, 2, 3, 4, 5].map((j) => ({
      label: `J${j + 1}`,
      color: JOINT_COLORS[j],
      values: rows.map((r) => r[j] * DEG),
    }));
  const limits = (min, max) =>
    (model?.joints ?? []).flatMap((j, i) =>
      [min(j), max(j)]
        .filter((v) => Number.isFinite(v))
        .map((v) => ({ value: v * DEG, color: JOINT_COLORS[i] })),
    );
  const tcp = samples.tcp ?? [];
  const speed = tcp.map((p, i) => {
    const k = i === 0 ? 1 : i; // the first sample: the speed of the first interval
    if (tcp.length < 2) return 0;
    const dt = t[k] - t[k - 1];
    const d = Math.hypot(...tcp[k].map((v, c) => v - tcp[k - 1][c]));
    return dt > 0 ? (d / dt) * 1000 : 0;
  });
  const gripper = samples.gripper ?? t.map(() => 0);
  return [
    {
      key: 'q',
      title: 'joint position q',
      unit: 'deg',
      lines: joints(samples.q ?? []),
      limits: limits(
        (j) => j.min,
        (j) => j.max,
      ),
    },
    {
      key: 'qd',
      title: 'joint velocity qd',
      unit: 'deg/s',
      lines: joints(samples.qd ?? []),
      limits: limits(
        (j) => -j.max_velocity,
        (j) => j.max_velocity,
      ),
      includeLimits: true,
    },
    {
      key: 'qdd',
      title: 'joint acceleration qdd',
      unit: 'deg/s²',
      lines: joints(samples.qdd ?? []),
      limits: limits(
        (j) => -j.max_acceleration,
        (j) => j.max_acceleration,
      ),
      includeLimits: true,
      stepped: true,
    },
    {
      key: 'tcp',
      title: 'TCP speed, gripper',
      unit: 'mm/s; 0 open … 1 closed',
      lines: [
        { label: 'TCP speed', color: '#343a40', values: speed },
        { label: 'gripper', color: '#c2255c', values: gripper, scale: 'g' },
      ],
      scale2: { range: () => [-0.05, 1.05] },
    },
  ];
}

export class PlanSummary {
  constructor({ seek }) {
    this.seek = seek;
    this.summary = $('#plan-summary');
    this.list = $('#stages');
  }

  /// A plan answering the document at `revision`; `multiTask` prefixes stages with their task.
  showPlan(plan, revision, multiTask) {
    const summary = this.summary;
    summary.className = '';
    summary.dataset.revision = String(revision);
    summary.dataset.cycleTime = String(plan.duration);
    delete summary.dataset.kind;
    summary.textContent = `cycle time ${fmt(plan.duration, 3)} s · ${plan.stages.length} stages · ${plan.t.length} samples`;
    summary.dataset.collides = String(plan.collides);
    // The closest approach of the arm, the tool and the held object to the cell (null: nothing
    // came within reach of the check).
    const clearance = plan.answer.clearance_m;
    const at = plan.answer.clearance_at;
    summary.dataset.clearance = Number.isFinite(clearance) ? String(clearance) : '';
    if (Number.isFinite(clearance) && at && !plan.collides)
      summary.textContent += ` · clearance ${fmt(clearance * 1000, 1)} mm (${at.part} to ${at.obstacle} at ${fmt(at.t_s, 3)} s)`;
    if (plan.collides) {
      // Planned straight through (planning.avoid_collisions: false, or no way around): shown
      // to be played back and mended, not a valid cycle.
      summary.className = 'bad';
      summary.dataset.kind = 'collision';
      summary.textContent = `collides: ${plan.collision?.message ?? 'the plan hits the cell'} · cycle time ${fmt(plan.duration, 3)} s`;
    }
    this.showCollisions(plan.collisions);
    this.list.textContent = '';
    for (const s of plan.stages) {
      const prefix = s.task >= 0 && multiTask ? `T${s.task + 1} ` : '';
      const limits = limitsText(s.limitedBy);
      this.list.append(
        el(
          'li',
          { dataset: { stage: String(s.index) }, title: s.context, onclick: () => this.seek(s.t0) },
          `${prefix}${s.name} `,
          el('span', { class: 't', text: `${fmt(s.t0, 2)}–${fmt(s.t1, 2)} s` }),
          ...(limits ? [el('span', { class: 'limits', text: limits })] : []),
        ),
      );
    }
  }

  /// The plan's collisions as a list under the summary (#collisions): a click jumps there.
  showCollisions(collisions) {
    const list = $('#collisions');
    list.textContent = '';
    list.hidden = collisions.length === 0;
    for (const c of collisions) {
      list.append(
        el('li', {
          class: 'bad',
          dataset: { t: String(c.t_s), collision: c.obstacle },
          text: `${fmt(c.t_s, 3)} s: ${c.part} hits ${c.obstacle} (${fmt(c.depth_m * 1000, 1)} mm deep, contact ${fmt(c.from, 3)}–${fmt(c.to, 3)} s)`,
          onclick: () => this.seek(c.t_s),
        }),
      );
    }
  }

  /// The error answering the document at `revision` (place: error_place.js): the sentence under
  /// the summary, the expanded program's stages with the failing one marked.
  showError(place, revision) {
    this.showCollisions([]);
    const summary = this.summary;
    summary.className = 'bad';
    summary.dataset.revision = String(revision);
    if (place.kind) summary.dataset.kind = place.kind;
    else delete summary.dataset.kind;
    summary.textContent = `not planned: ${place.message}`;
    this.list.textContent = '';
    if (place.stages) {
      place.stages.forEach((s, i) => {
        this.list.append(
          el('li', {
            class: i === place.stage ? 'failed' : '',
            dataset: { stage: String(i) },
            text: s.name,
          }),
        );
      });
    } else if (place.stageName) {
      const dataset = place.stage === null ? {} : { stage: String(place.stage) };
      this.list.append(
        el('li', { class: 'failed', dataset, text: `${place.stageName}: ${place.message}` }),
      );
    }
  }

  highlightStage(index) {
    for (const li of $$('li.current', this.list)) li.classList.remove('current');
    $(`li[data-stage="${index}"]`, this.list)?.classList.add('current');
  }
}
