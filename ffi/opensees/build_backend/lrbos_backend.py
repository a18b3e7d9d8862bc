"""In-tree PEP 517 build backend of ``lead-rubber-opensees`` (``pip install ./ffi/opensees``).

It needs nothing from PyPI at build time. Building the wheel:

1. finds the repository (this file lives in ``ffi/opensees/build_backend/``; override with
   ``LRB_REPO_ROOT``);
2. takes the Rust C-ABI library ``liblrb.so``: ``LRB_OPENSEES_LIB`` if set, else
   ``target/release/liblrb.so`` when it is newer than the Rust sources it is built from,
   else it runs ``cargo build --release -p lead-rubber-ffi`` (``CARGO_TARGET_DIR`` is
   honoured);
3. compiles the C++ shim (the sources :data:`SHIM_SOURCES` in ``src/``) with the system
   C++ compiler (``CXX``, default ``g++``) against ``include/lrb.h`` and our own OpenSees
   declarations ``src/ops_min_abi.h``, once per binary layout of
   ``lead_rubber_opensees/_layouts.py`` (``-DLRBOS_LAYOUT=<id>``, into
   ``liblrb_opensees.<layout>.so``; the loader picks the one of the installed release). It links the host library by name only: a two-line
   stub called ``opensees.so`` stands in for it at link time, so that the shim records
   ``DT_NEEDED opensees.so`` with the run path ``$ORIGIN/../openseespylinux`` and, at load
   time, binds to the very ``opensees.so`` that openseespy loaded (the runtime guard checks
   that). No OpenSees file is needed to build;
4. writes a ``py3-none-linux_x86_64`` wheel holding the Python package, the shims and
   ``liblrb.so.MAJOR.MINOR`` (the shims' ``DT_NEEDED``, found through ``$ORIGIN``). It
   requires a version *range* of openseespy (:data:`REQUIRES`): the package installs next
   to any release, and the loader refuses at import, naming the supported releases, one
   whose layout it does not know.
"""

from __future__ import annotations

import base64
import hashlib
import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

NAME = "lead_rubber_opensees"
DIST = "lead-rubber-opensees"
VERSION = "0.3.0"
TAG = "py3-none-linux_x86_64"

HERE = Path(__file__).resolve().parent
PKG_ROOT = HERE.parent  # ffi/opensees


