"""Hypothesis strategies for hostile and degenerate point sets, and the exact checks.

Point sets come by category (CATEGORIES): degenerate shapes that break naive
solvers (duplicates, two points repeated, collinear, coplanar, co-circular,
co-spherical, integer lattices full of ties, clusters within 1 ulp), extreme
magnitudes (1e7 offsets in float32, near the float maximum, subnormal, 1e-30
and 1e30 in one set), sizes around the SIMD widths (n = 1, 2, and n that is
not a multiple of 16), and random mixes of all of them. Every set is drawn in
float32 or float64 and handed over in one of LAYOUTS: contiguous, Fortran,
a vertex buffer slice, every other row, reversed (negative stride),
misaligned, read-only, or a transposed (3, n) buffer.

The containment checks here are exact: every point, every slab, in
fractions.Fraction (which converts floats exactly), with only a float64
filter in front whose margin is proven for the k-DOP dot products (no filter
for spheres: their squares can underflow, where a relative margin proves
nothing).

The budget is fixed and reproducible: FUZZ_SETTINGS (derandomize=True, so CI
runs the same examples every time) with BVKIT_FUZZ_EXAMPLES examples per
category (default 50).
"""

from __future__ import annotations

import itertools
import os
from fractions import Fraction

import numpy as np
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

EXAMPLES = int(os.environ.get("BVKIT_FUZZ_EXAMPLES", "50"))

FUZZ_SETTINGS = settings(
    max_examples=EXAMPLES,
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)

DTYPES = (np.float32, np.float64)


def _small_int(lo=-8, hi=8):
    return st.integers(min_value=lo, max_value=hi)


def _finite(dtype, lo=-1e3, hi=1e3):
    width = 32 if dtype == np.float32 else 64
    lo, hi = float(dtype(lo)), float(dtype(hi))  # width=32 needs float32 bounds
    return st.floats(min_value=lo, max_value=hi, allow_nan=False, allow_infinity=False, width=width)


def _rows(draw, n, coordinate):
    return [[draw(coordinate) for _ in range(3)] for _ in range(n)]


def _cast(rows, dtype):
    array = np.asarray(rows, dtype=np.float64).reshape(-1, 3)
    with np.errstate(over="ignore"):
        out = array.astype(dtype)
    assert np.isfinite(out).all(), "a generator produced a non-finite value"
    return out


# --- Generators: (draw, dtype) -> list of rows (exact in dtype after the cast).


def _duplicates(draw, dtype):
    p = [draw(_finite(dtype)) for _ in range(3)]
    return [p] * draw(st.integers(1, 40))


def _two_repeated(draw, dtype):
    a = [draw(_finite(dtype)) for _ in range(3)]
    b = [draw(_finite(dtype)) for _ in range(3)]
    pattern = draw(st.lists(st.booleans(), min_size=2, max_size=40))
    return [a if bit else b for bit in pattern] + [a, b]


def _collinear(draw, dtype):
    # p0 + t d with small integers (exactly collinear), or along a random
    # direction rounded to the dtype (collinear up to rounding).
    p0 = [draw(_small_int(-100, 100)) for _ in range(3)]
    n = draw(st.integers(2, 40))
    ts = [draw(_small_int(-50, 50)) for _ in range(n)]
    if draw(st.booleans()):
        d = [draw(_small_int(-3, 3)) for _ in range(3)]
        return [[p0[c] + t * d[c] for c in range(3)] for t in ts]
    d = [draw(_finite(dtype, -1, 1)) for _ in range(3)]
    return [[p0[c] + t * d[c] / 7.0 for c in range(3)] for t in ts]


def _coplanar(draw, dtype):
    n = draw(st.integers(3, 40))
    axis = draw(st.integers(0, 2))
    level = draw(_finite(dtype))
    rows = []
    for _ in range(n):
        p = [draw(_finite(dtype)) for _ in range(3)]
        p[axis] = level
        rows.append(p)
    if draw(st.booleans()):  # the integer plane x + y + z = 7
        rows = [
            [a, b, 7 - a - b]
            for a, b in ((draw(_small_int(-20, 20)), draw(_small_int(-20, 20))) for _ in range(n))
        ]
    return rows


_CIRCLE_25 = [
    (3, 4),
    (4, 3),
    (-3, 4),
    (-4, 3),
    (3, -4),
    (4, -3),
    (-3, -4),
    (-4, -3),
    (5, 0),
    (0, 5),
    (-5, 0),
    (0, -5),
]


