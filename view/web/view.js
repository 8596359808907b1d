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

// The slave's scene as the view server describes it (docs/VIEW.md): the kind's fixed bodies once, in the
// welcome, and its moving bodies with each state, as plain shapes in the frame "world" (z up) [m] — the same
// description Foxglove's /forcelink/scene draws. The page knows no kind: it draws shapes.
const WORLD_TO_SCENE = -Math.PI / 2;  // about x: world (x, y, z) → three.js, y up: (x, z, −y)

function colourOf(rgba) {
  return new THREE.Color(rgba[0], rgba[1], rgba[2]);
}

function solid(rgba) {
  const transparent = rgba[3] < 1;
  return material(colourOf(rgba), transparent ? { transparent, opacity: rgba[3] } : {});
}

// A line thick enough to see as a body (a link, a blade) is a chain of cylinders; a thin one is a line.
const kThickLinePx = 4, kUnitsPerPx = 0.004;

function makeShape(shape, scale) {
  if (shape.kind === 'sphere') return new THREE.Mesh(new THREE.SphereGeometry(0.5, 20, 12), solid(shape.color));
  if (shape.kind === 'box') return new THREE.Mesh(new THREE.BoxGeometry(1, 1, 1), solid(shape.color));
  if (shape.kind === 'arrow') return arrow(colourOf(shape.color));
  if (shape.thickness >= kThickLinePx) {
    const chain = new THREE.Group();
    chain.userData.radius = shape.thickness * kUnitsPerPx / scale;
    return chain;
  }
  const line = new (shape.kind === 'loop' ? THREE.LineLoop : THREE.Line)(new THREE.BufferGeometry(),
    lineMaterial(colourOf(shape.color)));
  return line;
}

function placeChain(chain, shape) {
  const v = (p) => new THREE.Vector3(p[0], p[1], p[2]);
  const pts = shape.points.map(v);
  if (shape.kind === 'loop' && pts.length > 2) pts.push(pts[0]);
  while (chain.children.length < pts.length - 1)
    chain.add(new THREE.Mesh(new THREE.CylinderGeometry(1, 1, 1, 16), solid(shape.color)));
  chain.children.forEach((m, i) => {
    m.visible = i < pts.length - 1;
    if (!m.visible) return;
    const a = pts[i], d = pts[i + 1].clone().sub(a), r = chain.userData.radius;
    m.material.color.copy(colourOf(shape.color));
    m.position.copy(a).addScaledVector(d, 0.5);
    m.scale.set(r, Math.max(d.length(), 1e-6), r);
    m.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), d.normalize());
  });
}

function placeShape(object, shape) {
  object.visible = true;
  if (shape.kind === 'sphere' || shape.kind === 'box') {
    object.position.set(...shape.at);
    object.scale.set(...shape.size.map((s) => Math.max(s, 1e-6)));
    object.quaternion.set(...shape.rotation);
    object.material.color.copy(colourOf(shape.color));
  } else if (shape.kind === 'arrow') {
    setArrow(object, new THREE.Vector3(...shape.at), new THREE.Vector3(...shape.vector), 1);
  } else if (object.isGroup) {
    placeChain(object, shape);
  } else {
    const pts = shape.points.map((p) => new THREE.Vector3(p[0], p[1], p[2]));
    object.geometry.setFromPoints(pts);
    object.material.color.copy(colourOf(shape.color));
  }
}

