"""The environment's contracts with the teams that play in it: `TeamView`, `TeamPolicy`,
`ActionLayer`, and the registries that turn a name into a team or an action layer.

A **TeamPolicy** drives one team on all B fields of a `SoccerVectorEnv` at once:

    policy.reset(seed, team="blue", sizes=(5, 5), num_fields=B)   # once per env reset
    actions = policy.act(view)                                    # every control cycle

``act`` returns motion actions, float array (B, n, 6), in the normalised units of the env's
motion action space (`soccer_env.actions`): robot-frame velocity (vx, vy, omega) in [-1, 1]
of the limits, kick power, lob flag, dribbler flag.

An **ActionLayer** is an action level above the motion level (CAMBADA's role level,
`agents.cambada.role_layer`): the env hands it the controlled team's actions once per env
step and asks it for motion actions every control cycle (see `ActionLayer`).

A team that plays by roles may also say which role each robot played: ``roles_now()``
returning a `TeamRoles` (CAMBADA, the role level) gives it the role-level coordination
figure of `soccer_env.evaluation` (`team_roles` reads it; teams without it get None).

**Names.** ``make_team("chase")`` and ``make_action_layer("role", config)`` resolve names
through tables of ``"module:attribute"`` strings, imported on first use: ``import
soccer_env`` loads no team code, and the env package imports nothing from ``agents``,
``training`` or ``benchmarks``. `register_team` adds a name at run time.
"""

from __future__ import annotations

import dataclasses
import importlib
from typing import Any, Callable, Mapping, Protocol, runtime_checkable

import gymnasium
import numpy as np

VIEW_FIELDS: dict[str, str] = {
    "obs": "(B, n, obs_dim) float32: the robots' observation vectors (docs/api.md observation table).",
    "pos": "(B, n, 2) m: own robots' positions.",
    "yaw": "(B, n) rad: own robots' headings.",
    "vel": "(B, n, 3) (m/s, m/s, rad/s): own robots' velocities (vx, vy, omega).",
    "holding": "(B, n) bool: the robot's dribbler holds the ball.",
    "opp_pos": "(B, m, 2) m: opponents' positions.",
    "opp_yaw": "(B, m) rad: opponents' headings.",
    "ball_pos": "(B, 3) m: ball position.",
    "ball_vel": "(B, 3) m/s: ball velocity.",
    "phase": "(B,) int: game phase, index into `soccer_env.referee.PHASES`.",
    "restart_ours": "(B,) int: +1 our set piece, -1 theirs, 0 none.",
    "last_touch": "(B,) int: own robot that touched the ball last, -1 if an opponent or nobody.",
    "episode_start": "(B,) bool: the field's episode has just (re)started; clear per-field memory.",
    "touched": "(B, n) bool: the robot touched the ball since the last restart (a goal counts only once "
               "``rules.goal_touches`` own robots have; docs/rules.md R1).",
    "carried": "(B, n) m: straight-line distance the robot moved since its contact with the ball began (0 without "
               "contact; the ``rules.dribble_limit`` rule, docs/rules.md R3): its own odometry.",
    "perception": "`soccer_env.perception.Perception`: what each robot perceives itself (per observer: ball, "
                  "teammates, opponents, visibility and ages); full information without the sensing section.",
    "radio": "the team's radio: ``view.radio.channel(name, size)`` is a `soccer_env.comms.TeamRadio` for the team's "
             "own payloads with the radio section's period, packet loss and latency (lossless without it).",
    "sensing_noise": "(B, 2) (m, m/m): the sensing section's position-noise std at distance 0 and its growth per "
                     "metre in force on each field (``noise_base``, ``noise_per_m``); zeros without the section.",
}
"""The lazily computed values of a `TeamView`: name -> shape, units and meaning (team frame)."""

TRUE_STATE = ("ball_pos", "ball_vel", "opp_pos", "opp_yaw")
"""`TeamView` arrays that are the true world state, not what the robots perceive: under the
sensing section (``view.sensed``) reading them raises; a team that may use them anyway
(an oracle, an evaluation) calls ``view.true(name)``."""


