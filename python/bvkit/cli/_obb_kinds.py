"""The CLI volume kinds of the oriented boxes: "obb:dito26", "obb:dito14", "obb:pca", "obb:aabb",
"obb:minimal".

``register_obb_kinds()`` adds them to bvkit.cli._kinds (compute, render as a wire
box, export as a closed 12-triangle box); aliases "obb" (= obb:dito26),
"dito26", "dito14" and "pca". JSON fields: center, axes (rows), half_extents,
lo, hi (the slab form along the same axes). Timed by bench in C++
(bvkit._core.time_volume's "obb:METHOD").
"""

from __future__ import annotations

from bvkit._meshes import obb_box_vertices
from bvkit._obb import OBB_METHODS, obb

from . import _kind_registry as _kinds

__all__ = ["obb_kind", "register_obb_kinds"]

_box = obb_box_vertices


def obb_kind(method: str) -> _kinds.Kind:
    def fields(box):
        return {
            "center": box.center.tolist(),
            "axes": box.axes.tolist(),
            "half_extents": box.half_extents.tolist(),
            "lo": box.lo.tolist(),
            "hi": box.hi.tolist(),
        }

    label = {
        "dito26": "DiTO-26",
        "dito14": "DiTO-14",
        "pca": "PCA box",
        "aabb": "AABB (as OBB)",
        "minimal": "minimal box",
    }[method]
    return _kinds.Kind(
        name=f"obb:{method}",
        family="obb",
        label=label,
        parameters={"method": method},
        compute=lambda p, target, threads: obb(p, method, target=target, threads=threads),
        fields=fields,
        summary=lambda box: (
            f"center {_kinds._fmt(box.center)} half-extents {_kinds._fmt(box.half_extents)} "
            f"volume {box.volume:.6g}"
        ),
        wireframe=lambda box: [_box(box)[[i, j]] for i, j in _kinds._BOX_EDGES],
        mesh=lambda box: (_box(box), _kinds._BOX_TRIANGLES.copy()),
        timer=f"obb:{method}",  # bvkit._core.time_volume's C++ loop
    )


_ALIASES = {
    "dito26": ("obb", "dito26"),
    "dito14": ("dito14",),
    "pca": ("pca",),
    "aabb": (),
    "minimal": (),
}


def register_obb_kinds() -> None:
    """Adds the obb kinds to the CLI registry (once; later calls do nothing)."""
    for method in OBB_METHODS:
        if f"obb:{method}" not in _kinds.KINDS:
            _kinds.register(obb_kind(method), aliases=_ALIASES[method])
