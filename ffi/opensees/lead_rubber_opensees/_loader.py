"""Loading the shim into the openseespy process, and the runtime ABI guard.

Order (docs/opensees.md, "How it is loaded"):

1. ``import openseespy.opensees`` (this loads ``openseespylinux/opensees.so``); a failure is
   reported with the cause (typically Debian's ``libblas3``/``liblapack3`` missing);
2. the binary layout: the installed openseespylinux release must be one of
   :data:`_layouts.RELEASES`, which names its layout (:func:`select_layout`); an unknown
   release is refused with the supported ones and how to add one, unless
   ``LRB_OPENSEES_LAYOUT=<layout>`` names the layout to try (the guard below decides);
3. ``ctypes.CDLL`` of the shim built for that layout (``liblrb_opensees.<layout>.so``),
   whose ``DT_NEEDED opensees.so`` resolves through its run path
   ``$ORIGIN/../openseespylinux`` to the file openseespy already loaded (so one copy), and
   whose ``DT_NEEDED liblrb.so.0.3`` sits next to it; the shim must report the layout id it
   was compiled with;
4. host path: the shim reports the file that defines the interpreter's domain; it must be
   ``openseespylinux.opensees.__file__`` (a second copy of OpenSees would be a second,
   uninitialised interpreter);
5. the ABI guard ``lrbos_abi_check``: every vtable slot and data offset the shim relies on
   is compared with the loaded host. Any mismatch raises :class:`AbiGuardError` with the
   report, and the shim itself refuses to add elements until a guard has passed. So a
   wrong entry in the release table cannot give wrong forces: it is refused here.
"""

from __future__ import annotations

import ctypes
import importlib
import importlib.metadata
import json
import os
from pathlib import Path

from . import _layouts

SUPPORTED_RELEASES = tuple(_layouts.RELEASES)
"""The openseespylinux releases whose binary layout the shim knows (``_layouts.py``)."""

_HERE = Path(__file__).resolve().parent


class LeadRubberError(Exception):
    """Base class of every error of this package."""


class OpenSeesImportError(LeadRubberError, ImportError):
    """openseespy is missing or cannot be imported."""


class OpenSeesVersionError(LeadRubberError, ImportError):
    """The installed openseespylinux is not a release whose binary layout the shim knows."""


class AbiGuardError(LeadRubberError):
    """The loaded OpenSees library does not have the binary layout the shim declares (or
    is not the library openseespy loaded). Running anyway would give silently wrong
    forces, so nothing is run."""


class ModelError(LeadRubberError, ValueError):
    """The model does not fit the element: missing nodes, wrong ndm/ndf, duplicate tag."""


class ParameterError(LeadRubberError, ValueError):
    """The bearing parameters are invalid (the message is the library's, naming the field)."""


class GeometryError(LeadRubberError, ValueError):
    """Orientation, shear distance, spring stiffnesses or mass are invalid."""


class _Spec(ctypes.Structure):
    """``lrbos_element_spec`` of src/shim_internal.h."""

    _fields_ = [
        ("ndm", ctypes.c_int),
        ("tag", ctypes.c_int),
        ("node_i", ctypes.c_int),
        ("node_j", ctypes.c_int),
        ("params_kind", ctypes.c_int),
        ("text", ctypes.c_char_p),
        ("text_len", ctypes.c_size_t),
        ("values", ctypes.POINTER(ctypes.c_double)),
        ("n_values", ctypes.c_size_t),
        ("has_orient_x", ctypes.c_int),
        ("orient_x", ctypes.c_double * 3),
        ("has_orient_y", ctypes.c_int),
        ("orient_y", ctypes.c_double * 3),
        ("shear_dist", ctypes.c_double),
        ("rot_stiffness", ctypes.c_double),
        ("tor_stiffness", ctypes.c_double),
        ("mass", ctypes.c_double),
        ("do_rayleigh", ctypes.c_int),
        ("units", ctypes.c_char_p),
    ]


# lrbos_add_element's error categories -> exceptions
_ERRORS = {1: AbiGuardError, 2: ModelError, 3: ParameterError, 4: GeometryError,
           5: ModelError}


def build_info() -> dict:
    """What the installed package was built with (``build_info.json``)."""
    return json.loads((_HERE / "build_info.json").read_text())


def shim_path(layout: str | None = None) -> Path:
    """The shim built for `layout` (default: the installed release's)."""
    if layout is None:
        layout = select_layout()[1]
    shims = build_info()["shims"]
    if layout not in shims:
        raise LeadRubberError(
            f"this installation has no shim for layout {layout!r} (built: {sorted(shims)}); "
            "reinstall lead-rubber-opensees (pip install ./ffi/opensees)"
        )
    return _HERE / shims[layout]


