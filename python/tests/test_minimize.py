"""hpsoga.minimize against analytic optima, and its contracts: the same
seed gives the same bits, one point or a batch; the budget holds; the
history is the convergence curve."""

import math
import pickle

import numpy as np
import pytest

import hpsoga
from conftest import hyperbola, hyperbola_batch, sphere

ENGINES = ["pso", "ga", "hpsoga", "de", "lshade", "jso", "cmaes"]


@pytest.mark.parametrize("engine", ENGINES)
def test_every_engine_finds_the_sphere_minimum(engine, box3):
    # The minimum is 0 at the origin.
    r = hpsoga.minimize(sphere, box3, engine, seed=11, max_evaluations=20_000)
    assert r.feasible
    assert r.f < 1e-4, r
    assert np.all(np.abs(r.x) < 1e-2)
    assert r.evaluations <= 20_000


def test_inequality_constraint_reaches_the_analytic_optimum():
    r = hpsoga.minimize(hyperbola, [(0, 4)] * 2, "de", seed=7, max_evaluations=20_000, n_ieq_constr=1)
    assert r.feasible and r.violation == 0.0
    assert r.x[0] * r.x[1] >= 1.0
    assert abs(r.f - 2.0) < 1e-3


def test_equality_constraint_reaches_the_analytic_optimum():
    # x0 + x1 subject to x0 x1 >= 1 and x0 = 2 x1: f = 3 / sqrt 2.
    def fun(x):
        return x[0] + x[1], [1 - x[0] * x[1]], [x[0] - 2 * x[1]]

    r = hpsoga.minimize(fun, [(0, 4)] * 2, "de", seed=1, max_evaluations=40_000, n_ieq_constr=1, n_eq_constr=1)
    assert r.feasible
    assert abs(r.x[0] - 2 * r.x[1]) <= 1e-4
    assert abs(r.f - 1.5 * math.sqrt(2)) < 1e-3


def test_same_seed_same_bits_and_batch_equals_single():
    args = dict(seed=7, max_evaluations=8_000, n_ieq_constr=1)
    a = hpsoga.minimize(hyperbola, [(0, 4)] * 2, "hpsoga", **args)
    b = hpsoga.minimize(hyperbola, [(0, 4)] * 2, "hpsoga", **args)
    c = hpsoga.minimize(hyperbola_batch, [(0, 4)] * 2, "hpsoga", vectorized=True, **args)
    for other in (b, c):
        assert other.f == a.f
        assert np.array_equal(other.x, a.x)
        assert np.array_equal(other.history["f"], a.history["f"])
    d = hpsoga.minimize(hyperbola, [(0, 4)] * 2, "hpsoga", **{**args, "seed": 8})
    assert not np.array_equal(d.x, a.x)


@pytest.mark.parametrize(
    "wrap",
    [
        float,
        np.float64,
        np.float32,
        lambda v: np.array(v),
        lambda v: np.array([v]),
        lambda v: [v],
        lambda v: np.array([v], dtype=np.float32),
    ],
    ids=["float", "float64", "float32", "0-d array", "1-array", "list", "float32 array"],
)
def test_every_form_of_one_value_reads_the_same(wrap):
    # A float and a float64 array are read directly, anything else
    # through numpy: each must give the run of the plain float. The
    # objective is a sum of squares of multiples of 1/4, exact in
    # float32 too.
    def f(x):
        return wrap(plain(x))

    def plain(x):
        return float(np.sum(np.round(4 * x) ** 2)) / 16

    args = dict(seed=3, max_evaluations=2_000)
    a = hpsoga.minimize(plain, [(-2, 2)] * 3, "de", **args)
    b = hpsoga.minimize(f, [(-2, 2)] * 3, "de", **args)
    assert b.f == a.f
    assert np.array_equal(b.x, a.x)
    assert np.array_equal(b.history["f"], a.history["f"])


def test_vectorized_function_gets_whole_batches():
    sizes = []

    def fun(X):
        sizes.append(X.shape)
        return (X ** 2).sum(axis=1)

    hpsoga.minimize(fun, [(-1, 1)] * 4, hpsoga.Pso(population=24), seed=2, max_iterations=3, vectorized=True)
    # The initial population, then one swarm per iteration.
    assert sizes == [(24, 4)] * 4


def test_history_is_the_convergence_curve(box3):
    r = hpsoga.minimize(sphere, box3, "pso", seed=3, max_iterations=40)
    h = r.history
    assert len(h["f"]) == r.iterations + 1 == 41
    assert np.all(np.diff(h["f"]) <= 0)
    assert np.all(np.diff(h["evaluations"]) > 0)
    assert h["evaluations"][-1] == r.evaluations
    assert h["f"][-1] == r.f


def test_limits_stop_the_run(box3):
    r = hpsoga.minimize(sphere, box3, "de", seed=3, max_evaluations=1234)
    assert r.evaluations <= 1234 and r.stop_reason == "max_evaluations"
    r = hpsoga.minimize(sphere, box3, "de", seed=3, target=1e-3)
    assert r.f <= 1e-3 and r.stop_reason == "target_reached"
    # Without a limit: 10,000 evaluations per variable.
    r = hpsoga.minimize(lambda x: 1.0, [(0, 1)], "de", seed=3)
    assert r.evaluations == 10_000


