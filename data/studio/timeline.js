// The Timeline panel: tracks and keys of a timeline JSON document (docs/formats.md,
// "Timelines"), edited here; the server samples it (TimelineSampler) for playback and scrubbing,
// saves it in the project and exports it through WriteAnimation.
import {getJson, postJson, reportError, say as tell, ApiError} from '/api.js';

const LABEL = 170, RULER = 18, ROW = 20, STRIP = 18;

function emptyTimeline() {
  return {facies_timeline: 1, duration: 3, fps: 30,
          layers: [{name: 'keys', mode: 'additive', weight: 1, tracks: []}]};
}

export class TimelinePanel {
  constructor(info, face, pose) {
    this.info = info;
    this.face = face;
    this.pose = pose;
    this.doc = emptyTimeline();
    this.undoStack = [];
    this.redoStack = [];
    this.selected = null;  // {layer, track, key}
    this.layer = 0;        // where new tracks go
    this.time = 0;
    this.frames = null;
    this.playing = false;
    this.strips = null;
    this.canvas = document.getElementById('tl-canvas');
    this.context2d = this.canvas.getContext('2d');

    const names = document.getElementById('track-names');
    const known = [...info.params.map((p) => p.name), ...info.aus.map((a) => `au:${a}`),
                   ...info.emotions.map((e) => `emotion:${e}`), ...info.arkit.map((a) => `arkit:${a}`)];
    for (const n of known) names.appendChild(new Option(n));
    const $ = (id) => document.getElementById(id);
    $('tl-add-track').addEventListener('click', () => this.addTrack($('tl-track-name').value.trim()));
    $('tl-key-pose').addEventListener('click', () => this.keyPose());
    $('tl-layer').addEventListener('change', (e) => { this.layer = parseInt(e.target.value, 10); this.showLayer(); });
    $('tl-layer-mode').addEventListener('change', (e) => this.mutate(() => { this.doc.layers[this.layer].mode = e.target.value; }));
    $('tl-layer-weight').addEventListener('change', (e) => {
      const w = parseFloat(e.target.value);
      if (w >= 0 && w <= 1) this.mutate(() => { this.doc.layers[this.layer].weight = w; });
      else tell('a layer weight is in [0, 1]', true);
    });
    $('tl-add-layer').addEventListener('click', () => {
      const name = window.prompt('Name of the new layer', `layer ${this.doc.layers.length + 1}`);
      if (!name) return;
      if (this.doc.layers.some((l) => l.name === name)) { tell(`layer '${name}' is already there`, true); return; }
      this.mutate(() => { this.doc.layers.push({name, mode: 'override', weight: 1, tracks: []}); this.layer = this.doc.layers.length - 1; });
    });
    $('tl-play').addEventListener('click', () => (this.playing ? this.stop() : this.play()));
    $('tl-undo').addEventListener('click', () => this.undo());
    $('tl-redo').addEventListener('click', () => this.redo());
    $('tl-duration').addEventListener('change', (e) => {
      const d = parseFloat(e.target.value);
      if (d > 0) this.mutate(() => { this.doc.duration = d; });
    });
    $('tl-key-t').addEventListener('change', (e) => this.editKey((k, track, i) => {
      const t = parseFloat(e.target.value);
      const prev = track.keys[i - 1], next = track.keys[i + 1];
      if (isFinite(t) && (!prev || t > prev.t) && (!next || t < next.t)) k.t = t;
      else tell('a key must stay between its neighbours', true);
    }));
    $('tl-key-v').addEventListener('change', (e) => this.editKey((k) => {
      const v = parseFloat(e.target.value); if (isFinite(v)) k.v = v;
    }));
    $('tl-key-interp').addEventListener('change', (e) => this.editKey((k) => {
      if (e.target.value === 'linear') delete k.interp; else k.interp = e.target.value;
    }));
    $('tl-key-delete').addEventListener('click', () => this.deleteKey());
    $('tl-save').addEventListener('click', () => this.save(false));
    $('tl-open').addEventListener('click', () => this.open());
    $('tl-export').addEventListener('click', () => this.exportFile(false));
    $('tl-export-format').addEventListener('change', (e) => {
      const path = $('tl-export-path');
      path.value = path.value.replace(/\.[a-z0-9]+$/i, '') + '.' + e.target.value;
    });
    document.addEventListener('keydown', (e) => {
      if (e.target.closest('input, textarea, select')) return;
      if ((e.key === 'Delete' || e.key === 'Backspace') && this.selected) { this.deleteKey(); e.preventDefault(); }
      if ((e.ctrlKey || e.metaKey) && e.key === 'z') { e.shiftKey ? this.redo() : this.undo(); e.preventDefault(); }
      if ((e.ctrlKey || e.metaKey) && e.key === 'y') { this.redo(); e.preventDefault(); }
    });
    this.canvas.addEventListener('mousedown', (e) => this.mouseDown(e));
    window.addEventListener('mousemove', (e) => this.mouseMove(e));
    window.addEventListener('mouseup', () => this.mouseUp());
    window.addEventListener('resize', () => this.draw());
    this.changed();
  }

