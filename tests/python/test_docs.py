"""Every code block of README.md and docs/*.md, run as a new user would.

* ``python`` blocks run in order, one namespace per page, in a scratch folder
  (with the shared meshes linked in and the files the examples name); a plain
  block right after one is its output, compared exactly.
* ``console`` blocks: each ``$ bvkit ...`` line runs through ``bvkit.cli.main``
  (in this process: a fraction of a second each) and its output is compared
  with the lines under it, with the run-dependent parts masked (timings; JSON's
  time fields), so that the volumes, the columns and the messages cannot go
  stale. ``bench`` runs with ``--reps 1`` (shrunk: its figures are timings).
* ``sh`` blocks: the ``bvkit`` commands run (bench shrunk as above) and must
  exit 0; make, pip, cmake and the benchmark scripts are left to the steps that
  run them (CI itself, make test-wheel, the performance pages' own runs), each
  with its reason in SKIPPED_COMMANDS.
* ``cpp`` blocks are fragments (their inputs are the reader's); the compiled
  examples are examples/cpp and tests/cpp.

A block that cannot run here says why (SKIPPED_BLOCKS). About half a minute.
"""

from __future__ import annotations

import contextlib
import io
import json
import re
import shlex
from pathlib import Path

import bvkit
import numpy as np
import pytest
from bv_checks import REPO, require_meshes
from bvkit import cli

PAGES = [REPO / "README.md"] + sorted((REPO / "docs").glob("*.md"))

#: (page, a line of the block) -> why the block is not run here.
SKIPPED_BLOCKS = {
    (
        "distributed.md",
        'client = Client("scheduler:8786")',
    ): "needs a Dask cluster at scheduler:8786",
}
#: Blocks that need an optional package: (page, a line) -> module.
NEEDS = {("interop.md", "import open3d as o3d"): "open3d"}
#: Shell commands not run by this test, by their first word.
SKIPPED_COMMANDS = {
    "make": "the Makefile's targets are what CI runs (make test runs this test)",
    "pip": "installing the wheel is make test-wheel's job",
    "cmake": "builds of the C++ benchmarks (minutes), run by their own pages' regeneration",
    "python3": "scripts/perf_table.py runs the C++ benchmarks for minutes",
}


def _blocks(page: Path):
    """[(line number, language, text, the plain block right after it or None)]."""
    lines = page.read_text().splitlines()
    found, i = [], 0
    while i < len(lines):
        match = re.match(r"^```(\w*)\s*$", lines[i])
        if not match:
            i += 1
            continue
        end = i + 1
        while end < len(lines) and lines[end].strip() != "```":
            end += 1
        found.append([i + 1, match.group(1), "\n".join(lines[i + 1 : end]), None])
        i = end + 1
    for previous, block in zip(found, found[1:]):
        between = lines[previous[0] + previous[2].count("\n") + 1 : block[0] - 1]
        if block[1] == "" and previous[1] == "python" and all(not s.strip() for s in between[1:]):
            previous[3] = block[2]
    return [tuple(b) for b in found]


def _rule(table: dict, page: Path, text: str):
    for (name, line), value in table.items():
        if page.name == name and line in text:
            return value
    return None


@pytest.fixture
def scratch(tmp_path, monkeypatch):
    """A folder holding the meshes the examples name, and the files the error examples read."""
    meshes = require_meshes()
    for path in meshes.glob("*.ply"):
        (tmp_path / path.name).symlink_to(path)
    (tmp_path / "garbage.ply").write_text("this is not a mesh\n")
    (tmp_path / "nan.ply").write_text(
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
        "property float z\nend_header\n0 0 0\n1.0 nan 2.0\n"
    )
    (tmp_path / "scan").mkdir()
    for name in ("frog", "chair", "tiger"):
        (tmp_path / "scan" / f"{name}.ply").symlink_to(meshes / f"{name}.ply")
    (tmp_path / "out").mkdir()
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("BVKIT_MESHES", str(meshes))
    monkeypatch.setenv("COLUMNS", "200")
    return tmp_path


# --- python -----------------------------------------------------------------


def _prelude() -> dict:
    """Names the fragment blocks (docs/obb.md) take as given: points, p, offsets."""
    points = np.random.default_rng(0).normal(size=(2000, 3)) * (3.0, 1.0, 0.5)
    return {
        "np": np,
        "bvkit": bvkit,
        "points": points,
        "p": points,
        "offsets": np.array([0, 900, 2000]),
    }


@pytest.mark.parametrize(
    "page", [p for p in PAGES if any(b[1] == "python" for b in _blocks(p))], ids=lambda p: p.name
)
def test_python_blocks(page, scratch):
    namespace = _prelude()
    for line, language, text, shown in _blocks(page):
        if language != "python":
            continue
        reason = _rule(SKIPPED_BLOCKS, page, text)
        module = _rule(NEEDS, page, text)
        if module is not None:
            try:
                __import__(module)
            except ImportError:
                reason = f"{module} is not installed"
        if reason is not None:
            print(f"{page.name}:{line}: not run: {reason}")
            continue
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            exec(compile(text, f"{page.name}:{line}", "exec"), namespace)
        if shown is not None:
            assert out.getvalue().rstrip("\n") == shown.rstrip("\n"), f"{page.name}:{line}"


