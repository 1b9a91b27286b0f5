// The 3-D scene: the robot from its URDF (urdf-loader) with rmpkit's collision bodies on its links, the obstacles
// where they are at the frame's time, the surface charts' grid lines, every task's goal frame, the tool's path and
// the closest collision pair. rmpkit's world is z-up, in metres.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import URDFLoader from 'urdf-loader';

const ROBOT_COLOR = 0xf57c00;     // collision bodies of the robot
const OBSTACLE_COLOR = 0x78909c;
const GOAL_COLORS = [0x1e88e5, 0x43a047, 0x8e24aa, 0xe53935, 0x00acc1, 0xfdd835, 0x6d4c41, 0xd81b60];

/// A pose {p: [x, y, z], q: [w, x, y, z]} onto an Object3D.
function applyPose(object, pose) {
  object.position.set(pose.p[0], pose.p[1], pose.p[2]);
  object.quaternion.set(pose.q[1], pose.q[2], pose.q[3], pose.q[0]);
}

/// A triangle mesh {v: [x0, y0, z0, ...], f: [i0, j0, k0, ...]} as geometry.
function meshGeometry(mesh) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(mesh.v, 3));
  geometry.setIndex(mesh.f);
  geometry.computeVertexNormals();
  return geometry;
}

/// Geometry of a primitive as rmpkit and URDF define it (cylinders and capsules along z; box sizes full lengths).
function shapeGeometry(shape) {
  switch (shape.shape) {
    case 'sphere': return new THREE.SphereGeometry(shape.radius, 24, 16);
    case 'box': return new THREE.BoxGeometry(shape.size[0], shape.size[1], shape.size[2]);
    case 'cylinder': return new THREE.CylinderGeometry(shape.radius, shape.radius, shape.length, 24).rotateX(Math.PI / 2);
    case 'capsule': return new THREE.CapsuleGeometry(shape.radius, shape.length, 8, 16).rotateX(Math.PI / 2);
    case 'plane': return new THREE.PlaneGeometry(shape.extent, shape.extent);
    case 'mesh': return shape.mesh ? meshGeometry(shape.mesh) : null;
    default: return null;
  }
}

function shapeMesh(shape, color, opacity = 1) {
  const geometry = shapeGeometry(shape);
  if (!geometry) return null;
  const material = new THREE.MeshStandardMaterial({ color, roughness: 0.7, metalness: 0.05, transparent: opacity < 1,
                                                     opacity, side: shape.shape === 'plane' ? THREE.DoubleSide : THREE.FrontSide });
  const mesh = new THREE.Mesh(geometry, material);
  applyPose(mesh, shape.origin || shape.pose);
  mesh.name = shape.name || '';
  return mesh;
}

/// Where an obstacle is at time t: p₀ + A sin(2πt/T + φ) (linear) or p₀ + R (cos θ e₁ + sin θ e₂) (circular).
export function obstaclePositionAt(obstacle, t) {
  const p = obstacle.pose.p.slice();
  const m = obstacle.motion;
  if (!m || m.type === 'static') return p;
  const theta = (2 * Math.PI / m.period) * t + m.phase;
  for (let i = 0; i < 3; ++i) {
    if (m.type === 'linear') p[i] += m.amplitude[i] * Math.sin(theta);
    else p[i] += m.radius * (Math.cos(theta) * m.e1[i] + Math.sin(theta) * m.e2[i]);
  }
  return p;
}

function lineObject(points, color, width = 1) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
  return new THREE.Line(geometry, new THREE.LineBasicMaterial({ color, linewidth: width }));
}

class RobotView {
  constructor(robotData, root) {
    this.data = robotData;
    this.base = new THREE.Group();
    applyPose(this.base, robotData.root);
    root.add(this.base);
    const loader = new URDFLoader();
    loader.parseCollision = false;
    loader.loadMeshCb = (path, manager, material, done) => this.loadMesh(path, material, done);
    this.robot = loader.parse(robotData.urdf);
    this.floating = new THREE.Group();  // the floating joint rmpkit adds (robot.floating_base), else identity
    this.base.add(this.floating);
    this.floating.add(this.robot);
    this.visuals = [];
    this.robot.traverse((o) => { if (o.isURDFVisual) this.visuals.push(o); });
    this.collision = [];
    for (const body of robotData.bodies) {
      const link = this.robot.links[body.link];
      const mesh = shapeMesh(body, ROBOT_COLOR, 0.9);
      if (!link || !mesh) continue;
      link.add(mesh);
      this.collision.push(mesh);
    }
    this.showVisual(robotData.has_visuals);
    this.showCollision(!robotData.has_visuals);
  }

