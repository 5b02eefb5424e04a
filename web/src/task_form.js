// The form: the task document drawn as fieldsets (objects, obstacles, tasks or the explicit
// program, motion, robot/home/tool), each input bound to its key path (data-path="tasks.0.place.xyz.1").
// An input edits the document; a change of the document's shape draws the form again. Errors
// are shown at the field or the section they belong to (error_place.js says where).
import {
  OBSTACLE_KINDS,
  STEP_KINDS,
  obstacleKind,
  pathKey,
  stepKind,
  targetMode,
} from './task_document.js';
import { renderRest } from './task_form_rest.js';
import { $, $$, el } from './ui.js';

const PROFILES = ['cubic', 'quintic', 'lspb', 'scurve'];
const LINEAR_PROFILES = ['lspb', 'scurve', 'cubic', 'quintic'];

const button = (text, onclick, attrs = {}) =>
  el('button', { type: 'button', text, onclick, ...attrs });
const field = (label, ...inputs) =>
  el('div', { class: 'field' }, el('label', { text: label }), ...inputs);
const errorBox = (section) => el('div', { class: 'field-error', dataset: { errorFor: section } });
/// A form section: its fieldset (data-section names it for error placement) and its legend.
const sectionFieldset = (section, legend) =>
  el('fieldset', { dataset: { section } }, el('legend', { text: legend }));

export class TaskForm {
  /// arm: teach.js's Arm; robot(): the robot the form names when the file does not;
  /// onTeachStep(i): the teach button of step i.
  constructor({ root, document, arm, robot, onTeachStep }) {
    this.root = root;
    this.document = document;
    this.arm = arm;
    this.robot = robot;
    this.onTeachStep = onTeachStep;
    this.selectedTask = 0;
    root.addEventListener('submit', (e) => e.preventDefault());
    document.onChange(({ structural, replaced }) => {
      if (replaced) this.selectedTask = 0;
      if (structural) this.render();
    });
  }

  render() {
    const form = this.root;
    form.textContent = '';
    const doc = this.document;
    const { length, angle } = doc.units();
    const objects = doc.list('objects');
    if (this.selectedTask >= doc.list('tasks').length) this.selectedTask = 0;
    objects.forEach((o, i) => {
      const fs = sectionFieldset(`objects.${i}`, `object ${o.name ?? i + 1}`);
      fs.append(
        this.textField('name', ['objects', i, 'name']),
        this.vectorField(`size [${length}]`, ['objects', i, 'size'], [20, 20, 20]),
        this.vectorField(`at xyz [${length}]`, ['objects', i, 'at', 'xyz'], [0, 0, 0]),
        this.vectorField(`at rpy [${angle}]`, ['objects', i, 'at', 'rpy'], [180, 0, 0]),
        el(
          'div',
          { class: 'row' },
          button('remove object', () => doc.remove('objects', i)),
        ),
        errorBox(`objects.${i}`),
      );
      form.append(fs);
    });
    form.append(
      el(
        'div',
        { class: 'row' },
        button('add object', () => doc.addObject()),
      ),
    );

    doc.list('obstacles').forEach((o, i) => form.append(this.obstacleFieldset(o, i)));
    form.append(
      el(
        'div',
        { class: 'row' },
        button('add obstacle', () => doc.addObstacle(), { id: 'add-obstacle' }),
      ),
    );

    const tasks = doc.list('tasks');
    const names = objects.map((o) => o.name);
    tasks.forEach((t, i) => form.append(this.taskFieldset(t, i, names)));
    if (Array.isArray(doc.data.program)) {
      this.renderProgram(form);
    } else {
      const row = el(
        'div',
        { class: 'row' },
        button('add task', () => doc.addTask()),
      );
      if (tasks.length === 0)
        row.append(button('write moves instead', () => doc.toProgram(), { id: 'new-program' }));
      form.append(row);
    }

    const motion = sectionFieldset('motion', 'motion');
    motion.append(
      this.selectField('PTP profile', ['motion', 'joint', 'profile'], PROFILES, 'lspb'),
      this.numberField('PTP speed [0–1]', ['motion', 'joint', 'speed'], 0.5, 0.05),
      this.selectField('LIN profile', ['motion', 'linear', 'profile'], LINEAR_PROFILES, 'lspb'),
      this.numberField(`LIN speed [${length}/s]`, ['motion', 'linear', 'speed'], 100, 5),
      this.numberField('gripper close [s]', ['motion', 'gripper', 'close'], 0.5, 0.1),
      this.numberField('gripper open [s]', ['motion', 'gripper', 'open'], 0.5, 0.1),
      errorBox('motion'),
    );
    form.append(motion);
    // Collision-free paths (docs/routing.md): the file's planning section, its defaults shown.
    const planning = sectionFieldset('planning', 'planning around obstacles');
    planning.append(
      this.booleanField('route around obstacles', ['planning', 'avoid_collisions'], true),
      this.numberField(`clearance [${length}]`, ['planning', 'clearance'], 0, 1, {
        optional: true,
      }),
      this.numberField('seed', ['planning', 'seed'], 1, 1, { optional: true }),
      this.numberField('time limit [s]', ['planning', 'time_limit'], 1, 0.1, { optional: true }),
      errorBox('planning'),
    );
    form.append(planning);
    const general = sectionFieldset('general', 'robot, home, tool');
    general.append(
      field('robot', el('span', { text: String(doc.data.robot ?? this.robot().name) })),
      this.vectorField(`home [${angle}]`, ['home'], [0, 0, 0, 0, 0, 0]),
      this.vectorField(`tool xyz [${length}]`, ['tool', 'xyz'], [0, 0, 0]),
      this.vectorField(`tool rpy [${angle}]`, ['tool', 'rpy'], [0, 0, 0]),
      errorBox('general'),
    );
    form.append(general);
    renderRest(this);
  }

