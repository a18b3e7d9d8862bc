"""Shared helpers of the OpenSees tests: the `lrb run` reference, model builders and
analysis drivers. Units kN, mm, s throughout.

References are always computed at test time (from target/release/lrb or from liblrb
through ctypes), never read from committed numbers.
"""

from __future__ import annotations

import csv
import ctypes
import math
import os
import subprocess
from pathlib import Path

import openseespy.opensees as ops

import lead_rubber_opensees as lro

REPO = Path(os.environ.get("LRB_REPO_ROOT") or Path(__file__).resolve().parents[3])
LRB_BIN = Path(os.environ.get("LRB_BIN") or REPO / "target" / "release" / "lrb")
GROUND_MOTIONS = REPO / "tests" / "data" / "ground-motions"
FULL_SCALE = REPO / "docs" / "examples" / "full-scale-lrb.toml"
G = 9806.65  # mm/s^2

# Newton tolerance of every OpenSees analysis here: displacement increments below 1e-12 mm
# (the quadratic convergence of the consistent tangent reaches it in 2-4 iterations), so
# the converged states agree with the references to ~1e-12 and the 1e-8 bounds of the
# tests leave four orders of magnitude for the accumulation over long histories.
TOL = 1e-12


# ------------------------------------------------------------------ lrb run --

def lrb_run(tmp_path: Path, preset: str, u: list[float], axial: list[float],
            control: str = "P") -> list[dict[str, float]]:
    """Runs `lrb run` on the history (u, P) or (u, w) and returns its rows."""
    if not LRB_BIN.is_file():
        raise RuntimeError(f"{LRB_BIN} is missing: cargo build --release -p lrb-cli")
    hist = tmp_path / f"history_{len(list(tmp_path.iterdir()))}.csv"
    with hist.open("w") as f:
        f.write(f"u,{control}\n")
        for a, b in zip(u, axial):
            f.write(f"{a!r},{b!r}\n")
    out = hist.with_suffix(".out.csv")
    args = [str(LRB_BIN), "run", "-q", "--history", str(hist), "--out", str(out)]
    args += ["--params", preset] if preset.endswith(".toml") else ["--preset", preset]
    subprocess.run(args, check=True, capture_output=True, text=True)
    with out.open() as f:
        return [{k: float(v) if v != "" else math.nan for k, v in row.items()}
                for row in csv.DictReader(line for line in f if not line.startswith("#"))]


def height(preset: str) -> float:
    """Bearing height H of a preset (lrb run reports nothing else; the thesis specimens
    are 117 mm: 20 x 3 mm rubber + 19 x 3 mm shims)."""
    return {"thesis-lrb": 117.0, "thesis-elastomeric": 117.0}[preset]


# ------------------------------------------------------------------ models --

def analysis_static() -> None:
    ops.system("FullGeneral")
    ops.numberer("Plain")
    ops.constraints("Plain")
    ops.test("NormDispIncr", TOL, 50, 0)
    ops.algorithm("Newton")


def bearing_2d(preset: str, p_axial: float, element=None, load_steps: int = 10) -> None:
    """A vertical 2-D bearing, node 1 (bottom plate) fixed, node 2 (top plate) at (0, H)
    free in x and y, top rotation fixed (the thesis tests); the axial load P is a nodal
    load at node 2, applied in `load_steps` load-control steps and then held constant.
    `element(tag, i, j)` makes the bearing (default: ours with `preset`). Pattern 2 is a
    unit reference load in x for displacement control."""
    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    ops.node(1, 0.0, 0.0)
    ops.node(2, 0.0, height(preset) if element is None else element.height)
    ops.fix(1, 1, 1, 1)
    ops.fix(2, 0, 0, 1)
    if element is None:
        lro.lead_rubber_element(1, 1, 2, preset=preset)
    else:
        element(1, 1, 2)
    apply_axial_load(p_axial, load_steps, dof=2, ndf=3)


def apply_axial_load(p_axial: float, load_steps: int, dof: int, ndf: int) -> None:
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    load = [0.0] * ndf
    load[dof - 1] = -p_axial
    ops.load(2, *load)
    analysis_static()
    ops.integrator("LoadControl", 1.0 / load_steps)
    ops.analysis("Static")
    if ops.analyze(load_steps) != 0:
        raise RuntimeError(f"axial load {p_axial} kN did not converge")
    ops.loadConst("-time", 0.0)
    ops.timeSeries("Linear", 2)
    ops.pattern("Plain", 2, 2)
    ref = [0.0] * ndf
    ref[0] = 1.0
    ops.load(2, *ref)


def push(path: list[float], node: int = 2, dof: int = 1, record=None) -> list:
    """Displacement control of `dof` of `node` through the targets `path` (one analysis
    step per target); calls `record()` after every step and returns its values. Stops at
    the first failed step (the list is then shorter than the path)."""
    out = []
    du_prev = None
    current = ops.nodeDisp(node, dof)
    for target in path:
        du = target - current
        if du_prev is None or du != du_prev:
            ops.integrator("DisplacementControl", node, dof, du)
            ops.analysis("Static")
            du_prev = du
        if ops.analyze(1) != 0:
            break
        current = target
        out.append(record() if record is not None else None)
    return out


def our_record_2d() -> tuple[float, float, float, float]:
    """(u, w, F, P) of our 2-D element 1 in its own basic system."""
    bd = ops.eleResponse(1, "basicDeformation")
    bf = ops.eleResponse(1, "basicForce")
    return bd[1], -bd[0], bf[1], -bf[0]


