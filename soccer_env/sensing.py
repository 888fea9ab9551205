"""The ``sensing`` and ``radio`` sections of `soccer_env.config.EnvConfig`: partial
observability in the core env (docs/sensing.md).

    soccer_env.vector_env(num_fields=64, sensing={"fov": 180, "occlusion": True}, radio={"quality": 0.5})
    soccer_env.parallel_env(sensing={"blue": {"fov": 90}, "yellow": {"fov": 360}})   # per team
    soccer_env.vector_env(num_fields=3, sensing={"fov": np.array([90.0, 180.0, 360.0])})  # per field
    soccer_env.vector_env(num_fields=8, radio={"quality": [0.3, 1.0]})  # drawn per episode

Both sections are off by default (``None``): with them off the env is exactly the
full-information env. ``sensing={...}`` or ``radio={...}`` applies to both teams; a dict
with the keys ``"blue"`` and/or ``"yellow"`` sets each team (a team left out is off).

**Values.** Every numeric option marked *per field* may be

* a number: the same on every field;
* a per-field array: a numpy array, or ``{"per_field": [...]}``, with one value per field
  (``num_fields`` values): one batch sweeps a grid;
* a range ``[lo, hi]`` (a list or tuple of two numbers): drawn uniformly per field and
  per episode from the env's reset seed (domain randomisation). A list is always a range;
  per-field values of two fields are written ``{"per_field": [a, b]}``.

`resolve` turns a value into a (B,) array for an env of B fields.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, ClassVar

import numpy as np

from soccer_env.checks import Bound, check_bool, check_number, non_negative, positive, require

OCCLUDER_RADIUS = 0.26
"""Default radius of the disc a robot hides things behind, m (0.24 m hull plus a margin)."""


@dataclasses.dataclass(frozen=True)
class PerField:
    """One value per field (see module doc)."""

    values: tuple[float, ...]


@dataclasses.dataclass(frozen=True)
class Uniform:
    """A value drawn uniformly from [lo, hi] per field and per episode (see module doc)."""

    lo: float
    hi: float


Value = "float | PerField | Uniform"


def _value(name: str, value: Any, bound: Bound, inf_ok: bool = False) -> float | PerField | Uniform:
    """A per-field option in its stored form, checked against ``bound`` (module doc);
    ``inf_ok``: also +inf (or "inf")."""
    if inf_ok and (value == "inf" if isinstance(value, str) else
                   (isinstance(value, (int, float)) and not isinstance(value, bool) and value == math.inf)):
        return math.inf
    if isinstance(value, (PerField, Uniform)):
        parts = value.values if isinstance(value, PerField) else (value.lo, value.hi)
        for v in parts:
            if not (inf_ok and v == math.inf):
                check_number(name, v, bound)
        if isinstance(value, Uniform):
            require(value.lo <= value.hi, f"{name}: a range [lo, hi] needs lo <= hi, got [{value.lo}, {value.hi}]")
        return value
    if isinstance(value, dict):
        require(set(value) == {"per_field"}, f"{name}: a dict value must be {{'per_field': [...]}}, got {value!r}")
        return _value(name, PerField(tuple(float(v) for v in np.asarray(value["per_field"], float).ravel())), bound, inf_ok)
    if isinstance(value, np.ndarray):
        require(value.ndim == 1 and len(value) >= 1,
                f"{name}: a per-field array must be 1-D with one value per field, got shape {value.shape}")
        return _value(name, PerField(tuple(float(v) for v in value)), bound, inf_ok)
    if isinstance(value, (list, tuple)):
        require(len(value) == 2, f"{name}: a list is a range [lo, hi] (2 numbers), got {len(value)} values; "
                                 "give per-field values as a numpy array or {'per_field': [...]}")
        return _value(name, Uniform(float(value[0]), float(value[1])), bound, inf_ok)
    check_number(name, value, bound)
    return float(value)


def resolve(value: float | PerField | Uniform, num_fields: int, rng: np.random.Generator | None = None,
            name: str = "value") -> np.ndarray:
    """(B,) float array of a per-field option; a `Uniform` is drawn from ``rng``."""
    if isinstance(value, PerField):
        require(len(value.values) == num_fields,
                f"{name}: {len(value.values)} per-field values for an env of {num_fields} fields")
        return np.array(value.values, dtype=float)
    if isinstance(value, Uniform):
        if rng is None:
            raise ValueError(f"{name}: a range needs a generator")
        return rng.uniform(value.lo, value.hi, num_fields)
    return np.full(num_fields, float(value))


def is_random(value: Any) -> bool:
    return isinstance(value, Uniform)


class _Section:
    """Shared checks of the two sections: ``PER_FIELD`` options through `_value`."""

    PER_FIELD: ClassVar[dict[str, Bound]] = {}
    SECTION: ClassVar[str] = ""
    INFINITE: ClassVar[tuple[str, ...]] = ()

    def _check(self) -> None:
        for name, bound in self.PER_FIELD.items():
            object.__setattr__(self, name, _value(f"{self.SECTION}.{name}", getattr(self, name), bound,
                                                  name in self.INFINITE))

    def per_field(self) -> dict[str, float | PerField | Uniform]:
        return {name: getattr(self, name) for name in self.PER_FIELD}

    @property
    def randomised(self) -> bool:
        """Some option is drawn per episode."""
        return any(is_random(v) for v in self.per_field().values())

    def to_dict(self) -> dict[str, Any]:
        """Plain form (JSON): ranges as [lo, hi], per-field values as {"per_field": [...]}."""
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if isinstance(v, Uniform):
                v = [v.lo, v.hi]
            elif isinstance(v, PerField):
                v = {"per_field": list(v.values)}
            elif isinstance(v, float) and math.isinf(v):
                v = "inf"
            out[f.name] = v
        return out


@dataclasses.dataclass(frozen=True)
class SensingSpec(_Section):
    """What each robot perceives of the ball and the other robots (docs/sensing.md).

    A robot perceives an object when its bearing is within ``fov / 2`` of the robot's
    heading, its distance is at most ``range``, and (``occlusion``) no other robot's disc
    of radius ``occluder_radius`` crosses the line of sight. A perceived position is the
    true one plus Gaussian noise of std ``noise_base + noise_per_m * distance`` (m, per
    axis); velocities and headings of perceived objects are exact. An object not perceived
    keeps its last perceived values; its age (s since last seen) is observed. A robot
    knows its own pose, velocity and dribbler state exactly."""

    fov: Any = 360.0
    """Field of view centred on the heading, degrees in [0, 360]; per field."""
    range: Any = math.inf
    """Largest distance at which an object is perceived, m (>= 0, inf: no limit); per field."""
    noise_base: Any = 0.0
    """Position noise standard deviation at distance 0, m (>= 0); per field."""
    noise_per_m: Any = 0.0
    """Growth of the position noise standard deviation per metre of distance, m/m (>= 0); per field."""
    occlusion: bool = False
    """Robots hide objects behind them (line of sight blocked by a robot disc)."""
    occluder_radius: float = OCCLUDER_RADIUS
    """Radius of an occluding robot disc, m (> 0)."""
    max_age: float = 10.0
    """Cap of the ``age_*`` observation columns, s (> 0); an object never seen reads max_age."""

    PER_FIELD: ClassVar[dict[str, Bound]] = {
        "fov": Bound(0.0, 360.0, "degrees", lo_closed=True), "range": Bound(0.0, None, "m", lo_closed=True),
        "noise_base": non_negative("m"), "noise_per_m": non_negative("m/m")}
    SECTION: ClassVar[str] = "sensing"
    INFINITE: ClassVar[tuple[str, ...]] = ("range",)

    def __post_init__(self) -> None:
        self._check()
        check_bool("sensing.occlusion", self.occlusion)
        check_number("sensing.occluder_radius", self.occluder_radius, positive("m"))
        check_number("sensing.max_age", self.max_age, positive("s"))

    @property
    def noisy(self) -> bool:
        """Some field may draw position noise."""
        return any(_max(getattr(self, n)) > 0 for n in ("noise_base", "noise_per_m"))


@dataclasses.dataclass(frozen=True)
class RadioSpec(_Section):
    """The team radio (docs/sensing.md): every ``period`` s each robot broadcasts a packet
    to its teammates; each packet reaches each teammate with probability ``quality``
    (independently per link and packet), ``latency`` s after it was sent. A packet carries
    the robot's pose, its own ball estimate and that estimate's age, its intention and,
    with ``message_dims = k``, k values the policy chooses (a learned message)."""

    period: float = 0.1
    """Time between two broadcasts of a robot, s (>= 0; 0: every control cycle)."""
    quality: Any = 1.0
    """Probability that a packet reaches a teammate, in [0, 1]; per field."""
    latency: Any = 0.0
    """Delay of a packet, s (>= 0); per field."""
    message_dims: int = 0
    """Learned message: k action dimensions per robot, values in [-1, 1], broadcast in the
    packets and observed by the teammates (``msg{k}_m{j}`` columns); at the motion level the
    last k of 6 + k action values, at the role level k discrete levels after the role
    (MultiDiscrete, see ``message_levels``)."""
    message_levels: int = 3
    """Role level: each message value is one of L levels evenly spaced in [-1, 1] (level l
    sends -1 + 2 l / (L - 1)); L >= 2. Unused at the motion level."""
    max_age: float = 10.0
    """Cap of the ``msg{k}_age`` observation columns, s (> 0)."""

    PER_FIELD: ClassVar[dict[str, Bound]] = {"quality": Bound(0.0, 1.0, "fraction of packets", lo_closed=True),
                                             "latency": non_negative("s")}
    SECTION: ClassVar[str] = "radio"

    def __post_init__(self) -> None:
        self._check()
        check_number("radio.period", self.period, non_negative("s"))
        if isinstance(self.message_dims, bool) or not isinstance(self.message_dims, (int, np.integer)):
            raise TypeError(f"radio.message_dims must be an int, got {self.message_dims!r}")
        check_number("radio.message_dims", self.message_dims, Bound(0, 16, "values", lo_closed=True))
        object.__setattr__(self, "message_dims", int(self.message_dims))
        if isinstance(self.message_levels, bool) or not isinstance(self.message_levels, (int, np.integer)):
            raise TypeError(f"radio.message_levels must be an int, got {self.message_levels!r}")
        check_number("radio.message_levels", self.message_levels, Bound(2, 256, "levels", lo_closed=True))
        object.__setattr__(self, "message_levels", int(self.message_levels))
        check_number("radio.max_age", self.max_age, positive("s"))


def _max(value: Any) -> float:
    if isinstance(value, PerField):
        return max(value.values)
    if isinstance(value, Uniform):
        return value.hi
    return float(value)


TEAM_KEYS = ("blue", "yellow")


@dataclasses.dataclass(frozen=True)
class PerTeam:
    """A section per team: ``blue`` and ``yellow`` (None: off for that team)."""

    blue: Any = None
    """The blue team's section, None: off."""
    yellow: Any = None
    """The yellow team's section, None: off."""

    def of(self, team: int) -> Any:
        return self.yellow if team else self.blue

    @property
    def any(self) -> bool:
        return self.blue is not None or self.yellow is not None

    def to_dict(self) -> dict[str, Any] | None:
        """Plain form: None (off), one dict (both teams alike) or {"blue": ..., "yellow": ...}."""
        if not self.any:
            return None
        if self.blue == self.yellow:
            return self.blue.to_dict()
        return {k: (None if s is None else s.to_dict()) for k, s in zip(TEAM_KEYS, (self.blue, self.yellow))}