def _import_openseespy():
    try:
        ops = importlib.import_module("openseespy.opensees")
    except ModuleNotFoundError as e:
        raise OpenSeesImportError(
            f"openseespy is not installed ({e}); install openseespy with openseespylinux "
            f"{_layouts.NEWEST} (supported: {', '.join(SUPPORTED_RELEASES)})"
        ) from e
    except Exception as e:  # openseespy turns every load failure into a RuntimeError
        cause = ""
        try:
            importlib.import_module("openseespylinux.opensees")
        except Exception as inner:  # the real reason (e.g. libblas.so.3 missing)
            cause = f": {inner}"
        raise OpenSeesImportError(
            f"openseespy cannot be imported{cause}. On Debian/Ubuntu the wheel needs the "
            "system packages libblas3 and liblapack3 (apt-get install libblas3 liblapack3)."
        ) from e
    host = importlib.import_module("openseespylinux.opensees")
    return ops, host


def installed_release() -> str | None:
    """The installed openseespylinux version (the host binary), or None."""
    try:
        return importlib.metadata.version("openseespylinux")
    except importlib.metadata.PackageNotFoundError:
        return None


def unsupported_message(release: str | None) -> str:
    """Why `release` is refused, which releases are supported and how to add one."""
    found = f"openseespylinux {release}" if release else "no openseespylinux distribution"
    return (
        f"lead-rubber-opensees does not know the binary layout of {found} (the OpenSees "
        "library openseespy loads). Supported openseespylinux releases: "
        f"{', '.join(SUPPORTED_RELEASES)} (pip install openseespy=={_layouts.NEWEST} "
        f"openseespylinux=={_layouts.NEWEST}). To add a release: run "
        "`python ffi/opensees/tools/dump_vtable.py --match --installed` in its environment; "
        "if it names a known layout, add the release with that layout to RELEASES in "
        "ffi/opensees/lead_rubber_opensees/_layouts.py and run "
        "ffi/opensees/test_all_versions.sh (to try it first without editing the table, set "
        f"LRB_OPENSEES_LAYOUT to the layout, one of {', '.join(_layouts.LAYOUTS)}: the ABI "
        "guard still decides); if it matches none, the shim needs declarations for a new "
        "layout (docs/opensees.md, \"Adding an openseespy release\")."
    )


def select_layout(release: str | None = None) -> tuple[str | None, str]:
    """(release, layout): the layout of the installed (or given) openseespylinux release
    from :data:`_layouts.RELEASES`, or the one ``LRB_OPENSEES_LAYOUT`` names. Raises
    :class:`OpenSeesVersionError` for a release the table does not have."""
    if release is None:
        release = installed_release()
    forced = os.environ.get("LRB_OPENSEES_LAYOUT")
    if forced:
        if forced not in _layouts.LAYOUTS:
            raise OpenSeesVersionError(
                f"LRB_OPENSEES_LAYOUT={forced} is not a known layout (known: "
                f"{', '.join(_layouts.LAYOUTS)})"
            )
        return release, forced
    if release not in _layouts.RELEASES:
        raise OpenSeesVersionError(unsupported_message(release))
    return release, _layouts.RELEASES[release]


class Library:
    """The loaded shim (one per process), after the host check and the ABI guard passed."""

    def __init__(self, lib: ctypes.CDLL, ops, host_file: str, report: str,
                 release: str | None, layout: str, shim: Path):
        self.lib = lib
        self.ops = ops
        self.host_file = host_file
        self.guard_report = report
        self.release = release  # the openseespylinux version
        self.layout = layout    # its layout (_layouts.LAYOUTS)
        self.shim = shim        # the shim file loaded

    def add_element_args(self, words) -> None:
        """Adds an element from the words of Tcl's ``element LeadRubber`` command after the
        type ($tag $iNode $jNode <parameters> <options>), parsed by the same code as the
        Tcl package's OPS_LeadRubber (src/element_args.cpp)."""
        words = [str(w).encode() for w in words]
        argv = (ctypes.c_char_p * max(1, len(words)))(*words)
        err = ctypes.create_string_buffer(4096)
        rc = self.lib.lrbos_add_element_args(len(words), argv, err, len(err))
        if rc != 0:
            raise _ERRORS.get(rc, LeadRubberError)(
                f"element LeadRubber {' '.join(w.decode() for w in words)}: "
                f"{err.value.decode(errors='replace')}"
            )

    def add_element(self, spec: _Spec) -> None:
        err = ctypes.create_string_buffer(4096)
        rc = self.lib.lrbos_add_element(ctypes.byref(spec), err, len(err))
        if rc != 0:
            raise _ERRORS.get(rc, LeadRubberError)(
                f"lead_rubber_element {spec.tag}: {err.value.decode(errors='replace')}"
            )


