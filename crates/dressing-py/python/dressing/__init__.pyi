"""Type stubs of the dressing package."""
import os
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import Any, Callable, Dict, Iterable, List, Optional, Tuple, TypeVar, Union

import numpy as np
import numpy.typing as npt

__version__: str

class InputError(ValueError):
    """A mistake in the input: a problem, a field or an option that cannot be used."""

class DressingError(RuntimeError):
    """A computation that could not be carried out (the message says why)."""

@dataclass
class Simulation:
    x: npt.NDArray[np.float64]
    states: npt.NDArray[np.float64]
    coordinate_names: List[str]
    invariants: Dict[str, npt.NDArray[Any]]
    max_drift: Dict[str, float]
    max_rel_drift: float
    system: str
    dimension: int
    method: str
    complex: bool
    stop: Optional[str]
    poles: List[Tuple[float, float]]

@dataclass
class Spectrum:
    bands: List[Tuple[float, float, int]]
    edges: List[Tuple[float, str]]
    edge_details: List[Tuple[float, str, int, int, float]]
    closed_gaps: List[Tuple[float, str, int, float]]
    route: str
    potential: Optional[str]
    period: Optional[float]
    resolution: Optional[float]
    certificate: Optional[Dict[str, Any]]
    max_edge_difference: Optional[float]
    @property
    def edge_lambdas(self) -> npt.NDArray[np.float64]: ...
    @property
    def band_array(self) -> npt.NDArray[np.float64]: ...

@dataclass
class Points:
    lambdas: npt.NDArray[np.float64]
    multiplicity: npt.NDArray[np.int64]
    multipliers: Optional[npt.NDArray[np.complex128]]
    at_edge_within_error: Optional[npt.NDArray[np.bool_]]
    certified: bool
    route: str

@dataclass
class Levels:
    lambdas: npt.NDArray[np.float64]
    multiplicity: npt.NDArray[np.int64]
    errors: npt.NDArray[np.float64]
    method: str

class Problem:
    toml: str
    kind: str
    dimension: int
    title: Optional[str]
    def __init__(self, toml: str) -> None: ...
    @classmethod
    def from_toml(cls, text: str) -> "Problem": ...
    @classmethod
    def from_dict(cls, d: Dict[str, Any]) -> "Problem": ...
    def simulate(
        self,
        x_end: Optional[float] = ...,
        *,
        x_start: Optional[float] = ...,
        method: Optional[str] = ...,
        rtol: Optional[float] = ...,
        atol: Optional[float] = ...,
        step: Optional[float] = ...,
        dx: Optional[float] = ...,
        past_poles: Optional[bool] = ...,
        max_steps: Optional[int] = ...,
    ) -> Simulation: ...
    def spectrum(self, lo: float, hi: float, *, method: Optional[str] = ..., check: bool = ...) -> Spectrum: ...
    def spectrum_at(self, lambdas: Iterable[float], *, method: Optional[str] = ...) -> Points: ...
    def eigen(self, count: int = ...) -> Levels: ...

def load(path: Union[str, "os.PathLike[str]"]) -> Problem: ...
def potential(
    U: Union[Callable[[float], Any], npt.ArrayLike],
    period: float,
    *,
    samples: int = ...,
    title: Optional[str] = ...,
) -> Problem: ...
def claims() -> List[Dict[str, Any]]: ...
T = TypeVar("T")
def sweep(problems: Iterable[Problem], func: Callable[[Problem], T], executor: Optional[Executor] = ...) -> List[T]: ...
