"""The multi-UAV formation-reconfiguration problem of Duan, Luo, Ma and
Shi (2013): point-mass aircraft flown by piecewise-constant controls over
intervals of a free length into a terminal formation, with collision and
communication distances kept on the way.

>>> from hpsoga import formation
>>> problem = formation.FormationProblem(formation.Scenario.reference(), iterations=5)
>>> problem.dimension
151
>>> F, V = problem.evaluate(problem.bounds.mean(axis=1)[None, :])
>>> F.shape
(1,)
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Optional, Union

import numpy as np

from . import _hpsoga

PathLike = Union[str, "os.PathLike[str]"]


class Scenario:
    """A scenario: the aircraft, where they start, the slots they must
    take, the distances they must keep. ``Scenario.reference()`` is the
    paper's five aircraft of its Table 1 into a V; a scenario file (TOML,
    the format of the crate's ``docs/scenario-format.md``) gives any other.
    """

    def __init__(self, native: Any) -> None:
        self._native = native

    @classmethod
    def reference(cls) -> "Scenario":
        """The paper's scenario."""
        return cls(_hpsoga.Scenario.reference())

    @classmethod
    def from_toml(cls, text: str) -> "Scenario":
        """A scenario from a scenario file's text; ``ValueError`` naming the
        key that is wrong."""
        return cls(_hpsoga.Scenario.from_toml(text))

    @classmethod
    def from_file(cls, path: PathLike) -> "Scenario":
        """A scenario from a scenario file."""
        return cls(_hpsoga.Scenario.from_toml_file(os.fspath(path)))

    def to_toml(self) -> str:
        """The scenario as a scenario file's text."""
        return self._native.to_toml()

    @property
    def name(self) -> str:
        return self._native.name

    @property
    def vehicle_count(self) -> int:
        return self._native.vehicle_count

    @property
    def decision_length(self) -> int:
        """How many variables a decision has: three controls per aircraft
        per interval, then the intervals' length."""
        return self._native.decision_length

    @property
    def solution_tolerance(self) -> float:
        """The RMS slot error (m) at or below which a manoeuvre counts."""
        return self._native.solution_tolerance

    def __repr__(self) -> str:
        return repr(self._native)

    def __reduce__(self):
        return (Scenario.from_toml, (self.to_toml(),))


@dataclass(frozen=True)
class Trajectory:
    """A simulated flight: node times ``(T,)``, states ``(T, N, 6)`` (speed
    m/s, flight-path angle rad, heading rad, x, y, z m) and controls
    ``(T, N, 3)`` (thrust N, load factor, bank rad); ``aborted_at`` is the
    time the model went singular, if it did."""

    times: np.ndarray
    states: np.ndarray
    controls: np.ndarray
    aborted_at: Optional[float]

    @property
    def positions(self) -> np.ndarray:
        """``(T, N, 3)`` positions, m."""
        return self.states[:, :, 3:6]


@dataclass(frozen=True)
class Solution:
    """A solved manoeuvre, as the crate's solution file holds it:
    ``decision`` the decision vector, ``terminal_time_s`` the manoeuvre
    time T, ``is_solution`` whether it meets every constraint and the slot
    tolerance, ``assessment`` every measure, ``record`` the whole file.
    ``interrupted`` says that Ctrl-C ended the run before its budget."""

    decision: np.ndarray
    terminal_time_s: float
    is_solution: bool
    algorithm: str
    seed: int
    assessment: Dict[str, Any]
    record: Dict[str, Any]
    interrupted: bool = False

    @classmethod
    def from_json(cls, text: str, interrupted: bool = False) -> "Solution":
        """A solution from a solution file's text."""
        record = json.loads(text)
        try:
            a = record["assessment"]
            return cls(
                decision=np.asarray(record["decision"], dtype=np.float64),
                terminal_time_s=float(a["terminal_time_s"]),
                is_solution=bool(a["is_solution"]),
                algorithm=str(record["algorithm"]),
                seed=int(record["seed"]),
                assessment=a,
                record=record,
                interrupted=interrupted,
            )
        except (KeyError, TypeError) as e:
            raise ValueError(f"not a solution file: missing or wrong {e}") from None

    @classmethod
    def read(cls, path: PathLike) -> "Solution":
        """A solution file."""
        with open(path, encoding="utf-8") as f:
            return cls.from_json(f.read())

    def to_json(self) -> str:
        """The solution file's text."""
        return json.dumps(self.record, indent=2)

    def write(self, path: PathLike) -> None:
        """Writes the solution file (to a temporary file, then renamed over
        ``path``)."""
        _write_atomic(path, self.to_json())


