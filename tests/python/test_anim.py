"""Timelines from Python: built from arrays, sampled to (frames, params) arrays equal to the
C++ sampler's bit for bit, and written and read in every animation format."""

import json

import numpy as np
import pytest

import facies
from conftest import read_f32


def make_timeline(duration=2.0):
    t = np.linspace(0.0, duration, 9)
    return facies.Timeline(duration, 30.0, [
        facies.Layer("base", "additive", tracks=[
            facies.Track("jaw_open", t, 0.5 * np.sin(t) ** 2, "cubic"),
            facies.Track("au:12", [0.0, 1.0, duration], [0.0, 1.0, 0.2]),
        ]),
        facies.Layer("blink", "override", tracks=[
            facies.Track("eyelid_blink_left", [facies.Key(0.5, 0.0, "step"), facies.Key(0.6, 1.0)]),
        ]),
    ])


def test_build_and_evaluate():
    track = facies.Track("jaw_open", [0.0, 1.0], [0.0, 1.0])
    assert track.evaluate(0.25) == pytest.approx(0.25)
    values = track.evaluate(np.array([0.0, 0.5, 2.0]))
    assert values.dtype == np.float32 and np.allclose(values, [0.0, 0.5, 1.0])
    timeline = make_timeline()
    assert [layer.name for layer in timeline.layers] == ["base", "blink"]
    assert timeline.layers[0].tracks[0].keys[0].interpolation == "cubic"
    with pytest.raises(facies.Error, match="key 1"):
        facies.Track("x", [1.0, 0.5], [0.0, 1.0])  # times out of order
    with pytest.raises(facies.Error):
        facies.Track("x", [0.0, 1.0], [0.0])


def test_sample_equals_cpp_bit_for_bit(rig, reference, tmp_path):
    timeline = make_timeline()
    facies.write_timeline(timeline, tmp_path / "t.json")
    reference("sample", tmp_path / "t.json", 30, tmp_path / "frames.f32")
    expected = read_f32(tmp_path / "frames.f32").reshape(-1, rig.num_params)
    frames = timeline.sample(rig)
    assert frames.shape == (61, rig.num_params) and frames.dtype == np.float32
    assert np.array_equal(frames.view(np.uint32), expected.view(np.uint32))
    sampler = facies.TimelineSampler(timeline, rig)
    assert np.array_equal(sampler.sample_frames(), frames)
    assert np.array_equal(sampler.sample(1.0), frames[30])
    assert sampler.times()[30] == 1.0 and sampler.num_frames(60) == 121


def test_progress_callback_and_its_exception(rig):
    calls = []
    facies.TimelineSampler(make_timeline(20.0), rig).sample_frames(
        progress=lambda done, total: calls.append((done, total)))
    assert calls[-1] == (601, 601) and len(calls) >= 2

    def stop(done, total):
        raise KeyboardInterrupt("stop")

    with pytest.raises(KeyboardInterrupt):
        make_timeline(20.0).sample(rig, progress=stop)


def test_bad_timelines_raise(rig):
    bad = facies.Timeline(1.0, 30.0, [facies.Layer("x", tracks=[facies.Track("chin_wag", [0], [1])])])
    with pytest.raises(facies.Error, match="chin_wag"):
        bad.sample(rig)
    with pytest.raises(facies.Error):
        make_timeline().sample(rig, fps=0)
    with pytest.raises(facies.Error, match="facies_timeline|expected"):
        facies.Timeline.from_json('{"facies_timeline": 99}')


def test_every_format_round_trip(rig, tmp_path):
    timeline = make_timeline()
    assert facies.Timeline.from_json(timeline.to_json()) == timeline
    animation = facies.Animation(timeline)
    names = {f["names"][0] for f in facies.animation_formats()}
    assert {"glb", "json", "csv", "pc2"} <= names
    for name in ("json", "glb", "gltf"):
        path = tmp_path / f"a.{name}"
        files, description = facies.write_animation(animation, rig, path)
        assert files == [str(path)] and description
        back = facies.read_animation(path, rig)
        assert back.timeline.duration == pytest.approx(timeline.duration)
        assert np.allclose(back.timeline.sample(rig), timeline.sample(rig), atol=2e-3)
    # ARKit CSV (retargeted onto ARKit's 52) and PC2 (posed vertex caches) are written.
    facies.write_animation(animation, rig, tmp_path / "a.csv")
    assert facies.read_arkit_csv(tmp_path / "a.csv").layers
    files, _ = facies.write_animation(animation, rig, tmp_path / "a.pc2", fps=10)
    assert (tmp_path / "a.pc2").stat().st_size > 21 * rig.num_vertices * 12
    with pytest.raises(facies.Error, match="a.xyz"):
        facies.write_animation(animation, rig, tmp_path / "a.xyz")


def test_life_layer_is_seeded():
    a = facies.life_layer(10.0, seed=4)
    b = facies.life_layer(10.0, seed=4)
    assert a == b and [t.name for t in a.tracks][0] == "au:45"
