// The cell in the studio (issues 12 and 16), in the browser test (browser_test.mjs runs these
// with its page and helpers): the post cell's obstacle drawn with its label; the post's size
// edited in the form replans (120 mm high: the joint move is routed around it and the path
// changes); an obstacle added, switched to a cylinder and removed, each edit replanned; a
// colliding cell (planning.avoid_collisions: false) shows the collision as a mark on the
// timeline, a click on the mark or on the list entry jumps playback there, and the colliding
// part is drawn red at that moment (and not at the start). Every wait is for a condition.

/// t: {page, check, waitFor, edit, shot}.
export async function cellChecks({ page, check, waitFor, edit, shot }) {
  const example = new URL('../../examples/post_cell.yaml', import.meta.url).pathname;
  await page.setInputFiles('#file', example);
  await waitFor(
    'post_cell.yaml to load',
    () => document.querySelector('#program-source').textContent === 'task: post_cell.yaml',
  );
  await edit('loading post_cell.yaml', async () => {});
  const obstacles = () => page.evaluate(() => window.studio.obstacles());
  const drawn = await obstacles();
  const post = drawn.find((o) => o.name === 'post');
  // Positions are the server's doubles; extents come from three.js's float32 geometry.
  const near = (a, b, tol = 1e-9) => a.every((v, i) => Math.abs(v - b[i]) < tol);
  check(
    'the post is drawn: a 30 x 30 x 60 mm box standing at (120, 120, -20) mm, labelled',
    drawn.length === 1 &&
      post?.kind === 'box' &&
      near(post.position, [0.12, 0.12, -0.02]) &&
      near(post.extent, [0.03, 0.03, 0.06], 1e-6) &&
      post.label &&
      /^[0-9a-f]{6}$/.test(post.color),
    JSON.stringify(drawn),
  );
  const summary = await page.$eval('#plan-summary', (e) => ({
    clearance: Number(e.dataset.clearance),
    text: e.textContent,
  }));
  const answer = await page.evaluate(() => window.studio.program.plan.answer.clearance_m);
  check(
    "the summary gives the plan's clearance in mm",
    summary.clearance === answer &&
      answer > 0 &&
      summary.text.includes(`clearance ${(answer * 1000).toFixed(1)} mm`),
    summary.text,
  );
  const labelText = await page.$$eval('.obstacle-label', (ls) => ls.map((l) => l.textContent));
  check('its label names it', labelText.join() === 'post', labelText.join());
  check(
    'the post is in the form, its height 60 mm',
    (await page.inputValue('input[data-path="obstacles.0.box.2"]')) === '60',
  );

  // The post 120 mm high: the straight joint move would pass through it; the plan goes around.
  const before = await page.evaluate(() => JSON.stringify(window.studio.program.plan.path));
  await edit('the post 120 mm high', () =>
    page.fill('input[data-path="obstacles.0.box.2"]', '120'),
  );
  const tall = await page.evaluate(() => ({
    post: window.studio.obstacles().find((o) => o.name === 'post'),
    routed: window.studio.program.plan.answer.stages
      .filter((s) => s.routed?.around?.includes('post'))
      .map((s) => s.name),
    path: JSON.stringify(window.studio.program.plan.path),
    yaml: window.studio.program.document.data.obstacles[0].box,
  }));
  check(
    'the taller post is drawn 120 mm high',
    Math.abs(tall.post.extent[2] - 0.12) < 1e-6,
    JSON.stringify(tall.post),
  );
  check(
    'the replan routes around the post and the path on screen is the new one',
    tall.routed.length > 0 && tall.path !== before,
    `routed: ${tall.routed.join(', ')}`,
  );
  // The edit goes into the user's own text: the post's line keeps its comment (save YAML).
  const saved = await page.evaluate(async () => {
    const r = await fetch('/api/task/yaml', {
      method: 'POST',
      headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify(window.studio.program.document.body()),
    });
    return (await r.json()).yaml;
  });
  const postLine = saved.split('\n').find((l) => l.includes('name: post')) ?? '';
  check(
    "the saved YAML has the new height on the post's own line, its comment kept",
    postLine.includes('box: [30, 30, 120]') && postLine.includes('# x, y, height; on the table'),
    postLine,
  );
  await shot('09-cell-routed.png');

  // Add an obstacle, make it a cylinder, remove it: every edit replans and redraws.
  await edit('adding an obstacle', () => page.click('#add-obstacle'));
  let names = (await obstacles()).map((o) => `${o.name}:${o.kind}`).join();
  check('an added obstacle is drawn', names === 'post:box,obstacle2:box', names);
  await edit('obstacle 2 a cylinder', () =>
    page.selectOption('select[data-obstacle-kind="1"]', 'cylinder'),
  );
  await edit('obstacle 2 of radius 25 mm', () =>
    page.fill('input[data-path="obstacles.1.cylinder.radius"]', '25'),
  );
  const cylinder = (await obstacles()).find((o) => o.name === 'obstacle2');
  check(
    'obstacle 2 is a cylinder of radius 25 mm, 60 mm high, standing on its bottom face',
    cylinder?.kind === 'cylinder' &&
      near(cylinder.extent, [0.05, 0.05, 0.06], 1e-6) &&
      Math.abs(cylinder.position[2] + 0.02) < 1e-9,
    JSON.stringify(cylinder),
  );
  await edit('removing obstacle 2', () => page.click('button[data-remove-obstacle="1"]'));
  names = (await obstacles()).map((o) => o.name).join();
  check('a removed obstacle is gone', names === 'post', names);

  // A colliding cell: the straight move through the tall post.
  check(
    'the form has the planning box, routing on by default',
    (await page.inputValue('select[data-path="planning.avoid_collisions"]')) === 'true',
  );
  await edit(
    'route around obstacles: false (planning.avoid_collisions)',
    () => page.selectOption('select[data-path="planning.avoid_collisions"]', 'false'),
    { error: true },
  );
  const collides = await page.evaluate(() => ({
    collides: document.querySelector('#plan-summary').dataset.collides,
    summary: document.querySelector('#plan-summary').textContent,
    collisions: window.studio.program.plan.collisions.length,
    marks: [...document.querySelectorAll('#timeline .mark[data-kind="collision"]')].map((m) =>
      Number(m.dataset.t),
    ),
  }));
  check(
    'a colliding plan says so and names the post',
    collides.collides === 'true' && collides.summary.includes("'post'"),
    collides.summary.slice(0, 200),
  );
  check(
    'every collision is a mark on the timeline',
    collides.marks.length === collides.collisions && collides.marks.length > 0,
    JSON.stringify(collides),
  );
  await page.evaluate(() => window.studio.playback.seek(0));
  const atStart = await page.evaluate(() => ({
    parts: window.studio.contactParts(),
    red: window.studio.contactMeshes(),
  }));
  check(
    'at t = 0 no part is drawn red',
    atStart.parts.length === 0 && atStart.red === 0,
    JSON.stringify(atStart),
  );
  // A click on a mark or a list entry: playback moves to the time the element carries.
  const clickAndWaitForItsTime = async (locator, what) => {
    const t = Number(await locator.getAttribute('data-t'));
    await locator.click();
    await waitFor(
      `playback at the ${what}`,
      (want) => Math.abs(Number(document.querySelector('#time').dataset.time) - want) < 1e-9,
      t,
    );
    return t;
  };
  const markT = await clickAndWaitForItsTime(
    page.locator('#timeline .mark[data-kind="collision"]').first(),
    'collision mark',
  );
  const atMark = await page.evaluate(() => ({
    parts: window.studio.contactParts(),
    red: window.studio.contactMeshes(),
    post: window.studio.obstacles().find((o) => o.name === 'post').contact,
  }));
  check(
    'a click on the collision mark jumps there: the colliding part red (and visible), the post in contact',
    atMark.parts.length > 0 && atMark.red > 0 && atMark.post,
    `t = ${markT} s, ${JSON.stringify(atMark)}`,
  );
  await shot('10-collision.png');
  await page.evaluate(() => window.studio.playback.seek(0));
  const entryT = await clickAndWaitForItsTime(
    page.locator('#collisions li').last(),
    'collision list entry',
  );
  const atEntry = await page.evaluate(() => ({
    t: Number(document.querySelector('#time').dataset.time),
    parts: window.studio.contactParts(),
  }));
  check(
    'a click on a collision in the list jumps there, the part red again',
    atEntry.t === entryT && entryT > 0 && atEntry.parts.length > 0,
    `t = ${entryT} s, ${JSON.stringify(atEntry)}`,
  );

  // Routing back on: the plan is clean again, nothing red, no collision mark.
  await edit('route around obstacles: true', () =>
    page.selectOption('select[data-path="planning.avoid_collisions"]', 'true'),
  );
  const clean = await page.evaluate(() => ({
    marks: document.querySelectorAll('#timeline .mark[data-kind="collision"]').length,
    parts: window.studio.contactParts(),
    list: document.querySelector('#collisions').hidden,
  }));
  check(
    'routed again: no collision mark, no red part, no collision list',
    clean.marks === 0 && clean.parts.length === 0 && clean.list,
    JSON.stringify(clean),
  );
}
