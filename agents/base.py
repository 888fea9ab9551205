"""The TeamPolicy protocol every team implements, and the view a team acts on.

A TeamPolicy drives one team on all B fields of a `SoccerVectorEnv` at once:

    policy.reset(seed, team="blue", sizes=(5, 5), num_fields=B)   # once per env reset
    actions = policy.act(view)                                    # every control step

``act`` returns motion actions, float array (B, n, 6), in the same normalised units as
the env's motion action space (see `soccer_env.actions`): robot-frame velocity
(vx, vy, omega) in [-1, 1] of the limits, kick power, lob flag, dribbler flag.
"""

from __future__ import annotations

from typing import Any, Callable, Protocol, runtime_checkable

import numpy as np


class TeamView:
    """What a team may know on every field, in its own attacking frame (x towards the
    goal it attacks). Arrays have a leading field dimension B; n own robots, m opponents.

    Attributes are computed on first access (a team that ignores the state costs nothing):

    * ``obs`` (B, n, obs_dim) float32: the observation vectors;
    * ``pos`` (B, n, 2) m, ``yaw`` (B, n) rad, ``vel`` (B, n, 3) (m/s, m/s, rad/s),
      ``holding`` (B, n) bool: own robots;
    * ``opp_pos`` (B, m, 2) m, ``opp_yaw`` (B, m) rad: opponents;
    * ``ball_pos`` (B, 3) m, ``ball_vel`` (B, 3) m/s;
    * ``phase`` (B,) int index into `soccer_env.referee.PHASES`; ``restart_ours`` (B,)
      +1 our set piece, -1 theirs, 0 none;
    * ``episode_start`` (B,) bool: the field's episode has just (re)started, clear
      per-field memory;
    * ``role_mask`` (B, n, R) bool: the CAMBADA roles (`agents.cambada.ROLES`) available to
      each robot now, by the rules of `SoccerVectorEnv.role_masks` (what the role action
      level's ``action_mask`` holds).

    Plain attributes: ``team`` ("blue"/"yellow"), ``num_fields`` (B), ``n``, ``m``,
    ``field`` (`FieldSpec`), ``dt`` (control period, s).
    The structured arrays carry the same (full) information as the observation vectors;
    perception wrappers give less.
    """

    _LAZY = ("obs", "pos", "yaw", "vel", "holding", "opp_pos", "opp_yaw", "ball_pos", "ball_vel", "phase",
             "restart_ours", "episode_start", "role_mask")

    def __init__(self, team: str, num_fields: int, n: int, m: int, field: Any, dt: float,
                 source: Callable[[str], np.ndarray]) -> None:
        self.team, self.num_fields, self.n, self.m, self.field, self.dt = team, num_fields, n, m, field, dt
        self._source = source

    def __getattr__(self, name: str) -> np.ndarray:
        if name in TeamView._LAZY:
            value = self._source(name)
            setattr(self, name, value)
            return value
        raise AttributeError(name)


@runtime_checkable
class TeamPolicy(Protocol):
    """A team: resets once per env reset and acts for all robots on all fields."""

    def reset(self, seed: int | None, team: str, sizes: tuple[int, int], num_fields: int) -> None:
        """Prepare to play ``team`` with ``sizes`` = (own, opponent) robots on ``num_fields``."""

    def act(self, view: TeamView) -> np.ndarray:
        """Return (B, n, 6) motion actions for the team's robots."""


_REGISTRY: dict[str, Callable[[], TeamPolicy]] = {}


def register_team(name: str, factory: Callable[..., TeamPolicy]) -> None:
    """Make ``factory`` available as ``opponent=name`` and in ``play_match``.

    ``"name:argument"`` calls ``factory(argument)`` (e.g. ``"learned:runs/x/model.zip"``).
    """
    _REGISTRY[name] = factory


def make_team(spec: str | TeamPolicy) -> TeamPolicy:
    """A TeamPolicy from a registered name ("random", "chase", "static", ...), a
    ``"name:argument"`` spec (``"learned:path/to/model.zip"``) or as given."""
    if isinstance(spec, str):
        import agents.cambada  # noqa: F401  (registers the built-in teams)
        import agents.learned  # noqa: F401
        import agents.mix  # noqa: F401
        import agents.simple  # noqa: F401

        name, colon, argument = spec.partition(":")
        if name not in _REGISTRY:
            raise ValueError(f"unknown team {spec!r}; known: {sorted(_REGISTRY)} "
                             "(and 'learned:path/to/model.zip')")
        return _REGISTRY[name](argument) if colon else _REGISTRY[name]()
    if not isinstance(spec, TeamPolicy):
        raise TypeError(f"a team must be a name or have reset() and act(view), got {type(spec).__name__}")
    return spec
