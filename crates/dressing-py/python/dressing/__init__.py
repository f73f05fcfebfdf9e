"""dressing: the matrix dressing chain, the spinning top in a quadratic potential, and the
spectra of their Schrödinger operators (V. E. Adler and A. P. Veselov, arXiv:2504.16701), from
Python, on the same library as the ``dressing`` command line.

A problem is what a problem file holds (TOML: one system table ``[chain]``, ``[top]``,
``[satellite]``, ``[potential]`` or ``[named]``, and optionally ``[integrate]``)::

    import dressing
    p = dressing.load("examples/top-3d.toml")          # or Problem.from_toml / from_dict
    run = p.simulate(x_end=10.0)                        # run.x (n,), run.states (n, k)
    run.invariants["H"]                                 # NumPy array along the run
    s = dressing.Problem.from_dict({"potential": {"name": "pseudo-mathieu", "A": 3}})
    s.spectrum(-3, 30).bands                            # [(lo, hi, multiplicity), ...]
    s.spectrum_at([4.75, 1e6]).multiplicity            # array([4, 4])

Problems and results pickle, so :func:`sweep` maps a function over many problems with any
``concurrent.futures.Executor``, a Dask ``Client.get_executor()`` included.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from . import _dressing
from ._dressing import DressingError, InputError

__version__ = _dressing.__version__

__all__ = [
    "Problem",
    "Simulation",
    "Spectrum",
    "Points",
    "Levels",
    "InputError",
    "DressingError",
    "load",
    "potential",
    "sweep",
    "claims",
]


# --------------------------------------------------------------------------------------------
# TOML text from Python values
# --------------------------------------------------------------------------------------------

def _scalar(v: Any, where: str) -> str:
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        x = float(v)
        if not math.isfinite(x):
            raise InputError(f"field `{where}`: {x} is not a finite number")
        return repr(x)
    if isinstance(v, (complex, np.complexfloating)):
        z = complex(v)
        if not (math.isfinite(z.real) and math.isfinite(z.imag)):
            raise InputError(f"field `{where}`: {z} is not a finite number")
        if z.imag == 0.0:
            return repr(z.real)
        sign = "+" if z.imag >= 0 else "-"
        return json.dumps(f"{z.real!r}{sign}{abs(z.imag)!r}i")
    if isinstance(v, str):
        return json.dumps(v)
    raise InputError(f"field `{where}`: cannot write a {type(v).__name__} into a problem")


def _value(v: Any, where: str) -> str:
    if isinstance(v, np.ndarray):
        v = v.tolist()
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x, f"{where}[{k + 1}]") for k, x in enumerate(v)) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_key(k)} = {_value(x, f'{where}.{k}')}" for k, x in v.items()) + " }"
    return _scalar(v, where)


def _key(k: str) -> str:
    if k and all(c.isalnum() or c in "_-" for c in k):
        return k
    return json.dumps(k)


def _table(name: str, t: Dict[str, Any], out: List[str]) -> None:
    plain = {k: v for k, v in t.items() if not isinstance(v, dict)}
    sub = {k: v for k, v in t.items() if isinstance(v, dict)}
    out.append(f"[{name}]")
    for k, v in plain.items():
        out.append(f"{_key(k)} = {_value(v, f'{name}.{k}')}")
    out.append("")
    for k, v in sub.items():
        _table(f"{name}.{_key(k)}", v, out)


def _toml(d: Dict[str, Any]) -> str:
    out: List[str] = []
    for k, v in d.items():
        if not isinstance(v, dict):
            out.append(f"{_key(k)} = {_value(v, k)}")
    out.append("")
    for k, v in d.items():
        if isinstance(v, dict):
            _table(_key(k), v, out)
    return "\n".join(out) + "\n"


# --------------------------------------------------------------------------------------------
# Results
# --------------------------------------------------------------------------------------------

@dataclass
class Simulation:
    """A run of a problem: the states and invariants at the output points.

    ``x`` (n,), ``states`` (n, k) with ``coordinate_names`` (k), ``invariants`` (name → array
    (n,), complex for complex systems), ``max_drift`` (largest relative change of each
    invariant), ``max_rel_drift`` (the largest of them), ``stop`` (why the run ended early,
    or None: what was computed is kept), ``poles`` ((x, order) of the poles crossed)."""

    x: np.ndarray
    states: np.ndarray
    coordinate_names: List[str]
    invariants: Dict[str, np.ndarray]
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
    """The band structure on a window: ``bands`` [(lo, hi, multiplicity)], ``edges``
    [(lambda, kind)] with ``edge_details`` [(lambda, kind, below, above, error)],
    ``closed_gaps`` [(lambda, kind, multiplicity, width)], the ``resolution`` (gaps narrower
    than it are reported closed), the ``certificate`` (what the result rests on), and arrays
    ``edge_lambdas`` and ``band_array`` (rows lo, hi, multiplicity)."""

    bands: List[Tuple[float, float, int]]
    edges: List[Tuple[float, str]]
    edge_details: List[Tuple[float, str, int, int, float]]
    closed_gaps: List[Tuple[float, str, int, float]]
    route: str
    potential: Optional[str]
    period: Optional[float]
    resolution: Optional[float] = None
    certificate: Optional[Dict[str, Any]] = None
    max_edge_difference: Optional[float] = None

    @property
    def edge_lambdas(self) -> np.ndarray:
        return np.array([e[0] for e in self.edges], dtype=float)

    @property
    def band_array(self) -> np.ndarray:
        return np.array(self.bands, dtype=float).reshape(-1, 3)


@dataclass
class Points:
    """Floquet data at points: ``lambdas`` (n,), ``multiplicity`` (n,) int, ``multipliers``
    (n, 2d) complex, ``at_edge_within_error`` (n,) bool, ``certified`` (False for a complex
    potential: the count of |τ| = 1 is not certified there)."""

    lambdas: np.ndarray
    multiplicity: np.ndarray
    multipliers: Optional[np.ndarray]
    at_edge_within_error: Optional[np.ndarray]
    certified: bool
    route: str


@dataclass
class Levels:
    """Discrete levels: ``lambdas`` (n,), ``multiplicity`` (n,) int, ``errors`` (n,)."""

    lambdas: np.ndarray
    multiplicity: np.ndarray
    errors: np.ndarray
    method: str


# --------------------------------------------------------------------------------------------
# Problems
# --------------------------------------------------------------------------------------------

class Problem:
    """A problem of ``dressing``: a system with its initial data, or a potential.

    Build it with :func:`load`, :meth:`from_toml` or :meth:`from_dict` (or :func:`potential`);
    the text is checked at once (a mistake raises :class:`InputError` naming the field)."""

    __slots__ = ("toml", "kind", "dimension", "title")

    def __init__(self, toml: str):
        self.toml = toml
        self.kind, self.dimension, self.title = _dressing.describe(toml)

    @classmethod
    def from_toml(cls, text: str) -> "Problem":
        """A problem from the text of a problem file."""
        return cls(text)

    @classmethod
    def from_dict(cls, d: Dict[str, Any]) -> "Problem":
        """A problem from a dictionary shaped like a problem file, e.g.
        ``{"top": {"J": [1, 2, 3], "Omega": ..., "P": ...}, "integrate": {"x_end": 5}}``;
        matrices may be nested lists or NumPy arrays, complex entries Python complex numbers."""
        if not isinstance(d, dict):
            raise InputError("a problem is a dictionary of tables")
        return cls(_toml(d))

    def __reduce__(self):
        return (Problem, (self.toml,))

    def __repr__(self) -> str:
        t = f" {self.title!r}" if self.title else ""
        return f"<dressing.Problem{t}: {self.kind}, d = {self.dimension}>"

    def simulate(
        self,
        x_end: Optional[float] = None,
        *,
        x_start: Optional[float] = None,
        method: Optional[str] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        step: Optional[float] = None,
        dx: Optional[float] = None,
        past_poles: Optional[bool] = None,
        max_steps: Optional[int] = None,
    ) -> Simulation:
        """Integrate (chains, tops, satellites); settings left out come from the problem's
        ``[integrate]`` table, then the defaults (dop853, rtol 1e-12, x from 0 to 10, at most
        8e6/d**3 steps between 1e4 and 1e6: a few seconds of work)."""
        d = _dressing.simulate(
            self.toml, x_start, x_end, method, rtol, atol, step, dx, past_poles, max_steps
        )
        names = list(d["invariants"].keys())
        return Simulation(
            x=d["x"],
            states=d["states"],
            coordinate_names=d["coordinate_names"],
            invariants=d["invariants"],
            max_drift={n: float(v) for n, v in zip(names, d["max_drift"])},
            max_rel_drift=d["max_rel_drift"],
            system=d["system"],
            dimension=d["dimension"],
            method=d["method"],
            complex=d["complex"],
            stop=d["stop"],
            poles=list(d["poles"]),
        )

    def spectrum(self, lo: float, hi: float, *, method: Optional[str] = None,
                 check: bool = False) -> Spectrum:
        """The band structure of L = −D² + U on [lo, hi] (U the potential, or that of the
        solution); ``method`` "floquet" or "algebraic" (tops), ``check`` compares both."""
        d = _dressing.spectrum(self.toml, float(lo), float(hi), method, bool(check))
        return Spectrum(
            bands=[(float(a), float(b), int(m)) for a, b, m in d["bands"]],
            edges=[(float(e[0]), e[1]) for e in d["edges"]],
            edge_details=[tuple(e) for e in d["edges"]],
            closed_gaps=[tuple(g) for g in d["closed_gaps"]],
            route=d["route"],
            potential=d.get("potential"),
            period=d.get("period"),
            resolution=d.get("resolution"),
            certificate=d.get("certificate"),
            max_edge_difference=d.get("max_edge_difference"),
        )

    def spectrum_at(self, lambdas: Iterable[float], *, method: Optional[str] = None) -> Points:
        """Floquet multipliers and multiplicities at the points (an array or a list)."""
        ls = np.asarray(lambdas, dtype=float).ravel()
        d = _dressing.spectrum_at(self.toml, ls.tolist(), method)
        return Points(
            lambdas=d["lambdas"],
            multiplicity=d["multiplicity"],
            multipliers=d.get("multipliers"),
            at_edge_within_error=d.get("at_edge_within_error"),
            certified=d["certified"],
            route=d["route"],
        )

    def eigen(self, count: int = 10) -> Levels:
        """The lowest ``count`` discrete levels of a confining potential."""
        d = _dressing.eigen(self.toml, int(count))
        return Levels(d["lambdas"], d["multiplicity"], d["errors"], d["method"])


def load(path: "os.PathLike[str] | str") -> Problem:
    """Read a problem file."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise InputError(f"in {path}: cannot read the problem file: {e}") from None
    try:
        return Problem(text)
    except InputError as e:
        raise InputError(f"in {path}, {e}") from None