class TeamView:
    """What a team may know on every field, in its own attacking frame (x towards the goal
    it attacks). Arrays have a leading field dimension B; n own robots, m opponents.

    The arrays of `VIEW_FIELDS` are computed on first access from ``sources`` (a team that
    ignores the state costs nothing) and cached for this view (one control cycle).
    Plain attributes: ``team`` ("blue"/"yellow"), ``num_fields`` (B), ``n``, ``m``,
    ``field`` (`FieldSpec`), ``dt`` (control period, s), ``sensed`` (the team plays under the
    sensing section), ``obs_features`` (names of the ``obs`` columns, including those the
    sections add; None if the view's maker does not say), ``sections`` (the team's own
    sections in plain form, ``{"sensing": dict | None, "radio": dict | None}``; None if
    not said), ``rules`` (the `soccer_env.config.RulesSpec` in force; None if not said). ``obs`` is the team's observation (perceived under the sections);
    ``perception`` what each robot perceives. Under sensing the true-state arrays
    (`TRUE_STATE`) raise AttributeError: decide from ``perception`` (or call `true`).
    """

    def __init__(self, team: str, num_fields: int, n: int, m: int, field: Any, dt: float,
                 sources: Mapping[str, Callable[[], np.ndarray]], sensed: bool = False,
                 obs_features: tuple[str, ...] | None = None, sections: dict | None = None,
                 rules: Any = None) -> None:
        self.team, self.num_fields, self.n, self.m, self.field, self.dt = team, num_fields, n, m, field, dt
        self.sensed, self.rules = sensed, rules
        self.obs_features, self.sections = obs_features, sections
        self._sources = sources

    @staticmethod
    def check_sources(sources: Mapping[str, Callable[[], np.ndarray]]) -> None:
        """Raise ValueError unless ``sources`` provides exactly the arrays of `VIEW_FIELDS`
        (call it once where the sources are built, not per view)."""
        if sources.keys() != VIEW_FIELDS.keys():
            missing, extra = sorted(VIEW_FIELDS.keys() - sources.keys()), sorted(sources.keys() - VIEW_FIELDS.keys())
            raise ValueError(f"TeamView sources: missing {missing}, unknown {extra}")

    def __getattr__(self, name: str) -> np.ndarray:
        if name in VIEW_FIELDS:
            return self._lazy(name)
        raise AttributeError(f"TeamView has no {name!r}; its arrays: {list(VIEW_FIELDS)}")

    def _lazy(self, name: str) -> Any:
        """The `VIEW_FIELDS` array ``name`` from its source, cached for this view (the true
        state under sensing raises AttributeError)."""
        if name in TRUE_STATE and self.__dict__.get("sensed"):
            raise AttributeError(f"TeamView.{name} is the true state, and team {self.team} plays under the sensing "
                                 f"section: decide from view.perception (what each robot perceives), or call "
                                 f"view.true({name!r}) for an oracle")
        value = self.__dict__["_sources"][name]()
        self.__dict__[name] = value
        return value

    def true(self, name: str) -> np.ndarray:
        """The true-state array ``name`` (`TRUE_STATE`) also under sensing (oracles, evaluation)."""
        if name not in TRUE_STATE:
            raise KeyError(f"{name!r} is not a true-state array; those are {TRUE_STATE}")
        key = "_true_" + name
        if key not in self.__dict__:
            self.__dict__[key] = self.__dict__["_sources"][name]()
        return self.__dict__[key]


class _ViewField:
    """A `VIEW_FIELDS` name on `TeamView`: a non-data descriptor that computes the array on
    first read (``TeamView._lazy``) and caches it in the view's ``__dict__`` (which later
    reads find first), without the failed lookup `TeamView.__getattr__` needs. An
    AttributeError it raises (the true state under sensing) reaches ``__getattr__``, which
    raises it again."""

    def __init__(self, name: str) -> None:
        self.name = name

    def __get__(self, view: Any, owner: type | None = None) -> Any:
        if view is None:
            return self
        return view._lazy(self.name)


for _name in VIEW_FIELDS:
    setattr(TeamView, _name, _ViewField(_name))
del _name


@runtime_checkable
class TeamPolicy(Protocol):
    """A team: resets once per env reset and acts for all robots on all fields."""

    def reset(self, seed: int | None, team: str, sizes: tuple[int, int], num_fields: int) -> None:
        """Prepare to play ``team`` with ``sizes`` = (own, opponent) robots on ``num_fields``."""

    def act(self, view: TeamView) -> np.ndarray:
        """Return (B, n, 6) motion actions for the team's robots."""


