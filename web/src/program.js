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
  constructor({ robot, onPlanned, onSceneOnly, getTcp, seek }) {
    this.robot = robot;
    this.onPlanned = onPlanned;
    this.onSceneOnly = onSceneOnly;
    this.getTcp = getTcp;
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
    if (doc.program) {
      form.append(el('p', { class: 'field-error', text: 'This task file is an explicit program: its moves are planned as written. Edit them in the YAML (load/save); objects and motion are editable here.' }));
    }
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
    if (!doc.program) {
      form.append(el('div', { class: 'row' }, el('button', { type: 'button', text: 'add task', onclick: () => this.addTask() })));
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

  textField(label, path) {
    const input = el('input', { type: 'text', value: getPath(this.doc, path) ?? '' });
    this.bindInput(input, path, (v) => v);
    return el('div', { class: 'field' }, el('label', { text: label }), input);
  }

  numberField(label, path, fallback, step = 1) {
    const value = getPath(this.doc, path);
    const input = el('input', { type: 'number', step: String(step), value: value ?? '', placeholder: String(fallback) });
    this.bindInput(input, path, (v) => (v === '' || !Number.isFinite(Number(v)) ? undefined : Number(v)));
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
    const X = this.getTcp();
    const { length, angle } = this.units();
    const ls = length === 'mm' ? 1000 : 1;
    const as = angle === 'deg' ? DEG : 1;
    const e = X.elements;
    const rpy = rpyFromMatrix(X);
    const pose = {
      xyz: [e[12], e[13], e[14]].map((v) => Number((v * ls).toFixed(3))),
      rpy: [rpy.roll, rpy.pitch, rpy.yaw].map((v) => Number((v * as).toFixed(3))),
    };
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
    const key = /(objects|tasks)\[(\d+)\]/.exec(message);
    if (key) section = `${key[1]}.${key[2]}`;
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
