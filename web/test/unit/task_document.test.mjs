// The task document without a browser: key paths, revisions, normalisation.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  TaskDocument,
  obstacleKind,
  parsePath,
  pathKey,
  stepKind,
  targetMode,
} from '../../src/task_document.js';

test('key paths: the server error field form and the form data-path form', () => {
  assert.deepEqual(parsePath('tasks[0].place.xyz[1]'), ['tasks', 0, 'place', 'xyz', 1]);
  assert.deepEqual(parsePath('tasks.0.place.xyz.1'), ['tasks', 0, 'place', 'xyz', 1]);
  assert.deepEqual(parsePath('program[12].movel'), ['program', 12, 'movel']);
  assert.deepEqual(parsePath('home[2]'), ['home', 2]);
  assert.deepEqual(parsePath('motion.joint.speed'), ['motion', 'joint', 'speed']);
  assert.deepEqual(parsePath('objects[1].at.rpy[0]'), ['objects', 1, 'at', 'rpy', 0]);
  assert.equal(pathKey(parsePath('tasks[3].approach')), 'tasks.3.approach');
});

function documentWithLog(data) {
  const doc = new TaskDocument();
  const log = [];
  doc.onChange((change) => log.push({ ...change, revision: doc.revision }));
  doc.replace(data, 'test.yaml');
  return { doc, log };
}

test('every change bumps the revision and tells the listeners whether the shape changed', () => {
  const { doc, log } = documentWithLog({
    tasks: [{ pick: 'cube', approach: 50 }],
    objects: [{ name: 'cube' }],
  });
  assert.deepEqual(log, [{ structural: true, replaced: true, revision: 1 }]);
  doc.set(['tasks', 0, 'approach'], 40);
  doc.delete(['tasks', 0, 'approach']);
  doc.addTask();
  doc.move('tasks', 1, 0);
  doc.remove('tasks', 0);
  assert.deepEqual(
    log.map((c) => [c.revision, c.structural]),
    [
      [1, true],
      [2, false],
      [3, false],
      [4, true],
      [5, true],
      [6, true],
    ],
  );
  assert.deepEqual(doc.data.tasks, [{ pick: 'cube' }]);
  assert.equal(doc.get(['tasks', 0, 'approach']), undefined);
});

test('a move out of the list changes nothing', () => {
  const { doc, log } = documentWithLog({ program: [{ wait: 1 }, { wait: 2 }] });
  doc.move('program', 0, -1);
  doc.move('program', 1, 2);
  assert.equal(log.length, 1);
  doc.move('program', 1, 0);
  assert.deepEqual(doc.data.program, [{ wait: 2 }, { wait: 1 }]);
});

test('a vector element: a missing or short vector becomes the fallback first', () => {
  const { doc } = documentWithLog({ tasks: [{ place: { xyz: [1, 2] } }] });
  doc.setElement(['tasks', 0, 'place', 'xyz'], 2, 30, [0, 0, 0]);
  assert.deepEqual(doc.data.tasks[0].place.xyz, [0, 0, 30]);
  doc.setElement(['tasks', 0, 'place', 'rpy'], 0, 90, [180, 0, 0]);
  assert.deepEqual(doc.data.tasks[0].place.rpy, [90, 0, 0]);
});

test('replace: "- grip" and "- release" become mappings; units default to mm and deg', () => {
  const { doc } = documentWithLog({ program: ['grip', { movej: 'home' }, 'release', null] });
  assert.deepEqual(doc.data.program, [
    { grip: null },
    { movej: 'home' },
    { release: null },
    { wait: 0.5 },
  ]);
  assert.deepEqual(doc.data.program.map(stepKind), ['grip', 'movej', 'release', 'wait']);
  assert.deepEqual(doc.units(), { length: 'mm', angle: 'deg' });
  doc.replace({ units: { length: 'm' } }, 'other.yaml');
  assert.deepEqual(doc.units(), { length: 'm', angle: 'deg' });
  assert.equal(doc.source, 'other.yaml');
});

test('target modes and pose names', () => {
  assert.equal(targetMode('above_pick'), 'pose name');
  assert.equal(targetMode([0, 0, 0, 0, 0, 0]), 'joints');
  assert.equal(targetMode({ joints: [0, 0, 0, 0, 0, 0] }), 'joints');
  assert.equal(targetMode({ xyz: [0, 0, 0] }), 'TCP pose');
  const { doc } = documentWithLog({ poses: { above: {}, pick: {} } });
  assert.deepEqual(doc.poseNames({ poses: { ready: {}, home: {} } }), [
    'above',
    'pick',
    'home',
    'ready',
  ]);
});

test('a document read from a file is sent as the edit envelope of that file', () => {
  const doc = new TaskDocument();
  doc.replace({ robot: 'seed6r' }, 'bare');
  assert.deepEqual(doc.body(), { robot: 'seed6r' });
  const yaml = '# mine\nrobot: seed6r\n';
  doc.replace({ robot: 'seed6r' }, 'my.yaml', yaml);
  doc.set(['home'], [0, 0, 0, 0, 0, 0]);
  assert.deepEqual(doc.body(), {
    task: { robot: 'seed6r', home: [0, 0, 0, 0, 0, 0] },
    original: { yaml, source: 'my.yaml' },
  });
});

test('obstacles: added on the table with a name of their own, switched from shape to shape', () => {
  const { doc, log } = documentWithLog({
    table: { z: -20 },
    obstacles: [{ name: 'obstacle2', box: [30, 30, 60], at: { xyz: [120, 120, -20] } }],
  });
  doc.addObstacle();
  const added = doc.list('obstacles')[1];
  assert.equal(added.name, 'obstacle3'); // obstacle2 is taken
  assert.deepEqual(added.box, [30, 30, 60]);
  assert.equal(added.at.xyz[2], -20); // on the table top
  assert.equal(obstacleKind(added), 'box');
  doc.setObstacleKind(1, 'cylinder');
  assert.deepEqual(doc.list('obstacles')[1], {
    name: 'obstacle3',
    at: added.at,
    cylinder: { radius: 15, height: 60 },
  });
  assert.equal(obstacleKind(doc.list('obstacles')[1]), 'cylinder');
  doc.setObstacleKind(1, 'sphere');
  assert.equal(obstacleKind(doc.list('obstacles')[1]), 'sphere');
  assert.equal('cylinder' in doc.list('obstacles')[1], false);
  doc.setObstacleKind(1, 'teapot'); // no such shape: nothing changes
  assert.equal(obstacleKind(doc.list('obstacles')[1]), 'sphere');
  assert.equal(log.filter((c) => c.structural).length, 4); // replace, add, two switches
  assert.equal(obstacleKind({ name: 'jig', mesh: 'jig.stl' }), 'mesh');
});