def _bind(lib: ctypes.CDLL) -> None:
    lib.lrbos_layout.restype = ctypes.c_int
    lib.lrbos_layout.argtypes = []
    lib.lrbos_host_path.restype = ctypes.c_char_p
    lib.lrbos_host_path.argtypes = []
    lib.lrbos_abi_check.restype = ctypes.c_int
    lib.lrbos_abi_check.argtypes = [ctypes.c_int, ctypes.c_int, ctypes.c_char_p,
                                    ctypes.c_size_t]
    lib.lrbos_add_element.restype = ctypes.c_int
    lib.lrbos_add_element.argtypes = [ctypes.POINTER(_Spec), ctypes.c_char_p, ctypes.c_size_t]
    lib.lrbos_add_element_args.restype = ctypes.c_int
    lib.lrbos_add_element_args.argtypes = [ctypes.c_int, ctypes.POINTER(ctypes.c_char_p),
                                           ctypes.c_char_p, ctypes.c_size_t]
    lib.lrbos_element_last_error.restype = ctypes.c_size_t
    lib.lrbos_element_last_error.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_size_t]
    lib.lrbos_is_lead_rubber_element.restype = ctypes.c_int
    lib.lrbos_is_lead_rubber_element.argtypes = [ctypes.c_int]
    lib.lrbos_live_elements.restype = ctypes.c_int
    lib.lrbos_live_elements.argtypes = []
    lib.lrbos_state_determinations.restype = ctypes.c_longlong
    lib.lrbos_state_determinations.argtypes = []
    lib.lrbos_reset_state_determinations.restype = None
    lib.lrbos_reset_state_determinations.argtypes = []
    lib.lrbos_set_warnings.restype = None
    lib.lrbos_set_warnings.argtypes = [ctypes.c_int]
    lib.lrbos_set_timing.restype = None
    lib.lrbos_set_timing.argtypes = [ctypes.c_int]
    lib.lrbos_element_seconds.restype = ctypes.c_double
    lib.lrbos_element_seconds.argtypes = []


def run_guard(lib: ctypes.CDLL, verbose: bool = False, shift: int = 0) -> tuple[int, str]:
    """Runs the ABI guard; returns (mismatches, report). ``shift`` is the test hook."""
    buf = ctypes.create_string_buffer(1 << 17)
    n = lib.lrbos_abi_check(1 if verbose else 0, shift, buf, len(buf))
    return n, buf.value.decode(errors="replace")


def check_host_path(reported: str, expected: str) -> None:
    """The shim must be bound to the very file openseespy loaded."""
    if not reported or os.path.realpath(reported) != os.path.realpath(expected):
        where = os.path.realpath(reported) if reported else "(unknown)"
        raise AbiGuardError(
            f"the shim is bound to the OpenSees library {where}, but "
            f"openseespy loaded {os.path.realpath(expected)}: two copies of OpenSees in one process would be "
            "two interpreters (the element would go to the wrong domain). Install "
            "lead-rubber-opensees into the same environment as openseespy."
        )


def load(expected_host: str | None = None, shim: str | os.PathLike | None = None,
         layout: str | None = None) -> Library:
    """Loads and checks the shim (see the module docs). ``expected_host``, ``shim`` and
    ``layout`` are for tests: the path the host must have, another shim build to load, and
    the layout to expect of it (default: the installed release's)."""
    ops, host = _import_openseespy()
    release, chosen = select_layout()
    if layout is not None:
        chosen = layout
    path = Path(shim) if shim is not None else shim_path(chosen)
    try:
        lib = ctypes.CDLL(str(path))
    except OSError as e:
        raise LeadRubberError(
            f"cannot load the shim {path}: {e}. It finds opensees.so through its run path "
            "$ORIGIN/../openseespylinux: lead-rubber-opensees must be installed in the same "
            "site-packages as openseespylinux."
        ) from e
    _bind(lib)
    want = _layouts.LAYOUTS[chosen].id
    if lib.lrbos_layout() != want:
        raise AbiGuardError(
            f"the shim {path} declares layout id {lib.lrbos_layout()}, but layout {chosen!r} "
            f"(id {want}) was chosen for openseespylinux {release}: a wrong shim file"
        )
    reported = lib.lrbos_host_path().decode()
    check_host_path(reported, expected_host if expected_host is not None else host.__file__)
    n, report = run_guard(lib)
    if n != 0:
        raise AbiGuardError(
            f"the loaded OpenSees library (openseespylinux {release}) does not have the "
            f"binary layout {chosen!r} the shim was built for ({n} mismatches); refusing to "
            f"run, as the element's forces would be silently wrong.\n{report}"
        )
    return Library(lib, ops, reported, report, release, chosen, path)
