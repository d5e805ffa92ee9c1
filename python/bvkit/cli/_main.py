"""The bvkit command line: compute, bench, render, plot, export (and demo).

``bvkit COMMAND --help`` shows each command's options and an example;
docs/cli.md is the manual (formats, the JSON schemas, what bench measures).
Errors (a missing or unreadable file, an empty mesh, NaN vertices, an unknown
option, volume kind, target or format) print one line on stderr and exit
with status 1 (2 for a bad command line), never a traceback.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

_KINDS_HELP = (
    "aabb, kdop6, kdop14, kdop18, kdop26, kdop98, ritter, epos6, epos14, epos26, "
    "epos98, exact, obb (oriented box: obb:dito26, obb:dito14, obb:pca, obb:aabb, obb:minimal) "
    "(also kdop:26, sphere:epos26)"
)


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error: "bvkit compute: error: ... (see --help)"."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _fail(message: str, code: int = 1) -> int:
    print(f"bvkit: error: {message}", file=sys.stderr)
    return code


def _positive(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {value}")
    return value


def _list(text: str) -> list:
    return [part for part in text.replace(",", " ").split() if part]


def _sub(commands, name, help_text, example, description=None):
    return commands.add_parser(
        name,
        help=help_text,
        description=description or help_text,
        epilog="example:\n  " + example,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )


def _target_options(p):
    p.add_argument("--target", help="SIMD target (default: the best here; 'scalar' = reference)")
    p.add_argument("--threads", type=_positive, help="most threads to use (default: automatic)")


def build_parser() -> argparse.ArgumentParser:
    import bvkit

    parser = _Parser(prog="bvkit", description="Bounding volumes of 3D point sets (docs/cli.md).")
    parser.add_argument("--version", action="version", version=f"bvkit {bvkit.__version__}")
    commands = parser.add_subparsers(dest="command", metavar="command", parser_class=_Parser)

    p = _sub(
        commands,
        "compute",
        "print the bounding volumes of mesh / point files",
        "bvkit compute horse.ply --bv kdop26 --bv sphere:exact --format json",
    )
    p.add_argument(
        "files", nargs="+", metavar="FILE", help="PLY, OBJ, STL, OFF, GLB/glTF or .npy (n, 3)"
    )
    p.add_argument(
        "--bv",
        action="append",
        metavar="KIND",
        help=f"volume kind, repeatable (default aabb, kdop26, epos26): {_KINDS_HELP}",
    )
    p.add_argument("--format", choices=("table", "json", "csv"), default="table")
    _target_options(p)

    p = _sub(
        commands,
        "bench",
        "the paper's benchmark suite (Tables 1-5) and an OBB table here",
        "bvkit bench --meshes ../shared/meshes --peers --format json --out bench.json",
    )
    p.add_argument(
        "--meshes",
        metavar="DIR",
        help="folder of meshes (default $BVKIT_MESHES, else procedural shapes); with "
        "--collide: mesh files or folders, comma-separated (default hand.ply there)",
    )
    p.add_argument(
        "--collide",
        action="store_true",
        help="mesh-mesh collision instead (docs/collide.md): each mesh against its shifted "
        "copy, bvkit beside python-fcl, Coal and trueform where installed",
    )
    p.add_argument(
        "--targets",
        type=_list,
        help="targets to time, comma-separated (default: the SIMD ones here; 'scalar' adds "
        "the reference through the public API); Seq is always timed",
    )
    p.add_argument(
        "--threads",
        type=_list,
        help="thread counts for Table 5, comma-separated (default 1..cores)",
    )
    p.add_argument(
        "--reps",
        type=_positive,
        help="timed repetitions per measurement (default 20, as the paper; "
        "--bvh and --collide: interleaved rounds, default 5)",
    )
    p.add_argument("--warmup", type=int, default=1, help="untimed calls first (default 1)")
    p.add_argument(
        "--peers",
        action="store_true",
        help="also time numpy, trimesh and cyminiball (if installed)",
    )
    p.add_argument(
        "--bvh",
        nargs="?",
        const="all",
        metavar="KINDS",
        help="instead: hierarchy build and refit times of every volume type (or KINDS, "
        "comma-separated), median and SAH splits, beside Coal, python-fcl and trueform "
        "where installed; --meshes then also takes 'all' or names/files, --threads "
        "defaults to 1",
    )
    p.add_argument("--format", choices=("markdown", "json", "csv"), default="markdown")
    p.add_argument("--out", metavar="FILE", help="write to FILE instead of stdout")

    p = _sub(
        commands,
        "render",
        "the paper's Figure 4: meshes inside their volumes (PNG)",
        "bvkit render horse.ply --bv kdop26 --bv sphere:epos26 -o horse.png",
    )
    p.add_argument(
        "files", nargs="*", metavar="FILE", help="meshes or point files (default: the bench meshes)"
    )
    p.add_argument(
        "--bv",
        action="append",
        metavar="KIND",
        help="volume kind, repeatable: one row each (default aabb, kdop14, kdop26, epos26)",
    )
    p.add_argument("-o", "--out", required=True, metavar="PNG")
    p.add_argument(
        "--largest", action="store_true", help="render only the file with the most vertices"
    )
    p.add_argument(
        "--panel",
        type=_positive,
        default=360,
        metavar="PX",
        help="panel size in pixels (default 360)",
    )
    p.add_argument(
        "--faces",
        type=_positive,
        default=6000,
        help="triangles drawn per mesh, after decimation for display (default 6000)",
    )
    p.add_argument(
        "--up", choices=("x", "y", "z"), default="y", help="the data's up axis (default y)"
    )
    p.add_argument(
        "--bvh", metavar="KIND", help="draw one level of a hierarchy of KIND (e.g. kdop26) instead"
    )
    p.add_argument(
        "--collide",
        nargs="?",
        const="",
        metavar="B",
        help="draw FILE and mesh B (default: a copy of FILE) with their intersecting triangles "
        "in colour instead (one --bv: the trees' volume, default kdop18)",
    )
    p.add_argument(
        "--shift",
        type=float,
        metavar="F",
        help="--collide: move B by F times FILE's largest extent along x "
        "(default 0.1 for the copy, 0 for another mesh)",
    )
    p.add_argument(
        "--level", type=int, default=3, metavar="N", help="the level --bvh draws (default 3)"
    )
    p.add_argument(
        "--split", choices=("sah", "median"), default="sah", help="the --bvh split (default sah)"
    )
    p.add_argument(
        "--view",
        default="18,-60",
        metavar="ELEV,AZIM",
        help="camera angles in degrees (default 18,-60)",
    )
    _target_options(p)

    p = _sub(
        commands,
        "plot",
        "speed-ups from a bench JSON file, the paper's beside ours (PNG)",
        "bvkit bench --format json --out bench.json && bvkit plot bench.json -o speedups.png",
    )
    p.add_argument("bench_json", metavar="BENCH.json")
    p.add_argument("-o", "--out", required=True, metavar="PNG")

    p = _sub(
        commands,
        "export",
        "write a volume as a mesh (.ply, .obj, .glb)",
        "bvkit export horse.ply --bv kdop26 -o horse-kdop26.glb",
    )
    p.add_argument("file", metavar="FILE")
    p.add_argument(
        "--bv",
        default="kdop26",
        metavar="KIND",
        help=f"volume kind (default kdop26): {_KINDS_HELP}",
    )
    p.add_argument("-o", "--out", required=True, metavar="MESH")
    _target_options(p)

    commands.add_parser(
        "demo", help="every volume of every shared mesh, with timings", add_help=False
    )
    return parser


# ---------------------------------------------------------------------------


def _check_png(path: str) -> None:
    from bvkit.cli._load import CliError

    if not path.lower().endswith(".png"):
        raise CliError(f"{path}: the output must be a .png file")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise CliError(f"{path}: folder {folder} does not exist")


def _write(text: str, out) -> None:
    from bvkit.cli._load import CliError

    if out is None:
        print(text)
        return
    try:
        with open(out, "w") as f:
            f.write(text + "\n")
    except OSError as error:
        raise CliError(f"{out}: cannot write it ({error.strerror or error})") from None
    print(f"wrote {out}", file=sys.stderr)


def _compute(args) -> int:
    from bvkit.cli import _compute

    print(_compute.run(args.files, args.bv, args.format, args.target, args.threads))
    return 0


def _bench(args) -> int:
    import bvkit
    from bvkit.cli import _bench, _load

    if args.bvh is not None:
        from bvkit.cli import _bench_bvh

        return _bench_bvh.main(args, _write)
    if args.collide:
        return _bench_collide(args)

    available = bvkit.targets()
    chosen = args.targets or available[1:]
    for t in chosen:
        if t not in available and t != "seq":
            raise _load.CliError(f"unknown target {t!r}; available here: {', '.join(available)}")
    # Seq (the reference functions, timed directly) always comes first
    targets = ["seq"] + [t for t in available if t in chosen]
    if args.threads:
        threads = _load.thread_list(args.threads)
    else:
        threads = list(range(1, (os.cpu_count() or 1) + 1))
    if args.warmup < 0:
        raise _load.CliError("--warmup must be >= 0")
    shapes, source = _bench.load_shapes(args.meshes)
    bar = _bench.progress_bar(_bench.plan(shapes, targets, threads, args.peers))
    try:
        doc = _bench.run(shapes, targets, threads, args.reps or 20, args.warmup, args.peers, bar)
    finally:
        if bar is not None:
            bar.close()
    doc["source"] = source
    if args.format == "json":
        import json

        text = json.dumps(doc, indent=1)
    elif args.format == "csv":
        text = _bench.as_csv(doc).rstrip("\n")
    else:
        text = _bench.markdown(doc, source)
    _write(text, args.out)
    return 0


def _bench_collide(args) -> int:
    from bvkit.cli import _bench_collide, _load

    if args.format == "csv":
        raise _load.CliError("bench --collide writes markdown or json, not csv")
    paths = _bench_collide.mesh_paths(_list(args.meshes) if args.meshes else None)
    doc = _bench_collide.run(paths, reps=args.reps or 5)
    if args.format == "json":
        import json

        text = json.dumps(doc, indent=1)
    else:
        text = _bench_collide.markdown(doc)
    _write(text, args.out)
    return 0


def _render(args) -> int:
    from bvkit.cli import _bench, _kinds, _load, _render

    _check_png(args.out)
    try:
        elev, azim = (float(v) for v in args.view.split(","))
    except ValueError:
        raise _load.CliError(f"--view takes ELEV,AZIM in degrees, got {args.view!r}") from None
    if args.collide is not None:
        return _render_collide(args, elev, azim)
    if args.bvh:
        return _render_bvh(args, elev, azim)
    kinds = [_kinds.parse(s) for s in (args.bv or ["aabb", "kdop14", "kdop26", "epos26"])]
    if args.files:
        inputs = [_load.load(f) for f in args.files]
    else:
        shapes, _ = _bench.load_shapes(None)
        inputs = [
            _load.load(s.file) if s.file else _load.Input(None, s.name, s.points, None)
            for s in shapes
        ]
    if args.largest:
        inputs = [max(inputs, key=lambda i: len(i.points))]
    start = time.perf_counter()
    width, height = _render.render(
        inputs,
        kinds,
        args.out,
        target=args.target,
        threads=args.threads,
        panel_px=args.panel,
        max_faces=args.faces,
        up=args.up,
        elev=elev,
        azim=azim,
    )
    print(
        f"wrote {args.out} ({width} x {height} px, {len(inputs)} x {len(kinds)} panels, "
        f"{time.perf_counter() - start:.1f} s)"
    )
    return 0


def _render_collide(args, elev, azim) -> int:
    from bvkit.cli import _collide_render, _load

    if len(args.files) != 1:
        raise _load.CliError("--collide draws one FILE against B: give exactly one FILE")
    if args.bvh:
        raise _load.CliError("--collide and --bvh draw different pictures: give one of them")
    if args.bv and len(args.bv) > 1:
        raise _load.CliError("--collide takes one --bv (the trees' volume)")
    bv = args.bv[0] if args.bv else "kdop18"  # a tree's volume: bvkit.bvh checks the name
    a = _load.load(args.files[0])
    b = _load.load(args.collide) if args.collide else None
    shift = args.shift if args.shift is not None else (0.1 if b is None else 0.0)
    start = time.perf_counter()
    width, height, pairs, hit_a, hit_b = _collide_render.render_collision(
        a,
        b,
        args.out,
        shift=shift,
        bv=bv,
        threads=args.threads,
        panel_px=2 * args.panel,
        max_faces=2 * args.faces,
        up=args.up,
        elev=elev,
        azim=azim,
    )
    print(
        f"wrote {args.out} ({width} x {height} px, {pairs} intersecting pairs, "
        f"{hit_a} + {hit_b} triangles in colour, {time.perf_counter() - start:.1f} s)"
    )
    return 0


def _render_bvh(args, elev, azim) -> int:
    from bvkit.cli import _bvh_render, _load

    if len(args.files) != 1:
        raise _load.CliError("--bvh draws one file: give exactly one FILE")
    inp = _load.load(args.files[0])
    start = time.perf_counter()
    width, height, nodes = _bvh_render.render_level(
        inp,
        args.bvh,
        args.level,
        args.out,
        split=args.split,
        target=args.target,
        threads=args.threads,
        panel_px=2 * args.panel,
        max_faces=args.faces,
        up=args.up,
        elev=elev,
        azim=azim,
    )
    print(
        f"wrote {args.out} ({width} x {height} px, {nodes} nodes, "
        f"{time.perf_counter() - start:.1f} s)"
    )
    return 0


def _plot(args) -> int:
    from bvkit.cli import _plot

    _check_png(args.out)
    _plot.plot(_plot.read(args.bench_json), args.out)
    print(f"wrote {args.out}")
    return 0


def _export(args) -> int:
    from bvkit.cli import _export, _kinds, _load

    kind = _kinds.parse(args.bv)
    suffix = os.path.splitext(args.out)[1].lower()
    if suffix not in _export.FORMATS:
        raise _load.CliError(
            f"{args.out}: unknown output format {suffix or '(none)'!r}; use .ply, .obj or .glb"
        )
    inp = _load.load(args.file)
    volume = kind.compute(inp.points, args.target, args.threads)
    vertices, triangles = kind.mesh(volume)
    size = _export.export((vertices, triangles), args.out)
    print(
        f"wrote {args.out}: {kind.label} of {inp.name}, {len(vertices)} vertices, "
        f"{len(triangles)} triangles, {size} bytes"
    )
    return 0


_COMMANDS = {
    "compute": _compute,
    "bench": _bench,
    "render": _render,
    "plot": _plot,
    "export": _export,
}


def main(argv=None) -> int:
    """Entry point of the ``bvkit`` script; returns the exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ["demo"]:  # the demo parses its own arguments
        from bvkit.cli import demo

        return demo.main(argv[1:])
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    from bvkit.cli._load import CliError

    try:
        return _COMMANDS[args.command](args)
    except (CliError, ValueError, TypeError) as error:
        return _fail(str(error))
    except BrokenPipeError:  # `bvkit ... | head`: the reader left; nothing to report
        sys.stderr.close()
        return 141
    except OSError as error:
        return _fail(f"{getattr(error, 'filename', '') or ''} {error.strerror or error}".strip())
    except MemoryError:
        return _fail("out of memory")
    except KeyboardInterrupt:
        return _fail("interrupted", 130)
    except Exception as error:
        if os.environ.get("BVKIT_DEBUG"):
            raise
        return _fail(
            f"internal error: {type(error).__name__}: {error} (BVKIT_DEBUG=1 shows the traceback)"
        )


if __name__ == "__main__":
    sys.exit(main())
