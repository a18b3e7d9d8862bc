"""The mechanistic lead-rubber bearing element (Lalwani 2017) inside openseespy.

::

    import openseespy.opensees as ops
    from lead_rubber_opensees import lead_rubber_element

    ops.model("basic", "-ndm", 2, "-ndf", 3)          # units: kN, mm, s (or units=...)
    ops.node(1, 0.0, 0.0); ops.node(2, 0.0, 117.0)
    ops.fix(1, 1, 1, 1)
    lead_rubber_element(1, 1, 2, preset="thesis-lrb")  # instead of ops.element(...)
    # ... then plain openseespy: patterns, analyses, eleResponse(1, "basicForce"), recorders

The element is added to openseespy's own domain by a C++ shim (loaded on first use, after
a runtime check of OpenSees's binary layout) and computed by the Rust library ``liblrb``.
2-D models (``-ndm 2 -ndf 3``) and 3-D models (``-ndm 3 -ndf 6``); local x runs from node
I (bottom plate) to node J (top plate). Responses for ``eleResponse`` and ``Element``
recorders: :data:`RESPONSES`. See docs/opensees.md.
"""

from __future__ import annotations

import ctypes as _ctypes
import json as _json
import math as _math
import os as _os
import warnings as _warnings
from collections.abc import Mapping as _Mapping, Sequence as _Sequence
from pathlib import Path as _Path

del annotations  # the __future__ feature is on; keep the name out of the namespace

from ._loader import (
    SUPPORTED_RELEASES,
    AbiGuardError,
    GeometryError,
    LeadRubberError,
    Library,
    ModelError,
    OpenSeesImportError,
    OpenSeesVersionError,
    ParameterError,
    _Spec,
    build_info,
    load,
    run_guard,
)

__all__ = [
    "lead_rubber_element",
    "library",
    "guard_report",
    "last_error",
    "is_lead_rubber_element",
    "live_elements",
    "state_determinations",
    "reset_state_determinations",
    "set_warnings",
    "set_timing",
    "element_seconds",
    "RESPONSES",
    "PRESETS",
    "UNITS",
    "FLAT_PARAMS",
    "SUPPORTED_RELEASES",
    "LeadRubberError",
    "OpenSeesImportError",
    "OpenSeesVersionError",
    "AbiGuardError",
    "ModelError",
    "ParameterError",
    "ParameterWarning",
    "GeometryError",
    "build_info",
    "tcl_library",
]

__version__ = "0.3.0"

PRESETS = ("thesis-lrb", "thesis-elastomeric")
"""Built-in parameter sets (the thesis specimens, 152 mm, kN-mm)."""

UNITS = ("kN-mm-s", "N-m-s", "kip-in-s")
"""The named unit systems of a model (``units=``) and of a parameter file (its ``units``
field); any other FORCE-LENGTH-s of N, kN, MN, lbf, kip and mm, cm, m, in, ft (e.g.
``"N-mm-s"``) is accepted as an explicit set."""

RESPONSES = (
    "globalForce", "force", "basicForce", "basicDeformation", "localForce", "tangent",
    "state", "committedState", "z", "theta", "P", "F", "leadForce", "shearDeformation",
    "geometricShortening", "lateralStiffness", "localSolve", "eps0", "eps_max_peak",
    "eps_max", "limitStates",
)
"""Response names for ``ops.eleResponse`` and ``Element`` recorders (docs/ffi.md has the
lengths: 2-D ``basicForce`` is (N, V, M), 3-D (N, Vy, Vz, T, My, Mz); ``z``, ``theta``,
``F``... are 2-vectors in 3-D; ``state`` and ``eps_max`` depend on the parameters (one
tension memory per spring, per grid cell in 3-D); ``limitStates`` is the sum of the
``LRB_LIMIT_*`` bits: 1 tension, 2 cavitation, 4 past the critical point, 8 shear
rupture, 16 displacement capacity, 32 tensile rupture)."""