def _cocircular(draw, dtype):
    # The 12 integer points of x^2 + y^2 = 25 in a coordinate plane, scaled by
    # a power of two and translated by an integer: exactly co-circular.
    pts = draw(st.lists(st.sampled_from(_CIRCLE_25), min_size=3, max_size=30))
    plane = draw(st.permutations([0, 1, 2]))
    scale = 2.0 ** draw(st.integers(-4, 8))
    shift = [draw(_small_int(-1000, 1000)) for _ in range(3)]
    rows = []
    for a, b in pts:
        p = [0.0, 0.0, 0.0]
        p[plane[0]], p[plane[1]] = a * scale, b * scale
        rows.append([p[c] + shift[c] for c in range(3)])
    return rows


def _sphere_lattice_points(r2):
    r = int(r2**0.5) + 1
    return [p for p in itertools.product(range(-r, r + 1), repeat=3) if sum(c * c for c in p) == r2]


_COSPHERICAL = {r2: _sphere_lattice_points(r2) for r2 in (9, 50, 81, 169)}


def _cospherical(draw, dtype):
    r2 = draw(st.sampled_from(sorted(_COSPHERICAL)))
    pts = draw(st.lists(st.sampled_from(_COSPHERICAL[r2]), min_size=2, max_size=60))
    scale = 2.0 ** draw(st.integers(-3, 10))
    shift = [draw(_small_int(-500, 500)) for _ in range(3)]
    return [[p[c] * scale + shift[c] for c in range(3)] for p in pts]


def _lattice(draw, dtype):
    m = draw(st.integers(2, 5))
    scale = 2.0 ** draw(st.integers(-6, 6))
    shift = [draw(_small_int(-1000, 1000)) for _ in range(3)]
    grid = list(itertools.product(range(m), repeat=3))
    if draw(st.booleans()):
        grid = draw(st.permutations(grid))
    return [[p[c] * scale + shift[c] for c in range(3)] for p in grid]


def _near_duplicates(draw, dtype):
    # A base point and points within 1 ulp of it in each coordinate.
    base = np.array([draw(_finite(dtype, -1e6, 1e6)) for _ in range(3)], dtype=dtype)
    n = draw(st.integers(1, 40))
    rows = []
    for _ in range(n):
        step = [draw(st.sampled_from([-1, 0, 1])) for _ in range(3)]
        p = base.copy()
        for c in range(3):
            if step[c]:
                p[c] = np.nextafter(base[c], dtype(np.inf * step[c]))
        rows.append(p.tolist())
    return rows


def _far_offset(draw, dtype):
    # 1e7 from the origin, spread 1 .. 100: in float32 one ulp there is 1.
    spread = draw(st.sampled_from([1.0, 10.0, 100.0]))
    n = draw(st.integers(1, 60))
    offset = [1e7, -1e7, 1e7]
    return [
        [offset[c] + draw(_finite(np.float64, -spread, spread)) for c in range(3)] for _ in range(n)
    ]


def _huge(draw, dtype):
    big = float(np.finfo(dtype).max)
    n = draw(st.integers(1, 30))
    coordinate = st.sampled_from([big, -big, big / 2, -big / 3, big * 0.999, 0.0, 1.0])
    return _rows(draw, n, coordinate)


def _tiny(draw, dtype):
    info = np.finfo(dtype)
    sub = float(info.smallest_subnormal)
    n = draw(st.integers(1, 30))
    coordinate = st.one_of(
        st.integers(-64, 64).map(lambda k: k * sub),
        st.sampled_from([float(info.tiny), -float(info.tiny), 0.0, -0.0]),
    )
    return _rows(draw, n, coordinate)


def _mixed_scales(draw, dtype):
    n = draw(st.integers(2, 40))
    scale = st.sampled_from([1e-30, 1e30, -1e-30, -1e30, 1.0, 0.0])
    return [[draw(scale) * draw(st.floats(0.5, 2.0)) for _ in range(3)] for _ in range(n)]


def _tiny_n(draw, dtype):
    n = draw(st.integers(1, 2))
    return _rows(draw, n, _finite(dtype, -1e30, 1e30))


def _odd_n(draw, dtype):
    # Sizes that leave every SIMD width a remainder (and 16k +- 1).
    n = draw(st.sampled_from([3, 5, 7, 15, 17, 31, 33, 47, 63, 65, 95, 127, 129]))
    return _rows(draw, n, _finite(dtype, -10, 10))


GENERATORS = {
    "duplicates": _duplicates,
    "two_repeated": _two_repeated,
    "collinear": _collinear,
    "coplanar": _coplanar,
    "cocircular": _cocircular,
    "cospherical": _cospherical,
    "lattice": _lattice,
    "near_duplicates": _near_duplicates,
    "far_offset": _far_offset,
    "huge": _huge,
    "tiny": _tiny,
    "mixed_scales": _mixed_scales,
    "n1_n2": _tiny_n,
    "odd_n": _odd_n,
}


