// The obstacles' geometry and colours without a browser (obstacles.js): z up, a box and a
// cylinder standing on their bottom face's centre, a sphere about its centre, a mesh as sent;
// the file's colour when three.js reads it, else the stable colour of the name.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { obstacleColor, obstacleGeometry } from '../../src/obstacles.js';
import { colorOfName } from '../../src/targets.js';

const bounds = (geometry) => {
  geometry.computeBoundingBox();
  const { min, max } = geometry.boundingBox;
  return [min.x, min.y, min.z, max.x, max.y, max.z].map((v) => Math.round(v * 1e6) / 1e6);
};

test('a box stands on its bottom face: x, y about O, z from 0 to its height', () => {
  const g = obstacleGeometry({ shape: 'box', size: [0.03, 0.04, 0.08] });
  assert.deepEqual(bounds(g), [-0.015, -0.02, 0, 0.015, 0.02, 0.08]);
});

test("a cylinder's axis is z (three.js's is y), its bottom face at O", () => {
  const g = obstacleGeometry({ shape: 'cylinder', radius: 0.015, height: 0.08 });
  assert.deepEqual(bounds(g), [-0.015, -0.015, 0, 0.015, 0.015, 0.08]);
});

test('a sphere about its centre; a mesh as its vertices and triangles', () => {
  assert.deepEqual(
    bounds(obstacleGeometry({ shape: 'sphere', radius: 0.02 })),
    [-0.02, -0.02, -0.02, 0.02, 0.02, 0.02],
  );
  const mesh = obstacleGeometry({
    shape: 'mesh',
    vertices: [
      [0, 0, 0],
      [0.04, 0, 0],
      [0, 0.04, 0],
      [0, 0, 0.04],
    ],
    triangles: [
      [0, 2, 1],
      [0, 1, 3],
      [0, 3, 2],
      [1, 2, 3],
    ],
  });
  assert.equal(mesh.index.count, 12);
  assert.deepEqual(bounds(mesh), [0, 0, 0, 0.04, 0.04, 0.04]);
  assert.equal(obstacleGeometry({ shape: 'teapot' }), null);
});

test("colours: the file's (hex or CSS name), else the name's stable colour", () => {
  assert.equal(obstacleColor({ name: 'a', color: '#ff8800' }).getHexString(), 'ff8800');
  assert.equal(obstacleColor({ name: 'a', color: 'Grey' }).getHexString(), '808080');
  const byName = colorOfName('post').toString(16).padStart(6, '0');
  assert.equal(obstacleColor({ name: 'post', color: null }).getHexString(), byName);
  assert.equal(obstacleColor({ name: 'post', color: 'no such colour' }).getHexString(), byName);
});