FLAT_PARAMS = (
    "geometry.outer_diameter", "geometry.inner_diameter", "geometry.rubber_layer_thickness",
    "geometry.rubber_layers", "geometry.shim_thickness", "rubber.shear_modulus",
    "rubber.shape_factor", "rubber.bulk_modulus", "rubber.shear_softening",
    "rubber.cavitation_stress", "rubber.tension_post_yield_ratio", "section.springs",
    "lead.stiffness", "lead.alpha", "lead.yield_displacement", "lead.exponent", "lead.beta",
    "lead.gamma",
)
"""The order of the flat parameter values (``params=[...]``): the schema field of each
entry, as ``lrb_params_from_values`` in include/lrb.h (units kN, mm; 12 entries without a
lead core, 18 with; shape factor -1 and -2 select the hole-free and lead-filled rules,
bulk modulus and cavitation stress 0 their defaults; the tension law and the limit states,
which have no entry, take the schema's defaults)."""

_lib: Library | None = None


class ParameterWarning(UserWarning):
    """A bearing parameter outside the plausible range of real bearings, once converted to
    SI: most often a unit slip (a modulus written in MPa where the file's units want
    kN/mm^2, a kN-mm file declared ``units = "N-m-s"``). The message names the field, its
    SI value and the likely slip (docs/reliability.md §1). ``strict = true`` in the
    parameters makes it a :class:`ParameterError`; ``warnings.simplefilter("error",
    ParameterWarning)`` does the same on the Python side."""


def library() -> Library:
    """The loaded shim (loads and checks it on first use; see :func:`load`)."""
    global _lib
    if _lib is None:
        _lib = load()
    return _lib


def guard_report(verbose: bool = True) -> str:
    """The ABI guard's report for the loaded host (every check with ``verbose``)."""
    return run_guard(library().lib, verbose=verbose)[1]


def _vector(name: str, v, n: int) -> list[float]:
    try:
        out = [float(x) for x in v]
    except TypeError as e:
        raise GeometryError(f"{name} must be a sequence of {n} numbers, got {v!r}") from e
    if len(out) != n:
        raise GeometryError(f"{name} must have {n} components, got {len(out)}")
    return out


def _params_source(preset, params) -> tuple[int, bytes | None, list[float] | None]:
    """(kind, text, values) for lrbos_element_spec: 0 preset, 1 TOML, 2 JSON, 3 flat."""
    if (preset is None) == (params is None):
        raise ParameterError("give exactly one of preset=... and params=...")
    if preset is not None:
        if not isinstance(preset, str):
            raise ParameterError(f"preset must be a name, one of {PRESETS}, got {preset!r}")
        return 0, preset.encode(), None
    to_json = getattr(params, "to_json", None)
    if callable(to_json) and not isinstance(params, (str, bytes, _Mapping)):
        # A parameter object, e.g. `lead_rubber.Params` (docs/python.md): the same bearing
        # in a notebook and in the OpenSees model.
        return 2, to_json().encode(), None
    if isinstance(params, _Mapping):
        return 2, _json_text(params), None
    if isinstance(params, (str, _os.PathLike)):
        text = str(params)
        path = _Path(text)
        if "\n" not in text and path.suffix.lower() in (".toml", ".json"):
            if not path.is_file():
                raise ParameterError(f"parameter file {path} does not exist")
            return (2 if path.suffix.lower() == ".json" else 1), path.read_bytes(), None
        return 1, text.encode(), None  # TOML text
    if isinstance(params, _Sequence) or hasattr(params, "__len__"):
        return 3, None, _flat_values(params)
    raise ParameterError(
        "params must be a parameter object with to_json() (lead_rubber.Params), a mapping "
        "(the TOML/JSON schema), a .toml/.json path, TOML text or "
        f"the flat value array, got {type(params).__name__}"
    )


