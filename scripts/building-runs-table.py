#!/usr/bin/env python3
"""The per-run table of docs/validation.md §5 from docs/data/building-runs.csv (written by
scripts/building-runs.sh): one Markdown row per record and scale.

    python3 scripts/building-runs-table.py [docs/data/building-runs.csv]
"""
import csv
import sys


def limit_states(cell):
    """`name@8.990s/16 ...` -> `name 8.990s (16), ...` (– when none)."""
    if not cell:
        return "–"
    out = []
    for item in cell.split():
        name, rest = item.split("@")
        time, count = rest.split("/")
        out.append(f"{name} {time} ({count})")
    return ", ".join(out)


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "docs/data/building-runs.csv"
    print("| record | × | end | peak γ = \\|u\\|/Tr | P min kN | peak spring ε_t "
          "| limit states, first reached (bearings) | iterations mean / max |")
    print("|---|---|---|---|---|---|---|---|")
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            print(f"| {r['record']} | {r['scale']} | {r['end']} "
                  f"| {float(r['peak_shear_strain']):.2f} | {float(r['min_axial_kN']):.0f} "
                  f"| {float(r['peak_tensile_strain']):.3f} | {limit_states(r['limit_states'])} "
                  f"| {r['iterations_mean']} / {r['iterations_max']} |")


if __name__ == "__main__":
    main()
