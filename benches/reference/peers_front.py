"""pymoo's NSGA-II on the multi-objective suite, as an outside yardstick for
`cargo run --release --example front_benchmarks`.

    python3 -m venv /tmp/peers
    /tmp/peers/bin/pip install pymoo==0.6.2
    /tmp/peers/bin/python benches/reference/peers_front.py > /tmp/fronts-pymoo.json
    cargo run --release --example front_benchmarks -- --peers /tmp/fronts-pymoo.json
    /tmp/peers/bin/python benches/reference/peers_front.py all mnn > /tmp/fronts-mnn.json

Arguments, both optional: a comma-separated list of problems (or "all"),
and pymoo's crowding function for NSGA-II's survival ("cd", its default,
or "mnn", its M-nearest-neighbour pruning, the counterpart of the crate's
default truncation; "pcd", "2nn"), or "nsga3" for pymoo's NSGA3 with
Das-Dennis directions of 99 partitions in two objectives and 12 in three
(100 and 91 directions; populations of 100 and 92).

ZDT1, ZDT2, ZDT3, ZDT4 and ZDT6 (30, 30, 30, 10 and 10 variables) and DTLZ1
and DTLZ2 with 3 objectives (7 and 12 variables), pymoo's definitions;
NSGA-II with pymoo's defaults (SBX 0.9 / eta 15, polynomial mutation eta
20, duplicates eliminated) and a population of 100, for 25,000
evaluations, seeds 1 to 10. It writes one JSON object: for each problem,
the final non-dominated objective vectors of each seed (what pymoo returns
as `res.F`), and pymoo's own hypervolume of them from the same reference
point the example uses, so that the crate's indicator is checked against
pymoo's on the same points.
"""
import json
import sys
import time

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.algorithms.moo.nsga3 import NSGA3
from pymoo.util.ref_dirs import get_reference_directions
from pymoo.indicators.hv import HV
from pymoo.operators.survival.rank_and_crowding import RankAndCrowding
from pymoo.optimize import minimize
from pymoo.problems import get_problem

EVALS = 25_000
POPULATION = 100
SEEDS = range(1, 11)
# The reference points of the example: 1.1 times each front's nadir.
PROBLEMS = {
    "ZDT1": (lambda: get_problem("zdt1"), [1.1, 1.1]),
    "ZDT2": (lambda: get_problem("zdt2"), [1.1, 1.1]),
    "ZDT3": (lambda: get_problem("zdt3"), [1.1, 1.1]),
    "ZDT4": (lambda: get_problem("zdt4"), [1.1, 1.1]),
    "ZDT6": (lambda: get_problem("zdt6"), [1.1, 1.1]),
    "DTLZ1": (lambda: get_problem("dtlz1", n_var=7, n_obj=3), [0.55, 0.55, 0.55]),
    "DTLZ2": (lambda: get_problem("dtlz2", n_var=12, n_obj=3), [1.1, 1.1, 1.1]),
}


def main():
    wanted = sys.argv[1].split(",") if len(sys.argv) > 1 and sys.argv[1] != "all" else list(PROBLEMS)
    crowding = sys.argv[2] if len(sys.argv) > 2 else "cd"
    out = {"library": "pymoo 0.6.2", "algorithm": "NSGA3" if crowding == "nsga3" else "NSGA2",
           "crowding": crowding,
           "population": POPULATION, "evaluations": EVALS, "problems": {}}
    for name in wanted:
        make, reference = PROBLEMS[name]
        fronts, hvs, seconds = [], [], []
        for seed in SEEDS:
            start = time.perf_counter()
            if crowding == "nsga3":
                m = len(reference)
                directions = get_reference_directions("das-dennis", m,
                                                      n_partitions=99 if m == 2 else 12)
                algorithm = NSGA3(ref_dirs=directions, pop_size=100 if m == 2 else 92)
            else:
                algorithm = NSGA2(pop_size=POPULATION,
                                  survival=RankAndCrowding(crowding_func=crowding))
            res = minimize(make(), algorithm, ("n_eval", EVALS), seed=seed, verbose=False)
            seconds.append(time.perf_counter() - start)
            F = np.atleast_2d(res.F)
            fronts.append(F.tolist())
            hvs.append(float(HV(ref_point=np.array(reference))(F)))
        out["problems"][name] = {"fronts": fronts, "pymoo_hypervolume": hvs,
                                 "seconds": seconds}
        print(name, "median hv", float(np.median(hvs)), file=sys.stderr)
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
