"""The element in Tcl OpenSees's syntax, and the Tcl package LeadRubber.so.

No Tcl OpenSees with our binary layout is runnable here (docs/opensees.md, "Tcl
OpenSees"), so the package is tested in the OpenSees it was built for, openseespy's (same
C++ core, layout v1): Tcl scripts run in Python's Tcl interpreter with openseespy behind
their commands and Tcl OpenSees's package loader emulated for `element LeadRubber ...`
(tcl_bridge.py): LeadRubber.so is dlopen'ed from LD_LIBRARY_PATH, its OPS_LeadRubber
reads the command's words through the host's elementAPI and returns the element, which is
added to the domain. The syntax itself (src/element_args.cpp, the same code) is also tested
directly, against the Python call it corresponds to.

With LRB_TCL_OPENSEES=/path/to/OpenSees (a Tcl OpenSees executable of layout v1, e.g. one
built from the v3.7.1 sources as docs/opensees.md describes), the script tests also run in
that executable, with the same bounds.
"""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import openseespy.opensees as ops
import pytest

import lead_rubber_opensees as lro
from helpers import REPO, Lrb, analysis_static, bearing_2d, cyclic_path, lrb_run, our_record_2d, \
    push, rel_diff

SCRIPT = REPO / "docs" / "examples" / "thesis-cyclic.tcl"
BRIDGE = Path(__file__).resolve().parent / "tcl_bridge.py"
BOUND = 1e-8
FLOOR_KN = 1.0


TCL_HOSTS = ["openseespy"] + (["executable"] if os.environ.get("LRB_TCL_OPENSEES") else [])
"""Where the Tcl scripts run: openseespy behind Python's Tcl interpreter (always), and the
Tcl OpenSees executable LRB_TCL_OPENSEES names (when set)."""


def run_tcl(host: str, script: Path, *args, lib_dir: Path | None = None, timeout=300):
    env = dict(os.environ, LD_LIBRARY_PATH=str(lib_dir or lro.tcl_library().parent))
    if host == "openseespy":
        cmd = [sys.executable, str(BRIDGE), str(script)]
    else:
        cmd = [os.environ["LRB_TCL_OPENSEES"], str(script)]
    return subprocess.run(cmd + [str(a) for a in args], env=env, capture_output=True,
                          text=True, timeout=timeout, cwd=script.parent)


# ------------------------------------------------ the Tcl script, end to end --

@pytest.mark.parametrize("host", TCL_HOSTS)
@pytest.mark.parametrize("p_axial,amplitude", [(178.0, 150.0), (268.0, 125.0), (356.0, 100.0)])
def test_the_tcl_script_of_the_thesis_cyclic_test_gives_lrb_runs_forces(tmp_path, host,
                                                                          p_axial, amplitude):
    out = tmp_path / "cyclic.out"
    r = run_tcl(host, SCRIPT, p_axial, amplitude, out)
    assert r.returncode == 0 and out.is_file(), r.stdout + r.stderr
    assert f"{len(cyclic_path([amplitude], 2, 1.0))} steps written" in r.stdout + r.stderr
    rows = [tuple(float(x) for x in line.split()) for line in out.read_text().splitlines()]
    assert len(rows) == len(cyclic_path([amplitude], 2, 1.0))
    u = [0.0] + [row[0] for row in rows]
    ref = lrb_run(tmp_path, "thesis-lrb", u, [p_axial] * len(u), control="P")[1:]
    worst = {"F": 0.0, "P": 0.0, "w": 0.0}
    for (uo, wo, fo, po), rr in zip(rows, ref):
        assert uo == rr["u"]
        worst["F"] = max(worst["F"], rel_diff(fo, rr["F"], FLOOR_KN))
        worst["P"] = max(worst["P"], rel_diff(po, rr["P"], FLOOR_KN))
        worst["w"] = max(worst["w"], rel_diff(wo, rr["w"], 1e-3))
    assert max(worst.values()) < BOUND, worst
    print(f"{host}: P = {p_axial} kN, +/-{amplitude} mm: worst relative differences {worst}")
    if host != "openseespy":
        return
    # and in openseespy the Tcl package's element is the Python element, to the last bit
    bearing_2d("thesis-lrb", p_axial)
    python = push(cyclic_path([amplitude], 2, 1.0), record=our_record_2d)
    assert rows == [tuple(x) for x in python]


