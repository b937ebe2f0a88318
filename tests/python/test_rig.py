"""The rig from Python: the same deformation as C++ bit for bit, no copies where promised,
clear errors for bad parameters, and the GIL released while it deforms."""

import sys
import threading
import time

import numpy as np
import pytest

import facies
from conftest import pose_params, read_f32


def data_pointer(array):
    return array.__array_interface__["data"][0]


def test_parameters_and_limits(rig):
    names = rig.param_names
    assert len(names) == rig.num_params == rig.limits.shape[0]
    assert rig.limits.dtype == np.float32 and rig.limits.shape[1] == 2
    assert names[rig.find_param("jaw_open")] == "jaw_open"
    assert rig.find_param("nope") == -1
    assert np.array_equal(rig.neutral(), np.zeros(rig.num_params, np.float32))
    stages = [stage for stage, _, _ in rig.param_layout]
    assert stages[:2] == ["muscles", "jaw"]


def test_deform_equals_cpp_bit_for_bit(rig, reference, tmp_path):
    params = pose_params(rig)
    params.tofile(tmp_path / "params.f32")
    reference("deform", tmp_path / "params.f32", tmp_path / "out.f32")
    expected = read_f32(tmp_path / "out.f32").reshape(-1, 3)
    got = rig.deform(params)
    assert got.shape == (rig.num_vertices, 3) and got.dtype == np.float32
    assert np.array_equal(got.view(np.uint32), expected.view(np.uint32))
    assert not np.array_equal(got, rig.rest_vertices)  # it moved


def test_deform_into_its_own_buffer_without_copy(rig):
    params = pose_params(rig)
    buffer = rig.deform(rig.neutral())
    pointer = data_pointer(buffer)
    result = rig.deform(params, out=buffer)
    assert result is buffer and data_pointer(buffer) == pointer
    assert np.array_equal(buffer, rig.deform(params))
    # Any float32 (V, 3) buffer works too (filled with one copy).
    foreign = np.zeros((rig.num_vertices, 3), np.float32)
    assert rig.deform(params, out=foreign) is foreign
    assert np.array_equal(foreign, buffer)


def test_rest_vertices_is_a_read_only_view(rig):
    a, b = rig.rest_vertices, rig.rest_vertices
    assert data_pointer(a) == data_pointer(b)
    with pytest.raises(ValueError):
        a[0, 0] = 1.0


def test_params_by_name_and_pool(rig):
    by_name = rig.deform({"jaw_open": 0.5, "zygomaticus_major_left": 0.8})
    params = rig.neutral()
    params[rig.find_param("jaw_open")] = 0.5
    params[rig.find_param("zygomaticus_major_left")] = 0.8
    assert np.array_equal(by_name, rig.deform(params))
    pool = facies.ThreadPool(2)
    assert np.array_equal(rig.deform(params, pool=pool), by_name)
    batch = np.stack([rig.neutral(), params])
    many = rig.deform_many(batch)
    assert many.shape == (2, rig.num_vertices, 3)
    assert np.array_equal(many[1], by_name) and np.array_equal(many[0], rig.rest_vertices)


def test_bad_parameters_raise(rig):
    with pytest.raises(facies.Error, match=r"got 3 rig parameters, the rig has \d+"):
        rig.deform(np.zeros(3))
    params = rig.neutral()
    params[rig.find_param("jaw_open")] = 7.0
    with pytest.raises(facies.Error, match="jaw_open = 7.* is outside"):
        rig.deform(params)
    params[rig.find_param("jaw_open")] = np.nan
    with pytest.raises(facies.Error, match="jaw_open"):
        rig.deform(params)
    with pytest.raises(facies.Error, match="no parameter 'chin_wag'"):
        rig.deform({"chin_wag": 1.0})
    with pytest.raises(facies.Error, match="1-D"):
        rig.deform(np.zeros((2, 2)))
    with pytest.raises(facies.Error, match="out: expected"):
        rig.deform(rig.neutral(), out=np.zeros((rig.num_vertices, 3)))  # float64
    with pytest.raises(facies.Error, match=r"params\[1\]"):
        rig.deform_many(np.stack([rig.neutral(), params]))
    with pytest.raises(facies.Error):
        facies.Rig(facies.RigSpec.parse('{"facies_rig": 1, "muscles": [{"name": "m"}]}'))


