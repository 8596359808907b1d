// forcelink-view's page: the slave as a 3-D scene (three.js, served by forcelink-view itself), a HUD with
// the live measures and the link, and a strip of forces over the last seconds. Data: the view server's
// WebSocket (/ws): one "welcome" (environment, parameters, task), then "state" messages (docs/VIEW.md).
import * as THREE from '/three/three.module.js';

const STRIP_SECONDS = 5;
const hook = { updates: 0, last: null, welcome: null, ready: false, errors: [], drawn: () => null };
window.forcelinkView = hook;  // read by the browser test (tests/view/): what the page received and drew

function fail(text) {
  const m = document.getElementById('message');
  m.textContent = text;
  m.hidden = false;
}

function webglAvailable() {
  try {
    const c = document.createElement('canvas');
    return !!(window.WebGLRenderingContext && (c.getContext('webgl2') || c.getContext('webgl')));
  } catch (e) {
    return false;
  }
}

// --- the scene ------------------------------------------------------------------------------------------
let renderer, scene, camera, model = null;
const orbit = { azimuth: 0.9, elevation: 0.55, distance: 4, target: new THREE.Vector3(0, 0, 0) };

function setUpScene() {
  const canvas = document.getElementById('scene');
  renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  scene = new THREE.Scene();
  scene.background = new THREE.Color(0x15181c);
  camera = new THREE.PerspectiveCamera(45, 1, 0.01, 100);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.5);
  sun.position.set(3, 6, 4);
  scene.add(sun);
  // Camera controls: drag to turn, wheel to zoom.
  let dragging = null;
  canvas.addEventListener('pointerdown', (e) => { dragging = { x: e.clientX, y: e.clientY }; });
  window.addEventListener('pointerup', () => { dragging = null; });
  window.addEventListener('pointermove', (e) => {
    if (!dragging) return;
    orbit.azimuth -= (e.clientX - dragging.x) * 0.008;
    orbit.elevation = Math.min(1.5, Math.max(-0.2, orbit.elevation + (e.clientY - dragging.y) * 0.008));
    dragging = { x: e.clientX, y: e.clientY };
  });
  canvas.addEventListener('wheel', (e) => {
    orbit.distance = Math.min(30, Math.max(0.5, orbit.distance * Math.exp(e.deltaY * 0.001)));
    e.preventDefault();
  }, { passive: false });
  window.addEventListener('resize', resize);
  resize();
}

function resize() {
  const w = window.innerWidth, h = window.innerHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}

function placeCamera() {
  const o = orbit;
  camera.position.set(o.target.x + o.distance * Math.cos(o.elevation) * Math.sin(o.azimuth),
                      o.target.y + o.distance * Math.sin(o.elevation),
                      o.target.z + o.distance * Math.cos(o.elevation) * Math.cos(o.azimuth));
  camera.lookAt(o.target);
}

const material = (color, extra = {}) => new THREE.MeshStandardMaterial({ color, roughness: 0.6, ...extra });
const lineMaterial = (color) => new THREE.LineBasicMaterial({ color });

function arrow(color) {
  const a = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.001, color, 0.08, 0.05);
  a.visible = false;
  return a;
}

function setArrow(a, from, vector, unitsPerNewton) {
  const length = vector.length() * unitsPerNewton;
  a.visible = length > 1e-3;
  if (!a.visible) return;
  a.position.copy(from);
  a.setDirection(vector.clone().normalize());
  a.setLength(length, Math.min(0.1, 0.3 * length), Math.min(0.06, 0.2 * length));
}

