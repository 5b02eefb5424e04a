// The program panel: the task document (task_document.js) edited in the form (task_form.js),
// replanned on every edit (replanner.js), its plan or its error under the form
// (plan_summary.js, error_place.js), teach (teach.js), files in and out (task_files.js) and
// simulate (simulation.js). This file only wires them together; main.js talks to it.
import { errorPlace } from './error_place.js';
import { PlanSummary, normalizePlan, sceneObjects, sceneObstacles } from './plan_summary.js';
import { Replanner } from './replanner.js';
import { simulate } from './simulation.js';
import { TaskDocument } from './task_document.js';
import { TaskFiles } from './task_files.js';
import { TaskForm } from './task_form.js';
import { Arm, teachStep, teachTask } from './teach.js';
import { $, fmt, setStatus, showBanner, clearBanner } from './ui.js';

// Edits in quick succession plan once: this long after the last one.
const REPLAN_DELAY_MS = 120;
// Every edit replans with about 1000 samples (every k-th and every stage boundary), each value
// rounded to 1e-6 of its SI unit (rad, m, s): a seventh of the text of the full answer, which
// only "export JSON" asks for. bench/studio_bench.cpp measures this request.
const PLAN_PATH = '/api/plan?max_samples=1000&decimals=6';

export class Program {
  /// onPlanned(plan): a plan of the document as it stands; onSceneOnly(tableZ, objects,
  /// obstacles): the scene of a document that did not plan; onStale(): the plan shown is no longer the
  /// document's (its edit did not plan); onRun(run): a simulated run; getTcp, getJoints: the
  /// arm as the page shows it; seek(t): playback to time t [s].
  constructor({ robot, onPlanned, onSceneOnly, onStale, onRun, getTcp, getJoints, seek }) {
    this.robot = robot;
    this.onPlanned = onPlanned;
    this.onSceneOnly = onSceneOnly;
    this.onStale = onStale;
    this.failed = null; // the error the document as it stands answers, or null
    this.plan = null;
    const document = new TaskDocument();
    this.document = document;
    this.arm = new Arm({ getJoints, getTcp, document });
    this.form = new TaskForm({
      root: $('#program'),
      document,
      arm: this.arm,
      robot: () => this.plan?.robot ?? this.robot,
      onTeachStep: (i) => teachStep(document, this.arm, i),
    });
    this.summary = new PlanSummary({ seek });
    this.files = new TaskFiles({ document, whyNot: () => this.failed });
    this.replanner = new Replanner({
      document,
      path: PLAN_PATH,
      delayMs: REPLAN_DELAY_MS,
      onEdited: () => setStatus('edited: planning…'),
      onPlanned: (answer, revision) => this.showPlan(answer, revision),
      onFailed: (error, revision) => this.showError(error, revision),
    });
    document.onChange(({ replaced }) => {
      if (!replaced) return;
      $('#program-source').textContent = `task: ${document.source}`;
      // The last run was of another task.
      $('#run-summary').textContent = '';
      $('#run-summary').className = '';
    });

    $('#load-yaml').addEventListener('click', () => $('#file').click());
    $('#file').addEventListener('change', async (e) => {
      await this.files.load(e.target.files[0]);
      e.target.value = '';
    });
    $('#save-yaml').addEventListener('click', () => this.files.saveYaml());
    $('#export-csv').addEventListener('click', () => this.files.exportCsv());
    $('#export-json').addEventListener('click', () => this.files.exportJson());
    $('#export-program').addEventListener('click', () =>
      this.files.exportProgram($('#export-format').value),
    );
    $('#reset-program').addEventListener('click', () => this.files.loadDefault());
    $('#simulate').addEventListener('click', () => simulate(document, { seek, onRun }));
    $('#teach-pick').addEventListener('click', () => this.teach('pick'));
    $('#teach-place').addEventListener('click', () => this.teach('place'));
  }

  /// The start-up task, planned: resolves once its plan (or its error) is shown.
  async init() {
    await this.files.loadStartup();
    await this.replanner.now();
  }

  /// The body the page plans with (the task document, or its edit envelope for a loaded
  /// file: TaskDocument.body), the request's path, and which revision of the document the
  /// shown answer belongs to (for the console and the browser test).
  get doc() {
    return this.document.body();
  }
  get planPath() {
    return PLAN_PATH;
  }
  get revision() {
    return this.document.revision;
  }
  get answeredRevision() {
    return this.replanner.answeredRevision;
  }

  teach(which) {
    const why = teachTask(this.document, this.arm, which, this.form.selectedTask);
    if (why) showBanner(why);
  }

  showPlan(answer, revision) {
    this.plan = normalizePlan(answer, this.robot);
    // A plan that collides is shown (to play back and mend) but is no cycle to export.
    this.failed = this.plan.collides ? (this.plan.collision?.message ?? 'the plan collides') : null;
    this.form.clearErrors();
    clearBanner();
    this.summary.showPlan(this.plan, revision, this.document.list('tasks').length > 1);
    this.onPlanned(this.plan);
    setStatus(`planned in ${fmt(answer.planning_time_ms ?? NaN, 1)} ms`);
  }

  /// The error at its field or section and its stage (error_place.js), the scene it has.
  showError(error, revision) {
    const explicitProgram = Array.isArray(this.document.data.program);
    const place = errorPlace(error.body, { message: error.message, explicitProgram });
    this.failed = place.message;
    // The path and plots on screen are the last plan's, not this document's.
    if (this.plan) this.onStale?.();
    this.form.clearErrors();
    this.form.showError(place);
    this.summary.showError(place, revision);
    const scene = error.body?.scene;
    if (scene) this.onSceneOnly(scene.table_z, sceneObjects(scene), sceneObstacles(scene));
    setStatus(error.status ? `error ${error.status}` : 'error');
  }

  highlightStage(index) {
    this.summary.highlightStage(index);
  }
}
