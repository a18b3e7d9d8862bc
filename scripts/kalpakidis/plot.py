#!/usr/bin/env python3
"""Force-displacement overlay and peak force per cycle of one or more histories.

    python scripts/kalpakidis/plot.py --out docs/img/kalpakidis-2010.png \
        docs/data/kalpakidis-2010/test.csv:measured \
        docs/data/kalpakidis-2010/leadrubberx.csv:LeadRubberX [more.csv:label ...]

Each input is FILE[:LABEL] (a CSV read like peaks.py reads it; the label defaults to the
file name). Left panel: F against u for every file; right panel: the peak positive force
of each cycle (peaks.py's definition) against the cycle number. The first file is drawn
as the reference (black). Needs numpy and matplotlib (Agg backend, no display).
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.dont_write_bytecode = True  # no __pycache__ next to the scripts
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from peaks import cycle_peaks, read_columns  # noqa: E402


def split_spec(spec):
    path, sep, label = spec.rpartition(":")
    if not sep or not path:
        return spec, os.path.splitext(os.path.basename(spec))[0]
    return path, label


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("inputs", nargs="+", metavar="FILE[:LABEL]")
    ap.add_argument("--out", required=True, help="output image (png, svg, pdf)")
    ap.add_argument("--u-col", help="displacement column (default: u_mm, else u)")
    ap.add_argument("--f-col", help="force column (default: F_kN, else F)")
    ap.add_argument("--cycles", type=int, metavar="N", help="right panel: only the first N cycles")
    ap.add_argument("--title", default="Kalpakidis et al. (2010) 20-in LRB, lead-core heating test")
    args = ap.parse_args(argv)

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 5), gridspec_kw={"width_ratios": [1.15, 1]})
    colors = ["black", "tab:red", "tab:blue", "tab:green", "tab:orange", "tab:purple"]
    for i, spec in enumerate(args.inputs):
        path, label = split_spec(spec)
        u, f = read_columns(path, [args.u_col, args.f_col])
        peaks = cycle_peaks(u, f)
        if args.cycles:
            peaks = peaks[: args.cycles]
        c = colors[i % len(colors)]
        ax1.plot(u, f, color=c, lw=1.1 if i == 0 else 0.9, alpha=0.9 if i == 0 else 0.75,
                 zorder=3 if i == 0 else 2, label=label)
        ax2.plot(range(1, len(peaks) + 1), peaks, color=c, marker="o" if i == 0 else "s",
                 ms=4, lw=1.2, label=label)
    ax1.set_xlabel("lateral displacement u (mm)")
    ax1.set_ylabel("lateral force F (kN)")
    ax1.set_title("force-displacement")
    ax1.axhline(0, color="0.7", lw=0.5)
    ax1.axvline(0, color="0.7", lw=0.5)
    ax1.grid(alpha=0.3)
    ax1.legend(loc="upper left", fontsize=9)
    ax2.set_xlabel("cycle")
    ax2.set_ylabel("peak positive force per cycle (kN)")
    ax2.set_title("peak +F per cycle (cycles split at upward zero crossings of u)")
    ax2.title.set_fontsize(10)
    ax2.grid(alpha=0.3)
    ax2.legend(loc="upper right", fontsize=9)
    fig.suptitle(args.title)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out, dpi=130)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