// The scalpel against the skin (seed 000). Slave frame: x = u1 (out of the skin), y = u2, z = u3 [m];
// drawn with y up: (u2, u1, u3), 10 units a metre.
function scalpelModel(w) {
  const S = 10, group = new THREE.Group();
  const toScene = (p) => new THREE.Vector3(p[1] * S, p[0] * S, p[2] * S);
  const skin = new THREE.Mesh(new THREE.BoxGeometry(2.2, 0.3, 1.6), material(0xd9a38a, { transparent: true, opacity: 0.55 }));
  skin.position.y = -0.15;
  group.add(skin);
  const path = w.task.path_m;
  const loop = (y, color, dashed) => {
    const pts = path.map((p) => new THREE.Vector3(p[0] * S, y, p[1] * S));
    const geometry = new THREE.BufferGeometry().setFromPoints([...pts, pts[0]]);
    const line = new THREE.Line(geometry, dashed ? new THREE.LineDashedMaterial({ color, dashSize: 0.04, gapSize: 0.03 }) : lineMaterial(color));
    if (dashed) line.computeLineDistances();
    group.add(line);
  };
  loop(0.002, 0x3fa7ff, false);                            // the assigned path on the surface
  loop(-w.task.desired_depth_m * S, 0x8fd3ff, true);        // and at the desired depth
  const blade = new THREE.Mesh(new THREE.ConeGeometry(0.03, 0.3, 16), material(0xc0c8d0, { metalness: 0.8 }));
  blade.geometry.rotateX(Math.PI).translate(0, 0.15, 0);  // the tip at the origin, pointing down
  group.add(blade);
  const cutMax = 20000, cutPositions = new Float32Array(cutMax * 3);
  const cutGeometry = new THREE.BufferGeometry();
  cutGeometry.setAttribute('position', new THREE.BufferAttribute(cutPositions, 3));
  cutGeometry.setDrawRange(0, 0);
  group.add(new THREE.Line(cutGeometry, lineMaterial(0xff3b30)));
  let cutCount = 0;
  const fe = arrow(0xffc400);
  group.add(fe);
  orbit.distance = 3.2;
  return {
    group,
    update(s) {
      const p = toScene(s.position);
      blade.position.copy(p);
      if (s.contact && cutCount < cutMax) {  // the cut: where the blade went inside the skin
        cutPositions.set([p.x, p.y, p.z], cutCount * 3);
        cutGeometry.setDrawRange(0, ++cutCount);
        cutGeometry.attributes.position.needsUpdate = true;
      }
      setArrow(fe, p, toScene(s.env_force).multiplyScalar(1 / S), 0.25);
    },
    drawn: () => [blade.position.y / S, blade.position.x / S, blade.position.z / S],
  };
}

// Seed 001's 1-DOF arm against its wall: x = the angle [rad]; a 1-unit link in the vertical plane.
function armModel(w) {
  const group = new THREE.Group();
  const link = new THREE.Mesh(new THREE.BoxGeometry(1, 0.06, 0.06), material(0x5aa0e6));
  link.geometry.translate(0.5, 0, 0);
  group.add(link);
  group.add(new THREE.Mesh(new THREE.CylinderGeometry(0.08, 0.08, 0.12, 24).rotateX(Math.PI / 2), material(0x888888)));
  const wallAngle = w.parameters.wall_angle_rad ?? 0.5;
  const wall = new THREE.Mesh(new THREE.BoxGeometry(1.3, 0.02, 0.3), material(0xa0453c, { transparent: true, opacity: 0.6 }));
  wall.geometry.translate(0.65, -0.04, 0);
  wall.rotation.z = wallAngle;
  group.add(wall);
  orbit.azimuth = 0; orbit.elevation = 0.15; orbit.distance = 3; orbit.target.set(0.4, 0.2, 0);
  return {
    group,
    update(s) {
      link.rotation.z = s.position[0];
      link.material.color.set(s.contact ? 0xff6b5e : 0x5aa0e6);
    },
    drawn: () => [link.rotation.z, 0, 0],
  };
}

