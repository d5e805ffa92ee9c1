"""The demo, the command line and the package metadata."""

from __future__ import annotations

import io
import subprocess
import sys

import bvkit
import numpy as np
import pytest
from bvkit import cli
from bvkit.cli import demo


def test_version():
    assert bvkit.__version__ == "0.1.0"


def test_cli_version(capsys):
    with pytest.raises(SystemExit) as exit_info:
        cli.main(["--version"])
    assert exit_info.value.code == 0
    assert capsys.readouterr().out.strip() == f"bvkit {bvkit.__version__}"


def test_python_dash_m_version():
    result = subprocess.run(
        [sys.executable, "-m", "bvkit", "--version"], capture_output=True, text=True
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "bvkit 0.1.0"


def test_cli_without_command_prints_help(capsys):
    assert cli.main([]) == 2
    assert "demo" in capsys.readouterr().out


def test_demo_on_procedural_shapes(tmp_path):
    out = io.StringIO()
    demo.run(folder=tmp_path, repeats=1, out=out)  # an empty folder: procedural shapes
    text = out.getvalue()
    assert "procedural shapes" in text
    for name in ("sphere", "torus", "blob", "box"):
        assert f"\n{name} " in text
    for method in bvkit.SPHERE_METHODS:
        assert method in text


def test_demo_finds_meshes_as_bench_does(tmp_path, monkeypatch):
    """One rule for demo, bench and render: --meshes, else $BVKIT_MESHES, else the
    procedural shapes, never a folder relative to the current directory."""
    (tmp_path / "shared" / "meshes").mkdir(parents=True)
    np.save(tmp_path / "shared" / "meshes" / "cube.npy", np.eye(3))
    (tmp_path / "cwd").mkdir()
    monkeypatch.chdir(tmp_path / "cwd")  # ../shared/meshes exists from here
    monkeypatch.delenv("BVKIT_MESHES", raising=False)
    out = io.StringIO()
    demo.run(repeats=1, out=out)
    assert "BVKIT_MESHES is not set: procedural shapes" in out.getvalue()
    monkeypatch.setenv("BVKIT_MESHES", str(tmp_path / "shared" / "meshes"))
    out = io.StringIO()
    demo.run(repeats=1, out=out)
    assert "1 meshes from" in out.getvalue() and "\ncube " in out.getvalue()


def test_demo_help_has_an_example(capsys):
    with pytest.raises(SystemExit):
        demo.main(["--help"])
    assert "example: bvkit demo" in capsys.readouterr().out


def test_procedural_shapes_are_fixed():
    first, second = demo.procedural_shapes(), demo.procedural_shapes()
    assert [n for n, _ in first] == ["sphere", "torus", "blob", "box"]
    for (_, a), (_, b) in zip(first, second):
        assert 20_000 <= len(a) <= 50_000 and (a == b).all()


def test_demo_command(tmp_path, capsys):
    assert cli.main(["demo", "--meshes", str(tmp_path), "--repeats", "1"]) == 0
    assert "Spheres" in capsys.readouterr().out