  /// urdf-loader's mesh callback: the meshes rmpkit read and put in the page, found by their URDF file name.
  loadMesh(path, material, done) {
    const meshes = this.data.meshes || {};
    const key = Object.keys(meshes).find((k) => path === k || path.endsWith(k.replace(/^package:\/\/[^/]*\//, '')));
    if (!key) return done(null, new Error('mesh not in the page: ' + path));
    done(new THREE.Mesh(meshGeometry(meshes[key]), material || new THREE.MeshStandardMaterial({ color: 0xb0bec5 })));
  }

  showVisual(on) { for (const v of this.visuals) v.visible = on; }
  showCollision(on) { for (const c of this.collision) c.visible = on; }

  /// Sets every joint from q (rmpkit's configuration vector: floating joints as x y z qw qx qy qz).
  setConfiguration(q) {
    for (const joint of this.data.joints) {
      const i = joint.q_index;
      if (joint.type !== 'floating') {
        this.robot.setJointValue(joint.name, q[i]);
        continue;
      }
      const quaternion = new THREE.Quaternion(q[i + 4], q[i + 5], q[i + 6], q[i + 3]).normalize();
      if (joint.in_urdf) {
        const e = new THREE.Euler().setFromQuaternion(quaternion, 'XYZ');
        this.robot.setJointValue(joint.name, q[i], q[i + 1], q[i + 2], e.x, e.y, e.z);
      } else {
        this.floating.position.set(q[i], q[i + 1], q[i + 2]);
        this.floating.quaternion.copy(quaternion);
      }
    }
    this.base.updateMatrixWorld(true);
  }

  linkWorldPosition(name) {
    const link = this.robot.links[name];
    if (!link) return null;
    return link.getWorldPosition(new THREE.Vector3());
  }
}

export function buildScene(canvas, data) {
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  const world = new THREE.Scene();
  world.background = new THREE.Color(0xf4f5f7);
  const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 200);
  camera.up.set(0, 0, 1);
  world.add(new THREE.HemisphereLight(0xffffff, 0x888888, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.4);
  sun.position.set(3, -2, 5);
  world.add(sun);
  const grid = new THREE.GridHelper(6, 30, 0xbbbbbb, 0xdddddd);
  grid.rotateX(Math.PI / 2);
  world.add(grid);

  const robot = data.robot ? new RobotView(data.robot, world) : null;
  const obstacles = [];
  for (const o of data.obstacles || []) {
    const mesh = shapeMesh({ ...o, shape: o.type }, OBSTACLE_COLOR, o.type === 'plane' ? 0.25 : 0.55);
    if (!mesh) continue;
    world.add(mesh);
    obstacles.push({ data: o, mesh });
  }
  const bounds = new THREE.Box3();
  for (const surface of data.surfaces || []) {
    for (const line of surface.lines) {
      const object = lineObject(line, 0x90a4ae);
      world.add(object);
      bounds.expandByObject(object);
    }
  }
  (data.goals || []).forEach((goal, k) => {
    const marker = new THREE.Group();
    applyPose(marker, goal.frame);
    const color = GOAL_COLORS[k % GOAL_COLORS.length];
    marker.add(new THREE.Mesh(new THREE.SphereGeometry(0.02, 16, 12), new THREE.MeshBasicMaterial({ color })));
    marker.add(new THREE.AxesHelper(0.08));
    marker.name = goal.node;
    world.add(marker);
    bounds.expandByPoint(marker.position);
  });
  const path = lineObject([], 0x212121, 2);
  world.add(path);
  const closest = lineObject([0, 0, 0, 0, 0, 0], 0xd50000, 3);
  closest.visible = false;
  world.add(closest);

  if (robot) {
    robot.setConfiguration(data.q0);
    bounds.expandByObject(robot.base);
  }
  if (bounds.isEmpty()) bounds.set(new THREE.Vector3(-1, -1, 0), new THREE.Vector3(1, 1, 1));
  const center = bounds.getCenter(new THREE.Vector3());
  const radius = Math.max(0.3, bounds.getSize(new THREE.Vector3()).length() / 2);
  camera.position.copy(center).add(new THREE.Vector3(1.6, -2.2, 1.2).normalize().multiplyScalar(radius * 2.6));
  const controls = new OrbitControls(camera, canvas);
  controls.target.copy(center);
  controls.update();

  function resize() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
      renderer.setSize(w, h, false);
      camera.aspect = w / Math.max(1, h);
      camera.updateProjectionMatrix();
    }
  }
  function render() {
    resize();
    renderer.render(world, camera);
  }
  // Drawn on demand (a new frame, the camera moved, a toggle): a software-rendered page keeps its thread free for the
  // operator's input.
  let dirty = true;
  const redraw = () => { dirty = true; };
  controls.addEventListener('change', redraw);
  window.addEventListener('resize', redraw);
  renderer.setAnimationLoop(() => {
    if (!dirty) return;
    dirty = false;
    render();
  });

  return {
    /// Sets the state of one instant (drawn at the next animation frame): q, time (moving obstacles), the closest
    /// pair's witness points or null.
    setFrame(q, t, witness) {
      if (robot && q) robot.setConfiguration(q);
      for (const o of obstacles) {
        if (!o.data.motion || o.data.motion.type === 'static') continue;
        const p = obstaclePositionAt(o.data, t);
        o.mesh.position.set(p[0], p[1], p[2]);
      }
      if (witness) {
        const position = closest.geometry.getAttribute('position');
        position.array.set(witness);
        position.needsUpdate = true;
        closest.geometry.computeBoundingSphere();
        closest.visible = true;
      } else {
        closest.visible = false;
      }
      redraw();
    },
    /// Draws the tool's path through the given positions [x0, y0, z0, ...].
    setPath(points) {
      path.geometry.setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
      path.geometry.computeBoundingSphere();
      redraw();
    },
    toolLink: data.robot && data.robot.tool_links.length ? data.robot.tool_links[0] : null,
    showVisual: (on) => { if (robot) robot.showVisual(on); redraw(); },
    showCollision: (on) => { if (robot) robot.showCollision(on); redraw(); },
    showPath: (on) => { path.visible = on; redraw(); },
    linkWorldPosition(name) {
      const p = robot && robot.linkWorldPosition(name);
      return p ? [p.x, p.y, p.z] : null;
    },
    /// The canvas pixel (CSS px from the canvas's top left) where a link's origin is drawn.
    linkScreenPosition(name) {
      const p = robot && robot.linkWorldPosition(name);
      if (!p) return null;
      resize();
      camera.updateMatrixWorld();
      const ndc = p.clone().project(camera);
      return [(ndc.x + 1) / 2 * canvas.clientWidth, (1 - ndc.y) / 2 * canvas.clientHeight];
    },
    render,
  };
}
