"""Problems of other libraries as ``minimize`` takes them: a pymoo
``Problem``, a pygmo ``problem`` or user-defined problem, or the
formation problem. Each becomes a vectorised function returning
``(F, G, H)`` with its bounds and constraint counts."""

from __future__ import annotations

from typing import Any, Callable, NamedTuple, Optional

import numpy as np


class Adapted(NamedTuple):
    fun: Callable[..., Any]
    bounds: np.ndarray
    vectorized: bool
    n_ieq_constr: int
    n_eq_constr: int


def _one_objective(n: int, what: str) -> None:
    if n != 1:
        raise ValueError(f"the {what} has {n} objectives; hpsoga.minimize minimises one")


def _box(lower: Any, upper: Any, what: str) -> np.ndarray:
    if lower is None or upper is None:
        raise ValueError(f"the {what} has no bounds (xl or xu is None); hpsoga searches a box")
    lo = np.asarray(lower, dtype=np.float64).ravel()
    hi = np.asarray(upper, dtype=np.float64).ravel()
    if lo.shape != hi.shape:
        raise ValueError(f"the {what}'s lower bounds have {lo.size} values and its upper bounds {hi.size}")
    return np.stack([lo, hi], axis=1)


def is_pymoo(problem: Any) -> bool:
    return all(hasattr(problem, a) for a in ("n_var", "xl", "xu", "n_obj", "evaluate"))


def is_pygmo(problem: Any) -> bool:
    return hasattr(problem, "fitness") and hasattr(problem, "get_bounds")


def pymoo(problem: Any) -> Adapted:
    """A pymoo ``Problem``: ``evaluate(X)`` on whole batches, its ``G <= 0``
    and ``H = 0`` as they are."""
    _one_objective(int(problem.n_obj), "pymoo problem")
    bounds = _box(problem.xl, problem.xu, "pymoo problem")
    if bounds.shape[0] != int(problem.n_var):
        raise ValueError(f"the pymoo problem has n_var = {problem.n_var} but {bounds.shape[0]} bounds")
    m = int(getattr(problem, "n_ieq_constr", 0) or 0)
    p = int(getattr(problem, "n_eq_constr", 0) or 0)

    def fun(X: np.ndarray):
        F, G, H = problem.evaluate(X, return_values_of=["F", "G", "H"])
        F = np.asarray(F, dtype=np.float64).reshape(len(X))
        G = np.asarray(G, dtype=np.float64).reshape(len(X), m) if m else None
        H = np.asarray(H, dtype=np.float64).reshape(len(X), p) if p else None
        return F, G, H

    return Adapted(fun, bounds, True, m, p)


def pygmo(problem: Any) -> Adapted:
    """A ``pygmo.problem`` or a user-defined problem: the fitness vector is
    the objective, then ``nec`` equalities ``= 0``, then ``nic``
    inequalities ``<= 0`` (pygmo's layout); ``batch_fitness`` takes whole
    batches where the problem has it."""
    nobj = int(problem.get_nobj()) if hasattr(problem, "get_nobj") else 1
    _one_objective(nobj, "pygmo problem")
    nix = int(problem.get_nix()) if hasattr(problem, "get_nix") else 0
    if nix:
        raise ValueError(f"the pygmo problem has {nix} integer variables; hpsoga searches real ones")
    nec = int(problem.get_nec()) if hasattr(problem, "get_nec") else 0
    nic = int(problem.get_nic()) if hasattr(problem, "get_nic") else 0
    lower, upper = problem.get_bounds()
    bounds = _box(lower, upper, "pygmo problem")
    width = 1 + nec + nic
    if hasattr(problem, "has_batch_fitness"):
        batch = problem.batch_fitness if problem.has_batch_fitness() else None
    else:
        batch = getattr(problem, "batch_fitness", None)

    def split(fv: np.ndarray):
        F = fv[:, 0]
        H = fv[:, 1 : 1 + nec] if nec else None
        G = fv[:, 1 + nec :] if nic else None
        return F, G, H

    if batch is not None:

        def fun(X: np.ndarray):
            fv = np.asarray(batch(X.ravel()), dtype=np.float64)
            if fv.size != len(X) * width:
                raise ValueError(f"batch_fitness returned {fv.size} values; expected {len(X)} x {width}")
            return split(fv.reshape(len(X), width))

        return Adapted(fun, bounds, True, nic, nec)

    def one(x: np.ndarray):
        fv = np.asarray(problem.fitness(x), dtype=np.float64)
        if fv.size != width:
            raise ValueError(f"fitness returned {fv.size} values; expected {width} (1 + nec + nic)")
        F, G, H = split(fv.reshape(1, width))
        return F[0], None if G is None else G[0], None if H is None else H[0]

    return Adapted(one, bounds, False, nic, nec)


def adapt(problem: Any) -> Optional[Adapted]:
    """The adapted problem, or ``None`` for a plain function."""
    own = getattr(problem, "_as_hpsoga", None)
    if own is not None:
        return own()
    if is_pymoo(problem):
        return pymoo(problem)
    if is_pygmo(problem):
        return pygmo(problem)
    return None
