"""The package itself: the stubs match the built module, the docstrings say units and
shapes, the example tour runs, the calibration from example shapes is reachable."""

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import facies

SOURCE = pathlib.Path(os.environ.get("FACIES_SOURCE_DIR", pathlib.Path(__file__).parents[2]))


@pytest.mark.skipif(not (facies.with_speech and facies.with_render and facies.with_capture),
                    reason="the committed stubs are those of a build with every module")
def test_committed_stubs_are_the_generated_ones():
    built = pathlib.Path(facies.__file__).parent / "_facies.pyi"
    committed = SOURCE / "python" / "facies" / "_facies.pyi"
    assert built.exists(), "the build generates the stubs (python/stubgen.py)"
    assert built.read_text() == committed.read_text(), (
        f"python/facies/_facies.pyi is stale: cp {built} {committed}")


def test_docstrings_say_units_and_shapes():
    assert "(frames, P) float32" in facies.TimelineSampler.sample_frames.__doc__
    assert "(H, W, 3) uint8" in (facies.Renderer.render.__doc__ if facies.with_render else "(H, W, 3) uint8")
    assert "(V, 3) float32 positions" in facies.Mesh.vertices.__doc__
    assert facies.__version__


def test_every_capability_is_there():
    for name in ("load_mesh", "builtin_head", "MorphableHead", "apply_conformation", "Rig",
                 "Timeline", "TimelineSampler", "read_animation", "write_animation",
                 "solve_marker_take", "solve_landmark_take", "add_tissue_physics"):
        assert hasattr(facies, name), name
    if facies.with_speech:
        assert callable(facies.speak) and facies.voices()
    if facies.with_capture:
        for name in ("calibrate_camera", "triangulate", "reconstruct_head", "calibrate_rig"):
            assert hasattr(facies, name), name


@pytest.mark.skipif(not facies.with_capture, reason="built without calibrate")
def test_calibration_from_example_shapes():
    head = facies.builtin_head()
    examples = facies.read_example_shapes(
        os.path.join(facies.data_dir(), "ict-facekit", "expression_shapes.json"), head)
    smile = [e for e in examples if e.label == "mouthSmile_L"]
    assert smile and smile[0].offsets.shape == (head.num_vertices, 3)
    seed = facies.RigSpec.read(os.path.join(facies.data_dir(), "rigs", "ict_seed.json"))
    costs = []
    spec, summary = facies.calibrate_rig(seed, head, smile, max_iterations=2, fit_geometry=False,
                                         progress=lambda i, cost: costs.append(cost))
    assert summary.final_cost < summary.initial_cost and costs[0] == summary.initial_cost
    assert "mouthSmile_L" in summary.table()
    calibrated = facies.Rig(spec)
    assert calibrated.num_params == len(calibrated.param_names)
    with pytest.raises(facies.Error):
        facies.read_example_shapes(os.path.join(facies.data_dir(), "nope.json"), head)


@pytest.mark.skipif(not (facies.with_speech and facies.with_render), reason="speech and render")
def test_the_tour_runs(tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    run = subprocess.run([sys.executable, str(SOURCE / "examples" / "python" / "01_tour.py"),
                          str(tmp_path)], env=env, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    for name in ("tour_pose.png", "tour_speech.png", "tour_plot.png"):
        assert (tmp_path / name).stat().st_size > 1000
    image = facies.read_image(tmp_path / "tour_speech.png")
    assert image.shape == (384, 384, 3)