def _write_atomic(path: PathLike, text: str) -> None:
    path = os.fspath(path)
    tmp = f"{path}.tmp-{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


class FormationProblem:
    """A scenario as a problem, under a preset's settings: ``"memetic"``
    (tuned engines, then SLSQP; the default), ``"basins"``, ``"tuned"`` or
    ``"paper"`` (the paper's Section VI literally). ``iterations`` and
    ``population`` change the preset's budget.

    ``evaluate`` takes decisions in batches and evaluates them eight at a
    time in SIMD lanes, the interpreter released.
    """

    def __init__(
        self,
        scenario: Optional[Scenario] = None,
        preset: str = "memetic",
        iterations: Optional[int] = None,
        population: Optional[int] = None,
    ) -> None:
        scenario = scenario if scenario is not None else Scenario.reference()
        if not isinstance(scenario, Scenario):
            raise ValueError(f"scenario must be a formation.Scenario, not {scenario!r}")
        self.scenario = scenario
        self._native = _hpsoga.FormationProblem(scenario._native, preset, iterations, population)

    @property
    def bounds(self) -> np.ndarray:
        """``(D, 2)``: one ``(lower, upper)`` row per variable."""
        return self._native.bounds

    @property
    def dimension(self) -> int:
        return self._native.dimension_

    @property
    def budget(self) -> int:
        """The preset's evaluation budget."""
        return self._native.budget

    def evaluate(self, X: Any):
        """Objective (eq. 22's penalised manoeuvre time) and violation of each
        row of ``X`` (``N x D``, or one decision); NaN where the model left
        its domain. ``ValueError`` for a wrong shape or a value outside the
        bounds."""
        return self._native.evaluate(np.asarray(X, dtype=np.float64))

    def __call__(self, X: Any):
        """``(F, G)`` for a batch ``X``: the objective, and the violation as
        one constraint ``G <= 0``; what ``hpsoga.minimize(problem, ...)``
        runs any engine on."""
        F, V = self.evaluate(X)
        return F, V[:, None]

    def _as_hpsoga(self):
        from ._adapt import Adapted

        return Adapted(self, self.bounds, True, 1, 0)

    def assess(self, x: Any) -> Dict[str, Any]:
        """Every measure of a decision (RK4 at the scenario's sub-steps):
        ``terminal_time_s``, ``rms_slot_error_m``, pair distances, speeds,
        ``violations``, ``is_solution``."""
        return json.loads(self._native.assess(x))

    def recheck(self, x: Any) -> Dict[str, Any]:
        """The independent check: the same measures from the adaptive
        Dormand-Prince integrator at tolerances near machine precision,
        sampled ten times as finely."""
        return json.loads(self._native.recheck(x))

    def assigned_slots(self, x: Any) -> List[int]:
        """The slot each aircraft ends in (from 0)."""
        return self._native.assigned_slots(x)

    def simulate(self, x: Any) -> Trajectory:
        """The flight of a decision."""
        return Trajectory(**self._native.simulate(x))

    def trajectory_csv(self, x: Any) -> str:
        """The flight as the crate's trajectory CSV."""
        return self._native.trajectory_csv(x)

    def write_trajectory(self, x: Any, path: PathLike) -> None:
        """Writes the trajectory CSV."""
        _write_atomic(path, self.trajectory_csv(x))

    def solve(
        self,
        algorithm: str = "HPSOGA",
        seed: int = 2013,
        callback: Optional[Callable[[dict], Any]] = None,
    ) -> Solution:
        """Solves with ``algorithm`` from ``seed``: ``"HPSOGA"``, ``"PSO"``,
        ``"GA"`` or ``"DE"`` with the preset's settings, ``"L-SHADE"``,
        ``"jSO"`` or ``"CMA-ES"`` (any case, with or without the hyphen)
        with their papers' settings for the problem's dimension, on the
        preset's budget. ``callback`` as in ``hpsoga.minimize``; Ctrl-C
        ends the run and keeps the best."""
        text, interrupted = self._native.solve(algorithm, seed, callback)
        return Solution.from_json(text, interrupted)
