"""An exact triangle-triangle test in rational arithmetic, independent of bvkit's C++.

``bvkit bench --collide`` uses it to decide, pair by pair, who is right where a
peer's pair set differs from bvkit's. It shares nothing with bvkit's predicates
(src/collide): every float coordinate becomes a ``fractions.Fraction`` (exactly
its value), and two closed triangles (convex hulls of their three vertices, so
touching counts and a degenerate triangle is a segment or a point) intersect
exactly when some point is a convex combination of both vertex sets:

    sum a_i p_i = sum b_j q_j,  sum a_i = 1,  sum b_j = 1,  a, b >= 0,

a linear feasibility problem with 5 equations in 6 unknowns. By Caratheodory's
theorem for cones, it is feasible exactly when a set of linearly independent
columns has a non-negative solution, so every subset of at most 5 columns is
tried with exact Gaussian elimination (63 subsets; a few ms a pair). Two exact
filters come first: closed bounding boxes that do not touch, and one triangle
strictly on one side of the other's plane, mean disjoint.
"""

from __future__ import annotations

from fractions import Fraction
from itertools import combinations

__all__ = ["triangles_intersect", "moved_vertices"]


def _exact(triangle):
    return [[Fraction(float(c)) for c in vertex] for vertex in triangle]


def _sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def _orient(a, b, c, d):
    """Sign of (d - a) . ((b - a) x (c - a)), exactly."""
    u, v, w = _sub(b, a), _sub(c, a), _sub(d, a)
    det = (
        w[0] * (u[1] * v[2] - u[2] * v[1])
        + w[1] * (u[2] * v[0] - u[0] * v[2])
        + w[2] * (u[0] * v[1] - u[1] * v[0])
    )
    return (det > 0) - (det < 0)


def _one_side(p, q) -> bool:
    """q strictly on one side of p's plane (False when p is degenerate: no plane)."""
    signs = {_orient(p[0], p[1], p[2], x) for x in q}
    return signs == {1} or signs == {-1}


def _solve(columns, rhs):
    """The solution of columns x = rhs if the columns are independent and one exists, else None."""
    rows = len(rhs)
    m = [[col[r] for col in columns] + [rhs[r]] for r in range(rows)]
    n = len(columns)
    pivot_row = 0
    for c in range(n):
        pivot = next((r for r in range(pivot_row, rows) if m[r][c] != 0), None)
        if pivot is None:
            return None  # dependent columns: a smaller subset covers this case
        m[pivot_row], m[pivot] = m[pivot], m[pivot_row]
        inv = 1 / m[pivot_row][c]
        m[pivot_row] = [x * inv for x in m[pivot_row]]
        for r in range(rows):
            if r != pivot_row and m[r][c] != 0:
                f = m[r][c]
                m[r] = [x - f * y for x, y in zip(m[r], m[pivot_row])]
        pivot_row += 1
    if any(m[r][n] != 0 for r in range(n, rows)):
        return None  # inconsistent
    return [m[r][n] for r in range(n)]


def triangles_intersect(p, q) -> bool:
    """Whether the closed triangles p and q (each three xyz float vertices) share a point.

    Exact for the floats as given: touching (a shared vertex, a vertex on an
    edge, edges crossing, coplanar overlap) counts; degenerate triangles are
    their hull (a segment or a point).
    """
    p, q = _exact(p), _exact(q)
    for c in range(3):
        if max(v[c] for v in p) < min(v[c] for v in q) or max(v[c] for v in q) < min(
            v[c] for v in p
        ):
            return False
    if _one_side(p, q) or _one_side(q, p):
        return False
    # columns of [p_i; 1; 0] and [-q_j; 0; 1], right-hand side [0, 0, 0, 1, 1]
    columns = [v + [Fraction(1), Fraction(0)] for v in p]
    columns += [[-v[0], -v[1], -v[2], Fraction(0), Fraction(1)] for v in q]
    rhs = [Fraction(0)] * 3 + [Fraction(1), Fraction(1)]
    for size in range(1, 6):
        for subset in combinations(range(6), size):
            x = _solve([columns[i] for i in subset], rhs)
            if x is not None and all(value >= 0 for value in x):
                return True
    return False


def moved_vertices(vertices, r, t):
    """``R v + t`` rounded to double in the order ((r0 x + r1 y) + r2 z) + t, row by row.

    The configuration every system is judged on: float64 products and sums in
    numpy (no fused multiply-add), the order bvkit documents for its moved
    vertices (docs/collide.md), so the exact answer is for these coordinates.
    """
    import numpy as np

    v = np.asarray(vertices, dtype=np.float64)
    r = np.asarray(r, dtype=np.float64)
    out = np.empty_like(v)
    for row in range(3):
        out[:, row] = ((r[row, 0] * v[:, 0] + r[row, 1] * v[:, 1]) + r[row, 2] * v[:, 2]) + t[row]
    return out
