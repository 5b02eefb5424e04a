// The 3D view: z up, orbit/pan/zoom, view presets, floor grid, table, the arm drawn from its
// model, gripper, objects, the TCP path, DH frames with labels and the IK target gizmo.
// Renders only when something changed (requestRender), never in an idle loop.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { TransformControls } from 'three/examples/jsm/controls/TransformControls.js';
import { CSS2DRenderer, CSS2DObject } from 'three/examples/jsm/renderers/CSS2DRenderer.js';
import { RobotMeshes } from './robot_meshes.js';

const Y = new THREE.Vector3(0, 1, 0);
const LINK_COLOR = 0xf08c2b;
const JOINT_COLOR = 0x3a4a5e;
const OBJECT_COLORS = [0x2f9e44, 0x1c7ed6, 0xe8590c, 0x9c36b5, 0xf59f00, 0x0ca678];
// A part of the arm in contact with the cell during playback.
const CONTACT_MATERIAL = new THREE.MeshStandardMaterial({
  color: 0xe03131,
  emissive: 0x660000,
  roughness: 0.5,
});

/// A cylinder between two points, reused as the arm moves.
class Segment {
  constructor(parent, radius, material) {
    this.mesh = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, 1, 24), material);
    this.mesh.castShadow = false;
    parent.add(this.mesh);
  }
  set(a, b) {
    const dir = new THREE.Vector3().subVectors(b, a);
    const length = dir.length();
    this.mesh.visible = length > 1e-6;
    if (!this.mesh.visible) return;
    this.mesh.position.copy(a).addScaledVector(dir, 0.5);
    this.mesh.quaternion.setFromUnitVectors(Y, dir.divideScalar(length));
    this.mesh.scale.set(1, length, 1);
  }
}

export class StudioScene {
  constructor(container) {
    this.container = container;
    this.renderCount = 0;
    this.pending = false;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.setClearColor(0xe9edf2);
    container.appendChild(this.renderer.domElement);
    this.labels = new CSS2DRenderer();
    this.labels.domElement.style.position = 'absolute';
    this.labels.domElement.style.top = '0';
    this.labels.domElement.style.left = '0';
    this.labels.domElement.style.pointerEvents = 'none';
    container.appendChild(this.labels.domElement);

    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.005, 50);
    this.camera.up.set(0, 0, 1);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(2, 1.5, 3);
    this.scene.add(sun);

    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.zoomToCursor = true; // the wheel zooms toward the point under the cursor
    this.controls.addEventListener('change', () => this.requestRender());

    this.world = new THREE.Group();
    this.scene.add(this.world);
    this.arm = new THREE.Group();
    this.world.add(this.arm);
    this.frameGroup = new THREE.Group();
    this.frameGroup.visible = false;
    this.world.add(this.frameGroup);
    this.objectGroup = new THREE.Group();
    this.world.add(this.objectGroup);
    this.pathLine = null;
    this.showLabels = true;

