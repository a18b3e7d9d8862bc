"""The tension protocol of ffi/opensees/compare.py (docs/opensees.md, "Tension side by
side"): pull, unload, pull again, compression, on the thesis LRB and the 900 mm LRB,
for ours and LeadRubberX with cavitation on (tag1 = 1). The tests run the very code that
makes the documented table."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import pytest

_spec = importlib.util.spec_from_file_location(
    "lrb_compare", Path(__file__).resolve().parents[1] / "compare.py")
compare = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(compare)

SPECIMENS = {label: (s, ours) for label, s, ours in compare.tension_specimens()}
# LeadRubberX's areas use `#define PI 3.14159l` (LeadRubberX.cpp), so every force of its
# axial spring (Kv, Fc, Fmax, Fcn are each proportional to the area) is 8.4e-7 low; its
# displacements (uc = Fc/Kv, the damage's (umax - uc)/uc) do not depend on the area.
PI_RATIO = math.pi / 3.14159


def _protocol(label):
    s, ours = SPECIMENS[label]
    fc = 3.0 * s.G * s.Ab
    return s, ours, fc, compare.tension_path(fc / s.Kv)


@pytest.mark.parametrize("label", ["thesis-lrb", "LRB900"])
def test_at_u0_our_default_tension_law_is_leadrubberx_axial_law_to_round_off(label):
    """With no offset the section strains uniformly, so our per-spring Kumar envelope
    with damage, its unloading line and reloading must be LeadRubberX's axial spring
    (tag1 = 1, kc 10/m, PhiM 0.5, ac 1) at every one of the 330 steps, compression
    included. Measured: 1.0e-15 relative (after the pi correction above); tolerance 1e-12.
    The bulk modulus: the 900 mm bearing's own, the thesis preset's incompressible rubber
    as Kbulk = 1e15 (its 4/(3K) term is then 1e-15 of 1/Ec)."""
    s, ours, fc, path = _protocol(label)
    a, note_a = compare.tension_run(compare.TensionOurs(s, *ours[0]), 0.0, path)
    lrx = compare.TensionKumar(s, "LeadRubberX", kbulk=None if s.bulk > 0 else 1e15)
    b, note_b = compare.tension_run(lrx, 0.0, path)
    assert note_a is None and note_b is None
    assert len(a) == len(b) == len(path) == 330
    assert max(abs(x[0] - y[0]) for x, y in zip(a, b)) < 1e-12  # same prescribed w
    worst = max(abs(x[1] - PI_RATIO * y[1]) / max(abs(x[1]), 1e-3 * fc)
                for x, y in zip(a, b))
    print(f"{label}: worst relative difference {worst:.2e}")
    assert worst < 1e-12
    n = compare.tension_numbers(a, fc / s.Kv)
    # the documented numbers: damage 0.491 after the pull to 5 uc0, compression elastic;
    # the knees are located from step secants (measured 6e-8 off on the curved
    # envelope), hence 1e-6
    assert n["fcav"] == pytest.approx(fc, rel=1e-6)
    phi = 0.5 * (1.0 - math.exp(-(5.0 - 1.0)))
    assert n["fcav2"] == pytest.approx(fc * (1.0 - phi), rel=1e-6)
    # the penalty constraint (1e14) leaves w short by P/1e14: measured 4e-11
    assert n["pc"] == pytest.approx(-3.0 * fc, rel=1e-9)


def test_at_half_the_diameter_our_cavitation_starts_below_3G0Ab_and_leadrubberx_does_not():
    """The documented difference at u = 0.5 Do on the thesis LRB: our column tilts under
    the moment of the offset, so one side cavitates first and the knee comes at 46.4 kN
    (-18 % of Fc = 56.50 kN); LeadRubberX keeps Fc whatever the offset (only its Kv and uc
    change). And our per-spring damage averages over springs pulled to different strains:
    a smaller loss of cavitation strength than LeadRubberX's (0.273 against 0.362)."""
    s, ours, fc, path = _protocol("thesis-lrb")
    u = 0.5 * s.Do
    a, _ = compare.tension_run(compare.TensionOurs(s, *ours[0]), u, path)
    b, _ = compare.tension_run(compare.TensionKumar(s, "LeadRubberX"), u, path)
    na, nb = (compare.tension_numbers(r, fc / s.Kv) for r in (a, b))
    print(f"ours {na['fcav']:.3f} kN, loss {1 - na['fcav2'] / na['fcav']:.3f}; "
          f"LeadRubberX {nb['fcav']:.3f} kN, loss {1 - nb['fcav2'] / nb['fcav']:.3f}")
    assert na["fcav"] < 0.9 * fc
    assert nb["fcav"] == pytest.approx(fc, rel=1e-3)
    assert 1 - na["fcav2"] / na["fcav"] < 1 - nb["fcav2"] / nb["fcav"] - 0.05


def test_the_thesis_plateau_has_no_memory_the_second_pull_retraces_the_first():
    """The preset's law (flat at the cavitation stress, no damage): back at 5 uc0 in the
    second pull the force is the first pull's, to round-off, at u = 0 and at 0.5 Do."""
    s, ours, fc, path = _protocol("thesis-lrb")
    for u in (0.0, 0.5 * s.Do):
        rec, note = compare.tension_run(compare.TensionOurs(s, *ours[1]), u, path)
        assert note is None
        n = compare.tension_numbers(rec, fc / s.Kv)
        assert n["p2_at_1"] == pytest.approx(n["p1"], rel=1e-10)
        assert n["fcav2"] == pytest.approx(n["fcav"], rel=1e-6)
