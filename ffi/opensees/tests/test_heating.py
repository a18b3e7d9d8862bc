"""Lead-core heating inside OpenSees: the element passes the domain's time increment.

The heated 20-in bearing of Kalpakidis et al. (2010) (docs/examples/kalpakidis-2010-lrb.toml,
conduction on) is driven through the first ROWS rows of its test history
(docs/data/kalpakidis-2010/history.csv: t, u, P = 1441 kN). OpenSees applies P as a nodal
load (10 load-control steps, then `loadConst`) and imposes the lateral displacement with an
`sp` constraint whose Path time series is the history's (t, u), in a static analysis whose
LoadControl step is the history's 0.01 s: the domain time then is the history's t, and
every step hands the element dt = t_k - t_(k-1) (docs/opensees.md, "Time and lead-core
heating"). Displacement control, which the other agreement tests use, cannot drive a
heated bearing: its pseudo-time is the load factor, not a time.

`lrb run` on the same rows (its `t` column gives the same dt) is the reference: the lead's
temperature rise and the shear force agree to 1e-8. With the domain time running backwards
in every step the element is told dt = 0 every step: an adiabatic core, `lrb run`'s answer
with `conduction = false`, and a heating clock that never starts.
"""

from __future__ import annotations

import csv
import ctypes
import math
import subprocess
from pathlib import Path

import openseespy.opensees as ops
import pytest

import lead_rubber_opensees as lro
from helpers import LRB_BIN, REPO, TOL, Lrb, our_record_2d, rel_diff

PARAMS = REPO / "docs" / "examples" / "kalpakidis-2010-lrb.toml"
HISTORY = REPO / "docs" / "data" / "kalpakidis-2010" / "history.csv"
ROWS = 2000            # 20 s, about 7 cycles at +/-115 mm
STEP = 0.01            # s, the history's sample spacing = the LoadControl step
BOUND = 1e-8
FLOOR_KN = 1.0         # relative force differences are taken to max(|F|, 1 kN)
FLOOR_C = 0.01         # ... and temperature rises to max(|T_rise|, 0.01 degC)
GRAVITY_STEPS = 10


# ------------------------------------------------------------------ inputs --

def history_rows(n: int = ROWS) -> tuple[list[str], list[list[str]]]:
    """The comment lines and the first n data rows (t, u, P, as text) of history.csv."""
    comments, rows = [], []
    with HISTORY.open() as f:
        for line in f:
            if line.startswith("#"):
                comments.append(line)
            elif line.strip() and not line.startswith("t,"):
                rows.append(line.strip().split(","))
                if len(rows) == n:
                    break
    return comments, rows


def adiabatic_params(tmp_path: Path) -> Path:
    """kalpakidis-2010-lrb.toml with `conduction = false` (an adiabatic lead core)."""
    text = PARAMS.read_text()
    assert "conduction" not in text and "[lead.heating]\n" in text
    out = tmp_path / "kalpakidis-2010-lrb-adiabatic.toml"
    out.write_text(text.replace("[lead.heating]\n", "[lead.heating]\nconduction = false\n"))
    return out


def bearing(params: Path) -> tuple[float, int, int]:
    """(height H, offset of T_rise, offset of t_heat in the element's record) of the
    parameters, from the installed liblrb."""
    lib = Lrb().lib
    vp, sz = ctypes.c_void_p, ctypes.c_size_t

    class Info(ctypes.Structure):
        _fields_ = [(f, ctypes.c_double) for f in (
            "height", "rubber_thickness", "bonded_area", "shear_stiffness",
            "rotational_stiffness", "critical_load", "characteristic_strength")]

    lib.lrb_params_info.argtypes = [vp, ctypes.POINTER(Info)]
    lib.lrb_element2d_state_offset.argtypes = [vp, ctypes.c_char_p, ctypes.POINTER(sz)]
    text = params.read_bytes()
    p = vp()
    assert lib.lrb_params_from_toml(text, len(text), ctypes.byref(p)) == 0
    try:
        info = Info()
        assert lib.lrb_params_info(p, ctypes.byref(info)) == 0
        offsets = []
        for name in (b"T_rise", b"t_heat"):
            off = sz(0)
            assert lib.lrb_element2d_state_offset(p, name, ctypes.byref(off)) == 0, name
            offsets.append(off.value)
    finally:
        lib.lrb_params_free(p)
    return info.height, offsets[0], offsets[1]


# ------------------------------------------------------------------ lrb run --

