// Why it cannot reach: the arm's reach envelope on demand, as a cloud of TCP positions from FK
// of joint samples within the limits (seeded: the same robot, the same cloud), the points
// within ±SECTION_M of a height (the target's) drawn as a section in a stronger colour; and the
// point of the plan's path nearest to a singularity (least manipulability), marked in 3D.
import * as THREE from 'three';
import { CSS2DObject } from 'three/examples/jsm/renderers/CSS2DRenderer.js';
import { linkFrames } from './kinematics.js';

export const REACH_SAMPLES = 6000;
const SECTION_M = 0.005;

/// A deterministic generator in [0, 1) (mulberry32), so the cloud does not change between runs.
function random(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/// TCP positions [m] of `n` joint samples uniform within the joint limits (±180° for a joint
/// without limits). Joint 6 turns the tool about its own axis only: it is sampled too, the TCP
/// can sit off that axis.
export function reachPoints(robot, n = REACH_SAMPLES) {
  const next = random(16);
  const out = new Float32Array(n * 3);
  for (let k = 0; k < n; k++) {
    const q = robot.joints.map((j) => {
      const lo = Number.isFinite(j.min) ? j.min : -Math.PI;
      const hi = Number.isFinite(j.max) ? j.max : Math.PI;
      return lo + (hi - lo) * next();
    });
    const e = linkFrames(robot, q).tcp.elements;
    out.set([e[12], e[13], e[14]], k * 3);
  }
  return out;
}

export class ReachView {
  /// scene: the StudioScene (its world group; requestRender).
  constructor(scene) {
    this.scene = scene;
    this.group = new THREE.Group();
    this.group.visible = false;
    scene.world.add(this.group);
    this.robotKey = null;
    this.points = null;
    this.height = 0;
    this.singularity = null;
  }

  /// Shows or hides the envelope of `robot`, its section at height z [m].
  show(on, robot, z) {
    this.group.visible = on;
    if (on) this.update(robot, z);
    this.scene.requestRender();
  }

  update(robot, z) {
    const key = JSON.stringify([robot.joints, robot.base, robot.tool, robot.convention]);
    if (key !== this.robotKey) {
      this.robotKey = key;
      this.points = reachPoints(robot);
      this.height = null;
    }
    if (z === this.height) return;
    this.height = z;
    this.group.clear();
    const cloud = [];
    const section = [];
    for (let k = 0; k < this.points.length; k += 3) {
      const p = this.points.subarray(k, k + 3);
      (Math.abs(p[2] - z) <= SECTION_M ? section : cloud).push(p[0], p[1], p[2]);
    }
    const add = (array, color, size) => {
      const geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.Float32BufferAttribute(array, 3));
      const material = new THREE.PointsMaterial({ color, size, sizeAttenuation: false });
      this.group.add(new THREE.Points(geometry, material));
    };
    add(cloud, 0x74c0fc, 2);
    add(section, 0x1864ab, 5);
    this.sectionCount = section.length / 3;
    this.scene.requestRender();
  }

  /// The plan's point of least manipulability: a purple ball with its value, on the TCP path.
  setSingularity(plan) {
    if (this.singularity) {
      this.scene.world.remove(this.singularity.mesh);
      this.singularity.div.remove();
      this.singularity = null;
    }
    const a = plan?.answer ?? {};
    const samples = a.samples ?? {};
    const t = a.min_manipulability_t;
    if (!Number.isFinite(t) || !samples.t?.length || !samples.tcp?.length) return;
    let best = 0;
    for (let i = 1; i < samples.t.length; i++)
      if (Math.abs(samples.t[i] - t) < Math.abs(samples.t[best] - t)) best = i;
    const mesh = new THREE.Mesh(
      new THREE.SphereGeometry(0.006, 16, 10),
      new THREE.MeshBasicMaterial({ color: 0x9c36b5 }),
    );
    mesh.position.set(...samples.tcp[best]);
    const div = document.createElement('div');
    div.className = 'singularity-label';
    div.textContent = `least manipulability ${a.min_manipulability.toExponential(2)} m³`;
    const label = new CSS2DObject(div);
    label.position.set(0, 0, 0.015);
    mesh.add(label);
    this.scene.world.add(mesh);
    this.singularity = { mesh, div, t, position: samples.tcp[best], value: a.min_manipulability };
    this.scene.requestRender();
  }
}
