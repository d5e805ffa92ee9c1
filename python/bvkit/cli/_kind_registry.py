"""The registry of the command line's volume kinds (Kind, register, parse) and
the box geometry the entries share; the built-in kinds are in _kinds, the
oriented boxes' in _obb_kinds (both import this, so neither imports the other).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from bvkit._meshes import BOX_EDGES as _BOX_EDGES  # noqa: F401  (the entries use them)
from bvkit._meshes import BOX_TRIANGLES as _BOX_TRIANGLES  # noqa: F401


@dataclass(frozen=True)
class Kind:
    """One volume kind of the CLI; see the module docstring."""

    name: str  #: canonical spec, e.g. "kdop26"
    family: str  #: "aabb", "kdop", "sphere" (, "obb")
    label: str  #: for tables, e.g. "26-DOP"
    parameters: dict  #: JSON "parameters", e.g. {"k": 26}
    compute: Callable  #: (points, target, threads) -> volume
    fields: Callable  #: volume -> JSON dict (without "kind")
    summary: Callable  #: volume -> one short line
    wireframe: Callable  #: volume -> list of (m, 3) polylines
    mesh: Callable  #: volume -> (vertices (V, 3), triangles (F, 3)), closed, contains the volume
    timer: str | None = None  #: kind name for _core.time_volume; None: timed in Python
    extra: dict = field(default_factory=dict)


KINDS: dict = {}
_ALIASES: dict = {}


def register(kind: Kind, aliases=()) -> None:
    """Adds `kind` (and alias spellings) to the registry; a name already taken raises."""
    for name in (kind.name, *aliases):
        if name in KINDS or name in _ALIASES:
            raise ValueError(f"volume kind {name!r} is already registered")
    KINDS[kind.name] = kind
    for alias in aliases:
        _ALIASES[alias] = kind.name


def names() -> list:
    """The canonical kind names, in registration order."""
    return list(KINDS)


def parse(spec: str) -> Kind:
    """The Kind for a --bv spec; ValueError naming the valid kinds otherwise."""
    s = str(spec).strip().lower()
    if s in KINDS:
        return KINDS[s]
    if s in _ALIASES:
        return KINDS[_ALIASES[s]]
    if ":" in s:
        family, variant = s.split(":", 1)
        for candidate in (family + variant, variant):
            kind = KINDS.get(candidate) or KINDS.get(_ALIASES.get(candidate, ""))
            if kind is not None and kind.family == family:
                return kind
    raise ValueError(f"unknown volume kind {spec!r}; choose from {', '.join(KINDS)}")


def _fmt(values) -> str:
    return "[" + ", ".join(f"{float(v):.6g}" for v in values) + "]"
