// Targets in the 3D view: the end pose of every move of the plan (pick, place, their approach
// points, via and named poses: the server's resolved poses, never the page's reading of the
// task file) as a small labelled frame; a click selects one (the form scrolls to the field it
// comes from); the pick and place poses of a task, and the TCP poses of a program's moves, can
// be dragged with a gizmo: the task document's xyz changes (in the file's units) and the plan
// follows. Objects get their names as labels and the colour of their `color:` key, else a
// stable colour per name. Lives beside scene.js (it adds its own group and gizmo to the scene).
import * as THREE from 'three';
import { TransformControls } from 'three/examples/jsm/controls/TransformControls.js';
import { CSS2DObject } from 'three/examples/jsm/renderers/CSS2DRenderer.js';
import { linkFrames } from './kinematics.js';
import { $ } from './ui.js';

const PALETTE = [0x2f9e44, 0x1c7ed6, 0xe8590c, 0x9c36b5, 0xf59f00, 0x0ca678, 0xc2255c, 0x5c940d];

/// A stable colour for a name (the same name, the same colour, whatever the order).
export function colorOfName(name) {
  let h = 2166136261;
  for (const c of String(name)) h = Math.imul(h ^ c.charCodeAt(0), 16777619) >>> 0;
  return PALETTE[h % PALETTE.length];
}

export class Targets {
  /// scene: the StudioScene; document: the task document; getRobot(): the robot drawn.
  constructor({ scene, document }) {
    this.scene = scene;
    this.document = document;
    this.group = new THREE.Group();
    scene.world.add(this.group);
    this.targets = [];
    this.objectLabels = [];
    this.selected = null;
    this.gizmo = new TransformControls(scene.camera, scene.renderer.domElement);
    this.gizmo.setSize(0.6);
    this.gizmo.setMode('translate');
    this.gizmoHelper = this.gizmo.getHelper ? this.gizmo.getHelper() : this.gizmo;
    this.gizmoHelper.visible = false;
    scene.scene.add(this.gizmoHelper);
    this.gizmo.addEventListener('dragging-changed', (e) => {
      scene.controls.enabled = !e.value;
      if (!e.value) this.dropped();
    });
    this.gizmo.addEventListener('change', () => scene.requestRender());
    const canvas = scene.renderer.domElement;
    let down = null;
    canvas.addEventListener('pointerdown', (e) => (down = [e.clientX, e.clientY]));
    canvas.addEventListener('pointerup', (e) => {
      // A click, not the end of an orbit or a drag.
      if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
      if (this.gizmo.dragging) return;
      const hit = this.pick(e);
      if (hit) this.select(hit.index);
    });
  }

  /// The plan's move targets: the TCP at the end of every ptp and lin stage (FK of its last
  /// sample), and the objects' labels and colours.
  setPlan(plan) {
    this.clear();
    const robot = plan.robot;
    const samples = plan.answer?.samples ?? {};
    const stages = plan.answer?.stages ?? [];
    stages.forEach((s, i) => {
      if (s.kind !== 'ptp' && s.kind !== 'lin') return;
      const q = samples.q?.[s.last_sample];
      if (!q) return;
      const matrix = linkFrames(robot, q).tcp;
      const source = this.sourceOf(s);
      this.add({ stage: i, name: s.name, matrix, source });
    });
    this.labelObjects(plan.objects);
    this.scene.requestRender();
  }

  /// Where a stage's target comes from in the document: {path (of the pose: its xyz is
  /// edited), section (the form's fieldset)}, or null when the page cannot say.
  sourceOf(stage) {
    const doc = this.document;
    if (stage.task !== null && stage.task !== undefined && stage.task >= 0) {
      const task = doc.list('tasks')[stage.task];
      const section = `tasks.${stage.task}`;
      if (!task) return null;
      if (stage.name === 'approach pick') {
        const k = doc.list('objects').findIndex((o) => o.name === task.pick);
        return k >= 0 ? { path: ['objects', k, 'at'], section: `objects.${k}` } : { section };
      }
      if (stage.name === 'approach place') return { path: ['tasks', stage.task, 'place'], section };
      return { section };
    }
    const step = stage.step ?? stepOfStage(stage);
    if (Number.isInteger(step)) {
      const move = doc.list('program')[step];
      const target = move?.movel ?? move?.movej;
      const path =
        target && typeof target === 'object' && !Array.isArray(target) && target.xyz
          ? ['program', step, move.movel ? 'movel' : 'movej']
          : null;
      return { path, section: `program.${step}` };
    }
    return null;
  }

  add(target) {
    const frame = new THREE.Group();
    frame.add(new THREE.AxesHelper(0.025));
    const editable = Boolean(target.source?.path) && this.inWorld(target.source.path);
    const ball = new THREE.Mesh(
      new THREE.SphereGeometry(0.005, 12, 8),
      new THREE.MeshBasicMaterial({ color: editable ? 0x2f6fde : 0x868e96 }),
    );
    ball.userData.index = this.targets.length;
    frame.add(ball);
    target.matrix.decompose(frame.position, frame.quaternion, frame.scale);
    const div = document.createElement('div');
    div.className = 'target-label';
    div.textContent = target.name;
    const label = new CSS2DObject(div);
    label.position.set(0, 0, 0.012);
    frame.add(label);
    this.group.add(frame);
    this.targets.push({ ...target, frame, ball, editable, div });
  }