  // ---- the document and its history ----
  rows() {
    const rows = [];
    this.doc.layers.forEach((layer, l) => layer.tracks.forEach((track, t) => rows.push({layer: l, track: t})));
    return rows;
  }
  track(sel) { return this.doc.layers[sel.layer].tracks[sel.track]; }

  mutate(change) {
    this.undoStack.push(JSON.stringify(this.doc));
    if (this.undoStack.length > 200) this.undoStack.shift();
    this.redoStack = [];
    change();
    this.changed();
  }
  undo() {
    if (!this.undoStack.length) return;
    this.redoStack.push(JSON.stringify(this.doc));
    this.doc = JSON.parse(this.undoStack.pop());
    this.selected = null;
    this.changed();
  }
  redo() {
    if (!this.redoStack.length) return;
    this.undoStack.push(JSON.stringify(this.doc));
    this.doc = JSON.parse(this.redoStack.pop());
    this.selected = null;
    this.changed();
  }

  load(doc, what) {
    this.mutate(() => {
      this.doc = JSON.parse(JSON.stringify(doc));
      delete this.doc.speech;
      if (!this.doc.layers.length) this.doc.layers.push(emptyTimeline().layers[0]);
      this.selected = null;
      this.layer = 0;
    });
    document.getElementById('tl-duration').value = this.doc.duration;
    tell(`opened ${what}: ${this.rows().length} tracks, ${this.doc.duration.toFixed(2)} s`);
  }

  // The layer selector, and the mode and weight of the layer new tracks go to.
  showLayer() {
    if (this.layer >= this.doc.layers.length) this.layer = this.doc.layers.length - 1;
    const select = document.getElementById('tl-layer');
    select.innerHTML = '';
    this.doc.layers.forEach((l, i) => select.add(new Option(l.name, i)));
    select.value = this.layer;
    const layer = this.doc.layers[this.layer];
    document.getElementById('tl-layer-mode').value = layer.mode || 'additive';
    document.getElementById('tl-layer-weight').value = layer.weight === undefined ? 1 : layer.weight;
  }

  changed() {
    this.showLayer();
    document.getElementById('tl-undo').disabled = !this.undoStack.length;
    document.getElementById('tl-redo').disabled = !this.redoStack.length;
    this.showSelected();
    this.draw();
    clearTimeout(this.resampleTimer);
    this.resampleTimer = setTimeout(() => this.resample(), 60);
  }

  async resample() {
    try {
      const sampled = await postJson('/api/sample', {timeline: this.doc, fps: this.doc.fps});
      const n = this.info.params.length;
      this.frames = [];
      for (let f = 0; f < sampled.frame_count; ++f) this.frames.push(Float32Array.from(sampled.frames.slice(f * n, (f + 1) * n)));
      if (!this.playing && this.rows().length) this.poseAt(this.time);
    } catch (error) {
      reportError(error);
    }
  }

  // ---- editing ----
  async addTrack(name) {
    if (!name) { tell('name the track first (a parameter, au:N, emotion:NAME or arkit:NAME)', true); return; }
    const layer = this.doc.layers[this.layer];
    if (layer.tracks.some((t) => t.name === name)) { tell(`track '${name}' is already in layer '${layer.name}'`, true); return; }
    const candidate = JSON.parse(JSON.stringify(this.doc));
    candidate.layers[this.layer].tracks.push({name, keys: [{t: 0, v: 0}]});
    try {
      await postJson('/api/sample', {timeline: candidate, fps: 1});  // the server knows the name
    } catch (error) { reportError(error); return; }
    this.mutate(() => { layer.tracks.push({name, keys: [{t: 0, v: 0}]}); });
  }

