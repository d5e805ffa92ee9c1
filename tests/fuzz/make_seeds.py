"""Writes the seed corpus of fuzz_bvkit (tests/fuzz/corpus/): one small input per
operation x layout x value mode, plus hostile values. Deterministic; rerun
after changing the input format in fuzz_bvkit.cc.

    python3 tests/fuzz/make_seeds.py
"""

import random
import struct
from pathlib import Path

OUT = Path(__file__).resolve().parent / "corpus"
OPS = 9  # kAabb .. kBatchSphere
LAYOUTS = 8


def header(f64, layout, misaligned, mode, h1, op, param, target, threads, objects, flags):
    h0 = int(f64) | layout << 1 | int(misaligned) << 4 | mode << 5
    return bytes([h0, h1, op, param, target, threads, objects, flags])


def payload(rng, f64, mode, n):
    if mode == 0:
        fmt = "<d" if f64 else "<f"
        specials = [0.0, -0.0, 1.0, 1e-310 if f64 else 1e-40, 3.4e38, 1e7, -2.5]
        return b"".join(
            struct.pack(fmt, rng.choice(specials) if rng.random() < 0.3 else rng.uniform(-10, 10))
            for _ in range(3 * n)
        )
    width = 1 if mode == 1 else 2
    return bytes(rng.randrange(256) for _ in range(3 * n * width))


def main():
    rng = random.Random(20100527)
    OUT.mkdir(exist_ok=True)
    count = 0
    for op in range(OPS):
        for layout in range(LAYOUTS):
            f64 = (op + layout) % 2 == 1
            mode = (op * 3 + layout) % 4
            h1 = rng.randrange(256)
            seed = header(
                f64,
                layout,
                f64 and layout == 0,
                mode,
                h1,
                op,
                rng.randrange(256),
                rng.randrange(5),
                rng.randrange(9),
                rng.randrange(8),
                0,
            )
            seed += payload(rng, f64, mode, rng.choice([1, 2, 17, 40]))
            (OUT / f"op{op}_layout{layout}").write_bytes(seed)
            count += 1
    # Hostile values: NaN / inf rows, an out-of-range index, bad offsets, the double maximum.
    nan = struct.pack("<f", float("nan"))
    (OUT / "nan_row").write_bytes(
        header(0, 0, 0, 0, 0, 1, 3, 0, 1, 0, 0) + struct.pack("<fff", 1, 2, 3) + nan * 3
    )
    (OUT / "bad_index").write_bytes(header(0, 6, 0, 1, 5, 4, 2, 1, 2, 0, 1) + bytes(range(60)))
    (OUT / "bad_offsets").write_bytes(header(1, 0, 0, 1, 0, 6, 0, 0, 2, 5, 4) + bytes(range(90)))
    big = struct.pack("<d", 1.7976931348623157e308)
    (OUT / "dbl_max").write_bytes(
        header(1, 0, 0, 0, 0, 1, 1, 0, 1, 0, 0)
        + big * 3
        + big * 2
        + struct.pack("<d", -1.7976931348623157e308)
    )
    (OUT / "subnormal_sphere").write_bytes(
        header(1, 0, 0, 0, 0, 4, 0, 0, 1, 0, 0)
        + b"".join(struct.pack("<d", k * 5e-324) for k in (1, 0, -1, 3, 1, 0, -7, 2, 1))
    )
    print(f"wrote {count + 5} seeds to {OUT}")


if __name__ == "__main__":
    main()
