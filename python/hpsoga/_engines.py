"""The engines, as classes whose keyword arguments are their settings.

Each class checks its settings when it is made: a setting it does not have,
or a value out of range, raises ``ValueError`` naming the setting. Settings
that depend on the problem's dimension (L-SHADE's, jSO's and CMA-ES's
population) take their defaults from it when the engine runs.
"""

from __future__ import annotations

import json
from typing import Any, Dict

from . import _hpsoga

# A dimension to check settings against before the problem is known.
_CHECK_DIMENSION = 10


class Engine:
    """An engine and its settings.

    ``Engine("pso", population=30)`` is ``Pso(population=30)``. Nested
    settings are dictionaries, merged into the defaults key by key:
    ``Pso(swarm={"c1": 2.1})`` changes one coefficient of the swarm's move.

    >>> import hpsoga
    >>> hpsoga.Pso(population=30).settings["population"]
    30
    """

    name: str = ""

    def __init__(self, name: str | None = None, **settings: Any) -> None:
        if name is not None:
            self.name = name
        if not self.name:
            raise ValueError("an engine needs a name: " + ", ".join(_hpsoga.engine_names()))
        self._overrides: Dict[str, Any] = dict(settings)
        # Checked now, so that a bad setting is reported where it is made.
        self.settings_for(_CHECK_DIMENSION)

    @property
    def overrides(self) -> Dict[str, Any]:
        """The settings given, on top of the engine's defaults."""
        return dict(self._overrides)

    @property
    def settings(self) -> Dict[str, Any]:
        """Every setting, the defaults included (for a 10-variable problem
        where a default depends on the dimension)."""
        return self.settings_for(_CHECK_DIMENSION)

    def settings_for(self, dimension: int) -> Dict[str, Any]:
        """Every setting for a problem of ``dimension`` variables."""
        try:
            given = json.dumps(self._overrides, allow_nan=False)
        except (TypeError, ValueError) as e:
            raise ValueError(f"{self.name} settings must be numbers, strings, lists or dicts: {e}") from None
        return json.loads(_hpsoga.engine_settings(self.name, given, dimension))

    def population_size(self, dimension: int) -> int:
        """How many points the engine holds for ``dimension`` variables
        (its first batch: a warm start takes at most this many)."""
        given = json.dumps(self._overrides, allow_nan=False)
        return _hpsoga.engine_population(self.name, given, int(dimension))

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self._overrides.items())
        return f"{type(self).__name__}({args})" if type(self) is not Engine else f"Engine({self.name!r}{', ' + args if args else ''})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Engine) and (self.name, self._overrides) == (other.name, other._overrides)

    def __reduce__(self):
        return (_rebuild, (type(self), self.name, self._overrides))


def _rebuild(cls: type, name: str, overrides: Dict[str, Any]) -> Engine:
    if cls is Engine:
        return Engine(name, **overrides)
    return cls(**overrides)


class _Named(Engine):
    """An engine class whose name is its own: settings only."""

    def __init__(self, **settings: Any) -> None:
        super().__init__(None, **settings)


class Pso(_Named):
    """Particle swarm: 40 particles, Clerc and Kennedy's constriction, a
    ring of one neighbour on each side (``population``, ``swarm``)."""

    name = "pso"


class Ga(_Named):
    """A real-coded genetic algorithm (``population``, ``genetic``)."""

    name = "ga"


class Hpsoga(_Named):
    """The hybrid of particle swarm and genetic algorithm of Duan, Luo, Ma
    and Shi (2013)."""

    name = "hpsoga"


class De(_Named):
    """Differential evolution with self-adapting F and CR (jDE, Brest et al.
    2006)."""

    name = "de"


class Lshade(_Named):
    """L-SHADE (Tanabe and Fukunaga 2014): success-history adaptation and a
    population that shrinks linearly over the budget."""

    name = "lshade"


class Jso(_Named):
    """jSO (Brest, Maucec and Boskovic 2017), L-SHADE's successor."""

    name = "jso"


class Cmaes(_Named):
    """CMA-ES with IPOP restarts (Auger and Hansen 2005); `restarts="Bipop"`
    gives BIPOP (Hansen 2009)."""

    name = "cmaes"
