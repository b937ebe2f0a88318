"""Meshes, audio and cameras as arrays: views without copies where promised, clear errors."""

import numpy as np
import pytest

import facies


def test_builtin_head_shapes():
    head = facies.builtin_head()
    assert head.vertices.shape == (26719, 3) and head.vertices.dtype == np.float32
    assert head.num_faces == 26384
    assert len(head.landmarks) == 68
    assert head.part("face").role == "face"
    assert head.meters_per_unit == pytest.approx(0.01)


def test_vertices_are_a_view_of_the_mesh():
    mesh = facies.Mesh(np.eye(3, dtype=np.float32), [[0, 1, 2]])
    a = mesh.vertices
    b = mesh.vertices
    assert a.__array_interface__["data"][0] == b.__array_interface__["data"][0]
    a[0, 0] = 7.0
    assert mesh.vertices[0, 0] == 7.0
    del mesh  # the view keeps the mesh alive
    assert a[0, 0] == 7.0


def test_mesh_file_round_trip(tmp_path):
    vertices = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 1]], np.float32)
    mesh = facies.Mesh(vertices, [[0, 1, 2, 3], [0, 1, 4]])
    path = tmp_path / "m.obj"
    mesh.save(path)
    back = facies.load_mesh(str(path))
    assert np.array_equal(back.vertices, vertices)
    faces = back.faces
    assert isinstance(faces, list) and [list(f) for f in faces] == [[0, 1, 2, 3], [0, 1, 4]]
    assert back.triangles().shape == (3, 3)


def test_bad_input_raises():
    with pytest.raises(facies.Error, match=r"\(n, 3\)"):
        facies.Mesh(np.zeros((4, 2)), None)
    with pytest.raises(facies.Error):
        facies.Mesh(np.zeros((3, 3)), [[0, 1, 5]])  # index out of range
    with pytest.raises(facies.Error, match="nope.obj"):
        facies.load_mesh("nope.obj")
    assert issubclass(facies.Error, ValueError)
    mesh = facies.Mesh(np.zeros((3, 3)), [[0, 1, 2]])
    with pytest.raises(facies.Error, match="3 rows"):
        mesh.vertices = np.zeros((4, 3))
    with pytest.raises(facies.Error, match="no part"):
        mesh.part("nose")


def test_audio_samples_are_a_view():
    audio = facies.Audio(np.linspace(-1, 1, 100, dtype=np.float32), 16000)
    s = audio.samples
    s[0] = 0.25
    assert audio.samples[0] == 0.25
    assert audio.duration == pytest.approx(100 / 16000)
    with pytest.raises(facies.Error, match="sample_rate"):
        facies.Audio(np.zeros(10), 0)


def test_camera_projects_like_its_matrix():
    camera = facies.Camera.look_at(800, 800, 320, 240, eye=[0, 0, 50], target=[0, 0, 0])
    points = np.array([[1.0, 2.0, 0.0], [-3.0, 1.0, 4.0]])
    pixels = camera.project(points)
    homogeneous = camera.projection() @ np.c_[points, np.ones(2)].T
    assert np.allclose(pixels, (homogeneous[:2] / homogeneous[2]).T)
    assert np.allclose(camera.centre(), [0, 0, 50])
