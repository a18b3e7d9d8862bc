"""Cost of `lead_rubber.run` over the thesis cyclic protocol against the Rust loop.

The Rust loop is `lrb bench --preset thesis-lrb` (the same protocol, P = 178 kN held by
the outer Newton, committing after each of the 2 601 points: 7 777 state
determinations): its median per state determination times its calls is one run. The
Python side is the median of `run(..., frame=False)` (dict of arrays) and of `run(...)`
(pandas DataFrame, when pandas is installed) over the same repeats.
Usage (repository root): python python/bench/run_timing.py [--repeats N] [--lrb PATH]
"""

import argparse
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import lead_rubber as lr

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from conftest import thesis_cyclic_u  # noqa: E402


def median_ms(f, repeats):
    f()  # warm-up
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(times))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--lrb", default="target/release/lrb")
    a = ap.parse_args()
    out = subprocess.run(
        [a.lrb, "--quiet", "bench", "--preset", "thesis-lrb", "--repeats", str(a.repeats)],
        check=True, capture_output=True, text=True,
    ).stdout
    m = re.search(r"median (\d+(?:\.\d+)?) ns per state determination \((\d+) repeats x (\d+) calls\)", out)
    ns, calls = float(m.group(1)), int(m.group(3))
    rust_ms = ns * calls / 1e6
    p = lr.Params.preset("thesis-lrb")
    u = thesis_cyclic_u()
    P = np.full_like(u, 178.0)
    dict_ms = median_ms(lambda: lr.run(p, u, P=P, frame=False), a.repeats)
    print(f"rust loop (lrb bench): {rust_ms:.2f} ms per run ({ns:.0f} ns x {calls} calls)")
    print(f"lead_rubber.run, dict: {dict_ms:.2f} ms per run, ratio {dict_ms / rust_ms:.3f}")
    try:
        import pandas  # noqa: F401

        df_ms = median_ms(lambda: lr.run(p, u, P=P), a.repeats)
        print(f"lead_rubber.run, DataFrame: {df_ms:.2f} ms per run, ratio {df_ms / rust_ms:.3f}")
    except ImportError:
        print("pandas not installed: DataFrame not timed")


if __name__ == "__main__":
    main()
