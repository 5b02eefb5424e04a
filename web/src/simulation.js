// Simulate: runs the task document's plan on the simulated arm (POST /api/simulate) and shows
// the result compactly near the top of the program panel: one line (ok, or how many
// violations), the events in a list that opens on demand (a violation red, a warning amber,
// every other event plain; a click jumps there), where each object ends. The run's events
// also go to the timeline (onRun).
import { api } from './api.js';
import { $, el, fmt } from './ui.js';

/// seek(t): playback to t [s]; onRun(run): the run's events (or null when it failed to run).
export async function simulate(document, { seek, onRun } = {}) {
  const box = $('#run-summary');
  box.textContent = 'simulating…';
  box.className = '';
  try {
    const { run } = await api('/api/simulate', document.body());
    box.textContent = '';
    const violations = run.violations?.length ?? 0;
    const shown = run.events.filter((e) => e.event !== 'start' && e.event !== 'end');
    const headline = run.ok
      ? `run ok · ${shown.length} events · ${run.warnings} warnings`
      : `run failed · ${violations} violation${violations === 1 ? '' : 's'} · ${run.warnings} warnings`;
    box.append(el('div', { class: `headline ${run.ok ? 'good' : 'bad'}`, text: headline }));
    const ends = run.objects.map((o) => {
      const p = o.final_pose.position.map((v) => fmt(v * 1000, 1)).join(', ');
      return `${o.name} ends at (${p}) mm, on ${o.resting_on ?? 'nothing'}`;
    });
    box.append(el('div', { class: 'ends', text: ends.join(' · ') }));
    const list = el('ul');
    for (const e of shown) {
      const kind = e.event === 'violation' ? 'bad' : e.event === 'warning' ? 'warn' : '';
      const text = `${fmt(e.t, 3)} s ${e.event}${e.object ? ` ${e.object}` : ''}${e.message ? `: ${e.message}` : ''}`;
      list.append(
        el('li', {
          class: kind,
          dataset: { t: String(e.t), event: e.event },
          text,
          onclick: () => seek?.(e.t),
        }),
      );
    }
    // Open at once when something went wrong: the violations are the list's red entries.
    box.append(el('details', { open: !run.ok }, el('summary', { text: 'events' }), list));
    onRun?.(run);
  } catch (e) {
    box.className = 'bad';
    box.textContent = `not simulated: ${e.message}`;
    onRun?.(null);
  }
}