// Seed 001's 3-DOF arm (docs/MODELS.md): base yaw θ1, shoulder θ2 offset by l2, reach d3. Base frame z up,
// drawn as (x, z, −y), 5 units a metre. In the joint frame the feedback is (θ1, θ2, d3); in the Cartesian
// frame it is the tip, and the shoulder follows from eq. 9 (the positive branch).
function manipulatorModel(w) {
  const S = 5, group = new THREE.Group();
  const d1 = w.parameters.base_height_m, l2 = w.parameters.shoulder_offset_m;
  const cartesian = w.parameters.cartesian_frame === 1;
  const toScene = (p) => new THREE.Vector3(p[0] * S, p[2] * S, -p[1] * S);
  const floor = new THREE.GridHelper(4, 20, 0x3a4450, 0x2a3038);
  group.add(floor);
  const segment = (color, radius) => {
    const m = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, 1, 16), material(color));
    group.add(m);
    return m;
  };
  const place = (mesh, a, b) => {
    const d = b.clone().sub(a);
    mesh.position.copy(a).addScaledVector(d, 0.5);
    mesh.scale.set(1, Math.max(d.length(), 1e-6), 1);
    mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), d.normalize());
  };
  const column = segment(0x777f88, 0.06), offset = segment(0x777f88, 0.045), reach = segment(0x5aa0e6, 0.035);
  const tip = new THREE.Mesh(new THREE.SphereGeometry(0.06, 20, 12), material(0xe8e8e8));
  group.add(tip);
  const touch = new THREE.Mesh(new THREE.SphereGeometry(0.08, 20, 12), material(0xff3b30, { emissive: 0x601010 }));
  touch.visible = false;
  group.add(touch);
  const tolerance = Math.max(w.task.target_tolerance_m, 0.005) * S;
  for (const t of w.task.targets) {
    const m = new THREE.Mesh(new THREE.SphereGeometry(tolerance, 16, 10), new THREE.MeshBasicMaterial({ color: 0x3fa7ff, wireframe: true }));
    m.position.copy(toScene(t));
    group.add(m);
  }
  for (const o of w.obstacles) {  // drawn when the view was given the slave's config
    const look = material(0xa0453c, { transparent: true, opacity: 0.45 });
    let mesh;
    if (o.shape === 'sphere') mesh = new THREE.Mesh(new THREE.SphereGeometry(o.radius_m * S, 24, 16), look);
    else if (o.shape === 'box') mesh = new THREE.Mesh(new THREE.BoxGeometry(2 * o.half_size[0] * S, 2 * o.half_size[2] * S, 2 * o.half_size[1] * S), look);
    else {
      mesh = new THREE.Mesh(new THREE.PlaneGeometry(3, 1.5), new THREE.MeshStandardMaterial({ color: 0xa0453c, transparent: true, opacity: 0.25, side: THREE.DoubleSide }));
      mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), toScene(o.normal).normalize());
    }
    mesh.position.copy(toScene(o.centre));
    group.add(mesh);
  }
  const fe = arrow(0xffc400);
  group.add(fe);
  let tipBase = [0, 0, 0];
  orbit.target.set(0.8, 0.4, 0); orbit.distance = 4.5;
  return {
    group,
    update(s) {
      let c1, s1, shoulder, end;
      if (cartesian) {
        const [px, py] = s.position, rho = Math.sqrt(Math.max(px * px + py * py - l2 * l2, 0));
        const t1 = Math.atan2(py, px) - Math.atan2(l2, rho);
        c1 = Math.cos(t1); s1 = Math.sin(t1);
        end = s.position;
      } else {
        const [t1, t2, d3] = s.position;
        c1 = Math.cos(t1); s1 = Math.sin(t1);
        const c2 = Math.cos(t2), s2 = Math.sin(t2);
        end = [c1 * s2 * d3 - s1 * l2, s1 * s2 * d3 + c1 * l2, c2 * d3 + d1];
      }
      shoulder = [-s1 * l2, c1 * l2, d1];
      tipBase = end;
      place(column, toScene([0, 0, 0]), toScene([0, 0, d1]));
      place(offset, toScene([0, 0, d1]), toScene(shoulder));
      place(reach, toScene(shoulder), toScene(end));
      tip.position.copy(toScene(end));
      reach.material.color.set(s.contact ? 0xff6b5e : 0x5aa0e6);
      touch.visible = s.obstacle >= 0;
      if (touch.visible) touch.position.copy(toScene(s.contact_point));
      if (cartesian) setArrow(fe, tip.position, toScene(s.env_force).multiplyScalar(1 / S), 0.12);
    },
    drawn: () => tipBase,
  };
}

