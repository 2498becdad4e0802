"""The formation problem from Python, against the paper's numbers and the
crate's own contracts (batch equals single, the independent check agrees)."""

import json

import numpy as np
import pytest

import hpsoga
from hpsoga import formation

# The paper's Table 1: initial positions of the five aircraft, km.
TABLE1_X_KM = [-12.0, -10.0, 5.0, 20.0, 20.0]


@pytest.fixture(scope="module")
def problem():
    return formation.FormationProblem(formation.Scenario.reference())


@pytest.fixture(scope="module")
def solved(problem):
    return problem.solve("HPSOGA", seed=2013)


def test_reference_scenario_has_the_papers_shape(problem):
    s = problem.scenario
    assert s.vehicle_count == 5
    # eq. 21: three controls for each aircraft and each of the 10 intervals,
    # then the intervals' length.
    assert s.decision_length == problem.dimension == 5 * 10 * 3 + 1
    assert problem.bounds.shape == (151, 2)
    assert np.all(problem.bounds[:, 0] < problem.bounds[:, 1])


def test_batch_evaluation_equals_one_by_one(problem):
    rng = np.random.default_rng(4)
    lo, hi = problem.bounds[:, 0], problem.bounds[:, 1]
    X = lo + rng.random((11, problem.dimension)) * (hi - lo)
    F, V = problem.evaluate(X)
    for i in range(len(X)):
        f, v = problem.evaluate(X[i])
        assert (f[0], v[0]) == (F[i], V[i])


def test_evaluate_refuses_bad_decisions(problem):
    x = problem.bounds.mean(axis=1)
    x[7] = problem.bounds[7, 1] + 1.0
    with pytest.raises(ValueError, match=r"x\[0, 7\] = .* is outside its bounds"):
        problem.evaluate(x)
    with pytest.raises(ValueError, match=r"expected \(N, 151\)"):
        problem.evaluate(np.zeros((2, 150)))


def test_the_solution_is_checked_independently(problem, solved):
    assert solved.is_solution and not solved.interrupted
    # T is the number of intervals times their length (eq. 14).
    assert solved.terminal_time_s == pytest.approx(10 * solved.decision[-1], rel=1e-12)
    # No solution can beat the optimum of this discretisation that a
    # gradient-based optimal-control solver (IPOPT, exact derivatives,
    # multiple shooting) reaches: 104.82 s; the default preset is within 5 %.
    assert 104.8 <= solved.terminal_time_s <= 1.05 * 104.82
    check = problem.recheck(solved.decision)
    assert check["is_solution"]
    assert check["rms_slot_error_m"] <= problem.scenario.solution_tolerance
    assert check["min_pair_distance_m"] >= 5000.0 and check["max_pair_distance_m"] <= 45000.0
    assessment = problem.assess(solved.decision)
    assert assessment["terminal_time_s"] == solved.terminal_time_s


def test_trajectory_starts_at_table_1_and_ends_at_t(problem, solved):
    t = problem.simulate(solved.decision)
    n = len(t.times)
    assert t.states.shape == (n, 5, 6) and t.controls.shape == (n, 5, 3)
    assert t.times[0] == 0.0
    assert t.times[-1] == pytest.approx(solved.terminal_time_s, rel=1e-12)
    assert np.allclose(t.positions[0, :, 0] / 1000.0, TABLE1_X_KM)
    csv = problem.trajectory_csv(solved.decision)
    assert csv.startswith("t,vehicle,")
    assert len(csv.strip().splitlines()) == 1 + n * 5
    assert problem.assigned_slots(solved.decision) == [0, 1, 2, 3, 4]


def test_solution_files_round_trip(tmp_path, solved):
    path = tmp_path / "solution.json"
    solved.write(path)
    back = formation.Solution.read(path)
    assert np.array_equal(back.decision, solved.decision)
    assert back.terminal_time_s == solved.terminal_time_s
    assert json.loads(path.read_text())["algorithm"] == "HPSOGA"


def test_scenario_files_round_trip_and_errors_name_the_key(problem):
    s = formation.Scenario.reference()
    again = formation.Scenario.from_toml(s.to_toml())
    p2 = formation.FormationProblem(again)
    x = problem.bounds.mean(axis=1)
    assert p2.evaluate(x) == problem.evaluate(x)
    # The crate's own message, as its rustdoc example states it.
    with pytest.raises(ValueError, match=r"uav 1: position_km\[2\] = NaN is not finite"):
        formation.Scenario.from_toml("centre = 1\n[[uav]]\nposition_km = [0, 0, nan]\nslot_km = [0, 0, 0]\n")
    with pytest.raises(ValueError, match="preset"):
        formation.FormationProblem(s, preset="fast")


def test_any_engine_from_python_on_the_formation_problem():
    p = formation.FormationProblem(preset="tuned")
    r = hpsoga.minimize(p, engine="de", seed=1, max_evaluations=3_000)
    F, V = p.evaluate(r.x)
    assert (F[0], V[0]) == (r.f, r.violation)


def test_scenario_file_is_read_from_a_path(tmp_path):
    path = tmp_path / "reference.toml"
    path.write_text(formation.Scenario.reference().to_toml())
    s = formation.Scenario.from_file(path)
    assert s.vehicle_count == 5 and s.decision_length == 151
    with pytest.raises(OSError):
        formation.Scenario.from_file(tmp_path / "missing.toml")


def test_formation_callback_stops_and_its_exception_comes_back():
    p = formation.FormationProblem(preset="tuned", iterations=1000)
    seen = []

    def watch(progress):
        seen.append(progress["iteration"])
        return progress["iteration"] == 3

    solution = p.solve("GA", seed=1, callback=watch)
    assert seen == [0, 1, 2, 3]
    assert solution.record["iterations"] == 3

    def broken(progress):
        raise ArithmeticError("from the callback")

    with pytest.raises(ArithmeticError, match="from the callback"):
        p.solve("GA", seed=1, callback=broken)
    with pytest.raises(ValueError, match="algorithm"):
        p.solve("SA")


def test_the_papers_engines_solve_by_name_on_the_presets_budget():
    # jSO and CMA-ES take their papers' settings for the 151 variables,
    # not the preset's 20 particles, and keep to its 200 evaluations.
    p = formation.FormationProblem(preset="tuned", iterations=9, population=20)
    for given, name in [("jSO", "jSO"), ("cma-es", "CMA-ES"), ("LSHADE", "L-SHADE")]:
        solution = p.solve(given, seed=1)
        assert 100 <= solution.record["evaluations"] <= 200
        assert solution.record["algorithm"] == name


def test_budget_and_trajectory_file(tmp_path, problem, solved):
    # The memetic preset: 1,483 iterations of 100 after an initial 100.
    assert problem.budget == 148_400
    assert formation.FormationProblem(preset="tuned", iterations=9, population=20).budget == 200
    path = tmp_path / "trajectory.csv"
    problem.write_trajectory(solved.decision, path)
    assert path.read_text() == problem.trajectory_csv(solved.decision)
