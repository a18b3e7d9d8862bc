#!/usr/bin/env python3
"""Peak positive lateral force per cycle of a displacement/force history.

    python3 scripts/kalpakidis/peaks.py FILE.csv [--u-col NAME] [--f-col NAME]
                                       [--cycles N] [--compare REF.csv]

FILE.csv is a comma-separated file with a header line naming its columns; lines that
start with '#' are skipped. Cycles are split at the upward zero crossings of u (the
first sample with u >= 0 after a sample with u < 0 opens a new cycle); the first cycle
starts at the first sample. The samples after the last upward crossing do not form a
closed cycle and are ignored. The peak of a cycle is the largest force within it.

Without --compare it prints, per cycle, the peak force and its ratio to cycle 1. With
--compare REF.csv (columns found the same way: u_mm or u, F_kN or F) it prints, per cycle, the peak of FILE, the peak
of REF, the difference of the ratios (FILE - REF) and the relative peak error
(FILE/REF - 1), then the largest absolute value of each over the compared cycles.
--cycles N limits the table (and the maxima) to the first N cycles. Needs numpy only.
"""
import argparse
import sys

import numpy as np


# Column names tried when none is given: the test files' and `lrb run`'s.
DEFAULT_COLUMNS = (("u_mm", "u"), ("F_kN", "F"))


def read_columns(path, names):
    """The named columns of a CSV file as float arrays (comment lines '#' skipped); a
    name None takes the first of DEFAULT_COLUMNS present in the file."""
    with open(path, encoding="utf-8") as fh:
        lines = [ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        sys.exit(f"{path}: no header line")
    header = [h.strip() for h in lines[0].split(",")]
    names = [n if n is not None else next((c for c in DEFAULT_COLUMNS[k] if c in header),
                                          DEFAULT_COLUMNS[k][0])
             for k, n in enumerate(names)]
    missing = [n for n in names if n not in header]
    if missing:
        sys.exit(f"{path}: no column {', '.join(missing)} (columns: {', '.join(header)})")
    idx = [header.index(n) for n in names]
    rows = [ln.split(",") for ln in lines[1:]]
    try:
        data = np.array([[float(r[i]) for i in idx] for r in rows], dtype=float)
    except (ValueError, IndexError) as exc:
        sys.exit(f"{path}: bad data line ({exc})")
    if data.shape[0] < 2:
        sys.exit(f"{path}: fewer than two data lines")
    return [data[:, k] for k in range(len(names))]


def cycle_peaks(u, f):
    """Peak force of each closed cycle (cycles split at the upward zero crossings of u)."""
    starts = np.flatnonzero((u[:-1] < 0.0) & (u[1:] >= 0.0)) + 1
    bounds = np.concatenate(([0], starts))
    return np.array([f[a:b].max() for a, b in zip(bounds[:-1], bounds[1:])])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("file", help="CSV file with a displacement and a force column")
    ap.add_argument("--u-col", help="displacement column (default: u_mm, else u)")
    ap.add_argument("--f-col", help="force column (default: F_kN, else F)")
    ap.add_argument("--compare", metavar="REF.csv", help="reference file (same columns)")
    ap.add_argument("--cycles", type=int, metavar="N", help="only the first N cycles")
    args = ap.parse_args(argv)

    u, f = read_columns(args.file, [args.u_col, args.f_col])
    peaks = cycle_peaks(u, f)
    if peaks.size == 0:
        sys.exit(f"{args.file}: no closed cycle (no upward zero crossing of u)")
    if args.cycles:
        peaks = peaks[: args.cycles]
    ratio = peaks / peaks[0]

    if not args.compare:
        print(f"# {args.file}: {peaks.size} cycles")
        print(f"{'cycle':>5}  {'peak +F':>9}  {'ratio':>6}")
        for k, (p, r) in enumerate(zip(peaks, ratio), 1):
            print(f"{k:>5}  {p:9.1f}  {r:6.3f}")
        return 0

    ur, fr = read_columns(args.compare, [args.u_col, args.f_col])
    ref = cycle_peaks(ur, fr)
    if ref.size == 0:
        sys.exit(f"{args.compare}: no closed cycle")
    n = min(peaks.size, ref.size)
    if peaks.size != ref.size and not args.cycles:
        print(f"# note: {peaks.size} cycles in {args.file}, {ref.size} in {args.compare}; "
              f"comparing the first {n}")
    p, q = peaks[:n], ref[:n]
    rp, rq = p / p[0], q / q[0]
    dratio = rp - rq
    relerr = p / q - 1.0
    print(f"# {args.file} vs reference {args.compare}: {n} cycles")
    print(f"{'cycle':>5}  {'peak +F':>9}  {'ref +F':>9}  {'ratio':>6}  {'ref':>6}  "
          f"{'d ratio':>8}  {'rel err':>8}")
    for k in range(n):
        print(f"{k + 1:>5}  {p[k]:9.1f}  {q[k]:9.1f}  {rp[k]:6.3f}  {rq[k]:6.3f}  "
              f"{dratio[k]:+8.3f}  {100 * relerr[k]:+7.1f}%")
    kd = int(np.argmax(np.abs(dratio)))
    ke = int(np.argmax(np.abs(relerr)))
    print(f"max |d ratio| = {abs(dratio[kd]):.3f} (cycle {kd + 1})")
    print(f"max |rel err| = {100 * abs(relerr[ke]):.1f}% (cycle {ke + 1})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