  /// An obstacle (docs/task-file.md): its name, shape and size, where it stands (`at`: a box's
  /// and a cylinder's bottom face centre, a sphere's centre, a mesh's origin; rpy [0, 0, 0] when
  /// not given) and its colour.
  obstacleFieldset(obstacle, i) {
    const doc = this.document;
    const { length, angle } = doc.units();
    const section = `obstacles.${i}`;
    const base = ['obstacles', i];
    const kind = obstacleKind(obstacle);
    const fs = sectionFieldset(section, `obstacle ${obstacle.name ?? i + 1}`);
    fs.classList.add('obstacle');
    fs.dataset.obstacle = String(i);
    const kinds = OBSTACLE_KINDS.filter((k) => k !== 'mesh' || kind === 'mesh');
    const shape = el(
      'select',
      { dataset: { obstacleKind: String(i) } },
      ...kinds.map((k) => el('option', { value: k, selected: k === kind, text: k })),
    );
    shape.addEventListener('change', () => doc.setObstacleKind(i, shape.value));
    fs.append(this.textField('name', [...base, 'name']), field('shape', shape));
    if (kind === 'box') {
      fs.append(this.vectorField(`box x, y, height [${length}]`, [...base, 'box'], [30, 30, 60]));
    } else if (kind === 'cylinder') {
      fs.append(
        this.numberField(`radius [${length}]`, [...base, 'cylinder', 'radius'], 15),
        this.numberField(`height [${length}]`, [...base, 'cylinder', 'height'], 60),
      );
    } else if (kind === 'sphere') {
      fs.append(this.numberField(`radius [${length}]`, [...base, 'sphere', 'radius'], 20));
    } else if (kind === 'mesh') {
      fs.append(this.textField('mesh file', [...base, 'mesh']));
    }
    fs.append(
      this.vectorField(`at xyz [${length}]`, [...base, 'at', 'xyz'], [0, 0, 0]),
      this.vectorField(`at rpy [${angle}]`, [...base, 'at', 'rpy'], [0, 0, 0]),
      this.textField('color', [...base, 'color'], { optional: true, placeholder: 'by name' }),
      el(
        'div',
        { class: 'row' },
        button('remove obstacle', () => doc.remove('obstacles', i), {
          dataset: { removeObstacle: String(i) },
        }),
      ),
      errorBox(section),
    );
    return fs;
  }