@runtime_checkable
class ActionLayer(Protocol):
    """An action level above the motion level, for one team on all B fields.

    Per env step the env calls ``check`` on the caller's actions, then ``decide`` once, then
    ``act`` on each of the step's control cycles; ``action_mask`` after every step.

    Attributes:
        action_space: the per-robot action space (created once, returned by identity).
        period: control cycles one decision lasts (one env step), >= 1.
    """

    action_space: gymnasium.Space
    period: int

    def reset(self, seed: int | None, team: str, sizes: tuple[int, int], num_fields: int) -> None:
        """Prepare for a new match, as `TeamPolicy.reset`."""

    def check(self, actions: Any, agents: list[str]) -> np.ndarray:
        """Validate (B, n) actions of the robots ``agents``; raise ValueError naming the
        agent and the field; return them as an array."""

    def decide(self, actions: np.ndarray) -> None:
        """Take checked actions as the decision for the coming ``period`` cycles."""

    def act(self, view: TeamView) -> np.ndarray:
        """(B, n, 6) motion actions for this control cycle."""

    def action_mask(self, view: TeamView) -> np.ndarray | None:
        """(B, n, K) bool: the actions available to each robot now, or None (no mask)."""


@dataclasses.dataclass(frozen=True)
class TeamRoles:
    """What a team that plays by roles says it is doing this cycle (the optional
    ``roles_now()`` of a TeamPolicy, read after each control step by
    `soccer_env.evaluation.MatchRecorder` for the role-level coordination figure).

    The arrays are (B, n), one row per field, one column per robot of the team; the roles
    are those that drove the step just played.
    """

    role: np.ndarray
    """(B, n) int: index of each robot's role into ``names``."""
    names: tuple[str, ...]
    """Role names; ``"striker"``, ``"passer"``, ``"receiver"`` and (optional) ``"replacer"``
    are the ones scored (CAMBADA's `agents.cambada.roles.ROLES`)."""
    pass_under_way: np.ndarray
    """(B, n) bool: the robot is passing (aligning or the ball has left): a Passer with
    this set is not going for the ball."""
    pass_in_flight: np.ndarray
    """(B, n) bool: a pass to this robot has left and it is catching it: a Receiver (or a
    Replacer: a set piece's pass) with this set is going for the ball."""

    def __post_init__(self) -> None:
        role = np.asarray(self.role)
        if role.ndim != 2 or not np.issubdtype(role.dtype, np.integer):
            raise ValueError(f"TeamRoles.role must be a (B, n) integer array, got {role.dtype} {role.shape}")
        for name in ("pass_under_way", "pass_in_flight"):
            a = np.asarray(getattr(self, name))
            if a.shape != role.shape or a.dtype != bool:
                raise ValueError(f"TeamRoles.{name} must be a (B, n) = {role.shape} bool array, got {a.dtype} "
                                 f"{a.shape}")
        if role.size and (role.min() < 0 or role.max() >= len(self.names)):
            raise ValueError(f"TeamRoles.role must index names (0..{len(self.names) - 1}), got values "
                             f"{role.min()}..{role.max()}")
        missing = {"striker", "passer", "receiver"} - set(self.names)
        if missing:
            raise ValueError(f"TeamRoles.names must include {sorted(missing)}, got {self.names}")


def team_roles(team: Any) -> TeamRoles | None:
    """``team.roles_now()`` when the team exposes its roles (None otherwise or when it
    returns None, e.g. before its first act); raises TypeError for anything but a `TeamRoles`."""
    get = getattr(team, "roles_now", None)
    if get is None:
        return None
    got = get()
    if got is not None and not isinstance(got, TeamRoles):
        raise TypeError(f"{type(team).__name__}.roles_now() must return a TeamRoles or None, got {type(got).__name__}")
    return got


def fill_sections(options: dict[str, Any], side: str, team: Any) -> dict[str, Any]:
    """``options`` (env options) with ``team``'s ``sections_needed`` (e.g. a `LearnedTeam`
    trained under sensing: its sections at full information) filled in for ``side`` ("blue"
    or "yellow") where the caller gave that side no section; the caller's sections win.
    Returns ``options`` itself when there is nothing to fill."""
    needed = getattr(team, "sections_needed", None)
    if not needed:
        return options
    from soccer_env.sensing import RadioSpec, SensingSpec, per_team

    t = 0 if side == "blue" else 1
    out = dict(options)
    for name, spec_cls in (("sensing", SensingSpec), ("radio", RadioSpec)):
        given = per_team(name, options.get(name), spec_cls)
        if needed.get(name) is None or given.of(t) is not None:
            continue
        out[name] = {side: needed[name], ("yellow" if t == 0 else "blue"): given.of(1 - t)}
    return out


