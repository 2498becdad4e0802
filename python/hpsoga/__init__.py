"""Particle swarm, genetic, hybrid PSO-GA, differential evolution (jDE,
L-SHADE, jSO) and CMA-ES optimisers, written in Rust, with one constraint
interface: inequality constraints ``G <= 0`` and equality constraints
``H = 0``, pymoo's convention.

>>> import hpsoga
>>> r = hpsoga.minimize(lambda x: (x ** 2).sum(), [(-5, 5)] * 3, seed=1, max_evaluations=5000)
>>> r.f < 1e-6
True

The same seed gives the same result, bit for bit. ``Run`` drives a run by
hand (ask, tell, checkpoint, resume); ``hpsoga.formation`` holds the
multi-UAV formation-reconfiguration problem.
"""

from __future__ import annotations

from typing import Any, Callable, Optional

import numpy as np

from . import _hpsoga
from ._engines import Cmaes, De, Engine, Ga, Hpsoga, Jso, Lshade, Pso
from ._adapt import adapt as _adapt
from ._run import EngineLike, Result, spec as _spec

__version__ = _hpsoga.__version__

__all__ = [
    "Cmaes",
    "De",
    "Engine",
    "Ga",
    "Hpsoga",
    "Jso",
    "Lshade",
    "Pso",
    "Result",
    "Run",
    "minimize",
]


def minimize(
    fun: Any,
    bounds: Any = None,
    engine: EngineLike = "hpsoga",
    *,
    seed: int = 0,
    max_evaluations: Optional[int] = None,
    max_iterations: Optional[int] = None,
    target: Optional[float] = None,
    stall_iterations: Optional[int] = None,
    n_ieq_constr: int = 0,
    n_eq_constr: int = 0,
    vectorized: bool = False,
    ranking: str = "feasibility",
    equality_tolerance: float = 1e-4,
    local: Any = None,
    callback: Optional[Callable[[dict], Any]] = None,
    initial_population: Any = None,
) -> Result:
    """Minimises ``fun`` inside ``bounds``.

    ``fun(x)`` takes one point (a 1-D array) and returns its objective, or
    ``(f, g)`` or ``(f, g, h)`` with ``n_ieq_constr`` values ``g <= 0`` and
    ``n_eq_constr`` values ``h = 0``. With ``vectorized=True`` it takes an
    ``N x D`` array and returns ``F`` of ``N`` values, or ``(F, G)`` or
    ``(F, G, H)`` with one row per point. The engine runs with the
    interpreter released and takes it back only to call ``fun``.

    ``bounds`` is one ``(lower, upper)`` pair per variable. ``engine`` is
    an engine's name (``"pso"``, ``"ga"``, ``"hpsoga"``, ``"de"``,
    ``"lshade"``, ``"jso"``, ``"cmaes"``) or an engine with its settings
    (``hpsoga.Pso(population=30)``). The run stops at the first limit
    reached; with none given, after ``10_000 * D`` evaluations.

    ``ranking`` compares points: ``"feasibility"`` (Deb's rules: a
    feasible point always wins), ``"epsilon"`` (the epsilon-constrained
    method) or ``"penalty"`` (objective plus violation). The violation is
    the sum of the positive parts of ``g`` and of ``|h|`` beyond
    ``equality_tolerance``.

    ``local=True`` (or a dict of its settings, such as
    ``{"budget_share": 0.4}``) hands the end of the budget to a
    constraint-aware local solver (SLSQP) from the engine's best points.

    ``callback(progress)`` is called after each iteration with a dict
    (``iteration``, ``evaluations``, ``f``, ``violation``, ``feasible``,
    ``x``); a true return value ends the run. Ctrl-C ends it too, keeping
    the best point so far (``stop_reason == "interrupted"``). An exception
    raised by ``fun`` or ``callback`` ends the run and is raised again.

    ``fun`` may also be a problem of another library, whose bounds and
    constraints it then brings (leave ``bounds``, ``vectorized`` and the
    constraint counts out): a pymoo ``Problem`` (evaluated a batch at a
    time), a pygmo ``problem`` or user-defined problem (``fitness``,
    ``get_bounds``, ``get_nec``, ``get_nic``, and ``batch_fitness`` where
    it has it), or an ``hpsoga.formation.FormationProblem``.

    ``initial_population`` (``N x D``) starts the engine from these points
    (a warm start); the engine draws the rest of its population uniformly.
    """
    adapted = _adapt(fun)
    if adapted is not None:
        if bounds is not None:
            raise ValueError("bounds come from the problem: leave them out")
        if n_ieq_constr or n_eq_constr:
            raise ValueError("the constraint counts come from the problem: leave them out")
        fun, bounds, vectorized, n_ieq_constr, n_eq_constr = adapted
    if not callable(fun):
        raise ValueError(f"fun must be callable, not {fun!r}")
    if bounds is None:
        raise ValueError("bounds are needed: one (lower, upper) pair per variable")
    if callback is not None and not callable(callback):
        raise ValueError(f"callback must be callable, not {callback!r}")
    description = _spec(
        bounds,
        engine,
        seed=seed,
        max_evaluations=max_evaluations,
        max_iterations=max_iterations,
        target=target,
        stall_iterations=stall_iterations,
        ranking=ranking,
        n_ieq_constr=n_ieq_constr,
        n_eq_constr=n_eq_constr,
        equality_tolerance=equality_tolerance,
        local=local,
        initial_population=initial_population,
    )
    return Result._from_native(_hpsoga.minimize(fun, description, bool(vectorized), callback))