    this.target = new THREE.Group();
    this.target.add(new THREE.AxesHelper(0.04));
    this.targetBall = new THREE.Mesh(
      new THREE.SphereGeometry(0.006, 16, 12),
      new THREE.MeshStandardMaterial({ color: 0x2e7d32 }),
    );
    this.target.add(this.targetBall);
    this.target.visible = false;
    this.world.add(this.target);
    this.gizmo = new TransformControls(this.camera, this.renderer.domElement);
    this.gizmo.setSize(0.8);
    this.gizmo.addEventListener('dragging-changed', (e) => {
      this.controls.enabled = !e.value;
    });
    this.gizmo.addEventListener('change', () => this.requestRender());
    this.gizmo.addEventListener('objectChange', () =>
      this.onTargetMoved?.(this.target.matrixWorld.clone()),
    );
    this.gizmoHelper = this.gizmo.getHelper ? this.gizmo.getHelper() : this.gizmo;
    this.gizmoHelper.visible = false;
    this.scene.add(this.gizmoHelper);

    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  requestRender() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.render();
    });
  }

  render() {
    this.renderCount++;
    this.renderer.render(this.scene, this.camera);
    this.labels.render(this.scene, this.camera);
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth),
      h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h);
    this.labels.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }

  /// Builds the arm's meshes for a robot (from /api/robot).
  setRobot(robot) {
    this.robot = robot;
    this.arm.clear();
    this.frameGroup.clear();
    let reach = 0;
    for (const j of robot.joints) reach += Math.abs(j.a) + Math.abs(j.d);
    if (robot.chain) reach = robot.chain_length; // a URDF robot: no DH rows
    this.reach = Math.max(reach, 0.1);
    this.meshes = new RobotMeshes(this.arm, robot, () => this.requestRender());
    const r = this.reach * 0.03;
    this.linkRadius = r;
    const linkMaterial = new THREE.MeshStandardMaterial({
      color: LINK_COLOR,
      roughness: 0.55,
      metalness: 0.1,
    });
    const jointMaterial = new THREE.MeshStandardMaterial({
      color: JOINT_COLOR,
      roughness: 0.4,
      metalness: 0.3,
    });
    const toolMaterial = new THREE.MeshStandardMaterial({
      color: 0x8a96a3,
      roughness: 0.4,
      metalness: 0.5,
    });
    // Pedestal from the floor to the base frame, then two segments per DH row, then the tool.
    this.pedestal = new Segment(this.arm, r * 1.8, jointMaterial);
    this.segments = [];
    for (let i = 0; i < 6; i++)
      this.segments.push([
        new Segment(this.arm, r, linkMaterial),
        new Segment(this.arm, r, linkMaterial),
      ]);
    this.toolSegment = new Segment(this.arm, r * 0.6, toolMaterial);
    this.joints = [];
    for (let i = 0; i < 6; i++) {
      const radius = r * (i < 3 ? 1.45 : 1.2);
      this.joints.push(new Segment(this.arm, radius, jointMaterial));
    }
    // Gripper: palm and two fingers in the TCP frame (tool z out of the flange).
    this.gripper = new THREE.Group();
    this.gripper.matrixAutoUpdate = false;
    const palm = new THREE.Mesh(new THREE.BoxGeometry(r * 1.6, r * 4.2, r * 0.8), toolMaterial);
    palm.position.set(0, 0, -r * 0.9);
    this.gripper.add(palm);
    this.fingers = [-1, 1].map((side) => {
      const finger = new THREE.Mesh(
        new THREE.BoxGeometry(r * 1.2, r * 0.45, r * 2.6),
        toolMaterial,
      );
      finger.userData.side = side;
      this.gripper.add(finger);
      return finger;
    });
    this.setGripper(1, 0.03);
    this.arm.add(this.gripper);

    // DH frames 0..6 and the TCP: RGB = XYZ, with labels.
    this.frameAxes = [];
    const names = ['{0}', '{1}', '{2}', '{3}', '{4}', '{5}', '{6}', 'TCP'];
    for (let i = 0; i < 8; i++) {
      const axes = new THREE.AxesHelper(this.reach * (i === 7 ? 0.12 : 0.1));
      axes.matrixAutoUpdate = false;
      axes.material.depthTest = false;
      axes.renderOrder = 2;
      const el = document.createElement('div');
      el.className = 'frame-label';
      el.textContent = names[i];
      const label = new CSS2DObject(el);
      label.position.set(this.reach * 0.02, this.reach * 0.02, this.reach * 0.02);
      axes.add(label);
      this.frameGroup.add(axes);
      this.frameAxes.push(axes);
    }
    this.frameLabels = this.frameAxes.map((a) => a.children[0]);
    this.setLabelsVisible(this.showLabels);
    this.setScene(null, []);
    this.setView('iso');
  }

  /// The arm at one configuration: frames from kinematics.linkFrames.
  setArm(kin) {
    const { frames, axes } = kin;
    const origin = (m) => new THREE.Vector3().setFromMatrixPosition(m);
    const zAxis = (m) => new THREE.Vector3().setFromMatrixColumn(m, 2);
    const base = origin(frames[0]);
    this.pedestal.set(new THREE.Vector3(base.x, base.y, Math.min(this.floorZ ?? 0, base.z)), base);
    for (let i = 0; i < 6; i++) {
      const a = origin(frames[i]),
        b = origin(frames[i + 1]);
      const d = this.robot.joints[i].d;
      // Modified: along x_{i-1} by a, then along z_i by d. Standard: along z_{i-1} by d, then x_i.
      const corner =
        this.robot.convention === 'modified'
          ? b.clone().addScaledVector(zAxis(frames[i + 1]), -d)
          : a.clone().addScaledVector(zAxis(frames[i]), d);
      this.segments[i][0].set(a, corner);
      this.segments[i][1].set(corner, b);
    }
    this.toolSegment.set(origin(frames[6]), origin(frames[7]));
    for (let i = 0; i < 6; i++) {
      const half = this.linkRadius * (i < 3 ? 1.6 : 1.3);
      const p = axes[i].point,
        dir = axes[i].direction;
      this.joints[i].set(
        p.clone().addScaledVector(dir, -half),
        p.clone().addScaledVector(dir, half),
      );
    }
    this.meshes.update(frames);
    if (this.meshes.drawsArm)
      for (const s of [...this.segments.flat(), ...this.joints]) s.mesh.visible = false;
    this.gripper.matrix.copy(frames[7]);
    this.gripper.matrixWorldNeedsUpdate = true;
    for (let i = 0; i < 8; i++) {
      this.frameAxes[i].matrix.copy(frames[i]);
      this.frameAxes[i].matrixWorldNeedsUpdate = true;
    }
    this.requestRender();
  }

  /// Gripper opening: open in [0, 1] (0 closed on `width`), width of the held object [m].
  setGripper(open, width) {
    const r = this.linkRadius;
    const closedHalf = Math.max(width / 2, r * 0.3);
    const openHalf = Math.max(closedHalf + r * 0.8, r * 1.9);
    const half = closedHalf + (openHalf - closedHalf) * open;
    for (const f of this.fingers) f.position.set(0, f.userData.side * (half + r * 0.25), r * 0.8);
    this.requestRender();
  }

  /// The arm's parts in contact now (the plan's collision "part" names: "link 3 (j3)", "tool
  /// 'finger'", "the held object 'cube'") drawn red, every other part in its own colour.
  setContacts(parts) {
    for (const [mesh, was] of this.contactDrawn ?? []) {
      mesh.material = was.material;
      mesh.visible = was.visible;
    }
    this.contactDrawn = new Map();
    this.contactParts = [...parts];
    for (const part of parts) {
      for (const mesh of this.partMeshes(part)) {
        if (!this.contactDrawn.has(mesh))
          this.contactDrawn.set(mesh, { material: mesh.material, visible: mesh.visible });
        mesh.material = CONTACT_MATERIAL;
        // A URDF link without a visual is drawn by its capsule while it is in contact.
        mesh.visible = true;
      }
    }
    this.requestRender();
  }

  /// How many meshes are drawn red now (each visible), for the browser test.
  get contactMeshCount() {
    let count = 0;
    for (const mesh of this.contactDrawn?.keys() ?? []) {
      if (mesh.visible && mesh.material === CONTACT_MATERIAL) count++;
    }
    return count;
  }

  /// The meshes that draw a collision part: link k the pieces of DH row k and its joint (link
  /// 0 the pedestal), or a URDF robot's visuals of chain frame k (the frame its collision
  /// solids are in); the tool its segment and the gripper, a held object its box.
  partMeshes(part) {
    const link = /^link (\d+)/.exec(part);
    if (link && this.segments) {
      const k = Number(link[1]);
      const visuals = this.meshes?.drawsArm ? this.meshes.meshesOf(k) : [];
      if (visuals.length > 0) return visuals;
      if (k === 0) return [this.pedestal.mesh];
      if (k > this.segments.length) return [this.toolSegment.mesh];
      return [...this.segments[k - 1].map((s) => s.mesh), this.joints[k - 1].mesh];
    }
    if (part.startsWith('tool') && this.gripper)
      return [this.toolSegment.mesh, ...this.gripper.children.filter((c) => c.isMesh)];
    const held = /^the held object '(.*)'$/.exec(part);
    const mesh = held && this.objectMeshes?.get(held[1]);
    return mesh ? [mesh] : [];
  }

  setFramesVisible(on) {
    this.frameGroup.visible = on;
    this.setLabelsVisible(this.showLabels);
    this.requestRender();
  }
  setLabelsVisible(on) {
    this.showLabels = on;
    for (const l of this.frameLabels ?? []) l.visible = on && this.frameGroup.visible;
    this.requestRender();
  }

  /// Table top at z (or none), objects [{name, size:[x,y,z], matrix}] in the world.
  setScene(tableZ, objects) {
    this.setContacts([]);
    this.objectGroup.clear();
    this.objectMeshes = new Map();
    let minX = -0.1,
      maxX = 0.1,
      minY = -0.1,
      maxY = 0.1;
    objects.forEach((o, index) => {
      const geometry = new THREE.BoxGeometry(o.size[0], o.size[1], o.size[2]);
      geometry.translate(0, 0, o.size[2] / 2); // grasp frame: top face centre, z down into it
      const mesh = new THREE.Mesh(
        geometry,
        new THREE.MeshStandardMaterial({
          color: OBJECT_COLORS[index % OBJECT_COLORS.length],
          roughness: 0.6,
        }),
      );
      mesh.matrixAutoUpdate = false;
      mesh.matrix.copy(o.matrix);
      mesh.userData.name = o.name;
      this.objectGroup.add(mesh);
      this.objectMeshes.set(o.name, mesh);
      const p = new THREE.Vector3().setFromMatrixPosition(o.matrix);
      minX = Math.min(minX, p.x);
      maxX = Math.max(maxX, p.x);
      minY = Math.min(minY, p.y);
      maxY = Math.max(maxY, p.y);
    });
    const span = this.reach ?? 0.5;
    this.floorZ = 0;
    if (tableZ !== null && tableZ !== undefined) {
      const pad = 0.08;
      const w = Math.max(maxX, span * 0.5) - Math.min(minX, -span * 0.3) + 2 * pad;
      const d = Math.max(maxY, span * 0.5) - Math.min(minY, -span * 0.5) + 2 * pad;
      const thickness = 0.02;
      const table = new THREE.Mesh(
        new THREE.BoxGeometry(w, d, thickness),
        new THREE.MeshStandardMaterial({ color: 0xc9b79c, roughness: 0.9 }),
      );
      table.position.set(
        (Math.max(maxX, span * 0.5) + Math.min(minX, -span * 0.3)) / 2,
        (Math.max(maxY, span * 0.5) + Math.min(minY, -span * 0.5)) / 2,
        tableZ - thickness / 2 - 0.0005,
      );
      this.objectGroup.add(table);
      this.floorZ = Math.min(0, tableZ - thickness - 0.001);
    }
    if (this.grid) this.scene.remove(this.grid);
    const size = Math.max(1, Math.ceil(span * 4 * 10) / 10);
    this.grid = new THREE.GridHelper(size, Math.round(size / 0.05), 0x8899aa, 0xc3ccd6);
    this.grid.rotation.x = Math.PI / 2; // GridHelper lies in xz; the studio is z up
    this.grid.position.z = this.floorZ - 0.0005;
    this.scene.add(this.grid);
    this.requestRender();
  }

  setObjectPose(name, matrix, held) {
    const mesh = this.objectMeshes?.get(name);
    if (!mesh) return;
    mesh.matrix.copy(matrix);
    mesh.matrixWorldNeedsUpdate = true;
    if (mesh.material !== CONTACT_MATERIAL)
      mesh.material.emissive?.setHex(held ? 0x333300 : 0x000000);
    this.requestRender();
  }

  /// The TCP path: positions [[x,y,z], ...] in the world.
  setPath(points) {
    if (this.pathLine) {
      this.world.remove(this.pathLine);
      this.pathLine.geometry.dispose();
      this.pathLine = null;
    }
    if (points && points.length > 1) {
      const geometry = new THREE.BufferGeometry().setFromPoints(
        points.map((p) => new THREE.Vector3(p[0], p[1], p[2])),
      );
      this.pathLine = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: 0xd6336c }));
      this.pathLine.visible = this.pathVisible ?? true;
      this.world.add(this.pathLine);
    }
    this.requestRender();
  }
  /// The path of a plan the document no longer has (its last edit did not plan): grey, dashed.
  setPathStale(stale) {
    this.pathStale = stale;
    if (!this.pathLine) return;
    const material = stale
      ? new THREE.LineDashedMaterial({ color: 0x98a2b3, dashSize: 0.01, gapSize: 0.008 })
      : new THREE.LineBasicMaterial({ color: 0xd6336c });
    this.pathLine.material.dispose();
    this.pathLine.material = material;
    if (stale) this.pathLine.computeLineDistances();
    this.requestRender();
  }
  setPathVisible(on) {
    this.pathVisible = on;
    if (this.pathLine) this.pathLine.visible = on;
    this.requestRender();
  }

  setTargetVisible(on) {
    this.target.visible = on;
    this.gizmoHelper.visible = on;
    if (on) this.gizmo.attach(this.target);
    else this.gizmo.detach();
    this.requestRender();
  }
  setGizmoMode(mode) {
    this.gizmo.setMode(mode);
    this.requestRender();
  }
  setTarget(matrix, reachable) {
    matrix.decompose(this.target.position, this.target.quaternion, this.target.scale);
    this.target.updateMatrixWorld(true);
    this.setTargetReachable(reachable);
  }
  setTargetReachable(reachable) {
    this.targetBall.material.color.setHex(reachable ? 0x2e7d32 : 0xc62828);
    this.requestRender();
  }

  /// front: the camera on +x looking at the base (y right, z up); side: on -y (x right, z up);
  /// top: above, x right and y up on screen (the camera a hair toward -y so that z-up orbit
  /// controls keep +y up); as `pickplace diagram --view`.
  setView(name) {
    const reach = this.reach ?? 0.5;
    const s = reach * 1.25;
    const c = new THREE.Vector3(reach * 0.15, 0, reach * 0.3);
    const positions = {
      iso: new THREE.Vector3(s * 0.9, -s * 0.75, s * 0.65),
      front: new THREE.Vector3(s * 1.3, 0, c.z),
      side: new THREE.Vector3(0, -s * 1.3, c.z),
      top: new THREE.Vector3(0, -0.0001, s * 1.4),
    };
    this.camera.position.copy(positions[name] ?? positions.iso).add(new THREE.Vector3(c.x, 0, 0));
    this.controls.target.copy(c);
    this.controls.update();
    this.requestRender();
  }
}