def _json_text(params: _Mapping) -> bytes:
    """The mapping as JSON text; a value JSON cannot hold (a set, an object, NaN) is named
    by its dotted field path, not by a position in text the caller never saw."""
    def bad(v, path: str) -> str | None:
        if isinstance(v, _Mapping):
            for k, x in v.items():
                if not isinstance(k, str):
                    return f"{path + '.' if path else ''}{k!r} (keys must be strings)"
                found = bad(x, f"{path}.{k}" if path else k)
                if found:
                    return found
            return None
        if isinstance(v, (list, tuple)):
            for i, x in enumerate(v):
                found = bad(x, f"{path}[{i}]")
                if found:
                    return found
            return None
        if isinstance(v, bool) or v is None or isinstance(v, (str, int)):
            return None
        if isinstance(v, float):
            return None if _math.isfinite(v) else f"{path} = {v!r} (must be finite)"
        return f"{path} = {v!r} ({type(v).__name__} is not a number, string or table)"

    problem = bad(params, "")
    if problem:
        raise ParameterError(f"params: {problem}")
    return _json.dumps(params, allow_nan=False).encode()


def _flat_values(params) -> list[float]:
    """The flat values as floats; a non-number is named by its index and field (the library
    names the entries it rejects in the same form, values[i] (field))."""
    out = []
    for i, x in enumerate(params):
        try:
            out.append(float(x))
        except (TypeError, ValueError) as e:
            field = f" ({FLAT_PARAMS[i]})" if i < len(FLAT_PARAMS) else ""
            raise ParameterError(
                f"flat parameter values[{i}]{field} = {x!r} is not a number"
            ) from e
    return out


