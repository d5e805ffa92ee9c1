"""The options every function shares: target, threads, and the k-DOP's k / normals.

One source for their checks and messages (the single, batch, OBB and BVH
functions all call these), and for the names the C++ library offers
(KDOP_SIZES, SPHERE_METHODS and the targets come from _core).
"""

from __future__ import annotations

import functools
import numbers

from . import _core
from ._points import as_normals

#: The k of the built-in normal sets.
KDOP_SIZES: tuple = tuple(_core.fixed_kdop_sizes())
#: The names accepted by sphere(method=...).
SPHERE_METHODS: tuple = tuple(_core.sphere_methods())

_INT_MAX = 2**31 - 1

#: The default nan_policy. The fast paths test ``nan_policy is RAISE``: a
#: literal "raise" anywhere is this same (interned) str; any other value,
#: equal or not, takes the checked path (apply_nan_policy).
RAISE = "raise"


@functools.lru_cache(maxsize=None)
def _available_targets() -> tuple:
    return tuple(_core.targets())


def targets() -> list:
    """Names usable as target= on this machine: "scalar" first, the best last."""
    return list(_available_targets())


def target_name(target) -> str:
    if target is None:
        return ""
    if not isinstance(target, str):
        raise TypeError(f"target must be a str or None, got {type(target).__name__}")
    available = _available_targets()
    if target not in available:
        raise ValueError(
            f"unknown target {target!r}; available on this machine: {', '.join(available)}"
        )
    return target


def thread_count(threads) -> int:
    if threads is None:
        return 0
    # The common call first, without the numbers.Integral (ABC) check.
    if type(threads) is int and 0 < threads <= _INT_MAX:
        return threads
    if isinstance(threads, bool) or not isinstance(threads, numbers.Integral):
        raise TypeError(f"threads must be a positive int or None, got {threads!r}")
    if threads <= 0:
        raise ValueError(f"threads must be a positive int or None, got {threads}")
    return min(int(threads), _INT_MAX)


def normal_set(k, normals):
    """(k for the C++ call, normals array or None), validated."""
    # The common call first, without the numbers.Integral (ABC) check.
    if normals is None and type(k) is int and k in KDOP_SIZES:
        return k, None
    if isinstance(k, bool) or not isinstance(k, numbers.Integral):
        raise TypeError(f"k must be an int, got {k!r}")
    if normals is None:
        if k not in KDOP_SIZES:
            raise ValueError(
                f"k must be one of {', '.join(map(str, KDOP_SIZES))} (got {k}); "
                "for other directions pass normals="
            )
        return int(k), None
    directions = as_normals(normals)
    m = directions.shape[0]
    if k not in (26, 2 * m):  # 26 is the default: left alone, k follows the normals
        raise ValueError(f"k={k} contradicts normals: {m} directions make k = {2 * m}")
    return 2 * m, directions
