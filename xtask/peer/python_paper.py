#!/usr/bin/env python3
"""Time the paper scenario through the Python bindings (`synctrack.run`), for the row
"paper run from Python / CLI process" of `cargo xtask bench`.

Each repetition is one `synctrack.run(path)` call in this interpreter: parse and validate,
simulate, and build the summary dict and the numpy trace arrays. The import of the module is
not counted (a notebook pays it once). Prints `wall_s=MEDIAN min_s=... max_s=...` on stdout;
exits 3 when the module is not installed (`pip install ./crates/python`).

Usage: python_paper.py SCENARIO [--reps N]
"""
import argparse
import sys
import time

try:
    import synctrack
except ImportError:
    print("synctrack is not installed: pip install ./crates/python", file=sys.stderr)
    sys.exit(3)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("scenario")
    ap.add_argument("--reps", type=int, default=7)
    args = ap.parse_args()
    walls = []
    for _ in range(args.reps):
        t0 = time.perf_counter()
        r = synctrack.run(args.scenario)
        walls.append(time.perf_counter() - t0)
        assert r.summary["status"] == "ok", r.summary["status"]
    walls.sort()
    print(f"wall_s={walls[len(walls) // 2]} min_s={walls[0]} max_s={walls[-1]}")


if __name__ == "__main__":
    main()
