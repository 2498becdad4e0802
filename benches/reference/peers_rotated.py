"""pygmo's and pymoo's algorithms on exactly the crate's shifted and rotated
test functions, read from the instances file that
`cargo run --release --example benchmark_functions -- --suite rotated
--instances FILE` writes.

    python3 -m venv /tmp/peers
    /tmp/peers/bin/pip install pygmo==2.20.0 pymoo==0.6.2
    cargo run --release --example benchmark_functions -- --suite rotated --instances /tmp/rotated-30.json
    /tmp/peers/bin/python benches/reference/peers_rotated.py /tmp/rotated-30.json pygmo cmaes 14

Arguments: the instances file, the library (pygmo or pymoo), the algorithm
(pygmo: cmaes, xnes, sade, de1220, pso_gen; pymoo: de, ga, pso), the
population, and optionally the evaluations per run (200,000) and a
comma-separated list of functions. Each instance is checked first against
the values the crate wrote for two points. Seeds 0 to 9; each algorithm
with its library's default settings but for the population (pygmo's
cmaes and xnes with `force_bounds=True`, so that they stay in the box as
the crate's engines do, and with their stopping tolerances tightened from
1e-6 to 1e-15). One JSON line per function: the median, smallest
and largest final error over the seeds, and the share of runs with an
error of at most 1e-8.
"""
import json
import math
import sys
import time

import numpy as np

SEEDS = range(10)
SCHWEFEL_PEAK = 418.9828872724338
SCHWEFEL_OFFSET = 420.9687462275036


def ellipsoid(z):
    d = z.shape[-1]
    powers = 1e6 ** (np.arange(d) / max(d - 1, 1))
    return np.sum(powers * z * z, axis=-1)


def rosenbrock(z):
    return np.sum(100.0 * (z[..., 1:] - z[..., :-1] ** 2) ** 2 + (1 - z[..., :-1]) ** 2, axis=-1)


def rastrigin(z):
    return np.sum(z * z - 10 * np.cos(2 * np.pi * z) + 10, axis=-1)


def modified_schwefel(x):
    d = x.shape[-1]
    z = x + SCHWEFEL_OFFSET
    inside = z * np.sin(np.sqrt(np.abs(z)))
    r_hi = 500.0 - np.fmod(z, 500.0)
    above = r_hi * np.sin(np.sqrt(np.abs(r_hi))) - (z - 500.0) ** 2 / (10000.0 * d)
    r_lo = np.fmod(np.abs(z), 500.0) - 500.0
    below = r_lo * np.sin(np.sqrt(np.abs(r_lo))) - (z + 500.0) ** 2 / (10000.0 * d)
    g = np.where(np.abs(z) <= 500.0, inside, np.where(z > 500.0, above, below))
    return np.sum(SCHWEFEL_PEAK - g, axis=-1)


def ackley(z):
    n = z.shape[-1]
    sq = np.sum(z * z, axis=-1) / n
    cs = np.sum(np.cos(2 * np.pi * z), axis=-1) / n
    return (-20 * np.exp(-0.2 * np.sqrt(sq)) + 20) + (math.e - np.exp(cs))


def griewank(z):
    i = np.arange(1, z.shape[-1] + 1)
    return np.sum(z * z, axis=-1) / 4000 + (1 - np.prod(np.cos(z / np.sqrt(i)), axis=-1))


A = 0.5 ** np.arange(21)
B = 3.0 ** np.arange(21)


def weierstrass(z):
    d = z.shape[-1]
    offset = np.sum(A * np.cos(np.pi * B))
    terms = A * np.cos(2 * np.pi * B * (z[..., None] + 0.5))
    return np.sum(terms, axis=(-1, -2)) - d * offset


INNER = {
    "ellipsoid": ellipsoid,
    "rosenbrock": rosenbrock,
    "rastrigin": rastrigin,
    "modified schwefel": modified_schwefel,
    "ackley": ackley,
    "griewank": griewank,
    "weierstrass": weierstrass,
}


