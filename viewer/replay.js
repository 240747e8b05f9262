// The replay page of `ocelot view DIR` (docs/viewer.md): draws the links of the run's robot at the
// poses ocelot computed (link_poses), the ground, the contact forces as arrows (the paper's Fig. 1,
// 0.01 m per N by default), the CoM and the centroid markers, with play, pause, speed, a time
// slider and an export of snapshots as one PNG strip. World frame: z up, metres.
//
// three.js is inlined by ocelot as source text (window.ocelotThreeSources) and imported from blob
// URLs, so the page opens from disk with no network. A test hook, window.ocelotReplay, lets a
// browser test move time, hide parts and project world points to the canvas.

const data = JSON.parse(document.getElementById('ocelot-data').textContent);
const $ = (id) => document.getElementById(id);

function fail(message) {
  const m = $('message');
  m.textContent = message;
  m.style.display = 'block';
  console.error('ocelot replay: ' + message);
}

async function loadThree() {
  const src = window.ocelotThreeSources || {};
  const blobUrl = (text) => URL.createObjectURL(new Blob([text], { type: 'text/javascript' }));
  const swap = (text, spec, url) =>
    text.split("'" + spec + "'").join(JSON.stringify(url)).split('"' + spec + '"').join(JSON.stringify(url));
  let module = src['three.module.js'];
  if (!module || !src['OrbitControls.js']) throw new Error('three.js is not inlined in this page');
  if (src['three.core.js']) module = swap(module, './three.core.js', blobUrl(src['three.core.js']));
  const moduleUrl = blobUrl(module);
  const THREE = await import(moduleUrl);
  const { OrbitControls } = await import(blobUrl(swap(src['OrbitControls.js'], 'three', moduleUrl)));
  return { THREE, OrbitControls };
}

