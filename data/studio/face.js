// The face in three.js (Debian's libjs-three, r111): the rig's mesh with its materials'
// colours, the muscle overlay, and the posing path. A pose is either deformed on the server
// (positions back as Float32) or blended here from the rig's per-parameter morph targets; both
// are coalesced: one request in flight, the newest pose waits, the ones between are dropped.
import * as THREE from '/three/build/three.module.js';
import {OrbitControls} from '/three/examples/jsm/controls/OrbitControls.js';
import {GLTFLoader} from '/three/examples/jsm/loaders/GLTFLoader.js';
import {Latest, deform, getBinary, postJson, reportError} from '/api.js';

export class FaceView {
  constructor(canvas, info, rest, indices, colors, muscles) {
    this.info = info;
    this.rest = rest;
    this.renderer = new THREE.WebGLRenderer({canvas, antialias: true, preserveDrawingBuffer: true});
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x2a2e36);
    this.geometry = new THREE.BufferGeometry();
    this.position = new THREE.BufferAttribute(rest.slice(), 3);
    this.position.setUsage(THREE.DynamicDrawUsage);
    this.geometry.setAttribute('position', this.position);
    this.geometry.setIndex(new THREE.BufferAttribute(indices, 1));
    // The renderer's paint per vertex (looks, eyes, brows, lips), sRGB bytes.
    this.geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3, true));
    const materials = info.mesh.materials.map((m) => {
      const material = new THREE.MeshPhongMaterial({
        vertexColors: THREE.VertexColors,
        specular: new THREE.Color(m.specular, m.specular, m.specular),
        shininess: m.shininess, side: THREE.DoubleSide});
      if (m.alpha < 1) { material.transparent = true; material.opacity = m.alpha; material.depthWrite = false; }
      if (m.alpha <= 0) material.visible = false;
      return material;
    });
    for (const g of info.mesh.groups) this.geometry.addGroup(g.start, g.count, g.material);
    this.geometry.computeVertexNormals();
    this.geometry.computeBoundingBox();
    this.mesh = new THREE.Mesh(this.geometry, materials);
    this.scene.add(this.mesh);

    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x444455, 0.55));
    const key = new THREE.DirectionalLight(0xffffff, 0.75);
    key.position.set(0.6, 0.8, 1);
    this.scene.add(key);
    const rim = new THREE.DirectionalLight(0x99aaff, 0.25);
    rim.position.set(-1, 0.3, -0.6);
    this.scene.add(rim);

    // Framed on the face: the landmarks' box when the mesh is a whole head with shoulders.
    const box = this.geometry.boundingBox;
    const size = new THREE.Vector3(); box.getSize(size);
    const centre = new THREE.Vector3(); box.getCenter(centre);
    centre.y += size.y * 0.12;
    const span = Math.max(size.x, size.y) * 0.62;
    this.camera = new THREE.PerspectiveCamera(30, 1, span * 0.05, span * 40);
    this.camera.position.set(centre.x, centre.y, box.max.z + span * 2.4);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.target.copy(centre);
    this.controls.update();
    this.controls.addEventListener('change', () => { this.dirty = true; });

    this.overlay = this.makeOverlay(muscles);
    this.overlay.visible = false;
    this.scene.add(this.overlay);

    // The posing path and its measurements.
    this.mode = 'server';
    this.poses = new Latest((pose) => this.apply(pose));
    this.stats = {updates: 0, window: [], deformMs: 0, roundTripMs: 0, applyMs: 0, mode: 'server'};
    this.morphs = null;
    this.onUpdate = () => {};
    this.resize();
    window.addEventListener('resize', () => this.resize());
    // Drawn only when something changed: a software GL (no GPU) spends whole frames on a draw.
    this.dirty = true;
    this.frames = 0;
    const loop = () => {
      if (this.dirty && !this.paused) {
        this.dirty = false;
        const start = performance.now();
        this.renderer.render(this.scene, this.camera);
        this.stats.drawMs = performance.now() - start;
        this.frames += 1;
      }
      requestAnimationFrame(loop);
    };
    requestAnimationFrame(loop);
  }

  resize() {
    const canvas = this.renderer.domElement;
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (w === 0 || h === 0) return;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  makeOverlay(muscles) {
    const points = [];
    const colours = [];
    this.muscleRanges = [];
    for (const m of muscles) {
      const first = points.length / 3;
      for (const v of m.segments) points.push(v);
      this.muscleRanges.push([first, points.length / 3]);
      for (let i = first; i < points.length / 3; ++i) colours.push(0.9, 0.3, 0.25);
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(points), 3));
    this.overlayColour = new THREE.BufferAttribute(new Float32Array(colours), 3);
    geometry.setAttribute('color', this.overlayColour);
    const material = new THREE.LineBasicMaterial({vertexColors: THREE.VertexColors, depthTest: false,
                                                  transparent: true, opacity: 0.9});
    const lines = new THREE.LineSegments(geometry, material);
    lines.renderOrder = 10;
    return lines;
  }

  // Muscle lines brighten with their contraction (values: every parameter; muscles come first).
  showActivation(values) {
    if (!values) return;
    this.muscleRanges.forEach(([a, b], m) => {
      const k = Math.min(1, Math.abs(values[m] || 0));
      for (let i = a; i < b; ++i) this.overlayColour.setXYZ(i, 0.55 + 0.45 * k, 0.25 + 0.7 * k, 0.25);
    });
    this.overlayColour.needsUpdate = true;
    this.dirty = true;
  }

  showOverlay(on) { this.overlay.visible = on; this.dirty = true; }

  // A GLB of the project (a reconstructed head) in place of the rig's face, its files (the
  // texture beside it) fetched from the project too.
  async showGlb(path) {
    const folder = path.includes('/') ? path.slice(0, path.lastIndexOf('/') + 1) : '';
    const manager = new THREE.LoadingManager();
    manager.setURLModifier((url) => (url.startsWith('/api/') || url.startsWith('blob:') || url.startsWith('data:') ? url
        : '/api/file?path=' + encodeURIComponent(folder + url.replace(/^.*\//, ''))));
    const gltf = await new Promise((resolve, reject) =>
      new GLTFLoader(manager).load('/api/file?path=' + encodeURIComponent(path), resolve, undefined, reject));
    if (this.other) this.scene.remove(this.other);
    this.other = gltf.scene;
    // glTF is in metres and the rig's head in its own units (centimetres): shown at the rig's
    // size and place, so the camera frames it as it frames the face.
    const fitted = new THREE.Box3().setFromObject(this.other);
    const size = new THREE.Vector3(); fitted.getSize(size);
    const target = new THREE.Vector3(); this.geometry.boundingBox.getSize(target);
    if (size.y > 0) this.other.scale.setScalar(target.y / size.y);
    const placed = new THREE.Box3().setFromObject(this.other);
    const from = new THREE.Vector3(); placed.getCenter(from);
    const to = new THREE.Vector3(); this.geometry.boundingBox.getCenter(to);
    this.other.position.add(to.sub(from));
    this.scene.add(this.other);
    this.mesh.visible = false;
    this.overlay.visible = false;
    this.dirty = true;
  }
  showRig() {
    if (this.other) this.scene.remove(this.other);
    this.other = null;
    this.mesh.visible = true;
    this.dirty = true;
  }

  // Where a vertex of the posed face is on the canvas, in [0, 1] from the top left.
  screenPoint(vertex) {
    const a = this.position.array;
    const p = new THREE.Vector3(a[3 * vertex], a[3 * vertex + 1], a[3 * vertex + 2]).project(this.camera);
    return {x: (p.x + 1) / 2, y: (1 - p.y) / 2};
  }

  setPositions(positions) {
    const start = performance.now();
    this.position.array.set(positions);
    this.position.needsUpdate = true;
    this.geometry.computeVertexNormals();
    this.stats.applyMs = performance.now() - start;
    this.dirty = true;
  }

  // A new rest head (the same topology: the buffers stay) and its muscles: the morph targets,
  // when they are the posing path, are fetched again first (the server computes them for the
  // new rig), so that rest and targets always belong to one head; the caller poses again.
  async setRest(rest, muscles) {
    const morphs = this.mode === 'morph' ? parseMorphs(await getBinary('/api/morphs'), this.info.params) : null;
    this.rest = rest;
    this.morphs = morphs;
    // The muscle overlay, drawn on the new head's muscles.
    const visible = this.overlay.visible;
    this.scene.remove(this.overlay);
    this.overlay.geometry.dispose();
    this.overlay = this.makeOverlay(muscles);
    this.overlay.visible = visible;
    this.scene.add(this.overlay);
    this.dirty = true;
  }

  async setMode(mode) {
    if (mode === 'morph' && !this.morphs) this.morphs = parseMorphs(await getBinary('/api/morphs'), this.info.params);
    this.mode = mode;
    this.stats.mode = mode;
  }

  // Poses the face: `pose` is an expression (JSON) or every parameter's value (Float32Array).
  // One pose in flight at a time; the newest waits (Latest).
  submit(pose) { this.poses.submit(pose); }
  // For the tests: a pose in flight, or one waiting.
  get inFlight() { return this.poses.inFlight; }
  get pending() { return this.poses.pending; }

  async apply(pose) {
    const start = performance.now();
    try {
      if (this.mode === 'server') {
        const {positions, ms} = await deform(pose);
        this.stats.deformMs = ms;
        this.setPositions(positions);
        // The overlay shows each muscle's contraction: an expression's values come from the
        // server (a small reply) only while the overlay is on.
        if (this.overlay.visible) {
          this.showActivation(pose instanceof Float32Array ? pose : (await postJson('/api/expression', pose)).values);
        }
      } else {
        const values = pose instanceof Float32Array ? pose
            : Float32Array.from((await postJson('/api/expression', pose)).values);
        this.blendMorphs(values);
        if (this.overlay.visible) this.showActivation(values);
      }
      this.stats.roundTripMs = performance.now() - start;
      this.countUpdate();
    } catch (error) {
      reportError(error);
    }
  }

  blendMorphs(values) {
    const start = performance.now();
    const out = this.position.array;
    out.set(this.rest);
    const params = this.info.params;
    for (let p = 0; p < params.length; ++p) {
      const v = values[p];
      if (v === 0) continue;
      const target = v > 0 ? this.morphs[p].max : this.morphs[p].min;
      const scale = v > 0 ? v / params[p].max : v / params[p].min;
      if (!target || !isFinite(scale)) continue;
      const {vertices, offsets} = target;
      for (let i = 0; i < vertices.length; ++i) {
        const o = vertices[i] * 3;
        out[o] += scale * offsets[3 * i];
        out[o + 1] += scale * offsets[3 * i + 1];
        out[o + 2] += scale * offsets[3 * i + 2];
      }
    }
    this.position.needsUpdate = true;
    this.geometry.computeVertexNormals();
    this.stats.applyMs = performance.now() - start;
    this.dirty = true;
  }

  countUpdate() {
    const now = performance.now();
    this.stats.updates += 1;
    this.stats.window.push(now);
    while (this.stats.window.length && this.stats.window[0] < now - 1000) this.stats.window.shift();
    this.onUpdate(this.stats);
  }

  updatesPerSecond() {
    const now = performance.now();
    return this.stats.window.filter((t) => t >= now - 1000).length;
  }
}

// /api/morphs: per parameter, at its max then its min: count, vertex indices, offsets.
function parseMorphs(buffer, params) {
  const view = new DataView(buffer);
  let at = 0;
  const morphs = [];
  const read = () => {
    const count = view.getUint32(at, true); at += 4;
    const vertices = new Uint32Array(buffer, at, count); at += 4 * count;
    const offsets = new Float32Array(buffer, at, 3 * count); at += 12 * count;
    return count ? {vertices, offsets} : null;
  };
  for (let p = 0; p < params.length; ++p) morphs.push({max: read(), min: read()});
  return morphs;
}
