// The Say panel: the server speaks the line (Speak) and returns its WAV and the timeline
// sampled into rig parameters; the page plays the voice with Web Audio and poses the face
// from the audio clock (AudioContext.currentTime), so face and voice cannot drift apart.
import {postJson, reportError, say as tell} from '/api.js';

function base64Bytes(text) {
  const binary = atob(text);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
  return bytes.buffer;
}

export class SayPanel {
  constructor(info, face, timeline) {
    this.info = info;
    this.face = face;
    this.timeline = timeline;
    this.line = null;
    this.playing = null;
    this.last = null;  // what the last playback measured (for the tests and the stats line)
    const emotion = document.getElementById('say-emotion');
    for (const e of info.emotions) emotion.add(new Option(e, e));
    const rate = document.getElementById('say-rate');
    rate.addEventListener('input', () => { document.getElementById('say-rate-out').textContent = rate.value; });
    document.getElementById('say-go').addEventListener('click', () => this.speak());
    document.getElementById('say-replay').addEventListener('click', () => this.play());
    document.getElementById('say-to-timeline').addEventListener('click', () => {
      if (this.line) this.timeline.load(this.line.timeline, 'the line said');
    });
  }

  async speak() {
    const button = document.getElementById('say-go');
    button.disabled = true;
    try {
      const line = await postJson('/api/say', {
        text: document.getElementById('say-text').value,
        voice: document.getElementById('say-voice').value,
        rate: parseInt(document.getElementById('say-rate').value, 10),
        emotion: document.getElementById('say-emotion').value,
        intensity: parseFloat(document.getElementById('say-intensity').value)});
      this.context = this.context || new AudioContext();
      line.buffer = await this.context.decodeAudioData(base64Bytes(line.wav));
      delete line.wav;
      const n = this.info.params.length;
      line.values = [];
      for (let f = 0; f < line.frame_count; ++f) line.values.push(Float32Array.from(line.frames.slice(f * n, (f + 1) * n)));
      delete line.frames;
      this.line = line;
      this.timeline.setStrips(line.visemes, line.cues, line.audio_duration);
      document.getElementById('say-info').textContent =
          `${line.audio_duration.toFixed(2)} s of speech, ${line.frame_count} frames at ${line.fps} fps, ` +
          `${line.visemes.length} visemes, ${line.cues.length} mouth cues` +
          (line.notes.length ? ` (${line.notes.join('; ')})` : '');
      document.getElementById('say-replay').disabled = false;
      document.getElementById('say-to-timeline').disabled = false;
      this.play();
    } catch (error) {
      reportError(error);
    } finally {
      button.disabled = false;
    }
  }

  play() {
    const line = this.line;
    if (!line) return;
    if (this.playing) this.playing.source.stop();
    this.timeline.stop();
    const context = this.context;
    if (context.state === 'suspended') context.resume();
    const source = context.createBufferSource();
    source.buffer = line.buffer;
    source.connect(context.destination);
    const start = context.currentTime + 0.05;
    source.start(start);
    const playing = {source, start, framesShown: 0, lastFrame: -1};
    this.playing = playing;
    this.last = null;
    const tick = () => {
      if (this.playing !== playing) return;
      const t = context.currentTime - start;
      const frame = Math.max(0, Math.min(line.values.length - 1, Math.round(t * line.fps)));
      if (frame !== playing.lastFrame) {
        playing.lastFrame = frame;
        playing.framesShown += 1;
        this.face.submit(line.values[frame]);
        this.face.showActivation(line.values[frame]);
        this.timeline.setPlayhead(Math.max(0, t));
      }
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
    source.onended = () => {
      if (this.playing !== playing) return;
      this.playing = null;
      // The clock has passed the last frame (a slow page may have skipped the frames between).
      this.face.submit(line.values[line.values.length - 1]);
      const lastTickFrame = playing.lastFrame;
      playing.lastFrame = line.values.length - 1;
      this.last = {lastTickFrame, audioDuration: line.buffer.duration, animationDuration: line.duration,
                   frameCount: line.frame_count, fps: line.fps,
                   lastFrame: playing.lastFrame, framesShown: playing.framesShown,
                   clockAtEnd: context.currentTime - start};
      tell(`said: ${line.audio_duration.toFixed(2)} s of audio, ${line.duration.toFixed(2)} s of animation`);
    };
  }
}
