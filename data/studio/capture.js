// The Capture panel: a capture project (docs/formats.md, "Capture projects") edited on the
// page: photos uploaded into the project, the named points clicked on each photo (zoom, drag to
// correct), calibrated on the server (SolveCapture: each reference point's residual shown) and
// reconstructed (ReconstructHead: the personal head and its texture, shown in the view).
import {ApiError, getJson, postJson, reportError, say as tell} from '/api.js';

const $ = (id) => document.getElementById(id);

export class CapturePanel {
  constructor(info, face) {
    this.info = info;
    this.face = face;
    this.doc = {facies_capture: 1, reference_points: {}, photos: []};
    this.current = -1;
    this.image = null;
    this.view = {scale: 1, x: 0, y: 0};
    this.residuals = {};  // photo name -> point -> px
    this.canvas = $('photo');
    const names = $('cap-names');
    for (const l of info.mesh.landmarks) names.appendChild(new Option(l.name));
    $('cap-upload').addEventListener('change', (e) => this.upload([...e.target.files]));
    $('cap-save').addEventListener('click', () => this.save(false));
    $('cap-open').addEventListener('click', () => this.open());
    $('cap-remove').addEventListener('click', () => this.removePoint());
    $('cap-calibrate').addEventListener('click', () => this.calibrate());
    $('cap-reconstruct').addEventListener('click', () => this.reconstruct(false));
    $('cap-back').addEventListener('click', () => { this.face.showRig(); $('cap-back').classList.add('hidden'); });
    $('cap-refs').addEventListener('change', () => this.readRefs());
    this.canvas.addEventListener('mousedown', (e) => this.mouseDown(e));
    window.addEventListener('mousemove', (e) => this.mouseMove(e));
    window.addEventListener('mouseup', () => { this.drag = null; });
    this.canvas.addEventListener('wheel', (e) => this.wheel(e), {passive: false});
    window.addEventListener('resize', () => this.draw());
  }

  folder() { const p = $('cap-path').value; return p.includes('/') ? p.slice(0, p.lastIndexOf('/') + 1) : ''; }

  // Shown while the panel is: the photo in place of the 3D view.
  setActive(active) {
    if (this.active && !active) { this.face.showRig(); $('cap-back').classList.add('hidden'); }
    this.active = active;
    this.canvas.classList.toggle('hidden', !active || this.current < 0);
    this.draw();
  }

  readRefs() {
    try {
      const refs = JSON.parse($('cap-refs').value || '{}');
      for (const [name, x] of Object.entries(refs)) {
        if (!Array.isArray(x) || x.length !== 3 || !x.every(Number.isFinite)) throw new Error(`${name}: expected [x, y, z]`);
      }
      this.doc.reference_points = refs;
      const names = $('cap-names');
      for (const n of Object.keys(refs)) if (![...names.options].some((o) => o.value === n)) names.prepend(new Option(n));
      return true;
    } catch (error) {
      tell(`reference points: ${error.message}`, true);
      return false;
    }
  }

  async upload(files) {
    for (const file of files) {
      const path = this.folder() + file.name;
      let response = await fetch('/api/file?path=' + encodeURIComponent(path), {method: 'PUT', body: file});
      if (response.status === 409 && window.confirm(`${path} exists. Replace it?`)) {
        response = await fetch('/api/file?path=' + encodeURIComponent(path) + '&overwrite=1', {method: 'PUT', body: file});
      }
      if (!response.ok && response.status !== 409) {
        reportError(new ApiError(response.status, (await response.json()).error));
        continue;
      }
      const name = file.name.replace(/\.[^.]+$/, '');
      if (!this.doc.photos.some((p) => p.image === file.name)) this.doc.photos.push({name, image: file.name, points: {}});
    }
    this.listPhotos();
    if (this.current < 0 && this.doc.photos.length) this.select(0);
  }

  listPhotos() {
    const list = $('cap-photos');
    list.innerHTML = '';
    this.doc.photos.forEach((p, i) => {
      const li = document.createElement('li');
      const n = Object.keys(p.points || {}).length;
      li.textContent = `${p.name} (${n} point${n === 1 ? '' : 's'})`;
      li.classList.toggle('active', i === this.current);
      li.addEventListener('click', () => this.select(i));
      list.appendChild(li);
    });
  }

