// The program panel: the task file as a form (objects, pick and place poses, approach,
// profiles, speeds), teach, validate + replan on every edit, errors at the stage or field they
// belong to, load/save YAML, export CSV/JSON, and the stage list.
//
// The form edits the task document: the task file's own structure as JSON (docs/task-file.md),
// in the file's units. The server parses and plans it (POST /api/plan), so the browser never
// re-implements the task file's rules.
import { api } from './api.js';
import { matrixFromRows, rpyFromMatrix, DEG } from './kinematics.js';
import { $, $$, el, fmt, setStatus, download, showBanner, clearBanner } from './ui.js';

const PROFILES = ['cubic', 'quintic', 'lspb', 'scurve'];
const LINEAR_PROFILES = ['lspb', 'scurve', 'cubic', 'quintic'];
const REPLAN_DELAY_MS = 120;
// Every edit replans with about 1000 samples (every k-th and every stage boundary), each value
// rounded to 1e-6 of its SI unit (rad, m, s): a seventh of the text of the full answer, which
// only "export JSON" asks for. bench/studio_bench.cpp measures this request.
const PLAN_PATH = '/api/plan?max_samples=1000&decimals=6';

function getPath(doc, path) {
  return path.reduce((node, key) => (node === undefined || node === null ? undefined : node[key]), doc);
}

function setPath(doc, path, value) {
  let node = doc;
  for (let i = 0; i < path.length - 1; i++) {
    const key = path[i];
    if (node[key] === undefined || node[key] === null || typeof node[key] !== 'object') {
      node[key] = typeof path[i + 1] === 'number' ? [] : {};
    }
    node = node[key];
  }
  node[path[path.length - 1]] = value;
}

function deletePath(doc, path) {
  const parent = getPath(doc, path.slice(0, -1));
  if (parent && typeof parent === 'object') delete parent[path[path.length - 1]];
}

const STEP_KINDS = ['movej', 'movel', 'grip', 'release', 'wait'];

/// The step's action (docs/task-file.md: one of movej, movel, grip, release, wait).
function stepKind(step) {
  if (typeof step === 'string') return step;
  return STEP_KINDS.find((k) => step && typeof step === 'object' && k in step) ?? 'wait';
}

/// "- grip" and "- release" as a mapping ({grip: null}), so the form can add a duration.
function normalizeStep(step) {
  if (step === 'grip' || step === 'release') return { [step]: null };
  return step && typeof step === 'object' ? step : { wait: 0.5 };
}

function targetMode(target) {
  if (typeof target === 'string') return 'pose name';
  if (Array.isArray(target) || (target && typeof target === 'object' && 'joints' in target)) return 'joints';
  return 'TCP pose';
}

/// The plan answer of /api/plan, normalised for playback, plots and the view.
export function normalizePlan(answer, robot) {
  const samples = answer.samples ?? {};
  const t = samples.t ?? [];
  const q = samples.q ?? [];
  const qd = samples.qd ?? [];
  const qdd = samples.qdd ?? [];
  const column = (rows, j, scale) => rows.map((r) => r[j] * scale);
  const plotSeries = [
    { title: 'joint position q', unit: 'deg', joints: [0, 1, 2, 3, 4, 5].map((j) => column(q, j, DEG)) },
    { title: 'joint velocity qd', unit: 'deg/s', joints: [0, 1, 2, 3, 4, 5].map((j) => column(qd, j, DEG)) },
    { title: 'joint acceleration qdd', unit: 'deg/s²', joints: [0, 1, 2, 3, 4, 5].map((j) => column(qdd, j, DEG)) },
  ];
  const stages = (answer.stages ?? []).map((s, i) => ({
    index: i, name: s.name, kind: s.kind, t0: s.start_s, t1: s.end_s, task: s.task ?? -1, context: s.context ?? '', object: s.object || null,
  }));
  const scene = answer.scene ?? { objects: [], table_z: null };
  const objects = scene.objects.map((o) => ({ name: o.name, size: o.size, matrix: matrixFromRows(o.matrix) }));
  const path = (samples.tcp ?? []).filter((_, i, a) => i % Math.max(1, Math.ceil(a.length / 2000)) === 0 || i === a.length - 1);
  return {
    robot: answer.robot_model ?? robot, t, q, duration: answer.cycle_time_s, stages, objects, tableZ: scene.table_z, path, plotSeries, answer,
  };
}

