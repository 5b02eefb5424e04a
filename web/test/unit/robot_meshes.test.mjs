// A URDF robot's visuals by chain frame (robot_meshes.js), without a browser: the meshes the
// view paints red for the collision part "link k" are the visuals of frame k, and only those.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import * as THREE from 'three';
import { RobotMeshes } from '../../src/robot_meshes.js';

const identity = [
  [1, 0, 0, 0],
  [0, 1, 0, 0],
  [0, 0, 1, 0],
  [0, 0, 0, 1],
];
const box = { kind: 'box', size: [0.1, 0.1, 0.1], origin: identity };
const sphere = { kind: 'sphere', radius: 0.05, origin: identity };

test("link k's meshes are the visuals of chain frame k: two links in frame 2, none in 3", () => {
  const robot = {
    links: [
      { frame: 0, X_frame_link: identity, visual: [box] },
      { frame: 2, X_frame_link: identity, visual: [box, sphere] },
      { frame: 2, X_frame_link: identity, visual: [sphere] },
      { frame: 4, X_frame_link: identity, visual: [] },
    ],
  };
  const meshes = new RobotMeshes(new THREE.Group(), robot, () => {});
  assert.equal(meshes.drawsArm, true);
  assert.equal(meshes.meshesOf(0).length, 1);
  const frame2 = meshes.meshesOf(2);
  assert.equal(frame2.length, 3);
  assert.ok(frame2.every((m) => m.isMesh));
  assert.deepEqual(
    frame2.map((m) => m.geometry.type),
    ['BoxGeometry', 'SphereGeometry', 'SphereGeometry'],
  );
  assert.equal(meshes.meshesOf(3).length, 0);
  assert.equal(meshes.meshesOf(4).length, 0);
});

test('a robot without visuals draws nothing: the view keeps its capsules', () => {
  const meshes = new RobotMeshes(new THREE.Group(), { joints: [] }, () => {});
  assert.equal(meshes.drawsArm, false);
  assert.equal(meshes.meshesOf(1).length, 0);
});
