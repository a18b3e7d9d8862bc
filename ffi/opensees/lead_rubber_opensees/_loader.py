"""Loading the shim into the openseespy process, and the runtime ABI guard.

Order (docs/opensees.md, "How it is loaded"):

1. ``import openseespy.opensees`` (this loads ``openseespylinux/opensees.so``); a failure is
   reported with the cause (typically Debian's ``libblas3``/``liblapack3`` missing);
2. the installed openseespy must be the version the shim's declarations were written for
   (:data:`SUPPORTED_OPENSEESPY`), unless ``LRB_OPENSEES_ALLOW_ANY_VERSION=1`` (the
   guard below still decides);
3. ``ctypes.CDLL`` of the shim, whose ``DT_NEEDED opensees.so`` resolves through its run
   path ``$ORIGIN/../openseespylinux`` to the file openseespy already loaded (so one copy),
   and whose ``DT_NEEDED liblrb.so.0.1`` sits next to it;
4. host path: the shim reports the file that defines the interpreter's domain; it must be
   ``openseespylinux.opensees.__file__`` (a second copy of OpenSees would be a second,
   uninitialised interpreter);
5. the ABI guard ``lrbos_abi_check``: every vtable slot and data offset the shim relies on
   is compared with the loaded host. Any mismatch raises :class:`AbiGuardError` with the
   report, and the shim itself refuses to add elements until a guard has passed.
"""

from __future__ import annotations

import ctypes
import importlib
import importlib.metadata
import json
import os
from pathlib import Path

SUPPORTED_OPENSEESPY = "3.7.1.2"
"""The openseespy (and openseespylinux) release whose binary layout the shim declares."""

_HERE = Path(__file__).resolve().parent


class LeadRubberError(Exception):
    """Base class of every error of this package."""


class OpenSeesImportError(LeadRubberError, ImportError):
    """openseespy is missing or cannot be imported."""


class OpenSeesVersionError(LeadRubberError, ImportError):
    """The installed openseespy is not the release the shim was written for."""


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
    ]


# lrbos_add_element's error categories -> exceptions
_ERRORS = {1: AbiGuardError, 2: ModelError, 3: ParameterError, 4: GeometryError,
           5: ModelError}


def build_info() -> dict:
    """What the installed package was built with (``build_info.json``)."""
    return json.loads((_HERE / "build_info.json").read_text())


def shim_path() -> Path:
    return _HERE / build_info()["shim"]


def _import_openseespy():
    try:
        ops = importlib.import_module("openseespy.opensees")
    except ModuleNotFoundError as e:
        raise OpenSeesImportError(
            f"openseespy is not installed ({e}); install openseespy=={SUPPORTED_OPENSEESPY}"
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


def _check_version() -> str:
    found = {}
    for dist in ("openseespy", "openseespylinux"):
        try:
            found[dist] = importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            found[dist] = None
    bad = {d: v for d, v in found.items() if v != SUPPORTED_OPENSEESPY}
    if bad and os.environ.get("LRB_OPENSEES_ALLOW_ANY_VERSION") != "1":
        got = ", ".join(f"{d} {v or '(not installed)'}" for d, v in found.items())
        raise OpenSeesVersionError(
            f"lead-rubber-opensees declares the binary layout of openseespy "
            f"{SUPPORTED_OPENSEESPY}, but found {got}. Install openseespy=="
            f"{SUPPORTED_OPENSEESPY}, or set LRB_OPENSEES_ALLOW_ANY_VERSION=1 to let the ABI "
            "guard decide (it refuses any layout difference)."
        )
    return found["openseespylinux"] or "?"


class Library:
    """The loaded shim (one per process), after the host check and the ABI guard passed."""

    def __init__(self, lib: ctypes.CDLL, ops, host_file: str, report: str):
        self.lib = lib
        self.ops = ops
        self.host_file = host_file
        self.guard_report = report

    def add_element(self, spec: _Spec) -> None:
        err = ctypes.create_string_buffer(4096)
        rc = self.lib.lrbos_add_element(ctypes.byref(spec), err, len(err))
        if rc != 0:
            raise _ERRORS.get(rc, LeadRubberError)(
                f"lead_rubber_element {spec.tag}: {err.value.decode(errors='replace')}"
            )


def _bind(lib: ctypes.CDLL) -> None:
    lib.lrbos_host_path.restype = ctypes.c_char_p
    lib.lrbos_host_path.argtypes = []
    lib.lrbos_abi_check.restype = ctypes.c_int
    lib.lrbos_abi_check.argtypes = [ctypes.c_int, ctypes.c_int, ctypes.c_char_p,
                                    ctypes.c_size_t]
    lib.lrbos_add_element.restype = ctypes.c_int
    lib.lrbos_add_element.argtypes = [ctypes.POINTER(_Spec), ctypes.c_char_p, ctypes.c_size_t]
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


def load(expected_host: str | None = None, shim: str | os.PathLike | None = None) -> Library:
    """Loads and checks the shim (see the module docs). ``expected_host`` and ``shim`` are
    for tests: the path the host must have, and another shim build to load."""
    ops, host = _import_openseespy()
    _check_version()
    path = Path(shim) if shim is not None else shim_path()
    try:
        lib = ctypes.CDLL(str(path))
    except OSError as e:
        raise LeadRubberError(
            f"cannot load the shim {path}: {e}. It finds opensees.so through its run path "
            "$ORIGIN/../openseespylinux: lead-rubber-opensees must be installed in the same "
            "site-packages as openseespylinux."
        ) from e
    _bind(lib)
    reported = lib.lrbos_host_path().decode()
    check_host_path(reported, expected_host if expected_host is not None else host.__file__)
    n, report = run_guard(lib)
    if n != 0:
        raise AbiGuardError(
            f"the loaded OpenSees library does not have the binary layout the shim was built "
            f"for ({n} mismatches); refusing to run, as the element's forces would be "
            f"silently wrong.\n{report}"
        )
    return Library(lib, ops, reported, report)
