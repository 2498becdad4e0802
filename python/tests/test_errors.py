"""Bad input raises a Python exception that names what was wrong; an
exception raised by the user's code comes back as itself; a panic comes
back as RuntimeError."""

import math

import numpy as np
import pytest

import hpsoga
from conftest import sphere


def test_unknown_engine_names_the_engines():
    with pytest.raises(ValueError, match="unknown engine \"pzo\".*pso, ga, hpsoga"):
        hpsoga.minimize(sphere, [(0, 1)], "pzo")


def test_unknown_setting_is_named():
    with pytest.raises(ValueError, match='no setting "populaton"'):
        hpsoga.Pso(populaton=3)
    with pytest.raises(ValueError, match='no setting "swarm.c3"'):
        hpsoga.Pso(swarm={"c3": 1.0})


def test_bad_setting_value_is_named():
    with pytest.raises(ValueError, match="population"):
        hpsoga.Pso(population=0)
    with pytest.raises(ValueError, match='setting "population" = "many"'):
        hpsoga.Pso(population="many")
    # Clerc and Kennedy's constriction needs c1 + c2 > 4.
    with pytest.raises(ValueError, match="c1 \\+ c2 = 3.55 is invalid"):
        hpsoga.Pso(swarm={"c1": 1.5})
    with pytest.raises(ValueError, match="settings must be numbers"):
        hpsoga.De(population=math.nan)


@pytest.mark.parametrize(
    "bounds, message",
    [
        ([0, 1], r"bounds has shape \(2,\); expected \(D, 2\)"),
        ([(0, 1, 2)], r"shape \(1, 3\)"),
        ([(0, 1), (0, math.nan)], r"bounds\[1, 1\] = nan is not finite"),
        ([(0, 1), (2, 1)], "1"),
        ([], r"shape"),
    ],
)
def test_bad_bounds_are_refused(bounds, message):
    with pytest.raises(ValueError, match=message):
        hpsoga.minimize(sphere, bounds)


def test_bad_run_settings_are_refused():
    with pytest.raises(ValueError, match="seed"):
        hpsoga.minimize(sphere, [(0, 1)], seed=-1)
    with pytest.raises(ValueError, match="max_evaluations"):
        hpsoga.minimize(sphere, [(0, 1)], max_evaluations=0)
    with pytest.raises(ValueError, match="ranking"):
        hpsoga.minimize(sphere, [(0, 1)], ranking="deb", max_evaluations=10)
    with pytest.raises(ValueError, match="target is NaN"):
        hpsoga.minimize(sphere, [(0, 1)], target=math.nan)
    with pytest.raises(ValueError, match="LocalSearch"):
        hpsoga.minimize(sphere, [(0, 1)], local={"budget_shar": 0.3}, max_evaluations=10)
    with pytest.raises(ValueError, match="fun must be callable"):
        hpsoga.minimize(3, [(0, 1)])


def test_the_functions_exception_comes_back_as_itself():
    calls = []

    def fun(x):
        calls.append(1)
        if len(calls) == 30:
            raise ZeroDivisionError("the simulator diverged")
        return sphere(x)

    with pytest.raises(ZeroDivisionError, match="the simulator diverged"):
        hpsoga.minimize(fun, [(0, 1)] * 2, "pso", max_evaluations=100_000)
    # The run stops at once: the rest of that batch is not evaluated.
    assert len(calls) == 30


def test_a_wrong_return_shape_is_named():
    with pytest.raises(ValueError, match=r"G \(the inequality constraints\) has shape \[3\]; expected \[2\]"):
        hpsoga.minimize(lambda x: (0.0, [1, 2, 3]), [(0, 1)], n_ieq_constr=2, max_evaluations=10)
    with pytest.raises(ValueError, match=r"F has shape \[4, 2\]; expected \[4\]"):
        hpsoga.minimize(
            lambda X: np.zeros((len(X), 2)), [(0, 1)], hpsoga.De(population=4), vectorized=True, max_evaluations=10
        )
    with pytest.raises(ValueError, match="a tuple of 4 values"):
        hpsoga.minimize(lambda x: (0, 0, 0, 0), [(0, 1)], max_evaluations=10)


def test_the_callbacks_exception_comes_back_as_itself():
    def watch(progress):
        raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        hpsoga.minimize(sphere, [(0, 1)], callback=watch, max_evaluations=1000)


def test_a_panic_becomes_runtime_error():
    with pytest.raises(RuntimeError, match="hpsoga panicked.*the message"):
        hpsoga._hpsoga._panic("the message")


def test_bad_initial_population_is_refused():
    with pytest.raises(ValueError, match=r"initial_population has shape \(2,\); expected \(N, 2\)"):
        hpsoga.minimize(sphere, [(0, 1)] * 2, initial_population=[0.5, 0.5])
    with pytest.raises(ValueError, match=r"initial_population\[0, 1\] = nan is not finite"):
        hpsoga.minimize(sphere, [(0, 1)] * 2, initial_population=[[0.5, math.nan]])
    with pytest.raises(ValueError, match="at most the engine's population size"):
        hpsoga.minimize(sphere, [(0, 1)] * 2, hpsoga.Pso(population=2), initial_population=np.full((3, 2), 0.5))
