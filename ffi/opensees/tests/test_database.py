"""database('File'), save and restore with the lead-rubber element: its sendSelf/recvSelf
(docs/opensees.md, "Database, save and restore"). A restore into the same domain brings
the element back to the saved committed state, bit for bit, and the analysis continues
exactly as it did after the save (2-D and 3-D, static and transient); a restore into a
rebuilt model fails in the host's object broker, which cannot make a side-loaded element;
and the ABI guard checks the Channel slots sendSelf and recvSelf call through."""

from __future__ import annotations

import math

import openseespy.opensees as ops
import pytest

import lead_rubber_opensees as lro
from helpers import analysis_static, bearing_2d, cyclic_path, push


def _record():
    return ops.eleResponse(1, "force") + ops.eleResponse(1, "state")


def _save_push_restore_push(tmp_path, path):
    """Saves the committed state, pushes along `path`, restores, pushes again; returns both
    runs' records and the committed record before the save and after the restore."""
    ops.database("File", str(tmp_path / "db"))
    ops.save(1)
    saved = ops.eleResponse(1, "committedState")
    first = push(path, record=_record)
    ops.restore(1)
    restored = ops.eleResponse(1, "committedState")
    second = push(path, record=_record)
    return first, second, saved, restored


def test_restore_continues_a_static_2d_push_bit_identically(tmp_path):
    bearing_2d("thesis-lrb", 178.0)
    done = push(cyclic_path([40.0], 1, 2.0))
    assert len(done) == 80
    path = [ops.nodeDisp(2, 1) + 2.5 * k for k in range(1, 41)]
    first, second, saved, restored = _save_push_restore_push(tmp_path, path)
    assert len(first) == len(second) == len(path)
    assert restored == saved and len(saved) == 52
    assert second == first  # exact: every force and record entry, every step


def test_restore_continues_a_static_3d_push_bit_identically(tmp_path):
    """The 3-D record (406 values for the thesis preset) travels whole."""
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    ops.node(1, 0.0, 0.0, 0.0)
    ops.node(2, 0.0, 0.0, 117.0)
    ops.fix(1, 1, 1, 1, 1, 1, 1)
    ops.fix(2, 0, 0, 0, 1, 1, 1)
    lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb")
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(2, 0.0, 0.0, -178.0, 0.0, 0.0, 0.0)
    analysis_static()
    ops.integrator("LoadControl", 0.1)
    ops.analysis("Static")
    assert ops.analyze(10) == 0
    ops.loadConst("-time", 0.0)
    ops.timeSeries("Linear", 2)
    ops.pattern("Plain", 2, 2)
    ops.load(2, 1.0, 0.5, 0.0, 0.0, 0.0, 0.0)
    assert len(push([2.0 * k for k in range(1, 21)])) == 20
    path = [40.0 - 3.0 * k for k in range(1, 31)]
    first, second, saved, restored = _save_push_restore_push(tmp_path, path)
    assert len(first) == len(second) == len(path)
    assert restored == saved and len(saved) == 406
    assert second == first


def _transient_model():
    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    ops.node(1, 0.0, 0.0)
    ops.node(2, 0.0, 117.0)
    ops.fix(1, 1, 1, 1)
    ops.fix(2, 0, 0, 1)
    ops.mass(2, 0.5, 0.5, 0.0)
    lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb")
    ops.timeSeries("Constant", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(2, 0.0, -178.0, 0.0)
    analysis_static()
    ops.integrator("LoadControl", 1.0)
    ops.analysis("Static")
    assert ops.analyze(1) == 0
    ops.loadConst("-time", 0.0)
    accel = [3000.0 * math.sin(0.3 * i) for i in range(400)]
    ops.timeSeries("Path", 2, "-dt", 0.01, "-values", *accel)
    ops.pattern("UniformExcitation", 2, 1, "-accel", 2)


def _transient_analysis():
    ops.wipeAnalysis()
    analysis_static()
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")


def _steps(n):
    out = []
    for _ in range(n):
        assert ops.analyze(1, 0.01) == 0
        out.append(_record() + [ops.nodeDisp(2, 1), ops.nodeVel(2, 1), ops.getTime()])
    return out


def test_restore_continues_a_transient_run_bit_identically_with_a_fresh_analysis(tmp_path):
    """Newmark keeps its own copy of the response vectors, which restore does not reach
    (a built-in zeroLength element behaves the same): the analysis is made afresh after
    the save and after the restore, and the runs are then identical."""
    _transient_model()
    _transient_analysis()
    _steps(100)
    ops.database("File", str(tmp_path / "db"))
    ops.save(3)
    _transient_analysis()
    first = _steps(50)
    ops.restore(3)
    _transient_analysis()
    second = _steps(50)
    assert second == first


def test_restore_into_a_rebuilt_model_fails_in_the_host_broker(tmp_path, capfd):
    """A rebuilt domain has never been sent, so Domain::recvSelf clears it and asks
    FEM_ObjectBroker::getNewElement for each element's class tag: the broker knows only
    the built-in classes, gives none for ours, and the restore fails with the domain
    emptied of its elements (docs/opensees.md)."""
    bearing_2d("thesis-lrb", 178.0)
    push([1.0, 2.0])
    ops.database("File", str(tmp_path / "db"))
    ops.save(1)
    bearing_2d("thesis-lrb", 178.0)
    ops.database("File", str(tmp_path / "db"))
    with pytest.raises(Exception):
        ops.restore(1)
    err = capfd.readouterr().err
    assert "no Element type exists for class tag 5001794" in err, err
    assert ops.getEleTags() in ([], None)


def test_the_guard_checks_the_channel_slots_that_send_and_recv_call():
    report = lro.guard_report(verbose=True)
    oks = [line for line in report.splitlines() if line.startswith("ok")]
    for cls in ("13FileDatastore", "10TCP_Socket", "10UDP_Socket", "11MPI_Channel"):
        for method in ("6sendIDEiiRK2IDP14ChannelAddress", "6recvIDEiiR2IDP14ChannelAddress"):
            assert any(f"_ZTV{cls}: _ZN{cls}{method} found once" in line for line in oks), (
                cls, method)
            assert any(f"_ZN{cls}{method}: slot" in line and "agrees" in line for line in oks)