  async select(i) {
    this.current = i;
    this.listPhotos();
    const photo = this.doc.photos[i];
    const image = new Image();
    image.src = '/api/file?path=' + encodeURIComponent(this.folder() + photo.image);
    try { await image.decode(); } catch (e) { tell(`${photo.image}: cannot show the photo`, true); return; }
    this.image = image;
    this.setActive(this.active);  // shown first: the fit needs the canvas's size
    this.fit();
    this.draw();
  }

  fit() {
    if (!this.image) return;
    const w = this.canvas.clientWidth || 1, h = this.canvas.clientHeight || 1;
    this.view.scale = Math.min(w / this.image.width, h / this.image.height);
    this.view.x = (w - this.image.width * this.view.scale) / 2;
    this.view.y = (h - this.image.height * this.view.scale) / 2;
  }
  toPixel(e) {
    const r = this.canvas.getBoundingClientRect();
    return [(e.clientX - r.left - this.view.x) / this.view.scale, (e.clientY - r.top - this.view.y) / this.view.scale];
  }
  toScreen([px, py]) { return [this.view.x + px * this.view.scale, this.view.y + py * this.view.scale]; }

  mouseDown(e) {
    if (this.current < 0) return;
    const photo = this.doc.photos[this.current];
    const r = this.canvas.getBoundingClientRect();
    if (e.shiftKey || e.button !== 0) { this.drag = {pan: true, x: e.clientX, y: e.clientY}; return; }
    for (const [name, p] of Object.entries(photo.points)) {
      const [sx, sy] = this.toScreen(p);
      if (Math.hypot(sx - (e.clientX - r.left), sy - (e.clientY - r.top)) < 8) { this.drag = {name}; $('cap-point').value = name; return; }
    }
    const name = $('cap-point').value.trim();
    if (!name) { tell('name the point first (a reference point or a landmark)', true); return; }
    const [px, py] = this.toPixel(e);
    if (px < 0 || py < 0 || px > this.image.width || py > this.image.height) return;
    photo.points[name] = [Math.round(px * 10) / 10, Math.round(py * 10) / 10];
    this.drag = {name};
    this.listPhotos();
    this.draw();
  }
  mouseMove(e) {
    if (!this.drag) return;
    if (this.drag.pan) {
      this.view.x += e.clientX - this.drag.x; this.view.y += e.clientY - this.drag.y;
      this.drag.x = e.clientX; this.drag.y = e.clientY;
    } else {
      const [px, py] = this.toPixel(e);
      this.doc.photos[this.current].points[this.drag.name] = [Math.round(px * 10) / 10, Math.round(py * 10) / 10];
    }
    this.draw();
  }
  wheel(e) {
    if (!this.image) return;
    e.preventDefault();
    const r = this.canvas.getBoundingClientRect();
    const k = e.deltaY < 0 ? 1.2 : 1 / 1.2;
    const cx = e.clientX - r.left, cy = e.clientY - r.top;
    this.view.x = cx - (cx - this.view.x) * k; this.view.y = cy - (cy - this.view.y) * k;
    this.view.scale *= k;
    this.draw();
  }
  removePoint() {
    const name = $('cap-point').value.trim();
    if (this.current < 0 || !(name in this.doc.photos[this.current].points)) return;
    delete this.doc.photos[this.current].points[name];
    this.listPhotos();
    this.draw();
  }

