"""The schema team's options: one frozen dataclass, checked when built (docs/schema.md).

`SchemaParams.from_dict` takes a dict of option names; `SchemaParams.parse` a
``"name=value,name=value"`` string (the ``"schema:notify_time=0.2"`` team spec). Unknown
names and out-of-range values raise ValueError naming the option; non-numbers TypeError.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from soccer_env.checks import Bound, check_number


@dataclasses.dataclass(frozen=True)
class SchemaParams:
    """Tunables of `agents.schema.SchemaTeam` (units in brackets; team frame)."""

    notify_time: float = 0.1
    """Role protocol: a robot advocates (master) / acquires (supporter) a role this long
    after its first broadcast of the claim [s]."""
    claim_timeout: float = 0.5
    """A teammate's role claim heard longer ago than this is forgotten [s]."""
    yield_margin: float = 1.5
    """A master without the ball yields when a teammate is this much nearer the ball [m]."""
    pass_time: float = 1.5
    """After a pass the passer does not claim master again for this long [s]; the pass
    notice in its packets invites the receiver for as long."""
    vision_max_age: float = 1.5
    """Distributed vision: ball measurements older than this are not fused [s]."""
    vision_drift: float = 1.0
    """Growth of a ball measurement's standard deviation per second of age [m/s]."""
    vision_floor: float = 0.02
    """Smallest standard deviation of a ball measurement [m]."""
    shot_range: float = 9.0
    """Largest distance to the goal centre from which the master shoots [m]."""
    shot_clearance: float = 0.4
    """A shot is clear when its best path to the goal mouth passes every known opponent at
    this distance or more (ball radius 0.11 + robot radius 0.24, and a margin) [m]."""
    pass_min: float = 1.5
    """Shortest pass [m]."""
    pass_max: float = 8.0
    """Longest pass [m]."""
    pass_end_speed: float = 1.5
    """Speed the pass should arrive with at the receiver [m/s]."""
    dribble_margin: float = 0.8
    """The master passes or releases once its carry is within this of the dribble limit [m]."""
    support_distance: float = 2.5
    """The first supporter's distance ahead of and beside the ball [m]."""
    behind: float = 0.5
    """Approach point behind the ball on the aim line [m]."""
    carry_speed: float = 0.75
    """Dribbling speed, fraction of the robot's top speed."""
    forward_pass: float = 1.5
    """Once a goal would count, a holder out of shot range and not pressed passes only to a
    teammate in shot range at least this much further forward (x) than itself [m]."""
    release_margin: float = 0.35
    """Within this of the dribble limit (plus the braking distance) the holder kicks at once,
    wherever it faces within 100 degrees, without waiting for a clear line [m]."""
    release_distance: float = 2.0
    """A release (near the dribble limit, nobody to pass to) pushes the ball this far into
    the open forward direction, for the master to catch again [m]."""
    press_distance: float = 1.0
    """An opponent this near the holder presses it: it passes, shoots or kicks long now [m]."""
    long_kick: float = 7.0
    """Length of the long kick upfield (no pass, no shot, pressed or near the dribble
    limit), lobbed over an opponent in its way [m]."""

    _RANGES = {  # name -> (low, high, low_open)
        "notify_time": (0.0, 5.0, False), "claim_timeout": (0.0, 10.0, True), "yield_margin": (0.0, 20.0, False),
        "pass_time": (0.0, 10.0, False), "vision_max_age": (0.0, 60.0, True), "vision_drift": (0.0, 10.0, False),
        "vision_floor": (0.0, 1.0, True), "shot_range": (0.0, 30.0, False),
        "shot_clearance": (0.0, 3.0, False), "pass_min": (0.0, 30.0, False),
        "pass_max": (0.0, 30.0, True), "pass_end_speed": (0.0, 8.0, False), "dribble_margin": (0.0, 3.0, False),
        "support_distance": (0.5, 10.0, False), "behind": (0.0, 2.0, False), "carry_speed": (0.0, 1.0, True),
        "forward_pass": (0.0, 30.0, False), "release_margin": (0.0, 3.0, False),
        "release_distance": (0.5, 10.0, False), "press_distance": (0.0, 5.0, False), "long_kick": (1.0, 30.0, False),
    }

    def __post_init__(self) -> None:
        for name, (lo, hi, lo_open) in self._RANGES.items():
            value = getattr(self, name)
            check_number(f"schema option {name}", value, Bound(lo, hi, lo_closed=not lo_open))
            object.__setattr__(self, name, float(value))
        if self.pass_min >= self.pass_max:
            raise ValueError(f"schema options: pass_min ({self.pass_min}) must be below pass_max ({self.pass_max})")

    @classmethod
    def names(cls) -> list[str]:
        return [f.name for f in dataclasses.fields(cls)]

    @classmethod
    def from_dict(cls, options: dict[str, Any] | None) -> SchemaParams:
        """Options by name (None: the defaults); unknown names raise ValueError."""
        if options is None:
            return cls()
        if not isinstance(options, dict):
            raise TypeError(f"schema options must be a dict, got {type(options).__name__}")
        unknown = sorted(set(options) - set(cls.names()))
        if unknown:
            raise ValueError(f"unknown schema option(s) {unknown}; known: {cls.names()}")
        return cls(**options)

    @classmethod
    def parse(cls, text: str) -> SchemaParams:
        """``"name=value,name=value"`` -> SchemaParams (values are numbers)."""
        options: dict[str, Any] = {}
        for item in filter(None, (s.strip() for s in text.split(","))):
            name, eq, value = item.partition("=")
            if not eq:
                raise ValueError(f"schema option {item!r}: write name=value")
            try:
                options[name.strip()] = float(value)
            except ValueError:
                raise ValueError(f"schema option {name.strip()}: {value!r} is not a number") from None
        return cls.from_dict(options)


__all__ = ["SchemaParams"]
