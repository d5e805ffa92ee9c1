"""The committed type stubs of bvkit._core are what nanobind's stubgen makes of
the installed extension: a binding changed without `make stubs` fails here."""

from __future__ import annotations

import subprocess
import sys

import pytest
from bv_checks import REPO

STUB = REPO / "python" / "bvkit" / "_core.pyi"


def test_core_stub_is_current(tmp_path):
    pytest.importorskip("nanobind.stubgen")
    out = tmp_path / "_core.pyi"
    subprocess.run(
        [sys.executable, "-m", "nanobind.stubgen", "-q", "-m", "bvkit._core", "-o", str(out)],
        check=True,
    )
    assert STUB.exists(), "python/bvkit/_core.pyi is missing: run make stubs"
    assert out.read_text() == STUB.read_text(), "python/bvkit/_core.pyi is stale: run make stubs"


def test_package_is_marked_typed():
    assert (REPO / "python" / "bvkit" / "py.typed").exists()
