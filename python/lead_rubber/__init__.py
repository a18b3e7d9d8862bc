"""The mechanistic lead-rubber bearing element from Python (Rust core, PyO3).

Parameters (``Params``), the basic 2-D and 3-D elements (``Element2d``,
``Element3d``), the stateless kernel (``integrate`` and the record layout), whole
histories in one Rust call (``run``, the columns of ``lrb run``) and the tangent check
(``check_tangent``). Units are those of the parameter file (kN, mm, s by default).
Every failure is a typed exception naming the field: ``ParamError``, ``InputError``,
``StepError``. See ``docs/python.md``.
"""

import json
import os

import numpy as np

from . import _native
from ._native import (
    COLUMNS,
    Element,
    InputError,
    ParamError,
    Params,
    StepError,
    presets,
)

__all__ = [
    "COLUMNS",
    "Element",
    "Element2d",
    "Element3d",
    "InputError",
    "ParamError",
    "Params",
    "StepError",
    "check_tangent",
    "initial_record",
    "integrate",
    "load_params",
    "presets",
    "record_names",
    "record_offset",
    "run",
]


def _vector(field, x):
    """``x`` as a contiguous 1-D float64 array, or ``InputError`` naming ``field``."""
    try:
        a = np.ascontiguousarray(x, dtype=np.float64)
    except (TypeError, ValueError) as e:
        err = InputError(f"{field} is not an array of numbers: {e}")
        err.field = field
        raise err from None
    if a.ndim != 1:
        err = InputError(f"{field} must be 1-D, got shape {a.shape}")
        err.field = field
        raise err
    return a


def load_params(source):
    """Parameters from a preset name, a ``.toml``/``.json`` file path, TOML or JSON
    text, a dict (the file's schema) or a ``Params`` (returned as is)."""
    if isinstance(source, Params):
        return source
    if isinstance(source, dict):
        return Params.from_json(json.dumps(source))
    if isinstance(source, os.PathLike) or (
        isinstance(source, str) and "\n" not in source and os.path.isfile(source)
    ):
        path = os.fspath(source)
        with open(path, encoding="utf-8") as f:
            text = f.read()
        if path.lower().endswith(".json"):
            return Params.from_json(text)
        return Params.from_toml(text)
    if isinstance(source, str):
        if source.lower().endswith((".toml", ".json")) and "\n" not in source:
            raise FileNotFoundError(f"no parameter file `{source}`")
        if source in presets():
            return Params.preset(source)
        if source.lstrip().startswith("{"):
            return Params.from_json(source)
        if "=" in source or "[" in source:
            return Params.from_toml(source)
        return Params.preset(source)
    raise TypeError(
        f"parameters must be a Params, a preset name, a path, text or a dict, "
        f"not {type(source).__name__}"
    )


class Element2d(Element):
    """The basic 2-D element: inputs ``u`` (lateral, mm) and ``w`` (shortening, mm)."""

    def __new__(cls, params):
        return super().__new__(cls, load_params(params), 2)

    def trial(self, input):
        return super().trial(_vector("input", input))

    def trial_axial_load(self, input, P):
        return super().trial_axial_load(_vector("input", input), P)

    def restart(self, record):
        return super().restart(_vector("record", record))


class Element3d(Element2d):
    """The basic 3-D element: inputs ``uy``, ``uz`` (lateral, mm) and ``w``."""

    def __new__(cls, params):
        return Element.__new__(cls, load_params(params), 3)


def check_tangent(params, samples=200, seed=1, spatial=False):
    """Compares the consistent tangent with central finite differences at ``samples``
    random states (as ``lrb check-tangent``; ``spatial``: the 3-D bearing). Returns a
    dict: ``worst`` relative error, ``checked``, ``skipped_near_kink``, ``dropped``."""
    return _native.check_tangent(load_params(params), samples, seed, spatial)


def initial_record(params, dim=2):
    """The virgin bearing record of a ``dim``-D bearing (the kernel's first state0)."""
    return _native.initial_record(load_params(params), dim)


def record_names(params, dim=2):
    """Names of the bearing record entries (``u``, ``w``, ``z``, ..., ``eps_max[k]``)."""
    return _native.record_names(load_params(params), dim)


def record_offset(params, name, dim=2):
    """Offset of the record entry ``name``; ``InputError`` when there is none."""
    return _native.record_offset(load_params(params), name, dim)


def integrate(params, record, input, dt=0.0):
    """The stateless kernel: the trial ``input`` (``[u, w]`` or ``[uy, uz, w]``) over
    ``dt`` seconds from the committed ``record`` (``initial_record(params, dim)`` for a
    virgin bearing). Returns a dict: ``record`` (the trial's), ``force``, ``tangent``,
    ``iterations``, ``limit_states``."""
    return _native.integrate(
        load_params(params), _vector("record", record), _vector("input", input), dt
    )


def run(params, u, w=None, P=None, t=None, frame=None):
    """Drives one basic 2-D element through a whole history in Rust (one call, the
    GIL released), committing after every row: lateral ``u`` (mm) with shortening ``w``
    (mm) or axial compression ``P`` (kN, held by Newton on ``w``), optional time ``t``
    (s, from 0, not decreasing). Returns the columns of ``lrb run`` (``COLUMNS``) as a
    dict of arrays, or a pandas DataFrame when pandas is installed (``frame=False``
    forces the dict). A row that does not converge raises ``StepError`` with ``row``."""
    if (w is None) == (P is None):
        field = "w" if w is None else "P"
        err = InputError("give exactly one of w (shortening) or P (axial compression)")
        err.field = field
        raise err
    force = P is not None
    axial = _vector("P" if force else "w", P if force else w)
    tt = None if t is None else _vector("t", t)
    names, cols = _native.run_history(
        load_params(params), _vector("u", u), axial, force, tt
    )
    out = dict(zip(names, cols))
    for c in ("iterations", "past_critical", "substeps", "outer_iterations"):
        out[c] = out[c].astype(np.int64)
    if frame is None or frame:
        try:
            import pandas
        except ImportError:
            if frame:
                raise
            return out
        return pandas.DataFrame(out)
    return out
