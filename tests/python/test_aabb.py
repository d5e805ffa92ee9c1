"""bvkit.aabb against numpy's min and max."""

from __future__ import annotations

import json

import bvkit
import numpy as np
import pytest


def test_aabb_is_exact_min_max(cloud):
    box = bvkit.aabb(cloud)
    assert isinstance(box, bvkit.Aabb)
    assert box.lo.dtype == np.float64 and box.lo.shape == (3,) and box.hi.shape == (3,)
    np.testing.assert_array_equal(box.lo, cloud.min(axis=0).astype(np.float64))
    np.testing.assert_array_equal(box.hi, cloud.max(axis=0).astype(np.float64))
    assert box.contains(cloud).all()


def test_aabb_single_point_and_duplicates():
    box = bvkit.aabb([[1.5, -2.0, 3.25]] * 7)
    np.testing.assert_array_equal(box.lo, [1.5, -2.0, 3.25])
    np.testing.assert_array_equal(box.hi, [1.5, -2.0, 3.25])
    np.testing.assert_array_equal(box.extent, [0.0, 0.0, 0.0])


def test_aabb_contains_is_exact_on_the_boundary():
    box = bvkit.aabb(np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]]))
    probe = np.array([[1.0, 2.0, 3.0], [np.nextafter(1.0, 2.0), 1.0, 1.0], [0.5, 1.0, -1e-300]])
    np.testing.assert_array_equal(box.contains(probe), [True, False, False])


def test_aabb_results_are_read_only(cloud):
    box = bvkit.aabb(cloud)
    with pytest.raises(ValueError):
        box.lo[0] = 0.0


def test_aabb_to_dict_and_repr(cloud):
    box = bvkit.aabb(cloud)
    d = box.to_dict()
    assert d == {"kind": "aabb", "lo": box.lo.tolist(), "hi": box.hi.tolist()}
    assert all(type(v) is float for v in d["lo"] + d["hi"])
    assert json.loads(json.dumps(d)) == d
    assert repr(box).startswith("Aabb(lo=[")


@pytest.mark.parametrize("threads", [1, 2, 7])
def test_aabb_threads_and_targets_agree(rng, threads):
    points = rng.uniform(-1, 1, size=(300_000, 3)).astype(np.float32)
    reference = bvkit.aabb(points, target="scalar", threads=1)
    for target in bvkit.targets():
        box = bvkit.aabb(points, target=target, threads=threads)
        np.testing.assert_array_equal(box.lo, reference.lo)
        np.testing.assert_array_equal(box.hi, reference.hi)