export class Program {
  constructor({ robot, onPlanned, onSceneOnly, getTcp, getJoints, seek }) {
    this.robot = robot;
    this.onPlanned = onPlanned;
    this.onSceneOnly = onSceneOnly;
    this.getTcp = getTcp;
    this.getJoints = getJoints;
    this.seek = seek;
    this.doc = null;
    this.planPath = PLAN_PATH;
    this.source = '';
    this.selectedTask = 0;
    this.plan = null;
    this.planSeq = 0;
    this.timer = null;
    this.form = $('#program');
    this.form.addEventListener('submit', (e) => e.preventDefault());
    $('#load-yaml').addEventListener('click', () => $('#file').click());
    $('#file').addEventListener('change', (e) => this.loadFile(e.target.files[0]));
    $('#save-yaml').addEventListener('click', () => this.saveYaml());
    $('#export-csv').addEventListener('click', () => this.exportCsv());
    $('#export-json').addEventListener('click', () => this.exportJson());
    $('#reset-program').addEventListener('click', () => this.loadDefault());
    $('#simulate').addEventListener('click', () => this.simulate());
    $('#teach-pick').addEventListener('click', () => this.teach('pick'));
    $('#teach-place').addEventListener('click', () => this.teach('place'));
  }

  async init() {
    const task = await api('/api/task');
    this.setDocument(task.document, task.source);
    await this.replanNow();
  }

  async loadDefault() {
    const task = await api('/api/task?default=1');
    this.setDocument(task.document, 'default program');
    await this.replanNow();
  }

  async loadFile(file) {
    if (!file) return;
    try {
      const text = await file.text();
      const task = await api('/api/task/parse', text, { contentType: 'text/yaml' });
      this.setDocument(task.document, file.name);
      await this.replanNow();
    } catch (e) {
      showBanner(`${file.name}: ${e.message}`);
    } finally {
      $('#file').value = '';
    }
  }

  setDocument(doc, source) {
    this.doc = doc && typeof doc === 'object' ? doc : {};
    this.source = source;
    this.selectedTask = 0;
    $('#program-source').textContent = `task: ${source}`;
    this.render();
  }

  units() {
    const u = this.doc.units ?? {};
    return { length: u.length ?? 'mm', angle: u.angle ?? 'deg' };
  }

  // ------------------------------------------------------------------ the form

