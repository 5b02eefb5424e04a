// The replanner: every edit of the task document plans it again on the server (POST
// /api/plan), edits in quick succession plan once (debounced), and the page shows only the
// answer to the document as it stands.
//
// Stale answers: a request is made for one revision of the document. A new edit aborts the
// request in flight (AbortController: its answer would be stale) and, should an answer slip
// through anyway (it was already read when the edit came), the revision check drops it: an
// answer is applied only when its revision is still the document's. So the plan on screen is
// always the answer to the latest document, or there is none yet ("edited" in the status).
import { api } from './api.js';

export class Replanner {
  /// onEdited(revision): an edit is waiting for its plan; onPlanned(answer, revision) and
  /// onFailed(error, revision): the answer to the document at `revision`, which is current.
  constructor({ document, path, delayMs, onEdited, onPlanned, onFailed, request = api }) {
    this.document = document;
    this.path = path;
    this.delayMs = delayMs;
    this.onEdited = onEdited;
    this.onPlanned = onPlanned;
    this.onFailed = onFailed;
    this.request = request;
    this.timer = null;
    this.inFlight = null; // the AbortController of the request on its way
    this.answeredRevision = -1; // the revision the shown plan (or error) answers
    // What became of each request (the browser test waits on these).
    this.counts = { started: 0, applied: 0, aborted: 0, dropped: 0 };
    document.onChange(() => this.schedule());
  }

  /// True while the page owes an answer to the document as it stands.
  get pending() {
    return this.answeredRevision !== this.document.revision;
  }

  /// An edit: replan once the edits stop for `delayMs`.
  schedule() {
    this.abort();
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.now(), this.delayMs);
    this.onEdited?.(this.document.revision);
  }

  abort() {
    if (!this.inFlight) return;
    this.inFlight.abort();
    this.inFlight = null;
  }

  /// Plans the document now; resolves when the answer is shown or dropped.
  async now() {
    clearTimeout(this.timer);
    this.timer = null;
    this.abort();
    const revision = this.document.revision;
    const controller = new AbortController();
    this.inFlight = controller;
    this.counts.started++;
    let answer;
    let error = null;
    try {
      answer = await this.request(this.path, this.document.body(), { signal: controller.signal });
    } catch (e) {
      error = e;
    }
    if (controller.signal.aborted) {
      this.counts.aborted++;
      return;
    }
    this.inFlight = null;
    if (revision !== this.document.revision) {
      this.counts.dropped++;
      return;
    }
    this.counts.applied++;
    this.answeredRevision = revision;
    if (error) this.onFailed(error, revision);
    else this.onPlanned(answer, revision);
  }
}
