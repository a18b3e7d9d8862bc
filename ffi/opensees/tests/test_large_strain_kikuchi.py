"""The large-strain rubber law against OpenSees's KikuchiAikenLRB (type 1) in the same
openseespy process (docs/validation.md §10), on the 600 mm LRB at a near-zero axial load
(0.1 % of its design load, so the element's P-Delta does not enter), by the protocol and
parameter mapping of scripts/large-strain/kikuchi-compare.py (three cycles per amplitude,
the third reported).

The law is a fit of Kikuchi's CKd(gamma) to 1.5 % over 50-410 %; on this bearing the
rubber carries most of Keff and the lead's post-yield stiffness, which Kikuchi scales by
CKd too and ours does not, is 3 % of it (at most 0.4 % of Keff), and the column's rotation
takes under 0.1 % of u. So the large-strain law's Keff must be within 2 % of Kikuchi's at
every amplitude of 100-400 %; the thesis law (its G0 the modulus at 0, softening only) is
more than 10 % below at 350 %.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
STRAINS = (1.0, 2.0, 3.5, 4.0)
TOL = 0.02


def _script():
    spec = importlib.util.spec_from_file_location(
        "kikuchi_compare", ROOT / "scripts" / "large-strain" / "kikuchi-compare.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def keff():
    """{model name: {strain: Keff}} of the 600 mm LRB at the near-zero load."""
    kc = _script()
    label, params, p_design, _ = next(b for b in kc.bearings() if b[0] == "LRB600")
    out = {}
    for name, m in kc.models(label, params):
        res, note = kc.run(m, kc.NEAR_ZERO * p_design, m.s.Tr, STRAINS)
        assert not note, f"{name}: {note}"
        out[name] = {g: r["keff"] for g, r in res.items()}
    return out


def test_large_strain_law_keff_within_2_percent_of_kikuchi_100_to_400_percent(keff):
    kik = keff["KikuchiAikenLRB"]
    ours = keff["ours, large-strain law"]
    dev = {g: ours[g] / kik[g] - 1 for g in STRAINS}
    assert all(abs(d) < TOL for d in dev.values()), dev


def test_thesis_law_keff_more_than_10_percent_below_kikuchi_at_350_percent(keff):
    ratio = keff["ours, thesis law"][3.5] / keff["KikuchiAikenLRB"][3.5]
    assert ratio < 0.9, ratio
