// The studio in a real browser: Debian's chromium, headless, driven by playwright-core.
//   node web/test/browser_test.mjs URL ARTIFACT_DIR PICKPLACE
// Checks: the page loads without console errors, the canvas is drawn, a joint slider changes
// the view and the TCP readout (against `pickplace fk`), editing a place pose replans and the
// cycle time changes, playback reaches the end with the object carried, the exported CSV equals
// `pickplace plan --csv` of the saved YAML, the explicit program form edited step by step.
// Screenshots go to ARTIFACT_DIR. No timing checks:
// every wait is for a condition (with a generous limit for slow machines).
import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, mkdirSync, readFileSync, writeFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const [url, artifacts, pickplace] = process.argv.slice(2);
if (!url || !artifacts || !pickplace) {
  console.error('usage: browser_test.mjs URL ARTIFACT_DIR PICKPLACE');
  process.exit(2);
}
mkdirSync(artifacts, { recursive: true });
const work = mkdtempSync(join(tmpdir(), 'pickplace-browser-'));
const WAIT = { timeout: 45000 };

let failures = 0;
function check(what, ok, detail = '') {
  console.log(`${ok ? 'ok' : 'FAIL'}: ${what}${detail ? ` (${detail})` : ''}`);
  if (!ok) failures++;
}

