// Files in and out of the task document: load a task file (the server parses it: the browser
// never re-implements the task file's rules), the default program, save YAML, export the plan
// as CSV (the CLI's `plan --csv`) and as JSON (the whole /api/plan answer, every sample).
import { api } from './api.js';
import { $, download, showBanner } from './ui.js';

export class TaskFiles {
  /// whyNot(): why the document as it stands does not plan (its error), or null.
  constructor({ document, whyNot = () => null }) {
    this.document = document;
    this.whyNot = whyNot;
  }

  /// The task the server was started with (or the default program).
  async loadStartup() {
    const task = await api('/api/task');
    this.document.replace(task.document, task.source, task.yaml);
  }

  async loadDefault() {
    const task = await api('/api/task?default=1');
    this.document.replace(task.document, 'default program', task.yaml);
  }

  /// A file the user picked: parsed by the server, then the document.
  async load(file) {
    if (!file) return;
    try {
      const text = await file.text();
      const task = await api('/api/task/parse', text, { contentType: 'text/yaml' });
      // A YAML file is edited in place; a JSON one is the document as it stands.
      const yaml = text.trimStart().startsWith('{') ? null : text;
      this.document.replace(task.document, file.name, yaml);
    } catch (e) {
      showBanner(`${file.name}: ${e.message}`);
    }
  }

  async saveYaml() {
    const source = this.document.source;
    const name =
      source.endsWith('.yaml') || source.endsWith('.yml') ? source.split('/').pop() : 'task.yaml';
    await this.save('save', '/api/task/yaml', name, 'text/yaml', (answer) => answer.yaml);
  }

  /// The plan's samples; a document that does not plan has none: the message says why.
  exportCsv() {
    const why = this.whyNot();
    if (why) {
      showMessage(`export CSV: nothing to export, the task does not plan: ${why}`);
      return Promise.resolve();
    }
    return this.save('export CSV', '/api/plan/csv', 'plan.csv', 'text/csv');
  }

  /// The full answer of /api/plan (every sample), as the plan the studio shows.
  exportJson() {
    return this.save('export JSON', '/api/plan', 'plan.json', 'application/json');
  }

  /// The planned cycle as a program for the robot's controller (POST /api/export, docs/export.md):
  /// urscript, rapid, krl (two files: .src and .dat) or jointtrajectory, named after the task.
  async exportProgram(format) {
    const why = this.whyNot();
    if (why) {
      showMessage(`export ${format}: nothing to export, the task does not plan: ${why}`);
      return;
    }
    const name = programName(this.document.source);
    const parts = format === 'krl' ? ['src', 'dat'] : [''];
    const extension = { urscript: 'script', rapid: 'mod', krl: '', jointtrajectory: 'json' }[
      format
    ];
    for (const part of parts) {
      const query = `format=${format}&name=${name}${part ? `&part=${part}` : ''}`;
      const file = `${name}.${part || extension}`;
      const type = format === 'jointtrajectory' ? 'application/json' : 'text/plain';
      if (!(await this.save(`export ${format}`, `/api/export?${query}`, file, type))) return;
    }
  }

  /// Posts the document to `path` and downloads the answer (as text, or what `pick` takes from
  /// the JSON answer); a failure goes to the banner under `what`.
  async save(what, path, name, type, pick = null) {
    $('#file-message').hidden = true;
    try {
      const answer = await api(path, this.document.body(), { text: pick === null });
      download(name, pick ? pick(answer) : answer, type);
      return true;
    } catch (e) {
      showMessage(`${what}: ${e.message}`);
      return false;
    }
  }
}

/// A program name from the task's file name: its base name in [A-Za-z0-9_], at most 24
/// characters (KRL's limit), "pickplace" else.
function programName(source) {
  if (!/\.(ya?ml|json)$/.test(source ?? '')) return 'pickplace'; // the default program
  const base = (source ?? '')
    .split('/')
    .pop()
    .replace(/\.(ya?ml|json)$/, '');
  const name = base.replace(/[^A-Za-z0-9_]/g, '_').slice(0, 24);
  return /^[A-Za-z]/.test(name) ? name : 'pickplace';
}

/// A file action's failure: beside the buttons (#file-message) and in the banner.
function showMessage(text) {
  const box = $('#file-message');
  box.textContent = text;
  box.hidden = false;
  showBanner(text);
}