def lead_rubber_element(tag: int, iNode: int, jNode: int, *, preset: str | None = None,
                        params=None, orient: _Sequence[float] | None = None,
                        shear_dist: float = 0.5, mass: float = 0.0, do_rayleigh: bool = False,
                        rot_stiffness: float | None = None,
                        tor_stiffness: float | None = None, units: str | None = None) -> int:
    """Adds a lead-rubber bearing element between nodes ``iNode`` (bottom plate) and
    ``jNode`` (top plate) to the current openseespy model, in place of ``ops.element``.

    The model is 2-D (``-ndm 2 -ndf 3``) or 3-D (``-ndm 3 -ndf 6``), in the unit system
    ``units`` (default: the parameters' own, kN-mm-s for presets and flat values); both
    nodes must exist.

    * ``preset``: ``"thesis-lrb"`` or ``"thesis-elastomeric"``; or ``params``: a mapping in
      the parameter schema (sections ``geometry``, ``rubber``, ``section``, ``lead``, as
      ``docs/examples/thesis-lrb.toml``), a ``.toml``/``.json`` path, TOML text, or the flat
      array of 18 (12 without lead) values of ``lrb_params_from_values``.
    * ``orient``: local axes. 2-D: ``(x1, x2)`` the local x axis, or OpenSees's six values
      ``(x1, x2, x3, y1, y2, y3)`` (only the x part is used: local y is x turned +90 deg).
      3-D: ``(y1, y2, y3)`` a vector in the local x-y plane (as ``ElastomericX``'s
      ``-orient``), or ``(x1, x2, x3, y1, y2, y3)``. Default: local x from node I to node J
      (required when the nodes coincide), local y global Y (global X if x is along Y).
    * ``shear_dist``: shear distance ratio from node I (OpenSees ``-shearDist``).
    * ``mass``: total mass (model units: kN s^2/mm in kN-mm-s), lumped half on each
      node's translations.
    * ``do_rayleigh``: the domain's Rayleigh damping applies to the element (OpenSees
      bearings' ``-doRayleigh``); without it the element adds no damping.
    * ``rot_stiffness``, ``tor_stiffness``: elastic bending and torsion springs (moment per
      radian, kN mm/rad in kN-mm-s);
      default the parameters' ``k_theta`` and ``G0 J / Tr``.
    * ``units``: the model's unit system, one of :data:`UNITS` (``"N-m-s"``,
      ``"kip-in-s"``, ``"kN-mm-s"``) or an explicit set such as ``"N-mm-s"``. The
      parameters are in their own units (presets and flat values kN-mm-s, a mapping or
      file its ``units`` field) and are converted into it, every field by its dimension;
      ``mass``, ``rot_stiffness``, ``tor_stiffness`` and every response are in the model's
      units. Default: the parameters' own units.

    Raises :class:`ModelError`, :class:`ParameterError` or :class:`GeometryError` with the
    library's message; the element is not added then. A parameter outside the plausible
    range of real bearings (a likely unit slip) is a :class:`ParameterWarning` (Python's
    ``warnings``), the element added. Returns ``tag``.
    """
    lib = library()
    kind, text, values = _params_source(preset, params)
    s = _Spec()
    s.ndm = 0  # from node I's coordinates
    s.tag, s.node_i, s.node_j = int(tag), int(iNode), int(jNode)
    s.params_kind = kind
    s.text = text
    s.text_len = len(text) if text is not None else 0
    keep = None
    if values is not None:
        keep = (_ctypes.c_double * len(values))(*values)
        s.values = _ctypes.cast(keep, _ctypes.POINTER(_ctypes.c_double))
        s.n_values = len(values)
    if orient is not None:
        o = list(orient)
        if len(o) == 2:
            x = _vector("orient", o, 2) + [0.0]
            s.has_orient_x, s.orient_x = 1, (_ctypes.c_double * 3)(*x)
        elif len(o) == 3:
            s.has_orient_y, s.orient_y = 1, (_ctypes.c_double * 3)(*_vector("orient", o, 3))
        elif len(o) == 6:
            v = _vector("orient", o, 6)
            s.has_orient_x, s.orient_x = 1, (_ctypes.c_double * 3)(*v[:3])
            s.has_orient_y, s.orient_y = 1, (_ctypes.c_double * 3)(*v[3:])
        else:
            raise GeometryError(f"orient must have 2, 3 or 6 components, got {len(o)}")
    s.shear_dist = float(shear_dist)
    s.rot_stiffness = -1.0 if rot_stiffness is None else float(rot_stiffness)
    s.tor_stiffness = -1.0 if tor_stiffness is None else float(tor_stiffness)
    if rot_stiffness is not None and s.rot_stiffness < 0:
        raise GeometryError(f"rot_stiffness = {rot_stiffness} must be >= 0")
    if tor_stiffness is not None and s.tor_stiffness < 0:
        raise GeometryError(f"tor_stiffness = {tor_stiffness} must be >= 0")
    s.mass = float(mass)
    s.do_rayleigh = 1 if do_rayleigh else 0
    if units is not None and not isinstance(units, str):
        raise ParameterError(f"units must be a unit system FORCE-LENGTH-s (e.g. "
                             f"{', '.join(UNITS)}), got {units!r}")
    s.units = units.encode() if units else None
    lib.add_element(s)
    del keep
    for line in _plausibility_warnings(kind, text, values):
        _warnings.warn(f"lead_rubber_element {int(tag)}: {line}", ParameterWarning, stacklevel=2)
    return int(tag)


_liblrb_handle: _ctypes.CDLL | None = None


