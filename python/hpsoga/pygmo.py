"""The engines as pygmo user-defined algorithms, so that pygmo's
populations, archipelagos and islands can use them:

>>> import pygmo, hpsoga.pygmo                              # doctest: +SKIP
>>> algo = pygmo.algorithm(hpsoga.pygmo.Hpsoga(gen=100, seed=1))  # doctest: +SKIP
>>> pop = algo.evolve(pygmo.population(pygmo.rosenbrock(5), 40))  # doctest: +SKIP

``evolve(pop)`` starts the engine from the population's decision vectors,
runs ``gen`` iterations (or up to ``max_evaluations``) on the population's
problem through pygmo's ``fitness`` (or ``batch_fitness``, where the
problem has it), and puts the best point found in place of the
population's worst. Each ``evolve`` draws from ``seed`` plus the number of
earlier calls, so that a sequence of calls is reproducible.
"""

from __future__ import annotations

from typing import Any, Dict, Optional

from . import minimize
from ._adapt import pygmo as _adapt_pygmo
from ._engines import Engine


class Algorithm:
    """A pygmo user-defined algorithm running an hpsoga engine."""

    engine_name = "hpsoga"

    def __init__(
        self,
        gen: int = 100,
        *,
        max_evaluations: Optional[int] = None,
        seed: int = 0,
        ranking: str = "feasibility",
        local: Any = None,
        **settings: Any,
    ) -> None:
        self.engine = Engine(self.engine_name, **settings)
        self.gen = int(gen)
        if self.gen < 0:
            raise ValueError(f"gen = {gen} must be at least 0")
        self.max_evaluations = max_evaluations
        self.seed = int(seed)
        self.ranking = ranking
        self.local = local
        self._calls = 0
        self.last: Optional[Any] = None

    def set_seed(self, seed: int) -> None:
        self.seed = int(seed)
        self._calls = 0

    def get_name(self) -> str:
        return f"hpsoga {self.engine_name}"

    def get_extra_info(self) -> str:
        return f"gen = {self.gen}, seed = {self.seed}, settings = {self.engine.overrides}"

    def evolve(self, pop: Any) -> Any:
        if len(pop) == 0 or self.gen == 0:
            return pop
        problem = pop.problem
        adapted = _adapt_pygmo(problem)
        result = minimize(
            adapted.fun,
            adapted.bounds,
            self.engine,
            seed=self.seed + self._calls,
            max_iterations=self.gen,
            max_evaluations=self.max_evaluations,
            n_ieq_constr=adapted.n_ieq_constr,
            n_eq_constr=adapted.n_eq_constr,
            vectorized=adapted.vectorized,
            ranking=self.ranking,
            local=self.local,
            initial_population=_best_first(pop, self.engine.population_size(len(adapted.bounds))),
            equality_tolerance=_tolerance(problem),
        )
        self._calls += 1
        self.last = result
        pop.set_xf(pop.worst_idx(), result.x, problem.fitness(result.x))
        return pop

    def __getstate__(self) -> Dict[str, Any]:
        state = dict(self.__dict__)
        state["last"] = None
        return state


def _best_first(pop: Any, n: int) -> Any:
    """The population's ``n`` best decision vectors (pygmo's order: feasible
    first, then by objective), the engine's warm start."""
    import pygmo

    problem = pop.problem
    X, F = pop.get_x(), pop.get_f()
    if problem.get_nc():
        order = pygmo.sort_population_con(F, problem.get_nec(), problem.c_tol)
    else:
        order = F[:, 0].argsort(kind="stable")
    return X[list(order)[:n]]


def _tolerance(problem: Any) -> float:
    """The problem's constraint tolerance (pygmo's ``c_tol``), where it is
    one number for every constraint; pymoo's 1e-4 otherwise."""
    c_tol = getattr(problem, "c_tol", None)
    try:
        values = set(float(v) for v in c_tol)
    except TypeError:
        return 1e-4
    return values.pop() if len(values) == 1 else 1e-4


class Pso(Algorithm):
    """Particle swarm."""

    engine_name = "pso"


class Ga(Algorithm):
    """The real-coded genetic algorithm."""

    engine_name = "ga"


class Hpsoga(Algorithm):
    """The hybrid of particle swarm and genetic algorithm."""

    engine_name = "hpsoga"


class De(Algorithm):
    """jDE."""

    engine_name = "de"


class Lshade(Algorithm):
    """L-SHADE."""

    engine_name = "lshade"


class Jso(Algorithm):
    """jSO."""

    engine_name = "jso"


class Cmaes(Algorithm):
    """CMA-ES with IPOP restarts."""

    engine_name = "cmaes"