  insertKey(track, t, v) {
    t = Math.max(0, Math.round(t * 1000) / 1000);
    let i = track.keys.findIndex((k) => k.t >= t);
    if (i >= 0 && Math.abs(track.keys[i].t - t) < 1e-3) { track.keys[i].v = v; return i; }
    if (i < 0) i = track.keys.length;
    track.keys.splice(i, 0, {t, v});
    return i;
  }

  keyPose() {
    const values = this.pose.trackValues();
    const names = Object.keys(values);
    if (!names.length) { tell('the Pose panel sets nothing to key', true); return; }
    this.mutate(() => {
      const layer = this.doc.layers[this.layer];
      for (const name of names) {
        let track = layer.tracks.find((t) => t.name === name);
        if (!track) { track = {name, keys: []}; layer.tracks.push(track); }
        this.insertKey(track, this.time, values[name]);
      }
    });
    tell(`keyed ${names.length} values at ${this.time.toFixed(2)} s`);
  }

  editKey(change) {
    if (!this.selected) return;
    this.mutate(() => {
      const track = this.track(this.selected);
      change(track.keys[this.selected.key], track, this.selected.key);
    });
  }

  deleteKey() {
    if (!this.selected) return;
    const sel = this.selected;
    this.mutate(() => {
      const track = this.track(sel);
      track.keys.splice(sel.key, 1);
      if (!track.keys.length) this.doc.layers[sel.layer].tracks.splice(sel.track, 1);
      this.selected = null;
    });
  }

  showSelected() {
    const editor = document.getElementById('tl-key-editor');
    editor.disabled = !this.selected;
    if (!this.selected) return;
    const k = this.track(this.selected).keys[this.selected.key];
    document.getElementById('tl-key-t').value = k.t;
    document.getElementById('tl-key-v').value = k.v;
    document.getElementById('tl-key-interp').value = k.interp || 'linear';
  }

  // ---- the canvas ----
  span() { return Math.max(this.doc.duration, this.strips ? this.strips.duration : 0, 0.1); }
  x(t) { return LABEL + (t / this.span()) * (this.canvas.clientWidth - LABEL - 12); }
  t(x) { return Math.max(0, ((x - LABEL) / (this.canvas.clientWidth - LABEL - 12)) * this.span()); }

  hit(e) {
    const r = this.canvas.getBoundingClientRect();
    const x = e.clientX - r.left, y = e.clientY - r.top;
    if (y < RULER) return {ruler: true, x};
    const rows = this.rows();
    const index = Math.floor((y - RULER) / ROW);
    if (index >= rows.length || x < LABEL) return {x};
    const row = rows[index];
    const keys = this.track(row).keys;
    for (let k = 0; k < keys.length; ++k) {
      if (Math.abs(this.x(keys[k].t) - x) <= 6) return {x, row, key: k};
    }
    return {x, row};
  }

  mouseDown(e) {
    const hit = this.hit(e);
    if (hit.ruler) { this.scrubbing = true; this.setTime(this.t(hit.x)); return; }
    if (!hit.row) return;
    if (hit.key !== undefined) {
      this.selected = {...hit.row, key: hit.key};
      this.drag = {before: JSON.stringify(this.doc), moved: false};
      this.showSelected();
      this.draw();
      return;
    }
    const value = parseFloat(document.getElementById('tl-value').value);
    const t = Math.round(this.t(hit.x) * this.doc.fps) / this.doc.fps;  // on a frame
    this.mutate(() => {
      const key = this.insertKey(this.track(hit.row), t, isFinite(value) ? value : 1);
      this.selected = {...hit.row, key};
    });
  }

  mouseMove(e) {
    if (this.scrubbing) { const r = this.canvas.getBoundingClientRect(); this.setTime(this.t(e.clientX - r.left)); return; }
    if (!this.drag || !this.selected) return;
    const r = this.canvas.getBoundingClientRect();
    const track = this.track(this.selected);
    const i = this.selected.key;
    const lo = i > 0 ? track.keys[i - 1].t + 1e-3 : 0;
    const hi = i + 1 < track.keys.length ? track.keys[i + 1].t - 1e-3 : this.span();
    const t = Math.round(this.t(e.clientX - r.left) * 1000) / 1000;
    track.keys[i].t = Math.min(hi, Math.max(lo, t));
    this.drag.moved = true;
    this.showSelected();
    this.draw();
  }