  render() {
    const form = this.form;
    form.textContent = '';
    const { length, angle } = this.units();
    const doc = this.doc;
    // Objects
    const objects = Array.isArray(doc.objects) ? doc.objects : [];
    objects.forEach((o, i) => {
      const fs = el('fieldset', { dataset: { section: `objects.${i}` } }, el('legend', { text: `object ${o.name ?? i + 1}` }));
      fs.append(this.textField('name', ['objects', i, 'name']));
      fs.append(this.vectorField(`size [${length}]`, ['objects', i, 'size'], 3, [20, 20, 20]));
      fs.append(this.vectorField(`at xyz [${length}]`, ['objects', i, 'at', 'xyz'], 3, [0, 0, 0]));
      fs.append(this.vectorField(`at rpy [${angle}]`, ['objects', i, 'at', 'rpy'], 3, [180, 0, 0]));
      fs.append(el('div', { class: 'row' }, el('button', { type: 'button', text: 'remove object', onclick: () => { objects.splice(i, 1); this.changed(true); } })));
      fs.append(el('div', { class: 'field-error', dataset: { errorFor: `objects.${i}` } }));
      form.append(fs);
    });
    form.append(el('div', { class: 'row' }, el('button', { type: 'button', text: 'add object', onclick: () => this.addObject() })));

    // Tasks
    const tasks = Array.isArray(doc.tasks) ? doc.tasks : [];
    tasks.forEach((t, i) => {
      const fs = el('fieldset', { class: i === this.selectedTask ? 'selected' : '', dataset: { section: `tasks.${i}` } });
      const radio = el('input', { type: 'radio', name: 'selected-task', checked: i === this.selectedTask, title: 'teach into this task' });
      radio.addEventListener('change', () => { this.selectedTask = i; $$('fieldset[data-section^="tasks."]').forEach((f) => f.classList.toggle('selected', f.dataset.section === `tasks.${i}`)); });
      fs.append(el('legend', {}, radio, ` task ${i + 1}${t.name ? ` (${t.name})` : ''}`));
      const names = objects.map((o) => o.name);
      fs.append(this.selectField('pick', ['tasks', i, 'pick'], names));
      if (t.place && typeof t.place === 'object' && t.place.on !== undefined) {
        fs.append(this.selectField('place on', ['tasks', i, 'place', 'on'], names));
      }
      fs.append(this.vectorField(`place xyz [${length}]`, ['tasks', i, 'place', 'xyz'], 3, [0, 0, 0]));
      fs.append(this.vectorField(`place rpy [${angle}]`, ['tasks', i, 'place', 'rpy'], 3, [180, 0, 0]));
      fs.append(this.numberField(`approach [${length}]`, ['tasks', i, 'approach'], 50));
      fs.append(el('div', { class: 'row' }, el('button', { type: 'button', text: 'remove task', onclick: () => { tasks.splice(i, 1); this.changed(true); } })));
      fs.append(el('div', { class: 'field-error', dataset: { errorFor: `tasks.${i}` } }));
      form.append(fs);
    });
    if (Array.isArray(doc.program)) {
      this.renderProgram(form);
    } else {
      const row = el('div', { class: 'row' }, el('button', { type: 'button', text: 'add task', onclick: () => this.addTask() }));
      // A file holds tasks or a program: an empty task list may become a program.
      if (tasks.length === 0) {
        row.append(el('button', { type: 'button', id: 'new-program', text: 'write moves instead', onclick: () => { delete this.doc.tasks; this.doc.program = []; this.changed(true); } }));
      }
      form.append(row);
    }

    // Motion
    const fs = el('fieldset', { dataset: { section: 'motion' } }, el('legend', { text: 'motion' }));
    fs.append(this.selectField('PTP profile', ['motion', 'joint', 'profile'], PROFILES, 'lspb'));
    fs.append(this.numberField('PTP speed [0–1]', ['motion', 'joint', 'speed'], 0.5, 0.05));
    fs.append(this.selectField('LIN profile', ['motion', 'linear', 'profile'], LINEAR_PROFILES, 'lspb'));
    fs.append(this.numberField(`LIN speed [${length}/s]`, ['motion', 'linear', 'speed'], 100, 5));
    fs.append(this.numberField('gripper close [s]', ['motion', 'gripper', 'close'], 0.5, 0.1));
    fs.append(this.numberField('gripper open [s]', ['motion', 'gripper', 'open'], 0.5, 0.1));
    fs.append(el('div', { class: 'field-error', dataset: { errorFor: 'motion' } }));
    form.append(fs);
    const general = el('fieldset', { dataset: { section: 'general' } }, el('legend', { text: 'robot, home, tool' }));
    general.append(el('div', { class: 'field' }, el('label', { text: 'robot' }), el('span', { text: String(doc.robot ?? this.robot.name) })));
    general.append(this.vectorField(`home [${angle}]`, ['home'], 6, [0, 0, 0, 0, 0, 0]));
    general.append(this.vectorField(`tool xyz [${length}]`, ['tool', 'xyz'], 3, [0, 0, 0]));
    general.append(this.vectorField(`tool rpy [${angle}]`, ['tool', 'rpy'], 3, [0, 0, 0]));
    general.append(el('div', { class: 'field-error', dataset: { errorFor: 'general' } }));
    form.append(general);
  }

  // ------------------------------------------------------------------ the explicit program