  taskFieldset(task, i, objectNames) {
    const doc = this.document;
    const { length, angle } = doc.units();
    const section = `tasks.${i}`;
    const fs = el('fieldset', {
      class: i === this.selectedTask ? 'selected' : '',
      dataset: { section },
    });
    const radio = el('input', {
      type: 'radio',
      name: 'selected-task',
      checked: i === this.selectedTask,
      title: 'teach into this task',
    });
    radio.addEventListener('change', () => {
      this.selectedTask = i;
      for (const f of $$('fieldset[data-section^="tasks."]', this.root))
        f.classList.toggle('selected', f.dataset.section === section);
    });
    fs.append(el('legend', {}, radio, ` task ${i + 1}${task.name ? ` (${task.name})` : ''}`));
    fs.append(this.selectField('pick', ['tasks', i, 'pick'], objectNames));
    if (task.place && typeof task.place === 'object' && task.place.on !== undefined) {
      fs.append(this.selectField('place on', ['tasks', i, 'place', 'on'], objectNames));
    }
    fs.append(
      this.vectorField(`place xyz [${length}]`, ['tasks', i, 'place', 'xyz'], [0, 0, 0]),
      this.vectorField(`place rpy [${angle}]`, ['tasks', i, 'place', 'rpy'], [180, 0, 0]),
      this.numberField(`approach [${length}]`, ['tasks', i, 'approach'], 50),
      el(
        'div',
        { class: 'row' },
        button('remove task', () => doc.remove('tasks', i)),
      ),
      errorBox(section),
    );
    return fs;
  }

  // ---------------------------------------------------------------- the explicit program

  /// The program form (docs/task-file.md): one fieldset per step (movej, movel, grip, release,
  /// wait) with its target and per-move settings; steps are added, removed, moved up and down.
  renderProgram(form) {
    const doc = this.document;
    const program = doc.list('program');
    program.forEach((step, i) => form.append(this.stepFieldset(step, i, program.length)));
    const add = el('div', { class: 'row' }, el('span', { text: 'add ' }));
    for (const k of STEP_KINDS)
      add.append(
        button(k, () => doc.append('program', this.arm.step(k)), { dataset: { addStep: k } }),
      );
    form.append(add);
  }

  stepFieldset(step, i, count) {
    const doc = this.document;
    const kind = stepKind(step);
    const section = `program.${i}`;
    const fs = el('fieldset', { class: 'step', dataset: { section, step: String(i) } });
    const kindSelect = el(
      'select',
      { dataset: { stepKind: String(i) } },
      ...STEP_KINDS.map((k) => el('option', { value: k, selected: k === kind, text: k })),
    );
    kindSelect.addEventListener('change', () =>
      doc.replaceItem('program', i, this.arm.step(kindSelect.value)),
    );
    fs.append(el('legend', {}, `step ${i + 1} `, kindSelect));
    const base = ['program', i];
    if (kind === 'movej' || kind === 'movel') {
      this.targetFields(fs, step, [...base, kind], kind);
      const { length } = doc.units();
      const speedLabel = kind === 'movej' ? 'speed [0–1]' : `speed [${length}/s]`;
      fs.append(
        this.numberField(speedLabel, [...base, 'speed'], 'default', kind === 'movej' ? 0.05 : 5, {
          optional: true,
        }),
        this.optionalSelect(
          'profile',
          [...base, 'profile'],
          kind === 'movej' ? PROFILES : LINEAR_PROFILES,
        ),
      );
    } else if (kind === 'grip' || kind === 'release') {
      if (kind === 'grip') {
        const names = doc.list('objects').map((o) => o.name);
        fs.append(this.optionalSelect('object', [...base, 'grip'], names, '(any)', null));
      }
      fs.append(
        this.numberField('duration [s]', [...base, 'duration'], 'default', 0.1, { optional: true }),
      );
    } else if (kind === 'wait') {
      fs.append(this.numberField('wait [s]', [...base, 'wait'], 0.5, 0.1));
    }
    const row = el('div', { class: 'row' });
    if (kind === 'movej' || kind === 'movel') {
      const title =
        kind === 'movej'
          ? 'the joints of the arm as it stands'
          : 'the TCP pose of the arm as it stands';
      row.append(
        button('teach', () => this.onTeachStep(i), { title, dataset: { teachStep: String(i) } }),
      );
    }
    row.append(
      button('↑', () => doc.move('program', i, i - 1), {
        title: 'move up',
        disabled: i === 0,
        dataset: { stepUp: String(i) },
      }),
      button('↓', () => doc.move('program', i, i + 1), {
        title: 'move down',
        disabled: i === count - 1,
        dataset: { stepDown: String(i) },
      }),
      button('remove', () => doc.remove('program', i), { dataset: { stepRemove: String(i) } }),
    );
    fs.append(row, errorBox(section));
    return fs;
  }

