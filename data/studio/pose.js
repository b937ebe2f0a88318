// The Pose panel: a slider for every rig parameter (grouped by the rig file's groups, then by
// stage), the action units, emotions and ARKit shapes; the server adds them up (Expression).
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
    for (const s of this.sliders) s.row.classList.toggle('hidden', t !== '' && !s.name.toLowerCase().includes(t));
    for (const d of document.querySelectorAll('#pose-sliders details')) if (t) d.open = true;
  }
}