@pytest.mark.parametrize("host", TCL_HOSTS)
def test_a_tcl_package_built_for_another_layout_refuses_to_make_elements(tmp_path, host):
    """LeadRubber.so with one virtual function more in its Element declaration (what a
    stale header gives): the host's loader finds it, its guard refuses, the element
    command fails with the report; nothing is added."""
    be = _backend()
    soname = lro.build_info()["liblrb_soname"]
    shutil.copy2(Path(lro.__file__).parent / soname, tmp_path / soname)
    be.compile_tcl_library(REPO, tmp_path, soname, tmp_path / "LeadRubber.so",
                           extra_flags=["-DLRBOS_TEST_EXTRA_VIRTUAL"])
    script = tmp_path / "one.tcl"
    script.write_text("model basic -ndm 2 -ndf 3\nnode 1 0 0\nnode 2 0 117\n"
                      "element LeadRubber 1 1 2 -preset thesis-lrb\nputs \"after: [getEleTags]\"\n")
    r = run_tcl(host, script, lib_dir=tmp_path)
    assert "after:" not in r.stdout + r.stderr, r.stdout + r.stderr  # the command failed
    assert "does not have the binary layout LeadRubber.so was built for" in r.stderr
    assert "MISMATCH Element slot 16 (isSubdomain" in r.stderr


@pytest.mark.parametrize("host", TCL_HOSTS)
def test_the_tcl_package_reports_a_bad_command_and_returns_no_element(tmp_path, host):
    script = tmp_path / "bad.tcl"
    script.write_text("model basic -ndm 2 -ndf 3\nnode 1 0 0\nnode 2 0 117\n"
                      "element LeadRubber 1 1 2 -preset thesis-lrb -orient 1 2 3 4\n"
                      "puts \"after: [getEleTags]\"\n")
    r = run_tcl(host, script)
    assert "after:" not in r.stdout + r.stderr, r.stdout + r.stderr
    assert "WARNING element LeadRubber 1: -orient takes 2, 3 or 6 values, got 4" in r.stderr


def test_the_tcl_package_exports_OPS_LeadRubber_and_takes_the_host_from_the_process():
    """What Tcl OpenSees's loader needs: dlsym("OPS_LeadRubber"); the host's symbols
    (the elementAPI, ops_getdomain_, the Element base) left undefined, to be resolved from
    the OpenSees executable, no DT_NEEDED of any OpenSees library; liblrb through $ORIGIN."""
    lib = lro.tcl_library()
    assert lib.name == "LeadRubber.so"
    dyn = subprocess.run(["readelf", "-dW", str(lib)], capture_output=True, text=True,
                         check=True).stdout
    needed = [line.split("[")[1].rstrip("]") for line in dyn.splitlines() if "(NEEDED)" in line]
    assert lro.build_info()["liblrb_soname"] in needed
    assert not any("opensees" in n.lower() for n in needed), needed
    assert "Library runpath: [$ORIGIN:$ORIGIN/..]" in dyn
    syms = subprocess.run(["nm", "-D", str(lib)], capture_output=True, text=True,
                          check=True).stdout.split("\n")
    defined = {s.split()[-1] for s in syms if " T " in s}
    undefined = {s.split()[-1] for s in syms if s.strip().startswith("U ")}
    assert "OPS_LeadRubber" in defined
    assert {"OPS_GetNumRemainingInputArgs", "ops_getstring", "_Z14ops_getdomain_v",
            "_ZN7ElementC2Eii"} <= undefined
    assert defined - {"OPS_LeadRubber"} <= {s for s in defined if s.startswith("lrbos_")}


# ----------------------------------------------- the syntax, against Python --