def cyclic_path(amplitudes, cycles: int, du: float) -> list[float]:
    """0 -> +A -> -A -> 0 per cycle and amplitude at steps du (the first point excluded),
    as lead_rubber::drivers::cyclic_path."""
    out = []
    last = 0.0

    def leg(a, b):
        n = max(1, round(abs(b - a) / du))
        for i in range(1, n + 1):
            out.append(a + (b - a) * i / n)

    for amp in amplitudes:
        for _ in range(cycles):
            leg(last, amp)
            leg(amp, -amp)
            leg(-amp, 0.0)
            last = 0.0
    return out


def read_ground_motion(name: str) -> tuple[float, list[float]]:
    """(dt, accelerations in mm/s^2) of a record in tests/data/ground-motions."""
    path = GROUND_MOTIONS / name
    t, a = [], []
    with path.open() as f:
        for line in f:
            if line.startswith("#") or line.startswith("time"):
                continue
            ti, ai = line.split(",")
            t.append(float(ti))
            a.append(float(ai) * G)
    return t[1] - t[0], a


def rel_diff(a: float, b: float, floor: float) -> float:
    return abs(a - b) / max(abs(b), floor)


# ------------------------------------------------- liblrb through ctypes --

class Lrb:
    """The installed liblrb.so (the one the shim uses), for reference loops written in
    Python: the 2-D handle API of include/lrb.h."""

    class Geometry2d(ctypes.Structure):
        _fields_ = [("node_i", ctypes.c_double * 2), ("node_j", ctypes.c_double * 2),
                    ("orientation", ctypes.c_double * 2), ("shear_distance", ctypes.c_double),
                    ("rotational_stiffness", ctypes.c_double)]

    def __init__(self):
        pkg = Path(lro.__file__).parent
        self.lib = ctypes.CDLL(str(pkg / lro.build_info()["liblrb_soname"]))
        L = self.lib
        vp, dp, sz = ctypes.c_void_p, ctypes.POINTER(ctypes.c_double), ctypes.c_size_t
        L.lrb_params_preset.argtypes = [ctypes.c_char_p, ctypes.POINTER(vp)]
        L.lrb_params_from_toml.argtypes = [ctypes.c_char_p, sz, ctypes.POINTER(vp)]
        L.lrb_params_free.argtypes = [vp]
        L.lrb_element_new_2d.argtypes = [vp, ctypes.POINTER(Lrb.Geometry2d), ctypes.POINTER(vp)]
        L.lrb_element_free.argtypes = [vp]
        L.lrb_element_set_trial.argtypes = [vp, dp, sz, ctypes.c_double, vp]
        L.lrb_element_resisting_force.argtypes = [vp, dp, sz]
        L.lrb_element_tangent.argtypes = [vp, dp, sz]
        L.lrb_element_initial_tangent.argtypes = [vp, dp, sz]
        L.lrb_element_commit.argtypes = [vp]
        L.lrb_params_to_values.argtypes = [vp, dp, sz]

    def record_len(self, preset: str, query: str) -> int:
        """The record length that `lrb_<query>` (e.g. ``"element2d_state_len"``) gives for
        a preset: it depends on the parameters (one tension memory per fibre)."""
        p = ctypes.c_void_p()
        assert self.lib.lrb_params_preset(preset.encode(), ctypes.byref(p)) == 0
        f = getattr(self.lib, f"lrb_{query}")
        f.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_size_t)]
        n = ctypes.c_size_t(0)
        rc = f(p, ctypes.byref(n))
        self.lib.lrb_params_free(p)
        assert rc == 0 and n.value > 0
        return n.value

    def preset_values(self, preset: str) -> list[float]:
        """The flat values (lrb_params_to_values, 18 entries) of a preset."""
        p = ctypes.c_void_p()
        assert self.lib.lrb_params_preset(preset.encode(), ctypes.byref(p)) == 0
        v = (ctypes.c_double * 18)()
        rc = self.lib.lrb_params_to_values(p, v, 18)
        self.lib.lrb_params_free(p)
        assert rc == 0
        return list(v)

    def element_2d(self, params_toml: Path | None, preset: str | None, h: float):
        p = ctypes.c_void_p()
        if preset is not None:
            rc = self.lib.lrb_params_preset(preset.encode(), ctypes.byref(p))
        else:
            text = params_toml.read_bytes()
            rc = self.lib.lrb_params_from_toml(text, len(text), ctypes.byref(p))
        assert rc == 0
        g = Lrb.Geometry2d((0.0, 0.0), (0.0, h), (0.0, 0.0), 0.5, -1.0)
        e = ctypes.c_void_p()
        assert self.lib.lrb_element_new_2d(p, ctypes.byref(g), ctypes.byref(e)) == 0
        self.lib.lrb_params_free(p)
        return e

    def trial(self, e, ug: list[float]):
        """(force[6], tangent 6x6 as rows) of a trial; raises on failure."""
        u = (ctypes.c_double * 6)(*ug)
        rc = self.lib.lrb_element_set_trial(e, u, 6, 0.0, None)
        if rc != 0:
            raise RuntimeError(f"reference trial failed ({rc})")
        f = (ctypes.c_double * 6)()
        k = (ctypes.c_double * 36)()
        self.lib.lrb_element_resisting_force(e, f, 6)
        self.lib.lrb_element_tangent(e, k, 36)
        return list(f), [[k[i + 6 * j] for j in range(6)] for i in range(6)]

    def initial(self, e):
        k = (ctypes.c_double * 36)()
        self.lib.lrb_element_initial_tangent(e, k, 36)
        return [[k[i + 6 * j] for j in range(6)] for i in range(6)]


def solve2(a, b):
    """Solves the 2x2 system a x = b."""
    det = a[0][0] * a[1][1] - a[0][1] * a[1][0]
    return [(b[0] * a[1][1] - a[0][1] * b[1]) / det, (a[0][0] * b[1] - a[1][0] * b[0]) / det]
