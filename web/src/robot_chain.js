// Forward kinematics of a general chain (a URDF robot: /api/robot's "chain"), in the browser as
// kinematics.js does for DH rows: frame i = frame i-1 * origin_i * Motion_i(q_i), the flange =
// joint frame 6 * flange. Same layout as linkFrames: [0] base, [1..5] joint frames, [6] flange,
// [7] TCP, and each joint's axis.
import * as THREE from 'three';
import { matrixFromRows } from './kinematics.js';

function motion(joint, q) {
  const axis = joint._axis ?? (joint._axis = new THREE.Vector3(...joint.axis).normalize());
  if (joint.type === 'prismatic') {
    return new THREE.Matrix4().makeTranslation(axis.x * q, axis.y * q, axis.z * q);
  }
  return new THREE.Matrix4().makeRotationAxis(axis, q);
}

export function chainLinkFrames(robot, q, base, tool) {
  const chain = robot.chain;
  const frames = [base.clone()];
  const axes = [];
  let X = base.clone();
  for (let i = 0; i < 6; i++) {
    const joint = chain.joints[i];
    const origin = joint._origin ?? (joint._origin = matrixFromRows(joint.origin));
    X = X.clone().multiply(origin);
    const e = X.elements;
    const direction = new THREE.Vector3(...joint.axis).normalize().transformDirection(X);
    axes.push({ point: new THREE.Vector3(e[12], e[13], e[14]), direction });
    X.multiply(motion(joint, q[i]));
    frames.push(X);
  }
  const flange = chain._flange ?? (chain._flange = matrixFromRows(chain.flange));
  frames[6] = frames[6].clone().multiply(flange);
  frames.push(frames[6].clone().multiply(tool));
  return { frames, axes, tcp: frames[7] };
}
