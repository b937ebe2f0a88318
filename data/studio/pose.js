// The Pose panel: a slider for every rig parameter (grouped by the rig file's groups, then by
// stage), the action units, emotions and ARKit shapes; the server adds them up (Expression).
// Conformation (Parke's parameters) and Identity (the morphable head's leading modes) change
// the rest head instead: on a slider's release the server builds a new rig on the new head
// (POST /api/head), the face takes its rest positions and the pose is applied again.
import {Latest, getBinary, getJson, postJson, reportError, say} from '/api.js';

export class PosePanel {
  constructor(info, face) {
    this.info = info;
    this.face = face;
    this.state = {params: {}, aus: {}, emotions: {}, arkit: {}};
    this.sliders = [];  // {kind, name, input, output, row}
    const root = document.getElementById('pose-sliders');
    const groups = new Map(info.groups.map((g) => [g, []]));
    for (const p of info.params) groups.get(p.group).push(p);
    let first = true;
    for (const [group, params] of groups) {
      if (!params.length) continue;
      const section = this.section(root, `${group} (${params.length})`, first);
      first = false;
      for (const p of params) this.slider(section, 'params', p.name, p.name, p.min, p.max);
    }
    const aus = this.section(root, `action units (${info.aus.length})`);
    for (const au of info.aus) this.slider(aus, 'aus', au, `AU ${au}`, 0, 1);
    const emotions = this.section(root, `emotions (${info.emotions.length})`);
    for (const e of info.emotions) this.slider(emotions, 'emotions', e, e, 0, 1);
    const arkit = this.section(root, `ARKit (${info.arkit.length})`);
    for (const a of info.arkit) this.slider(arkit, 'arkit', a, a, 0, 1);
    this.headSections(root, info.head);

    document.getElementById('pose-reset').addEventListener('click', () => this.reset());
    document.getElementById('pose-mirror').addEventListener('click', () => this.mirror());
    document.getElementById('pose-filter').addEventListener('input', (e) => this.filter(e.target.value));
  }

  section(root, title, open = false) {
    const details = document.createElement('details');
    details.open = open;
    const summary = document.createElement('summary');
    summary.textContent = title;
    details.appendChild(summary);
    root.appendChild(details);
    return details;
  }

  slider(parent, kind, name, label, min, max) {
    const row = document.createElement('label');
    row.className = 'slider';
    const span = document.createElement('span');
    span.textContent = label;
    span.title = kind === 'params' ? name : `${kind}: ${name}`;
    const input = document.createElement('input');
    input.type = 'range';
    input.min = min; input.max = max; input.step = (max - min) / 200; input.value = 0;
    input.dataset.kind = kind; input.dataset.name = name;
    const output = document.createElement('output');
    output.textContent = '0';
    row.append(span, input, output);
    parent.appendChild(row);
    const entry = {kind, name, input, output, row};
    this.sliders.push(entry);
    input.addEventListener('input', () => this.set(entry, parseFloat(input.value)));
  }

  set(entry, value) {
    if (value === 0) delete this.state[entry.kind][entry.name];
    else this.state[entry.kind][entry.name] = value;
    this.show(entry);
    this.face.submit(this.expression());
  }

  show(entry) {
    const value = this.state[entry.kind][entry.name] || 0;
    entry.input.value = value;
    entry.output.textContent = value.toFixed(2);
    entry.row.classList.toggle('set', value !== 0);
  }

  expression() { return JSON.parse(JSON.stringify(this.state)); }

  // Every value the panel sets, as timeline track names (for keying the pose).
  trackValues() {
    const out = {};
    const prefix = {params: '', aus: 'au:', emotions: 'emotion:', arkit: 'arkit:'};
    for (const kind of Object.keys(this.state)) {
      for (const [name, v] of Object.entries(this.state[kind])) out[prefix[kind] + name] = v;
    }
    return out;
  }

  reset() {
    this.state = {params: {}, aus: {}, emotions: {}, arkit: {}};
    for (const s of this.sliders) this.show(s);
    this.face.submit(this.expression());
  }

  // The subject's left and right swapped: parameters *_left / *_right, AUs L<n> / R<n>, ARKit
  // *Left / *Right.
  mirror() {
    const swap = (name) => name.replace(/(_left|_right|Left|Right|^L(?=\d)|^R(?=\d))/g, (m) => ({
      _left: '_right', _right: '_left', Left: 'Right', Right: 'Left', L: 'R', R: 'L'}[m]));
    const next = {params: {}, aus: {}, emotions: {}, arkit: {}};
    for (const kind of Object.keys(this.state)) {
      for (const [name, v] of Object.entries(this.state[kind])) {
        // Turns and sideways slides (head and eye yaw, head roll, jaw side) change sign.
        const flip = kind === 'params' && /(_yaw|_side|_roll)(_|$)/.test(name) ? -1 : 1;
        next[kind][swap(name)] = flip * v;
      }
    }
    this.state = next;
    for (const s of this.sliders) this.show(s);
    this.face.submit(this.expression());
  }

  filter(text) {
    const t = text.trim().toLowerCase();
    for (const s of this.sliders.concat(this.headSliders)) s.row.classList.toggle('hidden', t !== '' && !s.name.toLowerCase().includes(t));
    for (const d of document.querySelectorAll('#pose-sliders details')) if (t) d.open = true;
  }

