"""pycma's BIPOP-CMA-ES on the shift check's modified Schwefel rows: the
30-D function plain and with its minimiser moved only (seed 1's shift
scaled from [-400, 400] into [-150, 215] per coordinate, as
`benchmark_functions --suite shift-check` moves it), read from the
instances file that the rotated suite writes.

    python3 -m venv /tmp/pycma && /tmp/pycma/bin/pip install numpy cma==4.6.0
    cargo run --release --example benchmark_functions -- --suite rotated --instances /tmp/rotated-30.json
    /tmp/pycma/bin/python benches/reference/pycma_moved_schwefel.py /tmp/rotated-30.json

`cma.fmin` with `bipop=True`, its bounds [-500, 500] (pycma's default
BoundTransform), a first step of 250 (the crate's 0.25 of the width), a
uniform random start for each restart, and 200,000 evaluations in all
(the best of the first 200,000 counts; pycma may finish the generation
that passes them). Seeds 0 to 9. One line per seed and one per row: the
median error and the runs below 1 (every coordinate in the best basin
or its mirror at 0.021 above it).
"""
import json
import sys

import numpy as np

from peers_rotated import Instance, modified_schwefel

BUDGET = 200_000
SEEDS = range(10)


def run(f, d, seed):
    import cma

    rng = np.random.default_rng(seed)
    state = {"evaluations": 0, "best": np.inf}

    def counted(x):
        value = float(f(np.asarray(x)))
        state["evaluations"] += 1
        if state["evaluations"] <= BUDGET:
            state["best"] = min(state["best"], value)
        return value

    options = {"bounds": [-500, 500], "maxfevals": BUDGET, "seed": seed + 1, "verbose": -9}
    cma.fmin(
        counted,
        lambda: rng.uniform(-500, 500, d),
        250,
        options,
        restarts={"maxrestarts": 100, "maxfevals": BUDGET},
        bipop=True,
    )
    return state["best"]


if __name__ == "__main__":
    records = json.load(open(sys.argv[1]))["instances"]
    record = next(r for r in records if r["function"] == "modified schwefel")
    Instance(record)  # checks the definition against the crate's two points
    d = record["dimension"]
    moved = -150.0 + (np.array(record["shift"]) + 400.0) * 365.0 / 800.0
    for row, shift in [("plain", np.zeros(d)), ("minimiser moved only", moved)]:
        errors = []
        for seed in SEEDS:
            error = run(lambda x: modified_schwefel(x - shift), d, seed)
            errors.append(error)
            print(f"{row}, seed {seed}: {error:.4g}", flush=True)
        errors = np.array(errors)
        below = int(np.sum(errors < 1.0))
        print(json.dumps({"row": row, "median": float(np.median(errors)), "below_1": below}))