def layouts():
    """lead_rubber_opensees/_layouts.py, loaded by path (it is plain data)."""
    spec = importlib.util.spec_from_file_location("_lrbos_layouts",
                                                  PKG_ROOT / NAME / "_layouts.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


REQUIRES = (f"openseespy>={layouts().OLDEST}", f"openseespylinux>={layouts().OLDEST}")
"""The wheel's dependencies: the oldest supported release on, no upper bound (a newer
release installs, and the loader refuses it at import with the supported versions and how
to add one; an upper bound would make pip refuse or downgrade instead, without saying
why). Mirrored by pyproject.toml."""

SHIM_SOURCES = (
    "common.cpp",       # string helpers, host look-ups, output to host streams
    "element.cpp",      # the element class (state determination, responses, Print)
    "abi_guard.cpp",    # the runtime ABI guard (vtable slots, data layout)
    "add_element.cpp",  # an lrbos_element_spec -> an element in the domain
    "element_args.cpp", # the element's command syntax (Tcl's element LeadRubber ...)
    "api.cpp",          # the exported lrbos_* functions
)
"""The shim's translation units in ``src/`` (all compiled into one shared object)."""

TCL_SOURCES = ("tcl_package.cpp",)  # OPS_LeadRubber, for Tcl OpenSees's package loader
"""Added to :data:`SHIM_SOURCES` for the Tcl OpenSees package ``LeadRubber.so``."""

TCL_LIBRARY = "LeadRubber.so"
"""The Tcl package's file name: ``element LeadRubber`` makes Tcl OpenSees dlopen it."""


def _log(msg: str) -> None:
    print(f"[lead-rubber-opensees build] {msg}", file=sys.stderr, flush=True)


def _repo_root() -> Path:
    root = Path(os.environ.get("LRB_REPO_ROOT", PKG_ROOT.parent.parent)).resolve()
    if not (root / "include" / "lrb.h").is_file() or not (root / "ffi" / "Cargo.toml").is_file():
        raise RuntimeError(
            f"{root} is not the lead-rubber repository (no include/lrb.h, ffi/Cargo.toml): "
            "build from a checkout (pip install ./ffi/opensees) or set LRB_REPO_ROOT"
        )
    return root


def _newest_source(root: Path) -> float:
    """Modification time of the newest input of liblrb (Rust sources and manifests)."""
    newest = 0.0
    for d in ("ffi/src", "crates/lead-rubber/src"):
        for p in (root / d).rglob("*.rs"):
            newest = max(newest, p.stat().st_mtime)
    for f in ("Cargo.toml", "Cargo.lock", "ffi/Cargo.toml", "ffi/build.rs",
              "crates/lead-rubber/Cargo.toml"):
        p = root / f
        if p.exists():
            newest = max(newest, p.stat().st_mtime)
    return newest


def _liblrb(root: Path) -> Path:
    explicit = os.environ.get("LRB_OPENSEES_LIB")
    if explicit:
        lib = Path(explicit).resolve()
        if not lib.is_file():
            raise RuntimeError(f"LRB_OPENSEES_LIB={explicit} does not exist")
        _log(f"using {lib} (LRB_OPENSEES_LIB)")
        return lib
    target = Path(os.environ.get("CARGO_TARGET_DIR", root / "target"))
    if not target.is_absolute():
        target = root / target
    lib = target / "release" / "liblrb.so"
    if lib.is_file() and lib.stat().st_mtime >= _newest_source(root):
        _log(f"reusing {lib} (newer than the Rust sources)")
        return lib
    cargo = shutil.which("cargo")
    if cargo is None:
        raise RuntimeError(
            f"{lib} is missing or older than the Rust sources, and cargo is not on PATH: "
            "build it with `cargo build --release -p lead-rubber-ffi` first"
        )
    _log("building liblrb: cargo build --release -p lead-rubber-ffi")
    subprocess.run([cargo, "build", "--release", "-p", "lead-rubber-ffi"], cwd=root,
                   check=True, stdout=sys.stderr)
    if not lib.is_file():
        raise RuntimeError(f"cargo did not produce {lib}")
    return lib


def _strip_debug(lib: Path) -> None:
    """Drops the debug sections of the wheel's copy of liblrb (``strip --strip-debug``,
    11 MB -> 2 MB; the workspace build keeps them for profiling); a no-op without strip."""
    strip = shutil.which(os.environ.get("STRIP", "strip"))
    if strip is None:
        _log("strip not found: liblrb goes into the wheel with its debug info")
        return
    subprocess.run([strip, "--strip-debug", str(lib)], check=True)


def _soname(lib: Path) -> str:
    out = subprocess.run(["readelf", "-d", str(lib)], capture_output=True, text=True)
    m = re.search(r"\(SONAME\)\s+Library soname: \[([^\]]+)\]", out.stdout)
    if not m:
        raise RuntimeError(f"{lib} has no SONAME (readelf -d)")
    return m.group(1)


def shim_sources() -> list[Path]:
    """The paths of :data:`SHIM_SOURCES`; fails if ``src/`` holds a ``.cpp`` that is not
    listed (it would silently be left out of the build) or misses a listed one."""
    src = PKG_ROOT / "src"
    present = {p.name for p in src.glob("*.cpp")}
    listed = set(SHIM_SOURCES) | set(TCL_SOURCES)
    if present != listed:
        raise RuntimeError(
            f"the C++ sources in {src} ({sorted(present)}) are not the ones SHIM_SOURCES in "
            f"{Path(__file__).name} lists ({sorted(listed)}): update the list"
        )
    return [src / name for name in SHIM_SOURCES]


def compile_tcl_library(root: Path, libdir: Path, soname: str, out: Path,
                        layout: str | None = None, extra_flags: list[str] | None = None) -> None:
    """Compiles the Tcl OpenSees package (the shim's sources and :data:`TCL_SOURCES`) for
    `layout` (default: the newest release's) into `out`, linking `libdir/<soname>`. The
    host's symbols stay undefined (resolved from the OpenSees executable at load time);
    liblrb is found through the run path ``$ORIGIN:$ORIGIN/..``."""
    lay = layouts()
    layout_id = lay.LAYOUTS[layout or lay.RELEASES[lay.NEWEST]].id
    cxx = os.environ.get("CXX", "g++")
    sources = shim_sources() + [PKG_ROOT / "src" / name for name in TCL_SOURCES]
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        shutil.copy2(libdir / soname, tmp / soname)
        (tmp / "liblrb.so").symlink_to(soname)
        cmd = [
            cxx, "-std=c++11", "-O2", "-fPIC", "-shared", "-fvisibility=hidden",
            "-Wall", "-Wextra", "-Werror", f"-DLRBOS_LAYOUT={layout_id}",
            *(extra_flags or []),
            f"-I{root / 'include'}", f"-I{PKG_ROOT / 'src'}",
            *(str(p) for p in sources), "-o", str(out),
            f"-L{tmp}", "-llrb", "-Wl,-rpath,$ORIGIN:$ORIGIN/..", "-ldl",
        ]
        _log(" ".join(cmd))
        subprocess.run(cmd, check=True)


def shim_name(layout: str) -> str:
    return f"liblrb_opensees.{layout}.so"


def compile_shim(root: Path, libdir: Path, soname: str, out: Path,
                 extra_flags: list[str] | None = None, layout: str | None = None) -> None:
    """Compiles the shim for `layout` (default: the newest release's) into `out`, linking
    `libdir/<soname>` and a stub opensees.so."""
    lay = layouts()
    layout_id = lay.LAYOUTS[layout or lay.RELEASES[lay.NEWEST]].id
    cxx = os.environ.get("CXX", "g++")
    sources = shim_sources()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        stub_src = tmp / "stub.c"
        stub_src.write_text("/* link-time stand-in for openseespylinux/opensees.so */\n"
                            "void lrbos_link_stub(void) {}\n")
        (tmp / "stub").mkdir()
        subprocess.run([cxx, "-x", "c", "-shared", "-fPIC", str(stub_src), "-o",
                        str(tmp / "stub" / "opensees.so")], check=True)
        (tmp / "lrb").mkdir()
        shutil.copy2(libdir / soname, tmp / "lrb" / soname)
        (tmp / "lrb" / "liblrb.so").symlink_to(soname)
        cmd = [
            cxx, "-std=c++11", "-O2", "-fPIC", "-shared", "-fvisibility=hidden",
            "-Wall", "-Wextra", "-Werror", f"-DLRBOS_LAYOUT={layout_id}",
            *(extra_flags or []),
            f"-I{root / 'include'}", f"-I{PKG_ROOT / 'src'}",
            *(str(p) for p in sources), "-o", str(out),
            f"-L{tmp / 'stub'}", "-Wl,--no-as-needed", "-l:opensees.so", "-Wl,--as-needed",
            f"-L{tmp / 'lrb'}", "-llrb",
            "-Wl,-rpath,$ORIGIN:$ORIGIN/../openseespylinux", "-ldl",
        ]
        _log(" ".join(cmd))
        subprocess.run(cmd, check=True)


def _metadata() -> str:
    return (
        "Metadata-Version: 2.1\n"
        f"Name: {DIST}\n"
        f"Version: {VERSION}\n"
        "Summary: The mechanistic lead-rubber bearing element (Lalwani 2017) inside openseespy\n"
        "License: MIT OR Apache-2.0\n"
        "Requires-Python: >=3.8\n"
        + "".join(f"Requires-Dist: {r}\n" for r in REQUIRES)
    )


def _wheel_file() -> str:
    return ("Wheel-Version: 1.0\n"
            "Generator: lrbos_backend (in-tree)\n"
            "Root-Is-Purelib: false\n"
            f"Tag: {TAG}\n")


def _record_line(name: str, data: bytes) -> str:
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}"


