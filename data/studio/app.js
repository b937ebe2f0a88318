// facies studio: loads the rig and mesh from the server and wires the panels.
import {getBinary, getJson, reportError} from '/api.js';
import {FaceView} from '/face.js';
import {PosePanel} from '/pose.js';
import {SayPanel} from '/say.js';
import {TimelinePanel} from '/timeline.js';
import {CapturePanel} from '/capture.js';
import {LivePanel} from '/live.js';

async function start() {
  const [info, rest, indices, colors, muscles] = await Promise.all([
    getJson('/api/info'), getBinary('/api/mesh/positions'), getBinary('/api/mesh/indices'),
    getBinary('/api/mesh/colors'), getJson('/api/muscles')]);
  const face = new FaceView(document.getElementById('face'), info, new Float32Array(rest),
                            new Uint32Array(indices), new Uint8Array(colors), muscles);
  const pose = new PosePanel(info, face);
  const timeline = new TimelinePanel(info, face, pose);
  const speech = new SayPanel(info, face, timeline);
  const live = new LivePanel(info, face, timeline);
  const capture = info.capture ? new CapturePanel(info, face) : null;
  if (capture) document.getElementById('tab-capture').classList.remove('hidden');

  for (const button of document.querySelectorAll('#tabs button')) {
    button.addEventListener('click', () => {
      for (const b of document.querySelectorAll('#tabs button')) b.classList.toggle('active', b === button);
      for (const p of document.querySelectorAll('.panel')) p.classList.toggle('hidden', p.id !== 'panel-' + button.dataset.panel);
      if (capture) capture.setActive(button.dataset.panel === 'capture');
    });
  }
  document.getElementById('muscles').addEventListener('change', (e) => {
    face.showOverlay(e.target.checked);
    // Colour the muscles by the pose shown (unless a line or the timeline is playing).
    if (e.target.checked && !speech.playing && !timeline.playing) face.submit(pose.expression());
  });
  document.getElementById('deform-mode').addEventListener('change', async (e) => {
    try { await face.setMode(e.target.value); } catch (error) { reportError(error); }
  });
  const stats = document.getElementById('stats');
  const showStats = (s) => {
    stats.textContent = `${face.updatesPerSecond()} updates/s · ${s.mode === 'server'
        ? `server deform ${s.deformMs.toFixed(1)} ms` : `morph blend ${s.applyMs.toFixed(1)} ms`} · ` +
        `round trip ${s.roundTripMs.toFixed(1)} ms · ${info.mesh.vertices} vertices`;
  };
  face.onUpdate = showStats;
  setInterval(() => { if (face.stats.updates) showStats(face.stats); }, 500);  // decays to 0 when idle
  stats.textContent = `${info.params.length} parameters · ${info.mesh.vertices} vertices`;
  // For the tests and the console: the panels and the face's measurements.
  window.studio = {info, face, pose, timeline, speech, live, capture, ready: true};
}

start().catch((error) => { reportError(error); console.error(error); });
