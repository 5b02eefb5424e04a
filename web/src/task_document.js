// The task document: the task file's own structure as JSON (docs/task-file.md), in the file's
// units, and the one place that changes it. No DOM: the form edits it, the replanner sends it.
//
// Every change bumps `revision` and tells the listeners; an answer of the server carries the
// revision it was asked for, so the page can tell an answer to the document as it stands from
// a stale one.

export const STEP_KINDS = ['movej', 'movel', 'grip', 'release', 'wait'];
/// An obstacle's shape keys (docs/task-file.md), one of them per obstacle.
export const OBSTACLE_KINDS = ['box', 'cylinder', 'sphere', 'mesh'];
/// The shape of each kind an obstacle becomes when the form switches it (the file's units).
const OBSTACLE_SHAPES = {
  box: () => [30, 30, 60],
  cylinder: () => ({ radius: 15, height: 60 }),
  sphere: () => ({ radius: 20 }),
};

/// The obstacle's shape key ('box' when it has none yet).
export function obstacleKind(obstacle) {
  return (
    OBSTACLE_KINDS.find((k) => obstacle && typeof obstacle === 'object' && k in obstacle) ?? 'box'
  );
}

/// A key path as an array: "tasks[0].place.xyz[1]" (the server's error fields) or
/// "tasks.0.place.xyz.1" (the form's data-path) -> ['tasks', 0, 'place', 'xyz', 1].
export function parsePath(text) {
  if (Array.isArray(text)) return text;
  const path = [];
  for (const part of String(text).split('.')) {
    const bracket = part.indexOf('[');
    const key = bracket < 0 ? part : part.slice(0, bracket);
    if (key !== '') path.push(/^\d+$/.test(key) ? Number(key) : key);
    if (bracket < 0) continue;
    for (const index of part.slice(bracket).matchAll(/\[(\d+)\]/g)) path.push(Number(index[1]));
  }
  return path;
}

/// The form's name of a path: ['tasks', 0, 'place'] -> "tasks.0.place".
export const pathKey = (path) => path.join('.');

export function getPath(doc, path) {
  return path.reduce(
    (node, key) => (node === undefined || node === null ? undefined : node[key]),
    doc,
  );
}