def _files(root: Path, build: Path) -> dict[str, bytes]:
    lib = _liblrb(root)
    soname = _soname(lib)
    libdir = build / "lib"
    libdir.mkdir()
    shutil.copy2(lib, libdir / soname)
    _strip_debug(libdir / soname)
    files: dict[str, bytes] = {}
    shims = {}
    todo = sorted(layouts().LAYOUTS)
    for k, layout in enumerate(todo, 1):
        _log(f"compiling the C++ shim for OpenSees layout {layout} ({k} of {len(todo)}, "
             f"then the Tcl package)")
        shim = build / shim_name(layout)
        compile_shim(root, libdir, soname, shim, layout=layout)
        files[f"{NAME}/{shim.name}"] = shim.read_bytes()
        shims[layout] = shim.name
    tcl = build / TCL_LIBRARY
    compile_tcl_library(root, libdir, soname, tcl)
    files[f"{NAME}/tcl/{TCL_LIBRARY}"] = tcl.read_bytes()
    for py in sorted((PKG_ROOT / NAME).glob("*.py")):
        files[f"{NAME}/{py.name}"] = py.read_bytes()
    files[f"{NAME}/{soname}"] = (libdir / soname).read_bytes()
    info = {"requires": list(REQUIRES), "liblrb_soname": soname, "version": VERSION,
            "shims": shims, "tcl_library": f"tcl/{TCL_LIBRARY}"}
    files[f"{NAME}/build_info.json"] = (json.dumps(info, indent=2) + "\n").encode()
    return files