  mouseUp() {
    this.scrubbing = false;
    if (!this.drag) return;
    const drag = this.drag;
    this.drag = null;
    if (!drag.moved) return;
    this.undoStack.push(drag.before);
    this.redoStack = [];
    this.changed();
  }

  setStrips(visemes, cues, duration) {
    this.strips = {visemes, cues, duration};
    this.draw();
  }

  draw() {
    const c = this.canvas, g = this.context2d;
    const rows = this.rows();
    const height = RULER + Math.max(rows.length, 1) * ROW + (this.strips ? 2 * STRIP + 4 : 0);
    const ratio = window.devicePixelRatio || 1;
    c.style.height = height + 'px';
    c.width = c.clientWidth * ratio;
    c.height = height * ratio;
    g.setTransform(ratio, 0, 0, ratio, 0, 0);
    const w = c.clientWidth;
    g.fillStyle = '#181a1f'; g.fillRect(0, 0, w, height);
    g.font = '11px system-ui, sans-serif';
    // ruler
    g.fillStyle = '#262a32'; g.fillRect(0, 0, w, RULER);
    g.fillStyle = '#8a93a3';
    const span = this.span();
    const step = span > 20 ? 5 : span > 8 ? 1 : 0.5;
    for (let t = 0; t <= span + 1e-9; t += step) {
      const x = this.x(t);
      g.fillRect(x, RULER - 6, 1, 6);
      const label = t.toFixed(step < 1 ? 1 : 0);
      if (x + 2 + g.measureText(label).width < w) g.fillText(label, x + 2, 11);
    }
    g.fillStyle = '#3b4250';
    g.fillRect(this.x(this.doc.duration), 0, 1, height);
    // tracks
    if (!rows.length) {
      g.fillStyle = '#6f7887';
      g.fillText('no tracks: name one above and press "+ Track", or "Key the pose"', LABEL + 6, RULER + 14);
    }
    rows.forEach((row, i) => {
      const y = RULER + i * ROW;
      const track = this.track(row);
      g.fillStyle = i % 2 ? '#1d2026' : '#20232a'; g.fillRect(0, y, w, ROW);
      g.fillStyle = '#c4cbd6';
      const label = (this.doc.layers.length > 1 ? this.doc.layers[row.layer].name + ' / ' : '') + track.name;
      g.fillText(label.length > 28 ? label.slice(0, 27) + '…' : label, 6, y + 14);
      // the curve, through the keys
      g.strokeStyle = '#4b6a93'; g.beginPath();
      track.keys.forEach((k, j) => {
        const yy = y + ROW - 3 - Math.max(0, Math.min(1, k.v)) * (ROW - 6);
        if (j === 0) g.moveTo(this.x(k.t), yy); else g.lineTo(this.x(k.t), yy);
      });
      g.stroke();
      track.keys.forEach((k, j) => {
        const sel = this.selected && this.selected.layer === row.layer && this.selected.track === row.track && this.selected.key === j;
        const x = this.x(k.t), yy = y + ROW / 2;
        g.fillStyle = sel ? '#ffd25a' : ({step: '#c97d4a', cubic: '#6fc48a', bezier: '#b48ce0'}[k.interp] || '#6aa8ff');
        g.beginPath(); g.moveTo(x, yy - 5); g.lineTo(x + 5, yy); g.lineTo(x, yy + 5); g.lineTo(x - 5, yy); g.closePath(); g.fill();
      });
    });
    // viseme and mouth-cue strips of the last line said
    if (this.strips) {
      const y0 = RULER + Math.max(rows.length, 1) * ROW + 4;
      const strip = (items, y, label, name, colour) => {
        g.fillStyle = '#8a93a3'; g.fillText(label, 6, y + 13);
        items.forEach((s, i) => {
          const x0 = this.x(s.start), x1 = this.x(s.end);
          g.fillStyle = colour(s, i); g.fillRect(x0, y + 1, Math.max(1, x1 - x0 - 1), STRIP - 2);
          if (x1 - x0 > 14) { g.fillStyle = '#111'; g.fillText(name(s), x0 + 2, y + 13); }
        });
      };
      const hue = (text) => { let h = 0; for (const ch of text) h = (h * 31 + ch.charCodeAt(0)) % 360; return h; };
      strip(this.strips.visemes, y0, 'visemes', (s) => s.name, (s) => s.name === 'sil' ? '#3a3f4a' : `hsl(${hue(s.name)},45%,62%)`);
      strip(this.strips.cues, y0 + STRIP, 'mouth cues', (s) => s.shape, (s) => s.shape === 'X' ? '#3a3f4a' : `hsl(${hue(s.shape + 'cue')},50%,60%)`);
    }
    // playhead
    g.fillStyle = '#ff6b5a';
    g.fillRect(this.x(this.time), 0, 1.5, height);
    document.getElementById('tl-time').textContent = `${this.time.toFixed(2)} s`;
  }

