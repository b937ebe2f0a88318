// The Live panel: the page as the player of `facies live --ws` (docs/formats.md, "WebSocket
// messages"). Each frame's sound (16-bit PCM) is scheduled with Web Audio at its first sample's
// time on the audio clock plus a jitter buffer; each frame's rig parameters are shown when the
// audio clock reaches the frame's time, through the face's posing path (FaceView.submit: the
// server's deform or the page's morph blend, as the view's "deform" selector says; coalesced),
// so face and voice stay together however the messages arrive.
import {reportError, say as tell} from '/api.js';

const JITTER_SECONDS = 0.1;  // how far ahead of the clock the first sound is scheduled

export class LivePanel {
  constructor(info, face, timeline) {
    this.info = info;
    this.face = face;
    this.timeline = timeline;  // stopped while live frames pose the face
    this.socket = null;
    this.context = null;
    const $ = (id) => document.getElementById(id);
    $('live-connect').addEventListener('click', () => (this.socket ? this.disconnect() : this.connect()));
    $('live-send').addEventListener('click', () => this.send());
    $('live-text').addEventListener('keydown', (e) => { if (e.key === 'Enter') { this.send(); e.preventDefault(); } });
    setInterval(() => this.showStatus(), 250);
    this.showStatus();
  }

  connect() {
    const address = document.getElementById('live-address').value.trim();
    let socket;
    try {
      socket = new WebSocket(address);
    } catch (error) {
      tell(`not a WebSocket address: ${address}`, true);
      return;
    }
    socket.binaryType = 'arraybuffer';
    this.context = this.context || new AudioContext();
    if (this.context.state === 'suspended') this.context.resume();
    this.socket = socket;
    // What was received and shown, for the status line and the tests.
    this.stats = {state: 'connecting', hello: null, frames: 0, chunks: 0, lines: [], speakingFrames: 0,
                  soundChunks: 0, frameGaps: 0, orderErrors: 0, underruns: 0, framesShown: 0,
                  offsetMs: 0, arrivals: [], lastFrame: -1, expectChunk: -1};
    this.base = null;        // audio-clock time of session time 0
    this.scheduledEnd = 0;   // audio-clock time the last scheduled sound ends
    this.queue = [];         // frames waiting for their time: {time, line, values}
    this.sources = new Set();
    this.map = null;
    document.getElementById('live-connect').textContent = 'Disconnect';
    socket.onopen = () => { if (this.socket === socket) this.stats.state = 'connected'; };
    socket.onclose = (e) => {
      if (this.socket !== socket) return;
      this.stats.state = this.stats.hello ? `closed (${e.code}${e.reason ? ' ' + e.reason : ''})`
                                          : 'could not connect (is `facies live --ws` running there?)';
      this.socket = null;
      document.getElementById('live-connect').textContent = 'Connect';
    };
    socket.onmessage = (e) => { if (this.socket === socket) this.receive(e.data); };
    const tick = () => {
      if (this.socket !== socket && !this.queue.length) return;
      this.showDue();
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  disconnect() {
    const socket = this.socket;
    this.socket = null;
    if (socket) socket.close(1000, 'the page disconnected');
    for (const source of this.sources) source.stop();
    this.sources.clear();
    this.queue = [];
    if (this.stats) this.stats.state = 'disconnected';
    document.getElementById('live-connect').textContent = 'Connect';
  }

  send() {
    const text = document.getElementById('live-text').value.trim();
    if (!text) return;
    if (!this.socket || this.socket.readyState !== WebSocket.OPEN) { tell('connect first', true); return; }
    this.socket.send(text);
  }

  receive(data) {
    const s = this.stats;
    if (typeof data !== 'string') { this.sound(data); return; }
    let message;
    try { message = JSON.parse(data); } catch (error) { reportError(new Error('live: a message that is not JSON')); return; }
    if (message.type === 'hello') {
      s.hello = message;
      // The server's parameter order onto the page's (by name; one the rig here lacks is 0).
      const index = new Map(message.params.map((name, i) => [name, i]));
      this.map = this.info.params.map((p) => (index.has(p.name) ? index.get(p.name) : -1));
    } else if (message.type === 'line') {
      s.lines.push(message);
      tell(`live: line ${message.line}: ${message.text}`);
    } else if (message.type === 'frame') {
      if (!this.map) return;
      if (s.lastFrame >= 0 && message.frame !== s.lastFrame + 1) s.frameGaps += 1;
      if (s.expectChunk >= 0) s.orderErrors += 1;  // the previous frame's sound never came
      s.lastFrame = message.frame;
      s.expectChunk = message.frame;
      s.frames += 1;
      if (message.line) s.speakingFrames += 1;
      const now = performance.now();
      s.arrivals.push(now);
      while (s.arrivals.length && s.arrivals[0] < now - 1000) s.arrivals.shift();
      const values = new Float32Array(this.map.length);
      this.map.forEach((from, i) => { if (from >= 0) values[i] = message.params[from]; });
      this.queue.push({time: message.time, line: message.line, values});
    } else if (message.type === 'error') {
      tell(`live: ${message.message}`, true);
    }
  }

  // A frame's sound: FAUD, version, frame, first sample, rate, count, int16 samples.
  sound(buffer) {
    const s = this.stats;
    const view = new DataView(buffer);
    if (buffer.byteLength < 32 || view.getUint32(0, false) !== 0x46415544) return;  // 'FAUD'
    const frame = Number(view.getBigInt64(8, true));
    const first = Number(view.getBigInt64(16, true));
    const rate = view.getUint32(24, true);
    const count = view.getUint32(28, true);
    if (frame !== s.expectChunk) s.orderErrors += 1;
    s.expectChunk = -1;
    s.chunks += 1;
    if (!count) return;
    const pcm = new Int16Array(buffer, 32, count);
    const audio = this.context.createBuffer(1, count, rate);
    const channel = audio.getChannelData(0);
    let loud = false;
    for (let i = 0; i < count; ++i) { channel[i] = pcm[i] / 32768; if (pcm[i]) loud = true; }
    if (loud) s.soundChunks += 1;
    const now = this.context.currentTime;
    // The first chunk, or one that came after its time (the network or the page stalled): the
    // clock is set again so that it plays a jitter buffer from now.
    if (this.base === null || this.base + first / rate < now + 0.005) {
      if (this.base !== null) s.underruns += 1;
      this.base = now + JITTER_SECONDS - first / rate;
    }
    const source = this.context.createBufferSource();
    source.buffer = audio;
    source.connect(this.context.destination);
    const at = this.base + first / rate;
    source.start(at);
    this.sources.add(source);
    source.onended = () => this.sources.delete(source);
    this.scheduledEnd = at + count / rate;
  }

  // The newest frame whose time the audio clock has reached, on the face.
  showDue() {
    if (this.base === null || !this.queue.length) return;
    const t = this.context.currentTime - this.base;
    let due = null;
    while (this.queue.length && this.queue[0].time <= t) due = this.queue.shift();
    if (!due) return;
    if (this.timeline.playing) this.timeline.stop();
    this.stats.framesShown += 1;
    this.stats.offsetMs = (t - due.time) * 1000;
    this.shown = due;
    this.face.submit(due.values);
    this.face.showActivation(due.values);
  }

  showStatus() {
    const line = document.getElementById('live-status');
    const s = this.stats;
    if (!s) { line.textContent = 'not connected'; return; }
    const now = performance.now();
    const rate = s.arrivals.filter((t) => t >= now - 1000).length;
    const buffered = this.context && this.base !== null ? Math.max(0, this.scheduledEnd - this.context.currentTime) * 1000 : 0;
    const said = s.lines.length ? ` · line ${s.lines[s.lines.length - 1].line}` : '';
    line.textContent = `${s.state} · ${rate} frames/s received · audio buffered ${buffered.toFixed(0)} ms · ` +
        `A/V offset ${s.offsetMs.toFixed(1)} ms · ${s.frames} frames, ${s.chunks} sound chunks` + said +
        (s.underruns ? ` · ${s.underruns} late` : '');
  }
}
