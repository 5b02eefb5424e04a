// Forward kinematics of a DH chain in the browser, for drawing at 60 frames per second without
// a round trip (the server's /api/fk is the reference; the browser test compares the two).
import * as THREE from 'three';
import { chainLinkFrames } from './robot_chain.js';

export function matrixFromRows(rows) {
  const m = new THREE.Matrix4();
  m.set(...rows[0], ...rows[1], ...rows[2], ...(rows[3] ?? [0, 0, 0, 1]));
  return m;
}

/// The transform of one DH row at joint angle q.
export function dhTransform(robot, i, q) {
  const j = robot.joints[i];
  const theta = q + j.offset;
  const ct = Math.cos(theta),
    st = Math.sin(theta);
  const ca = Math.cos(j.alpha),
    sa = Math.sin(j.alpha);
  const m = new THREE.Matrix4();
  if (robot.convention === 'modified') {
    m.set(
      ct,
      -st,
      0,
      j.a,
      st * ca,
      ct * ca,
      -sa,
      -sa * j.d,
      st * sa,
      ct * sa,
      ca,
      ca * j.d,
      0,
      0,
      0,
      1,
    );
  } else {
    m.set(
      ct,
      -st * ca,
      st * sa,
      j.a * ct,
      st,
      ct * ca,
      -ct * sa,
      j.a * st,
      0,
      sa,
      ca,
      j.d,
      0,
      0,
      0,
      1,
    );
  }
  return m;
}

/// Every frame in the world: [0] base frame, [1..6] DH frames (6 = flange), [7] TCP; and each
/// joint's axis (point, direction).
export function linkFrames(robot, q) {
  const base = robot._base ?? (robot._base = matrixFromRows(robot.base.matrix));
  const tool = robot._tool ?? (robot._tool = matrixFromRows(robot.tool.matrix));
  if (robot.chain) return chainLinkFrames(robot, q, base, tool); // a URDF robot
  const frames = [base.clone()];
  for (let i = 0; i < 6; i++) frames.push(frames[i].clone().multiply(dhTransform(robot, i, q[i])));
  frames.push(frames[6].clone().multiply(tool));
  const axes = [];
  for (let i = 0; i < 6; i++) {
    const f = robot.convention === 'modified' ? frames[i + 1] : frames[i];
    const e = f.elements;
    axes.push({
      point: new THREE.Vector3(e[12], e[13], e[14]),
      direction: new THREE.Vector3(e[8], e[9], e[10]),
    });
  }
  return { frames, axes, tcp: frames[7] };
}

/// Roll-pitch-yaw of a rotation (fixed X, Y, Z; R = Rz(yaw) Ry(pitch) Rx(roll)), as the library.
export function rpyFromMatrix(m) {
  const e = m.elements; // column-major: R(r,c) = e[c*4 + r]
  const R = (r, c) => e[c * 4 + r];
  const cp = Math.hypot(R(0, 0), R(1, 0));
  const pitch = Math.atan2(-R(2, 0), cp);
  if (cp < 1e-12) return { roll: 0, pitch, yaw: Math.atan2(-R(0, 1), R(1, 1)) };
  return { roll: Math.atan2(R(2, 1), R(2, 2)), pitch, yaw: Math.atan2(R(1, 0), R(0, 0)) };
}

export function matrixFromXyzRpy(x, y, z, roll, pitch, yaw) {
  const m = new THREE.Matrix4();
  const cr = Math.cos(roll),
    sr = Math.sin(roll);
  const cp = Math.cos(pitch),
    sp = Math.sin(pitch);
  const cy = Math.cos(yaw),
    sy = Math.sin(yaw);
  m.set(
    cy * cp,
    cy * sp * sr - sy * cr,
    cy * sp * cr + sy * sr,
    x,
    sy * cp,
    sy * sp * sr + cy * cr,
    sy * sp * cr - cy * sr,
    y,
    -sp,
    cp * sr,
    cp * cr,
    z,
    0,
    0,
    0,
    1,
  );
  return m;
}

export function rowsFromMatrix(m) {
  const e = m.elements;
  return [0, 1, 2, 3].map((r) => [0, 1, 2, 3].map((c) => e[c * 4 + r]));
}

export const DEG = 180 / Math.PI;
export const RAD = Math.PI / 180;