// --- the HUD and the strip ------------------------------------------------------------------------------
const strip = { samples: [], canvas: null };
const live = { firstContact: null, dSum: 0, xSum: 0, n: 0, errors: 0, inError: false, rateTimes: [] };

function distanceToPath(u2, u3, path) {
  let best = Infinity;
  for (let i = 0; i < path.length; ++i) {
    const a = path[i], b = path[(i + 1) % path.length];
    const dx = b[0] - a[0], dy = b[1] - a[1];
    const t = Math.max(0, Math.min(1, ((u2 - a[0]) * dx + (u3 - a[1]) * dy) / (dx * dx + dy * dy)));
    best = Math.min(best, Math.hypot(u2 - a[0] - t * dx, u3 - a[1] - t * dy));
  }
  return best;
}

function hud(w, s, now) {
  const rows = [];
  const fmt = (v, d = 3) => Number(v).toFixed(d);
  live.rateTimes.push(now);
  while (live.rateTimes.length && now - live.rateTimes[0] > 1000) live.rateTimes.shift();
  rows.push(['updates', `${live.rateTimes.length} /s (${s.master ? `t ${fmt(s.master.t_s, 2)} s` : `slave tick ${s.tick}`})`]);
  if (s.master) {
    // The operator's view (forcelink-master --view): the master's own tick, as its loop acted on it.
    const m = s.master;
    rows.push(['engaged', m.engagement, m.engagement !== 'enabled']);
    rows.push(['link', m.link_ok ? `fresh, round trip ${fmt(m.rtt_us, 0)} µs` : 'STALE: force zeroed', !m.link_ok]);
    rows.push(['handle', `(${m.handle.map((v) => fmt(v)).join(', ')})`]);
    rows.push(['|F_s|', `${fmt(Math.hypot(...m.demand))} N${m.saturated ? ' (saturated)' : ''}`, m.saturated]);
  } else {
    rows.push(['slave', s.slave_connected ? 'connected' : 'LOST', !s.slave_connected]);
    rows.push(['link', s.model_fault ? 'MODEL FAULT' : s.demand_zeroed ? 'demand zeroed (watchdog)' : 'demand applied',
      s.model_fault || s.demand_zeroed]);
  }
  const fe = Math.hypot(...s.env_force);
  rows.push(['|F_e|', `${fmt(fe)} ${w.environment === 'arm1dof' ? 'N·m' : 'N'}`]);
  rows.push(['contact', s.contact ? (s.obstacle >= 0 ? `obstacle ${s.obstacle}` : 'yes') : 'no', s.contact]);
  if (w.environment === 'scalpel_skin') {
    // Seed 000's measures, live, from the first contact on: d (distance to the path on the skin), x (depth
    // error), time, errors (excursions of d past the task's threshold).
    const [u1, u2, u3] = s.position;
    if (s.contact && live.firstContact === null) live.firstContact = now;
    if (live.firstContact !== null) {
      const d = distanceToPath(u2, u3, w.task.path_m), x = Math.abs(-u1 - w.task.desired_depth_m);
      live.dSum += d; live.xSum += x; ++live.n;
      const over = d > (w.task.error_threshold_m ?? 0.03);
      if (over && !live.inError) ++live.errors;
      live.inError = over;
      rows.push(['d', `${fmt(d * 1000, 1)} mm (mean ${fmt(live.dSum / live.n * 1000, 1)})`]);
      rows.push(['x', `${fmt(x * 1000, 1)} mm (mean ${fmt(live.xSum / live.n * 1000, 1)})`]);
      rows.push(['time', `${fmt((now - live.firstContact) / 1000, 1)} s`]);
      rows.push(['errors', `${live.errors}`]);
    }
    rows.push(['depth', `${fmt(s.depth_m * 1000, 2)} mm`]);
  } else if (w.environment === 'manipulator3') {
    const t = hook.drawn();
    rows.push(['tip', `(${t.map((v) => fmt(v)).join(', ')}) m`]);
    rows.push(['depth', `${fmt(s.depth_m * 1000, 2)} mm`]);
  } else {
    rows.push(['angle', `${fmt(s.position[0])} rad`]);
  }
  document.getElementById('measures').innerHTML = rows
    .map(([k, v, alarm]) => `<tr><td>${k}</td><td class="${alarm ? 'alarm' : ''}">${v}</td></tr>`).join('');
}