def _write_wheel(wheel_directory: str, files: dict[str, bytes]) -> str:
    dist_info = f"{NAME}-{VERSION}.dist-info"
    files = dict(files)
    files[f"{dist_info}/METADATA"] = _metadata().encode()
    files[f"{dist_info}/WHEEL"] = _wheel_file().encode()
    files[f"{dist_info}/top_level.txt"] = f"{NAME}\n".encode()
    record = [_record_line(n, d) for n, d in files.items()] + [f"{dist_info}/RECORD,,"]
    files[f"{dist_info}/RECORD"] = ("\n".join(record) + "\n").encode()
    wheel_name = f"{NAME}-{VERSION}-{TAG}.whl"
    path = Path(wheel_directory) / wheel_name
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as z:
        for name, data in files.items():
            zi = zipfile.ZipInfo(name, date_time=(2024, 1, 1, 0, 0, 0))
            zi.external_attr = (0o755 if name.endswith(".so") or ".so." in name else 0o644) << 16
            zi.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(zi, data)
    return wheel_name


# ---------------------------------------------------------------- PEP 517 hooks --

def get_requires_for_build_wheel(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    dist_info = Path(metadata_directory) / f"{NAME}-{VERSION}.dist-info"
    dist_info.mkdir(parents=True, exist_ok=True)
    (dist_info / "METADATA").write_text(_metadata())
    (dist_info / "WHEEL").write_text(_wheel_file())
    (dist_info / "top_level.txt").write_text(f"{NAME}\n")
    return dist_info.name


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    root = _repo_root()
    _log("building the wheel: liblrb (Rust, reused if fresh), the C++ shims, the Tcl "
         "package (about 25 s; pip shows these lines with -v)")
    with tempfile.TemporaryDirectory() as tmp:
        files = _files(root, Path(tmp))
    return _write_wheel(wheel_directory, files)


def get_requires_for_build_sdist(config_settings=None):
    return []


def build_sdist(sdist_directory, config_settings=None):
    raise RuntimeError(
        "lead-rubber-opensees has no source distribution: it is built from the repository "
        "(pip install ./ffi/opensees), which holds the Rust library it wraps"
    )


def build_tcl(out_dir: str) -> Path:
    """The Tcl OpenSees package alone: ``OUT_DIR/LeadRubber.so`` and liblrb next to it."""
    root = _repo_root()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    lib = _liblrb(root)
    soname = _soname(lib)
    shutil.copy2(lib, out / soname)
    _strip_debug(out / soname)
    compile_tcl_library(root, out, soname, out / TCL_LIBRARY)
    return out / TCL_LIBRARY


if __name__ == "__main__":
    # python lrbos_backend.py OUT_DIR         the wheel (prints its file name)
    # python lrbos_backend.py --tcl OUT_DIR   the Tcl package LeadRubber.so (and liblrb)
    if len(sys.argv) > 1 and sys.argv[1] == "--tcl":
        print(build_tcl(sys.argv[2] if len(sys.argv) > 2 else "."))
    else:
        print(build_wheel(sys.argv[1] if len(sys.argv) > 1 else "."))
