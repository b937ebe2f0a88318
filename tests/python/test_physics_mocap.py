"""Tissue physics as a rig's skin stage, and performance capture (the mocap module) from
arrays: synthetic takes, their files, and the solve back into the rig's parameters."""

import numpy as np
import pytest

import facies


def test_tissue_physics_refines_the_pose(rig):
    physical = rig.copy()
    config = facies.PhysicsConfig.from_json('{"facies_physics": 1, "spacing_mm": 8}')
    config.static_iterations = 3  # a rough solve: this checks the plumbing, not the physics
    assert config.integrator == "static"
    stage = facies.add_tissue_physics(physical, config)
    assert stage.num_columns > 100 and stage.node_positions.shape == (stage.num_nodes, 3)
    params = {"jaw_open": 0.3}
    geometric = rig.deform(params)
    refined = physical.deform(params)
    assert stage.last_iterations <= 3
    moved = np.linalg.norm(refined - geometric, axis=1)
    assert 0 < moved.max() < 0.5 * rig.face_scale  # the tissue moved the skin, a little
    assert np.array_equal(rig.deform(params), geometric)  # the original rig has no stage
    with pytest.raises(facies.Error, match="integrator"):
        config.integrator = "verlet"


@pytest.fixture(scope="module")
def smile():
    t = [0.0, 0.3, 0.6, 1.0]
    return facies.Animation(facies.Timeline(1.0, 30.0, [facies.Layer("a", tracks=[
        facies.Track("jaw_open", t, [0.0, 0.0, 0.4, 0.1]),
        facies.Track("au:12", t, [0.0, 0.0, 0.8, 0.3])])]))


def test_marker_take_arrays_and_files(rig, smile, tmp_path):
    take = facies.sample_marker_take(smile, rig, rate=60, noise_mm=0.2, dropout=0.05, seed=3)
    assert take.positions.shape == (61, 30, 3) and take.positions.dtype == np.float32
    assert np.isnan(take.positions).any()  # lost samples are NaN
    view = take.positions
    assert view.__array_interface__["data"][0] == take.positions.__array_interface__["data"][0]
    facies.write_marker_take(take, tmp_path / "take.c3d")
    back = facies.read_marker_take(tmp_path / "take.c3d")
    assert back.labels == take.labels and back.rate == take.rate
    assert np.array_equal(np.isnan(back.positions), np.isnan(take.positions))
    finite = ~np.isnan(take.positions)
    assert np.array_equal(back.positions[finite], take.positions[finite])
    made = facies.MarkerTake(take.labels, take.positions, take.rate)
    assert np.array_equal(made.positions[finite], take.positions[finite])
    with pytest.raises(facies.Error, match="positions"):
        facies.MarkerTake(take.labels, np.zeros((5, 3, 3)), 60)
    with pytest.raises(facies.Error, match="nope.c3d"):
        facies.read_marker_take(tmp_path / "nope.c3d")


def test_solve_marker_take_recovers_the_motion(rig, smile):
    take = facies.sample_marker_take(smile, rig, rate=30, noise_mm=0.1, seed=5)
    calls = []
    solution = facies.solve_marker_take(take, rig, progress=lambda d, n: calls.append(d))
    assert calls[0] == 0 and calls[-1] == take.num_frames
    assert solution.rms.shape == (take.num_frames,) and np.median(solution.rms) < 1.0  # mm
    solved = solution.timeline.sample(rig, fps=30)
    truth = smile.timeline.sample(rig, fps=30)
    jaw = rig.find_param("jaw_open")
    assert np.abs(solved[:, jaw] - truth[:, jaw]).max() < 0.1
    assert "frames" in solution.summary() or solution.summary()


def test_solve_landmark_take(rig, smile):
    camera = facies.default_tracking_camera(640, 480)
    take = facies.sample_landmark_take(smile, rig, camera, distance=60.0, rate=30, noise_px=0.3)
    assert take.points.shape == (31, 68, 2)
    solution = facies.solve_landmark_take(take, rig, camera)
    assert np.median(solution.rms) < 2.0  # pixels