  /// A move's target: a named pose, joints (movej) or a TCP pose {xyz, rpy, branch}.
  targetFields(fs, step, path, kind) {
    const doc = this.document;
    const { length, angle } = doc.units();
    const target = step[kind];
    const mode = targetMode(target);
    const modes =
      kind === 'movej' ? ['pose name', 'joints', 'TCP pose'] : ['pose name', 'TCP pose'];
    const select = el(
      'select',
      { dataset: { targetMode: String(path[1]) } },
      ...modes.map((m) => el('option', { value: m, selected: m === mode, text: m })),
    );
    select.addEventListener('change', () =>
      doc.set(path, this.arm.target(select.value), { structural: true }),
    );
    fs.append(field('target', select));
    if (mode === 'pose name') {
      fs.append(this.selectField('pose', path, doc.poseNames(this.robot()), 'home'));
    } else if (mode === 'joints') {
      const jointsPath = Array.isArray(target) ? path : [...path, 'joints'];
      fs.append(this.vectorField(`joints [${angle}]`, jointsPath, [0, 0, 0, 0, 0, 0]));
    } else {
      fs.append(
        this.vectorField(`xyz [${length}]`, [...path, 'xyz'], [0, 0, 0]),
        this.vectorField(`rpy [${angle}]`, [...path, 'rpy'], [180, 0, 0]),
      );
      if (kind === 'movej')
        fs.append(
          this.textField('branch', [...path, 'branch'], { optional: true, placeholder: 'nearest' }),
        );
    }
  }

  // ---------------------------------------------------------------- inputs bound to key paths

  /// parse(text) -> the value to set, or undefined to leave the document as it is. `input` and
  /// then `change` (on leaving the field) with the same value edit the document once.
  bindInput(input, path, parse) {
    const apply = () => {
      const value = parse(input.value);
      if (value !== undefined && value !== this.document.get(path)) this.document.set(path, value);
    };
    input.addEventListener('input', apply);
    input.addEventListener('change', apply);
    input.dataset.path = pathKey(path);
    return input;
  }

  /// optional: an empty field removes the key (the file's default applies).
  textField(label, path, { optional = false, placeholder = '' } = {}) {
    const doc = this.document;
    const input = el('input', { type: 'text', value: doc.get(path) ?? '', placeholder });
    this.bindInput(input, path, (v) => {
      if (!(optional && v === '')) return v;
      if (doc.get(path) !== undefined) doc.delete(path);
      return undefined;
    });
    return field(label, input);
  }

  numberField(label, path, fallback, step = 1, { optional = false } = {}) {
    const doc = this.document;
    const input = el('input', {
      type: 'number',
      step: String(step),
      value: doc.get(path) ?? '',
      placeholder: String(fallback),
    });
    this.bindInput(input, path, (v) => {
      if (optional && v === '' && doc.get(path) !== undefined) {
        doc.delete(path);
        return undefined;
      }
      return v === '' || !Number.isFinite(Number(v)) ? undefined : Number(v);
    });
    return field(label, input);
  }