  /// The program form (docs/task-file.md): one fieldset per step (movej, movel, grip, release,
  /// wait) with its target and per-move settings; steps are added, removed, moved up and down.
  renderProgram(form) {
    const program = this.doc.program;
    program.forEach((raw, i) => {
      const step = normalizeStep(raw);
      if (step !== raw) program[i] = step;
      const kind = stepKind(step);
      const fs = el('fieldset', { class: 'step', dataset: { section: `program.${i}`, step: String(i) } });
      const kindSelect = el('select', { dataset: { stepKind: String(i) } }, ...STEP_KINDS.map((k) => el('option', { value: k, selected: k === kind, text: k })));
      kindSelect.addEventListener('change', () => { program[i] = this.newStep(kindSelect.value); this.changed(true); });
      fs.append(el('legend', {}, `step ${i + 1} `, kindSelect));
      const base = ['program', i];
      if (kind === 'movej' || kind === 'movel') {
        this.targetFields(fs, step, [...base, kind], kind);
        const { length } = this.units();
        const speedLabel = kind === 'movej' ? 'speed [0–1]' : `speed [${length}/s]`;
        fs.append(this.numberField(speedLabel, [...base, 'speed'], 'default', kind === 'movej' ? 0.05 : 5, { optional: true }));
        fs.append(this.optionalSelect('profile', [...base, 'profile'], kind === 'movej' ? PROFILES : LINEAR_PROFILES));
      } else if (kind === 'grip' || kind === 'release') {
        if (kind === 'grip') {
          const names = (this.doc.objects ?? []).map((o) => o.name);
          fs.append(this.optionalSelect('object', [...base, 'grip'], names, '(any)', null));
        }
        fs.append(this.numberField('duration [s]', [...base, 'duration'], 'default', 0.1, { optional: true }));
      } else if (kind === 'wait') {
        fs.append(this.numberField('wait [s]', [...base, 'wait'], 0.5, 0.1));
      }
      const move = (to) => { const [s0] = program.splice(i, 1); program.splice(to, 0, s0); this.changed(true); };
      const row = el('div', { class: 'row' });
      if (kind === 'movej' || kind === 'movel') {
        row.append(el('button', { type: 'button', text: 'teach', title: kind === 'movej' ? 'the joints of the arm as it stands' : 'the TCP pose of the arm as it stands', dataset: { teachStep: String(i) }, onclick: () => this.teachStep(i) }));
      }
      row.append(
        el('button', { type: 'button', text: '↑', title: 'move up', disabled: i === 0, dataset: { stepUp: String(i) }, onclick: () => move(i - 1) }),
        el('button', { type: 'button', text: '↓', title: 'move down', disabled: i === program.length - 1, dataset: { stepDown: String(i) }, onclick: () => move(i + 1) }),
        el('button', { type: 'button', text: 'remove', dataset: { stepRemove: String(i) }, onclick: () => { program.splice(i, 1); this.changed(true); } }),
      );
      fs.append(row);
      fs.append(el('div', { class: 'field-error', dataset: { errorFor: `program.${i}` } }));
      form.append(fs);
    });
    const add = el('div', { class: 'row' }, el('span', { text: 'add ' }));
    for (const k of STEP_KINDS) {
      add.append(el('button', { type: 'button', text: k, dataset: { addStep: k }, onclick: () => { program.push(this.newStep(k)); this.changed(true); } }));
    }
    form.append(add);
  }

  /// A move's target: a named pose, joints (movej) or a TCP pose {xyz, rpy, branch}.
  targetFields(fs, step, path, kind) {
    const { length, angle } = this.units();
    const target = step[kind];
    const mode = targetMode(target);
    const modes = kind === 'movej' ? ['pose name', 'joints', 'TCP pose'] : ['pose name', 'TCP pose'];
    const select = el('select', { dataset: { targetMode: path[1] } }, ...modes.map((m) => el('option', { value: m, selected: m === mode, text: m })));
    select.addEventListener('change', () => { step[kind] = this.newTarget(select.value, kind); this.changed(true); });
    fs.append(el('div', { class: 'field' }, el('label', { text: 'target' }), select));
    if (mode === 'pose name') {
      fs.append(this.selectField('pose', path, this.poseNames(), 'home'));
    } else if (mode === 'joints') {
      const jointsPath = Array.isArray(target) ? path : [...path, 'joints'];
      fs.append(this.vectorField(`joints [${angle}]`, jointsPath, 6, [0, 0, 0, 0, 0, 0]));
    } else {
      fs.append(this.vectorField(`xyz [${length}]`, [...path, 'xyz'], 3, [0, 0, 0]));
      fs.append(this.vectorField(`rpy [${angle}]`, [...path, 'rpy'], 3, [180, 0, 0]));
      if (kind === 'movej') fs.append(this.textField('branch', [...path, 'branch'], { optional: true, placeholder: 'nearest' }));
    }
  }

