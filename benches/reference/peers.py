"""The peer libraries on the crate's six test functions, as an outside
yardstick for `cargo run --release --example benchmark_functions`.

    python3 -m venv /tmp/peers
    /tmp/peers/bin/pip install pygmo==2.20.0 pymoo==0.6.2 pyswarms==1.3.0
    /tmp/peers/bin/python benches/reference/peers.py pygmo sga 40
    /tmp/peers/bin/python benches/reference/peers.py pymoo pso 25 rastrigin,ackley

Arguments: library (pygmo, pymoo, pyswarms), algorithm (pygmo: pso, pso_gen,
sga, de; pymoo: pso, ga, de; pyswarms: global, local), population, and
optionally a comma-separated list of functions. Each function at 30
dimensions, 200,000 evaluations, seeds 0 to 9, with the crate's own
definitions and bounds (`src/testfns.rs`); each algorithm with its
library's default settings but for the population. It prints one JSON line
per function: the median, smallest and largest final error (best value
minus the known minimum) over the seeds.
"""
import json
import math
import sys
import time

import numpy as np

D = 30
EVALS = 200_000
SEEDS = range(10)
# x sin(sqrt |x|) at Schwefel 2.26's minimiser, per coordinate.
SCHWEFEL_PEAK = 418.9828872724338


def sphere(X):
    return np.sum(X * X, axis=-1)


def rosenbrock(X):
    return np.sum(100.0 * (X[..., 1:] - X[..., :-1] ** 2) ** 2 + (1 - X[..., :-1]) ** 2, axis=-1)


def rastrigin(X):
    return np.sum(X * X - 10 * np.cos(2 * np.pi * X) + 10, axis=-1)


def ackley(X):
    n = X.shape[-1]
    sq = np.sum(X * X, axis=-1) / n
    cs = np.sum(np.cos(2 * np.pi * X), axis=-1) / n
    return (-20 * np.exp(-0.2 * np.sqrt(sq)) + 20) + (math.e - np.exp(cs))


def griewank(X):
    i = np.arange(1, X.shape[-1] + 1)
    return np.sum(X * X, axis=-1) / 4000 + (1 - np.prod(np.cos(X / np.sqrt(i)), axis=-1))


def schwefel(X):
    return np.sum(SCHWEFEL_PEAK - X * np.sin(np.sqrt(np.abs(X))), axis=-1)


# name: (function, lower bound, upper bound); every minimum is 0.
FUNCTIONS = {
    "sphere": (sphere, -5.12, 5.12),
    "rosenbrock": (rosenbrock, -5.0, 10.0),
    "rastrigin": (rastrigin, -5.12, 5.12),
    "ackley": (ackley, -32.768, 32.768),
    "griewank": (griewank, -600.0, 600.0),
    "schwefel": (schwefel, -500.0, 500.0),
}


def pygmo_run(algorithm, name, seed, pop):
    import pygmo as pg

    f, lo, hi = FUNCTIONS[name]

    class Udp:
        def fitness(self, x):
            return [float(f(np.asarray(x)))]

        def get_bounds(self):
            return ([lo] * D, [hi] * D)

    problem = pg.problem(Udp())
    # The initial population costs `pop` evaluations, each generation `pop`.
    gen = EVALS // pop - 1
    make = {"pso": pg.pso, "pso_gen": pg.pso_gen, "sga": pg.sga, "de": pg.de}[algorithm]
    algo = pg.algorithm(make(gen=gen, seed=seed))
    population = algo.evolve(pg.population(problem, size=pop, seed=seed))
    assert problem.get_fevals() <= EVALS, problem.get_fevals()
    return float(population.champion_f[0])


def pymoo_run(algorithm, name, seed, pop):
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize
    from pymoo.termination import get_termination

    f, lo, hi = FUNCTIONS[name]

    class Vectorised(Problem):
        def __init__(self):
            super().__init__(n_var=D, n_obj=1, xl=lo, xu=hi)

        def _evaluate(self, X, out, *args, **kwargs):
            out["F"] = f(X)

    if algorithm == "pso":
        from pymoo.algorithms.soo.nonconvex.pso import PSO as Algo
    elif algorithm == "ga":
        from pymoo.algorithms.soo.nonconvex.ga import GA as Algo
    else:
        from pymoo.algorithms.soo.nonconvex.de import DE as Algo
    result = minimize(Vectorised(), Algo(pop_size=pop), get_termination("n_eval", EVALS),
                      seed=seed, verbose=False)
    return float(np.min(result.F))


def pyswarms_run(algorithm, name, seed, pop):
    import logging

    import pyswarms as ps

    logging.disable(logging.CRITICAL)
    f, lo, hi = FUNCTIONS[name]
    np.random.seed(seed)
    # The coefficients of pyswarms' own examples; it has no defaults.
    options = {"c1": 0.5, "c2": 0.3, "w": 0.9}
    bounds = (np.full(D, lo), np.full(D, hi))
    if algorithm == "global":
        swarm = ps.single.GlobalBestPSO(n_particles=pop, dimensions=D, options=options, bounds=bounds)
    else:
        swarm = ps.single.LocalBestPSO(n_particles=pop, dimensions=D,
                                       options={**options, "k": 2, "p": 2}, bounds=bounds)
    cost, _ = swarm.optimize(f, iters=EVALS // pop, verbose=False)
    return float(cost)


RUNNERS = {"pygmo": pygmo_run, "pymoo": pymoo_run, "pyswarms": pyswarms_run}

if __name__ == "__main__":
    library, algorithm, pop = sys.argv[1], sys.argv[2], int(sys.argv[3])
    names = sys.argv[4].split(",") if len(sys.argv) > 4 else list(FUNCTIONS)
    for name in names:
        clock = time.time()
        errors = sorted(RUNNERS[library](algorithm, name, seed, pop) for seed in SEEDS)
        print(json.dumps({
            "library": library, "algorithm": algorithm, "population": pop, "function": name,
            "median": 0.5 * (errors[4] + errors[5]), "min": errors[0], "max": errors[-1],
            "seconds": round(time.time() - clock, 1),
        }), flush=True)
