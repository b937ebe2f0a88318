// facies studio in Debian's chromium, headless (CTest studio.Browser): the page loads with no
// console error; dragging the jaw slider changes the mouth's pixels (and measures the update
// rate of both posing paths); a sentence plays with its animation as long as its audio; a key
// added on the timeline is in the saved scene file; an export writes its GLB; the Live panel
// plays `facies live --ws 0` (frames and sound in order, the mouth moving). Screenshots of
// each panel go to WORK_DIR. Usage: node browser_test.mjs FACIES WORK_DIR. Exit 77: skipped
// (no chromium, or playwright-core not installed: npm ci --prefix tests/studio).
import {spawn} from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import {createInterface} from 'node:readline';

const [facies, work] = process.argv.slice(2);
const chromiumPath = ['/usr/bin/chromium', '/usr/bin/chromium-browser'].find((p) => fs.existsSync(p));
if (!chromiumPath) { console.log('SKIP: no chromium (apt-get install chromium)'); process.exit(77); }
let chromium;
try {
  ({chromium} = await import(new URL('./node_modules/playwright-core/index.mjs', import.meta.url)));
} catch (e) {
  console.log('SKIP: playwright-core is not installed (npm ci --prefix tests/studio)');
  process.exit(77);
}

const failures = [];
const check = (what, ok, detail = '') => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}${detail ? ': ' + detail : ''}`);
  if (!ok) failures.push(what);
};

fs.rmSync(work, {recursive: true, force: true});
const project = path.join(work, 'project');
fs.mkdirSync(project, {recursive: true});
const server = spawn(facies, ['studio', '--port', '0', '--project', project], {stdio: ['ignore', 'pipe', 'inherit']});
const url = await new Promise((resolve, reject) => {
  const lines = createInterface({input: server.stdout});
  lines.once('line', (line) => { const m = line.match(/http:\/\/\S+/); m ? resolve(m[0]) : reject(new Error(line)); });
  server.once('exit', (code) => reject(new Error(`facies studio exited with ${code}`)));
});

const browser = await chromium.launch({
  executablePath: chromiumPath,
  args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--autoplay-policy=no-user-gesture-required',
         '--no-sandbox', '--mute-audio']});
const measurements = {};
try {
  const page = await browser.newPage({viewport: {width: 1100, height: 720}});
  page.setDefaultTimeout(15000);
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(e.message));
  // A prompt (the name of a new layer) is answered; a confirm (overwrite?) is declined.
  page.on('dialog', (d) => (d.type() === 'prompt' ? d.accept('lips') : d.dismiss()));

  await page.goto(url);
  await page.waitForFunction(() => window.studio && window.studio.ready, null, {timeout: 20000});
  await page.waitForTimeout(300);
  await page.screenshot({path: path.join(work, 'pose.png')});
  check('the page loads with no console error', errors.length === 0, errors.join(' | '));

  // The mouth's box on the screen: the 68-point landmarks 48-67 (the lips), projected.
  const mouthBox = () => page.evaluate(() => {
    const {face, info} = window.studio;
    const canvas = face.renderer.domElement.getBoundingClientRect();
    const lips = info.mesh.landmarks.slice(48, 68);
    const xs = [], ys = [];
    for (const l of lips) {
      const p = face.screenPoint(l.vertex);
      xs.push(canvas.left + p.x * canvas.width); ys.push(canvas.top + p.y * canvas.height);
    }
    const pad = 24;
    return {x: Math.min(...xs) - pad, y: Math.min(...ys) - pad,
            width: Math.max(...xs) - Math.min(...xs) + 2 * pad, height: Math.max(...ys) - Math.min(...ys) + 2.5 * pad};
  });
  const box = await mouthBox();
  check('mouth on screen', box.width > 20 && box.height > 10, JSON.stringify(box));
  const before = await page.screenshot({clip: box});

  // Drag the jaw slider, as a user does.
  await page.click('summary:has-text("Jaw")');
  const slider = page.locator('input[data-name="jaw_open"]');
  const r = await slider.boundingBox();
  await page.mouse.move(r.x + 2, r.y + r.height / 2);
  await page.mouse.down();
  await page.mouse.move(r.x + r.width * 0.85, r.y + r.height / 2, {steps: 8});
  await page.mouse.up();
  await page.waitForFunction(() => !window.studio.face.inFlight && window.studio.face.pending === null);

  // The update rate of both posing paths: poses submitted as fast as the face takes them for
  // 1.5 s each (what a drag asks for when the page is not starved of CPU), rendering on demand.
  // Measured twice: with the view drawn (what the page shows here, on a software GL without a
  // GPU, where a draw costs far more than a pose), and with drawing paused (the posing path
  // alone: request, deform or blend, normals).
  const rate = (mode, paused) => page.evaluate(async ([mode, paused]) => {
    const f = window.studio.face;
    await f.setMode(mode);
    f.paused = paused;
    const idle = () => new Promise((done) => {
      const poll = () => (!f.inFlight && f.pending === null ? done() : setTimeout(poll, 0));
      poll();
    });
    await idle();
    const n0 = f.stats.updates, frames0 = f.frames, t0 = performance.now();
    const deform = [], apply = [], trip = [];
    for (let i = 0; performance.now() - t0 < 1500; ++i) {
      f.submit({params: {jaw_open: 0.5 + 0.4 * Math.sin(i * 0.35)}});
      await idle();
      deform.push(f.stats.deformMs); apply.push(f.stats.applyMs); trip.push(f.stats.roundTripMs);
    }
    const seconds = (performance.now() - t0) / 1000;
    const median = (a) => a.slice().sort((x, y) => x - y)[a.length >> 1];
    f.submit({params: {jaw_open: 0.85}});
    await idle();
    await f.setMode('server');
    f.paused = false;
    return {drawMs: f.stats.drawMs, updates: f.stats.updates - n0, seconds, updatesPerSecond: (f.stats.updates - n0) / seconds,
            framesDrawnPerSecond: (f.frames - frames0) / seconds,
            medianServerDeformMs: mode === 'server' ? median(deform) : null,
            medianPageApplyMs: median(apply), medianRoundTripMs: median(trip)};
  }, [mode, paused]);
  for (const mode of ['server', 'morph']) {
    for (const paused of [false, true]) {
      const name = mode + (paused ? ' (drawing paused)' : '');
      measurements[name] = await rate(mode, paused);
      console.log(name + ': ' + JSON.stringify(measurements[name]));
    }
  }
  // The rates are measured and printed (docs/performance.md quotes them), not asserted: a
  // shared CI machine's load sets them. What must hold is that dragging updates the face.
  for (const mode of ['server', 'morph'])
    check(mode + ' path updates the face while dragging', measurements[mode].updates > 0,
          measurements[mode].updatesPerSecond.toFixed(1) + ' updates/s');
  // The share of pixels that differ between two screenshots (PNG buffers).
  const pixelsChanged = (a, b) => page.evaluate(async ([a, b]) => {
    const load = async (data) => { const img = new Image(); img.src = 'data:image/png;base64,' + data; await img.decode(); return img; };
    const [ia, ib] = await Promise.all([load(a), load(b)]);
    const c = document.createElement('canvas'); c.width = ia.width; c.height = ia.height;
    const g = c.getContext('2d');
    g.drawImage(ia, 0, 0); const da = g.getImageData(0, 0, c.width, c.height).data;
    g.drawImage(ib, 0, 0); const db = g.getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < da.length; i += 4) if (Math.abs(da[i] - db[i]) + Math.abs(da[i + 1] - db[i + 1]) + Math.abs(da[i + 2] - db[i + 2]) > 30) ++n;
    return n / (c.width * c.height);
  }, [a.toString('base64'), b.toString('base64')]);
  await page.evaluate(() => { const s = document.querySelector('input[data-name="jaw_open"]'); s.value = 0.85; });
  const jaw = await page.evaluate(() => window.studio.pose.state.params.jaw_open);
  check('jaw slider set', jaw > 0.5, String(jaw));
  await page.waitForTimeout(200);
  const after = await page.screenshot({clip: box});
  const changed = await pixelsChanged(before, after);
  check('the jaw slider changes the mouth pixels', changed > 0.05, `${(100 * changed).toFixed(1)}% of the mouth's box`);
  await page.check('#muscles');
  await page.waitForTimeout(200);
  await page.screenshot({path: path.join(work, 'pose-jaw-muscles.png')});
  await page.uncheck('#muscles');

  // The head: a conformation slider and an identity slider, dragged and let go, rebuild the rig
  // on a new head (POST /api/head); the face takes the new rest and keeps its pose (the jaw,
  // open above), on both posing paths. Waits are for states (nothing in flight, frame drawn).
  const faceBox = () => page.evaluate(() => {
    const {face, info} = window.studio;
    const canvas = face.renderer.domElement.getBoundingClientRect();
    const xs = [], ys = [];
    for (const l of info.mesh.landmarks.slice(0, 68)) {
      const p = face.screenPoint(l.vertex);
      xs.push(canvas.left + p.x * canvas.width); ys.push(canvas.top + p.y * canvas.height);
    }
    const pad = 30;
    return {x: Math.min(...xs) - pad, y: Math.min(...ys) - pad,
            width: Math.max(...xs) - Math.min(...xs) + 2 * pad, height: Math.max(...ys) - Math.min(...ys) + 2 * pad};
  });
  const settled = (generation) => page.waitForFunction((g) => {
    const {face, pose} = window.studio;
    return pose.headGeneration >= g && pose.headIdle() && !face.inFlight && face.pending === null && !face.dirty;
  }, generation, {timeout: 30000});
  const dragTo = async (selector, fraction) => {
    const handle = page.locator(selector);
    await handle.scrollIntoViewIfNeeded();
    const b = await handle.boundingBox();
    await page.mouse.move(b.x + b.width / 2, b.y + b.height / 2);
    await page.mouse.down();
    await page.mouse.move(b.x + b.width * fraction, b.y + b.height / 2, {steps: 6});
    await page.mouse.up();
  };
  const restOf = () => page.evaluate(() => Array.from(window.studio.face.rest));
  const maxDiff = (a, b) => a.reduce((m, v, i) => Math.max(m, Math.abs(v - b[i])), 0);
  const lipPosed = () => page.evaluate(() => {
    const {face, info} = window.studio;
    const v = info.mesh.landmarks[57].vertex;  // the lower lip's outer centre
    return Math.hypot(...[0, 1, 2].map((c) => face.position.array[3 * v + c] - face.rest[3 * v + c]));
  });
  const generation0 = await page.evaluate(() => window.studio.pose.headGeneration);
  const overlay0 = await page.evaluate(() => Array.from(window.studio.face.overlay.geometry.getAttribute('position').array));
  const rest0 = await restOf();
  const headBox = await faceBox();
  const face0 = await page.screenshot({clip: headBox});
  await page.click('#pose-conformation > summary');
  await dragTo('input[data-kind="conformation"][data-name="face_width"]', 0.95);
  await settled(generation0 + 1);
  const conformed = await page.evaluate(() => window.studio.pose.head.conformation.face_width);
  check('the conformation slider sets face_width', conformed > 1.05, String(conformed));
  const rest1 = await restOf();
  check('a conformation change gives the face a new rest head', maxDiff(rest0, rest1) > 0.05, String(maxDiff(rest0, rest1)));
  check('the pose is applied again on the new head (server)', (await lipPosed()) > 0.05, String(await lipPosed()));
  const face1 = await page.screenshot({clip: headBox});
  const conformedPixels = await pixelsChanged(face0, face1);
  check('the conformation slider changes the face pixels', conformedPixels > 0.01, `${(100 * conformedPixels).toFixed(1)}% of the face's box`);

  // The morph-target path: its targets are computed again for the new head.
  await page.selectOption('#deform-mode', 'morph');
  await page.waitForFunction(() => window.studio.face.mode === 'morph' && window.studio.face.morphs);
  const oldMorphs = await page.evaluate(() => { window.oldMorphs = window.studio.face.morphs; return !!window.oldMorphs; });
  await page.click('#pose-identity > summary');
  await dragTo('input[data-kind="identity"][data-name="identity_1"]', 0.98);
  await settled(generation0 + 2);
  const weight = await page.evaluate(() => window.studio.pose.head.identity[0]);
  check('the identity slider sets mode 1', weight > 2, String(weight));
  check('the morph targets are recomputed for the new head', oldMorphs &&
        await page.evaluate(() => window.studio.face.morphs && window.studio.face.morphs !== window.oldMorphs));
  check('the pose is applied again on the new head (morph targets)', (await lipPosed()) > 0.05, String(await lipPosed()));
  check('the muscle overlay follows the new head', await page.evaluate(async (first) => {
    const lines = window.studio.face.overlay.geometry.getAttribute('position').array;
    const muscles = await (await fetch('/api/muscles')).json();
    const now = muscles.flatMap((m) => m.segments);
    return now.every((v, i) => Math.abs(v - lines[i]) < 1e-4) && now.some((v, i) => Math.abs(v - first[i]) > 1e-3);
  }, overlay0));
  const face2 = await page.screenshot({clip: headBox});
  const identityPixels = await pixelsChanged(face1, face2);
  check('the identity slider changes the face pixels', identityPixels > 0.01, `${(100 * identityPixels).toFixed(1)}% of the face's box`);
  // The panel with both groups open, tall enough to show them whole.
  await page.click('summary:has-text("Jaw")');
  await page.setViewportSize({width: 1100, height: 1500});
  await page.locator('#pose-identity input[data-name="identity_10"]').scrollIntoViewIfNeeded();
  await page.waitForFunction(() => !window.studio.face.dirty);
  await page.screenshot({path: path.join(work, 'pose-head.png')});
  await page.setViewportSize({width: 1100, height: 720});
  await page.click('summary:has-text("Jaw")');

  // A random identity from a seed sets every mode; the resets bring back the studio's head.
  await page.fill('#identity-seed', '7');
  await page.click('#identity-random');
  await settled(generation0 + 3);
  const drawn = await page.evaluate(() => window.studio.pose.head.identity);
  check('a random identity sets every mode', drawn.length > 10 && drawn.every(Number.isFinite), String(drawn.length));
  await page.click('#identity-reset');
  await settled(generation0 + 4);
  await page.click('#conformation-reset');
  await settled(generation0 + 5);
  check('the resets bring back the neutral head', maxDiff(rest0, await restOf()) < 1e-4, String(maxDiff(rest0, await restOf())));
  await page.selectOption('#deform-mode', 'server');
  await page.waitForFunction(() => window.studio.face.mode === 'server');
  // A refused head (400, the field named in the page's message) leaves the face's head and
  // puts the sliders back.
  await page.evaluate(() => { window.studio.pose.head.conformation.face_width = 9; window.studio.pose.requestHead(window.studio.pose.headBody()); });
  await page.waitForFunction(() => /head\.conformation\.face_width/.test(document.getElementById('message').textContent));
  await page.waitForFunction(() => window.studio.pose.headIdle());
  const refusedHead = await page.evaluate(() => ({generation: window.studio.pose.headGeneration,
    slider: document.querySelector('input[data-kind="conformation"][data-name="face_width"]').value}));
  check('a refused head changes nothing', refusedHead.generation === generation0 + 5 && Math.abs(Number(refusedHead.slider) - 1) < 0.002,
        JSON.stringify(refusedHead));

  // Say a sentence: the voice plays (Web Audio) and the face follows its clock.
  await page.click('#pose-reset');
  await page.click('nav button[data-panel="say"]');
  await page.fill('#say-text', 'Hello there, how are you today?');
  await page.click('#say-go');
  await page.waitForFunction(() => window.studio.speech.playing, null, {timeout: 20000});
  await page.waitForTimeout(700);
  await page.screenshot({path: path.join(work, 'say.png')});
  await page.waitForFunction(() => window.studio.speech.last, null, {timeout: 20000});
  const said = await page.evaluate(() => window.studio.speech.last);
  console.log('said:', JSON.stringify(said));
  measurements.say = said;
  check('animation as long as its audio', Math.abs(said.animationDuration - said.audioDuration) <= 1 / said.fps + 1e-3,
        `animation ${said.animationDuration.toFixed(3)} s, audio ${said.audioDuration.toFixed(3)} s`);
  check('the face ends on the last frame', said.lastFrame === said.frameCount - 1,
        `last frame ${said.lastFrame} of ${said.frameCount} (the last one drawn on the clock: ${said.lastTickFrame})`);
  check('playback ran on the audio clock', Math.abs(said.clockAtEnd - said.audioDuration) < 0.25,
        `clock ${said.clockAtEnd.toFixed(3)} s at the end`);

  // Timeline: a track, a key at 1.5 s (a click on its row), undo / redo, save, export.
  await page.click('nav button[data-panel="timeline"]');
  await page.fill('#tl-track-name', 'jaw_open');
  await page.click('#tl-add-track');
  await page.waitForFunction(() => window.studio.timeline.rows().length === 1);
  await page.fill('#tl-value', '0.8');
  const point = await page.evaluate(() => {
    const tl = window.studio.timeline;
    const r = tl.canvas.getBoundingClientRect();
    return {x: r.left + tl.x(1.5), y: r.top + 18 + 10};
  });
  await page.mouse.click(point.x, point.y);
  const keys = () => page.evaluate(() => window.studio.timeline.doc.layers[0].tracks[0].keys.map((k) => [k.t, k.v]));
  const added = await keys();
  check('a click on the track adds a key', added.length === 2 && Math.abs(added[1][0] - 1.5) < 0.02 && added[1][1] === 0.8,
        JSON.stringify(added));
  await page.click('#tl-undo');
  check('undo removes it', (await keys()).length === 1);
  await page.click('#tl-redo');
  check('redo brings it back', (await keys()).length === 2);
  await page.mouse.click(point.x, point.y);  // on the key: selects it
  await page.selectOption('#tl-key-interp', 'cubic');
  await page.evaluate(() => window.studio.timeline.setTime(1.5));
  await page.waitForTimeout(300);
  // A second layer, override at half weight, with a track of its own.
  await page.click('#tl-add-layer');
  await page.waitForFunction(() => window.studio.timeline.doc.layers.length === 2);
  await page.fill('#tl-layer-weight', '0.5');
  await page.press('#tl-layer-weight', 'Enter');
  await page.fill('#tl-track-name', 'au:12');
  await page.click('#tl-add-track');
  await page.waitForFunction(() => window.studio.timeline.rows().length === 2);
  await page.fill('#tl-path', 'scenes/test.json');
  await page.click('#tl-save');
  await page.waitForFunction(() => window.studio.timeline.saved, null, {timeout: 5000});
  const saved = JSON.parse(fs.readFileSync(path.join(project, 'scenes', 'test.json'), 'utf8'));
  const track = saved.layers[0].tracks.find((t) => t.name === 'jaw_open');
  const key = track && track.keys.find((k) => Math.abs(k.t - 1.5) < 0.02);
  const lips = saved.layers[1];
  check('the second layer is saved', lips && lips.name === 'lips' && lips.mode === 'override' &&
        lips.weight === 0.5 && lips.tracks[0].name === 'au:12', JSON.stringify(lips));
  check('the key is in the saved scene file', key && Math.abs(key.v - 0.8) < 1e-6 && key.interp === 'cubic', JSON.stringify(track));
  await page.fill('#tl-export-path', 'exports/test.glb');
  await page.click('#tl-export');
  await page.waitForFunction(() => window.studio.timeline.exported, null, {timeout: 20000});
  check('the export wrote its GLB', fs.existsSync(path.join(project, 'exports', 'test.glb')));
  await page.screenshot({path: path.join(work, 'timeline.png')});

  // Live: `facies live --no-stdin --ws 0` on an ephemeral port; the Live panel connects, a line
  // is sent over its WebSocket, and the page plays the frames and their sound in order while the
  // face moves. Rates and the clock's offsets are measured and printed, not asserted.
  {
    const liveServer = spawn(facies, ['live', '--no-stdin', '--ws', '0'], {stdio: ['ignore', 'ignore', 'pipe']});
    try {
      const address = await new Promise((resolve, reject) => {
        const lines = createInterface({input: liveServer.stderr});
        lines.on('line', (line) => { const m = line.match(/ws:\/\/[\d.]+:\d+\//); if (m) resolve(m[0]); });
        liveServer.once('exit', (code) => reject(new Error(`facies live exited with ${code}`)));
      });
      // The face at rest, and the mouth's pixels there.
      await page.evaluate(async () => {
        const {face, timeline, info} = window.studio;
        timeline.stop();
        face.submit(new Float32Array(info.params.length));
        await new Promise((done) => { const poll = () => (!face.inFlight && face.pending === null ? done() : setTimeout(poll, 10)); poll(); });
      });
      await page.waitForTimeout(200);
      const liveBox = await mouthBox();
      const rest = await page.screenshot({clip: liveBox});
      await page.click('nav button[data-panel="live"]');
      await page.fill('#live-address', address);
      await page.click('#live-connect');
      await page.waitForFunction(() => window.studio.live.stats.hello && window.studio.live.stats.frames > 30);
      await page.fill('#live-text', 'Hello there, I am a face made of muscles, speaking live.');
      await page.click('#live-send');
      // Screenshots of the mouth while the line is heard, until one differs from the rest pose.
      await page.waitForFunction(() => window.studio.live.shown && window.studio.live.shown.line === 1, null, {timeout: 20000});
      let moved = false, shots = 0;
      while (!moved && shots < 40 && await page.evaluate(() => window.studio.live.shown.line === 1)) {
        shots += 1;
        moved = !(await page.screenshot({clip: liveBox})).equals(rest);
      }
      await page.screenshot({path: path.join(work, 'live.png')});
      check('the mouth\'s pixels change while the live line is heard', moved, `${shots} screenshots`);
      // The line heard to its end (frames of line 0 again), then the stream's measurements.
      await page.waitForFunction(() => { const s = window.studio.live.stats; return s.speakingFrames > 0 && window.studio.live.shown.line === 0; }, null, {timeout: 30000});
      const live = await page.evaluate(async () => {
        const l = window.studio.live, s = l.stats;
        const t0 = performance.now(), frames0 = s.frames;
        await new Promise((done) => setTimeout(done, 1000));
        const framesPerSecond = (s.frames - frames0) / ((performance.now() - t0) / 1000);
        const status = document.getElementById('live-status').textContent;
        const result = {hello: !!s.hello, frames: s.frames, chunks: s.chunks, lines: s.lines.map((x) => x.text),
                        speakingFrames: s.speakingFrames, soundChunks: s.soundChunks, frameGaps: s.frameGaps,
                        orderErrors: s.orderErrors, underruns: s.underruns, framesShown: s.framesShown,
                        offsetMs: s.offsetMs, framesPerSecond, status};
        l.disconnect();
        return result;
      });
      measurements.live = live;
      console.log('live:', JSON.stringify(live));
      check('the Live panel got the hello, frames and their sound', live.hello && live.frames > 0 && live.chunks >= live.frames - 1,
            `${live.frames} frames, ${live.chunks} sound chunks`);
      check('frames came with no gap and each frame\'s sound after it', live.frameGaps === 0 && live.orderErrors === 0,
            `${live.frameGaps} gaps, ${live.orderErrors} out of order`);
      check('the line sent was said (its frames and a sound that is not silence)',
            live.lines.length === 1 && /speaking live/.test(live.lines[0]) && live.speakingFrames > 0 && live.soundChunks > 0,
            JSON.stringify(live.lines));
      check('the status line shows the stream', /frames\/s received/.test(live.status) && /A\/V offset/.test(live.status), live.status);
    } finally {
      liveServer.kill('SIGTERM');
    }
  }

  // Capture: a photo uploaded, two points clicked on it, the project saved and opened again.
  if (await page.evaluate(() => window.studio.info.capture)) {
    await page.click('nav button[data-panel="capture"]');
    await page.setInputFiles('#cap-upload', path.join(work, 'pose.png'));
    await page.waitForFunction(() => window.studio.capture.image !== null);
    await page.fill('#cap-refs', JSON.stringify({ref_a: [0, 0, 10], ref_b: [1, 2, 3]}));
    await page.dispatchEvent('#cap-refs', 'change');
    const photoBox = await page.locator('#photo').boundingBox();
    for (const [name, fx, fy] of [['ref_a', 0.3, 0.4], ['nose_tip', 0.42, 0.55]]) {
      await page.fill('#cap-point', name);
      await page.mouse.click(photoBox.x + fx * photoBox.width, photoBox.y + fy * photoBox.height);
    }
    const placed = await page.evaluate(() => window.studio.capture.doc.photos[0].points);
    await page.click('#cap-save');
    await page.waitForFunction(() => window.studio.capture.savedPath);
    const file = JSON.parse(fs.readFileSync(path.join(project, 'capture', 'project.json'), 'utf8'));
    check('two points placed by clicks', Object.keys(placed).length === 2 && placed.ref_a[0] > 0, JSON.stringify(placed));
    check('the capture project holds the photo and its points',
          file.photos.length === 1 && file.photos[0].image === 'pose.png' &&
          JSON.stringify(file.photos[0].points) === JSON.stringify(placed) && file.reference_points.ref_a[2] === 10,
          JSON.stringify(file.photos));
    await page.evaluate(() => { window.studio.capture.doc.photos = []; });
    await page.click('#cap-open');
    await page.waitForFunction(() => window.studio.capture.doc.photos.length === 1);
    check('the capture project round-trips', JSON.stringify(await page.evaluate(() => window.studio.capture.doc.photos[0].points)) === JSON.stringify(placed));
    await page.screenshot({path: path.join(work, 'capture-points.png')});
    await page.click('#cap-calibrate');
    await page.waitForFunction(() => document.getElementById('cap-report').textContent.length > 0);
    const refused = await page.textContent('#cap-report');
    check('calibrating two points names the problem', /at least 6 reference points/.test(refused), refused);

    // A synthetic project: eight reference points and the head's 68 landmarks seen by three
    // cameras (known), calibrated to ~0 px and reconstructed.
    await page.fill('#cap-path', 'capture/synthetic.json');
    await page.evaluate(() => {
      const {face, info, capture} = window.studio;
      const a = face.rest;
      const refs = {};
      for (let i = 0; i < 8; ++i) refs['ref_' + i] = [((i * 37) % 23) - 11, ((i * 53) % 29) - 14, ((i * 71) % 19) - 4];
      const photos = [['front', 0], ['left', 0.5], ['right', -0.5]].map(([name, angle]) => {
        const c = Math.cos(angle), s = Math.sin(angle);
        const project = ([x, y, z]) => {  // y down, looking at the face (+z) from 80 in front
          const xr = c * x + s * z, zr = -s * x + c * z;
          const X = xr, Y = -y + 10, Z = -zr + 80;
          return [1500 * X / Z + 640, 1500 * Y / Z + 480];
        };
        const points = {};
        for (const [n, x] of Object.entries(refs)) points[n] = project(x);
        for (const l of info.mesh.landmarks) points[l.name] = project([a[3 * l.vertex], a[3 * l.vertex + 1], a[3 * l.vertex + 2]]);
        return {name, points};
      });
      capture.doc = {facies_capture: 1, reference_points: refs, photos};
      document.getElementById('cap-refs').value = JSON.stringify(refs);
    });
    await page.click('#cap-calibrate');
    await page.waitForFunction(() => /px RMS/.test(document.getElementById('cap-report').textContent));
    const report = await page.textContent('#cap-report');
    const rms = [...report.matchAll(/([\d.]+) px RMS/g)].map((m) => parseFloat(m[1]));
    check('the synthetic cameras calibrate to ~0 px', rms.length === 3 && rms.every((r) => r < 0.01), report);
    await page.click('#cap-reconstruct');
    await page.waitForFunction(() => !document.getElementById('cap-back').classList.contains('hidden'), null, {timeout: 30000});
    check('the reconstructed head is written', fs.existsSync(path.join(project, 'capture', 'head.glb')));
    await page.waitForTimeout(500);
    await page.screenshot({path: path.join(work, 'capture-head.png')});
  }

  // Chrome logs every reply with an error status as a console error: the refused calibration
  // above (400) is one, on purpose. Anything else is a script error.
  const scriptErrors = errors.filter((e) => !/^Failed to load resource: the server responded with a status of 400/.test(e));
  check('no script errors', scriptErrors.length === 0, scriptErrors.join(' | '));
} finally {
  fs.writeFileSync(path.join(work, 'measurements.json'), JSON.stringify(measurements, null, 1));
  await browser.close();
  server.kill('SIGTERM');
}
console.log(failures.length ? `${failures.length} failed` : 'all passed');
process.exit(failures.length ? 1 : 0);