  /// Pose names a move may go to: the file's poses, home, the robot's named poses.
  poseNames() {
    const names = new Set(Object.keys(this.doc.poses ?? {}));
    names.add('home');
    for (const n of Object.keys((this.plan?.robot ?? this.robot)?.poses ?? {})) names.add(n);
    return [...names];
  }

  /// The arm as it stands, in the file's units: joints, and the TCP pose {xyz, rpy}.
  armJoints() {
    const { angle } = this.units();
    const as = angle === 'deg' ? DEG : 1;
    const q = this.getJoints?.() ?? [0, 0, 0, 0, 0, 0];
    return q.map((v) => Number((v * as).toFixed(4)));
  }

  armPose() {
    const X = this.getTcp();
    const { length, angle } = this.units();
    const ls = length === 'mm' ? 1000 : 1;
    const as = angle === 'deg' ? DEG : 1;
    const e = X.elements;
    const rpy = rpyFromMatrix(X);
    return {
      xyz: [e[12], e[13], e[14]].map((v) => Number((v * ls).toFixed(3))),
      rpy: [rpy.roll, rpy.pitch, rpy.yaw].map((v) => Number((v * as).toFixed(3))),
    };
  }

  newTarget(mode, kind) {
    if (mode === 'pose name') return 'home';
    if (mode === 'joints') return this.armJoints();
    void kind;
    return this.armPose();
  }

  newStep(kind) {
    if (kind === 'movej') return { movej: 'home' };
    if (kind === 'movel') return { movel: this.armPose() };
    if (kind === 'grip') return { grip: null };
    if (kind === 'release') return { release: null };
    return { wait: 0.5 };
  }

  /// The arm as it stands becomes the step's target: joints for movej, the TCP pose for movel.
  teachStep(i) {
    const step = this.doc.program[i];
    const kind = stepKind(step);
    if (kind === 'movej') step.movej = this.armJoints();
    else if (kind === 'movel') step.movel = this.armPose();
    this.changed(true);
  }

  optionalSelect(label, path, options, none = '(motion)', noneValue = undefined) {
    const value = getPath(this.doc, path);
    const select = el('select', {}, el('option', { value: '', selected: value === undefined || value === null, text: none }),
      ...options.map((o) => el('option', { value: o, selected: o === value, text: o })));
    if (value !== undefined && value !== null && !options.includes(value)) select.append(el('option', { value, selected: true, text: value }));
    const apply = () => {
      if (select.value === '') {
        if (noneValue === undefined) deletePath(this.doc, path);
        else setPath(this.doc, path, noneValue);
      } else {
        setPath(this.doc, path, select.value);
      }
      this.changed(false);
    };
    select.addEventListener('change', apply);
    select.dataset.path = path.join('.');
    return el('div', { class: 'field' }, el('label', { text: label }), select);
  }

  bindInput(input, path, parse) {
    const apply = () => {
      const value = parse(input.value);
      if (value === undefined) return;
      setPath(this.doc, path, value);
      this.changed(false);
    };
    input.addEventListener('input', apply);
    input.addEventListener('change', apply);
    input.dataset.path = path.join('.');
    return input;
  }

  /// optional: an empty field removes the key (the file's default applies).
  textField(label, path, { optional = false, placeholder = '' } = {}) {
    const input = el('input', { type: 'text', value: getPath(this.doc, path) ?? '', placeholder });
    this.bindInput(input, path, (v) => {
      if (optional && v === '') { deletePath(this.doc, path); this.changed(false); return undefined; }
      return v;
    });
    return el('div', { class: 'field' }, el('label', { text: label }), input);
  }

  numberField(label, path, fallback, step = 1, { optional = false } = {}) {
    const value = getPath(this.doc, path);
    const input = el('input', { type: 'number', step: String(step), value: value ?? '', placeholder: String(fallback) });
    this.bindInput(input, path, (v) => {
      if (optional && v === '' && getPath(this.doc, path) !== undefined) { deletePath(this.doc, path); this.changed(false); return undefined; }
      return v === '' || !Number.isFinite(Number(v)) ? undefined : Number(v);
    });
    return el('div', { class: 'field' }, el('label', { text: label }), input);
  }