  /// A pose the page may move: one in the world (no `frame:` key) with an xyz.
  inWorld(path) {
    const pose = this.document.get(path);
    return Boolean(pose && typeof pose === 'object' && Array.isArray(pose.xyz) && !pose.frame);
  }

  /// The objects were drawn again (a scene without a plan): their labels and colours anew.
  labelObjects(objects) {
    for (const div of this.objectLabels) div.remove();
    this.objectLabels = [];
    for (const o of objects) {
      const mesh = this.scene.objectMeshes?.get(o.name);
      if (!mesh) continue;
      // A pattern's members (box1, box2, ...) take the pattern's colour.
      const specs = this.document.list('objects');
      const spec =
        specs.find((d) => d.name === o.name) ??
        specs.find(
          (d) =>
            d.pattern &&
            o.name.startsWith(d.name) &&
            /^\d+$/.test(o.name.slice(String(d.name).length)),
        );
      const color = spec?.color ?? colorOfName(o.name);
      mesh.material.color.set(color);
      const div = document.createElement('div');
      div.className = 'object-label';
      div.textContent = o.name;
      const label = new CSS2DObject(div);
      label.position.set(0, 0, (o.size?.[2] ?? 0.02) + 0.01);
      mesh.add(label);
      this.objectLabels.push(div);
    }
  }

  clear() {
    this.gizmo.detach();
    this.gizmoHelper.visible = false;
    // Labels leave the page with their frames (three.js removes only a removed object's own).
    for (const t of this.targets) t.div.remove();
    for (const div of this.objectLabels) div.remove();
    this.objectLabels = [];
    this.group.clear();
    this.targets = [];
    this.selected = null;
  }

  pick(e) {
    const rect = this.scene.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(
      ((e.clientX - rect.left) / rect.width) * 2 - 1,
      -((e.clientY - rect.top) / rect.height) * 2 + 1,
    );
    const ray = new THREE.Raycaster();
    ray.setFromCamera(ndc, this.scene.camera);
    const balls = this.targets.map((t) => t.ball);
    const hit = ray.intersectObjects(balls, false)[0];
    return hit ? { index: hit.object.userData.index } : null;
  }

  /// Selects target i: highlighted, the gizmo on it if it can move, the form at its field.
  select(i) {
    for (const t of this.targets) t.div.classList.remove('selected');
    const t = this.targets[i];
    this.selected = t ? t.stage : null;
    if (!t) return;
    t.div.classList.add('selected');
    if (t.editable) {
      this.gizmo.attach(t.frame);
      this.gizmoHelper.visible = true;
      this.dragStart = t.frame.position.clone();
    } else {
      this.gizmo.detach();
      this.gizmoHelper.visible = false;
    }
    const source = t.source;
    const field = source?.path
      ? $(`input[data-path="${[...source.path, 'xyz', 0].join('.')}"]`)
      : null;
    const box = field ?? (source ? $(`fieldset[data-section="${source.section}"]`) : null);
    box?.scrollIntoView({ block: 'center' });
    for (const f of document.querySelectorAll('.field.picked')) f.classList.remove('picked');
    if (field) field.closest('.field')?.classList.add('picked');
    this.scene.requestRender();
  }

  /// The gizmo let go: the pose's xyz moves by the drag (the file's length unit); replans.
  dropped() {
    const t = this.targets.find((x) => x.stage === this.selected);
    if (!t || !t.editable || !this.dragStart) return;
    const d = t.frame.position.clone().sub(this.dragStart);
    if (d.length() < 1e-9) return;
    const scale = this.document.units().length === 'mm' ? 1000 : 1;
    const xyzPath = [...t.source.path, 'xyz'];
    const xyz = this.document.get(xyzPath);
    const moved = xyz.map((v, k) => Number((v + d.getComponent(k) * scale).toFixed(3)));
    this.document.set(xyzPath, moved, { structural: true });
  }

  /// For the browser test: the targets as drawn ({stage, name, editable, position [m]}).
  list() {
    return this.targets.map((t) => ({
      stage: t.stage,
      name: t.name,
      editable: t.editable,
      path: t.source?.path ?? null,
      position: t.frame.position.toArray(),
    }));
  }

  /// Where the target of `stage` is on screen (client px), for a click of the browser test.
  screenPosition(stage) {
    const t = this.targets.find((x) => x.stage === stage);
    if (!t) return null;
    const p = t.frame.getWorldPosition(new THREE.Vector3()).project(this.scene.camera);
    const rect = this.scene.renderer.domElement.getBoundingClientRect();
    return [rect.left + ((p.x + 1) / 2) * rect.width, rect.top + ((1 - p.y) / 2) * rect.height];
  }

  /// Drags the selected target by d [m] in the world, as the gizmo does (the browser test).
  dragBy(d) {
    const t = this.targets.find((x) => x.stage === this.selected);
    if (!t) return false;
    this.dragStart = t.frame.position.clone();
    t.frame.position.add(new THREE.Vector3(...d));
    this.dropped();
    return true;
  }
}

/// The program step a stage of an explicit program belongs to, from the plan's stage context
/// ("step 3: movel ..."), or null.
function stepOfStage(stage) {
  const m = /^step (\d+)/.exec(stage.context ?? '');
  return m ? Number(m[1]) - 1 : null;
}