def potential(
    U: "Callable[[float], Any] | np.ndarray",
    period: float,
    *,
    samples: int = 2048,
    title: Optional[str] = None,
) -> Problem:
    """A periodic potential given in Python: ``U`` is a function of x returning a d×d matrix
    (real or complex), sampled at ``samples`` equal steps over one period, or an array of
    such samples of shape (n, d, d) (or (n,) for d = 1) over one period starting at x = 0.
    Between samples it is interpolated on 8 points (error of order step⁸ for smooth U); the
    table must close up over the period, as a periodic potential does."""
    period = float(period)
    if not (math.isfinite(period) and period > 0):
        raise InputError(f"period: must be a positive finite number, found {period}")
    if callable(U):
        if samples < 8:
            raise InputError("samples: at least 8 are needed")
        xs = period * np.arange(samples) / samples
        data = np.array([np.asarray(U(x)) for x in xs])
    else:
        data = np.asarray(U)
    if data.ndim == 1:
        data = data.reshape(-1, 1, 1)
    if data.ndim != 3 or data.shape[1] != data.shape[2]:
        raise InputError(f"U: expected samples of square matrices, shape (n, d, d), found {data.shape}")
    n = data.shape[0]
    if n < 8:
        raise InputError(f"U: at least 8 samples over the period are needed, found {n}")
    d: Dict[str, Any] = {}
    if title:
        d["title"] = title
    d["potential"] = {"table": {"x_start": 0.0, "step": period / n, "periodic": True, "U": data}}
    return Problem(_toml(d))


def claims() -> List[Dict[str, Any]]:
    """The paper's checkable claims, recomputed (as ``dressing reproduce`` reports them)."""
    return list(_dressing.claims())


def _call(args):
    func, problem = args
    return func(problem)


def sweep(problems: Iterable[Problem], func: Callable[[Problem], Any],
          executor: Any = None) -> List[Any]:
    """``[func(p) for p in problems]``, in parallel with any ``concurrent.futures.Executor``
    (a ``ProcessPoolExecutor``, or a Dask ``distributed.Client(...).get_executor()``: problems
    and results pickle). Without an executor it runs here, one after the other. The results
    keep the order of ``problems``."""
    problems = list(problems)
    if executor is None:
        return [func(p) for p in problems]
    return list(executor.map(_call, [(func, p) for p in problems]))