function main({ THREE, OrbitControls }) {
  const times = data.times;
  const t0 = times[0], t1 = times[times.length - 1];
  const nlink = data.links.length, ncontact = data.contacts.length, npoint = data.points.length;

  // ---- renderer, scene, camera -----------------------------------------------------------
  const view = $('view');
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    fail('WebGL is not available in this browser: ' + e.message);
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = THREE.PCFShadowMap;
  view.insertBefore(renderer.domElement, view.firstChild);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f6f8);
  THREE.Object3D.DEFAULT_UP.set(0, 0, 1);

  // Extent of the robot in the first row: the camera and marker sizes follow it.
  const pose0 = data.link_poses[0] || [];
  let zmin = Infinity, zmax = -Infinity;
  for (let l = 0; l < nlink; ++l) {
    zmin = Math.min(zmin, pose0[7 * l + 2]);
    zmax = Math.max(zmax, pose0[7 * l + 2]);
  }
  const height = Number.isFinite(zmax - zmin) ? Math.max(0.3, zmax - Math.min(zmin, 0) + 0.1) : 1;
  const basePos = (row) => (nlink > 0 ? [row[0], row[1], row[2]] : [0, 0, 0]);

  const camera = new THREE.PerspectiveCamera(35, 1, 0.02, 100);
  camera.up.set(0, 0, 1);
  const controls = new OrbitControls(camera, renderer.domElement);
  const b0 = basePos(pose0);
  controls.target.set(b0[0], b0[1], 0.5 * height);
  const dist = 2.3 * height;
  const dir = new THREE.Vector3(0.42, -0.88, 0.22).normalize();
  camera.position.copy(controls.target).addScaledVector(dir, dist);
  controls.update();

  scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f96, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 2.0);
  sun.position.set(1.5, -2.5, 4).multiplyScalar(height);
  sun.castShadow = true;
  sun.shadow.mapSize.set(1024, 1024);
  const sc = sun.shadow.camera;
  sc.left = sc.bottom = -1.2 * height;
  sc.right = sc.top = 1.2 * height;
  sc.near = 0.1;
  sc.far = 12 * height;
  scene.add(sun, sun.target);

  // ---- ground ----------------------------------------------------------------------------
  const ground = new THREE.Group();
  const plane = new THREE.Mesh(
    new THREE.PlaneGeometry(60, 60),
    new THREE.MeshStandardMaterial({ color: 0xd9dcd6, roughness: 0.95, metalness: 0 }));
  plane.position.z = -0.0005;
  plane.receiveShadow = true;
  const grid = new THREE.GridHelper(60, 240, 0x9aa0a6, 0xbfc4c8);
  grid.rotation.x = Math.PI / 2;
  grid.position.z = 0.0002;
  ground.add(plane, grid);
  scene.add(ground);

  // ---- links -----------------------------------------------------------------------------
  const robot = new THREE.Group();
  scene.add(robot);
  const linkObjects = [];
  const colour = (rgba) => new THREE.Color().setRGB(rgba[0], rgba[1], rgba[2], THREE.SRGBColorSpace);
  for (const link of data.links) {
    const g = new THREE.Group();
    g.name = link.name;
    for (const s of link.shapes) {
      let geom;
      if (s.type === 'box') {
        geom = new THREE.BoxGeometry(s.size[0], s.size[1], s.size[2]);
      } else if (s.type === 'cylinder') {
        geom = new THREE.CylinderGeometry(s.size[0], s.size[0], s.size[1], 32).rotateX(Math.PI / 2);
      } else if (s.type === 'sphere') {
        geom = new THREE.SphereGeometry(s.size[0], 24, 16);
      } else {
        geom = new THREE.CapsuleGeometry(s.size[0], s.size[1], 6, 16).rotateX(Math.PI / 2);
      }
      const m = new THREE.Mesh(geom, new THREE.MeshStandardMaterial({
        color: colour(s.rgba), roughness: 0.6, metalness: 0.05,
        transparent: s.rgba[3] < 1, opacity: s.rgba[3] }));
      m.position.set(s.position[0], s.position[1], s.position[2]);
      m.quaternion.set(s.quaternion[1], s.quaternion[2], s.quaternion[3], s.quaternion[0]);
      m.castShadow = true;
      g.add(m);
    }
    robot.add(g);
    linkObjects.push(g);
  }

  // ---- contacts, forces and markers ------------------------------------------------------
  const contactGroup = new THREE.Group(), forceGroup = new THREE.Group();
  const markerGroup = new THREE.Group();
  scene.add(contactGroup, forceGroup, markerGroup);
  const forceColour = 0xd2321e;
  const contactDots = [], arrows = [];
  const dotGeom = new THREE.SphereGeometry(0.006 * Math.max(1, height), 12, 8);
  const dotMat = new THREE.MeshBasicMaterial({ color: 0x303338 });
  for (let c = 0; c < ncontact; ++c) {
    const d = new THREE.Mesh(dotGeom, dotMat);
    contactGroup.add(d);
    contactDots.push(d);
    const a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, forceColour);
    a.line.material.linewidth = 2;
    forceGroup.add(a);
    arrows.push(a);
  }
  const markers = data.points.map((p) => {
    const g = new THREE.Group();
    const r = 0.022 * height;
    const ball = new THREE.Mesh(new THREE.SphereGeometry(r, 20, 14),
      new THREE.MeshBasicMaterial({ color: colour(p.rgba), depthTest: false, transparent: true, opacity: 0.9 }));
    ball.renderOrder = 10;
    const ring = new THREE.Mesh(new THREE.RingGeometry(1.2 * r, 1.7 * r, 32),
      new THREE.MeshBasicMaterial({ color: colour(p.rgba), side: THREE.DoubleSide }));
    g.add(ball, ring);
    markerGroup.add(g);
    return { ball, ring };
  });

  // ---- legend ----------------------------------------------------------------------------
  const hex = (rgba) => '#' + colour(rgba).getHexString(THREE.SRGBColorSpace);
  const legend = $('legend');
  const add = (html, cls = 'row') => {
    const d = document.createElement('div');
    d.className = cls;
    d.innerHTML = html;
    legend.appendChild(d);
  };
  const esc = (s) => String(s).replace(/[&<>"]/g, (ch) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[ch]));
  legend.innerHTML = '<h1>' + esc(data.title) + '</h1>';
  if (ncontact > 0) add('<span class="swatch" style="background:#d2321e"></span>contact forces');
  for (const p of data.points) add('<span class="swatch" style="background:' + hex(p.rgba) + '"></span>' + esc(p.label));
  const substitutes = data.links.filter((l) => l.shapes.some((s) => s.substitute)).length;
  if (substitutes > 0) add(substitutes + ' links drawn as capsules (meshes)', 'row');
  for (const n of data.notes) add(esc(n), 'note');
  document.title = 'ocelot replay: ' + data.title;

  // ---- state -----------------------------------------------------------------------------
  const slider = $('time');
  slider.min = t0;
  slider.max = t1;
  slider.step = 'any';
  let t = t0, playing = false, speed = 1, forceScale = data.force_scale || 0.01, dirty = true;
  let renderCount = 0;
  $('force-scale').value = forceScale;
  const defaults = [];
  for (let i = 0; i < 5; ++i) defaults.push(+(t0 + (i * (t1 - t0)) / 4).toFixed(2));
  $('snapshot-times').value = defaults.join(', ');

  // Row k and weight a of time s: values are row k * (1 - a) + row k + 1 * a.
  function locate(s) {
    if (times.length < 2 || s <= t0) return [0, 0];
    if (s >= t1) return [times.length - 1, 0];
    let lo = 0, hi = times.length - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (times[mid] <= s) lo = mid; else hi = mid;
    }
    const span = times[hi] - times[lo];
    return [lo, span > 0 ? (s - times[lo]) / span : 0];
  }
  const lerp = (a, b, w) => (a == null || b == null ? (w < 0.5 ? a : b) : a + (b - a) * w);
  const qa = new THREE.Quaternion(), qb = new THREE.Quaternion();

  let followOffset = null;  // camera target minus base position while following
  function applyTime(s) {
    t = Math.min(t1, Math.max(t0, s));
    const [k, w] = locate(t);
    const k1 = Math.min(k + 1, times.length - 1);
    const P0 = data.link_poses[k], P1 = data.link_poses[k1];
    for (let l = 0; l < nlink; ++l) {
      const o = 7 * l, g = linkObjects[l];
      g.position.set(lerp(P0[o], P1[o], w), lerp(P0[o + 1], P1[o + 1], w), lerp(P0[o + 2], P1[o + 2], w));
      qa.set(P0[o + 4], P0[o + 5], P0[o + 6], P0[o + 3]);
      qb.set(P1[o + 4], P1[o + 5], P1[o + 6], P1[o + 3]);
      g.quaternion.slerpQuaternions(qa, qb, w);
    }
    const C0 = data.contact_frames[k], C1 = data.contact_frames[k1];
    for (let c = 0; c < ncontact; ++c) {
      const o = 6 * c;
      const p = [0, 1, 2].map((i) => lerp(C0[o + i], C1[o + i], w));
      const f = [3, 4, 5].map((i) => lerp(C0[o + i], C1[o + i], w));
      contactDots[c].position.set(p[0], p[1], p[2]);
      const a = arrows[c];
      const norm = Math.hypot(f[0], f[1], f[2]);
      const len = norm * forceScale;
      if (!(len > 1e-4)) {
        a.visible = false;
        continue;
      }
      a.visible = true;
      a.position.set(p[0], p[1], p[2]);
      a.setDirection(new THREE.Vector3(f[0] / norm, f[1] / norm, f[2] / norm));
      const head = Math.min(0.25 * len, 0.035 * height);
      a.setLength(len, head, 0.55 * head);
    }
    const M0 = data.point_frames[k], M1 = data.point_frames[k1];
    for (let m = 0; m < npoint; ++m) {
      const p = [0, 1, 2].map((i) => lerp(M0[3 * m + i], M1[3 * m + i], w));
      const ok = p.every((v) => v != null && Number.isFinite(v));
      markers[m].ball.visible = markers[m].ring.visible = ok;
      if (!ok) continue;
      markers[m].ball.position.set(p[0], p[1], p[2]);
      markers[m].ring.position.set(p[0], p[1], 0.001);  // its ground projection
    }
    if ($('follow').checked && nlink > 0) {
      const b = linkObjects[0].position;
      if (!followOffset) followOffset = controls.target.clone().sub(new THREE.Vector3(b.x, b.y, 0));
      const target = new THREE.Vector3(b.x, b.y, 0).add(followOffset);
      const delta = target.clone().sub(controls.target);
      controls.target.add(delta);
      camera.position.add(delta);
      controls.update();
    }
    if (nlink > 0) {
      const b = linkObjects[0].position;
      sun.target.position.set(b.x, b.y, 0);
      sun.position.set(b.x + 1.5 * height, b.y - 2.5 * height, 4 * height);
    }
    slider.value = t;
    $('clock').textContent = 't = ' + t.toFixed(3) + ' s / ' + t1.toFixed(2);
    dirty = true;
  }
  $('follow').addEventListener('change', () => {
    followOffset = null;
    applyTime(t);
  });

  function resize() {
    const w = view.clientWidth, h = view.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
    dirty = true;
  }
  window.addEventListener('resize', resize);
  resize();

  function render() {
    renderer.render(scene, camera);
    ++renderCount;
    dirty = false;
  }

  // ---- controls --------------------------------------------------------------------------
  const play = $('play');
  function setPlaying(p) {
    playing = p;
    play.textContent = p ? 'Pause' : 'Play';
    if (p && t >= t1) applyTime(t0);
  }
  play.addEventListener('click', () => setPlaying(!playing));
  $('speed').addEventListener('change', (e) => { speed = parseFloat(e.target.value) || 1; });
  slider.addEventListener('input', () => {
    setPlaying(false);
    applyTime(parseFloat(slider.value));
  });
  $('force-scale').addEventListener('input', (e) => {
    const v = parseFloat(e.target.value);
    if (Number.isFinite(v) && v >= 0) {
      forceScale = v;
      applyTime(t);
    }
  });
  window.addEventListener('keydown', (e) => {
    if (e.code === 'Space' && e.target.tagName !== 'INPUT') {
      e.preventDefault();
      setPlaying(!playing);
    }
  });
  controls.addEventListener('change', () => { dirty = true; });

  // ---- snapshots (the paper's Fig. 1): one panel per time, side by side ------------------
  function parseTimes(text) {
    const parts = text.split(/[\s,;]+/).filter((s) => s.length > 0);
    const out = [];
    for (const s of parts) {
      const v = Number(s);
      if (!Number.isFinite(v)) throw new Error("'" + s + "' is not a time in seconds");
      if (v < t0 - 1e-9 || v > t1 + 1e-9)
        throw new Error(s + ' s is outside the run (' + t0 + ' .. ' + t1 + ' s)');
      out.push(v);
    }
    if (out.length === 0) throw new Error('give the snapshot times, e.g. 0, 0.5, 1');
    return out;
  }
  function snapshotStrip(list) {
    const keep = t;
    const w = renderer.domElement.width, h = renderer.domElement.height;
    const label = Math.round(28 * (renderer.getPixelRatio ? renderer.getPixelRatio() : 1));
    const strip = document.createElement('canvas');
    strip.width = w * list.length;
    strip.height = h + label;
    const ctx = strip.getContext('2d');
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, strip.width, strip.height);
    ctx.font = Math.round(0.6 * label) + 'px sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    list.forEach((s, i) => {
      applyTime(s);
      render();
      ctx.drawImage(renderer.domElement, i * w, 0);
      ctx.fillStyle = '#222222';
      ctx.fillText('t = ' + s.toFixed(2) + ' s', i * w + w / 2, h + label / 2);
      if (i > 0) ctx.fillRect(i * w, 0, 1, h);
    });
    applyTime(keep);
    render();
    return strip;
  }
  $('export').addEventListener('click', () => {
    let list;
    try {
      list = parseTimes($('snapshot-times').value);
    } catch (e) {
      $('status').textContent = e.message;
      return;
    }
    setPlaying(false);
    const strip = snapshotStrip(list);
    strip.toBlob((blob) => {
      const a = document.createElement('a');
      a.href = URL.createObjectURL(blob);
      a.download = (data.title || 'ocelot') + '_snapshots.png';
      document.body.appendChild(a);
      a.click();
      a.remove();
      $('status').textContent = 'exported ' + list.length + ' snapshots (' + strip.width + ' x ' + strip.height + ' px)';
    }, 'image/png');
  });

  // ---- loop ------------------------------------------------------------------------------
  let last = performance.now();
  function frame(now) {
    const dt = Math.min(0.1, (now - last) / 1000);
    last = now;
    if (playing) {
      let s = t + dt * speed;
      if (s > t1) s = t0 + (s - t1);  // loop
      applyTime(s);
    }
    if (dirty) render();
    requestAnimationFrame(frame);
  }
  applyTime(t0);
  render();
  requestAnimationFrame(frame);

  // ---- test hook -------------------------------------------------------------------------
  const parts = { robot, ground, forces: forceGroup, contacts: contactGroup, markers: markerGroup };
  window.ocelotReplay = {
    ready: true,
    t0, t1,
    links: data.links.map((l) => l.name),
    time: () => t,
    setTime: (s) => { setPlaying(false); applyTime(s); render(); return t; },
    setVisible: (part, on) => { parts[part].visible = !!on; render(); },
    render: () => { render(); return renderCount; },
    renderCount: () => renderCount,
    // The camera as a test can use it without three.js: position, target, up, vertical field of
    // view [deg], and the canvas size in CSS pixels.
    camera: () => ({
      position: camera.position.toArray(), target: controls.target.toArray(),
      up: camera.up.toArray(), fov: camera.fov,
      width: view.clientWidth, height: view.clientHeight,
    }),
    // Looks from `position` at `target` (world, m); turns following off.
    setCamera: (position, target) => {
      $('follow').checked = false;
      followOffset = null;
      camera.position.set(position[0], position[1], position[2]);
      controls.target.set(target[0], target[1], target[2]);
      controls.update();
      render();
    },
    // A world point in canvas CSS pixels (x right, y down).
    project: (p) => {
      const v = new THREE.Vector3(p[0], p[1], p[2]).project(camera);
      return [(v.x + 1) / 2 * view.clientWidth, (1 - v.y) / 2 * view.clientHeight];
    },
    snapshotSize: (list) => { const s = snapshotStrip(list); return [s.width, s.height]; },
  };
  document.body.dataset.ready = 'true';
}

loadThree().then(main).catch((e) => fail('cannot start: ' + (e && e.message ? e.message : e)));
