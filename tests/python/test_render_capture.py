"""Rendering into (H, W, 3) uint8 arrays, and capture: calibration from reference points,
triangulation, and a personal head from a capture project."""

import json

import numpy as np
import pytest

import facies

render_only = pytest.mark.skipif(not facies.with_render, reason="built without render")
capture_only = pytest.mark.skipif(not facies.with_capture, reason="built without capture")


@pytest.fixture(scope="module")
def renderer():
    return facies.Renderer()


@render_only
def test_render_to_an_array(rig, renderer, tmp_path):
    head = rig.rest
    image = renderer.render(head, width=96, height=80, camera="front")
    assert image.shape == (80, 96, 3) and image.dtype == np.uint8 and image.flags.owndata is False
    # The nose tip is drawn where the frame camera projects it, over the background.
    camera = facies.frame_camera(head, width=96, height=80, camera="front")
    nose = head.vertices[head.landmarks["nose_tip"]]
    x, y = camera.project(nose[None].astype(float))[0].astype(int)
    assert np.abs(image[y, x].astype(int) - image[2, 2].astype(int)).sum() > 30
    # Posed vertices draw another picture.
    open_mouth = renderer.render(head, rig.deform({"jaw_open": 1.0}), width=96, height=80,
                                 camera="front")
    assert not np.array_equal(open_mouth, image)
    facies.write_png(image, tmp_path / "head.png")
    assert np.array_equal(facies.read_image(tmp_path / "head.png"), image)
    with pytest.raises(facies.Error, match="width"):
        renderer.render(head, width=4)
    with pytest.raises(facies.Error, match="rows"):
        renderer.render(head, np.zeros((10, 3), np.float32))
    with pytest.raises(facies.Error):
        renderer.render(head, camera="above")


@render_only
def test_both_backends_draw_the_same_head(rig):
    cpu = facies.Renderer(backend="cpu", threads=1)
    assert cpu.backend == "cpu" and "CPU rasterizer" in cpu.description
    gl = facies.Renderer(backend="gl")
    assert gl.backend == "gl"
    a = cpu.render(rig.rest, width=96, height=80).astype(int)
    b = gl.render(rig.rest, width=96, height=80).astype(int)
    assert np.abs(a - b).mean() < 2.0
    assert facies.Renderer().backend in ("gl", "cpu")
    with pytest.raises(facies.Error, match="unknown render backend 'vulkan'"):
        facies.Renderer(backend="vulkan")


def cameras_around(centre, distance, yaws):
    cams = []
    for yaw in np.radians(yaws):
        eye = centre + distance * np.array([np.sin(yaw), 0.1, np.cos(yaw)])
        cams.append(facies.Camera.look_at(1200, 1200, 640, 480, eye=eye, target=centre))
    return cams


@capture_only
def test_calibrate_and_triangulate():
    rng = np.random.default_rng(1)
    truth = cameras_around(np.zeros(3), 60.0, [-30, 10, 40])
    points = rng.uniform(-10, 10, (20, 3))
    camera, summary = facies.calibrate_camera(points, truth[0].project(points))
    assert summary["final_rms"] < 1e-3
    assert np.allclose(camera.projection() / np.linalg.norm(camera.projection()),
                       truth[0].projection() / np.linalg.norm(truth[0].projection()), atol=1e-6)
    pixels = np.stack([c.project(points) for c in truth], axis=1)  # (N, C, 2)
    assert np.allclose(facies.triangulate(truth, pixels), points, atol=1e-6)
    one = facies.triangulate_point(truth, [0, 1, 2], pixels[3])
    assert np.allclose(one["point"], points[3], atol=1e-6) and one["rms"] < 1e-6
    with pytest.raises(facies.Error, match="six|6"):
        facies.calibrate_camera(points[:4], truth[0].project(points[:4]))
    with pytest.raises(facies.Error, match="pixels"):
        facies.triangulate(truth, pixels[:, :2])


@capture_only
def test_reconstruct_a_head_from_a_capture_project():
    head = facies.builtin_head()
    centre = head.vertices[head.part("face").vertices].mean(axis=0).astype(float)
    cams = cameras_around(centre, 80.0, [-35, 0, 35])
    rng = np.random.default_rng(2)
    references = centre + rng.uniform(-15, 15, (12, 3))
    landmarks = {name: head.vertices[v].astype(float) for name, v in head.landmarks.items()}
    photos = []
    for i, cam in enumerate(cams):
        measured = {f"ref{j}": cam.project(p[None])[0].tolist() for j, p in enumerate(references)}
        for name, p in landmarks.items():
            measured[name] = cam.project(p[None])[0].tolist()
        photos.append({"name": f"view{i}", "points": measured})
    project = facies.CaptureProject.parse(json.dumps({
        "facies_capture": 1, "photos": photos,
        "reference_points": {f"ref{j}": p.tolist() for j, p in enumerate(references)}}))
    solved = facies.solve_capture(project)
    assert np.allclose(solved["points"]["nose_tip"], landmarks["nose_tip"], atol=1e-3)
    mesh, texture, summary = facies.reconstruct_head(project)
    assert texture is None and summary["landmarks"] == 68
    face = head.part("face").vertices
    error_mm = 10 * np.sqrt(np.mean(np.sum((mesh.vertices[face] - head.vertices[face]) ** 2, 1)))
    assert error_mm < 2.0
    with pytest.raises(facies.Error):
        facies.CaptureProject.parse('{"facies_capture": 1, "photos": 3}')