def per_team(name: str, value: Any, spec_cls: type) -> PerTeam:
    """The `PerTeam` of option ``name`` from its user form (module doc)."""
    if isinstance(value, PerTeam):
        for s in (value.blue, value.yellow):
            if s is not None and not isinstance(s, spec_cls):
                raise TypeError(f"{name}: a team's section must be a {spec_cls.__name__} or a dict, got "
                                f"{type(s).__name__}")
        return value
    if value is None or value is False:
        return PerTeam()
    if isinstance(value, spec_cls):
        return PerTeam(value, value)
    if isinstance(value, dict):
        if value and set(value) <= set(TEAM_KEYS):
            return PerTeam(*(_section(f"{name}.{k}", value.get(k), spec_cls) for k in TEAM_KEYS))
        if set(value) & set(TEAM_KEYS):
            raise ValueError(f"{name}: give either per-team sections ('blue', 'yellow') or options for both teams, "
                             f"not a mix: {sorted(value)}")
        spec = _section(name, value, spec_cls)
        return PerTeam(spec, spec)
    raise TypeError(f"{name} must be None, a dict of options, a {spec_cls.__name__} or "
                    f"{{'blue': ..., 'yellow': ...}}, got {type(value).__name__}")


def _section(name: str, value: Any, spec_cls: type) -> Any:
    if value is None or isinstance(value, spec_cls):
        return value
    if not isinstance(value, dict):
        raise TypeError(f"{name} must be a dict of options or a {spec_cls.__name__}, got {type(value).__name__}")
    names = {f.name for f in dataclasses.fields(spec_cls)}
    unknown = sorted(set(value) - names)
    if unknown:
        raise TypeError(f"{name}: unknown key(s) {unknown}; valid: {sorted(names)}")
    return spec_cls(**value)


__all__ = ["SensingSpec", "RadioSpec", "PerTeam", "PerField", "Uniform", "resolve", "per_team", "OCCLUDER_RADIUS"]