def _liblrb() -> _ctypes.CDLL:
    """The Rust C-ABI library the shim links (installed beside the package)."""
    global _liblrb_handle
    if _liblrb_handle is None:
        lib = _ctypes.CDLL(str(_Path(__file__).resolve().parent / build_info()["liblrb_soname"]))
        vp, size_p = _ctypes.c_void_p, _ctypes.POINTER(_ctypes.c_size_t)
        lib.lrb_params_preset.argtypes = [_ctypes.c_char_p, _ctypes.POINTER(vp)]
        lib.lrb_params_from_toml.argtypes = [_ctypes.c_char_p, _ctypes.c_size_t, _ctypes.POINTER(vp)]
        lib.lrb_params_from_json.argtypes = [_ctypes.c_char_p, _ctypes.c_size_t, _ctypes.POINTER(vp)]
        lib.lrb_params_from_values.argtypes = [_ctypes.POINTER(_ctypes.c_double), _ctypes.c_size_t,
                                               _ctypes.POINTER(vp)]
        lib.lrb_params_warning_count.argtypes = [vp, size_p]
        lib.lrb_params_warning.argtypes = [vp, _ctypes.c_size_t, _ctypes.POINTER(_ctypes.c_char_p)]
        lib.lrb_params_free.argtypes = [vp]
        lib.lrb_params_free.restype = None
        _liblrb_handle = lib
    return _liblrb_handle


def _plausibility_warnings(kind: int, text: bytes | None, values: list[float] | None) -> list[str]:
    """The library's plausibility warnings of the parameters an element was just built
    from (``lrb_params_warning``), one line each."""
    lib = _liblrb()
    p = _ctypes.c_void_p()
    if kind == 0:
        rc = lib.lrb_params_preset(text, _ctypes.byref(p))
    elif kind == 1:
        rc = lib.lrb_params_from_toml(text, len(text), _ctypes.byref(p))
    elif kind == 2:
        rc = lib.lrb_params_from_json(text, len(text), _ctypes.byref(p))
    else:
        arr = (_ctypes.c_double * len(values))(*values)
        rc = lib.lrb_params_from_values(arr, len(values), _ctypes.byref(p))
    if rc != 0:
        return []  # the element was built from them, so this does not happen
    try:
        n = _ctypes.c_size_t()
        if lib.lrb_params_warning_count(p, _ctypes.byref(n)) != 0:
            return []
        out = []
        for i in range(n.value):
            line = _ctypes.c_char_p()
            if lib.lrb_params_warning(p, i, _ctypes.byref(line)) == 0 and line.value:
                out.append(line.value.decode(errors="replace"))
        return out
    finally:
        lib.lrb_params_free(p)


def tcl_library() -> _Path:
    """The Tcl OpenSees package built with this installation: ``LeadRubber.so`` (Tcl
    OpenSees finds it on ``LD_LIBRARY_PATH`` for ``element LeadRubber ...``; see
    docs/opensees.md, "Tcl OpenSees")."""
    return _Path(__file__).resolve().parent / build_info()["tcl_library"]


def last_error(tag: int) -> str:
    """The last failure message of element ``tag`` (e.g. why an ``update`` failed)."""
    buf = _ctypes.create_string_buffer(4096)
    library().lib.lrbos_element_last_error(int(tag), buf, len(buf))
    return buf.value.decode(errors="replace")


def is_lead_rubber_element(tag: int) -> bool:
    """Whether element ``tag`` exists and is one of ours."""
    return bool(library().lib.lrbos_is_lead_rubber_element(int(tag)))


def live_elements() -> int:
    """Number of our elements alive in the process (``remove``/``wipe`` delete them)."""
    return int(library().lib.lrbos_live_elements())


def state_determinations() -> int:
    """Element state determinations (``update`` calls) since the last reset."""
    return int(library().lib.lrbos_state_determinations())


def reset_state_determinations() -> None:
    """Resets the state-determination counter and the element timer."""
    library().lib.lrbos_reset_state_determinations()


def set_timing(on: bool) -> None:
    """Measure the time spent in liblrb by our elements (update, tangent, force); read it
    with :func:`element_seconds`, reset it with :func:`reset_state_determinations`."""
    library().lib.lrbos_set_timing(1 if on else 0)


def element_seconds() -> float:
    """Seconds spent in liblrb by our elements since the last reset (timing on only)."""
    return float(library().lib.lrbos_element_seconds())


def set_warnings(on: bool) -> None:
    """Print a warning on stderr when a state determination fails (default on)."""
    library().lib.lrbos_set_warnings(1 if on else 0)