function sceneModel(w) {
  const S = w.scene.scale, root = new THREE.Group(), group = new THREE.Group();
  root.scale.setScalar(S);
  group.rotation.x = WORLD_TO_SCENE;
  root.add(group);
  const shapes = new Map();  // "body/index/kind" → its object: created once, placed each state
  const draw = (bodies, seen) => {
    for (const body of bodies) {
      body.shapes.forEach((shape, i) => {
        const key = `${body.id}/${i}/${shape.kind}`;
        let object = shapes.get(key);
        if (!object) {
          object = makeShape(shape, S);
          shapes.set(key, object);
          group.add(object);
        }
        placeShape(object, shape);
        seen.add(key);
      });
    }
  };
  draw(w.scene.fixed, new Set());
  const fixedKeys = new Set(shapes.keys());
  const tip = new THREE.Object3D();  // where the page put the tip: read back by drawn()
  group.add(tip);
  const cutMax = 20000, cutPositions = new Float32Array(cutMax * 3);  // the tip's path in contact
  const cutGeometry = new THREE.BufferGeometry();
  cutGeometry.setAttribute('position', new THREE.BufferAttribute(cutPositions, 3));
  cutGeometry.setDrawRange(0, 0);
  group.add(new THREE.Line(cutGeometry, lineMaterial(0xff3b30)));
  let cutCount = 0;
  const c = w.scene.camera;
  orbit.target.set(c.target[0] * S, c.target[2] * S, -c.target[1] * S);
  orbit.distance = c.distance_m * S; orbit.azimuth = c.azimuth_rad; orbit.elevation = c.elevation_rad;
  return {
    group: root,
    update(s) {
      const seen = new Set(fixedKeys);
      draw(s.bodies, seen);
      for (const [key, object] of shapes) if (!seen.has(key)) object.visible = false;
      tip.position.set(...s.tip);
      if (w.scene.traces_contact && s.contact && cutCount < cutMax) {
        cutPositions.set(s.tip, cutCount * 3);
        cutGeometry.setDrawRange(0, ++cutCount);
        cutGeometry.attributes.position.needsUpdate = true;
      }
    },
    drawn: () => {
      root.updateMatrixWorld(true);
      const v = group.worldToLocal(tip.getWorldPosition(new THREE.Vector3()));
      return [v.x, v.y, v.z];
    },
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

// A vector with the kind's unit on each axis it uses (every axis when the kind names none).
function withUnits(v, units) {
  const used = units.some((x) => x);
  return `(${v.map((x, i) => (!used || units[i] ? `${Number(x).toFixed(3)}${units[i] ? ` ${units[i]}` : ''}` : null))
    .filter((x) => x !== null).join(', ')})`;
}

function hud(w, s, now) {
  const rows = [];
  const fmt = (v, d = 3) => Number(v).toFixed(d);
  live.rateTimes.push(now);
  while (live.rateTimes.length && now - live.rateTimes[0] > 1000) live.rateTimes.shift();
  // A force's norm in the kind's unit, or per axis when its axes differ (a joint torque and a reach force).
  const u = w.scene.units, forceUnits = u.force.filter((x) => x);
  const oneUnit = forceUnits.every((x) => x === forceUnits[0]);
  const force = (f) => (oneUnit ? `${fmt(Math.hypot(...f))} ${forceUnits[0] ?? ''}` : withUnits(f, u.force));
  rows.push(['updates', `${live.rateTimes.length} /s (${s.master ? `t ${fmt(s.master.t_s, 2)} s` : `slave tick ${s.tick}`})`]);
  if (s.master) {
    // The operator's view (forcelink-master --view): the master's own tick, as its loop acted on it.
    const m = s.master;
    rows.push(['engaged', m.engagement, m.engagement !== 'enabled']);
    rows.push(['link', m.link_ok ? `fresh, round trip ${fmt(m.rtt_us, 0)} µs` : 'STALE: force zeroed', !m.link_ok]);
    rows.push(['handle', `(${m.handle.map((v) => fmt(v)).join(', ')})`]);
    rows.push(['|F_s|', `${force(m.demand)}${m.saturated ? ' (saturated)' : ''}`, m.saturated]);
  } else {
    rows.push(['slave', s.slave_connected ? 'connected' : 'LOST', !s.slave_connected]);
    rows.push(['link', s.model_fault ? 'MODEL FAULT' : s.demand_zeroed ? 'demand zeroed (watchdog)' : 'demand applied',
      s.model_fault || s.demand_zeroed]);
  }
  rows.push(['|F_e|', force(s.env_force)]);
  rows.push(['contact', s.contact ? (s.obstacle >= 0 ? `obstacle ${s.obstacle}` : 'yes') : 'no', s.contact]);
  if (w.scene.offers.skin_cut) {
    // Seed 000's measures, live, from the first contact on: d (distance to the path on the skin), x (depth
    // error), time, errors (excursions of d past the task's threshold). The position is the task's frame.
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
  }
  rows.push(['position', withUnits(s.position, u.position)]);
  rows.push(['tip', `(${hook.drawn().map((v) => fmt(v)).join(', ')}) m`]);
  rows.push(['depth', u.depth === 'm' ? `${fmt(s.depth_m * 1000, 2)} mm` : `${fmt(s.depth_m)} ${u.depth}`]);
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
      model = sceneModel(m);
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
