// The multiarm plan viewer: draws a scene (robots from their URDFs through urdf-loader, obstacles as
// three.js primitives) and animates a plan in the DESIGN.md trajectory format. Its data comes from
// `window.MULTIARM_DATA` (data.js, written by `multiarm view` both when serving and when exporting):
//   { scene: {name, file, safety_distance_m, robots: [{name, urdf, xyz, quaternion}],
//             obstacles: [{name, shape: box|cylinder|sphere, size | radius, length, xyz, quaternion}]},
//     plan: {... DESIGN.md trajectory JSON ...} | null, error: "message" | null }
// A survey plan (`multiarm survey --out`) also has `plan.survey.stations`: drawn as dots on the sand, grey
// until the slider passes their trigger time (then red for the transmitter, blue for the receiver).
// Tests drive it through `window.multiarmViewer` (see the end of this file).
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import URDFLoader from 'urdf-loader';
import { obbFromMatrix, obbDistance } from './distance.mjs';

const ROBOT_COLORS = [0xe07b39, 0x3d7ecb, 0x4caf50, 0xa05fc0, 0xc9b037, 0x3cb7b0];
const HIGHLIGHT = new THREE.Color(0xff1f1f);
const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 4, 8];
const TRAIL_SAMPLES = 240;

const $ = (id) => document.getElementById(id);

const api = { ready: false, errors: [], robots: [], makespan: 0, time: 0, distance: null, highlighted: [], acquired_stations: 0 };
window.multiarmViewer = api;

function showError(message) {
  api.errors.push(message);
  const box = $('error');
  box.hidden = false;
  const line = document.createElement('div');
  line.textContent = message;
  box.appendChild(line);
}

// A pose is `xyz` plus either `quaternion` [x, y, z, w] (what multiarm view writes) or URDF `rpy`:
// R = Rz(yaw) Ry(pitch) Rx(roll), which is three.js's Euler order 'ZYX'.
function applyPose(object, { xyz = [0, 0, 0], quaternion = null, rpy = [0, 0, 0] } = {}) {
  object.position.set(xyz[0], xyz[1], xyz[2]);
  if (quaternion) object.quaternion.set(quaternion[0], quaternion[1], quaternion[2], quaternion[3]);
  else object.rotation.set(rpy[0], rpy[1], rpy[2], 'ZYX');
}

function obstacleMesh(o) {
  let geometry;
  if (o.shape === 'box') geometry = new THREE.BoxGeometry(o.size[0], o.size[1], o.size[2]);
  else if (o.shape === 'sphere') geometry = new THREE.SphereGeometry(o.radius, 32, 16);
  else if (o.shape === 'cylinder') {
    // three.js cylinders run along y; URDF/FCL cylinders along z.
    geometry = new THREE.CylinderGeometry(o.radius, o.radius, o.length, 32);
    geometry.rotateX(Math.PI / 2);
  } else throw new Error(`obstacle '${o.name}': unknown shape '${o.shape}'`);
  // Sand in sand colour, everything else (walls, fixtures) in concrete grey.
  const color = new THREE.Color(/sand/i.test(o.name) ? 0xd2bb8a : 0x9aa0a6);
  const material = new THREE.MeshPhongMaterial({ color, transparent: true, opacity: o.opacity ?? 0.55, depthWrite: false });
  const mesh = new THREE.Mesh(geometry, material);
  mesh.name = o.name;
  applyPose(mesh, o);
  return mesh;
}

/** Samples a robot's trajectory at time t [s]: cubic Hermite on positions and velocities when both are
 *  given (the planner's splines are C1 at the samples), linear otherwise; held at the ends. */
function sampleTrajectory(points, t) {
  const n = points.length;
  if (t <= points[0].t) return points[0].positions.slice();
  if (t >= points[n - 1].t) return points[n - 1].positions.slice();
  let lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (points[mid].t <= t) lo = mid; else hi = mid;
  }
  const a = points[lo], b = points[hi];
  const h = b.t - a.t;
  const s = h > 0 ? (t - a.t) / h : 0;
  const hermite = a.velocities && b.velocities;
  return a.positions.map((pa, j) => {
    const pb = b.positions[j];
    if (!hermite) return pa + s * (pb - pa);
    const s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * pa + (s3 - 2 * s2 + s) * h * a.velocities[j] +
      (-2 * s3 + 3 * s2) * pb + (s3 - s2) * h * b.velocities[j];
  });
}

