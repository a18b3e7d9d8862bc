"""Which openseespy releases the package supports and how the loader picks the binary
layout: the release table (lead_rubber_opensees/_layouts.py) against the installed wheel,
the shim the loader chose for it, the refusal of a release the table does not have, and
the package's version range."""

from __future__ import annotations

import importlib.metadata
import importlib.util
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import lead_rubber_opensees as lro
from helpers import REPO
from lead_rubber_opensees import _layouts, _loader

PKG = REPO / "ffi" / "opensees"


def _tool():
    spec = importlib.util.spec_from_file_location("dump_vtable", PKG / "tools" / "dump_vtable.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _run(code: str) -> str:
    r = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


def test_the_loader_chose_the_shim_of_the_installed_releases_layout():
    lib = lro.library()
    release = importlib.metadata.version("openseespylinux")
    assert release in _layouts.RELEASES, release
    assert lib.release == release
    assert lib.layout == _layouts.RELEASES[release]
    assert lib.shim.name == f"liblrb_opensees.{lib.layout}.so"
    assert lib.lib.lrbos_layout() == _layouts.LAYOUTS[lib.layout].id
    assert lib.guard_report.splitlines()[0].startswith(
        f"lead-rubber OpenSees ABI guard (layout {_layouts.LAYOUTS[lib.layout].id}):")


def test_the_installed_host_has_the_vtable_its_layout_records():
    """The table entry checked against the binary itself (independently of the guard):
    dump_vtable.py reads the host's Element vtable from the file."""
    host = Path(lro.library().host_file)
    assert _tool().layout_of(host) == _layouts.LAYOUTS[lro.library().layout].element_vtable


def test_every_layout_record_has_the_slot_counts_its_shim_declares():
    """The guard checks 45 Element and 10 MovableObject slots of layout 1 (ops_min_abi.h);
    its record is 2 + 45 words, then the MovableObject table's 2 + 10."""
    report = lro.guard_report(verbose=True)
    el = {int(m) for m in re.findall(r"^ok +Element slot (\d+) ", report, re.M)}
    mo = {int(m) for m in re.findall(r"^ok +Element/MovableObject slot (\d+) ", report, re.M)}
    declared_el, declared_mo = max(el) + 1, max(mo) + 1
    assert (declared_el, declared_mo) == (45, 10)
    record = _layouts.LAYOUTS[lro.library().layout].element_vtable
    assert len(record) == 2 + declared_el + 2 + declared_mo
    assert record[2 + declared_el] == "-16" and record[2 + declared_el + 1] == record[1]
    assert record[1] == "typeinfo for Element"


def test_every_supported_release_names_a_known_layout_and_ci_tests_the_extremes():
    assert _layouts.RELEASES, "no release supported"
    assert set(_layouts.RELEASES.values()) <= set(_layouts.LAYOUTS)
    def key(v):
        return tuple(int(x) for x in v.split("."))

    assert _layouts.OLDEST == min(_layouts.RELEASES, key=key)
    assert _layouts.NEWEST == max(_layouts.RELEASES, key=key)
    ci = (PKG / "ci.sh").read_text()
    assert "OLDEST" in ci and "NEWEST" in ci  # ci.sh reads both from the table


def test_an_unknown_release_is_refused_naming_the_supported_ones_and_how_to_add_one(
        monkeypatch):
    monkeypatch.delenv("LRB_OPENSEES_LAYOUT", raising=False)
    with pytest.raises(lro.OpenSeesVersionError) as e:
        _loader.select_layout("3.9.0.0")
    msg = str(e.value)
    assert "openseespylinux 3.9.0.0" in msg
    assert all(v in msg for v in _layouts.RELEASES), msg
    for how in ("tools/dump_vtable.py --match --installed", "_layouts.py",
                "test_all_versions.sh", "LRB_OPENSEES_LAYOUT"):
        assert how in msg, how
    assert "no openseespylinux distribution" in _loader.unsupported_message(None)


def test_the_refusal_reaches_the_user_on_first_use_and_no_shim_is_loaded():
    """End to end, in a fresh process whose openseespylinux reports an unknown version:
    the first lead_rubber_element call raises OpenSeesVersionError before any shim is
    loaded."""
    out = _run("""
        import importlib.metadata as md
        real = md.version
        md.version = lambda d: "3.9.0.0" if d == "openseespylinux" else real(d)
        import os
        os.environ.pop("LRB_OPENSEES_LAYOUT", None)
        import openseespy.opensees as ops
        import lead_rubber_opensees as lro
        ops.model("basic", "-ndm", 2, "-ndf", 3)
        ops.node(1, 0.0, 0.0); ops.node(2, 0.0, 117.0)
        try:
            lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb")
        except lro.OpenSeesVersionError as e:
            print("REFUSED", e)
        maps = open("/proc/self/maps").read()
        print("SHIM LOADED" if "liblrb_opensees" in maps else "NO SHIM")
    """)
    assert out.startswith("REFUSED lead-rubber-opensees does not know the binary layout of "
                          "openseespylinux 3.9.0.0"), out
    assert "Supported openseespylinux releases: " + ", ".join(_layouts.RELEASES) in out
    assert out.rstrip().endswith("NO SHIM"), out


def test_a_layout_override_lets_the_guard_decide_for_an_unlisted_release(monkeypatch):
    monkeypatch.setenv("LRB_OPENSEES_LAYOUT", "v1")
    assert _loader.select_layout("3.9.0.0") == ("3.9.0.0", "v1")
    monkeypatch.setenv("LRB_OPENSEES_LAYOUT", "v7")
    with pytest.raises(lro.OpenSeesVersionError, match="not a known layout.*v1"):
        _loader.select_layout("3.9.0.0")
    out = _run("""
        import importlib.metadata as md, os
        real = md.version
        md.version = lambda d: "3.9.0.0" if d == "openseespylinux" else real(d)
        os.environ["LRB_OPENSEES_LAYOUT"] = "v1"
        import lead_rubber_opensees as lro
        lib = lro.library()
        print(lib.release, lib.layout, lib.guard_report.splitlines()[0])
    """)
    assert out.startswith("3.9.0.0 v1 lead-rubber OpenSees ABI guard (layout 1):"), out
    assert ", 0 mismatches" in out  # the installed binary does have layout v1


def test_a_shim_whose_layout_id_is_not_the_chosen_one_is_refused():
    """The shim file is checked too: a table whose layout v1 had another id (a shim built
    for another layout under v1's file name) is refused before the guard runs."""
    out = _run("""
        from lead_rubber_opensees import _layouts, _loader
        _layouts.LAYOUTS["v1"] = _layouts.LAYOUTS["v1"]._replace(id=2)
        try:
            _loader.load()
        except _loader.AbiGuardError as e:
            print("REFUSED", e)
    """)
    assert out.startswith("REFUSED the shim") and "declares layout id 1" in out, out


def test_the_package_requires_a_version_range_not_a_pin():
    req = importlib.metadata.requires("lead-rubber-opensees")
    assert req == [f"openseespy>={_layouts.OLDEST}", f"openseespylinux>={_layouts.OLDEST}"], req
    pyproject = (PKG / "pyproject.toml").read_text()
    deps = re.search(r"^dependencies = \[(.*)\]$", pyproject, re.M).group(1)
    assert [d.strip().strip('"') for d in deps.split(",")] == req
    assert not any("==" in r for r in req)


def test_dump_vtable_match_names_the_installed_releases_layout_and_finds_it_supported():
    r = subprocess.run([sys.executable, str(PKG / "tools" / "dump_vtable.py"), "--match",
                        "--installed"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    layout = _layouts.RELEASES[importlib.metadata.version("openseespylinux")]
    assert f"layout {layout!r}" in r.stdout
    assert "is in RELEASES with this layout: supported." in r.stdout