  // ---- playback ----
  setPlayhead(t) { this.time = t; this.draw(); }
  setTime(t) { this.time = Math.min(t, this.doc.duration); this.poseAt(this.time); this.draw(); }
  poseAt(t) {
    if (!this.frames || !this.frames.length) return;
    const f = Math.max(0, Math.min(this.frames.length - 1, Math.round(t * this.doc.fps)));
    this.face.submit(this.frames[f]);
    this.face.showActivation(this.frames[f]);
  }
  play() {
    if (!this.frames || !this.frames.length) { tell('nothing to play yet: add a track', true); return; }
    this.playing = true;
    document.getElementById('tl-play').textContent = '\u25A0 Stop';
    if (this.time >= this.doc.duration - 1e-6) this.time = 0;
    const origin = performance.now() - this.time * 1000;
    const tick = () => {
      if (!this.playing) return;
      let t = (performance.now() - origin) / 1000;
      if (t > this.doc.duration) {
        if (document.getElementById('tl-loop').checked) {
          t %= this.doc.duration;
          this.stop(); this.time = t; this.play(); return;
        }
        this.time = this.doc.duration; this.poseAt(this.time); this.stop(); return;
      }
      this.time = t;
      this.poseAt(t);
      this.draw();
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }
  stop() {
    this.playing = false;
    document.getElementById('tl-play').textContent = '\u25B6 Play';
    this.draw();
  }

  // ---- files ----
  async save(overwrite) {
    const path = document.getElementById('tl-path').value;
    try {
      const reply = await postJson('/api/scene', {path, timeline: this.doc, overwrite});
      tell(`saved ${reply.path}`);
      this.saved = reply.path;
    } catch (error) {
      if (error instanceof ApiError && error.status === 409 && !overwrite &&
          window.confirm(`${path} exists. Overwrite it?`)) return this.save(true);
      reportError(error);
    }
  }
  async open() {
    const path = document.getElementById('tl-path').value;
    try {
      const reply = await getJson('/api/scene?path=' + encodeURIComponent(path));
      this.load(reply.timeline, reply.path);
    } catch (error) { reportError(error); }
  }
  async exportFile(overwrite) {
    const $ = (id) => document.getElementById(id);
    const path = $('tl-export-path').value;
    const bar = $('tl-progress');
    bar.classList.remove('hidden'); bar.removeAttribute('value');
    const poll = setInterval(async () => {
      try {
        const p = await getJson('/api/export/progress');
        if (p.total > 0) { bar.max = p.total; bar.value = p.done; }
      } catch (e) { /* the export reports its own error */ }
    }, 250);
    try {
      const reply = await postJson('/api/export', {path, timeline: this.doc, format: $('tl-export-format').value,
                                                   speech: $('tl-export-speech').checked, overwrite});
      const list = $('tl-files');
      for (const f of reply.files) { const li = document.createElement('li'); li.textContent = `${f}: ${reply.description}`; list.prepend(li); }
      tell(`wrote ${reply.files.join(', ')}`);
      this.exported = reply;
    } catch (error) {
      if (error instanceof ApiError && error.status === 409 && !overwrite &&
          window.confirm(`${error.message}. Overwrite?`)) { clearInterval(poll); bar.classList.add('hidden'); return this.exportFile(true); }
      reportError(error);
    } finally {
      clearInterval(poll);
      bar.classList.add('hidden');
    }
  }
}