TEAMS_BUILTIN: dict[str, str] = {
    "random": "agents.simple:RandomTeam",
    "static": "agents.simple:StaticTeam",
    "chase": "agents.simple:ChaseTeam",
    "cambada": "agents.cambada:CambadaTeam",
    "learned": "agents.learned:team_from_spec",
    "shipped": "agents.learned:shipped_team",
    "mix": "agents.mix:team_from_spec",
    "schema": "agents.schema:SchemaTeam",
    "keeper": "agents.styles:KeeperTeam.from_spec",
    "zonal": "agents.styles:ZonalTeam.from_spec",
}
"""Built-in team names -> ``"module:attribute"`` of a factory (imported on first use).
``"name:argument"`` calls ``factory(argument)``."""

ACTION_LAYERS_BUILTIN: dict[str, str] = {
    "role": "agents.cambada.role_layer:RoleLayer.from_config",
}
"""Action-level names (besides ``"motion"``) -> ``"module:attribute"`` of a factory
``factory(config: EnvConfig) -> ActionLayer`` (imported on first use)."""

_TEAMS: dict[str, Callable[..., TeamPolicy] | str] = dict(TEAMS_BUILTIN)
_LAYERS: dict[str, Callable[..., ActionLayer] | str] = dict(ACTION_LAYERS_BUILTIN)


def _resolve(target: Callable | str) -> Callable:
    if not isinstance(target, str):
        return target
    module, _, attr = target.partition(":")
    obj: Any = importlib.import_module(module)
    for part in attr.split("."):
        obj = getattr(obj, part)
    return obj


def register_team(name: str, factory: Callable[..., TeamPolicy] | str) -> None:
    """Make ``factory`` (a callable or a ``"module:attribute"`` string) available as
    ``opponent=name`` and everywhere a team name is accepted; ``"name:argument"`` calls
    ``factory(argument)``."""
    if not isinstance(name, str) or not name or ":" in name:
        raise ValueError(f"a team name must be a non-empty string without ':', got {name!r}")
    _TEAMS[name] = factory


def team_names() -> list[str]:
    """The registered team names."""
    return sorted(_TEAMS)


def make_team(spec: str | TeamPolicy) -> TeamPolicy:
    """A TeamPolicy from a registered name ("random", "chase", "static", "cambada", ...),
    a ``"name:argument"`` spec (``"learned:path/to/model.zip"``) or as given.

    Raises:
        ValueError: an unknown name. TypeError: an object without ``reset`` and ``act``.
    """
    if isinstance(spec, str):
        name, colon, argument = spec.partition(":")
        if name not in _TEAMS:
            raise ValueError(f"unknown team {spec!r}; known: {team_names()} (and 'learned:path/to/model.zip')")
        factory = _resolve(_TEAMS[name])
        return factory(argument) if colon else factory()
    if not isinstance(spec, TeamPolicy):
        raise TypeError(f"a team must be a name or have reset() and act(view), got {type(spec).__name__}")
    return spec


def register_action_layer(name: str, factory: Callable[..., ActionLayer] | str) -> None:
    """Make ``factory(config) -> ActionLayer`` available as ``action_level=name``."""
    if not isinstance(name, str) or not name or name == "motion":
        raise ValueError(f"an action level name must be a non-empty string other than 'motion', got {name!r}")
    _LAYERS[name] = factory


def action_levels() -> list[str]:
    """Names accepted as ``action_level``: "motion" and the registered layers."""
    return ["motion", *sorted(_LAYERS)]


def make_action_layer(name: str, config: Any) -> ActionLayer:
    """The `ActionLayer` registered as ``name``, built for ``config`` (an `EnvConfig`)."""
    if name not in _LAYERS:
        raise ValueError(f"unknown action_level {name!r}; known: {action_levels()}")
    layer = _resolve(_LAYERS[name])(config)
    if not isinstance(layer, ActionLayer):
        raise TypeError(f"action layer {name!r} lacks the ActionLayer methods: {type(layer).__name__}")
    return layer


__all__ = ["TeamView", "TeamPolicy", "ActionLayer", "TeamRoles", "team_roles", "fill_sections", "VIEW_FIELDS", "TRUE_STATE", "make_team", "register_team", "team_names",
           "make_action_layer", "register_action_layer", "action_levels", "TEAMS_BUILTIN",
           "ACTION_LAYERS_BUILTIN"]
