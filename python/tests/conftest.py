"""Shared fixtures: the repository root, the `lrb` binary and `liblrb.so` built by
`cargo build --release` (tests/run-all.sh builds them before this suite)."""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
RELEASE = REPO / "target" / "release"


def thesis_cyclic_u():
    """The thesis cyclic protocol of `lrb bench` (`drivers::cyclic_path`): 0 -> +A ->
    -A -> 0 at 1 mm steps, amplitudes 25, 50, 100, 150 mm, two cycles each."""
    out = [0.0]

    def leg(a, b):
        n = max(round(abs(b - a) / 1.0), 1)
        out.extend(a + (b - a) * i / n for i in range(1, n + 1))

    for a in (25.0, 50.0, 100.0, 150.0):
        for _ in range(2):
            leg(0.0, a)
            leg(a, -a)
            leg(-a, 0.0)
    return np.array(out)


def read_csv(path):
    """A CSV of `lrb run` (or a history) as {column: float array}; `#` lines skipped,
    empty cells NaN."""
    lines = [
        l for l in Path(path).read_text().splitlines() if l.strip() and not l.startswith("#")
    ]
    header = [h.strip() for h in lines[0].split(",")]
    rows = [[float(c) if c.strip() else np.nan for c in l.split(",")] for l in lines[1:]]
    data = np.array(rows, dtype=np.float64).reshape(len(rows), len(header))
    return {h: data[:, i] for i, h in enumerate(header)}


@pytest.fixture(scope="session")
def lrb_bin():
    path = Path(os.environ.get("LRB_BIN", RELEASE / "lrb"))
    if not path.exists():
        subprocess.run(
            ["cargo", "build", "--release", "-p", "lrb-cli"], cwd=REPO, check=True
        )
    return path


@pytest.fixture(scope="session")
def liblrb():
    path = Path(os.environ.get("LIBLRB", RELEASE / "liblrb.so"))
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "-p", "lead-rubber-ffi"], cwd=REPO, check=True)
    return path


def lrb_run(lrb_bin, tmp_path, args, header, columns):
    """Writes a history CSV (`repr` floats: exact) and runs `lrb run` on it; returns the
    history as read back and the output columns."""
    hist = tmp_path / "history.csv"
    with open(hist, "w") as f:
        f.write(",".join(header) + "\n")
        for row in zip(*columns):
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    out = tmp_path / "out.csv"
    subprocess.run(
        [str(lrb_bin), "--quiet", "run", *args, "--history", str(hist), "--out", str(out)],
        check=True,
    )
    return read_csv(hist), read_csv(out)