def test_expressions(rig):
    smile = rig.expression(action_units=["12"])
    assert smile[rig.find_param("zygomaticus_major_left")] > 0
    left = rig.expression(action_units=[("L12", "C")])
    assert left[rig.find_param("zygomaticus_major_left")] > left[rig.find_param("zygomaticus_major_right")]
    happy = rig.expression(emotions={"happiness": 1.0})
    assert np.all(happy <= rig.limits[:, 1]) and happy.any()
    jaw = rig.expression(arkit={"jawOpen": 1.0})
    assert jaw[rig.find_param("jaw_open")] > 0
    assert len(facies.arkit_names()) == 52 and "happiness" in facies.emotions()
    assert facies.viseme_names()[:2] == ["sil", "PP"]
    catalog = rig.catalog("emotions")
    assert [label for label, _ in catalog][:2] == ["neutral", "happiness"]
    with pytest.raises(facies.Error, match="happy"):
        rig.expression(emotions={"happy": 1.0})
    with pytest.raises(facies.Error):
        rig.resolve("arkit:jawOpn")


def test_two_threads_deform_concurrently(rig):
    """With the switch interval at 1 s a thread that held the GIL through its deforms would
    let the other run only when it finished; released, their loops interleave."""
    params = pose_params(rig)
    expected = rig.deform(params)
    done = [0, 0]
    results = [None, None]

    def work(index):
        out = rig.deform(rig.neutral())
        for _ in range(60):
            rig.deform(params, out=out)
            done[index] += 1
        results[index] = out

    old = sys.getswitchinterval()
    sys.setswitchinterval(1.0)
    try:
        threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
        for t in threads:
            t.start()
        seen = set()
        while any(t.is_alive() for t in threads):
            seen.add(tuple(done))
            time.sleep(0)  # lets a thread that wants the GIL have it
        for t in threads:
            t.join()
    finally:
        sys.setswitchinterval(old)
    assert done == [60, 60]
    # Both threads were seen part way, at many different points: neither held the GIL.
    assert len(seen) >= 10, seen
    assert any(0 < a < 60 and 0 < b < 60 for a, b in seen), seen
    for out in results:
        assert np.array_equal(out, expected)


def test_help_says_units_and_shapes():
    doc = facies.Rig.deform.__doc__
    assert "(V, 3) float32" in doc and "cm" in doc and "GIL" in doc
    assert "(P,)" in doc


def test_morphable_head_and_conformation():
    model = facies.MorphableHead()
    weights = model.sample_weights(7)
    assert weights.shape == (model.num_modes,)
    assert np.array_equal(weights, model.sample_weights(7))
    modes = model.modes
    assert modes.shape == (3 * 26719, model.num_modes) and not modes.flags.owndata
    face = model.apply(weights)
    # neutral + modes @ w, vertex-major xyz.
    expected = model.neutral.vertices.reshape(-1) + modes @ weights
    assert np.allclose(face.vertices.reshape(-1), expected, atol=1e-4)
    with pytest.raises(facies.Error):
        model.apply(np.full(model.num_modes + 1, 0.1))
    params = {p.name: p for p in facies.conformation_params()}
    name = next(iter(params))
    value = params[name].max
    head = facies.builtin_head()
    wide = facies.apply_conformation(head, {name: value})
    assert not np.array_equal(wide.vertices, head.vertices)
    same = facies.apply_conformation(head, {name: params[name].neutral})
    assert np.array_equal(same.vertices, head.vertices)
    with pytest.raises(facies.Error):
        facies.apply_conformation(head, {name: params[name].max + 10})


def test_restrict_is_exact(rig):
    params = pose_params(rig)
    vertices = [5, 900, 12000, 20000]
    small = rig.restrict(vertices)
    assert small.num_vertices == 4
    assert np.array_equal(small.deform(params), rig.deform(params)[vertices])
    with pytest.raises(facies.Error, match="sorted"):
        rig.restrict([3, 2])
