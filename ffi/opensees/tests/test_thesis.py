"""Inside OpenSees the element reproduces `lrb run` (our Rust CLI) on the thesis tests.

The OpenSees side applies the axial load P as a nodal load at the top plate (10 load-control
steps), then pushes the top plate's lateral DOF by displacement control in 1 mm steps
(top rotation fixed, as in the tests); its global Newton holds P. `lrb run` prescribes
(u, P) per row and holds P by its own Newton on w. Both converge the same equations to
round-off (TOL = 1e-12 mm here, 1e-12 relative on P there), so forces agree far below the
1e-8 bound: the bound is |F_os - F_lrb| <= 1e-8 max(|F_lrb|, 1 kN), where the 1 kN floor
(2 % of the smallest critical force, 2.5 kN) only matters where F crosses zero.
"""

from __future__ import annotations

import pytest

from helpers import bearing_2d, cyclic_path, lrb_run, our_record_2d, push, rel_diff

BOUND = 1e-8
FLOOR_KN = 1.0


def compare(tmp_path, preset, p_axial, path):
    bearing_2d(preset, p_axial)
    ours = push(path, record=our_record_2d)
    assert len(ours) == len(path), f"OpenSees stopped after {len(ours)} of {len(path)} steps"
    # lrb run drives the element's own basic deformation u (local y = global -x here).
    u = [0.0] + [r[0] for r in ours]
    ref = lrb_run(tmp_path, preset, u, [p_axial] * len(u), control="P")[1:]
    worst = {"F": 0.0, "P": 0.0, "w": 0.0}
    for (uo, wo, fo, po), r in zip(ours, ref):
        assert uo == r["u"]
        worst["F"] = max(worst["F"], rel_diff(fo, r["F"], FLOOR_KN))
        worst["P"] = max(worst["P"], rel_diff(po, r["P"], FLOOR_KN))
        worst["w"] = max(worst["w"], rel_diff(wo, r["w"], 1e-3))
    assert max(worst.values()) < BOUND, worst
    return ours, ref, worst


@pytest.mark.parametrize("preset", ["thesis-lrb", "thesis-elastomeric"])
@pytest.mark.parametrize("p_axial", [89.0, 178.0, 268.0, 356.0])
def test_monotonic_push_matches_lrb_run(tmp_path, preset, p_axial):
    path = [float(i) for i in range(1, 151)]  # 1 mm steps to 150 mm
    ours, ref, worst = compare(tmp_path, preset, p_axial, path)
    # The push goes past the critical point (the lateral stiffness at constant P turns
    # negative), which is where a wrong tangent or a lost P would show.
    assert any(r["dF_du_P"] < 0 for r in ref)
    print(f"{preset} P = {p_axial}: worst relative differences {worst}")


@pytest.mark.parametrize("p_axial,amplitude", [(178.0, 150.0), (268.0, 125.0), (356.0, 100.0)])
def test_thesis_cyclic_runs_match_lrb_run(tmp_path, p_axial, amplitude):
    """Thesis §5.3.3: two cycles at 1 mm steps (both displacement-control directions)."""
    path = cyclic_path([amplitude], 2, 1.0)
    ours, ref, worst = compare(tmp_path, "thesis-lrb", p_axial, path)
    print(f"cyclic P = {p_axial}, +/-{amplitude} mm: worst relative differences {worst}")


def test_increasing_amplitude_protocol_matches_lrb_run(tmp_path):
    """The comparison protocol: P = 178 kN, 25/50/100/150 mm, two cycles each."""
    path = cyclic_path([25.0, 50.0, 100.0, 150.0], 2, 1.0)
    compare(tmp_path, "thesis-lrb", 178.0, path)


def test_prescribed_shortening_is_bit_for_bit(tmp_path):
    """Given the shortening OpenSees converged to, `lrb run` in (u, w) mode reproduces
    OpenSees's forces to the last bit or nearly (the same state determination, fed the
    same basic deformations; only the element's local-axes arithmetic lies between)."""
    bearing_2d("thesis-lrb", 178.0)
    ours = push(cyclic_path([60.0], 1, 1.0), record=our_record_2d)
    u = [0.0] + [r[0] for r in ours]
    w = [0.0] + [r[1] for r in ours]
    ref = lrb_run(tmp_path, "thesis-lrb", u, w, control="w")[1:]
    worst = max(rel_diff(o[2], r["F"], FLOOR_KN) for o, r in zip(ours, ref))
    assert worst < 1e-13, worst