function drawStrip(now) {
  const c = strip.canvas, g = c.getContext('2d');
  const W = c.width = c.clientWidth, H = c.height = c.clientHeight;
  g.clearRect(0, 0, W, H);
  while (strip.samples.length && now - strip.samples[0].t > STRIP_SECONDS * 1000) strip.samples.shift();
  let max = 1e-3;
  for (const s of strip.samples) max = Math.max(max, ...s.f.map(Math.abs));
  g.fillStyle = '#9aa4b0';
  g.fillText(`F_e x, y, z over the last ${STRIP_SECONDS} s (full scale ±${max.toFixed(2)})`, 8, 14);
  g.strokeStyle = '#333a44';
  g.beginPath(); g.moveTo(0, H / 2); g.lineTo(W, H / 2); g.stroke();
  ['#ff6b5e', '#6bd66b', '#5aa0e6'].forEach((color, k) => {
    g.strokeStyle = color;
    g.beginPath();
    strip.samples.forEach((s, i) => {
      const x = W - (now - s.t) / (STRIP_SECONDS * 1000) * W, y = H / 2 - s.f[k] / max * (H / 2 - 18);
      if (i === 0) g.moveTo(x, y); else g.lineTo(x, y);
    });
    g.stroke();
  });
}

// --- the feed -------------------------------------------------------------------------------------------
function connect() {
  const ws = new WebSocket(`ws://${location.host}/ws`);
  ws.onopen = () => ws.send(JSON.stringify({ type: 'subscribe', channels: ['state'] }));
  ws.onmessage = (event) => {
    const m = JSON.parse(event.data);
    if (m.type === 'welcome') {
      hook.welcome = m;
      if (model) scene.remove(model.group);
      const make = { scalpel_skin: scalpelModel, arm1dof: armModel, analog_arm: armModel, manipulator3: manipulatorModel }[m.environment];
      if (!make) return fail(`forcelink-view cannot draw the environment '${m.environment}'`);
      model = make(m);
      scene.add(model.group);
      hook.drawn = model.drawn;
      // An observer's period is its feed's (every n-th slave tick), not the slave's own.
      const who = m.side === 'master' ? "operator's view" : 'observer';
      document.getElementById('title').textContent = `forcelink — ${m.environment}, ${who} (feed ${Math.round(1e9 / m.period_ns)} Hz)`;
    } else if (m.type === 'state' && model) {
      const now = performance.now();
      model.update(m);
      hud(hook.welcome, m, now);
      strip.samples.push({ t: now, f: m.env_force });
      hook.last = m;
      ++hook.updates;
      hook.ready = true;
    } else if (m.type === 'error') {
      fail(`the view server refused: ${m.reason}`);
    }
  };
  ws.onclose = () => {
    document.getElementById('title').textContent = 'forcelink — view server gone; retrying…';
    setTimeout(connect, 1000);
  };
}

function frame() {
  placeCamera();
  renderer.render(scene, camera);
  drawStrip(performance.now());
  requestAnimationFrame(frame);
}

window.addEventListener('error', (e) => hook.errors.push(String(e.message)));
strip.canvas = document.getElementById('strip');
if (!webglAvailable()) {
  fail('This browser has no WebGL, which the 3-D view needs. Enable hardware acceleration (or WebGL) and reload; ' +
       'the data still flow: forcelink-analyze reads the recording.');
} else {
  setUpScene();
  connect();
  requestAnimationFrame(frame);
}
