"""Ctrl-C stops a run cleanly between batches, with the best point so far
kept."""

import os
import signal
import threading
import time

import numpy as np

import hpsoga
from hpsoga import formation


def test_ctrl_c_in_the_objective_stops_with_the_best_kept():
    calls = []

    def fun(x):
        calls.append(1)
        if len(calls) == 500:
            signal.raise_signal(signal.SIGINT)
        return float(np.dot(x, x))

    r = hpsoga.minimize(fun, [(-1, 1)] * 3, "pso", seed=1, max_evaluations=1_000_000)
    assert r.stop_reason == "interrupted"
    assert r.evaluations < 1_000 and len(calls) < 1_000
    assert np.isfinite(r.f) and r.f == min(r.history["f"])


def test_ctrl_c_stops_a_formation_solve_between_iterations():
    problem = formation.FormationProblem(preset="tuned", iterations=100_000)
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    solution = problem.solve("PSO", seed=1)
    took = time.monotonic() - start
    timer.join()
    assert solution.interrupted
    # 100,000 iterations would take hours; the stop comes between two.
    assert took < 30
    assert np.all(solution.decision >= problem.bounds[:, 0])
