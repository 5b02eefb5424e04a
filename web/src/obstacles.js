// The cell's fixed obstacles in the 3D view (the plan answer's scene.obstacles, SI units, z up):
// boxes and cylinders standing on their bottom face's centre, spheres about their centre,
// meshes as the server sends their triangles, each in the colour its `color:` gives (else a
// stable colour per name) with its name as a label; an obstacle in contact during playback
// glows red. Lives beside scene.js (it adds its own group to the scene's world).
import * as THREE from 'three';
import { CSS2DObject } from 'three/examples/jsm/renderers/CSS2DRenderer.js';
import { colorOfName } from './targets.js';

/// The colour of an obstacle: its `color:` ("#8899aa", "grey") when three.js reads it, else the
/// stable colour of its name.
export function obstacleColor(o) {
  const style = typeof o.color === 'string' ? o.color.trim().toLowerCase() : '';
  const known =
    /^#([0-9a-f]{3}|[0-9a-f]{6})$/.test(style) ||
    /^(rgb|hsl)a?\(/.test(style) ||
    Object.hasOwn(THREE.Color.NAMES, style);
  return known ? new THREE.Color().setStyle(style) : new THREE.Color(colorOfName(o.name));
}

/// The geometry of an obstacle in its own frame O (z up), or null for a kind it does not know.
export function obstacleGeometry(o) {
  if (o.shape === 'box') {
    const [x, y, h] = o.size;
    return new THREE.BoxGeometry(x, y, h).translate(0, 0, h / 2);
  }
  if (o.shape === 'cylinder') {
    // three.js's cylinder runs along y about its centre: turned onto z, its bottom face at O.
    return new THREE.CylinderGeometry(o.radius, o.radius, o.height, 32)
      .rotateX(Math.PI / 2)
      .translate(0, 0, o.height / 2);
  }
  if (o.shape === 'sphere') return new THREE.SphereGeometry(o.radius, 32, 16);
  if (o.shape === 'mesh' && Array.isArray(o.vertices) && Array.isArray(o.triangles)) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(o.vertices.flat(), 3));
    geometry.setIndex(o.triangles.flat());
    geometry.computeVertexNormals();
    return geometry;
  }
  return null;
}

export class ObstacleView {
  constructor(scene) {
    this.scene = scene;
    this.group = new THREE.Group();
    scene.world.add(this.group);
    this.meshes = new Map(); // name -> mesh
    this.labels = [];
    this.labelsVisible = true;
  }

  /// obstacles: [{name, shape, matrix (THREE.Matrix4), size | radius, height | vertices,
  /// triangles, color}] from plan_summary.js's sceneObstacles.
  set(obstacles) {
    this.clear();
    for (const o of obstacles) {
      const geometry = obstacleGeometry(o);
      if (!geometry) continue;
      const color = obstacleColor(o);
      const mesh = new THREE.Mesh(
        geometry,
        new THREE.MeshStandardMaterial({
          color,
          roughness: 0.7,
          side: o.shape === 'mesh' ? THREE.DoubleSide : THREE.FrontSide,
        }),
      );
      mesh.matrixAutoUpdate = false;
      mesh.matrix.copy(o.matrix);
      mesh.userData = { name: o.name, kind: o.shape, color: color.getHexString() };
      geometry.computeBoundingBox();
      const box = geometry.boundingBox;
      const div = document.createElement('div');
      div.className = 'obstacle-label';
      div.dataset.obstacle = o.name;
      div.textContent = o.name;
      const label = new CSS2DObject(div);
      label.position.set((box.min.x + box.max.x) / 2, (box.min.y + box.max.y) / 2, box.max.z);
      label.visible = this.labelsVisible;
      mesh.add(label);
      this.labels.push({ div, label });
      this.group.add(mesh);
      this.meshes.set(o.name, mesh);
    }
    this.scene.requestRender();
  }

  clear() {
    // Labels leave the page with their meshes (three.js removes only a removed object's own).
    for (const { div } of this.labels) div.remove();
    this.labels = [];
    for (const mesh of this.meshes.values()) {
      mesh.geometry.dispose();
      mesh.material.dispose();
    }
    this.group.clear();
    this.meshes = new Map();
  }

  setLabelsVisible(on) {
    this.labelsVisible = on;
    for (const { label } of this.labels) label.visible = on;
    this.scene.requestRender();
  }

  /// The obstacles in contact now (names) glow red, the others not.
  setContacts(names) {
    for (const [name, mesh] of this.meshes) {
      const hit = names.has(name);
      mesh.material.emissive.setHex(hit ? 0x990000 : 0x000000);
      mesh.userData.contact = hit;
    }
    this.scene.requestRender();
  }

  /// What is drawn, for the browser test: [{name, kind, color (hex), position [m], contact}].
  describe() {
    return [...this.meshes.values()].map((m) => {
      const e = m.matrix.elements;
      const size = new THREE.Vector3();
      m.geometry.boundingBox.getSize(size);
      return {
        name: m.userData.name,
        kind: m.userData.kind,
        color: m.userData.color,
        position: [e[12], e[13], e[14]],
        extent: [size.x, size.y, size.z],
        contact: Boolean(m.userData.contact),
        label: m.children[0]?.element?.isConnected === true,
      };
    });
  }
}
