const body = document.body;
const view = document.getElementById('view');
const data = JSON.parse(document.getElementById('tm-data').textContent);
function fail(message) {
  view.textContent = message;
  view.classList.add('error');
  body.dataset.state = 'error';
}
let THREE;
try {
  const text = atob(document.getElementById('tm-three').textContent.trim());
  const bytes = new Uint8Array(text.length);
  for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
  THREE = await import(URL.createObjectURL(new Blob([bytes], {type: 'text/javascript'})));
} catch (error) {
  fail('three.js did not load: ' + error);
  throw error;
}
let renderer;
try {
  renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
} catch (error) {
  fail('WebGL is not available in this browser: ' + (error.message || error));
  throw error;
}
renderer.setPixelRatio(window.devicePixelRatio || 1);
view.appendChild(renderer.domElement);

const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf4f6f8);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 500);
camera.up.set(0, 0, 1);
scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 2.2);
sun.position.set(4, -3, 8);
scene.add(sun);
const grid = new THREE.GridHelper(20, 40, 0x8a96a3, 0xd3dae1);
grid.rotation.x = Math.PI / 2;
scene.add(grid);

function geometryOf(shape) {
  if (shape.k === 'box') return new THREE.BoxGeometry(shape.s[0], shape.s[1], shape.s[2]);
  if (shape.k === 'sphere') return new THREE.SphereGeometry(shape.r, 24, 16);
  if (shape.k === 'cylinder') {
    const g = new THREE.CylinderGeometry(shape.r, shape.r, shape.l, 28);
    g.rotateX(Math.PI / 2);  // three's cylinders run along y, ours along z
    return g;
  }
  return null;  // meshes: the skeleton line stands for them
}
function place(object, p) {
  object.position.set(p[0], p[1], p[2]);
  object.quaternion.set(p[3], p[4], p[5], p[6]);
}
function solid(shapes, material) {
  const group = new THREE.Group();
  for (const shape of shapes) {
    const geometry = geometryOf(shape);
    if (!geometry) continue;
    const mesh = new THREE.Mesh(geometry, material);
    place(mesh, shape.o);
    group.add(mesh);
  }
  return group;
}

const linkColour = new THREE.Color(0xaab4bf);
const links = data.links.map((link, index) => {
  const material = new THREE.MeshStandardMaterial({color: linkColour, roughness: 0.6, metalness: 0.1});
  const group = solid(link.shapes, material);
  scene.add(group);
  return {group, material, index, chain: link.chain, parent: link.parent};
});
const bones = links.filter((l) => l.parent >= 0);
const bonePositions = new Float32Array(bones.length * 6);
const boneGeometry = new THREE.BufferGeometry();
boneGeometry.setAttribute('position', new THREE.BufferAttribute(bonePositions, 3));
scene.add(new THREE.LineSegments(boneGeometry, new THREE.LineBasicMaterial({color: 0x2f3b47})));

const objectColours = [0xc9a46b, 0x4f86c6, 0xd9644a, 0x8e6bb8, 0x5aa469, 0xe0b43c];
const objects = data.objects.map((object, i) => {
  const material = new THREE.MeshStandardMaterial({color: objectColours[i % objectColours.length], roughness: 0.7, metalness: 0.0});
  const group = solid([object.shape], material);
  scene.add(group);
  return {group, poses: object.poses};
});
const people = data.people.map((person) => {
  const group = new THREE.Group();
  const skin = new THREE.MeshStandardMaterial({color: 0x7a9e7e, roughness: 0.8});
  const torso = new THREE.Mesh(new THREE.CylinderGeometry(0.18, 0.18, 1, 24), skin);
  torso.rotation.x = Math.PI / 2;
  const head = new THREE.Mesh(new THREE.SphereGeometry(0.12, 24, 16), skin);
  group.add(torso, head);
  scene.add(group);
  return {group, torso, head, positions: person.positions};
});

// Which task holds each chain when: the bars of the timeline beside the view.
const svg = document.querySelector('#timeline svg');
const holds = {};
if (svg) {
  for (const run of svg.querySelectorAll('g.run')) {
    const bar = run.querySelector('rect.bar');
    const chain = run.dataset.chain;
    (holds[chain] = holds[chain] || []).push({
      start: +run.dataset.start, end: +run.dataset.end, colour: new THREE.Color(bar ? bar.getAttribute('fill') : '#4e79a7')});
  }
}
function holder(chain, t) {
  for (const h of holds[chain] || []) if (t >= h.start && t <= h.end) return h;
  return null;
}

const times = data.t, count = times.length, stride = 7 * data.links.length;
const t0 = times[0], t1 = times[count - 1];
function frameAt(t) {
  let lo = 0, hi = count - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (times[mid] <= t) lo = mid; else hi = mid - 1;
  }
  return lo;
}
function show(f) {
  const t = times[f], L = data.L, base = f * stride;
  links.forEach((link, i) => {
    place(link.group, L.slice(base + 7 * i, base + 7 * i + 7));
    const h = link.chain ? holder(link.chain, t) : null;
    link.material.color.copy(h ? h.colour : linkColour);
  });
  bones.forEach((link, j) => {
    const c = base + 7 * link.index, p = base + 7 * link.parent;
    for (let k = 0; k < 3; ++k) {
      bonePositions[6 * j + k] = L[p + k];
      bonePositions[6 * j + 3 + k] = L[c + k];
    }
  });
  boneGeometry.attributes.position.needsUpdate = true;
  boneGeometry.computeBoundingSphere();
  for (const o of objects) {
    const p = o.poses[f];
    o.group.visible = !!p;
    if (p) place(o.group, p);
  }
  for (const person of people) {
    const p = person.positions[f];
    person.group.visible = !!p;
    if (!p) continue;
    const height = Math.max(0.3, p[2] - 0.12);
    person.torso.scale.set(1, height, 1);
    person.torso.position.set(p[0], p[1], height / 2);
    person.head.position.set(p[0], p[1], p[2]);
  }
  cursor(t);
  clock.textContent = (t - t0).toFixed(2) + ' / ' + (t1 - t0).toFixed(2) + ' s';
  scrub.value = f;
}

