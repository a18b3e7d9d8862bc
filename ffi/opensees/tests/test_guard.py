"""The runtime ABI guard: it passes on the installed wheel, and it refuses a wrong layout (a
test hook that shifts the expected slot table, and a real shim build whose declarations
have one virtual function more, which is what a wrong entry in the release table would
load) and a wrong host library (a path that is not the one openseespy loaded, and a real
second copy of opensees.so)."""

from __future__ import annotations

import importlib.util
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import openseespy.opensees as ops
import pytest

import lead_rubber_opensees as lro
from helpers import REPO
from lead_rubber_opensees import _loader


def test_the_guard_passes_on_the_installed_wheel_and_checks_every_slot():
    report = lro.guard_report(verbose=True)
    assert ", 0 mismatches" in report.splitlines()[0]
    oks = [line for line in report.splitlines() if line.startswith("ok")]
    assert len(oks) > 100
    for what in ("Element slot 27 (getResistingForce", "TwoNodeLink slot 14 (update",
                 "Element/MovableObject slot 3 (sendSelf", "column-major",
                 "the host writes nothing past its 104 bytes", "StandardStream"):
        assert any(what in line for line in oks), what


def test_a_shifted_slot_table_is_refused_and_blocks_new_elements():
    lib = lro.library().lib
    n, report = _loader.run_guard(lib, shift=1)
    try:
        assert n > 40, report
        assert "MISMATCH Element slot 27 (getResistingForce" in report
        ops.model("basic", "-ndm", 2, "-ndf", 3)
        ops.node(1, 0.0, 0.0)
        ops.node(2, 0.0, 117.0)
        with pytest.raises(lro.AbiGuardError, match="guard has not passed"):
            lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb")
    finally:
        assert _loader.run_guard(lib)[0] == 0  # restore for the other tests
    lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb")


def _backend():
    path = REPO / "ffi" / "opensees" / "build_backend" / "lrbos_backend.py"
    spec = importlib.util.spec_from_file_location("lrbos_backend", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _site_like(tmp: Path, host_dir: Path) -> Path:
    """tmp/openseespylinux -> `host_dir` and an empty tmp/pkg: a site-packages layout in
    which a shim in tmp/pkg finds `host_dir/opensees.so` through its run path."""
    (tmp / "openseespylinux").symlink_to(host_dir, target_is_directory=True)
    pkg = tmp / "pkg"
    pkg.mkdir()
    soname = lro.build_info()["liblrb_soname"]
    shutil.copy2(Path(lro.__file__).parent / soname, pkg / soname)
    return pkg


def _load_in_subprocess(shim: Path, expected_host: str | None = None) -> str:
    code = textwrap.dedent(f"""
        import openseespy.opensees
        from lead_rubber_opensees import _loader
        try:
            _loader.load(expected_host={expected_host!r}, shim={str(shim)!r})
        except _loader.AbiGuardError as e:
            print("REFUSED", e)
        else:
            print("LOADED")
    """)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_a_shim_built_with_one_virtual_more_is_refused(tmp_path):
    """The failure mode of stale or foreign headers (docs/opensees.md, "Why side-loading": a
    shim built against OpenSees's DEVELOPER/core headers loads and reports zero forces):
    every slot after update() moves by one. The shim compiles and loads, and the guard
    refuses it."""
    host_dir = Path(_loader._import_openseespy()[1].__file__).parent
    pkg = _site_like(tmp_path, host_dir)
    shim = pkg / "liblrb_opensees_shifted.so"
    be = _backend()
    be.compile_shim(REPO, pkg, lro.build_info()["liblrb_soname"], shim,
                    extra_flags=["-DLRBOS_TEST_EXTRA_VIRTUAL"])
    out = _load_in_subprocess(shim)
    assert out.startswith("REFUSED"), out
    assert "MISMATCH Element slot 16 (isSubdomain" in out  # one of the shifted slots
    assert "TwoNodeLink slot 17 (getTangentStiff" in out
    assert "data-layout probes skipped" in out  # no host code ran on a wrong layout


def test_the_same_shim_in_the_same_layout_loads(tmp_path):
    """Control for the test above: the unmodified shim in the same temporary layout."""
    host_dir = Path(_loader._import_openseespy()[1].__file__).parent
    pkg = _site_like(tmp_path, host_dir)
    shim = pkg / _loader.shim_path().name
    shutil.copy2(_loader.shim_path(), shim)
    assert _load_in_subprocess(shim).startswith("LOADED")


def test_a_wrong_host_path_is_refused():
    with pytest.raises(lro.AbiGuardError, match="two copies of OpenSees"):
        _loader.check_host_path("/somewhere/else/opensees.so", lro.library().host_file)
    out = _load_in_subprocess(_loader.shim_path(), expected_host="/elsewhere/opensees.so")
    assert out.startswith("REFUSED") and "two copies" in out, out


def test_a_second_copy_of_opensees_is_refused_before_anything_runs(tmp_path):
    """A shim whose run path leads to a copy of opensees.so loads that second,
    uninitialised OpenSees, in which adding an element segfaults (docs/opensees.md, "Why
    side-loading"); the host-path check names it before anything runs."""
    host = Path(lro.library().host_file)
    copy_dir = tmp_path / "copy"
    copy_dir.mkdir()
    shutil.copy2(host, copy_dir / "opensees.so")
    (copy_dir / "lib").symlink_to(host.parent / "lib", target_is_directory=True)
    pkg = _site_like(tmp_path, copy_dir)
    shim = pkg / _loader.shim_path().name
    shutil.copy2(_loader.shim_path(), shim)
    try:
        out = _load_in_subprocess(shim)
    finally:
        (copy_dir / "opensees.so").unlink()  # 174 MB: do not leave it in the temp dir
    assert out.startswith("REFUSED"), out
    assert str(copy_dir / "opensees.so") in out or "copy/opensees.so" in out


def test_elements_need_a_passed_guard_even_without_the_loader():
    code = textwrap.dedent(f"""
        import ctypes
        import openseespy.opensees as ops
        from lead_rubber_opensees import _loader
        lib = ctypes.CDLL({str(_loader.shim_path())!r})
        _loader._bind(lib)
        ops.model("basic", "-ndm", 2, "-ndf", 3)
        ops.node(1, 0.0, 0.0); ops.node(2, 0.0, 117.0)
        s = _loader._Spec(); s.tag, s.node_i, s.node_j = 1, 1, 2
        s.params_kind = 0; s.text = b"thesis-lrb"; s.text_len = 10
        err = ctypes.create_string_buffer(512)
        print(lib.lrbos_add_element(ctypes.byref(s), err, 512), err.value.decode())
    """)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=120)
    assert r.stdout.startswith("1 the OpenSees ABI guard has not passed"), r.stdout + r.stderr
