"""The 3-D element (ndm 3, ndf 6) inside OpenSees: along any azimuth it reproduces the 2-D
element, and a 3-D base-isolated mass under both components of a recorded motion runs to
the end."""

from __future__ import annotations

import math
import re

import openseespy.opensees as ops
import pytest

import lead_rubber_opensees as lro
from helpers import (FULL_SCALE, REPO, Lrb, analysis_static, bearing_2d, cyclic_path, push,
                     read_ground_motion, rel_diff)

H = 117.0
# The fixed part of a 3-D bearing record (include/lrb.h), read from the header the shim is
# built against: the eps_max block follows it.
STATE3D_FIXED_LEN = int(re.search(r"#define LRB_STATE3D_FIXED_LEN (\d+)",
                                  (REPO / "include" / "lrb.h").read_text()).group(1))


def bearing_3d(p_axial: float, azimuth_deg: float, load_steps: int = 10) -> None:
    """A vertical 3-D bearing (local x = global Z) whose local y axis points at
    `azimuth_deg` in the horizontal plane; node 2 free in X and Z, Y and the rotations
    fixed, so that a push along global X runs at -azimuth in the bearing's own (y, z)
    plane. P is a nodal load along -Z."""
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    ops.node(1, 0.0, 0.0, 0.0)
    ops.node(2, 0.0, 0.0, H)
    ops.fix(1, 1, 1, 1, 1, 1, 1)
    ops.fix(2, 0, 1, 0, 1, 1, 1)
    a = math.radians(azimuth_deg)
    lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb", orient=(math.cos(a), math.sin(a), 0.0))
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(2, 0.0, 0.0, -p_axial, 0.0, 0.0, 0.0)
    analysis_static()
    ops.integrator("LoadControl", 1.0 / load_steps)
    ops.analysis("Static")
    assert ops.analyze(load_steps) == 0
    ops.loadConst("-time", 0.0)
    ops.timeSeries("Linear", 2)
    ops.pattern("Plain", 2, 2)
    ops.load(2, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@pytest.mark.parametrize("azimuth", [0.0, 30.0, 90.0, 135.0, 247.5])
def test_3d_element_along_an_azimuth_reproduces_the_2d_element(azimuth):
    """Cyclic to +/-120 mm at P = 268 kN (past the critical point). Bound 1e-8 relative
    (1 kN floor): both analyses converge to 1e-12 mm, the Rust tests show the spatial
    bearing is rotation invariant to ~1e-13."""
    path = cyclic_path([120.0], 1, 2.0)
    bearing_2d("thesis-lrb", 268.0)
    two = push(path, record=lambda: (ops.eleForce(1)[3], ops.eleResponse(1, "P")[0],
                                     ops.nodeDisp(2, 2)))
    bearing_3d(268.0, azimuth)
    three = push(path, record=lambda: (ops.eleForce(1)[6], ops.eleResponse(1, "P")[0],
                                       ops.nodeDisp(2, 3), ops.eleForce(1)[7]))
    assert len(two) == len(three) == len(path)
    worst = 0.0
    for (f2, p2, w2), (f3, p3, w3, transverse) in zip(two, three):
        worst = max(worst, rel_diff(f3, f2, 1.0), rel_diff(p3, p2, 1.0),
                    rel_diff(w3, w2, 1e-3), abs(transverse) / max(abs(f2), 1.0))
    print(f"azimuth {azimuth}: worst {worst:.2e}")
    assert worst < 1e-8
    assert ops.eleType(1) == "LeadRubberMechanistic3d"
    lrb = Lrb()
    record = lrb.record_len("thesis-lrb", "element3d_state_len")
    cells = lrb.record_len("thesis-lrb", "state3d_len") - STATE3D_FIXED_LEN
    lengths = {"globalForce": 12, "basicForce": 6, "basicDeformation": 6, "localForce": 12,
               "tangent": 144, "committedState": record, "state": record, "z": 2, "theta": 2,
               "P": 1, "F": 2, "lateralStiffness": 4, "eps0": 1, "eps_max_peak": 1,
               "eps_max": cells, "limitStates": 1}
    for name, n in lengths.items():
        assert len(ops.eleResponse(1, name)) == n, name


def test_3d_base_isolated_mass_under_a_bidirectional_record_runs_to_the_end():
    """A rigid slab on four full-scale bearings at the corners of a 6 m square, both
    horizontal components of FF01 (a along X, b along Y), 15 s, Newmark."""
    dt, ax = read_ground_motion("FF01a_NORTHR_MUL009.csv")
    _, ay = read_ground_motion("FF01b_NORTHR_MUL279.csv")
    h = 25 * 8.0 + 24 * 3.0
    w_total = 8000.0
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    corners = [(0.0, 0.0), (6000.0, 0.0), (6000.0, 6000.0), (0.0, 6000.0)]
    ops.node(100, 3000.0, 3000.0, h)  # slab centre: the master of a rigid diaphragm
    m = w_total / 9806.65
    ops.mass(100, m, m, m, 0.0, 0.0, m * (6000.0 ** 2) / 6.0)
    for k, (x, y) in enumerate(corners, start=1):
        ops.node(k, x, y, 0.0)
        ops.fix(k, 1, 1, 1, 1, 1, 1)
        ops.node(10 + k, x, y, h)
        ops.rigidLink("beam", 100, 10 + k)
        lro.lead_rubber_element(k, k, 10 + k, params=FULL_SCALE)
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(100, 0.0, 0.0, -w_total, 0.0, 0.0, 0.0)
    ops.system("UmfPack")
    ops.numberer("RCM")
    ops.constraints("Transformation")
    ops.test("NormDispIncr", 1e-9, 30, 0)
    ops.algorithm("Newton")
    ops.integrator("LoadControl", 0.1)
    ops.analysis("Static")
    assert ops.analyze(10) == 0
    ops.loadConst("-time", 0.0)
    ops.wipeAnalysis()
    ops.timeSeries("Path", 2, "-dt", dt, "-values", *ax)
    ops.timeSeries("Path", 3, "-dt", dt, "-values", *ay)
    ops.pattern("UniformExcitation", 2, 1, "-accel", 2)
    ops.pattern("UniformExcitation", 3, 2, "-accel", 3)
    ops.system("UmfPack")
    ops.numberer("RCM")
    ops.constraints("Transformation")
    ops.test("NormDispIncr", 1e-9, 30, 0)
    ops.algorithm("Newton")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")
    steps, peak = 1500, 0.0
    for i in range(steps):
        assert ops.analyze(1, dt) == 0, f"step {i}"
        peak = max(peak, math.hypot(ops.nodeDisp(100, 1), ops.nodeDisp(100, 2)))
    p = [ops.eleResponse(k, "P")[0] for k in range(1, 5)]
    print(f"peak resultant slab displacement {peak:.1f} mm; bearing P {p}")
    assert 20.0 < peak < 600.0
    assert all(pk > 0.0 for pk in p)
    assert sum(p) == pytest.approx(w_total, rel=0.2)  # dynamic overturning aside
