# %% [markdown]
# # A tour of facies from Python
# Poses the built-in head, speaks a line, renders a frame of it, and plots a muscle's
# activation over the line next to the audio waveform. Run it as a script
# (`PYTHONPATH=build/python python3 examples/python/01_tour.py [OUT_DIR]`) or cell by cell
# (`# %%`) in an editor that runs cells. It writes tour_pose.png, tour_speech.png and
# tour_plot.png to OUT_DIR (default: out/).

# %%
import os
import sys

import matplotlib

if "ipykernel" not in sys.modules:
    matplotlib.use("Agg")  # no display needed when run as a script
import matplotlib.pyplot as plt
import numpy as np

import facies

out_dir = sys.argv[1] if len(sys.argv) > 1 else "out"
os.makedirs(out_dir, exist_ok=True)

# %% [markdown]
# ## Pose
# The default rig on the built-in head (centimetres). A pose is an array of the rig's
# parameters, built here from expressions: a FACS action unit, an emotion, an ARKit shape.

# %%
rig = facies.default_rig()
print(rig, "-", len(rig.param_names), "parameters, e.g.", rig.param_names[:3])
params = rig.expression(emotions={"happiness": 0.8}, arkit={"jawOpen": 0.2})
vertices = rig.deform(params)  # (V, 3) float32
moved = np.linalg.norm(vertices - rig.rest_vertices, axis=1)
print(f"happiness moves {np.count_nonzero(moved > 1e-4)} vertices, up to {moved.max():.2f} cm")

# %% [markdown]
# ## Speak
# espeak-ng says the line; the phonemes become visemes and a coarticulated timeline of the
# rig's parameters.

# %%
said = facies.speak("Hello there, I am a face made of muscles.", voice="en-us")
print(f"{said.duration:.2f} s of audio at {said.sample_rate} Hz,",
      len(said.phonemes), "phonemes:", " ".join(p.ipa or "_" for p in said.phonemes[:12]), "...")
frames = said.timeline.sample(rig, fps=60)  # (frames, params) float32
times = np.arange(len(frames)) / 60.0

# %% [markdown]
# ## Render
# The pose, and the frame of the line where the mouth opens widest, into (H, W, 3) arrays.

# %%
renderer = facies.Renderer()
head = rig.rest
pose_image = renderer.render(head, vertices, width=384, height=384, camera="face")
jaw = rig.find_param("jaw_open")
widest = int(np.argmax(frames[:, jaw]))
speech_image = renderer.render(head, rig.deform(frames[widest]), width=384, height=384,
                               camera="face")
facies.write_png(pose_image, os.path.join(out_dir, "tour_pose.png"))
facies.write_png(speech_image, os.path.join(out_dir, "tour_speech.png"))

# %% [markdown]
# ## Plot
# A lip muscle's activation and the jaw over the line, under the waveform, with the visemes.

# %%
muscle = "orbicularis_oris"
fig, (ax_audio, ax_curve, ax_image) = plt.subplots(
    1, 3, figsize=(14, 3.6), gridspec_kw={"width_ratios": [2, 2, 1]})
audio_t = np.arange(len(said.samples)) / said.sample_rate
ax_audio.plot(audio_t, said.samples, lw=0.4, color="0.3")
peak = np.abs(said.samples).max()
for i, segment in enumerate(s for s in said.visemes if s.viseme != "sil"):
    ax_audio.text(segment.start, (0.95 - 0.12 * (i % 2)) * peak, segment.viseme, fontsize=6)
ax_audio.set(title="audio", xlabel="s")
ax_curve.plot(times, frames[:, rig.find_param(muscle)], label=muscle)
ax_curve.plot(times, frames[:, jaw], label="jaw_open")
ax_curve.axvline(times[widest], color="0.6", ls=":")
ax_curve.set(title="rig parameters", xlabel="s", ylim=(0, 1))
ax_curve.legend(fontsize=7)
ax_image.imshow(speech_image)
ax_image.set(title=f"frame at {times[widest]:.2f} s")
ax_image.axis("off")
fig.tight_layout()
fig.savefig(os.path.join(out_dir, "tour_plot.png"), dpi=100)
print("wrote", ", ".join(os.path.join(out_dir, f) for f in
                         ("tour_pose.png", "tour_speech.png", "tour_plot.png")))
