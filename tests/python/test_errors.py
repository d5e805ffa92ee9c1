"""Every bad input raises ValueError or TypeError naming the problem (never a crash)."""

from __future__ import annotations

import bvkit
import numpy as np
import pytest

ALL_FUNCTIONS = {
    "aabb": bvkit.aabb,
    "kdop": bvkit.kdop,
    "kdop_extremes": bvkit.kdop_extremes,
    "sphere": bvkit.sphere,
    "sphere-exact": lambda p, **kw: bvkit.sphere(p, "exact", **kw),
}


@pytest.fixture(params=list(ALL_FUNCTIONS), ids=list(ALL_FUNCTIONS))
def compute(request):
    return ALL_FUNCTIONS[request.param]


@pytest.mark.parametrize("empty", [np.zeros((0, 3)), np.zeros((0, 3), np.float32), [], np.zeros(0)])
def test_empty(compute, empty):
    with pytest.raises(ValueError, match="points is empty"):
        compute(empty)


@pytest.mark.parametrize(
    "shape,text",
    [((5, 2), r"\(5, 2\)"), ((5, 4), r"\(5, 4\)"), ((3,), r"\(3,\)"), ((2, 3, 3), r"\(2, 3, 3\)")],
)
def test_wrong_shape(compute, shape, text):
    with pytest.raises(ValueError, match=r"points must have shape \(n, 3\), got " + text):
        compute(np.ones(shape))


def test_ragged_list(compute):
    with pytest.raises(ValueError, match=r"points must have shape \(n, 3\)"):
        compute([[0.0, 1.0, 2.0], [1.0, 2.0]])


@pytest.mark.parametrize(
    "bad",
    [
        np.ones((4, 3), dtype=bool),
        np.ones((4, 3), dtype=complex),
        np.array([["a", "b", "c"]]),
        np.array([[1.0, None, 2.0]], dtype=object),
        np.zeros((4, 3), dtype="datetime64[s]"),
        [["1", "2", "3"]],
        "points",
        None,
        object(),
    ],
    ids=[
        "bool",
        "complex",
        "str",
        "object",
        "datetime",
        "list-of-str",
        "a-str",
        "None",
        "object()",
    ],
)
def test_non_numeric(compute, bad):
    with pytest.raises(TypeError, match="points must be a numeric"):
        compute(bad)


def test_extended_precision_is_refused(compute):
    if np.dtype(np.longdouble).itemsize <= 8:
        pytest.skip("longdouble is float64 here")
    with pytest.raises(TypeError, match="extended precision"):
        compute(np.ones((3, 3), dtype=np.longdouble))


@pytest.mark.parametrize("bad_value", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_non_finite_coordinates_name_the_row(compute, bad_value, dtype):
    points = np.arange(60, dtype=dtype).reshape(20, 3)
    points[17, 0] = bad_value
    with pytest.raises(ValueError, match=r"points\[17\].*not finite"):
        compute(points)


def test_non_finite_in_a_strided_view_names_the_row(compute):
    buffer = np.zeros((20, 8))
    buffer[17, 5] = np.nan  # outside the view: ignored
    buffer[11, 2] = np.nan
    with pytest.raises(ValueError, match=r"points\[11\]"):
        compute(buffer[:, :3])


@pytest.mark.parametrize("threads", [0, -1, -100])
def test_threads_must_be_positive(compute, threads):
    with pytest.raises(
        ValueError, match=r"threads must be a positive int or None, got " + str(threads)
    ):
        compute(np.ones((3, 3)), threads=threads)


@pytest.mark.parametrize("threads", [1.5, "2", True])
def test_threads_must_be_an_int(compute, threads):
    with pytest.raises(TypeError, match="threads must be a positive int or None"):
        compute(np.ones((3, 3)), threads=threads)


def test_huge_thread_count_is_clamped(compute):
    compute(np.ones((3, 3)), threads=10**12)
    compute(np.ones((3, 3)), threads=np.int64(2))


def test_unknown_target_lists_the_valid_ones(compute):
    with pytest.raises(
        ValueError, match=r"unknown target 'avx9000'; available on this machine: scalar"
    ):
        compute(np.ones((3, 3)), target="avx9000")
    with pytest.raises(TypeError, match="target must be a str or None"):
        compute(np.ones((3, 3)), target=3)


def test_targets_listing():
    names = bvkit.targets()
    assert isinstance(names, list) and names[0] == "scalar"
    assert all(isinstance(n, str) for n in names) and len(set(names)) == len(names)


def test_unknown_method_lists_the_valid_ones():
    with pytest.raises(
        ValueError,
        match=r"unknown method 'welzl'; choose one of ritter, epos6, epos14, epos26, epos98, exact",
    ):
        bvkit.sphere(np.ones((3, 3)), "welzl")
    with pytest.raises(ValueError, match="unknown method 'EXACT'"):
        bvkit.sphere(np.ones((3, 3)), "EXACT")
    with pytest.raises(TypeError, match="method must be a str"):
        bvkit.sphere(np.ones((3, 3)), 26)


@pytest.mark.parametrize("function", [bvkit.kdop, bvkit.kdop_extremes])
@pytest.mark.parametrize("k", [0, 7, 8, 27, 100, -6])
def test_unknown_k_lists_the_valid_ones(function, k):
    with pytest.raises(ValueError, match=rf"k must be one of 6, 14, 18, 26, 98 \(got {k}\)"):
        function(np.ones((3, 3)), k)


@pytest.mark.parametrize("function", [bvkit.kdop, bvkit.kdop_extremes])
def test_bad_normals(function):
    points = np.ones((3, 3))
    with pytest.raises(ValueError, match=r"normals must have shape \(m, 3\), got \(4, 2\)"):
        function(points, normals=np.ones((4, 2)))
    with pytest.raises(ValueError, match="normals is empty"):
        function(points, normals=np.zeros((0, 3)))
    with pytest.raises(ValueError, match=r"normals\[1\] is the zero vector"):
        function(points, normals=[[1, 0, 0], [0, 0, 0]])
    with pytest.raises(ValueError, match=r"normals\[0\] is not finite"):
        function(points, normals=[[np.nan, 0, 0]])
    with pytest.raises(TypeError, match="normals must be a numeric"):
        function(points, normals=[["x", "y", "z"]])
    with pytest.raises(ValueError, match=r"k=14 contradicts normals: 2 directions make k = 4"):
        function(points, 14, normals=[[1, 0, 0], [0, 1, 0]])
    with pytest.raises(TypeError, match="k must be an int"):
        function(points, 26.0)


def test_core_rejects_bad_arrays_without_crashing():
    from bvkit import _core

    with pytest.raises(TypeError, match="float32 or float64"):
        _core.aabb(np.ones((3, 3), dtype=np.int32))
    with pytest.raises(ValueError, match=r"points must have shape \(n, 3\), got \(3, 4\)"):
        _core.aabb(np.ones((3, 4)))
    with pytest.raises(ValueError):
        _core.aabb(np.zeros((0, 3)))
    with pytest.raises(ValueError):
        _core.sphere(np.ones((3, 3)), "nope")
    with pytest.raises(ValueError):
        _core.aabb(np.ones((3, 3)), "no-such-target")