def _resume_run(data: bytes) -> "Run":
    return Run.resume(data)


class Run:
    """A run driven by hand: ``ask`` for candidates, evaluate them with any
    code (a cluster, a simulator), ``tell`` the results.

    >>> import hpsoga, numpy as np
    >>> run = hpsoga.Run([(-5, 5)] * 2, "de", seed=3, max_evaluations=6000)
    >>> while not run.is_finished:
    ...     X = run.ask()
    ...     stop = run.tell((X ** 2).sum(axis=1))
    >>> stop, run.result().f < 1e-6
    ('max_evaluations', True)

    The same seed gives the same result as ``minimize``, bit for bit, and
    ``Run.resume(run.checkpoint())`` continues a run exactly where it was.
    Arguments are ``minimize``'s, without ``fun`` and the local stage.
    """

    def __init__(
        self,
        bounds: Any,
        engine: EngineLike = "hpsoga",
        *,
        seed: int = 0,
        max_evaluations: Optional[int] = None,
        max_iterations: Optional[int] = None,
        target: Optional[float] = None,
        stall_iterations: Optional[int] = None,
        n_ieq_constr: int = 0,
        n_eq_constr: int = 0,
        ranking: str = "feasibility",
        equality_tolerance: float = 1e-4,
        initial_population: Any = None,
    ) -> None:
        description = _spec(
            bounds,
            engine,
            seed=seed,
            max_evaluations=max_evaluations,
            max_iterations=max_iterations,
            target=target,
            stall_iterations=stall_iterations,
            ranking=ranking,
            n_ieq_constr=n_ieq_constr,
            n_eq_constr=n_eq_constr,
            equality_tolerance=equality_tolerance,
            initial_population=initial_population,
        )
        self._native = _hpsoga.NativeRun(description)

    def ask(self) -> np.ndarray:
        """The candidates to evaluate now, one per row (empty once the run
        has ended). Asking again before ``tell`` gives the same rows."""
        return self._native.ask()

    def tell(self, F: Any, G: Any = None, H: Any = None) -> Optional[str]:
        """The results of the last ``ask``: ``F`` one objective per row
        (NaN for a failed evaluation), ``G`` and ``H`` one row of
        constraints per candidate. Returns the stop reason once the run has
        ended. A wrong shape raises ``ValueError`` and leaves the run as it
        was."""
        return self._native.tell(F, G, H)

    @property
    def is_finished(self) -> bool:
        """Whether the run has ended."""
        return self._native.is_finished

    @property
    def iterations(self) -> int:
        """Iterations completed."""
        return self._native.iterations

    @property
    def evaluations(self) -> int:
        """Points evaluated."""
        return self._native.evaluations

    @property
    def best(self):
        """The best point so far, its objective and its violation."""
        return self._native.best()

    def result(self) -> Result:
        """The run's result so far."""
        return Result._from_native(self._native.report())

    def checkpoint(self) -> bytes:
        """The whole run as bytes: ``Run.resume`` reads them back."""
        return bytes(self._native.checkpoint())

    @classmethod
    def resume(cls, data: bytes) -> "Run":
        """The run ``checkpoint`` wrote, to go on exactly where it was."""
        run = cls.__new__(cls)
        run._native = _hpsoga.NativeRun.resume(bytes(data))
        return run

    def __reduce__(self):
        return (_resume_run, (self.checkpoint(),))

    def __repr__(self) -> str:
        return f"<hpsoga.Run: {self.iterations} iterations, {self.evaluations} evaluations{', finished' if self.is_finished else ''}>"