def lrb_run_history(tmp_path: Path, params: Path, tag: str,
                    imposed: list[dict[str, float]] | None = None) -> list[dict[str, float]]:
    """`lrb run` on the first ROWS rows of history.csv (its t column gives each row's
    dt), with the u of rows 1, 2, ... replaced by the element's u of the OpenSees steps
    `imposed` when given: the Path series interpolates u at the accumulated domain time,
    a few 1e-10 mm off the file's, which the comparison should not see."""
    if not LRB_BIN.is_file():
        raise RuntimeError(f"{LRB_BIN} is missing: cargo build --release -p lrb-cli")
    comments, rows = history_rows()
    if imposed is not None:
        assert len(imposed) == len(rows) - 1
        rows = rows[:1] + [[r[0], repr(o["u"]), r[2]] for r, o in zip(rows[1:], imposed)]
    hist = tmp_path / f"history-{tag}.csv"
    hist.write_text("".join(comments) + "t,u,P\n" + "".join(",".join(r) + "\n" for r in rows))
    out = tmp_path / f"out-{tag}.csv"
    subprocess.run([str(LRB_BIN), "run", "-q", "--params", str(params), "--history", str(hist),
                    "--out", str(out)], check=True, capture_output=True, text=True)
    with out.open() as f:
        ref = [{k: float(v) if v != "" else math.nan for k, v in row.items()}
               for row in csv.DictReader(line for line in f if not line.startswith("#"))]
    assert len(ref) == len(rows)
    return ref


# --------------------------------------------------------------- OpenSees --