const consoleErrors = [];
const context = await chromium.launchPersistentContext(join(work, 'profile'), {
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  headless: true,
  viewport: { width: 1400, height: 900 },
  acceptDownloads: true,
  args: ['--headless', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--no-first-run', '--disable-dev-shm-usage'],
});
const page = context.pages()[0] ?? await context.newPage();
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

/// A fingerprint of the 3D canvas: how many distinct colours, and a hash of its pixels.
const canvasPrint = () => page.evaluate(() => {
  const c = document.querySelector('#view canvas');
  const w = 200, h = Math.max(1, Math.round(200 * c.height / c.width));
  const small = document.createElement('canvas');
  small.width = w; small.height = h;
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
const waitFrame = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

function angleClose(a, b, tol) {
  const d = ((a - b) % 360 + 540) % 360 - 180;
  return Math.abs(d) <= tol;
}

try {
  // 1. The page loads and plans the default program.
  await page.goto(url);
  await page.waitForFunction(() => window.studio?.ready === true
    && !Number.isNaN(Number(document.querySelector('#plan-summary')?.dataset.cycleTime)), null, WAIT);
  await waitFrame();
  check('banner hidden (no error message)', await page.$eval('#banner', (e) => e.hidden));
  const print0 = await canvasPrint();
  check('canvas drawn', print0.width > 100 && print0.height > 100 && print0.colours > 20,
    `${print0.width}x${print0.height}, ${print0.colours} colours`);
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
      const response = await fetch(planPath, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body });
      answer = await response.json();
      times.push(performance.now() - t0);
    }
    times.sort((a, b) => a - b);
    return { planPath, median: times[7], min: times[0], decimals: answer.sample_decimals, count: answer.sample_count, total: answer.samples_total };
  });
  check('the page asks for thinned samples rounded to 1e-6', trip.decimals === 6 && trip.count <= 1100 && trip.total > trip.count, JSON.stringify(trip));
  console.log(`info: edit round trip in chromium (${trip.planPath}): median ${trip.median.toFixed(1)} ms, min ${trip.min.toFixed(1)} ms over 15`);

  // No idle loop: nothing changes, nothing is drawn.
  const renders0 = await page.evaluate(() => window.studio.renderCount);
  await page.waitForTimeout(400);
  const renders1 = await page.evaluate(() => window.studio.renderCount);
  check('no render while idle', renders0 === renders1, `${renders0} -> ${renders1}`);

  // 2. Jog joint 2 to 30 deg and joint 3 to -20 deg: the view and the TCP readout change.
  const before = await page.$$eval('#tcp td[data-k]', (cells) => Object.fromEntries(cells.map((c) => [c.dataset.k, Number(c.textContent)])));
  // What dragging a slider does: its value changes and it fires `input`.
  const slide = (joint, value) => page.$eval(`input[type=range][data-joint="${joint}"]`, (e, v) => {
    e.value = String(v);
    e.dispatchEvent(new Event('input', { bubbles: true }));
  }, value);
  await slide(2, 30);
  await slide(3, -20);
  await waitFrame();
  const print1 = await canvasPrint();
  check('slider changes the view', print1.hash !== print0.hash);
  const readout = await page.$$eval('#tcp td[data-k]', (cells) => Object.fromEntries(cells.map((c) => [c.dataset.k, Number(c.textContent)])));
  check('slider changes the TCP readout', readout.x !== before.x || readout.z !== before.z,
    `x ${before.x} -> ${readout.x}, z ${before.z} -> ${readout.z}`);
  const q = await page.evaluate(() => window.studio.state.q);
  const fk = JSON.parse(execFileSync(pickplace, ['fk', '--json', '--', ...q.map(String)]).toString());
  const rpyDeg = fk.rpy.map((v) => (v * 180) / Math.PI);
  const posOk = ['x', 'y', 'z'].every((k, i) => Math.abs(readout[k] - fk.position[i] * 1000) <= 0.0011);
  const rpyOk = ['roll', 'pitch', 'yaw'].every((k, i) => angleClose(readout[k], rpyDeg[i], 0.0011));
  check('TCP readout equals `pickplace fk`', posOk && rpyOk,
    `readout ${JSON.stringify(readout)} vs fk ${fk.position.map((v) => (v * 1000).toFixed(3))} ${rpyDeg.map((v) => v.toFixed(3))}`);
  const numberField = await page.inputValue('input[data-joint-number="2"]');
  check('number field follows the slider', Math.abs(Number(numberField) - 30) < 1e-9, numberField);
  await page.check('#show-frames');
  await waitFrame();
  check('DH frame labels shown', await page.$$eval('.frame-label', (ls) => ls.filter((l) => l.style.display !== 'none' && l.textContent === '{3}').length === 1));
  await page.click('#dh-panel summary');
  check('DH table has six rows', (await page.$$('#dh tbody tr')).length === 6);
  await shot('02-jogged-frames.png');
  await page.uncheck('#show-frames');
  await page.click('#home');

  // 3. Edit the place pose: the plan follows and the cycle time changes.
  const cycle0 = await cycleTime();
  check('default program planned', cycle0 > 0, `cycle ${cycle0} s`);
  await page.fill('input[data-path="tasks.0.place.xyz.0"]', '-120');
  await page.fill('input[data-path="tasks.0.place.xyz.1"]', '120');
  await page.waitForFunction((c) => {
    const t = Number(document.querySelector('#plan-summary').dataset.cycleTime);
    return !Number.isNaN(t) && t !== c && document.querySelector('#status').textContent.startsWith('planned');
  }, cycle0, WAIT);
  const cycle1 = await cycleTime();
  check('editing the place pose replans, cycle time changes', cycle1 > 0 && cycle1 !== cycle0, `${cycle0} -> ${cycle1} s`);
  await shot('03-replanned.png');

  // An unreachable place: the error appears at its task, no blank page; then back.
  expectHttpErrors = true;
  await page.fill('input[data-path="tasks.0.place.xyz.0"]', '900');
  await page.waitForFunction(() => document.querySelector('#plan-summary').classList.contains('bad'), null, WAIT);
  const errorText = await page.textContent('[data-error-for="tasks.0"]');
  check('unreachable place: error shown at task 1', errorText.includes('task 1'), errorText.slice(0, 120));
  await shot('04-error.png');
  await page.fill('input[data-path="tasks.0.place.xyz.0"]', '-120');
  await page.waitForFunction((c) => Number(document.querySelector('#plan-summary').dataset.cycleTime) === c
    && !document.querySelector('#plan-summary').classList.contains('bad'), cycle1, WAIT);
  expectHttpErrors = false;

  // 4. Playback at 4x to the end; the object rides in the gripper on the way.
  const stages = await page.evaluate(() => window.studio.program.plan.stages);
  const grip = stages.find((s) => s.kind === 'grip');
  const release = stages.find((s) => s.kind === 'release');
  const mid = (grip.t1 + release.t0) / 2;
  await page.evaluate((t) => window.studio.playback.seek(t), mid);
  const carried = await page.evaluate(() => [window.studio.objectPosition('cube'), window.studio.tcpPosition()]);
  const gap = Math.hypot(...carried[0].map((v, i) => v - carried[1][i]));
  check('the cube rides in the gripper between grip and release', gap < 0.003, `gap ${(gap * 1000).toFixed(2)} mm`);
  check('current stage highlighted', (await page.$$('#stages li.current')).length === 1);
  await page.evaluate(() => window.studio.playback.seek(0));
  await page.selectOption('#speed', '4');
  await page.click('#play');
  await page.waitForFunction(() => document.querySelector('#time').dataset.atEnd === 'true', null, { timeout: 90000 });
  const endTime = await page.$eval('#time', (e) => [Number(e.dataset.time), Number(e.dataset.duration)]);
  check('playback reaches the end', endTime[0] === endTime[1] && endTime[1] === cycle1, JSON.stringify(endTime));
  const placed = await page.evaluate(() => window.studio.objectPosition('cube'));
  check('the cube ends at the edited place pose', Math.abs(placed[0] + 0.120) < 1e-3 && Math.abs(placed[1] - 0.120) < 1e-3, JSON.stringify(placed));
  await shot('05-played.png');

  // 5. Save the YAML and export the CSV; the CLI plans the saved file to the same CSV.
  const [yamlDownload] = await Promise.all([page.waitForEvent('download', WAIT), page.click('#save-yaml')]);
  const yamlPath = join(work, 'task.yaml');
  await yamlDownload.saveAs(yamlPath);
  const [csvDownload] = await Promise.all([page.waitForEvent('download', WAIT), page.click('#export-csv')]);
  const csvPath = join(work, 'studio.csv');
  await csvDownload.saveAs(csvPath);
  const cliCsv = join(work, 'cli.csv');
  execFileSync(pickplace, ['plan', yamlPath, '--csv', cliCsv], { stdio: ['ignore', 'ignore', 'inherit'] });
  const a = readFileSync(csvPath, 'utf8'), b = readFileSync(cliCsv, 'utf8');
  check('exported CSV equals `pickplace plan --csv`', a === b && a.length > 1000, `${a.length} vs ${b.length} bytes`);
  writeFileSync(join(artifacts, 'studio-task.yaml'), readFileSync(yamlPath));
  const [jsonDownload] = await Promise.all([page.waitForEvent('download', WAIT), page.click('#export-json')]);
  const jsonPath = join(work, 'plan.json');
  await jsonDownload.saveAs(jsonPath);
  const exported = JSON.parse(readFileSync(jsonPath, 'utf8'));
  check('exported JSON holds the plan', exported.cycle_time_s === cycle1 && exported.samples.t.length > 100);

  // 6. IK target: a reachable pose solves with its branch, an unreachable one shows red.
  await page.check('#show-target');
  await page.waitForFunction(() => document.querySelector('#ik-status').textContent.startsWith('branch'), null, WAIT);
  await page.fill('input[data-target="x"]', '2000');
  await page.dispatchEvent('input[data-target="x"]', 'change');
  await page.waitForFunction(() => document.querySelector('#ik-status').classList.contains('bad'), null, WAIT);
  check('unreachable target shown in colour', (await page.textContent('#ik-status')).startsWith('unreachable'));
  await page.fill('input[data-target="x"]', '170');
  await page.fill('input[data-target="y"]', '0');
  await page.fill('input[data-target="z"]', '50');
  await page.fill('input[data-target="roll"]', '180');
  await page.fill('input[data-target="pitch"]', '0');
  await page.fill('input[data-target="yaw"]', '0');
  await page.click('#solve');
  // Each filled field may solve on its own, so the status reads 'branch' before the last solve
  // lands: wait for the arm itself (the check below still asserts where it went).
  await page
    .waitForFunction(() => {
      const p = window.studio.tcpPosition();
      return Math.abs(p[0] - 0.170) < 1e-6 && Math.abs(p[2] - 0.050) < 1e-6;
    }, null, WAIT)
    .catch(() => {});
  await page.waitForFunction(() => document.querySelector('#ik-status').textContent.startsWith('branch'), null, WAIT);
  const tcp = await page.evaluate(() => window.studio.tcpPosition());
  check('IK moves the TCP to the target', Math.abs(tcp[0] - 0.170) < 1e-6 && Math.abs(tcp[2] - 0.050) < 1e-6, JSON.stringify(tcp));
  await shot('06-ik-target.png');

  // 7. Teach: the arm's TCP becomes the place pose of task 1; the plan follows.
  const cycle2 = await cycleTime();
  await page.click('#teach-place');
  await page.waitForFunction((c) => Number(document.querySelector('#plan-summary').dataset.cycleTime) !== c
    && document.querySelector('input[data-path="tasks.0.place.xyz.2"]').value === '50', cycle2, WAIT);
  const taught = await page.$$eval('input[data-path^="tasks.0.place.xyz."]', (es) => es.map((e) => Number(e.value)));
  check('teach place takes the TCP pose and replans', Math.abs(taught[0] - 170) < 1e-3 && Math.abs(taught[2] - 50) < 1e-3, JSON.stringify(taught));
  // Simulate: the run's checks and where the cube ends.
  await page.click('#simulate');
  await page.waitForFunction(() => /run (ok|failed)/.test(document.querySelector('#run-summary').textContent), null, WAIT);
  check('simulate reports the run', (await page.textContent('#run-summary')).includes('cube ends at'));
  await shot('07-taught-simulated.png');

  // 8. The explicit program form (examples/explicit_program.yaml): every move is in the form;
  // edit, reorder, retarget, remove and add steps; the saved YAML plans to the exported CSV.
  const planned = () => page.waitForFunction(() => document.querySelector('#status').textContent.startsWith('planned')
    && !document.querySelector('#plan-summary').classList.contains('bad'), null, WAIT);
  const replanned = async (edit, changedFrom) => {
    await page.evaluate(() => { document.querySelector('#status').textContent = 'edited'; });
    await edit();
    if (changedFrom !== undefined) {
      await page.waitForFunction((c) => Number(document.querySelector('#plan-summary').dataset.cycleTime) !== c, changedFrom, WAIT);
    }
    await planned();
    return cycleTime();
  };
  const example = new URL('../../examples/explicit_program.yaml', import.meta.url).pathname;
  const c0 = await replanned(() => page.setInputFiles('#file', example));
  const steps = await page.$$eval('fieldset.step', (fs) => fs.length);
  check('the explicit program is in the form, one fieldset a step', steps === 10, `${steps} steps`);
  const kinds = await page.$$eval('select[data-step-kind]', (ss) => ss.map((s) => s.value).join(','));
  check('step kinds', kinds === 'movej,movel,grip,movel,movej,movel,release,wait,movel,movej', kinds);
  const c1 = await replanned(() => page.fill('input[data-path="program.7.wait"]', '1.2'), c0);
  check('editing a wait replans: cycle time + 1 s', Math.abs(c1 - c0 - 1.0) < 1e-6, `${c0} -> ${c1} s`);
  const c2 = await replanned(() => page.click('button[data-step-up="7"]'));
  const order = await page.evaluate(() => [window.studio.program.doc.program[6].wait, window.studio.program.plan.stages[6].name]);
  check('moving a step up reorders the program and the stages', order[0] === 1.2 && order[1] === 'wait 1.2 s' && Math.abs(c2 - c1) < 1e-9, JSON.stringify(order));
  await replanned(() => page.selectOption('select[data-target-mode="5"]', 'TCP pose'));
  const c3 = await replanned(async () => {
    await page.fill('input[data-path="program.5.movel.xyz.0"]', '0');
    await page.fill('input[data-path="program.5.movel.xyz.1"]', '170');
    await page.fill('input[data-path="program.5.movel.xyz.2"]', '10');
    await page.fill('input[data-path="program.5.movel.rpy.0"]', '180');
    await page.fill('input[data-path="program.5.movel.rpy.1"]', '0');
    await page.fill('input[data-path="program.5.movel.rpy.2"]', '0');
  });
  const target = await page.evaluate(() => window.studio.program.doc.program[5].movel);
  check('a move retargeted to a typed TCP pose', JSON.stringify(target) === JSON.stringify({ xyz: [0, 170, 10], rpy: [180, 0, 0] }) && c3 !== c2, `${JSON.stringify(target)}, ${c2} -> ${c3} s`);
  expectHttpErrors = true;
  await page.fill('input[data-path="program.5.movel.xyz.0"]', '900');
  await page.waitForFunction(() => document.querySelector('#plan-summary').classList.contains('bad'), null, WAIT);
  const stepError = await page.textContent('[data-error-for="program.5"]');
  check('an unreachable move: the error is shown at its step', stepError.includes('step 6') || stepError.includes('program[5]'), stepError.slice(0, 120));
  await replanned(() => page.fill('input[data-path="program.5.movel.xyz.0"]', '0'));
  expectHttpErrors = false;
  const c4 = await replanned(() => page.click('button[data-step-remove="6"]'), c3);
  check('removing the wait: cycle time - 1.2 s', Math.abs(c3 - c4 - 1.2) < 1e-6 && (await page.$$('fieldset.step')).length === 9, `${c3} -> ${c4} s`);
  await replanned(() => page.click('button[data-add-step="wait"]'));
  const c5 = await replanned(() => page.fill('input[data-path="program.9.wait"]', '0.3'));
  check('adding a wait step at the end', Math.abs(c5 - c4 - 0.3) < 1e-6, `${c4} -> ${c5} s`);
  await shot('08-program-form.png');
  const [programYaml] = await Promise.all([page.waitForEvent('download', WAIT), page.click('#save-yaml')]);
  const programPath = join(work, 'program.yaml');
  await programYaml.saveAs(programPath);
  const [programCsv] = await Promise.all([page.waitForEvent('download', WAIT), page.click('#export-csv')]);
  const programCsvPath = join(work, 'program-studio.csv');
  await programCsv.saveAs(programCsvPath);
  execFileSync(pickplace, ['plan', programPath, '--csv', join(work, 'program-cli.csv')], { stdio: ['ignore', 'ignore', 'inherit'] });
  const pa = readFileSync(programCsvPath, 'utf8'), pb = readFileSync(join(work, 'program-cli.csv'), 'utf8');
  check('the edited program: exported CSV equals `pickplace plan --csv` of the saved YAML', pa === pb && pa.length > 1000, `${pa.length} vs ${pb.length} bytes`);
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