class Instance:
    def __init__(self, record):
        self.name = record["function"]
        self.d = record["dimension"]
        self.lower = np.array(record["lower"])
        self.upper = np.array(record["upper"])
        self.shift = np.array(record["shift"])
        self.rotation = np.array(record["rotation_row_major"]).reshape(self.d, self.d)
        self.centre = np.array(record["inner_minimizer"])
        self.minimum = record["minimum"]
        self.inner = INNER[self.name]
        for check in record["checks"]:
            mine = float(self(np.array(check["x"])))
            want = check["value"]
            if abs(mine - want) > 1e-9 * max(1.0, abs(want)):
                sys.exit(f"{self.name}: {mine} here, {want} in the crate")

    def __call__(self, X):
        Z = (np.atleast_2d(X) - self.shift) @ self.rotation.T + self.centre
        values = self.inner(Z)
        return values[0] if np.ndim(X) == 1 else values


def pygmo_run(f, algorithm, seed, pop, evals):
    import pygmo as pg

    class Udp:
        def fitness(self, x):
            return [float(f(np.asarray(x)))]

        def batch_fitness(self, dvs):
            return f(np.asarray(dvs).reshape(-1, f.d))

        def get_bounds(self):
            return (list(f.lower), list(f.upper))

    problem = pg.problem(Udp())
    gen = evals // pop - 1
    # pygmo's strategies stop at ftol = xtol = 1e-6 by default, far above
    # the 1e-8 a success needs: tightened, they use the budget as the
    # crate's engines do.
    if algorithm == "cmaes":
        algo = pg.cmaes(gen=gen, ftol=1e-15, xtol=1e-15, force_bounds=True, seed=seed)
    elif algorithm == "xnes":
        algo = pg.xnes(gen=gen, ftol=1e-15, xtol=1e-15, force_bounds=True, seed=seed)
    else:
        make = {"sade": pg.sade, "de1220": pg.de1220, "pso_gen": pg.pso_gen}[algorithm]
        algo = make(gen=gen, seed=seed)
    population = pg.algorithm(algo).evolve(pg.population(problem, size=pop, seed=seed))
    assert problem.get_fevals() <= evals, problem.get_fevals()
    return float(population.champion_f[0]) - f.minimum


def pymoo_run(f, algorithm, seed, pop, evals):
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize
    from pymoo.termination import get_termination

    class Vectorised(Problem):
        def __init__(self):
            super().__init__(n_var=f.d, n_obj=1, xl=f.lower, xu=f.upper)

        def _evaluate(self, X, out, *args, **kwargs):
            out["F"] = f(X)

    if algorithm == "pso":
        from pymoo.algorithms.soo.nonconvex.pso import PSO as Algo
    elif algorithm == "ga":
        from pymoo.algorithms.soo.nonconvex.ga import GA as Algo
    else:
        from pymoo.algorithms.soo.nonconvex.de import DE as Algo
    result = minimize(Vectorised(), Algo(pop_size=pop), get_termination("n_eval", evals),
                      seed=seed, verbose=False)
    return float(np.min(result.F)) - f.minimum


RUNNERS = {"pygmo": pygmo_run, "pymoo": pymoo_run}

if __name__ == "__main__":
    path, library, algorithm, pop = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
    evals = int(sys.argv[5]) if len(sys.argv) > 5 else 200_000
    instances = [Instance(r) for r in json.load(open(path))["instances"]]
    names = sys.argv[6].split(",") if len(sys.argv) > 6 else [f.name for f in instances]
    for f in instances:
        if f.name not in names:
            continue
        clock = time.time()
        errors = sorted(RUNNERS[library](f, algorithm, seed, pop, evals) for seed in SEEDS)
        print(json.dumps({
            "library": library, "algorithm": algorithm, "population": pop, "function": f.name,
            "dimension": f.d, "evaluations": evals,
            "median": 0.5 * (errors[4] + errors[5]), "min": errors[0], "max": errors[-1],
            "success": sum(e <= 1e-8 for e in errors) / len(errors),
            "seconds": round(time.time() - clock, 1),
        }), flush=True)