def run_opensees(params: Path, backwards: bool = False,
                 gravity: bool = True) -> list[dict[str, float]]:
    """The history in OpenSees: node 1 fixed, node 2 at (0, H) with its rotation fixed; P
    as a nodal load in 10 load-control steps, `loadConst`, then one LoadControl step of
    0.01 per history row with the lateral displacement imposed by `sp` through a Path
    series of the history's (t, u). The domain time runs with t (from 0, `loadConst -time
    0.0`), or `backwards` from the gravity stage's end T0 = 1 s down to T0 - t (to
    -18.99 s: a static analysis's pseudo-time). Returns per step the domain time,
    (u, w, F, P) in the element's basic system and T_rise, t_heat of its record.
    Without `gravity`, P is constant from the start (applied in the first step, with the
    lateral history one row ahead, so that the first step moves) and the analysis starts
    at the time the element was added, 0."""
    _, rows = history_rows()
    t = [float(r[0]) for r in rows]
    u = [float(r[1]) for r in rows]
    p_axial = float(rows[0][2])
    h, i_rise, i_heat = bearing(params)

    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    ops.node(1, 0.0, 0.0)
    ops.node(2, 0.0, h)
    ops.fix(1, 1, 1, 1)
    ops.fix(2, 0, 0, 1)
    lro.lead_rubber_element(1, 1, 2, params=str(params))
    ops.system("FullGeneral")
    ops.numberer("Plain")
    ops.constraints("Transformation")
    ops.test("NormDispIncr", TOL, 50, 0)
    ops.algorithm("Newton")
    # Axial load P (the gravity stage: domain time 0 -> 1, no lateral motion).
    ops.timeSeries("Linear" if gravity else "Constant", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(2, 0.0, -p_axial, 0.0)
    t0 = 1.0 if backwards else 0.0
    if gravity:
        ops.integrator("LoadControl", 1.0 / GRAVITY_STEPS)
        ops.analysis("Static")
        assert ops.analyze(GRAVITY_STEPS) == 0
        ops.loadConst("-time", t0)
    else:
        assert not backwards
        u = u[1:] + u[-1:]
    # Lateral history: the element's basic u is global -x of node 2 (local y = global -x).
    if backwards:
        times = [t0 - ti for ti in reversed(t)]
        values = list(reversed(u))
    else:
        times, values = t, u
    # One more point 1 s past each end: the accumulated domain time of the last step may
    # lie a round-off past the history's (where a Path series would give 0).
    times = [times[0] - 1.0] + times + [times[-1] + 1.0]
    values = [values[0]] + values + [values[-1]]
    ops.timeSeries("Path", 2, "-time", *times, "-values", *values)
    ops.pattern("Plain", 2, 2)
    ops.sp(2, 1, -1.0)
    ops.integrator("LoadControl", -STEP if backwards else STEP)
    ops.analysis("Static")
    out = []
    for k in range(1, len(rows)):
        assert ops.analyze(1) == 0, f"step {k} (t = {t[k]}) did not converge"
        uo, wo, fo, po = our_record_2d()
        state = ops.eleResponse(1, "state")
        out.append({"time": ops.getTime(), "u": uo, "w": wo, "F": fo, "P": po,
                    "T_rise": state[i_rise], "t_heat": state[i_heat]})
    return out


def worst_differences(ours, ref, t0: float) -> dict[str, float]:
    worst = {"F": 0.0, "T_rise": 0.0, "P": 0.0}
    for o, r in zip(ours, ref):
        worst["F"] = max(worst["F"], rel_diff(o["F"], r["F"], FLOOR_KN))
        worst["P"] = max(worst["P"], rel_diff(o["P"], r["P"], FLOOR_KN))
        worst["T_rise"] = max(worst["T_rise"], rel_diff(o["T_rise"], r["T_L"] - t0, FLOOR_C))
    return worst


# ------------------------------------------------------------------ tests --

def test_a_heated_bearing_in_opensees_gets_the_domain_time_step_and_matches_lrb_run(tmp_path):
    _, rows = history_rows()
    t = [float(r[0]) for r in rows]
    ours = run_opensees(PARAMS)
    ref = lrb_run_history(tmp_path, PARAMS, "heated")[1:]
    assert len(ours) == len(ref) == ROWS - 1
    # The domain time is the history's t (LoadControl steps of 0.01 from loadConst -time 0).
    assert max(abs(o["time"] - ti) for o, ti in zip(ours, t[1:])) < 1e-9
    # The imposed u: the Path series at the accumulated domain time (t to ~1e-14 s).
    assert max(abs(o["u"] - r["u"]) for o, r in zip(ours, ref)) < 1e-8
    worst = worst_differences(ours, ref, 20.0)
    print(f"heated, the file's rows: worst relative differences {worst}; T_rise at {t[-1]} s: "
          f"{ours[-1]['T_rise']:.6f} C, lrb run {ref[-1]['T_L'] - 20.0:.6f} C")
    assert max(worst.values()) < BOUND, worst
    # The same with the reference taking the imposed u exactly (rows' t and P unchanged):
    # what is left is the element's own round-off.
    ref = lrb_run_history(tmp_path, PARAMS, "heated-imposed", ours)[1:]
    assert all(o["u"] == r["u"] for o, r in zip(ours, ref))
    worst = worst_differences(ours, ref, 20.0)
    print(f"heated, the imposed u: worst relative differences {worst}")
    assert max(worst.values()) < 1e-10, worst
    # The lead heats up, and its strength (the force at the peaks) drops.
    assert ours[-1]["T_rise"] > 20.0
    peaks = [max(abs(o["F"]) for o in ours[i:i + 300]) for i in (0, len(ours) - 300)]
    assert peaks[1] < 0.9 * peaks[0], peaks
    # The heating clock starts with the first lateral motion (row m) and then runs with
    # the domain time: t_heat = t - t_(m-1). The gravity stage (domain time 0 -> 1, then
    # reset to 0 by loadConst -time 0.0: a time going backwards, dt = 0) does not count.
    m = next(k for k, r in enumerate(rows) if float(r[1]) != 0.0)
    assert ours[m - 2]["t_heat"] == 0.0 and ours[m - 2]["T_rise"] == 0.0
    for o, ti in zip(ours[m - 1:], t[m:]):
        assert abs(o["t_heat"] - (ti - t[m - 1])) < 1e-9


def test_a_domain_time_that_does_not_advance_gives_the_adiabatic_answer(tmp_path):
    """Domain time running backwards in every step (1 s down to -18.99 s): dt = 0 in every
    step, the core is adiabatic (`lrb run` with `conduction = false`, whose dt only runs a
    clock that an adiabatic core does not use) and its heating clock stays at 0; it ends
    hotter than the conducting core of the same history."""
    ours = run_opensees(PARAMS, backwards=True)
    _, rows = history_rows()
    t = [float(r[0]) for r in rows]
    assert max(abs(o["time"] - (1.0 - ti)) for o, ti in zip(ours, t[1:])) < 1e-9
    ref = lrb_run_history(tmp_path, adiabatic_params(tmp_path), "adiabatic", ours)[1:]
    worst = worst_differences(ours, ref, 20.0)
    print(f"time backwards vs adiabatic lrb run: worst relative differences {worst}")
    assert max(worst.values()) < BOUND, worst
    assert all(o["t_heat"] == 0.0 for o in ours)
    heated = lrb_run_history(tmp_path, PARAMS, "heated")[-1]["T_L"] - 20.0
    assert ours[-1]["T_rise"] > 1.02 * heated, (ours[-1]["T_rise"], heated)


def test_reset_restarts_the_element_clock_at_time_zero(tmp_path):
    """ops.reset (revertToStart: the domain time goes back to 0) and the same history
    again give the first run's temperatures: the element measures dt from 0 again, not
    from the time of its last commit before the reset (19.99 s), which would make the
    first step after the reset (it moves the bearing) adiabatic."""
    n = 400
    first = run_opensees(PARAMS, gravity=False)[:n]
    assert first[0]["T_rise"] > 0.0 and first[0]["t_heat"] == STEP
    ops.reset()
    assert ops.getTime() == 0.0
    assert ops.eleResponse(1, "state")[bearing(PARAMS)[1]] == 0.0
    # The patterns stay: P (constant since loadConst) and the Path of the lateral history.
    again = []
    _, i_rise, i_heat = bearing(PARAMS)
    for k in range(n):
        assert ops.analyze(1) == 0
        state = ops.eleResponse(1, "state")
        again.append((ops.getTime(), state[i_rise], state[i_heat]))
    for o, (time, rise, heat) in zip(first, again):
        assert time == o["time"]
        assert heat == pytest.approx(o["t_heat"], abs=1e-12)  # 0 in the first step if not
        assert rel_diff(rise, o["T_rise"], FLOOR_C) < 1e-12