// The timeline's cursor; a click there jumps to that time.
let line = null, axis = null;
if (svg && svg.dataset.timeLo !== undefined) {
  axis = {lo: +svg.dataset.timeLo, hi: +svg.dataset.timeHi, left: +svg.dataset.plotLeft, width: +svg.dataset.plotWidth};
  line = document.createElementNS('http://www.w3.org/2000/svg', 'line');
  line.setAttribute('class', 'cursor');
  line.setAttribute('y1', svg.dataset.plotTop - 4);
  line.setAttribute('y2', +svg.dataset.plotBottom + 4);
  line.setAttribute('stroke', '#d62728');
  line.setAttribute('stroke-width', '2');
  svg.appendChild(line);
  svg.addEventListener('click', (event) => {
    const point = new DOMPoint(event.clientX, event.clientY).matrixTransform(svg.getScreenCTM().inverse());
    seek(axis.lo + (point.x - axis.left) / axis.width * (axis.hi - axis.lo));
  });
}
function cursor(t) {
  if (!line) return;
  const x = axis.left + (t - axis.lo) / (axis.hi - axis.lo) * axis.width;
  line.setAttribute('x1', x);
  line.setAttribute('x2', x);
}

// The camera looks at the middle of everything the run visits (every link, object and person, in
// every frame), from far enough to see all of it; drag to orbit, wheel to zoom.
const box = new THREE.Box3(), point = new THREE.Vector3();
for (let i = 0; i < data.L.length; i += 7) box.expandByPoint(point.set(data.L[i], data.L[i + 1], data.L[i + 2]));
for (const o of data.objects) for (const p of o.poses) if (p) box.expandByPoint(point.set(p[0], p[1], p[2]));
for (const person of data.people) for (const p of person.positions) if (p) box.expandByPoint(point.set(p[0], p[1], p[2]));
box.expandByPoint(point.set(box.min.x, box.min.y, 0));
box.expandByScalar(0.15);
const target = box.getCenter(new THREE.Vector3());
const radius = Math.max(0.5, box.getSize(new THREE.Vector3()).length() / 2);
let distance = 0;
let azimuth = -0.75, elevation = 0.35;
function aim() {
  camera.position.set(target.x + distance * Math.cos(elevation) * Math.cos(azimuth),
                      target.y + distance * Math.cos(elevation) * Math.sin(azimuth),
                      target.z + distance * Math.sin(elevation));
  camera.lookAt(target);
}
let drag = null;
renderer.domElement.addEventListener('pointerdown', (e) => { drag = {x: e.clientX, y: e.clientY}; });
window.addEventListener('pointerup', () => { drag = null; });
window.addEventListener('pointermove', (e) => {
  if (!drag) return;
  azimuth -= (e.clientX - drag.x) * 0.008;
  elevation = Math.min(1.5, Math.max(-0.2, elevation + (e.clientY - drag.y) * 0.008));
  drag = {x: e.clientX, y: e.clientY};
  draw();
});
renderer.domElement.addEventListener('wheel', (e) => {
  e.preventDefault();
  distance = Math.min(100, Math.max(0.3, distance * Math.exp(e.deltaY * 0.001)));
  draw();
}, {passive: false});

const play = document.getElementById('play'), scrub = document.getElementById('scrub');
const speed = document.getElementById('speed'), clock = document.getElementById('clock');
scrub.max = count - 1;
let frame = 0, playing = false, started = 0, from = t0;
function seek(t) {
  frame = frameAt(Math.min(t1, Math.max(t0, t)));
  from = times[frame];
  started = performance.now();
  draw();
}
function resize() {
  const w = Math.max(1, view.clientWidth), h = Math.max(1, view.clientHeight);
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = w + 'px';
  renderer.domElement.style.height = h + 'px';
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
  if (!distance) {  // the narrower of the two fields of view holds the whole scene
    const half = Math.min(camera.fov / 2, THREE.MathUtils.radToDeg(Math.atan(Math.tan(THREE.MathUtils.degToRad(camera.fov / 2)) * camera.aspect)));
    distance = radius / Math.sin(THREE.MathUtils.degToRad(half));
  }
}
function draw() {
  show(frame);
  aim();
  renderer.render(scene, camera);
}
function setPlaying(on) {
  playing = on;
  play.textContent = on ? 'pause' : 'play';
  from = times[frame];
  started = performance.now();
  if (on) requestAnimationFrame(tick);
}
function tick(now) {
  if (!playing) return;
  let t = from + (now - started) / 1000 * +speed.value;
  if (t > t1) { t = t0; from = t0; started = now; }
  frame = frameAt(t);
  draw();
  requestAnimationFrame(tick);
}
play.addEventListener('click', () => setPlaying(!playing));
speed.addEventListener('change', () => { from = times[frame]; started = performance.now(); });
scrub.addEventListener('input', () => { frame = +scrub.value; from = times[frame]; started = performance.now(); draw(); });
window.addEventListener('resize', () => { resize(); draw(); });

const hash = new URLSearchParams(location.hash.slice(1));
if (hash.has('t')) frame = frameAt(t0 + +hash.get('t'));
else if (hash.has('f')) frame = frameAt(t0 + +hash.get('f') * (t1 - t0));
resize();
draw();
body.dataset.state = 'ready';
if (hash.has('play') || !(hash.has('t') || hash.has('f'))) setPlaying(true);
