// The studio in a real browser: Debian's chromium, headless, driven by playwright-core.
//   node web/test/browser_test.mjs URL ARTIFACT_DIR PICKPLACE
// Checks: the page loads without console errors, the canvas is drawn, a joint slider changes
// the view and the TCP readout (against `pickplace fk`), editing a place pose replans and the
// cycle time changes, playback reaches the end with the object carried, the exported CSV equals
// `pickplace plan --csv` of the saved YAML, the explicit program form edited step by step, errors
// at their field, section and stage (the server's answer and the error contract), that a
// slow answer to an older document never replaces the answer to a newer one, the pendant
// (browser_pendant.mjs) and the cell's obstacles and collisions (browser_cell.mjs).
// Screenshots go to ARTIFACT_DIR. No timing checks, no fixed sleeps: every wait is for a
// condition (the page's answer to the edit the test made: window.studio.program.revision and
// answeredRevision), with a generous bound that names what it waited for when it expires.
import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, mkdirSync, readFileSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pendantChecks } from './browser_pendant.mjs';
import { cellChecks } from './browser_cell.mjs';

const [url, artifacts, pickplace] = process.argv.slice(2);
if (!url || !artifacts || !pickplace) {
  console.error('usage: browser_test.mjs URL ARTIFACT_DIR PICKPLACE');
  process.exit(2);
}
mkdirSync(artifacts, { recursive: true });
const work = mkdtempSync(join(tmpdir(), 'pickplace-browser-'));
// The bound of every wait: far above what a busy 2-core machine needs (a plan takes ~0.1 s).
const WAIT_MS = 60000;
const WAIT = { timeout: WAIT_MS };

let failures = 0;
function check(what, ok, detail = '') {
  console.log(`${ok ? 'ok' : 'FAIL'}: ${what}${detail ? ` (${detail})` : ''}`);
  if (!ok) failures++;
}

const consoleErrors = [];
// Chromium starts in ~2 s here, also with both cores busy; once in a few dozen starts on a
// loaded machine it hangs before it answers (seen: 180 s, then playwright's timeout). A start
// that has not answered in 60 s is killed (playwright does) and tried again, twice at most:
// that is the browser's start, not the page under test.
const LAUNCH_ATTEMPTS = 3;
async function launchBrowser() {
  for (let attempt = 1; ; attempt++) {
    try {
      return await chromium.launchPersistentContext(join(work, `profile-${attempt}`), {
        timeout: WAIT_MS,
        executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
        headless: true,
        viewport: { width: 1400, height: 900 },
        acceptDownloads: true,
        args: [
          '--headless',
          '--no-sandbox',
          '--use-angle=swiftshader',
          '--enable-unsafe-swiftshader',
          '--disable-background-networking',
          '--disable-component-update',
          '--disable-sync',
          '--no-first-run',
          '--disable-dev-shm-usage',
        ],
      });
    } catch (e) {
      const why = e.message.split('\n')[0];
      if (attempt === LAUNCH_ATTEMPTS)
        throw new Error(`chromium did not start (${attempt} attempts): ${why}`);
      console.log(
        `info: chromium did not start (attempt ${attempt} of ${LAUNCH_ATTEMPTS}): ${why}; trying again`,
      );
    }
  }
}
const context = await launchBrowser();
const page = context.pages()[0] ?? (await context.newPage());
page.setDefaultTimeout(WAIT.timeout);
// While a step provokes an error on purpose (a 422 plan), the browser's own "Failed to load
// resource" line for it is expected; every other console error fails the test.
let expectHttpErrors = false;
page.on('console', (m) => {
  if (m.type() !== 'error') return;
  if (expectHttpErrors && /Failed to load resource.*422/.test(m.text())) return;
  consoleErrors.push(m.text());
});
page.on('pageerror', (e) => consoleErrors.push(`pageerror: ${e.message}`));

const shot = (name) => page.screenshot({ path: join(artifacts, name) });
const cycleTime = () => page.$eval('#plan-summary', (e) => Number(e.dataset.cycleTime ?? NaN));

/// What the page is doing, for a wait that expired.
const pageState = () =>
  page
    .evaluate(() => {
      const p = window.studio?.program;
      return JSON.stringify({
        status: document.querySelector('#status')?.textContent,
        revision: p?.revision,
        answeredRevision: p?.answeredRevision,
        requests: p?.replanner?.counts,
        summary: document.querySelector('#plan-summary')?.textContent?.slice(0, 160),
        ik: document.querySelector('#ik-status')?.dataset.state,
      });
    })
    .catch((e) => `(page state unavailable: ${e.message})`);

/// Waits until predicate(arg) holds in the page; when the bound expires, the error says what
/// was waited for and what the page was doing.
async function waitFor(what, predicate, arg = null, timeout = WAIT_MS) {
  try {
    await page.waitForFunction(predicate, arg, { timeout });
  } catch (e) {
    throw new Error(
      `waited ${timeout / 1000} s for ${what}, in vain: ${await pageState()} (${e.message.split('\n')[0]})`,
    );
  }
}