  /// One number field per element of a vector of fallback.length.
  vectorField(label, path, fallback) {
    const doc = this.document;
    const box = el('span', { class: 'xyz' });
    const current = doc.get(path);
    fallback.forEach((placeholder, k) => {
      const value = Array.isArray(current) ? current[k] : undefined;
      const input = el('input', {
        type: 'number',
        step: '1',
        value: value ?? '',
        placeholder: String(placeholder),
      });
      const apply = () => {
        if (input.value === '' || !Number.isFinite(Number(input.value))) return;
        const vector = doc.get(path);
        const value = Number(input.value);
        if (!(Array.isArray(vector) && vector.length === fallback.length && vector[k] === value))
          doc.setElement(path, k, value, fallback);
      };
      input.addEventListener('input', apply);
      input.addEventListener('change', apply);
      input.dataset.path = pathKey([...path, k]);
      box.append(input);
    });
    return field(label, box);
  }

  selectField(label, path, options, fallback) {
    const value = this.document.get(path) ?? fallback ?? options[0];
    const select = el(
      'select',
      {},
      ...options.map((o) => el('option', { value: o, selected: o === value, text: o })),
    );
    if (!options.includes(value) && value !== undefined)
      select.prepend(el('option', { value, selected: true, text: value }));
    this.bindInput(select, path, (v) => v);
    return field(label, select);
  }

  /// true / false, `fallback` shown when the file does not say.
  booleanField(label, path, fallback) {
    const value = this.document.get(path) ?? fallback;
    const select = el(
      'select',
      {},
      ...[true, false].map((b) =>
        el('option', { value: String(b), selected: b === value, text: String(b) }),
      ),
    );
    this.bindInput(select, path, (v) => v === 'true');
    return field(label, select);
  }

  /// A select whose first option, `none`, removes the key (or sets `noneValue`).
  optionalSelect(label, path, options, none = '(motion)', noneValue = undefined) {
    const doc = this.document;
    const value = doc.get(path);
    const unset = value === undefined || value === null;
    const select = el(
      'select',
      {},
      el('option', { value: '', selected: unset, text: none }),
      ...options.map((o) => el('option', { value: o, selected: o === value, text: o })),
    );
    if (!unset && !options.includes(value))
      select.append(el('option', { value, selected: true, text: value }));
    select.addEventListener('change', () => {
      if (select.value !== '') doc.set(path, select.value);
      else if (noneValue === undefined) doc.delete(path);
      else doc.set(path, noneValue);
    });
    select.dataset.path = pathKey(path);
    return field(label, select);
  }

  // ---------------------------------------------------------------- errors

  clearErrors() {
    for (const e of $$('[data-error-for]', this.root)) e.textContent = '';
    for (const e of $$('[data-error-for-field]', this.root)) e.remove();
    for (const e of $$('.has-error', this.root)) e.classList.remove('has-error');
    for (const e of $$('[aria-invalid]', this.root)) e.removeAttribute('aria-invalid');
  }

  /// The inputs of a key path: the input itself, or every input below it ("tasks.0.place" ->
  /// its xyz and rpy fields). None: an empty list.
  inputsOf(path) {
    const key = pathKey(path);
    return $$('[data-path]', this.root).filter(
      (e) => e.dataset.path === key || e.dataset.path.startsWith(`${key}.`),
    );
  }

  /// Shows place.message at place.field: the one row of the form that holds it (or the closest
  /// enclosing key that has one: a key the form has no field for); a key whose inputs span
  /// several rows ("tasks[0].place": xyz and rpy) and an error without a field go to
  /// place.section's box. Returns where: 'field', 'section' or null.
  showError(place) {
    for (let n = place.field?.length ?? 0; n > 0; n--) {
      const path = place.field.slice(0, n);
      const inputs = this.inputsOf(path);
      if (inputs.length === 0) continue;
      const rows = new Set(inputs.map((input) => input.closest('.field')));
      const [row] = rows;
      if (rows.size !== 1 || !row) break;
      for (const input of inputs) input.setAttribute('aria-invalid', 'true');
      row.classList.add('has-error');
      row.after(
        el('div', {
          class: 'field-error',
          dataset: { errorForField: pathKey(path) },
          text: place.message,
        }),
      );
      row.closest('fieldset')?.classList.add('has-error');
      return 'field';
    }
    const box = place.section && $(`[data-error-for="${place.section}"]`, this.root);
    if (!box) return null;
    box.textContent = place.message;
    box.closest('fieldset')?.classList.add('has-error');
    return 'section';
  }
}