/** Linear interpolation in a columnar series {t: [...], distance_m: [...], pairs?: [[a, b], ...]}. */
function sampleSeries(series, t) {
  const ts = series.t, ds = series.distance_m;
  let k = 0;
  while (k + 1 < ts.length && ts[k + 1] <= t) ++k;
  const next = Math.min(k + 1, ts.length - 1);
  const h = ts[next] - ts[k];
  const s = h > 0 ? Math.min(1, Math.max(0, (t - ts[k]) / h)) : 0;
  const nearest = s < 0.5 ? k : next;
  return { distance: ds[k] + s * (ds[next] - ds[k]), pair: series.pairs ? series.pairs[nearest] : null };
}

function validSeries(series) {
  return series && Array.isArray(series.t) && Array.isArray(series.distance_m) && series.t.length > 0 &&
    series.t.length === series.distance_m.length && (!series.pairs || series.pairs.length === series.t.length);
}

function main() {
  const data = window.MULTIARM_DATA;
  if (!data || !data.scene) {
    showError('no scene data: data.js is missing or empty (run `multiarm view SCENE PLAN.json`)');
    api.ready = true;
    return;
  }
  if (data.error) showError(data.error);
  const sceneData = data.scene;
  const plan = data.plan && !data.error ? data.plan : null;
  const safety = sceneData.safety_distance_m ?? 0;

  // ---- three.js scene, z up like the URDFs
  const canvas = $('view');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xeef1f5);
  const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 500);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8a7f70, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.set(-4, -6, 10);
  scene.add(sun);
  const controls = new OrbitControls(camera, canvas);

  for (const o of sceneData.obstacles || []) {
    try { scene.add(obstacleMesh(o)); } catch (e) { showError(e.message); }
  }

  // ---- robots
  const robots = [];
  sceneData.robots.forEach((r, index) => {
    const loader = new URDFLoader();
    loader.parseCollision = true;
    let model;
    try {
      model = loader.parse(r.urdf);
    } catch (e) {
      showError(`robot '${r.name}': its URDF does not parse: ${e.message}`);
      return;
    }
    if (!model || !model.isURDFRobot) {
      showError(`robot '${r.name}': its URDF does not parse`);
      return;
    }
    const base = new THREE.Group();
    base.name = r.name;
    applyPose(base, r);
    base.add(model);
    scene.add(base);
    const color = new THREE.Color(ROBOT_COLORS[index % ROBOT_COLORS.length]);
    const visualsByLink = {};
    const colliders = [];
    model.traverse((obj) => {
      if (!obj.isMesh) return;
      let group = obj.parent;
      while (group && !group.isURDFVisual && !group.isURDFCollider) group = group.parent;
      if (!group) return;
      const link = group.parent;  // visual and collision groups hang directly off their URDFLink
      if (group.isURDFCollider) {
        group.visible = false;
        obj.geometry.computeBoundingBox();
        colliders.push({ link: link.name, mesh: obj });
      } else {
        obj.material = new THREE.MeshPhongMaterial({ color, shininess: 40 });
        obj.userData.baseColor = color.clone();
        (visualsByLink[link.name] ||= []).push(obj);
      }
    });
    robots.push({ name: r.name, model, base, color, visualsByLink, colliders, trajectory: null, trail: null });
  });
  api.robots = robots.map((r) => r.name);
  for (const robot of robots) {
    const item = document.createElement('span');
    item.className = 'legend-item';
    item.innerHTML = '<span class="swatch"></span>';
    item.firstChild.style.background = `#${robot.color.getHexString()}`;
    item.appendChild(document.createTextNode(robot.name));
    $('legend').appendChild(item);
  }

  // ---- the plan: match its robots and joints to the scene's
  let makespan = 0;
  if (plan) {
    for (const pr of plan.robots || []) {
      const robot = robots.find((r) => r.name === pr.name);
      if (!robot) { showError(`plan robot '${pr.name}' is not in scene '${sceneData.name}'`); continue; }
      const unknown = pr.joint_names.filter((j) => !(j in robot.model.joints));
      if (unknown.length) { showError(`plan robot '${pr.name}': joints ${unknown.join(', ')} are not in its URDF`); continue; }
      if (!pr.points || pr.points.length === 0) { showError(`plan robot '${pr.name}' has no points`); continue; }
      robot.trajectory = pr;
      makespan = Math.max(makespan, pr.points[pr.points.length - 1].t);
    }
    if (plan.report && typeof plan.report.makespan_s === 'number') makespan = Math.max(makespan, plan.report.makespan_s);
  }
  api.makespan = makespan;

  // ---- a survey plan (`multiarm survey --out`): its stations on the sand, grey until acquired
  const stations = [];
  const survey = plan && plan.survey && Array.isArray(plan.survey.stations) ? plan.survey : null;
  if (survey) {
    const dot = new THREE.SphereGeometry(0.04, 10, 8);
    const pending = new THREE.MeshBasicMaterial({ color: 0x8c8c8c });
    const acquired = [new THREE.MeshBasicMaterial({ color: 0xd62728 }), new THREE.MeshBasicMaterial({ color: 0x1f77b4 })];
    survey.stations.forEach((s, k) => {
      const t = Array.isArray(survey.trigger_times) ? survey.trigger_times[k] : undefined;
      ['transmitter', 'receiver'].forEach((role, i) => {
        if (!Array.isArray(s[role]) || s[role].length !== 3) return;
        const mesh = new THREE.Mesh(dot, pending);
        mesh.position.set(s[role][0], s[role][1], s[role][2]);
        scene.add(mesh);
        stations.push({ mesh, t: typeof t === 'number' ? t : Infinity, acquired: acquired[i], pending });
      });
    });
  }
  const markStations = (t) => {
    let count = 0;
    for (const s of stations) {
      const done = s.t <= t;
      s.mesh.material = done ? s.acquired : s.pending;
      count += done ? 1 : 0;
    }
    api.acquired_stations = count / 2;
  };
  const series = plan && plan.report && validSeries(plan.report.min_distance_series) ? plan.report.min_distance_series : null;

  const setTime = (t) => {
    for (const robot of robots) {
      if (!robot.trajectory) continue;
      const q = sampleTrajectory(robot.trajectory.points, t);
      robot.trajectory.joint_names.forEach((name, j) => robot.model.setJointValue(name, q[j]));
    }
    scene.updateMatrixWorld(true);
  };

  // Tip trails: where each robot's last link goes over the whole plan.
  if (makespan > 0) {
    for (const robot of robots) {
      if (!robot.trajectory) continue;
      const tipName = Object.keys(robot.model.links).find((n) => n === 'tool') ||
        Object.keys(robot.model.links).pop();
      const tip = robot.model.links[tipName];
      const pts = [];
      for (let k = 0; k <= TRAIL_SAMPLES; ++k) {
        setTime((makespan * k) / TRAIL_SAMPLES);
        pts.push(new THREE.Vector3().setFromMatrixPosition(tip.matrixWorld));
      }
      const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts),
        new THREE.LineBasicMaterial({ color: robot.color }));
      line.name = `${robot.name} tip path`;
      scene.add(line);
    }
  }

  // ---- the minimum robot-robot distance at the current pose
  const nearestLine = new THREE.Line(new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3()]),
    new THREE.LineBasicMaterial({ color: HIGHLIGHT }));
  nearestLine.visible = false;
  scene.add(nearestLine);

  function liveDistance() {
    let best = null;
    for (let i = 0; i < robots.length; ++i) for (let k = i + 1; k < robots.length; ++k) {
      for (const ca of robots[i].colliders) for (const cb of robots[k].colliders) {
        const a = obbFromMatrix(ca.mesh.matrixWorld.elements, ca.mesh.geometry.boundingBox.min.toArray(), ca.mesh.geometry.boundingBox.max.toArray());
        const b = obbFromMatrix(cb.mesh.matrixWorld.elements, cb.mesh.geometry.boundingBox.min.toArray(), cb.mesh.geometry.boundingBox.max.toArray());
        const d = obbDistance(a, b);
        if (!best || d.distance < best.distance) {
          best = { distance: d.distance, pair: [`${robots[i].name}/${ca.link}`, `${robots[k].name}/${cb.link}`], points: [d.pointA, d.pointB] };
        }
      }
    }
    return best;
  }

  let highlighted = [];
  function updateDistance(t) {
    const d = series ? { ...sampleSeries(series, t), points: null } : liveDistance();
    for (const mesh of highlighted) mesh.material.color.copy(mesh.userData.baseColor);
    highlighted = [];
    nearestLine.visible = false;
    if (!d) {
      $('distance').textContent = 'min distance: – (fewer than two robots)';
      api.distance = null;
      api.highlighted = [];
      return;
    }
    const within = d.distance < safety;
    $('distance').textContent = `min distance ${d.distance.toFixed(3)} m` +
      (d.pair ? ` (${d.pair[0]} – ${d.pair[1]})` : '') + `, safety ${safety.toFixed(3)} m` +
      (series ? ' [planner]' : ' [viewer, box geometry]');
    $('distance').classList.toggle('violation', within);
    if (within && d.pair) {
      for (const name of d.pair) {
        const [robotName, linkName] = name.split('/');
        const robot = robots.find((r) => r.name === robotName);
        for (const mesh of (robot && robot.visualsByLink[linkName]) || []) {
          mesh.material.color.copy(HIGHLIGHT);
          highlighted.push(mesh);
        }
      }
      if (d.points) {
        nearestLine.geometry.setFromPoints(d.points.map((p) => new THREE.Vector3(...p)));
        nearestLine.visible = true;
      }
    }
    api.distance = { distance_m: d.distance, pair: d.pair, within_safety: within, source: series ? 'plan' : 'viewer' };
    api.highlighted = within && d.pair ? d.pair.filter((name) => {
      const [robotName, linkName] = name.split('/');
      const robot = robots.find((r) => r.name === robotName);
      return robot && (robot.visualsByLink[linkName] || []).length > 0;
    }) : [];
  }

  // ---- controls
  const slider = $('time-slider');
  const playButton = $('play');
  const speedSelect = $('speed');
  for (const s of SPEEDS) {
    const opt = document.createElement('option');
    opt.value = String(s);
    opt.textContent = `${s}×`;
    if (s === 1) opt.selected = true;
    speedSelect.appendChild(opt);
  }
  slider.min = '0';
  slider.max = String(makespan);
  slider.step = String(makespan > 0 ? makespan / 1000 : 1);
  slider.value = '0';
  slider.disabled = makespan <= 0;
  playButton.disabled = makespan <= 0;

  let time = 0;
  let playing = false;
  let lastFrame = null;

  function show(t) {
    time = Math.min(Math.max(t, 0), makespan);
    setTime(time);
    updateDistance(time);
    markStations(time);
    slider.value = String(time);
    $('time-label').textContent = `t = ${time.toFixed(2)} / ${makespan.toFixed(2)} s`;
    api.time = time;
    api.links = Object.fromEntries(robots.map((r) => [r.name, Object.fromEntries(Object.entries(r.model.links).map(
      ([n, l]) => [n, new THREE.Vector3().setFromMatrixPosition(l.matrixWorld).toArray()]))]));
  }

  const setPlaying = (p) => {
    playing = p && makespan > 0;
    playButton.textContent = playing ? 'Pause' : 'Play';
    lastFrame = null;
  };
  playButton.addEventListener('click', () => {
    if (!playing && time >= makespan) show(0);
    setPlaying(!playing);
  });
  slider.addEventListener('input', () => { setPlaying(false); show(parseFloat(slider.value)); });

  const title = plan
    ? `${sceneData.name} · ${plan.problem ?? (survey ? `survey ${survey.name}` : '?')} · ${plan.strategy ?? '?'} · ${plan.profile ?? '?'} · ${plan.status ?? '?'}`
    : `${sceneData.name} (no plan)`;
  $('title').textContent = title;
  const report = plan && plan.report ? plan.report : null;
  if (report) {
    const parts = [];
    if (typeof report.makespan_s === 'number') parts.push(`makespan ${report.makespan_s.toFixed(2)} s`);
    if (typeof report.min_clearance_m === 'number') parts.push(`min clearance ${report.min_clearance_m.toFixed(3)} m`);
    if (typeof report.planning_time_s === 'number') parts.push(`planned in ${report.planning_time_s.toFixed(3)} s`);
    $('report').textContent = parts.join(' · ');
  }

  // ---- camera framing and render loop
  function frame() {
    const box = new THREE.Box3().setFromObject(scene);
    const centre = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3()).length() || 10;
    controls.target.copy(centre);
    camera.position.copy(centre).add(new THREE.Vector3(-0.35, -0.75, 0.5).multiplyScalar(size));
    camera.near = size / 500;
    camera.far = size * 10;
    camera.updateProjectionMatrix();
    controls.update();
  }

  function resize() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
      renderer.setSize(w, h, false);
      camera.aspect = w / Math.max(h, 1);
      camera.updateProjectionMatrix();
    }
  }

  function render() {
    resize();
    renderer.render(scene, camera);
  }

  function loop(now) {
    if (playing) {
      if (lastFrame !== null) {
        const t = time + ((now - lastFrame) / 1000) * parseFloat(speedSelect.value);
        show(t);
        if (t >= makespan) setPlaying(false);
      }
      lastFrame = now;
    }
    controls.update();
    render();
    requestAnimationFrame(loop);
  }

  show(0);
  frame();
  render();
  requestAnimationFrame(loop);

  api.setTime = (t) => { setPlaying(false); show(t); render(); return api.time; };
  api.play = () => setPlaying(true);
  api.pause = () => setPlaying(false);
  api.isPlaying = () => playing;
  api.render = render;
  api.ready = true;
}

try {
  main();
} catch (e) {
  showError(`viewer failed: ${e.message}`);
  api.ready = true;
}