/// Waits for the page to show the answer (a plan or an error) to the task document as it
/// stands now: after the edit the test just made.
const answered = (what) =>
  waitFor(`the answer to ${what}`, () => {
    const p = window.studio.program;
    return p.answeredRevision === p.revision;
  });

/// Makes an edit, waits for its answer and returns the cycle time [s]; the answer must be a
/// plan (or, with error: true, an error).
async function edit(what, action, { error = false } = {}) {
  await action();
  await answered(what);
  const bad = await page.$eval('#plan-summary', (e) => e.classList.contains('bad'));
  if (bad !== error) {
    const summary = await page.textContent('#plan-summary');
    throw new Error(
      `${what}: expected ${error ? 'an error' : 'a plan'}, the page shows: ${summary.slice(0, 200)}`,
    );
  }
  return cycleTime();
}

/// The server's answer to the page's document, asked again by the test (the page's request).
const serverAnswer = () =>
  page.evaluate(async () => {
    const { planPath, doc } = window.studio.program;
    const response = await fetch(planPath, {
      method: 'POST',
      headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify(doc),
    });
    return response.json();
  });

/// The page's plan requests (POST /api/plan?max_samples=...), for page.route.
const PLAN_ROUTE = (u) => u.pathname === '/api/plan' && u.search.includes('max_samples');
/// Makes an edit whose plan request the test answers with the error answer `body` (status
/// 422) instead of the server; waits for the page to show it.
async function editAnsweredWith(body, what, action) {
  await page.route(PLAN_ROUTE, (route) =>
    route.fulfill({
      status: 422,
      contentType: 'application/json',
      body: JSON.stringify({ status: 422, ...body }),
    }),
  );
  try {
    await edit(`${what} (answered by the test)`, action, { error: true });
  } finally {
    await page.unroute(PLAN_ROUTE);
  }
}
/// The error texts shown in a form section's fieldset, and the stages marked failed.
const errorsIn = (section) =>
  page.$$eval(`fieldset[data-section="${section}"] .field-error`, (es) =>
    es.map((e) => e.textContent).join(''),
  );
const failedStages = () =>
  page.$$eval('#stages li.failed', (ls) => ls.map((l) => [Number(l.dataset.stage), l.textContent]));
const errorAt = (selector) => page.$eval(selector, (e) => e.textContent).catch(() => null);

/// A fingerprint of the 3D canvas: how many distinct colours, and a hash of its pixels.
const canvasPrint = () =>
  page.evaluate(() => {
    const c = document.querySelector('#view canvas');
    const w = 200,
      h = Math.max(1, Math.round((200 * c.height) / c.width));
    const small = document.createElement('canvas');
    small.width = w;
    small.height = h;
    const ctx = small.getContext('2d');
    ctx.drawImage(c, 0, 0, w, h);
    const data = ctx.getImageData(0, 0, w, h).data;
    const colours = new Set();
    let hash = 0;
    for (let i = 0; i < data.length; i += 4) {
      const v = (data[i] << 16) | (data[i + 1] << 8) | data[i + 2];
      colours.add(v);
      hash = (hash * 31 + v) >>> 0;
    }
    return { colours: colours.size, hash, width: c.width, height: c.height };
  });
const waitFrame = () =>
  page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

function angleClose(a, b, tol) {
  const d = ((((a - b) % 360) + 540) % 360) - 180;
  return Math.abs(d) <= tol;
}

