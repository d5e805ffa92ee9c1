"""The command line's error paths: one line on stderr, a non-zero exit, never a traceback."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from bvkit import cli
from cli_fixtures import write_inputs


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("bad")
    paths = write_inputs(folder, "good")
    (folder / "garbage.ply").write_text("this is not a ply file\n")
    (folder / "empty.obj").write_text("")
    (folder / "nan.ply").write_text(
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n0 0 0\n1 nan 2\n3 4 5\n"
    )
    (folder / "cloud.xyz").write_text("1 2 3\n")
    np.save(folder / "flat.npy", np.zeros((4, 2)))
    np.save(folder / "text.npy", np.array([["a", "b", "c"]]))
    np.save(folder / "inf.npy", np.array([[0.0, 0, 0], [1, np.inf, 0]]))
    (folder / "notbench.json").write_text(json.dumps({"schema": "other"}))
    (folder / "broken.json").write_text("{")
    (folder / "emptydir").mkdir()
    paths["folder"] = folder
    return paths


def one_error_line(capsys, argv, code=1, match=""):
    """Runs the CLI in-process; asserts the exit code and a single stderr line containing
    `match`."""
    try:
        status = cli.main(argv)
    except SystemExit as exit_info:  # argparse errors exit
        status = exit_info.code
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert status == code, (status, captured.err)
    assert len(lines) == 1, captured.err
    assert "Traceback" not in captured.err
    assert match.lower() in lines[0].lower(), lines[0]
    return lines[0]


def test_missing_file(files, capsys):
    one_error_line(capsys, ["compute", str(files["folder"] / "nope.ply")], match="no such file")


def test_folder_as_file(files, capsys):
    one_error_line(capsys, ["compute", str(files["folder"])], match="is a folder")


def test_unreadable_mesh(files, capsys):
    one_error_line(capsys, ["compute", str(files["folder"] / "garbage.ply")], match="cannot read")


def test_empty_mesh(files, capsys):
    one_error_line(capsys, ["compute", str(files["folder"] / "empty.obj")], match="no geometry")


def test_nan_vertex(files, capsys):
    line = one_error_line(capsys, ["compute", str(files["folder"] / "nan.ply")], match="vertex 1")
    assert "not finite" in line


def test_infinite_npy(files, capsys):
    one_error_line(
        capsys, ["export", str(files["folder"] / "inf.npy"), "-o", "x.ply"], match="vertex 1"
    )


@pytest.mark.parametrize(
    "name, match",
    [("flat.npy", "(n, 3)"), ("text.npy", "numbers"), ("cloud.xyz", "unknown file type")],
)
def test_bad_inputs(files, capsys, name, match):
    one_error_line(capsys, ["compute", str(files["folder"] / name)], match=match)


def test_unknown_kind(files, capsys):
    one_error_line(
        capsys, ["compute", str(files["ply"]), "--bv", "kdop27"], match="unknown volume kind"
    )


def test_unknown_target(files, capsys):
    one_error_line(capsys, ["compute", str(files["ply"]), "--target", "neon9"], match="unknown")


@pytest.mark.parametrize(
    "argv",
    [
        ["compute"],
        ["compute", "x.ply", "--format", "yaml"],
        ["compute", "x.ply", "--frobnicate"],
        ["compute", "x.ply", "--threads", "0"],
        ["bench", "--reps", "-3"],
        ["render", "x.ply"],
        ["frobnicate"],
        ["export", "x.ply"],
    ],
)
def test_bad_command_lines_exit_2(capsys, argv):
    one_error_line(capsys, argv, code=2, match="error")


def test_export_unknown_format(files, capsys):
    one_error_line(
        capsys, ["export", str(files["ply"]), "-o", "hull.fbx"], match="unknown output format"
    )


def test_render_needs_png(files, capsys):
    one_error_line(capsys, ["render", str(files["ply"]), "-o", "x.jpg"], match=".png")


def test_render_missing_output_folder(files, capsys):
    one_error_line(
        capsys, ["render", str(files["ply"]), "-o", "/nonexistent/x.png"], match="does not exist"
    )


@pytest.mark.parametrize(
    "name, match",
    [
        ("notbench.json", "not a bvkit bench file"),
        ("broken.json", "not a JSON file"),
        ("nope.json", "no such file"),
    ],
)
def test_plot_bad_input(files, capsys, name, match):
    one_error_line(capsys, ["plot", str(files["folder"] / name), "-o", "x.png"], match=match)


def test_bench_bad_options(files, capsys):
    one_error_line(
        capsys, ["bench", "--meshes", str(files["folder"] / "emptydir")], match="no mesh"
    )
    one_error_line(
        capsys, ["bench", "--meshes", str(files["folder"] / "nope")], match="no such folder"
    )
    one_error_line(capsys, ["bench", "--targets", "bogus"], match="unknown target")
    one_error_line(capsys, ["bench", "--threads", "two"], match="positive integers")


def test_errors_in_a_real_process(files):
    """The installed entry point, as a user runs it: exit status 1, one line, no traceback."""
    for argv in (
        ["compute", str(files["folder"] / "nope.ply")],
        ["compute", str(files["folder"] / "nan.ply")],
    ):
        result = subprocess.run(
            [sys.executable, "-m", "bvkit", *argv], capture_output=True, text=True, check=False
        )
        assert result.returncode == 1
        assert result.stdout == "" and len(result.stderr.strip().splitlines()) == 1, result.stderr
        assert "Traceback" not in result.stderr


@pytest.mark.parametrize("command", ["compute", "bench", "render", "plot", "export"])
def test_help_has_an_example(capsys, command):
    with pytest.raises(SystemExit) as exit_info:
        cli.main([command, "--help"])
    assert exit_info.value.code == 0
    out = capsys.readouterr().out
    assert "example:" in out and f"bvkit {command}" in out
