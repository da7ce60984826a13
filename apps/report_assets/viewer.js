// The report's 3D view: the personalised model (from its URDF, through
// urdf-loader) drawn with simple geometry, since the URDF has no visuals:
// a bone from each link's origin to each child joint, a ball at each segment's
// centre of mass (volume proportional to mass), the joint centres and the
// markers. Rotate with the left mouse button, zoom with the wheel, pan with
// the right button. With a motion trial it plays the inverse kinematics: the
// model moves through the fitted poses, its markers (red) with it, beside the
// measured markers (green); play/pause and a scrub bar pick the frame.
// Needs window.BodytwinThree (three-urdf.min.js) and the JSON data block
// #bodytwin-data ({"urdf": text, "model": model.json, "motion": playback or
// null, see apps/pipeline/motion_outputs.hpp}).
// Status for tests and readers: <body data-view3d="rendered|unavailable|error">,
// data-view3d-pixels (how many canvas pixels differ from the background),
// data-view3d-fits ("yes" when the whole model is inside the first view) and,
// with a motion, data-view3d-frames and data-view3d-frame-rms-mm (the RMS
// distance between model and measured markers as drawn in the first frame).
(function () {
  'use strict';
  const T = window.BodytwinThree;
  const host = document.getElementById('view3d');
  if (!host) return;
  const status = (s, detail) => {
    document.body.dataset.view3d = s;
    const p = document.getElementById('view3d-status');
    if (p) p.textContent = detail;
  };
  const data = JSON.parse(document.getElementById('bodytwin-data').textContent);
  if (!data.urdf || !data.model) { status('unavailable', 'No model in this report.'); return; }

  let renderer;
  try {
    renderer = new T.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    status('unavailable', '3D view unavailable: this browser has no WebGL (' + e.message + ').');
    return;
  }
  const W = host.clientWidth || 800, H = 560;
  renderer.setPixelRatio(1);
  renderer.setSize(W, H);
  host.appendChild(renderer.domElement);

  const background = 0xf4f6f8;
  const scene = new T.Scene();
  scene.background = new T.Color(background);
  scene.add(new T.AmbientLight(0xffffff, 0.6));
  const sun = new T.DirectionalLight(0xffffff, 1.6);
  sun.position.set(2, 4, 3);
  scene.add(sun);
  // URDF is z-up; three.js is y-up: one rotation about x for the whole model.
  const world = new T.Group();
  world.rotation.x = -Math.PI / 2;
  scene.add(world);

  const loader = new T.URDFLoader();
  loader.parseVisual = false;
  loader.parseCollision = false;
  const robot = loader.parse(data.urdf);
  world.add(robot);

  const boneMat = new T.MeshStandardMaterial({ color: 0x8a9bb0, roughness: 0.6 });
  const massMat = new T.MeshStandardMaterial({ color: 0x4f79a8, roughness: 0.5, transparent: true, opacity: 0.55 });
  const jointMat = new T.MeshStandardMaterial({ color: 0xe3a21a, roughness: 0.4 });
  const markerMat = new T.MeshStandardMaterial({ color: 0xd1495b, roughness: 0.4 });
  const up = new T.Vector3(0, 1, 0);
  let meshes = 0;
  const add = (parent, mesh) => { parent.add(mesh); meshes++; return mesh; };

  // Bones: a thin cylinder from each (non-marker) link's origin to each child joint.
  for (const name of Object.keys(robot.joints)) {
    const joint = robot.joints[name];
    if (name.startsWith('marker_') || !joint.parent) continue;
    const d = joint.position.clone();
    const len = d.length();
    if (len < 0.01) continue;
    const bone = new T.Mesh(new T.CylinderGeometry(0.012, 0.012, len, 10), boneMat);
    bone.position.copy(d.clone().multiplyScalar(0.5));
    bone.quaternion.setFromUnitVectors(up, d.clone().normalize());
    add(joint.parent, bone);
  }
  // Segment masses: a ball at the COM (radius of a sphere of 1000 kg/m^3 of that mass).
  for (const seg of data.model.segments) {
    const link = robot.links[seg.link];
    if (!link || !(seg.mass_kg > 0)) continue;
    const r = Math.cbrt((3 * seg.mass_kg / 1000) / (4 * Math.PI)) * 0.6;
    const ball = new T.Mesh(new T.SphereGeometry(r, 20, 14), massMat);
    ball.position.set(seg.com_m[0], seg.com_m[1], seg.com_m[2]);
    add(link, ball);
  }
  // Joint centres and markers at q = 0, world frame (model.json).
  for (const jc of data.model.joint_centres) {
    const s = new T.Mesh(new T.SphereGeometry(0.018, 16, 12), jointMat);
    s.position.set(jc.world_m[0], jc.world_m[1], jc.world_m[2]);
    add(world, s);
  }
  // Model markers ride on their links (marker_<NAME>), so they follow the motion.
  const modelMarker = {};
  for (const mk of data.model.markers) {
    const s = new T.Mesh(new T.SphereGeometry(0.009, 12, 8), markerMat);
    const link = robot.links['marker_' + mk.name];
    if (link) add(link, s);
    else s.position.set(mk.world_m[0], mk.world_m[1], mk.world_m[2]), add(world, s);
    modelMarker[mk.name] = s;
  }
  const motion = data.motion && data.motion.time && data.motion.time.length ? data.motion : null;
  const player = motion ? makePlayer(motion) : null;

  scene.updateMatrixWorld(true);
  const box = new T.Box3().setFromObject(world);
  const centre = box.getCenter(new T.Vector3());
  const size = box.getSize(new T.Vector3());
  // Far enough that the sphere around the whole model (head to feet, arms
  // out) fits the narrower of the two fields of view with a 10 % margin, from
  // any direction the reader orbits to.
  const fovY = 35 * Math.PI / 180, fovX = 2 * Math.atan(Math.tan(fovY / 2) * W / H);
  const radius = Math.max(0.5 * size.length(), 0.25);
  const dist = 1.1 * radius / Math.sin(Math.min(fovX, fovY) / 2);
  const camera = new T.PerspectiveCamera(35, W / H, 0.01, 10 * dist);
  const view = new T.Vector3(0.55, 0.1, 0.85).normalize();
  camera.position.copy(centre).addScaledVector(view, dist);
  const controls = new T.OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.update();
  camera.updateMatrixWorld(true);
  // Whether every corner of the model's box projects inside the canvas.
  let fits = true;
  for (let c = 0; c < 8; c++) {
    const p = new T.Vector3(c & 1 ? box.max.x : box.min.x, c & 2 ? box.max.y : box.min.y,
      c & 4 ? box.max.z : box.min.z).project(camera);
    if (Math.abs(p.x) > 1 || Math.abs(p.y) > 1) fits = false;
  }
  document.body.dataset.view3dFits = fits ? 'yes' : 'no';
  const render = () => renderer.render(scene, camera);
  controls.addEventListener('change', render);
  render();

  // Pixels that differ from the background: lets a headless test see a drawing.
  const gl = renderer.getContext();
  const px = new Uint8Array(W * H * 4);
  gl.readPixels(0, 0, W, H, gl.RGBA, gl.UNSIGNED_BYTE, px);
  const bg = [(background >> 16) & 255, (background >> 8) & 255, background & 255];
  let drawn = 0;
  for (let i = 0; i < px.length; i += 4)
    if (Math.abs(px[i] - bg[0]) + Math.abs(px[i + 1] - bg[1]) + Math.abs(px[i + 2] - bg[2]) > 30) drawn++;
  document.body.dataset.view3dPixels = String(drawn);
  if (player) player.attach(render);
  status('rendered', (player ? 'Inverse kinematics of the first motion trial, ' + motion.time.length +
    ' frames: model markers red, measured markers green. ' : '') + meshes + ' shapes: ' + data.model.segments.length + ' segments, ' +
    data.model.joint_centres.length + ' joint centres (yellow), ' + data.model.markers.length +
    ' markers (red). Drag to rotate, wheel to zoom, right-drag to pan.');

  // The IK playback: poses the model at frame k (q in motion.dofs order,
  // joints named as the DoFs) and moves the measured markers there.
  function makePlayer(m) {
    for (const name of Object.keys(robot.joints)) robot.joints[name].ignoreLimits = true;
    const measuredMat = new T.MeshStandardMaterial({ color: 0x2a9d55, roughness: 0.4 });
    const measured = m.markers.map(() => add(world, new T.Mesh(new T.SphereGeometry(0.011, 12, 8), measuredMat)));
    const show = (k) => {
      m.dofs.forEach((dof, j) => robot.setJointValue(dof, m.q[k][j]));
      m.markers.forEach((name, i) => {
        const p = m.measured_m[k].slice(3 * i, 3 * i + 3);
        measured[i].visible = p.every((v) => v !== null);
        if (measured[i].visible) measured[i].position.set(p[0], p[1], p[2]);
      });
      scene.updateMatrixWorld(true);
    };
    // Model-to-measured marker distances as drawn: checks the pose mapping.
    const frameRms = () => {
      let sum = 0, n = 0;
      const a = new T.Vector3(), b = new T.Vector3();
      m.markers.forEach((name, i) => {
        const s = modelMarker[name];
        if (!s || !measured[i].visible) return;
        s.getWorldPosition(a);
        measured[i].getWorldPosition(b);
        sum += a.distanceToSquared(b);
        n++;
      });
      return n ? Math.sqrt(sum / n) : NaN;
    };
    show(0);
    return {
      attach(render) {
        document.body.dataset.view3dFrames = String(m.time.length);
        document.body.dataset.view3dFrameRmsMm = (frameRms() * 1000).toFixed(2);
        const bar = document.createElement('div');
        bar.className = 'player';
        bar.innerHTML = '<button type="button">play</button> <input type="range" min="0" value="0" ' +
          'style="width:60%"> <span></span>';
        host.appendChild(bar);
        const [button, slider, label] = [bar.children[0], bar.children[1], bar.children[2]];
        slider.max = String(m.time.length - 1);
        let timer = null;
        const go = (k) => {
          show(k);
          slider.value = String(k);
          label.textContent = 't = ' + m.time[k].toFixed(3) + ' s (frame ' + (k + 1) + ' of ' + m.time.length + ')';
          render();
        };
        const step = m.time.length > 1 ? 1000 * (m.time[m.time.length - 1] - m.time[0]) / (m.time.length - 1) : 40;
        slider.addEventListener('input', () => go(+slider.value));
        button.addEventListener('click', () => {
          if (timer) { clearInterval(timer); timer = null; button.textContent = 'play'; return; }
          button.textContent = 'pause';
          timer = setInterval(() => go((+slider.value + 1) % m.time.length), Math.max(step, 15));
        });
        go(0);
      }
    };
  }
})();
