// gaitgen's replay player (written for gaitgen; needs three.js r111 loaded before it).
// Builds the robot from the page's robot description (#gaitgen-replay-robot, exported from the
// world's RobotModel), and plays the frames of each .gaitgen-replay section. One WebGL renderer
// serves every replay on the page: it moves to the replay being watched.
(function () {
  'use strict';
  var robotElement = document.getElementById('gaitgen-replay-robot');
  var sections = Array.prototype.slice.call(document.querySelectorAll('.gaitgen-replay'));
  sections = sections.filter(function (s) { return s.querySelector('.replay-data'); });
  if (!robotElement || sections.length === 0) return;
  var robot = JSON.parse(robotElement.textContent);

  var COLOR = { body: 0x3b6ea8, link: 0xa7b1bb, foot: 0x505050, contact: 0xe8731a };
  var HEIGHT = 440;
  var renderer = null, scene = null, camera = null, body = null, trail = null;
  var turns = [], feet = [], footFrames = [], marks = [];
  var view = { azimuth: -2.3, elevation: 0.45, radius: 0.9 };
  var active = null, playing = false, lastStamp = null;

  function webglAvailable() {
    try {
      var c = document.createElement('canvas');
      return !!(window.WebGLRenderingContext && (c.getContext('webgl') || c.getContext('experimental-webgl')));
    } catch (e) {
      return false;
    }
  }

  // Ground lines every `cell` m over a square of side 2 * half, in the z = 0 plane, drawn in pieces
  // of `piece` m (SwiftShader, Chromium's software WebGL, drops lines that pass behind the camera).
  function grid(half, cell, piece) {
    var n = Math.round(half / cell), m = Math.round(half / piece), xyz = [];
    for (var i = -n; i <= n; ++i) {
      var a = i * cell;
      for (var k = -m; k < m; ++k) {
        var b = k * piece, c = b + piece;
        xyz.push(a, b, 0, a, c, 0, b, a, 0, c, a, 0);
      }
    }
    var g = new THREE.BufferGeometry();
    (g.setAttribute || g.addAttribute).call(g, 'position', new THREE.BufferAttribute(new Float32Array(xyz), 3));
    return new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: 0xb4b4ac }));
  }

  function quaternion(q) { return new THREE.Quaternion(q[0], q[1], q[2], q[3]); }

  function shapeMesh(s, material) {
    var g;
    if (s.type === 'box') g = new THREE.BoxBufferGeometry(s.size[0], s.size[1], s.size[2]);
    else if (s.type === 'sphere') g = new THREE.SphereBufferGeometry(s.size[0], 16, 12);
    else {
      g = new THREE.CylinderBufferGeometry(s.size[0], s.size[0], s.size[1], 20);
      g.rotateX(Math.PI / 2);  // three.js cylinders run along y, URDF cylinders along z
    }
    var m = new THREE.Mesh(g, material);
    m.position.set(s.p[0], s.p[1], s.p[2]);
    m.quaternion.copy(quaternion(s.q));
    return m;
  }

  // Link frames as a tree of groups: joint origin, then the joint's turn, then the child link.
  function buildRobot() {
    var groups = [];
    body = new THREE.Group();
    robot.links.forEach(function (link, k) {
      var g = body;
      if (k > 0) {
        var j = robot.joints[link.joint];
        var frame = new THREE.Group();
        frame.position.set(j.p[0], j.p[1], j.p[2]);
        frame.quaternion.copy(quaternion(j.q));
        groups[j.parent].add(frame);
        g = new THREE.Group();
        frame.add(g);
        if (j.trace >= 0) turns.push({ group: g, axis: new THREE.Vector3(j.axis[0], j.axis[1], j.axis[2]), column: j.trace });
      }
      groups[k] = g;
      var color = k === 0 ? COLOR.body : (link.foot >= 0 ? COLOR.foot : COLOR.link);
      var material = new THREE.MeshLambertMaterial({ color: color });
      if (link.foot >= 0) { feet[link.foot] = material; footFrames[link.foot] = g; }
      link.shapes.forEach(function (s) { g.add(shapeMesh(s, material)); });
    });
    scene.add(body);
  }

  function setup() {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setClearColor(0xf2f5f9);
    scene = new THREE.Scene();
    camera = new THREE.PerspectiveCamera(40, 2, 0.01, 200);
    camera.up.set(0, 0, 1);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x606060, 0.85));
    var sun = new THREE.DirectionalLight(0xffffff, 0.55);
    sun.position.set(1, -1.5, 3);
    scene.add(sun);
    var ground = new THREE.Mesh(new THREE.PlaneBufferGeometry(60, 60), new THREE.MeshLambertMaterial({ color: 0xcfcfc6 }));
    ground.position.z = -0.001;
    scene.add(ground);
    scene.add(grid(15, 0.1, 0.5));
    buildRobot();
    // A disc on the ground under each foot while it touches.
    var disc = new THREE.CircleBufferGeometry(0.022, 24);
    var mark = new THREE.MeshBasicMaterial({ color: COLOR.contact });
    for (var leg = 0; leg < footFrames.length; ++leg) {
      marks[leg] = new THREE.Mesh(disc, mark);
      scene.add(marks[leg]);
    }
    var canvas = renderer.domElement;
    var drag = null;
    canvas.addEventListener('pointerdown', function (e) {
      drag = { x: e.clientX, y: e.clientY };
      if (canvas.setPointerCapture) canvas.setPointerCapture(e.pointerId);
    });
    canvas.addEventListener('pointermove', function (e) {
      if (!drag) return;
      view.azimuth -= (e.clientX - drag.x) * 0.01;
      view.elevation = Math.min(1.5, Math.max(0.03, view.elevation + (e.clientY - drag.y) * 0.01));
      drag = { x: e.clientX, y: e.clientY };
      draw();
    });
    canvas.addEventListener('pointerup', function () { drag = null; });
    canvas.addEventListener('wheel', function (e) {
      e.preventDefault();
      view.radius = Math.min(20, Math.max(0.2, view.radius * Math.exp(e.deltaY * 0.001)));
      draw();
    }, { passive: false });
    window.addEventListener('resize', function () { if (active) { resize(); draw(); } });
  }

  // Frame data of one section, decoded once.
  function load(section) {
    if (section.replay) return section.replay;
    var d = JSON.parse(section.querySelector('.replay-data').textContent);
    var f = d.frames, s = d.scale;
    var r = {
      data: d, time: 0, duration: d.duration, n: f.t.length,
      t: f.t.map(function (v) { return v * s.time; }),
      p: f.p.map(function (v) { return v * s.position; }),
      o: f.r.map(function (v) { return v * s.angle; }),
      q: f.q.map(function (v) { return v * s.angle; }),
      c: f.c
    };
    section.replay = r;
    return r;
  }

  function lerp(a, b, u) { return a + (b - a) * u; }
  function lerpAngle(a, b, u) {
    var d = b - a;
    d -= 2 * Math.PI * Math.round(d / (2 * Math.PI));
    return a + d * u;
  }

  // Poses the robot at time `time` (s), interpolating between the two frames around it.
  function pose(r, time) {
    var t = r.t, lo = 0, hi = r.n - 1;
    if (time <= t[0]) hi = 0;
    else if (time >= t[hi]) lo = hi;
    else while (hi - lo > 1) { var mid = (lo + hi) >> 1; if (t[mid] <= time) lo = mid; else hi = mid; }
    var u = hi > lo ? (time - t[lo]) / (t[hi] - t[lo]) : 0;
    body.position.set(lerp(r.p[3 * lo], r.p[3 * hi], u), lerp(r.p[3 * lo + 1], r.p[3 * hi + 1], u), lerp(r.p[3 * lo + 2], r.p[3 * hi + 2], u));
    body.rotation.set(lerpAngle(r.o[3 * lo], r.o[3 * hi], u), lerpAngle(r.o[3 * lo + 1], r.o[3 * hi + 1], u),
                      lerpAngle(r.o[3 * lo + 2], r.o[3 * hi + 2], u), 'ZYX');
    turns.forEach(function (j) {
      j.group.quaternion.setFromAxisAngle(j.axis, lerp(r.q[18 * lo + j.column], r.q[18 * hi + j.column], u));
    });
    var contacts = r.c[u < 0.5 ? lo : hi];
    feet.forEach(function (m, leg) { m.color.setHex((contacts >> leg) & 1 ? COLOR.contact : COLOR.foot); });
    body.updateMatrixWorld(true);
    var at = new THREE.Vector3();
    marks.forEach(function (m, leg) {
      footFrames[leg].getWorldPosition(at);
      m.position.set(at.x, at.y, 0.0015);
      m.visible = ((contacts >> leg) & 1) === 1;
    });
    return contacts;
  }

  function resize() {
    var w = Math.max(200, active.querySelector('.replay-view').clientWidth);
    renderer.setSize(w, HEIGHT);
    camera.aspect = w / HEIGHT;
    camera.updateProjectionMatrix();
  }

  function draw() {
    if (!active) return;
    var r = active.replay;
    var contacts = pose(r, r.time);
    var target = body.position;
    var ce = Math.cos(view.elevation);
    camera.position.set(target.x + view.radius * ce * Math.cos(view.azimuth), target.y + view.radius * ce * Math.sin(view.azimuth),
                        target.z + view.radius * Math.sin(view.elevation));
    camera.lookAt(target);
    renderer.render(scene, camera);
    active.querySelector('.replay-time').textContent = 't = ' + r.time.toFixed(2) + ' s of ' + r.duration.toFixed(2) + ' s';
    active.querySelector('.replay-scrub').value = r.time;
    var marks = active.querySelectorAll('.replay-feet span');
    for (var i = 0; i < marks.length; ++i) marks[i].className = (contacts >> i) & 1 ? 'on' : '';
  }

  // The body's path on the ground, for the replay being watched.
  function showTrail(r) {
    if (trail) { scene.remove(trail); trail.geometry.dispose(); }
    var xyz = new Float32Array(3 * r.n);
    for (var i = 0; i < r.n; ++i) { xyz[3 * i] = r.p[3 * i]; xyz[3 * i + 1] = r.p[3 * i + 1]; xyz[3 * i + 2] = 0.002; }
    var g = new THREE.BufferGeometry();
    (g.setAttribute || g.addAttribute).call(g, 'position', new THREE.BufferAttribute(xyz, 3));
    trail = new THREE.Line(g, new THREE.LineBasicMaterial({ color: 0x3b6ea8 }));
    scene.add(trail);
  }

  function activate(section) {
    if (active === section) return;
    pause();
    if (!renderer) setup();
    if (active) {
      var old = active.querySelector('.replay-view');
      old.removeChild(renderer.domElement);
      old.querySelector('.replay-show').style.display = '';
    }
    active = section;
    var r = load(section);
    var holder = section.querySelector('.replay-view');
    holder.querySelector('.replay-show').style.display = 'none';
    holder.appendChild(renderer.domElement);
    showTrail(r);
    resize();
    draw();
  }

  function setTime(section, time) {
    var r = load(section);
    r.time = Math.min(r.duration, Math.max(0, time));
    if (section === active) draw();
  }

  function tick(stamp) {
    if (!playing) return;
    var r = active.replay;
    var speed = parseFloat(active.querySelector('.replay-speed').value) || 1;
    setTime(active, r.time + Math.min(0.25, Math.max(0, stamp - lastStamp) / 1000) * speed);
    lastStamp = stamp;
    if (r.time >= r.duration) pause();
    else requestAnimationFrame(tick);
  }

  function play(section) {
    activate(section);
    var r = section.replay;
    if (r.time >= r.duration) setTime(section, 0);
    playing = true;
    lastStamp = performance.now();  // the first frame already advances by the time since Play
    section.querySelector('.replay-play').textContent = 'Pause';
    requestAnimationFrame(tick);
  }

  function pause() {
    playing = false;
    if (active) active.querySelector('.replay-play').textContent = 'Play';
  }

  function wire(section) {
    var d = load(section).data;
    var feetBox = section.querySelector('.replay-feet');
    for (var leg = 1; leg <= 6; ++leg) {
      var s = document.createElement('span');
      s.textContent = String(leg);
      feetBox.appendChild(s);
    }
    var marks = section.querySelector('.replay-marks'), list = section.querySelector('.replay-events');
    d.events.forEach(function (e) {
      var seek = function () { activate(section); setTime(section, e.t - 1); };
      var m = document.createElement('button');
      m.type = 'button';
      m.className = 'replay-mark';
      m.title = e.t + ' s: ' + e.label;
      m.style.left = (d.duration > 0 ? 100 * Math.min(1, e.t / d.duration) : 0) + '%';
      m.addEventListener('click', seek);
      marks.appendChild(m);
      var item = document.createElement('li'), b = document.createElement('button');
      b.type = 'button';
      b.textContent = e.t + ' s';
      b.addEventListener('click', seek);
      item.appendChild(b);
      item.appendChild(document.createTextNode(' ' + e.label));
      list.appendChild(item);
    });
    section.querySelector('.replay-show').addEventListener('click', function () { activate(section); });
    section.querySelector('.replay-play').addEventListener('click', function () {
      if (playing && active === section) pause();
      else play(section);
    });
    section.querySelector('.replay-scrub').addEventListener('input', function (e) {
      activate(section);
      setTime(section, parseFloat(e.target.value));
    });
  }

  if (!webglAvailable()) {
    sections.forEach(function (s) {
      s.querySelector('.replay-view').textContent = 'This browser cannot draw WebGL, so the 3D replay cannot be shown.';
    });
    return;
  }
  sections.forEach(wire);
  activate(sections[0]);
})();