def _mix(draw, dtype):
    # Rows of 2 to 4 categories, interleaved at random.
    names = draw(st.lists(st.sampled_from(sorted(GENERATORS)), min_size=2, max_size=4))
    rows = [row for name in names for row in GENERATORS[name](draw, dtype)]
    return draw(st.permutations(rows)) if len(rows) <= 200 else rows


CATEGORIES = sorted(GENERATORS) + ["mix"]


@st.composite
def point_sets(draw, category: str):
    """An (n, 3) float32 or float64 array of the category (C-contiguous)."""
    dtype = draw(st.sampled_from(DTYPES))
    generate = _mix if category == "mix" else GENERATORS[category]
    return _cast(generate(draw, dtype), dtype)


# --- Layouts: the same values, in the memory layouts numpy can hand over.


def _vertex_buffer(p, rng):
    buffer = np.full((len(p), 8), np.nan, dtype=p.dtype)  # junk next to the position
    buffer[:, 2:5] = p
    return buffer[:, 2:5]


def _every_other_row(p, rng):
    buffer = np.full((2 * len(p), 3), np.nan, dtype=p.dtype)
    buffer[::2] = p
    return buffer[::2]


def _reversed(p, rng):
    return np.ascontiguousarray(p[::-1])[::-1]


def _misaligned(p, rng):
    raw = np.zeros(p.nbytes + 1, dtype=np.uint8)
    view = np.frombuffer(raw.data, dtype=p.dtype, count=p.size, offset=1).reshape(p.shape)
    view = view.view()  # np.frombuffer of a writable buffer is writable
    view[...] = p
    return view


def _read_only(p, rng):
    q = p.copy()
    q.setflags(write=False)
    return q


def _transposed(p, rng):
    return np.ascontiguousarray(p.T).T


LAYOUTS = {
    "contiguous": lambda p, rng: p,
    "fortran": lambda p, rng: np.asfortranarray(p),
    "vertex_buffer": _vertex_buffer,
    "every_other_row": _every_other_row,
    "reversed": _reversed,
    "misaligned": _misaligned,
    "read_only": _read_only,
    "transposed": _transposed,
}


def layouts():
    return st.sampled_from(sorted(LAYOUTS))


def lay_out(points: np.ndarray, layout: str) -> np.ndarray:
    """The same values as `points` in `layout` (checked)."""
    view = LAYOUTS[layout](points, None)
    assert view.dtype == points.dtype and np.array_equal(view, points, equal_nan=True)
    return view


# --- Exact containment.


def _fraction(x) -> Fraction:
    return Fraction(float(x))


def kdop_outside(normals, lo, hi, points) -> list:
    """(row, slab) pairs with lo <= n . p <= hi false as real numbers.

    A float64 filter clears pairs inside by more than its proven error: the
    dot product of 3 terms errs by at most 3u sum|n_c p_c| + 3 * 2^-1074
    (underflow), so a margin of 1e-9 sum|n_c p_c| + 1e-300 is safe; overflow
    gives inf or NaN, which the filter never clears. Everything else, in Fraction.
    """
    p = np.asarray(points, dtype=np.float64)
    with np.errstate(all="ignore"):
        projection = p @ normals.T
        margin = 1e-9 * (np.abs(p) @ np.abs(normals).T) + 1e-300
        cleared = (projection - lo >= margin) & (hi - projection >= margin) & np.isfinite(margin)
    bad = []
    for row, j in zip(*np.nonzero(~cleared)):
        d = sum(_fraction(a) * _fraction(b) for a, b in zip(normals[j], p[row]))
        low_ok = lo[j] == -np.inf or (lo[j] != np.inf and _fraction(lo[j]) <= d)
        high_ok = hi[j] == np.inf or (hi[j] != -np.inf and d <= _fraction(hi[j]))
        if np.isnan(lo[j]) or np.isnan(hi[j]) or not (low_ok and high_ok):
            bad.append((int(row), int(j)))
    return bad


def sphere_outside(center, radius, points) -> list:
    """Rows with |p - c|^2 > r^2 as real numbers (all in Fraction; inf radius holds all)."""
    if not np.isfinite(center).all() or np.isnan(radius) or radius < 0:
        return list(range(len(points)))
    if radius == np.inf:
        return []
    c = [_fraction(x) for x in center]
    r2 = _fraction(radius) ** 2
    p = np.asarray(points, dtype=np.float64)
    distinct, first = np.unique(p, axis=0, return_index=True)  # duplicates: check once
    return sorted(
        int(row)
        for q, row in zip(distinct, first)
        if sum((_fraction(a) - b) ** 2 for a, b in zip(q, c)) > r2
    )


def aabb_outside(lo, hi, points) -> list:
    p = np.asarray(points, dtype=np.float64)
    return np.flatnonzero(~np.all((p >= lo) & (p <= hi), axis=1)).tolist()