# --- console and sh ---------------------------------------------------------

_TIME = re.compile(r"\d+\.\d+ s\b")


def _run(command: str) -> tuple:
    """(exit status, stdout + stderr) of one `bvkit ...` command, in this process."""
    argv = shlex.split(command, comments=True)[1:]
    if argv and argv[0] == "bench":
        argv += ["--reps", "1", "--warmup", "0"]  # shrunk: its figures are timings
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        try:
            status = cli.main(argv)
        except SystemExit as exit_:
            status = exit_.code
    return status or 0, out.getvalue()


def _table_cells(text: str) -> list:
    """A compute table without its two time columns (warm, first) and the spacing."""
    rows = []
    for line in text.strip().splitlines():
        if line.startswith("warm ms:"):
            rows.append(line)
            continue
        cells = re.split(r"\s{2,}", line.strip())
        rows.append(cells[:-2] if not set(line) <= set("- ") else "rule")
    return rows


def _comparable(command: str, text: str):
    """What of a command's output must match the page: timings and paths masked."""
    argv = shlex.split(command, comments=True)
    if "--format" in argv and argv[argv.index("--format") + 1] == "json":
        doc = json.loads(text)
        for result in doc.get("results", []):
            result.pop("time_s", None)
            result.pop("time_warm_s", None)
        doc.pop("target", None)  # the best target of the machine that ran it
        return doc
    if "--format" in argv and argv[argv.index("--format") + 1] == "csv":
        rows = [line.split(",") for line in text.strip().splitlines()]
        header = rows[0]
        masked = {header.index(c) for c in ("time_ms", "time_warm_ms") if c in header}
        return [[c if i not in masked else "" for i, c in enumerate(row)] for row in rows]
    if argv[1] == "compute" and "exit status" not in text:
        return _table_cells(text)
    return _TIME.sub("<time>", text.strip())


def _console_cases():
    cases = []
    for page in PAGES:
        for line, language, text, _ in _blocks(page):
            if language == "console":
                cases.append(pytest.param(page, line, text, id=f"{page.name}:{line}"))
    return cases


@pytest.mark.parametrize("page, line, text", _console_cases())
def test_console_blocks(page, line, text, scratch):
    commands, shown = [], []  # each $ line, then the lines under it
    for row in text.splitlines():
        if row.startswith("$ "):
            commands.append(row[2:])
            shown.append([])
        elif shown:
            shown[-1].append(row)
    outputs = []
    for command in commands:
        got = ""
        for part in command.split("&&"):
            status, out = _run(part.strip())
            got += out
            if status:
                got += f"exit status {status}\n"
                break
        outputs.append(got)
    # A block whose outputs follow all its commands (bvkit export's) shows them together.
    if all(not s for s in shown[:-1]) and len(commands) > 1:
        outputs, shown, commands = ["".join(outputs)], [shown[-1]], [commands[-1]]
    for command, got, lines in zip(commands, outputs, shown):
        expected = "\n".join(lines)
        if not expected.strip():
            assert "exit status" not in got, f"{page.name}:{line}: {command}\n{got}"
            continue
        assert _comparable(command, got) == _comparable(command, expected), (
            f"{page.name}:{line}: {command}\n--- got:\n{got}"
        )


def _sh_cases():
    cases = []
    for page in PAGES:
        for line, language, text, _ in _blocks(page):
            if language == "sh":
                cases.append(pytest.param(page, line, text, id=f"{page.name}:{line}"))
    return cases


@pytest.mark.parametrize("page, line, text", _sh_cases())
def test_sh_blocks(page, line, text, scratch):
    ran = 0
    for row in text.splitlines():
        words = shlex.split(row, comments=True)
        if not words:
            continue
        if words[0] == "bvkit":
            status, out = _run(row)
            assert status == 0, f"{page.name}:{line}: {row}\n{out}"
            ran += 1
        else:
            assert words[0] in SKIPPED_COMMANDS, f"{page.name}:{line}: no rule for {row!r}"
    if not ran:
        pytest.skip(
            "; ".join(
                sorted(
                    {
                        SKIPPED_COMMANDS[shlex.split(r, comments=True)[0]]
                        for r in text.splitlines()
                        if shlex.split(r, comments=True)
                    }
                )
            )
        )


def test_performance_pages_regenerate_themselves():
    """Each generated page's regenerate line writes that page, not docs/performance.md."""
    for page in (REPO / "docs").glob("performance*.md"):
        line = next(
            row
            for row in page.read_text().splitlines()
            if "scripts/perf_table.py" in row and row.startswith("python3")
        )
        if page.name == "performance.md":
            assert "--out" not in line or "--out docs/performance.md" in line
        else:
            assert f"--out docs/{page.name}" in line, page.name
