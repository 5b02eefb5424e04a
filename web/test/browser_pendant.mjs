// The studio as a teach pendant (issue 16), in the browser test (browser_test.mjs runs these
// with its page and helpers): the views' definitions, the layout at 1000x700 and 1400x900, a
// failed plan marks the old plan stale and export CSV says why it cannot export, the
// simulation's result compact and near the top, IK with the task's tool, the Cartesian jog in
// the base and the tool frame and its stop, the timeline's bands and marks, and the export
// menu. Every wait is for a condition, never a fixed time.
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';

/// t: {page, check, waitFor, edit, shot, work, WAIT, pickplace, setExpectHttpErrors}.
export async function pendantChecks(t) {
  const { page, check, waitFor, edit, shot, work, WAIT } = t;

  await fileRoundTrip(t);

  // The default program, planned.
  await page.click('#reset-program');
  await waitFor(
    'the default program to load',
    () => document.querySelector('#program-source').textContent === 'task: default program',
  );
  await edit('loading the default program', async () => {});

  // Views: front = the camera on +x (y right, z up), side = on -y (x right, z up), top = above
  // (x right, y up), as `pickplace diagram --view` (src/viz/diagram.cpp).
  const expected = {
    front: { y: [1, 0], z: [0, 1] },
    side: { x: [1, 0], z: [0, 1] },
    top: { x: [1, 0], y: [0, 1] },
  };
  for (const [view, axes] of Object.entries(expected)) {
    await page.click(`button[data-view="${view}"]`);
    const screen = await page.evaluate(() => window.studio.screenAxes());
    const ok = Object.entries(axes).every(([k, [r, u]]) => {
      const [sr, su] = screen[k];
      return Math.abs(sr - r) < 0.02 && Math.abs(su - u) < 0.02;
    });
    check(
      `view ${view}: ${Object.entries(axes)
        .map(([k, [r]]) => `+${k} ${r ? 'right' : 'up'}`)
        .join(', ')}`,
      ok,
      JSON.stringify(screen),
    );
  }
  await page.click('button[data-view="iso"]');

  // Layout: every home-joint field inside the panel, the 3D view at least half the width, the
  // first plot on screen; at 1000x700 and at 1400x900 (screenshots of both).
  for (const [width, height] of [
    [1000, 700],
    [1400, 900],
  ]) {
    await page.setViewportSize({ width, height });
    await waitFor(
      `the layout at ${width}x${height}`,
      (w) =>
        window.innerWidth === w &&
        Math.abs(
          document.querySelector('#view canvas').clientWidth -
            document.querySelector('#view').clientWidth,
        ) <= 1,
      width,
    );
    const layout = await page.evaluate(() => {
      const side = document.querySelector('#side').getBoundingClientRect();
      const fields = [...document.querySelectorAll('input[data-path^="home."]')].map((e) =>
        e.getBoundingClientRect(),
      );
      const view = document.querySelector('#view').getBoundingClientRect();
      const plot = document.querySelector('#plots .plot')?.getBoundingClientRect();
      return {
        fields: fields.length,
        inside: fields.every((f) => f.left >= side.left && f.right <= side.right - 8),
        view: view.width,
        plotBottom: plot?.bottom ?? Infinity,
        height: window.innerHeight,
        width: window.innerWidth,
      };
    });
    check(
      `layout ${width}x${height}: six home fields inside the panel, 3D view >= half, a plot on screen`,
      layout.fields === 6 &&
        layout.inside &&
        layout.view >= layout.width / 2 &&
        layout.plotBottom <= layout.height,
      JSON.stringify(layout),
    );
    await shot(`10-layout-${width}x${height}.png`);
  }

  // A failed plan: the old path and plots marked stale, export CSV says why it cannot export;
  // planned again: not stale.
  t.setExpectHttpErrors(true);
  await edit(
    'place x 900 mm (out of reach, the old plan stays on screen)',
    () => page.fill('input[data-path="tasks.0.place.xyz.0"]', '900'),
    { error: true },
  );
  const stale = await page.evaluate(() => ({
    note: !document.querySelector('#stale-note').hidden,
    plots: document.querySelector('#plots').classList.contains('stale'),
    pane: document.querySelector('#view-pane').dataset.stale,
  }));
  check(
    'a failed plan marks the old path and plots stale',
    stale.note && stale.plots && stale.pane === 'true',
    JSON.stringify(stale),
  );
  await page.click('#export-csv');
  const why = await page.$eval('#file-message', (e) => (e.hidden ? '' : e.textContent));
  check(
    'export CSV of a task that does not plan says why',
    why.startsWith('export CSV: nothing to export') && why.includes('out of reach'),
    why.slice(0, 160),
  );
  await shot('11-stale.png');
  const cycle = await edit('place x back to 170 mm', () =>
    page.fill('input[data-path="tasks.0.place.xyz.0"]', '170'),
  );
  check(
    'planned again: nothing stale',
    cycle > 0 &&
      (await page.evaluate(
        () =>
          document.querySelector('#stale-note').hidden &&
          !document.querySelector('#plots').classList.contains('stale'),
      )),
  );

  // The simulation's result near the top (above the form), one line, normal events not red.
  await page.click('#simulate');
  await waitFor('the simulation to report the run', () =>
    /run (ok|failed)/.test(document.querySelector('#run-summary').textContent),
  );
  const run = await page.evaluate(() => {
    const box = document.querySelector('#run-summary');
    const headline = box.querySelector('.headline');
    return {
      above:
        box.getBoundingClientRect().top <
        document.querySelector('#program').getBoundingClientRect().top,
      headline: headline.textContent,
      ok: headline.classList.contains('good'),
      redNormal: [...box.querySelectorAll('li.bad')].filter((l) => l.dataset.event !== 'violation')
        .length,
    };
  });
  check(
    'the simulation result: above the form, one line, normal events not red',
    run.above && run.ok && run.headline.startsWith('run ok') && run.redNormal === 0,
    JSON.stringify(run),
  );

  // IK with the task's tool (60 mm along the flange's z): a typed target puts the TCP there.
  await edit('tool z 60 mm', () => page.fill('input[data-path="tool.xyz.2"]', '60'));
  await waitFor(
    'the page to take the task tool',
    () => Math.abs(window.studio.state.robot.tool.matrix[2][3] - 0.06) < 1e-12,
  );
  const target = { x: 170, y: 0, z: 30, roll: 180, pitch: 0, yaw: 0 };
  for (const [k, v] of Object.entries(target))
    await page.fill(`input[data-target="${k}"]`, String(v));
  await page.click('#solve');
  await waitFor(
    'the IK answer to (170, 0, 30) mm with the 60 mm tool',
    () => document.querySelector('#ik-status').dataset.state === 'solved',
  );
  const readout = () =>
    page.$$eval('#tcp td[data-k]', (cells) =>
      Object.fromEntries(cells.map((c) => [c.dataset.k, Number(c.textContent)])),
    );
  const solved = await readout();
  const angle = (a, b) => Math.abs(((((a - b) % 360) + 540) % 360) - 180);
  check(
    'IK with a 60 mm task tool puts the TCP where it was typed',
    ['x', 'y', 'z'].every((k) => Math.abs(solved[k] - target[k]) <= 0.0011) &&
      ['roll', 'pitch', 'yaw'].every((k) => angle(solved[k], target[k]) <= 0.0011),
    JSON.stringify(solved),
  );

  // Cartesian jog: +10 mm in x, base frame: the readout moves by 10.000 mm in x, y, z and the
  // orientation unchanged; in the tool frame: 10.000 mm along the tool's x axis. A start away
  // from the singularities (the home pose has the wrist stretched).
  await page.evaluate(() => window.studio.setJoints([0.3, 0.2, 1.2, 0.2, -0.7, 0.4]));
  const jog = async (axis, what) => {
    const count = await page.$eval('#jog-status', (e) => Number(e.dataset.count ?? 0));
    await page.click(`button[data-jog="${axis}"]`);
    await waitFor(
      `the jog ${what}`,
      (n) => {
        const s = document.querySelector('#jog-status');
        return Number(s.dataset.count ?? 0) > n && s.dataset.state !== 'moving';
      },
      count,
    );
    return page.$eval('#jog-status', (e) => ({ state: e.dataset.state, text: e.textContent }));
  };
  await page.fill('input[data-jog-step]', '10');
  await page.selectOption('select[data-jog-frame]', 'base');
  const r0 = await readout();
  const base = await jog('+x', '+x 10 mm in the base frame');
  const r1 = await readout();
  const delta = Object.fromEntries(Object.keys(r0).map((k) => [k, r1[k] - r0[k]]));
  check(
    'jog +x 10 mm (base): the readout moves 10.000 mm in x, y, z and orientation unchanged',
    base.state === 'moved' &&
      Math.abs(delta.x - 10) <= 0.0011 &&
      Math.abs(delta.y) <= 0.0011 &&
      Math.abs(delta.z) <= 0.0011 &&
      ['roll', 'pitch', 'yaw'].every((k) => angle(r1[k], r0[k]) <= 0.0011),
    `${base.state}: ${JSON.stringify(delta)}`,
  );
  await page.selectOption('select[data-jog-frame]', 'tool');
  // The tool's x axis in the world, from the TCP matrix (column-major elements 0, 1, 2).
  const toolX = await page.evaluate(() => window.studio.state.kin.tcp.elements.slice(0, 3));
  const tool = await jog('+x', '+x 10 mm in the tool frame');
  const r2 = await readout();
  const moved = ['x', 'y', 'z'].map((k) => r2[k] - r1[k]);
  check(
    'jog +x 10 mm (tool): the readout moves 10.000 mm along the tool x axis, orientation unchanged',
    tool.state === 'moved' &&
      moved.every((d, i) => Math.abs(d - 10 * toolX[i]) <= 0.0011) &&
      ['roll', 'pitch', 'yaw'].every((k) => angle(r2[k], r1[k]) <= 0.0011),
    `${tool.state}: ${JSON.stringify(moved)} vs ${JSON.stringify(toolX.map((v) => 10 * v))}`,
  );
  // Holding a button repeats the step: held until three more steps moved, each 1 mm down (away
  // from the stretched arm: the pose is a few mm from the reach up).
  await page.fill('input[data-jog-step]', '1');
  await page.selectOption('select[data-jog-frame]', 'base');
  const h0 = await readout();
  const [n0, m0] = await page.$eval('#jog-status', (e) => [
    Number(e.dataset.count ?? 0),
    Number(e.dataset.moved ?? 0),
  ]);
  const box = await page.locator('button[data-jog="-z"]').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await waitFor(
    'three repeats of a held -z',
    (m) => Number(document.querySelector('#jog-status').dataset.moved) >= m + 3,
    m0,
  );
  await page.mouse.up();
  await waitFor(
    'the held jog to stop after its release',
    () => document.querySelector('#jog-status').dataset.state !== 'moving',
  );
  const held = await page.$eval('#jog-status', (e) => ({
    answers: Number(e.dataset.count),
    moved: Number(e.dataset.moved ?? 0),
    state: e.dataset.state,
    text: e.textContent,
  }));
  const h1 = await readout();
  const steps = held.moved - m0;
  check(
    'holding -z repeats the step: z moves 1.000 mm down per step that moved, x and y stay',
    steps >= 3 &&
      Math.abs(h0.z - h1.z - steps) <= 0.0011 * steps &&
      Math.abs(h1.x - h0.x) <= 0.0011 &&
      Math.abs(h1.y - h0.y) <= 0.0011,
    `${held.answers - n0} answers, ${steps} moved, last ${held.state}: ${held.text}; z ${h0.z} -> ${h1.z}`,
  );
  const qBefore = await page.evaluate(() => window.studio.state.q);
  await page.fill('input[data-jog-step]', '900');
  await page.selectOption('select[data-jog-frame]', 'base');
  const far = await jog('+x', '+x 900 mm (out of reach)');
  const qAfter = await page.evaluate(() => window.studio.state.q);
  check(
    'a jog out of reach stops with a message and leaves the arm',
    far.state === 'stopped' &&
      far.text.startsWith('jog stopped') &&
      qAfter.every((v, i) => v === qBefore[i]),
    far.text,
  );
  await page.fill('input[data-jog-step]', '10');
  await shot('12-jogged.png');
  await edit('tool z back to 0', () => page.fill('input[data-path="tool.xyz.2"]', '0'));

  // Timeline: a band per stage with its name, gripper marks; a violation mark (the run answered
  // by the test) seeks playback to its time; the stage name beside the 3D view follows.
  const bands = await page.$$eval('#timeline .band', (bs) => bs.map((b) => b.textContent));
  const stages = await page.evaluate(() => window.studio.program.plan.stages.map((s) => s.name));
  const gripperMarks = await page.$$eval('#timeline .mark[data-kind="gripper"]', (ms) => ms.length);
  check(
    'timeline: a named band per stage, a mark per gripper event',
    JSON.stringify(bands) === JSON.stringify(stages) && gripperMarks >= 2,
    `${bands.length} bands, ${gripperMarks} gripper marks`,
  );
  const violationAt = 1.234;
  await page.route('**/api/simulate', async (route) => {
    const real = await route.fetch();
    const answer = await real.json();
    answer.run.ok = false;
    const violation = {
      t: violationAt,
      event: 'violation',
      object: 'cube',
      message: 'a violation the test made',
      stage: 1,
    };
    answer.run.violations = [violation];
    answer.run.events.push(violation);
    await route.fulfill({ response: real, json: answer });
  });
  try {
    await page.click('#simulate');
    await waitFor('the violation mark', () =>
      document.querySelector('#timeline .mark[data-kind="violation"]'),
    );
  } finally {
    await page.unroute('**/api/simulate');
  }
  await page.evaluate(() => window.studio.playback.seek(0));
  await page.click('#timeline .mark[data-kind="violation"]');
  await waitFor(
    'playback at the violation',
    (at) => Math.abs(Number(document.querySelector('#time').dataset.time) - at) < 1e-9,
    violationAt,
  );
  const stageShown = await page.evaluate(() => ({
    name: document.querySelector('#stage-name').textContent,
    expected: window.studio.program.plan.stages[window.studio.playback.stageAt(1.234)].name,
  }));
  check(
    'clicking a violation mark moves playback to its time; the stage name beside the view',
    stageShown.name === stageShown.expected && stageShown.name.length > 0,
    JSON.stringify(stageShown),
  );
  const runText = await page.$eval('#run-summary .headline', (e) => e.textContent);
  check(
    'a failed run: one headline with the count, the violation in the list only',
    runText.startsWith('run failed · 1 violation') &&
      !runText.includes('a violation the test made'),
    runText,
  );
  await shot('13-timeline.png');

  // Why it cannot reach: the least manipulability marked in 3D on the path (and on the
  // timeline), the reach envelope on demand with its section at the target's height.
  const singular = await page.evaluate(() => {
    const plan = window.studio.program.plan;
    const s = window.studio.reach.singularity;
    const a = plan.answer;
    const i = a.samples.t.reduce(
      (best, t, k) =>
        Math.abs(t - a.min_manipulability_t) < Math.abs(a.samples.t[best] - a.min_manipulability_t)
          ? k
          : best,
      0,
    );
    return {
      at: s?.position,
      expected: a.samples.tcp[i],
      label: document.querySelector('.singularity-label')?.textContent ?? '',
      mark: document.querySelectorAll('#timeline .mark[data-kind="singularity"]').length,
      value: a.min_manipulability,
    };
  });
  check(
    'the least manipulability marked in 3D on the path and on the timeline',
    JSON.stringify(singular.at) === JSON.stringify(singular.expected) &&
      singular.label.includes(singular.value.toExponential(2)) &&
      singular.mark === 1,
    JSON.stringify(singular),
  );
  await page.check('#show-reach');
  await waitFor('the reach envelope', () => window.studio.reach?.sectionCount > 0);
  const envelope = await page.evaluate(() => {
    const r = window.studio.reach;
    let far = 0;
    for (let k = 0; k < r.points.length; k += 3)
      far = Math.max(far, Math.hypot(r.points[k], r.points[k + 1]));
    return { n: r.points.length / 3, section: r.sectionCount, far, z: r.height };
  });
  check(
    'the reach envelope: 6000 FK samples, a section at the height, reaching past 170 mm',
    envelope.n === 6000 && envelope.section > 10 && envelope.far > 0.17 && envelope.far < 1,
    JSON.stringify(envelope),
  );
  await shot('15-reach.png');
  await page.uncheck('#show-reach');

  // Targets in 3D: a labelled frame per move; a click on the place target selects it (the form
  // at its field); dragged 10 mm in +x (as the gizmo moves it), the task's place x changes by
  // 10 mm, the plan follows and the saved YAML has it.
  await page.uncheck('#show-target'); // the IK target's gizmo off: the click is the target's
  await page.click('button[data-view="iso"]');
  await edit('place at (3.5, 170, 20) mm', async () => {
    await page.fill('input[data-path="tasks.0.place.xyz.0"]', '3.5');
    await page.fill('input[data-path="tasks.0.place.xyz.1"]', '170');
    await page.fill('input[data-path="tasks.0.place.xyz.2"]', '20');
  });
  const targets = await page.evaluate(() => window.studio.targets.list());
  const place = targets.find((x) => x.name === 'approach place');
  check(
    'targets: a frame per move, the pick and place editable',
    targets.length >= 6 &&
      place?.editable &&
      targets.find((x) => x.name === 'approach pick')?.editable,
    targets.map((x) => `${x.name}${x.editable ? '*' : ''}`).join(', '),
  );
  await waitFor(
    'a label per target',
    (n) => document.querySelectorAll('.target-label').length === n,
    targets.length,
  );
  const at = await page.evaluate((s) => window.studio.targets.screenPosition(s), place.stage);
  await page.mouse.click(at[0], at[1]);
  await waitFor('the place target selected, the form at its field', () =>
    document.querySelector('.field.picked input[data-path="tasks.0.place.xyz.0"]'),
  );
  const x0 = Number(await page.inputValue('input[data-path="tasks.0.place.xyz.0"]'));
  const c0 = await page.evaluate(() => window.studio.program.plan.duration);
  const c1 = await edit('the place target dragged 10 mm in +x', () =>
    page.evaluate(() => window.studio.targets.dragBy([0.01, 0, 0])),
  );
  const x1 = Number(await page.inputValue('input[data-path="tasks.0.place.xyz.0"]'));
  const [saved] = await Promise.all([
    page.waitForEvent('download', WAIT),
    page.click('#save-yaml'),
  ]);
  const savedPath = join(work, 'dragged.yaml');
  await saved.saveAs(savedPath);
  const savedText = readFileSync(savedPath, 'utf8');
  check(
    'a dragged target changes the task: place x + 10 mm, replanned, in the saved YAML',
    Math.abs(x1 - x0 - 10) < 1e-9 &&
      c1 > 0 &&
      c1 !== c0 &&
      /13\.5\s*,\s*170\s*,\s*20\b/.test(savedText),
    `x ${x0} -> ${x1}, cycle ${c0} -> ${c1} s`,
  );
  await shot('14-targets.png');
  await edit('place x back', () => page.fill('input[data-path="tasks.0.place.xyz.0"]', String(x0)));
  await page.click('button[data-view="iso"]');

  // The export menu: URScript and KUKA KRL (.src and .dat) downloads of the planned cycle.
  await page.selectOption('#export-format', 'urscript');
  const [script] = await Promise.all([
    page.waitForEvent('download', WAIT),
    page.click('#export-program'),
  ]);
  const scriptPath = join(work, script.suggestedFilename());
  await script.saveAs(scriptPath);
  const scriptText = readFileSync(scriptPath, 'utf8');
  check(
    'export program: URScript',
    script.suggestedFilename() === 'pickplace.script' && /movej\(\[/.test(scriptText),
    `${script.suggestedFilename()}, ${scriptText.length} bytes`,
  );
  await page.selectOption('#export-format', 'krl');
  // Both downloads of one click, collected as they come (bounded: a wait that expires fails).
  const both = new Promise((resolve, reject) => {
    const got = [];
    const bound = setTimeout(
      () => reject(new Error(`waited ${WAIT.timeout / 1000} s for the .src and .dat downloads`)),
      WAIT.timeout,
    );
    const on = (d) => {
      got.push(d);
      if (got.length < 2) return;
      clearTimeout(bound);
      page.off('download', on);
      resolve(got);
    };
    page.on('download', on);
  });
  await page.click('#export-program');
  const names = (await both).map((d) => d.suggestedFilename()).sort();
  check(
    'export program: KRL gives .src and .dat',
    JSON.stringify(names) === '["pickplace.dat","pickplace.src"]',
    JSON.stringify(names),
  );
}

/// A task file of the user's, with comments and its own key order: an error in it is shown at
/// the line and column `pickplace plan` names; fixed in the form, edited and saved, the file
/// comes back with its comments, key order and formatting, only the edited values changed.
async function fileRoundTrip({ page, check, waitFor, edit, work, WAIT, pickplace, ...t }) {
  t.setExpectHttpErrors(true); // the file's first plan is an error answer (422)
  const lines = [
    '# my cell (comments, blank lines and this key order must survive a save)',
    "robot: seed6r        # the report's arm",
    'units: {length: mm, angle: deg}',
    '',
    'objects:',
    '  - name: cube       # 20 mm',
    '    size: [20, 20, 20]',
    '    at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}',
    '    color: "#ff8800"   # how the studio draws it',
    '',
    '# the one task',
    'tasks:',
    '  - pick: cube',
    '    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}',
    '    approach: -5     # a bad value: the error is at this line',
    '',
    'frames:',
    '  tray: {xyz: [0, 150, 0], rpy: [0, 0, 30]}   # a work-object frame',
    'poses:',
    '  ready: [0, -10, 30, 0, 70, 0]',
    'checks: {attach_distance: 2}',
    'io: {gripper_close: 3}',
    '',
  ];
  const name = 'commented.yaml';
  const file = join(work, name);
  writeFileSync(file, lines.join('\n'));
  let cli = '';
  try {
    execFileSync(resolve(pickplace), ['plan', name], { cwd: work, stdio: 'pipe' });
  } catch (e) {
    cli = String(e.stderr ?? e.message);
  }
  const where = /commented\.yaml:\d+:\d+/.exec(cli)?.[0] ?? '(the CLI names no line)';
  await page.setInputFiles('#file', file);
  await waitFor(
    `${name} to load`,
    (n) => document.querySelector('#program-source').textContent === `task: ${n}`,
    name,
  );
  await edit(`loading ${name} (approach -5 mm)`, async () => {}, { error: true });
  const shown = await page.textContent('#plan-summary');
  check(
    `an error of a loaded file at the file's own line, as the CLI: ${where}`,
    where.startsWith('commented.yaml:15:') && shown.includes(where),
    `page: ${shown.slice(0, 160)} | cli: ${cli.split('\n')[0]}`,
  );
  // The whole file in the form: every number, text and vector of the document has its field.
  const missing = await page.evaluate(() => {
    const bound = new Set(
      [...document.querySelectorAll('#program [data-path]')].map((e) => e.dataset.path),
    );
    const out = [];
    const walk = (v, path) => {
      if (v === null || v === undefined) return;
      if (Array.isArray(v) && v.every((x) => typeof x === 'number')) {
        if (!v.every((_, i) => bound.has([...path, i].join('.')))) out.push(path.join('.'));
      } else if (typeof v === 'object') {
        for (const [k, x] of Object.entries(v)) walk(x, [...path, k]);
      } else if (path.join('.') !== 'robot' && !bound.has(path.join('.'))) out.push(path.join('.'));
    };
    walk(window.studio.program.document.data, []);
    return out;
  });
  check(
    'the whole task file in the form: frames, poses, checks, io and the rest each have a field',
    missing.length === 0,
    `no field for: ${missing.join(', ')}`,
  );
  await edit('approach 40 mm', () => page.fill('input[data-path="tasks.0.approach"]', '40'));
  // Planned: the object in the colour the file gives, labelled with its name.
  const drawn = await page.evaluate(() => ({
    color: window.studio.objectColor('cube'),
    labels: [...document.querySelectorAll('.object-label')].map((e) => e.textContent),
  }));
  check(
    "an object in the file's colour (#ff8800), labelled with its name",
    drawn.color === 'ff8800' && drawn.labels.includes('cube'),
    JSON.stringify(drawn),
  );
  await edit('frame tray y 140 mm', () => page.fill('input[data-path="frames.tray.xyz.1"]', '140'));
  await edit('place y 160 mm', () => page.fill('input[data-path="tasks.0.place.xyz.1"]', '160'));
  const [download] = await Promise.all([
    page.waitForEvent('download', WAIT),
    page.click('#save-yaml'),
  ]);
  const savedPath = join(work, 'saved-commented.yaml');
  await download.saveAs(savedPath);
  const saved = readFileSync(savedPath, 'utf8');
  const expected = lines.slice();
  expected[13] = '    place: {xyz: [0, 160, 0], rpy: [180, 0, 0]}';
  expected[14] = '    approach: 40     # a bad value: the error is at this line';
  expected[17] = '  tray: {xyz: [0, 140, 0], rpy: [0, 0, 30]}   # a work-object frame';
  check(
    'save YAML keeps the comments, key order and formatting; only the edited values change',
    download.suggestedFilename() === name && saved === expected.join('\n'),
    saved,
  );
}