try {
  // 1. The page loads and plans the default program.
  await page.goto(url);
  await waitFor(
    'the studio to start and plan the default program',
    () =>
      window.studio?.ready === true &&
      window.studio.program.answeredRevision === window.studio.program.revision &&
      !Number.isNaN(Number(document.querySelector('#plan-summary')?.dataset.cycleTime)),
  );
  await waitFrame();
  check('banner hidden (no error message)', await page.$eval('#banner', (e) => e.hidden));
  const print0 = await canvasPrint();
  check(
    'canvas drawn',
    print0.width > 100 && print0.height > 100 && print0.colours > 20,
    `${print0.width}x${print0.height}, ${print0.colours} colours`,
  );
  check('six joint sliders', (await page.$$('input[type=range][data-joint]')).length === 6);
  await shot('01-loaded.png');

  // The edit round trip as the page makes it (fetch + JSON.parse), for the record: printed,
  // not checked (no timing checks). The page asks for thinned, rounded samples.
  const trip = await page.evaluate(async () => {
    const { planPath, doc } = window.studio.program;
    const body = JSON.stringify(doc);
    const times = [];
    let answer = null;
    for (let i = 0; i < 15; i++) {
      const t0 = performance.now();
      const response = await fetch(planPath, {
        method: 'POST',
        headers: { 'Content-Type': 'application/json' },
        body,
      });
      answer = await response.json();
      times.push(performance.now() - t0);
    }
    times.sort((a, b) => a - b);
    return {
      planPath,
      median: times[7],
      min: times[0],
      decimals: answer.sample_decimals,
      count: answer.sample_count,
      total: answer.samples_total,
    };
  });
  check(
    'the page asks for thinned samples rounded to 1e-6',
    trip.decimals === 6 && trip.count <= 1100 && trip.total > trip.count,
    JSON.stringify(trip),
  );
  console.log(
    `info: edit round trip in chromium (${trip.planPath}): median ${trip.median.toFixed(1)} ms, min ${trip.min.toFixed(1)} ms over 15`,
  );

  // No idle loop: nothing changes, nothing is drawn, over 30 animation frames of the browser
  // (a count of frames, not a time: a page that draws every frame draws 30 times).
  const renders0 = await page.evaluate(() => window.studio.renderCount);
  await page.evaluate(
    () =>
      new Promise((resolve) => {
        let frames = 0;
        const tick = () => (++frames >= 30 ? resolve() : requestAnimationFrame(tick));
        requestAnimationFrame(tick);
      }),
  );
  const renders1 = await page.evaluate(() => window.studio.renderCount);
  check('no render while idle', renders0 === renders1, `${renders0} -> ${renders1} over 30 frames`);

  // 2. Jog joint 2 to 30 deg and joint 3 to -20 deg: the view and the TCP readout change.
  const before = await page.$$eval('#tcp td[data-k]', (cells) =>
    Object.fromEntries(cells.map((c) => [c.dataset.k, Number(c.textContent)])),
  );
  // What dragging a slider does: its value changes and it fires `input`.
  const slide = (joint, value) =>
    page.$eval(
      `input[type=range][data-joint="${joint}"]`,
      (e, v) => {
        e.value = String(v);
        e.dispatchEvent(new Event('input', { bubbles: true }));
      },
      value,
    );
  await slide(2, 30);
  await slide(3, -20);
  await waitFrame();
  const print1 = await canvasPrint();
  check('slider changes the view', print1.hash !== print0.hash);
  const readout = await page.$$eval('#tcp td[data-k]', (cells) =>
    Object.fromEntries(cells.map((c) => [c.dataset.k, Number(c.textContent)])),
  );
  check(
    'slider changes the TCP readout',
    readout.x !== before.x || readout.z !== before.z,
    `x ${before.x} -> ${readout.x}, z ${before.z} -> ${readout.z}`,
  );
  const q = await page.evaluate(() => window.studio.state.q);
  const fk = JSON.parse(
    execFileSync(pickplace, ['fk', '--json', '--', ...q.map(String)]).toString(),
  );
  const rpyDeg = fk.rpy.map((v) => (v * 180) / Math.PI);
  const posOk = ['x', 'y', 'z'].every(
    (k, i) => Math.abs(readout[k] - fk.position[i] * 1000) <= 0.0011,
  );
  const rpyOk = ['roll', 'pitch', 'yaw'].every((k, i) => angleClose(readout[k], rpyDeg[i], 0.0011));
  check(
    'TCP readout equals `pickplace fk`',
    posOk && rpyOk,
    `readout ${JSON.stringify(readout)} vs fk ${fk.position.map((v) => (v * 1000).toFixed(3))} ${rpyDeg.map((v) => v.toFixed(3))}`,
  );
  const numberField = await page.inputValue('input[data-joint-number="2"]');
  check('number field follows the slider', Math.abs(Number(numberField) - 30) < 1e-9, numberField);
  await page.check('#show-frames');
  await waitFrame();
  check(
    'DH frame labels shown',
    await page.$$eval(
      '.frame-label',
      (ls) => ls.filter((l) => l.style.display !== 'none' && l.textContent === '{3}').length === 1,
    ),
  );
  await page.click('#dh-panel summary');
  check('DH table has six rows', (await page.$$('#dh tbody tr')).length === 6);
  await shot('02-jogged-frames.png');
  await page.uncheck('#show-frames');
  await page.click('#home');

  // 3. Edit the place pose: the plan follows and the cycle time changes.
  const cycle0 = await cycleTime();
  check('default program planned', cycle0 > 0, `cycle ${cycle0} s`);
  const cycle1 = await edit('place x -120 mm, y 120 mm', async () => {
    await page.fill('input[data-path="tasks.0.place.xyz.0"]', '-120');
    await page.fill('input[data-path="tasks.0.place.xyz.1"]', '120');
  });
  check(
    'editing the place pose replans, cycle time changes',
    cycle1 > 0 && cycle1 !== cycle0,
    `${cycle0} -> ${cycle1} s`,
  );
  await shot('03-replanned.png');

  // An unreachable place: the error appears in task 1's box, its failing stage is marked in
  // the stage list as the server's answer says, no blank page; then back.
  expectHttpErrors = true;
  await edit(
    'place x 900 mm (out of reach)',
    () => page.fill('input[data-path="tasks.0.place.xyz.0"]', '900'),
    { error: true },
  );
  const unreachable = await serverAnswer();
  const errorText = await errorsIn('tasks.0');
  check(
    'unreachable place: error shown at task 1',
    errorText === unreachable.error && errorText.includes('task 1'),
    errorText.slice(0, 120),
  );
  const failedStage = unreachable.location?.stage ?? unreachable.stage;
  const failed = await failedStages();
  check(
    'unreachable place: its failing stage marked in the stage list',
    Number.isInteger(failedStage) &&
      failed.length === 1 &&
      failed[0][0] === failedStage &&
      failed[0][1] === unreachable.stages[failedStage].name,
    `server: stage ${failedStage}; page: ${JSON.stringify(failed)}`,
  );
  await shot('04-error.png');

  // A bad field (a negative approach): the error at the approach field when the answer names
  // the field (location.field), else in task 1's box (the answer's section).
  await edit('place x back to -120 mm', () =>
    page.fill('input[data-path="tasks.0.place.xyz.0"]', '-120'),
  );
  await edit('approach -5 mm', () => page.fill('input[data-path="tasks.0.approach"]', '-5'), {
    error: true,
  });
  const badField = await serverAnswer();
  const atField = Boolean(badField.location?.field);
  const fieldError = await errorAt(
    atField ? '[data-error-for-field="tasks.0.approach"]' : '[data-error-for="tasks.0"]',
  );
  check(
    `a bad field: the error shown at ${atField ? 'its form field' : "its task's box (the server names no field yet)"}`,
    fieldError === badField.error && fieldError.includes('approach'),
    `${JSON.stringify(badField.location ?? badField.section)}: ${fieldError}`,
  );

  // The error contract (docs/studio.md), answered by the test instead of the server: the
  // location's field, its task and stage win over the older section and stage fields.
  const realStages = unreachable.stages;
  await editAnsweredWith(
    {
      error: 'task.yaml:9:15: tasks[0].approach: must be >= 0, got -5',
      kind: 'bad_input',
      location: { file: 'task.yaml', line: 9, column: 15, field: 'tasks[0].approach' },
      section: 'tasks.0',
      stage: 'task',
    },
    'approach -6 mm (a bad field)',
    () => page.fill('input[data-path="tasks.0.approach"]', '-6'),
  );
  const contractField = await page.evaluate(() => ({
    row: document.querySelector('[data-error-for-field="tasks.0.approach"]')?.textContent ?? null,
    invalid: document
      .querySelector('input[data-path="tasks.0.approach"]')
      .getAttribute('aria-invalid'),
    box: document.querySelector('[data-error-for="tasks.0"]').textContent,
    kind: document.querySelector('#plan-summary').dataset.kind,
  }));
  check(
    'error contract: location.field puts the error at its form field',
    contractField.row?.includes('tasks[0].approach') &&
      contractField.invalid === 'true' &&
      contractField.box === '' &&
      contractField.kind === 'bad_input',
    JSON.stringify(contractField),
  );
  await editAnsweredWith(
    {
      error: 'motion.joint.speed: must lie in (0, 1], got 2',
      kind: 'bad_input',
      location: { field: 'motion.joint.speed' },
      section: '',
    },
    'PTP speed 2',
    () => page.fill('input[data-path="motion.joint.speed"]', '2'),
  );
  const motionError = await errorAt('[data-error-for-field="motion.joint.speed"]');
  check(
    'error contract: a field outside the lists (motion.joint.speed) at its field',
    motionError?.startsWith('motion.joint.speed'),
    String(motionError),
  );
  await editAnsweredWith(
    {
      error: "task 1 (pick cube), stage 'above place': out of reach",
      kind: 'unreachable',
      location: { task: 0, stage: 4, stage_name: realStages[4].name, t_s: 3.5 },
      section: '',
      stage: null,
      stages: realStages,
    },
    'approach 40 mm (a failing stage)',
    () => page.fill('input[data-path="tasks.0.approach"]', '40'),
  );
  const contractStage = await page.evaluate(() => ({
    box: document.querySelector('[data-error-for="tasks.0"]').textContent,
    failed: [...document.querySelectorAll('#stages li.failed')].map((l) => Number(l.dataset.stage)),
  }));
  check(
    'error contract: location.task and location.stage put the error at the task and the stage',
    contractStage.box.includes('out of reach') && JSON.stringify(contractStage.failed) === '[4]',
    JSON.stringify(contractStage),
  );
  const back = await edit('approach and PTP speed back (the server answers)', async () => {
    await page.fill('input[data-path="motion.joint.speed"]', '0.5');
    await page.fill('input[data-path="tasks.0.approach"]', '50');
  });
  check(
    'back to the edited place pose: the same cycle time, no error left',
    back === cycle1 &&
      (await page.$$eval('.field-error', (es) => es.every((e) => e.textContent === ''))),
    `${back} s`,
  );
  expectHttpErrors = false;

  // 4. Playback at 4x to the end; the object rides in the gripper on the way.
  const stages = await page.evaluate(() => window.studio.program.plan.stages);
  const grip = stages.find((s) => s.kind === 'grip');
  const release = stages.find((s) => s.kind === 'release');
  const mid = (grip.t1 + release.t0) / 2;
  await page.evaluate((t) => window.studio.playback.seek(t), mid);
  const carried = await page.evaluate(() => [
    window.studio.objectPosition('cube'),
    window.studio.tcpPosition(),
  ]);
  const gap = Math.hypot(...carried[0].map((v, i) => v - carried[1][i]));
  check(
    'the cube rides in the gripper between grip and release',
    gap < 0.003,
    `gap ${(gap * 1000).toFixed(2)} mm`,
  );
  check('current stage highlighted', (await page.$$('#stages li.current')).length === 1);
  // Which limit binds each move, as `pickplace plan` says it: the PTP above the pick by joint
  // 3, the lines by the TCP speed; the grip by none.
  const limits = await page.$$eval('#stages li', (ls) =>
    ls.map((l) => l.querySelector('.limits')?.textContent ?? ''),
  );
  check(
    'the stage list says which limit binds each move',
    /^limited by j3 acceleration [0-9.]+ s, j3 velocity [0-9.]+ s$/.test(limits[0]) &&
      /^limited by TCP speed [0-9.]+ s$/.test(limits[1]) &&
      limits[2] === '',
    JSON.stringify(limits.slice(0, 3)),
  );
  await page.evaluate(() => window.studio.playback.seek(0));
  await page.selectOption('#speed', '4');
  await page.click('#play');
  await waitFor(
    'playback to reach the end of the cycle',
    () => document.querySelector('#time').dataset.atEnd === 'true',
    null,
    3 * WAIT_MS,
  );
  const endTime = await page.$eval('#time', (e) => [
    Number(e.dataset.time),
    Number(e.dataset.duration),
  ]);
  check(
    'playback reaches the end',
    endTime[0] === endTime[1] && endTime[1] === cycle1,
    JSON.stringify(endTime),
  );
  const placed = await page.evaluate(() => window.studio.objectPosition('cube'));
  check(
    'the cube ends at the edited place pose',
    Math.abs(placed[0] + 0.12) < 1e-3 && Math.abs(placed[1] - 0.12) < 1e-3,
    JSON.stringify(placed),
  );
  await shot('05-played.png');

  // 5. Save the YAML and export the CSV; the CLI plans the saved file to the same CSV.
  const [yamlDownload] = await Promise.all([
    page.waitForEvent('download', WAIT),
    page.click('#save-yaml'),
  ]);
  const yamlPath = join(work, 'task.yaml');
  await yamlDownload.saveAs(yamlPath);
  const [csvDownload] = await Promise.all([
    page.waitForEvent('download', WAIT),
    page.click('#export-csv'),
  ]);
  const csvPath = join(work, 'studio.csv');
  await csvDownload.saveAs(csvPath);
  const cliCsv = join(work, 'cli.csv');
  execFileSync(pickplace, ['plan', yamlPath, '--csv', cliCsv], {
    stdio: ['ignore', 'ignore', 'inherit'],
  });
  const a = readFileSync(csvPath, 'utf8'),
    b = readFileSync(cliCsv, 'utf8');
  check(
    'exported CSV equals `pickplace plan --csv`',
    a === b && a.length > 1000,
    `${a.length} vs ${b.length} bytes`,
  );
  writeFileSync(join(artifacts, 'studio-task.yaml'), readFileSync(yamlPath));
  const [jsonDownload] = await Promise.all([
    page.waitForEvent('download', WAIT),
    page.click('#export-json'),
  ]);
  const jsonPath = join(work, 'plan.json');
  await jsonDownload.saveAs(jsonPath);
  const exported = JSON.parse(readFileSync(jsonPath, 'utf8'));
  check(
    'exported JSON holds the plan',
    exported.cycle_time_s === cycle1 && exported.samples.t.length > 100,
  );

  // 6. IK target: a reachable pose solves with its branch, an unreachable one shows red.
  // #ik-status data-state is 'solved' once the answer to the latest target is shown.
  const ikSolved = (what) =>
    waitFor(
      `the IK answer to ${what}`,
      () => document.querySelector('#ik-status').dataset.state === 'solved',
    );
  await page.check('#show-target');
  await ikSolved('the target gizmo at the TCP');
  check(
    'the target at the TCP solves with a branch',
    (await page.textContent('#ik-status')).startsWith('branch'),
  );
  await page.fill('input[data-target="x"]', '2000');
  await page.dispatchEvent('input[data-target="x"]', 'change');
  await ikSolved('x = 2000 mm');
  check(
    'unreachable target shown in colour',
    (await page.textContent('#ik-status')).startsWith('unreachable') &&
      (await page.$eval('#ik-status', (e) => e.classList.contains('bad'))),
  );
  await page.fill('input[data-target="x"]', '170');
  await page.fill('input[data-target="y"]', '0');
  await page.fill('input[data-target="z"]', '50');
  await page.fill('input[data-target="roll"]', '180');
  await page.fill('input[data-target="pitch"]', '0');
  await page.fill('input[data-target="yaw"]', '0');
  await page.click('#solve');
  await ikSolved('the target (170, 0, 50) mm, (180, 0, 0) deg');
  const tcp = await page.evaluate(() => window.studio.tcpPosition());
  check(
    'IK moves the TCP to the target',
    Math.abs(tcp[0] - 0.17) < 1e-6 &&
      Math.abs(tcp[2] - 0.05) < 1e-6 &&
      (await page.textContent('#ik-status')).startsWith('branch'),
    JSON.stringify(tcp),
  );
  await shot('06-ik-target.png');

  // 7. Teach: the arm's TCP becomes the place pose of task 1; the plan follows.
  const cycle2 = await cycleTime();
  const cycle3 = await edit('teach place', () => page.click('#teach-place'));
  const taught = await page.$$eval('input[data-path^="tasks.0.place.xyz."]', (es) =>
    es.map((e) => Number(e.value)),
  );
  check(
    'teach place takes the TCP pose and replans',
    Math.abs(taught[0] - 170) < 1e-3 && Math.abs(taught[2] - 50) < 1e-3 && cycle3 !== cycle2,
    `${JSON.stringify(taught)}, ${cycle2} -> ${cycle3} s`,
  );
  // Simulate: the run's checks and where the cube ends.
  await page.click('#simulate');
  await waitFor('the simulation to report the run', () =>
    /run (ok|failed)/.test(document.querySelector('#run-summary').textContent),
  );
  check(
    'simulate reports the run',
    (await page.textContent('#run-summary')).includes('cube ends at'),
  );
  await shot('07-taught-simulated.png');

  // 8. The explicit program form (examples/explicit_program.yaml): every move is in the form;
  // edit, reorder, retarget, remove and add steps; the saved YAML plans to the exported CSV.
  const example = new URL('../../examples/explicit_program.yaml', import.meta.url).pathname;
  await page.setInputFiles('#file', example);
  await waitFor(
    'explicit_program.yaml to load',
    () => document.querySelector('#program-source').textContent === 'task: explicit_program.yaml',
  );
  const c0 = await edit('loading explicit_program.yaml', async () => {});
  const steps = await page.$$eval('fieldset.step', (fs) => fs.length);
  check('the explicit program is in the form, one fieldset a step', steps === 10, `${steps} steps`);
  const kinds = await page.$$eval('select[data-step-kind]', (ss) =>
    ss.map((s) => s.value).join(','),
  );
  check(
    'step kinds',
    kinds === 'movej,movel,grip,movel,movej,movel,release,wait,movel,movej',
    kinds,
  );
  const c1 = await edit('wait 1.2 s', () => page.fill('input[data-path="program.7.wait"]', '1.2'));
  check(
    'editing a wait replans: cycle time + 1 s',
    Math.abs(c1 - c0 - 1.0) < 1e-6,
    `${c0} -> ${c1} s`,
  );

  // A slow answer to an older document is never shown: the test holds the page's request for
  // wait 2.2 s and lets it go only after the next edit (wait 3.2 s), while that edit's own
  // request has not left yet (the page's debounce is stretched: replanner.delayMs). The page
  // must keep saying it owes an answer, then show the answer to wait 3.2 s.
  let releaseHeld;
  const held = new Promise((resolve) => {
    releaseHeld = resolve;
  });
  let holdNext = true;
  await page.route(PLAN_ROUTE, async (route) => {
    if (holdNext) {
      holdNext = false;
      await held;
    }
    await route.continue().catch(() => {}); // the page may have given it up meanwhile
  });
  const settled = () =>
    waitFor('every request of the page to be answered, given up or dropped', () => {
      const c = window.studio.program.replanner.counts;
      return c.started === c.applied + c.aborted + c.dropped;
    });
  const delayMs = await page.evaluate(() => {
    const r = window.studio.program.replanner;
    const usual = r.delayMs;
    r.delayMs = 1e9; // no request leaves on its own (the test bounds the wait)
    return usual;
  });
  await page.fill('input[data-path="program.7.wait"]', '2.2');
  const started = await page.evaluate(() => {
    void window.studio.program.replanner.now();
    return window.studio.program.replanner.counts.started;
  });
  await page.fill('input[data-path="program.7.wait"]', '3.2');
  releaseHeld();
  await settled();
  const meanwhile = await page.evaluate(() => ({
    cycle: Number(document.querySelector('#plan-summary').dataset.cycleTime),
    status: document.querySelector('#status').textContent,
    pending: window.studio.program.replanner.pending,
    counts: window.studio.program.replanner.counts,
  }));
  check(
    'a stale answer is not shown: the page still owes the answer to the latest edit',
    Math.abs(meanwhile.cycle - c1) < 1e-9 &&
      meanwhile.pending &&
      meanwhile.status.startsWith('edited'),
    `${c1} s before; ${JSON.stringify(meanwhile)} (request ${started})`,
  );
  const newer = await edit('wait 3.2 s', () =>
    page.evaluate((ms) => {
      const r = window.studio.program.replanner;
      r.delayMs = ms;
      void r.now();
    }, delayMs),
  );
  await page.unroute(PLAN_ROUTE);
  check(
    'then the answer to the latest edit',
    Math.abs(newer - c1 - 2.0) < 1e-6,
    `${c1} -> ${newer} s`,
  );
  const c1again = await edit('wait back to 1.2 s', () =>
    page.fill('input[data-path="program.7.wait"]', '1.2'),
  );
  check('wait back to 1.2 s: the same cycle time', Math.abs(c1again - c1) < 1e-9, `${c1again} s`);

  const c2 = await edit('moving step 8 up', () => page.click('button[data-step-up="7"]'));
  const order = await page.evaluate(() => [
    window.studio.program.document.data.program[6].wait,
    window.studio.program.plan.stages[6].name,
  ]);
  check(
    'moving a step up reorders the program and the stages',
    order[0] === 1.2 && order[1] === 'wait 1.2 s' && Math.abs(c2 - c1) < 1e-9,
    JSON.stringify(order),
  );
  await edit('step 6 retargeted to a TCP pose', () =>
    page.selectOption('select[data-target-mode="5"]', 'TCP pose'),
  );
  const c3 = await edit('step 6 at (0, 170, 10) mm, (180, 0, 0) deg', async () => {
    await page.fill('input[data-path="program.5.movel.xyz.0"]', '0');
    await page.fill('input[data-path="program.5.movel.xyz.1"]', '170');
    await page.fill('input[data-path="program.5.movel.xyz.2"]', '10');
    await page.fill('input[data-path="program.5.movel.rpy.0"]', '180');
    await page.fill('input[data-path="program.5.movel.rpy.1"]', '0');
    await page.fill('input[data-path="program.5.movel.rpy.2"]', '0');
  });
  const target = await page.evaluate(() => window.studio.program.document.data.program[5].movel);
  check(
    'a move retargeted to a typed TCP pose',
    JSON.stringify(target) === JSON.stringify({ xyz: [0, 170, 10], rpy: [180, 0, 0] }) && c3 !== c2,
    `${JSON.stringify(target)}, ${c2} -> ${c3} s`,
  );
  expectHttpErrors = true;
  await edit(
    'step 6 at x 900 mm (out of reach)',
    () => page.fill('input[data-path="program.5.movel.xyz.0"]', '900'),
    { error: true },
  );
  const stepAnswer = await serverAnswer();
  const stepError = await errorsIn('program.5');
  const stepFailed = (await failedStages()).map(([index]) => index);
  check(
    'an unreachable move: the error is shown at its step and its stage',
    stepError === stepAnswer.error && JSON.stringify(stepFailed) === '[5]',
    `${stepError.slice(0, 120)}; failed stages ${JSON.stringify(stepFailed)}`,
  );
  // The older answer (no location): a stage of an explicit program names its step.
  await editAnsweredWith(
    {
      error: "step 3 (grip), stage 'grip cube': nothing to grip",
      section: '',
      stage: 2,
      stage_name: 'grip cube',
      stages: stepAnswer.stages,
    },
    'step 6 at x 901 mm (a stage, no location)',
    () => page.fill('input[data-path="program.5.movel.xyz.0"]', '901'),
  );
  const legacyStep = await errorAt('[data-error-for="program.2"]');
  check(
    'error contract: without a location, a failing stage of an explicit program at its step',
    legacyStep?.includes('nothing to grip'),
    String(legacyStep),
  );
  const c3again = await edit('step 6 back at x 0 mm', () =>
    page.fill('input[data-path="program.5.movel.xyz.0"]', '0'),
  );
  check('step 6 back: the same cycle time', Math.abs(c3again - c3) < 1e-9, `${c3} -> ${c3again} s`);
  expectHttpErrors = false;
  const c4 = await edit('removing step 7 (the wait)', () =>
    page.click('button[data-step-remove="6"]'),
  );
  check(
    'removing the wait: cycle time - 1.2 s',
    Math.abs(c3 - c4 - 1.2) < 1e-6 && (await page.$$('fieldset.step')).length === 9,
    `${c3} -> ${c4} s`,
  );
  await edit('adding a wait step', () => page.click('button[data-add-step="wait"]'));
  const c5 = await edit('the new wait at 0.3 s', () =>
    page.fill('input[data-path="program.9.wait"]', '0.3'),
  );
  check('adding a wait step at the end', Math.abs(c5 - c4 - 0.3) < 1e-6, `${c4} -> ${c5} s`);
  await shot('08-program-form.png');
  const [programYaml] = await Promise.all([
    page.waitForEvent('download', WAIT),
    page.click('#save-yaml'),
  ]);
  const programPath = join(work, 'program.yaml');
  await programYaml.saveAs(programPath);
  const [programCsv] = await Promise.all([
    page.waitForEvent('download', WAIT),
    page.click('#export-csv'),
  ]);
  const programCsvPath = join(work, 'program-studio.csv');
  await programCsv.saveAs(programCsvPath);
  execFileSync(pickplace, ['plan', programPath, '--csv', join(work, 'program-cli.csv')], {
    stdio: ['ignore', 'ignore', 'inherit'],
  });
  const pa = readFileSync(programCsvPath, 'utf8'),
    pb = readFileSync(join(work, 'program-cli.csv'), 'utf8');
  check(
    'the edited program: exported CSV equals `pickplace plan --csv` of the saved YAML',
    pa === pb && pa.length > 1000,
    `${pa.length} vs ${pb.length} bytes`,
  );
  writeFileSync(join(artifacts, 'studio-program.yaml'), readFileSync(programPath));

  // 9. Playback follows the server's gripper timeline (attach_distance 2 mm): a pick 1.5 mm off
  // the cube's grasp frame carries it 1.5 mm from the TCP; 3 mm off attaches nothing and the
  // cube stays where it is. Waits for the page's plan of the loaded file (its line down names
  // the offset).
  for (const [offset, carries] of [
    [1.5, true],
    [3, false],
  ]) {
    const file = join(work, `pick-${offset}-mm-off.yaml`);
    const steps = [
      `movej: {xyz: [170, ${offset}, 40]}`,
      `movel: {xyz: [170, ${offset}, 0]}`,
      'grip: cube',
      `movel: {xyz: [170, ${offset}, 40]}`,
      'movej: {xyz: [0, 170, 40]}',
      'release',
      'movej: home',
    ];
    const cube = '  - {name: cube, size: [20, 20, 20], at: {xyz: [170, 0, 0]}}';
    const task = ['objects:', cube, 'checks: {attach_distance: 2}', 'program:'];
    writeFileSync(file, [...task, ...steps.map((s) => `  - ${s}`), ''].join('\n'));
    await page.setInputFiles('#file', file);
    await page.waitForFunction(
      (down) => window.studio.program.plan?.stages?.[1]?.name?.includes(down),
      `(170, ${offset}, 0)`,
      { timeout: 60000 },
    );
    const [grip, release] = await page.evaluate(
      () => window.studio.program.plan.answer.gripper_timeline,
    );
    await page.evaluate((t) => window.studio.playback.seek(t), (grip.end_s + release.start_s) / 2);
    const [at, tcp] = await page.evaluate(() => [
      window.studio.objectPosition('cube'),
      window.studio.tcpPosition(),
    ]);
    const gap = Math.hypot(...at.map((v, i) => v - tcp[i]));
    const moved = Math.hypot(at[0] - 0.17, at[1], at[2]);
    check(
      `a pick ${offset} mm off: ${carries ? 'the cube rides 1.5 mm from the TCP' : 'nothing attached, the cube stays'}`,
      carries
        ? grip.attached === 'cube' && Math.abs(gap - 0.0015) < 1e-6
        : grip.attached === null && moved < 1e-9,
      `attached ${grip.attached}, gap ${(gap * 1000).toFixed(4)} mm, cube ${(moved * 1000).toFixed(4)} mm from its start`,
    );
  }

  // 10. The studio as a teach pendant (browser_pendant.mjs).
  await pendantChecks({
    page,
    check,
    waitFor,
    edit,
    shot,
    work,
    WAIT,
    pickplace,
    setExpectHttpErrors: (on) => (expectHttpErrors = on),
  });

  // 11. The cell: obstacles drawn and edited in the form, collisions on the timeline
  // (browser_cell.mjs).
  await cellChecks({ page, check, waitFor, edit, shot });

  check('no console errors', consoleErrors.length === 0, consoleErrors.join(' | '));
} catch (e) {
  failures++;
  console.log(`FAIL: ${e.message}`);
  console.log(`console errors so far: ${consoleErrors.join(' | ')}`);
  await shot('failure.png').catch(() => {});
} finally {
  await context.close();
  rmSync(work, { recursive: true, force: true });
}
console.log(failures ? `${failures} check(s) failed` : 'all browser checks passed');
process.exit(failures ? 1 : 0);