def test_nan_objective_is_never_the_best():
    # NaN over half the box, where the objective would be lowest.
    def fun(x):
        return math.nan if x[0] < 0 else x[0] + 10.0

    r = hpsoga.minimize(fun, [(-1, 1)], "pso", seed=5, max_evaluations=2_000)
    assert math.isfinite(r.f) and r.f >= 10.0 and r.x[0] >= 0
    assert r.invalid_evaluations > 0


def test_points_stay_inside_the_bounds():
    lower, upper = np.array([-1.0, 2.0, 10.0]), np.array([1.0, 3.0, 10.5])
    outside = []

    def fun(X):
        outside.append(np.any((X < lower) | (X > upper)))
        return X.sum(axis=1)

    r = hpsoga.minimize(fun, np.stack([lower, upper], axis=1), "cmaes", seed=1, max_evaluations=3_000, vectorized=True)
    assert not any(outside)
    assert np.allclose(r.x, lower, atol=1e-3)


def test_callback_sees_progress_and_stops_the_run(box3):
    seen = []

    def watch(progress):
        seen.append(progress["iteration"])
        return progress["iteration"] >= 5

    r = hpsoga.minimize(sphere, box3, "ga", seed=1, max_evaluations=50_000, callback=watch)
    assert seen == [0, 1, 2, 3, 4, 5]
    assert r.stop_reason == "callback" and r.iterations == 5


def test_local_stage_polishes_to_the_optimum():
    r = hpsoga.minimize(hyperbola, [(0, 4)] * 2, "pso", seed=7, max_evaluations=20_000, n_ieq_constr=1, local=True)
    assert r.local is not None and r.local["evaluations"] > 0
    assert r.feasible and abs(r.f - 2.0) < 1e-6
    with_share = hpsoga.minimize(
        hyperbola, [(0, 4)] * 2, "pso", seed=7, max_evaluations=20_000, n_ieq_constr=1, local={"budget_share": 0.2}
    )
    assert with_share.local["engine_evaluations"] == 16_000


def test_results_pickle(box3):
    r = hpsoga.minimize(sphere, box3, "de", seed=3, max_evaluations=500)
    back = pickle.loads(pickle.dumps(r))
    assert back.f == r.f and np.array_equal(back.x, r.x)
    assert np.array_equal(back.history["f"], r.history["f"])


def test_engine_settings_are_used():
    a = hpsoga.minimize(sphere, [(-1, 1)] * 2, hpsoga.Pso(population=10), seed=1, max_iterations=2)
    b = hpsoga.minimize(sphere, [(-1, 1)] * 2, hpsoga.Pso(population=30), seed=1, max_iterations=2)
    assert (a.evaluations, b.evaluations) == (30, 90)
    pso = hpsoga.Pso(swarm={"c1": 2.1})
    assert pso.settings["swarm"]["c1"] == 2.1
    # The rest of the swarm's move keeps its defaults.
    assert pso.settings["swarm"]["c2"] == hpsoga.Pso().settings["swarm"]["c2"]
    back = pickle.loads(pickle.dumps(pso))
    assert back == pso and type(back) is hpsoga.Pso and repr(back) == "Pso(swarm={'c1': 2.1})"
    named = pickle.loads(pickle.dumps(hpsoga.Engine("jso", population=12)))
    assert type(named) is hpsoga.Engine and named.settings["population"] == 12
    # A setting that is a choice (an enum) takes another variant whole.
    ga = hpsoga.Ga(genetic={"crossover": {"Blend": {"alpha": 0.5}}})
    assert ga.settings["genetic"]["crossover"] == {"Blend": {"alpha": 0.5}}
    assert ga.settings["genetic"]["mutation"] == hpsoga.Ga().settings["genetic"]["mutation"]
    # And a change inside the variant already chosen merges.
    ga = hpsoga.Ga(genetic={"crossover": {"SimulatedBinary": {"eta": 5.0}}})
    assert ga.settings["genetic"]["crossover"] == {"SimulatedBinary": {"eta": 5.0}}
    # The hybrid mates within one ring place by default; a variant without
    # data is a string.
    assert hpsoga.Hpsoga().settings["mating"] == {"Neighbours": {"radius": 1}}
    assert hpsoga.Hpsoga(mating="GeneticSide").settings["mating"] == "GeneticSide"
    # CMA-ES restarts as IPOP by default; BIPOP is one setting away.
    assert hpsoga.Cmaes().settings["restarts"] == "Ipop"
    assert hpsoga.Cmaes(restarts="Bipop").settings["restarts"] == "Bipop"
    assert hpsoga.Hpsoga(mating={"Neighbours": {"radius": 3}}).settings["mating"] == {
        "Neighbours": {"radius": 3}
    }
    with pytest.raises(ValueError, match="mating"):
        hpsoga.Hpsoga(mating={"Neighbours": {"radius": 0}})


def test_warm_start_begins_from_the_given_points(box3):
    # The optimum among the starting points: the best after the initial
    # population is already 0.
    start = np.zeros((1, 3))
    r = hpsoga.minimize(sphere, box3, "pso", seed=2, max_iterations=1, initial_population=start)
    assert r.history["f"][0] == 0.0
    cold = hpsoga.minimize(sphere, box3, "pso", seed=2, max_iterations=1)
    assert cold.history["f"][0] > 0.0
    run = hpsoga.Run(box3, "pso", seed=2, max_iterations=1, initial_population=start)
    assert np.array_equal(run.ask()[0], start[0])