  vectorField(label, path, n, fallback) {
    const box = el('span', { class: 'xyz' });
    for (let k = 0; k < n; k++) {
      const current = getPath(this.doc, path);
      const value = Array.isArray(current) ? current[k] : undefined;
      const input = el('input', { type: 'number', step: '1', value: value ?? '', placeholder: String(fallback[k]) });
      this.bindInput(input, [...path, k], (v) => {
        if (v === '' || !Number.isFinite(Number(v))) return undefined;
        // Fill the whole vector so a partial edit is still a valid vector.
        const vec = getPath(this.doc, path);
        if (!Array.isArray(vec) || vec.length !== n) setPath(this.doc, path, fallback.slice());
        return Number(v);
      });
      box.append(input);
    }
    return el('div', { class: 'field' }, el('label', { text: label }), box);
  }

  selectField(label, path, options, fallback) {
    const value = getPath(this.doc, path) ?? fallback ?? options[0];
    const select = el('select', {}, ...options.map((o) => el('option', { value: o, selected: o === value, text: o })));
    if (!options.includes(value) && value !== undefined) select.prepend(el('option', { value, selected: true, text: value }));
    this.bindInput(select, path, (v) => v);
    return el('div', { class: 'field' }, el('label', { text: label }), select);
  }

  addObject() {
    if (!Array.isArray(this.doc.objects)) this.doc.objects = [];
    const n = this.doc.objects.length + 1;
    this.doc.objects.push({ name: `box${n}`, size: [20, 20, 20], at: { xyz: [150, -60 * n, 0], rpy: [180, 0, 0] } });
    this.changed(true);
  }

  addTask() {
    if (!Array.isArray(this.doc.tasks)) this.doc.tasks = [];
    const name = this.doc.objects?.[0]?.name ?? 'cube';
    this.doc.tasks.push({ pick: name, place: { xyz: [0, 170, 0], rpy: [180, 0, 0] }, approach: 50 });
    this.changed(true);
  }

  /// Takes the arm's TCP pose as the pick (object `at`) or place pose of the selected task.
  teach(which) {
    const tasks = this.doc.tasks;
    if (!Array.isArray(tasks) || !tasks[this.selectedTask]) { showBanner('teach: no task selected (add a task first)'); return; }
    const pose = this.armPose();
    const task = tasks[this.selectedTask];
    if (which === 'place') {
      task.place = pose;
    } else {
      const object = this.doc.objects?.find((o) => o.name === task.pick);
      if (!object) { showBanner(`teach pick: task ${this.selectedTask + 1} picks no known object`); return; }
      object.at = pose;
    }
    this.changed(true);
  }