def _backend():
    path = REPO / "ffi" / "opensees" / "build_backend" / "lrbos_backend.py"
    spec = importlib.util.spec_from_file_location("lrbos_backend", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _model(ndm: int) -> None:
    ops.wipe()
    ops.model("basic", "-ndm", ndm, "-ndf", 3 if ndm == 2 else 6)
    if ndm == 2:
        ops.node(1, 0.0, 0.0)
        ops.node(2, 0.0, 117.0)
        ops.fix(1, 1, 1, 1)
        ops.fix(2, 0, 0, 1)
    else:
        ops.node(1, 0.0, 0.0, 0.0)
        ops.node(2, 0.0, 0.0, 117.0)
        ops.fix(1, 1, 1, 1, 1, 1, 1)
        ops.fix(2, 0, 0, 0, 1, 1, 1)


def _state(ndm: int, tmp_path: Path) -> tuple:
    """printModel -JSON of the element, then its responses after 10 mm in x."""
    f = tmp_path / f"model{len(list(tmp_path.iterdir()))}.json"
    ops.printModel("-JSON", "-file", str(f))
    element = json.loads(f.read_text())["StructuralAnalysisModel"]["geometry"]["elements"]
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(2, *([1.0] + [0.0] * (2 if ndm == 2 else 5)))
    analysis_static()
    ops.integrator("DisplacementControl", 2, 1, 10.0)
    ops.analysis("Static")
    assert ops.analyze(1) == 0
    return element, [ops.eleResponse(1, r) for r in ("globalForce", "tangent", "state")]


FLAT = Lrb().preset_values("thesis-lrb")
CASES = [
    (2, ["-preset", "thesis-lrb"], dict(preset="thesis-lrb")),
    (2, [repr(v) for v in FLAT], dict(params=FLAT)),
    (2, ["-file", str(REPO / "docs/examples/thesis-lrb.toml")],
     dict(params=str(REPO / "docs/examples/thesis-lrb.toml"))),
    (2, ["-file", str(REPO / "docs/examples/thesis-elastomeric.json")],
     dict(params=str(REPO / "docs/examples/thesis-elastomeric.json"))),
    (2, ["-preset", "thesis-elastomeric", "-shearDist", "0.3", "-mass", "0.01", "-doRayleigh",
         "-rotStiffness", "5e5"],
     dict(preset="thesis-elastomeric", shear_dist=0.3, mass=0.01, do_rayleigh=True,
          rot_stiffness=5e5)),
    (2, ["-preset", "thesis-lrb", "-orient", "0", "1"], dict(preset="thesis-lrb", orient=(0, 1))),
    (2, ["-preset", "thesis-lrb", "-orient", "0", "1", "0", "-1", "0", "0"],
     dict(preset="thesis-lrb", orient=(0, 1, 0, -1, 0, 0))),
    (3, ["-preset", "thesis-lrb", "-orient", "1", "0", "0", "-torStiffness", "1e4"],
     dict(preset="thesis-lrb", orient=(1, 0, 0), tor_stiffness=1e4)),
    (3, [repr(v) for v in FLAT] + ["-orient", "0", "0", "1", "0", "1", "0", "-mass", "0.02"],
     dict(params=FLAT, orient=(0, 0, 1, 0, 1, 0), mass=0.02)),
]


@pytest.mark.parametrize("ndm,words,kwargs", CASES,
                         ids=[" ".join(c[1][:3]) + f" ({c[0]}-D)" for c in CASES])
def test_the_tcl_syntax_makes_the_same_element_as_the_python_call(tmp_path, ndm, words, kwargs):
    _model(ndm)
    lro.lead_rubber_element(1, 1, 2, **kwargs)
    python = _state(ndm, tmp_path)
    _model(ndm)
    lro.library().add_element_args(["1", "1", "2", *words])
    tcl = _state(ndm, tmp_path)
    assert tcl == python


@pytest.mark.parametrize("words,error,message", [
    (["1", "1"], lro.ModelError, "too few arguments; usage: element LeadRubber $tag"),
    (["x", "1", "2", "-preset", "thesis-lrb"], lro.ModelError, "$tag must be an integer, got 'x'"),
    (["1", "1", "2.5", "-preset", "thesis-lrb"], lro.ModelError, "$jNode must be an integer"),
    (["1", "1", "2"], lro.ParameterError, "give exactly one of -preset, -file and the flat values (got 0)"),
    (["1", "1", "2", "-preset", "thesis-lrb", "-file", "a.toml"], lro.ParameterError,
     "-file a.toml: cannot read the parameter file"),
    (["1", "1", "2", "-preset", "thesis-lrb", "-preset", "thesis-lrb"], lro.ParameterError,
     "exactly one of -preset, -file and the flat values (got 2)"),
    (["1", "1", "2", "-preset", "nope"], lro.ParameterError, "nope"),
    (["1", "1", "2", "-preset"], lro.ParameterError, "-preset needs a value"),
    (["1", "1", "2", "1.0", "abc"], lro.ParameterError, "flat parameter value 2 ('abc') is not a number"),
    (["1", "1", "2", "1.0", "2.0"], lro.ParameterError, "values"),
    (["1", "1", "2", "-file", str(REPO / "README.md")], lro.ParameterError, "must end in .toml or .json"),
    (["1", "1", "2", "-preset", "thesis-lrb", "-orient", "1", "2", "3", "4"], lro.GeometryError,
     "-orient takes 2, 3 or 6 values, got 4"),
    (["1", "1", "2", "-preset", "thesis-lrb", "-orient", "1", "b"], lro.GeometryError,
     "-orient: 'b' is not a number"),
    (["1", "1", "2", "-preset", "thesis-lrb", "-shearDist"], lro.GeometryError, "-shearDist needs a number"),
    (["1", "1", "2", "-preset", "thesis-lrb", "-mass", "heavy"], lro.GeometryError,
     "-mass needs a number, got 'heavy'"),
    (["1", "1", "2", "-preset", "thesis-lrb", "-rotStiffness", "-1"], lro.GeometryError,
     "-rotStiffness = -1 must be >= 0"),
    (["1", "1", "2", "-preset", "thesis-lrb", "-shearDist", "2"], lro.GeometryError, "shear"),
    (["1", "1", "2", "-preset", "thesis-lrb", "-bogus"], lro.ModelError, "unknown option '-bogus'"),
    (["1", "1", "3", "-preset", "thesis-lrb"], lro.ModelError, "node 3 does not exist"),
])
def test_a_bad_tcl_command_raises_the_error_naming_the_word_and_adds_nothing(words, error, message):
    _model(2)
    with pytest.raises(error) as e:
        lro.library().add_element_args(words)
    assert message in str(e.value), str(e.value)
    assert ops.getEleTags() == []