  draw() {
    const c = this.canvas;
    if (!this.active || !this.image) return;
    const ratio = window.devicePixelRatio || 1;
    c.width = c.clientWidth * ratio; c.height = c.clientHeight * ratio;
    const g = c.getContext('2d');
    g.setTransform(ratio, 0, 0, ratio, 0, 0);
    g.fillStyle = '#15171b'; g.fillRect(0, 0, c.clientWidth, c.clientHeight);
    g.drawImage(this.image, this.view.x, this.view.y, this.image.width * this.view.scale, this.image.height * this.view.scale);
    const photo = this.doc.photos[this.current];
    const residuals = this.residuals[photo.name] || {};
    g.font = '12px system-ui, sans-serif';
    for (const [name, p] of Object.entries(photo.points)) {
      const [x, y] = this.toScreen(p);
      const ref = name in this.doc.reference_points;
      g.strokeStyle = ref ? '#ffd25a' : '#5ad1ff'; g.lineWidth = 1.5;
      g.beginPath(); g.moveTo(x - 7, y); g.lineTo(x + 7, y); g.moveTo(x, y - 7); g.lineTo(x, y + 7); g.stroke();
      const label = name in residuals ? `${name} ${residuals[name].toFixed(2)} px` : name;
      g.fillStyle = '#000a'; g.fillRect(x + 6, y - 18, g.measureText(label).width + 6, 15);
      g.fillStyle = '#fff'; g.fillText(label, x + 9, y - 7);
    }
  }

  document() {
    return JSON.stringify(this.doc, null, 1);
  }

  async save(overwrite) {
    if (!this.readRefs()) return false;
    const path = $('cap-path').value;
    overwrite = overwrite || this.savedPath === path;  // the file this page saved or opened
    const response = await fetch('/api/file?path=' + encodeURIComponent(path) + (overwrite ? '&overwrite=1' : ''),
                                 {method: 'PUT', headers: {'Content-Type': 'application/json'}, body: this.document()});
    if (response.status === 409 && !overwrite) {
      if (window.confirm(`${path} exists. Overwrite it?`)) return this.save(true);
      return false;
    }
    if (!response.ok) { reportError(new ApiError(response.status, (await response.json()).error)); return false; }
    this.savedPath = path;
    tell(`saved ${path}`);
    return true;
  }

  async open() {
    const path = $('cap-path').value;
    try {
      const doc = await getJson('/api/file?path=' + encodeURIComponent(path));
      if (!doc || doc.facies_capture === undefined) throw new Error(`${path}: not a capture project (no facies_capture)`);
      doc.photos = (doc.photos || []).map((p) => ({...p, points: p.points || {}}));
      this.doc = doc;
      this.savedPath = path;
      $('cap-refs').value = JSON.stringify(doc.reference_points || {}, null, 1);
      this.readRefs();
      this.residuals = {};
      this.current = -1;
      this.listPhotos();
      if (doc.photos.length) await this.select(0);
      tell(`opened ${path}: ${doc.photos.length} photos`);
    } catch (error) { reportError(error); }
  }

  async calibrate() {
    this.listPhotos();
    if (!(await this.save(false))) return;
    try {
      const result = await postJson('/api/capture/solve', {path: $('cap-path').value});
      this.residuals = {};
      const lines = [];
      for (const p of result.photos) {
        this.residuals[p.name] = p.residuals;
        const worst = Object.entries(p.residuals).sort((a, b) => b[1] - a[1])[0];
        lines.push(`${p.name}: ${p.rms_px.toFixed(2)} px RMS` + (worst ? `, worst ${worst[0]} ${worst[1].toFixed(2)} px` : ''));
      }
      lines.push(`${Object.keys(result.points).length} points triangulated`);
      for (const w of result.warnings) lines.push('warning: ' + w);
      $('cap-report').textContent = lines.join('\n');
      this.draw();
    } catch (error) { $('cap-report').textContent = error.message; reportError(error); }
  }

  async reconstruct(overwrite) {
    if (!(await this.save(false))) return;
    $('cap-report').textContent = 'reconstructing...';
    try {
      const result = await postJson('/api/capture/reconstruct', {path: $('cap-path').value, output: $('cap-output').value, overwrite});
      $('cap-report').textContent = [`fitted to ${result.landmarks} landmarks: ${result.fit}`, ...result.files.map((f) => 'wrote ' + f),
                                     ...result.warnings.map((w) => 'warning: ' + w)].join('\n');
      await this.face.showGlb(result.files[0]);
      $('cap-back').classList.remove('hidden');
      this.canvas.classList.add('hidden');  // the head in the view; a click on a photo brings it back
    } catch (error) {
      if (error instanceof ApiError && error.status === 409 && !overwrite && window.confirm(`${error.message}. Overwrite?`)) return this.reconstruct(true);
      $('cap-report').textContent = error.message;
      reportError(error);
    }
  }
}
