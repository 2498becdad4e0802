"""One run description for ``minimize`` and ``Run``, and the result."""

from __future__ import annotations

import json
import math
import numbers
from dataclasses import dataclass, field
from typing import Any, Dict, Optional, Union

import numpy as np

from ._engines import Engine

EngineLike = Union[str, Engine]

# Evaluations per variable when no limit is given.
DEFAULT_EVALUATIONS_PER_VARIABLE = 10_000


@dataclass(frozen=True)
class Result:
    """The outcome of a run.

    ``x`` is the best point, ``f`` its objective and ``violation`` its total
    constraint violation (0 when ``feasible``). ``history`` holds, after the
    initial population and after each iteration, the evaluations used and
    the best ``f`` and ``violation`` so far (the convergence curve).
    ``stop_reason`` is one of ``max_evaluations``, ``max_iterations``,
    ``target_reached``, ``stalled``, ``callback`` (the callback asked),
    ``local_converged`` (the local stage ended with budget left),
    ``interrupted`` (Ctrl-C) or ``running`` (a run still going).
    """

    x: np.ndarray
    f: float
    violation: float
    feasible: bool
    evaluations: int
    iterations: int
    invalid_evaluations: int
    stop_reason: str
    engine: str
    elapsed_s: float
    history: Dict[str, np.ndarray] = field(repr=False)
    local: Optional[Dict[str, Any]] = field(default=None, repr=False)

    @classmethod
    def _from_native(cls, d: Dict[str, Any]) -> "Result":
        return cls(**d)

    def __str__(self) -> str:
        state = "feasible" if self.feasible else f"INFEASIBLE (violation {self.violation:.3e})"
        return f"{state}: f = {self.f:.6g} after {self.evaluations} evaluations ({self.stop_reason})"


def _bounds(bounds: Any) -> np.ndarray:
    try:
        b = np.asarray(bounds, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ValueError(f"bounds must be (lower, upper) pairs of numbers: {e}") from None
    if b.ndim != 2 or b.shape[1] != 2 or b.shape[0] == 0:
        raise ValueError(
            f"bounds has shape {b.shape}; expected (D, 2): one (lower, upper) pair per variable"
        )
    bad = np.argwhere(~np.isfinite(b))
    if bad.size:
        i, j = bad[0]
        raise ValueError(f"bounds[{i}, {j}] = {b[i, j]} is not finite")
    return b


def _whole(value: Any, what: str, least: int = 0) -> Optional[int]:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{what} must be a whole number, not {value!r}")
    if not least <= int(value) < 2**64:
        raise ValueError(f"{what} = {value} must be at least {least}")
    return int(value)


def _engine(engine: EngineLike) -> Engine:
    if isinstance(engine, Engine):
        return engine
    if isinstance(engine, str):
        return Engine(engine)
    raise ValueError(f"engine must be an engine's name or an Engine, not {engine!r}")


def spec(
    bounds: Any,
    engine: EngineLike,
    *,
    seed: Any,
    max_evaluations: Any,
    max_iterations: Any,
    target: Any,
    stall_iterations: Any,
    ranking: str,
    n_ieq_constr: Any,
    n_eq_constr: Any,
    equality_tolerance: Any,
    local: Any = None,
    initial_population: Any = None,
) -> str:
    """The run description the native module reads, checked."""
    b = _bounds(bounds)
    e = _engine(engine)
    seed = _whole(seed, "seed")
    if seed is None:
        raise ValueError("seed must be a whole number, not None")
    limits = {
        "max_evaluations": _whole(max_evaluations, "max_evaluations", 1),
        "max_iterations": _whole(max_iterations, "max_iterations"),
        "stall_iterations": _whole(stall_iterations, "stall_iterations", 1),
    }
    if target is not None:
        target = float(target)
        if math.isnan(target):
            raise ValueError("target is NaN")
    if all(v is None for v in limits.values()) and target is None:
        limits["max_evaluations"] = DEFAULT_EVALUATIONS_PER_VARIABLE * b.shape[0]
    tol = float(equality_tolerance)
    if not (math.isfinite(tol) and tol >= 0):
        raise ValueError(f"equality_tolerance = {equality_tolerance!r} must be finite and >= 0")
    if local is False:
        local = None
    if local is not None and local is not True and not isinstance(local, dict):
        raise ValueError(f"local must be True, None or a dict of LocalSearch settings, not {local!r}")
    initial = None
    if initial_population is not None:
        try:
            P = np.asarray(initial_population, dtype=np.float64)
        except (TypeError, ValueError) as err:
            raise ValueError(f"initial_population must be an array of numbers: {err}") from None
        if P.ndim != 2 or P.shape[1] != b.shape[0]:
            raise ValueError(f"initial_population has shape {P.shape}; expected (N, {b.shape[0]})")
        bad = np.argwhere(~np.isfinite(P))
        if bad.size:
            i, j = bad[0]
            raise ValueError(f"initial_population[{i}, {j}] = {P[i, j]} is not finite")
        initial = P.ravel().tolist()
    record = {
        "engine": e.name,
        "settings": e.overrides,
        "lower": b[:, 0].tolist(),
        "upper": b[:, 1].tolist(),
        "seed": seed,
        **limits,
        "target": target,
        "ranking": str(ranking),
        "n_ieq": _whole(n_ieq_constr, "n_ieq_constr") or 0,
        "n_eq": _whole(n_eq_constr, "n_eq_constr") or 0,
        "equality_tolerance": tol,
        "local": local,
        "initial": initial,
    }
    try:
        return json.dumps(record, allow_nan=False)
    except (TypeError, ValueError) as err:
        raise ValueError(f"settings must be numbers, strings, lists or dicts: {err}") from None
