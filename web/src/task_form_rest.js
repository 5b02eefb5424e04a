// The rest of the task file in the form: every value of the document that the form's own
// fields do not show (frames, poses, table, checks, io, a pattern, a task's vias, keys a later
// version of the file adds) gets a field of its own, so nothing the CLI reads is hidden. A value
// inside an object, task or step goes into that item's fieldset; a top-level key gets a
// fieldset named after it (data-section = the key, for errors). Numbers, vectors of numbers
// and text are edited in place; a value of another shape is shown as its path and value.
import { pathKey } from './task_document.js';
import { $$, el } from './ui.js';

/// Items whose own fieldset (data-section "objects.0" ...) takes their remaining values.
const LISTS = ['objects', 'obstacles', 'tasks', 'program'];

/// The leaves of `value` below `path`: [path, value] of every number, text, boolean and vector
/// of numbers (a vector is one leaf).
function leaves(value, path, out = []) {
  if (value === null || value === undefined) return out;
  if (Array.isArray(value)) {
    if (value.length > 0 && value.every((v) => typeof v === 'number')) out.push([path, value]);
    else value.forEach((v, i) => leaves(v, [...path, i], out));
  } else if (typeof value === 'object') {
    for (const [k, v] of Object.entries(value)) leaves(v, [...path, k], out);
  } else {
    out.push([path, value]);
  }
  return out;
}

/// Adds the fields of every value `form` (a TaskForm) has not drawn.
export function renderRest(form) {
  const root = form.root;
  const doc = form.document;
  const bound = new Set($$('[data-path]', root).map((e) => e.dataset.path));
  const shown = (path) => {
    const key = pathKey(path);
    if (bound.has(key)) return true;
    for (const b of bound) if (b.startsWith(`${key}.`) || key.startsWith(`${b}.`)) return true;
    return false;
  };
  const sections = new Map(); // top-level key -> its fieldset
  for (const [path, value] of leaves(doc.data, [])) {
    // The robot's name is shown (not edited) in the robot, home, tool box.
    if (shown(path) || pathKey(path) === 'robot') continue;
    const inList = LISTS.includes(path[0]) && typeof path[1] === 'number';
    const section = inList ? `${path[0]}.${path[1]}` : String(path[0]);
    const label = (inList ? path.slice(2) : path).join('.');
    let box = root.querySelector(`fieldset[data-section="${section}"]`);
    if (!box) {
      box = sections.get(section);
      if (!box) {
        box = el(
          'fieldset',
          { class: 'rest', dataset: { section } },
          el('legend', { text: section }),
          el('div', { class: 'field-error', dataset: { errorFor: section } }),
        );
        sections.set(section, box);
        root.append(box);
      }
    }
    const input = fieldOf(form, label, path, value);
    input.classList.add('rest-field');
    // Before the item's buttons and error box: with the item's other fields.
    const tail = box.querySelector(':scope > .row, :scope > .field-error');
    box.insertBefore(input, tail);
  }
}

function fieldOf(form, label, path, value) {
  if (Array.isArray(value)) return form.vectorField(label, path, value.slice());
  if (typeof value === 'number') return form.numberField(label, path, value);
  if (typeof value === 'boolean') return form.booleanField(label, path, value);
  return form.textField(label, path);
}