  // The head's groups: Conformation (every parameter, at its neutral value) and Identity (the
  // first modes, in standard deviations), each with a reset; Identity has a seeded draw.
  headSections(root, head) {
    this.headSliders = [];  // {kind, name, index, input, output, row, neutral}
    this.head = {conformation: {...head.now.conformation}, identity: head.now.identity.slice()};
    this.headGeneration = head.generation;
    this.heads = new Latest((body) => this.applyHead(body));
    const conformation = this.section(root, `conformation (${head.conformation.length})`);
    conformation.id = 'pose-conformation';
    this.headTools(conformation, 'conformation');
    for (const p of head.conformation) {
      this.headSlider(conformation, 'conformation', p.name, p.name, p.min, p.max, p.neutral, p.description);
    }
    const identity = this.section(root, head.identity.modes
      ? `Identity (${head.identity.shown} of ${head.identity.modes} modes)` : 'Identity (none)');
    identity.id = 'pose-identity';
    identity.querySelector('summary').classList.add('plain');  // "of 100 modes" in lower case
    if (!head.identity.modes) {
      const p = document.createElement('p');
      p.className = 'info';
      p.textContent = head.identity.why;
      identity.appendChild(p);
      return;
    }
    this.headTools(identity, 'identity');
    for (let k = 0; k < head.identity.shown; ++k) {
      this.headSlider(identity, 'identity', `identity_${k + 1}`, `mode ${k + 1}`, head.identity.min, head.identity.max, 0,
                      `identity mode ${k + 1} (standard deviations)`, k);
    }
  }

  headTools(parent, kind) {
    const row = document.createElement('div');
    row.className = 'row';
    if (kind === 'identity') {
      const seed = document.createElement('input');
      seed.type = 'number'; seed.min = 0; seed.step = 1; seed.value = 1; seed.className = 'num';
      seed.id = 'identity-seed'; seed.title = 'seed of the random identity';
      const random = document.createElement('button');
      random.id = 'identity-random'; random.textContent = 'Random identity';
      random.title = 'every mode drawn from N(0, 1) with this seed';
      random.addEventListener('click', () => {
        const n = Math.max(0, Math.floor(Number(seed.value) || 0));
        seed.value = n;
        this.requestHead({conformation: this.head.conformation, identity_seed: n});
      });
      const label = document.createElement('label');
      label.append('seed ', seed);
      row.append(random, label);
    }
    const reset = document.createElement('button');
    reset.id = kind + '-reset'; reset.textContent = 'Neutral';
    reset.title = `back to the studio's head: every ${kind} value neutral`;
    reset.addEventListener('click', () => {
      if (kind === 'identity') this.head.identity = [];
      else this.head.conformation = {};
      this.showHead();
      this.requestHead(this.headBody());
    });
    row.append(reset);
    parent.appendChild(row);
  }

  headSlider(parent, kind, name, label, min, max, neutral, description, index = -1) {
    const row = document.createElement('label');
    row.className = 'slider';
    const span = document.createElement('span');
    span.textContent = label;
    span.title = description;
    const input = document.createElement('input');
    input.type = 'range';
    input.min = min; input.max = max; input.step = (max - min) / 200;
    input.dataset.kind = kind; input.dataset.name = name;
    const output = document.createElement('output');
    row.append(span, input, output);
    parent.appendChild(row);
    const entry = {kind, name, index, input, output, row, neutral};
    this.headSliders.push(entry);
    this.showHeadSlider(entry);
    // The number follows the drag; the head is rebuilt when the slider is let go ('change'),
    // not on every step of a drag (a rebuild is a new rig).
    input.addEventListener('input', () => {
      output.textContent = parseFloat(input.value).toFixed(2);
      row.classList.toggle('set', parseFloat(input.value) !== neutral);
    });
    input.addEventListener('change', () => {
      const value = parseFloat(input.value);
      if (kind === 'conformation') {
        if (value === neutral) delete this.head.conformation[name];
        else this.head.conformation[name] = value;
      } else {
        while (this.head.identity.length <= index) this.head.identity.push(0);
        this.head.identity[index] = value;
      }
      this.showHeadSlider(entry);
      this.requestHead(this.headBody());
    });
  }

  headValue(entry) {
    return entry.kind === 'conformation' ? (entry.name in this.head.conformation ? this.head.conformation[entry.name] : entry.neutral)
      : (this.head.identity[entry.index] || 0);
  }

  showHeadSlider(entry) {
    const value = this.headValue(entry);
    entry.input.value = value;
    entry.output.textContent = value.toFixed(2);
    entry.row.classList.toggle('set', value !== entry.neutral);
  }

  showHead() { for (const s of this.headSliders) this.showHeadSlider(s); }

  headBody() {
    const identity = this.head.identity.slice();
    while (identity.length && identity[identity.length - 1] === 0) identity.pop();
    return {conformation: {...this.head.conformation}, identity};
  }

  // A new head: one request at a time, the newest waiting, the ones between dropped (as poses
  // are).
  requestHead(body) { this.heads.submit(body); }

  async applyHead(body) {
    try {
      const reply = await postJson('/api/head', body);
      const [rest, muscles] = await Promise.all([getBinary('/api/mesh/positions'), getJson('/api/muscles')]);
      await this.face.setRest(new Float32Array(rest), muscles);
      this.head = {conformation: reply.conformation, identity: reply.identity};
      this.headGeneration = reply.generation;
      this.showHead();
      this.face.submit(this.expression());
      say(`new head: rig built in ${reply.build_ms.toFixed(0)} ms`);
    } catch (error) {
      reportError(error);
      // The sliders go back to the head the face has (the one the server last built).
      if (this.heads.pending === null) {
        const now = await getJson('/api/info').then((info) => info.head.now).catch(() => null);
        if (now) { this.head = {conformation: now.conformation, identity: now.identity}; this.showHead(); }
      }
    }
  }

  // For the tests: no head change waiting or in flight.
  headIdle() { return this.heads.idle(); }
}