  /// An edit: replan soon (edits in quick succession plan once).
  changed(rerender) {
    if (rerender) this.render();
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.replanNow(), REPLAN_DELAY_MS);
  }

  clearErrors() {
    for (const e of $$('[data-error-for]')) e.textContent = '';
    for (const f of $$('fieldset.has-error')) f.classList.remove('has-error');
  }

  /// Puts an error at the form section its message names ("tasks[0].place: ..."), or at the
  /// stage the planner names, or else under the summary.
  showError(error) {
    const message = error.message;
    let section = null;
    const key = /(objects|tasks|program)\[(\d+)\]/.exec(message);
    const step = /^step (\d+) \(/.exec(message); // a program step the planner names
    if (key) section = `${key[1]}.${key[2]}`;
    else if (step) section = `program.${Number(step[1]) - 1}`;
    else if (/\bmotion\b/.test(message)) section = 'motion';
    else if (/\b(home|tool)\b/.test(message)) section = 'general';
    const body = error.body ?? {};
    if (!section && Number.isInteger(body.task) && body.task >= 0) section = `tasks.${body.task}`;
    const target = section && $(`[data-error-for="${section}"]`);
    if (target) {
      target.textContent = message;
      target.closest('fieldset').classList.add('has-error');
    }
    const summary = $('#plan-summary');
    summary.className = 'bad';
    summary.textContent = `not planned: ${message}`;
    const stages = $('#stages');
    stages.textContent = '';
    if (Array.isArray(body.stages)) {
      body.stages.forEach((s, i) => stages.append(el('li', { class: i === body.stage ? 'failed' : '', text: s.name })));
    } else if (body.stage_name) {
      stages.append(el('li', { class: 'failed', text: `${body.stage_name}: ${message}` }));
    }
    if (body.scene) {
      this.onSceneOnly(body.scene.table_z, body.scene.objects.map((o) => ({ name: o.name, size: o.size, matrix: matrixFromRows(o.matrix) })));
    }
  }

  async replanNow() {
    clearTimeout(this.timer);
    const seq = ++this.planSeq;
    setStatus('planning…');
    try {
      const answer = await api(this.planPath, this.doc);
      if (seq !== this.planSeq) return; // a newer edit is on its way
      this.clearErrors();
      clearBanner();
      this.plan = normalizePlan(answer, this.robot);
      this.showPlan(this.plan);
      this.onPlanned(this.plan);
      setStatus(`planned in ${fmt(answer.planning_time_ms ?? NaN, 1)} ms`);
    } catch (e) {
      if (seq !== this.planSeq) return;
      this.clearErrors();
      this.showError(e);
      setStatus(e.status ? `error ${e.status}` : 'error');
    }
  }

  showPlan(plan) {
    const summary = $('#plan-summary');
    summary.className = '';
    summary.dataset.cycleTime = String(plan.duration);
    summary.textContent = `cycle time ${fmt(plan.duration, 3)} s · ${plan.stages.length} stages · ${plan.t.length} samples`;
    const list = $('#stages');
    list.textContent = '';
    for (const s of plan.stages) {
      list.append(el('li', { dataset: { stage: String(s.index) }, title: s.context, onclick: () => this.seek(s.t0) },
        `${s.task >= 0 && this.doc.tasks?.length > 1 ? `T${s.task + 1} ` : ''}${s.name} `, el('span', { class: 't', text: `${fmt(s.t0, 2)}–${fmt(s.t1, 2)} s` })));
    }
  }

  highlightStage(index) {
    for (const li of $$('#stages li.current')) li.classList.remove('current');
    const li = $(`#stages li[data-stage="${index}"]`);
    li?.classList.add('current');
  }

  /// Runs the plan on the simulated arm and lists what happened: attach, release, warnings,
  /// violations, and where each object ends.
  async simulate() {
    const box = $('#run-summary');
    box.textContent = 'simulating…';
    box.className = '';
    try {
      const answer = await api('/api/simulate', this.doc);
      const run = answer.run;
      box.textContent = '';
      box.className = run.ok ? 'good' : 'bad';
      box.append(el('div', { text: run.ok ? `run ok: ${run.events.length} events, ${run.warnings} warnings` : `run failed: ${run.violations.map((v) => v.message).join('; ')}` }));
      const list = el('ul');
      for (const e of run.events.filter((e) => e.event !== 'start' && e.event !== 'end')) {
        list.append(el('li', { class: e.event === 'violation' ? 'bad' : '', text: `${fmt(e.t, 3)} s ${e.event}${e.object ? ` ${e.object}` : ''}${e.message ? `: ${e.message}` : ''}` }));
      }
      for (const o of run.objects) {
        const p = o.final_pose.position.map((v) => fmt(v * 1000, 1)).join(', ');
        list.append(el('li', { text: `${o.name} ends at (${p}) mm, on ${o.resting_on ?? 'nothing'}` }));
      }
      box.append(list);
    } catch (e) {
      box.className = 'bad';
      box.textContent = `not simulated: ${e.message}`;
    }
  }

  async saveYaml() {
    try {
      const answer = await api('/api/task/yaml', this.doc);
      const name = this.source.endsWith('.yaml') || this.source.endsWith('.yml') ? this.source.split('/').pop() : 'task.yaml';
      download(name, answer.yaml, 'text/yaml');
    } catch (e) {
      showBanner(`save: ${e.message}`);
    }
  }

  async exportCsv() {
    try {
      const csv = await api('/api/plan/csv', this.doc, { text: true });
      download('plan.csv', csv, 'text/csv');
    } catch (e) {
      showBanner(`export CSV: ${e.message}`);
    }
  }

  /// The full answer of /api/plan (every sample), as the plan the studio shows.
  async exportJson() {
    try {
      const text = await api('/api/plan', this.doc, { text: true });
      download('plan.json', text, 'application/json');
    } catch (e) {
      showBanner(`export JSON: ${e.message}`);
    }
  }
}