export function setPath(doc, path, value) {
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

export function deletePath(doc, path) {
  const parent = getPath(doc, path.slice(0, -1));
  if (parent && typeof parent === 'object') delete parent[path[path.length - 1]];
}

/// The step's action (docs/task-file.md: one of movej, movel, grip, release, wait).
export function stepKind(step) {
  if (typeof step === 'string') return step;
  return STEP_KINDS.find((k) => step && typeof step === 'object' && k in step) ?? 'wait';
}

/// "- grip" and "- release" as a mapping ({grip: null}), so the form can add a duration.
export function normalizeStep(step) {
  if (step === 'grip' || step === 'release') return { [step]: null };
  return step && typeof step === 'object' ? step : { wait: 0.5 };
}

/// How a move names its target: 'pose name', 'joints' or 'TCP pose'.
export function targetMode(target) {
  if (typeof target === 'string') return 'pose name';
  if (Array.isArray(target) || (target && typeof target === 'object' && 'joints' in target))
    return 'joints';
  return 'TCP pose';
}

export class TaskDocument {
  constructor() {
    this.data = {};
    this.source = '';
    this.original = null; // {yaml, source}: the user's file, when the document came from one
    this.revision = 0;
    this.listeners = [];
  }

  /// listener({ structural, replaced }): structural = the shape changed (the form draws itself
  /// again); replaced = a new document (loaded, the default).
  onChange(listener) {
    this.listeners.push(listener);
  }

  changed(structural, replaced = false) {
    this.revision++;
    for (const listener of this.listeners) listener({ structural, replaced });
  }

  /// A new document (loaded, parsed, the default): its program steps in their mapping form.
  /// yaml: the text it was read from; the server then reads every edit as that text edited in
  /// place (body()), so saving keeps the file's comments and key order and errors name its lines.
  replace(data, source, yaml = null) {
    this.data = data && typeof data === 'object' ? data : {};
    this.source = source;
    this.original = typeof yaml === 'string' ? { yaml, source } : null;
    if (Array.isArray(this.data.program)) this.data.program = this.data.program.map(normalizeStep);
    this.changed(true, true);
  }

  /// What the server is sent (docs/studio.md): the edit envelope {task, original} of a document
  /// read from a file, the document itself otherwise.
  body() {
    return this.original ? { task: this.data, original: this.original } : this.data;
  }

  get(path) {
    return getPath(this.data, path);
  }

  set(path, value, { structural = false } = {}) {
    setPath(this.data, path, value);
    this.changed(structural);
  }

  /// An element of a vector of n (xyz, rpy, joints): a vector that is missing or of another
  /// length becomes `fallback` first, so a partial edit is still a valid vector.
  setElement(path, k, value, fallback) {
    const vector = getPath(this.data, path);
    if (!Array.isArray(vector) || vector.length !== fallback.length)
      setPath(this.data, path, fallback.slice());
    this.set([...path, k], value);
  }

  /// Removes a key: the file's default applies.
  delete(path) {
    deletePath(this.data, path);
    this.changed(false);
  }

  units() {
    const u = this.data.units ?? {};
    return { length: u.length ?? 'mm', angle: u.angle ?? 'deg' };
  }

  // ---------------------------------------------------------------- lists: objects, tasks, steps

  list(key) {
    return Array.isArray(this.data[key]) ? this.data[key] : [];
  }

  append(key, item) {
    if (!Array.isArray(this.data[key])) this.data[key] = [];
    this.data[key].push(item);
    this.changed(true);
  }

  remove(key, index) {
    this.list(key).splice(index, 1);
    this.changed(true);
  }

  move(key, from, to) {
    const items = this.list(key);
    if (to < 0 || to >= items.length) return;
    const [item] = items.splice(from, 1);
    items.splice(to, 0, item);
    this.changed(true);
  }

  replaceItem(key, index, item) {
    this.list(key)[index] = item;
    this.changed(true);
  }

  addObject() {
    const n = this.list('objects').length + 1;
    this.append('objects', {
      name: `box${n}`,
      size: [20, 20, 20],
      at: { xyz: [150, -60 * n, 0], rpy: [180, 0, 0] },
    });
  }

  /// A new obstacle, a 30 x 30 x 60 box on the table (its z, else 0) behind the robot, away
  /// from the default cycle, named obstacleN (N: the first number no obstacle uses).
  addObstacle() {
    const names = new Set(this.list('obstacles').map((o) => o.name));
    let n = this.list('obstacles').length + 1;
    while (names.has(`obstacle${n}`)) n++;
    const z = Number.isFinite(this.data.table?.z) ? this.data.table.z : 0;
    this.append('obstacles', {
      name: `obstacle${n}`,
      box: [30, 30, 60],
      at: { xyz: [-200, -150, z] },
    });
  }

  /// Obstacle i becomes a `kind` (box, cylinder, sphere) of the default size: its other shape
  /// key goes, its name, `at` and colour stay.
  setObstacleKind(i, kind) {
    const obstacle = this.list('obstacles')[i];
    if (!obstacle || !OBSTACLE_SHAPES[kind]) return;
    for (const k of OBSTACLE_KINDS) delete obstacle[k];
    obstacle[kind] = OBSTACLE_SHAPES[kind]();
    this.changed(true);
  }

  addTask() {
    const name = this.list('objects')[0]?.name ?? 'cube';
    this.append('tasks', {
      pick: name,
      place: { xyz: [0, 170, 0], rpy: [180, 0, 0] },
      approach: 50,
    });
  }

  /// A file holds tasks or a program: an empty task list may become a program.
  toProgram() {
    delete this.data.tasks;
    this.data.program = [];
    this.changed(true);
  }

  /// Pose names a move may go to: the file's poses, home, the robot's named poses.
  poseNames(robot) {
    const names = new Set(Object.keys(this.data.poses ?? {}));
    names.add('home');
    for (const n of Object.keys(robot?.poses ?? {})) names.add(n);
    return [...names];
  }
}
