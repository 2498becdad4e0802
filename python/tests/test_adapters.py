"""Problems of pymoo and pygmo taken as they are, the engines as pygmo
algorithms, and batches evaluated on Dask: each gives what the same
function run directly gives."""

import os
import sys

import numpy as np
import pytest

import hpsoga
from conftest import hyperbola, hyperbola_batch

ARGS = dict(seed=7, max_evaluations=8_000)


def test_pymoo_problem_gives_the_direct_run_bits():
    pymoo_core = pytest.importorskip("pymoo.core.problem")

    class Hyperbola(pymoo_core.Problem):
        def __init__(self):
            super().__init__(n_var=2, n_obj=1, n_ieq_constr=1, xl=0.0, xu=4.0)

        def _evaluate(self, X, out, *args, **kwargs):
            out["F"] = X[:, 0] + X[:, 1]
            out["G"] = 1.0 - X[:, 0] * X[:, 1]

    r = hpsoga.minimize(Hyperbola(), engine="de", **ARGS)
    direct = hpsoga.minimize(hyperbola_batch, [(0, 4)] * 2, "de", vectorized=True, n_ieq_constr=1, **ARGS)
    assert r.f == direct.f and np.array_equal(r.x, direct.x)
    assert r.feasible and abs(r.f - 2.0) < 1e-3


def test_pymoo_g1_reaches_its_known_best():
    get_problem = pytest.importorskip("pymoo.problems").get_problem
    # CEC 2006 g01: the known best is -15 at x = (1, ..., 1, 3, 3, 3, 1).
    r = hpsoga.minimize(get_problem("g1"), engine="jso", seed=1, max_evaluations=100_000)
    assert r.feasible
    assert abs(r.f + 15.0) < 1e-4


def test_pymoo_multi_objective_is_refused():
    get_problem = pytest.importorskip("pymoo.problems").get_problem
    with pytest.raises(ValueError, match="2 objectives"):
        hpsoga.minimize(get_problem("zdt1"))


class PygmoHyperbola:
    """A pygmo user-defined problem: x0 + x1 subject to x0 x1 >= 1."""

    def fitness(self, x):
        return [x[0] + x[1], 1.0 - x[0] * x[1]]

    def get_bounds(self):
        return ([0.0, 0.0], [4.0, 4.0])

    def get_nic(self):
        return 1


def test_pygmo_problems_give_the_direct_run_bits():
    direct = hpsoga.minimize(hyperbola, [(0, 4)] * 2, "de", n_ieq_constr=1, **ARGS)
    r = hpsoga.minimize(PygmoHyperbola(), engine="de", **ARGS)
    assert r.f == direct.f and np.array_equal(r.x, direct.x)
    pygmo = pytest.importorskip("pygmo")
    wrapped = pygmo.problem(PygmoHyperbola())
    r = hpsoga.minimize(wrapped, engine="de", **ARGS)
    assert r.f == direct.f and np.array_equal(r.x, direct.x)
    # pygmo counted every evaluation.
    assert wrapped.get_fevals() == r.evaluations


def test_pygmo_builtin_problem_with_batch_fitness():
    pygmo = pytest.importorskip("pygmo")
    # Rosenbrock's minimum is 0 at (1, ..., 1).
    r = hpsoga.minimize(pygmo.problem(pygmo.rosenbrock(5)), engine="cmaes", seed=3, max_evaluations=40_000)
    assert r.f < 1e-8 and np.allclose(r.x, 1.0, atol=1e-3)


def test_engines_as_pygmo_algorithms():
    pygmo = pytest.importorskip("pygmo")
    import hpsoga.pygmo as hp

    def evolve(seed):
        algo = pygmo.algorithm(hp.De(gen=300, seed=seed))
        pop = pygmo.population(pygmo.rosenbrock(4), 30, seed=1)
        before = pop.champion_f[0]
        pop = algo.evolve(pop)
        return before, pop

    before, pop = evolve(5)
    assert pop.champion_f[0] < min(before, 1e-3)
    _, again = evolve(5)
    assert np.array_equal(again.champion_x, pop.champion_x)
    assert pygmo.algorithm(hp.Hpsoga()).get_name() == "hpsoga hpsoga"
    with pytest.raises(ValueError, match="population"):
        hp.Pso(population=0)


def test_engines_on_a_pygmo_island():
    pygmo = pytest.importorskip("pygmo")
    import hpsoga.pygmo as hp

    # A process island: the algorithm and the population are pickled to
    # another process, evolved there and sent back; the result is what
    # the same evolve gives here.
    pop = pygmo.population(pygmo.rosenbrock(4), 30, seed=1)
    isl = pygmo.island(algo=hp.De(gen=300, seed=5), pop=pop, udi=pygmo.mp_island())
    isl.evolve()
    isl.wait_check()
    here = pygmo.algorithm(hp.De(gen=300, seed=5)).evolve(pygmo.population(pygmo.rosenbrock(4), 30, seed=1))
    there = isl.get_population()
    assert np.array_equal(there.champion_x, here.champion_x)
    assert there.champion_f[0] < 1e-3


def test_dask_batches_give_the_local_run_bits():
    distributed = pytest.importorskip("dask.distributed")
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "examples"))
    import dask_batches

    with distributed.Client(distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False)) as client:
        remote = dask_batches.run(dask_batches.on_cluster(client), evaluations=6_000)
    local = dask_batches.run(dask_batches.rastrigin, evaluations=6_000)
    assert remote.f == local.f and np.array_equal(remote.x, local.x)
    assert remote.evaluations == 6_000
