"""Type stubs of `lead_rubber` (docs/python.md)."""

import os
from typing import Any, Optional, Union

import numpy as np
import numpy.typing as npt

from ._native import COLUMNS as COLUMNS
from ._native import Element as Element
from ._native import InputError as InputError
from ._native import ParamError as ParamError
from ._native import Params as Params
from ._native import StepError as StepError
from ._native import presets as presets

ParamsLike = Union[Params, str, os.PathLike[str], dict[str, Any]]

def load_params(source: ParamsLike) -> Params: ...

class Element2d(Element):
    def __new__(cls, params: ParamsLike) -> Element2d: ...

class Element3d(Element2d):
    def __new__(cls, params: ParamsLike) -> Element3d: ...

def check_tangent(
    params: ParamsLike, samples: int = 200, seed: int = 1, spatial: bool = False
) -> dict[str, float]: ...
def initial_record(params: ParamsLike, dim: int = 2) -> npt.NDArray[np.float64]: ...
def record_names(params: ParamsLike, dim: int = 2) -> list[str]: ...
def record_offset(params: ParamsLike, name: str, dim: int = 2) -> int: ...
def integrate(
    params: ParamsLike, record: npt.ArrayLike, input: npt.ArrayLike, dt: float = 0.0
) -> dict[str, Any]: ...
def run(
    params: ParamsLike,
    u: npt.ArrayLike,
    w: Optional[npt.ArrayLike] = None,
    P: Optional[npt.ArrayLike] = None,
    t: Optional[npt.ArrayLike] = None,
    frame: Optional[bool] = None,
) -> Any: ...
