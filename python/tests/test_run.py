"""hpsoga.Run: ask/tell gives minimize's bits; a checkpoint resumes to the
same bits; bad input leaves the run as it was."""

import pickle

import numpy as np
import pytest

import hpsoga
from conftest import hyperbola


def tell_hyperbola(run):
    X = run.ask()
    return run.tell(X[:, 0] + X[:, 1], (1 - X[:, 0] * X[:, 1])[:, None])


ARGS = dict(seed=7, max_evaluations=6_000, n_ieq_constr=1)


def test_ask_tell_gives_minimize_bits():
    direct = hpsoga.minimize(hyperbola, [(0, 4)] * 2, "hpsoga", **ARGS)
    run = hpsoga.Run([(0, 4)] * 2, "hpsoga", **ARGS)
    stops = []
    while not run.is_finished:
        stops.append(tell_hyperbola(run))
    assert stops[-1] == "max_evaluations" and all(s is None for s in stops[:-1])
    by_hand = run.result()
    assert by_hand.f == direct.f and np.array_equal(by_hand.x, direct.x)
    assert by_hand.evaluations == direct.evaluations
    assert run.ask().shape == (0, 2)


@pytest.mark.parametrize("engine", ["pso", "ga", "hpsoga", "de", "lshade", "jso", "cmaes"])
def test_checkpoint_resumes_to_the_same_bits(engine):
    whole = hpsoga.Run([(0, 4)] * 2, engine, **ARGS)
    while not whole.is_finished:
        tell_hyperbola(whole)
    run = hpsoga.Run([(0, 4)] * 2, engine, **ARGS)
    for _ in range(7):
        tell_hyperbola(run)
    data = run.checkpoint()
    resumed = hpsoga.Run.resume(data)
    assert resumed.iterations == run.iterations == 6
    copied = pickle.loads(pickle.dumps(run))
    for r in (resumed, copied):
        while not r.is_finished:
            tell_hyperbola(r)
        assert r.result().f == whole.result().f
        assert np.array_equal(r.result().x, whole.result().x)


def test_wrong_shapes_raise_and_leave_the_run_as_it_was():
    reference = hpsoga.Run([(0, 4)] * 2, "de", **ARGS)
    while not reference.is_finished:
        tell_hyperbola(reference)
    run = hpsoga.Run([(0, 4)] * 2, "de", **ARGS)
    X = run.ask()
    n = X.shape[0]
    with pytest.raises(ValueError, match=r"F has shape \[3\]; expected \[%d\]" % n):
        run.tell(np.zeros(3), np.zeros((n, 1)))
    with pytest.raises(ValueError, match=r"G \(the inequality constraints\) has shape \[%d, 2\]" % n):
        run.tell(np.zeros(n), np.zeros((n, 2)))
    with pytest.raises(ValueError, match="not an array of numbers"):
        run.tell(["a"] * n, np.zeros((n, 1)))
    assert run.evaluations == 0
    while not run.is_finished:
        tell_hyperbola(run)
    assert run.result().f == reference.result().f


def test_tell_out_of_order_raises():
    run = hpsoga.Run([(0, 1)], "de", seed=1, max_evaluations=100)
    with pytest.raises(RuntimeError, match="without a pending ask"):
        run.tell(np.zeros(1))
    while not run.is_finished:
        X = run.ask()
        run.tell(X[:, 0])
    with pytest.raises(RuntimeError, match="after the run has ended"):
        run.tell(np.zeros(1))


def test_resume_refuses_what_is_not_a_checkpoint():
    with pytest.raises(ValueError, match="not a checkpoint of hpsoga.Run"):
        hpsoga.Run.resume(b"hello")
    run = hpsoga.Run([(0, 1)], "de", seed=1, max_evaluations=100)
    run.ask()
    run.tell(np.zeros(run.ask().shape[0]))
    data = run.checkpoint()
    with pytest.raises(ValueError, match="checkpoint"):
        hpsoga.Run.resume(data[:-5])


def test_nan_results_count_as_invalid():
    run = hpsoga.Run([(0, 1)], "pso", seed=1, max_iterations=3)
    while not run.is_finished:
        X = run.ask()
        F = X[:, 0].copy()
        F[::2] = np.nan
        run.tell(F)
    r = run.result()
    assert r.invalid_evaluations > 0 and np.isfinite(r.f)


def test_best_and_result_follow_the_run():
    run = hpsoga.Run([(0, 4)] * 2, "pso", seed=3, max_iterations=5, n_ieq_constr=1)
    tell_hyperbola(run)
    x, f, violation = run.best
    r = run.result()
    assert r.stop_reason == "running" and r.iterations == 0
    assert np.array_equal(x, r.x) and (f, violation) == (r.f, r.violation)
    assert (x[0] + x[1], max(0.0, 1 - x[0] * x[1])) == (f, violation)
    assert repr(run) == f"<hpsoga.Run: 0 iterations, {run.evaluations} evaluations>"
