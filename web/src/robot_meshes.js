// A URDF robot's visual geometry in the 3D view: per link its meshes (STL, OBJ, DAE, fetched
// from the studio's /api/robot/mesh?index=N, the only files it serves) and primitives (box,
// cylinder, sphere), each moved with its chain frame (/api/robot's "links"). When the robot has
// nothing to draw (a DH robot, or meshes not on the server's machine) `drawsArm` is false and
// the view keeps its capsules.
import * as THREE from 'three';
import { STLLoader } from 'three/examples/jsm/loaders/STLLoader.js';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';
import { ColladaLoader } from 'three/examples/jsm/loaders/ColladaLoader.js';
import { matrixFromRows } from './kinematics.js';

function material(rgba) {
  const [r, g, b, a] = rgba ?? [0.7, 0.7, 0.7, 1];
  return new THREE.MeshStandardMaterial({
    color: new THREE.Color(r, g, b),
    roughness: 0.5,
    metalness: 0.2,
    transparent: a < 1,
    opacity: a,
  });
}

function primitive(shape) {
  if (shape.kind === 'box') return new THREE.BoxGeometry(...shape.size);
  if (shape.kind === 'sphere') return new THREE.SphereGeometry(shape.radius, 24, 16);
  // URDF cylinders run along z, three.js's along y.
  const g = new THREE.CylinderGeometry(shape.radius, shape.radius, shape.length, 24);
  return g.rotateX(Math.PI / 2);
}

/// The object a mesh file becomes, or null for a format without a loader.
function loadMesh(url, uri, mat, done) {
  const ext = uri.split('.').pop().toLowerCase();
  const fail = () => done(null);
  if (ext === 'stl') {
    new STLLoader().load(url, (geometry) => done(new THREE.Mesh(geometry, mat)), undefined, fail);
  } else if (ext === 'obj') {
    new OBJLoader().load(
      url,
      (group) => {
        group.traverse((o) => {
          if (o.isMesh) o.material = mat;
        });
        done(group);
      },
      undefined,
      fail,
    );
  } else if (ext === 'dae') {
    // Collada files carry their own materials and their up axis (applied by the loader).
    new ColladaLoader().load(url, (collada) => done(collada.scene), undefined, fail);
  } else {
    fail();
  }
}

export class RobotMeshes {
  constructor(parent, robot, requestRender) {
    this.group = new THREE.Group();
    parent.add(this.group);
    this.links = [];
    this.drawsArm = false;
    for (const link of robot.links ?? []) {
      const node = new THREE.Group();
      node.matrixAutoUpdate = false;
      node.userData.frame = link.frame;
      node.userData.X = matrixFromRows(link.X_frame_link);
      for (const shape of link.visual) {
        const holder = new THREE.Group();
        holder.matrixAutoUpdate = false;
        holder.matrix.copy(matrixFromRows(shape.origin));
        node.add(holder);
        const mat = material(shape.rgba);
        if (shape.kind !== 'mesh') {
          holder.add(new THREE.Mesh(primitive(shape), mat));
          this.drawsArm = true;
        } else if (shape.mesh !== null && shape.mesh !== undefined) {
          this.drawsArm = true;
          loadMesh(`/api/robot/mesh?index=${shape.mesh}`, shape.uri, mat, (object) => {
            if (!object) return;
            object.scale.multiply(new THREE.Vector3(...shape.scale));
            holder.add(object);
            requestRender();
          });
        }
      }
      this.group.add(node);
      this.links.push(node);
    }
  }

  /// Moves every link with its frame (kinematics linkFrames' frames).
  update(frames) {
    for (const node of this.links) {
      node.matrix.multiplyMatrices(frames[node.userData.frame], node.userData.X);
      node.matrixWorldNeedsUpdate = true;
    }
  }

  /// The meshes drawn for chain frame k, as loaded so far: the collision part "link k" of a URDF
  /// robot (its solids sit in that frame).
  meshesOf(frame) {
    const out = [];
    for (const node of this.links) {
      if (node.userData.frame !== frame) continue;
      node.traverse((o) => {
        if (o.isMesh) out.push(o);
      });
    }
    return out;
  }

  dispose() {
    this.group.removeFromParent();
  }
}
