"""The CAMBADA team's tunable parameters: one frozen, nested dataclass.

`CambadaParams` groups the options by layer (``coordination``, ``striker``, ``support``,
``setplays``) plus the ``formation`` name. Runtime objects (robot spec, time-to-ball model)
are not parameters: they are keywords of `agents.cambada.CambadaTeam`. What the robots
perceive and how their radio behaves are not CAMBADA's either: they are the env's
``sensing`` and ``radio`` sections (`soccer_env.sensing`); the old ``radio`` section
(``radio_quality`` etc.) is an error naming them.

`CambadaParams.from_dict` takes nested section dicts, flat leaf names (a leaf name that is
unique across sections, e.g. ``{"tackle": False}``) or ``<section>_<leaf>`` names
(``{"striker_tackle": False}``), which is what env configs and trained checkpoints store.
Values are checked when a dataclass is built; errors name the option.
"""

from __future__ import annotations

import dataclasses
import math
import pathlib
from typing import Any

from agents.cambada.coordination import check_strategy
from soccer_env.checks import Bound, check_bool, check_number


def _number(owner: str, name: str, value: Any, low: float = -math.inf, high: float = math.inf,
            low_open: bool = False) -> float:
    """``value`` as a float in [low, high] (or (low, high] with ``low_open``), checked as the
    env checks its own options (`soccer_env.checks`): TypeError for a non-number, ValueError
    for a value not finite or out of range, naming ``owner.name``."""
    bound = Bound(None if low == -math.inf else low, None if high == math.inf else high, lo_closed=not low_open)
    check_number(f"cambada option {owner}.{name}", value, bound)
    return float(value)


def _flag(owner: str, name: str, value: Any) -> bool:
    check_bool(f"cambada option {owner}.{name}", value)
    return bool(value)


def _set(obj: Any, name: str, value: Any) -> None:
    object.__setattr__(obj, name, value)  # normalising a frozen dataclass's own field


@dataclasses.dataclass(frozen=True)
class CoordinationParams:
    """Who goes for the ball, and the coach."""

    strategy: str = "implicit+belief"
    """`coordination.STRATEGIES`: "implicit+belief" (perception where a robot sees, radio
    where it does not), "implicit" (own perception only) or "explicit" (announced times over
    the radio only)."""
    hysteresis: float = 0.3
    """Credit for the last Striker in the time-to-ball comparison, s (>= 0)."""
    coach_period: float = 1.0
    """Time between two positioning assignments by the coach, s (> 0)."""
    full_information: bool = False
    """Decisions read the true ball and opponents (``TeamView.true``) even under the env's
    sensing section (an oracle: the behaviour of before partial observability); perception
    and the world model still perceive. False: every decision reads the team's own estimates
    (`cycle.Cycle`), equal to the truth without the sensing section."""

    def __post_init__(self) -> None:
        check_strategy(self.strategy)
        _set(self, "hysteresis", _number("coordination", "hysteresis", self.hysteresis, 0.0))
        _set(self, "coach_period", _number("coordination", "coach_period", self.coach_period, 0.0, low_open=True))
        _set(self, "full_information", _flag("coordination", "full_information", self.full_information))


@dataclasses.dataclass(frozen=True)
class StrikerParams:
    """The Striker's shot, poke kick, lob and tackle (`striker`)."""

    shot_range: float = 20.0
    """Largest distance from the shot aim point for a flat shot, m (> 0); a loose ball is
    poked at goal up to 4 m further."""
    shot_clearance: float = 0.45
    """A shot needs its path this far from every opponent, m (>= 0)."""
    poke_angle: float = 20.0
    """A loose ball in the kick zone is kicked at once when the aim point lies within this
    angle of the heading (and the path is clear), degrees, in [0, 180]."""
    empty_goal_lob: float = 24.0
    """With no opponent within 2.5 m of the centre of the goal attacked, the Striker holding
    the ball lobs at it from up to this distance, m (>= 0); with the goal guarded, 12.5 m
    (a full-power lob flies ~10.8 m over the robots and rolls on)."""
    tackle: bool = True
    """Go for a ball an opponent holds facing the ball (not the goal), so a side-on contact
    puts it in our kick zone: the hold breaks and the fight kick sends it away."""

    def __post_init__(self) -> None:
        _set(self, "shot_range", _number("striker", "shot_range", self.shot_range, 0.0, low_open=True))
        _set(self, "shot_clearance", _number("striker", "shot_clearance", self.shot_clearance, 0.0))
        _set(self, "poke_angle", _number("striker", "poke_angle", self.poke_angle, 0.0, 180.0))
        _set(self, "empty_goal_lob", _number("striker", "empty_goal_lob", self.empty_goal_lob, 0.0))
        _set(self, "tackle", _flag("striker", "tackle", self.tackle))


@dataclasses.dataclass(frozen=True)
class SupportParams:
    """Supporters (`support`)."""

    guards: bool = True
    """While an opponent is at the ball in open play, the supporters closest to them stand on
    the line from the ball to our goal to block the shot."""
    guard_distances: tuple[float, ...] = (1.2, 2.6)
    """Distances of the guard spots from the ball along that line, m (> 0; one per guard)."""

    def __post_init__(self) -> None:
        _set(self, "guards", _flag("support", "guards", self.guards))
        d = self.guard_distances
        if isinstance(d, (str, bytes)) or not hasattr(d, "__len__") or not len(d):
            raise ValueError(f"cambada option support.guard_distances must be a non-empty sequence of "
                             f"distances, got {d!r}")
        _set(self, "guard_distances", tuple(_number("support", "guard_distances", x, 0.0, low_open=True) for x in d))


@dataclasses.dataclass(frozen=True)
class SetPlayParams:
    """Our set plays and the lay-off-and-volley play (`setplay`)."""

    open_setplays: bool = True
    """At our throw-ins, goal kicks and free kicks deep in our half the Toucher clears the
    ball at full power to the most open spot ``open_spot_distance`` away (`setplays.open_spot`,
    chosen when the set piece is called; the Replacer heads there) instead of pushing it 2 m
    towards the attacked goal, where the opponents wait round the circle."""
    open_spot_distance: float = 8.0
    """Distance of that open spot from the ball, m (> 0)."""
    replacer_wait: float = 4.0
    """The Toucher pushes once its Replacer is within 0.8 m of its spot, or after this long
    into the set piece, s (>= 0; the rules give 7 s)."""
    volley: bool = True
    """At our free kicks and throw-ins with their goal unguarded, the lay-off-and-volley play
    (`setplays.volley_spot`): the Replacer waits 2.5 m from the ball facing the goal, the
    Toucher pushes the ball just in front of its mouth and the Replacer lobs it first time."""
    protect_volley: bool = False
    """Role overrides (``CambadaTeam.act(view, roles=...)``) do not apply on a field while its
    volley is live, so a learned coordination layer cannot break the set play off."""

    def __post_init__(self) -> None:
        _set(self, "open_setplays", _flag("setplays", "open_setplays", self.open_setplays))
        _set(self, "open_spot_distance", _number("setplays", "open_spot_distance", self.open_spot_distance, 0.0,
                                                 low_open=True))
        _set(self, "replacer_wait", _number("setplays", "replacer_wait", self.replacer_wait, 0.0))
        _set(self, "volley", _flag("setplays", "volley", self.volley))
        _set(self, "protect_volley", _flag("setplays", "protect_volley", self.protect_volley))


@dataclasses.dataclass(frozen=True)
class CambadaParams:
    """Every tunable of the CAMBADA team, by layer (see module doc)."""

    formation: str = "balanced"
    """Formation file of the coach's strategic positioning (`formation.available()`:
    "balanced", "defensive", "attacking")."""
    coordination: CoordinationParams = dataclasses.field(default_factory=CoordinationParams)
    """Who goes for the ball (strategy, hysteresis) and the coach's period."""
    striker: StrikerParams = dataclasses.field(default_factory=StrikerParams)
    """The Striker."""
    support: SupportParams = dataclasses.field(default_factory=SupportParams)
    """Supporters."""
    setplays: SetPlayParams = dataclasses.field(default_factory=SetPlayParams)
    """Our set plays."""

    def __post_init__(self) -> None:
        from agents.cambada.formation import available

        if self.formation not in available():
            raise ValueError(f"cambada option formation must be one of {available()}, got {self.formation!r}")
        for name, cls in _SECTIONS.items():
            if not isinstance(getattr(self, name), cls):
                raise ValueError(f"cambada option {name} must be a {cls.__name__}, got {getattr(self, name)!r}")

    @classmethod
    def from_dict(cls, d: dict | None) -> CambadaParams:
        """Parameters from ``d``: section names mapping to dicts of their fields
        (``{"striker": {"tackle": False}}``), leaf names unique across sections
        (``{"tackle": False}``), ``<section>_<leaf>`` (``{"striker_tackle": False}``) and
        ``formation``. Unset options keep their defaults. ValueError names an unknown,
        ambiguous, repeated or badly valued option, and the env's radio section for the
        removed ``radio`` options."""
        if d is None:
            return cls()
        if isinstance(d, CambadaParams):
            return d
        if not isinstance(d, dict):
            raise ValueError(f"cambada options must be a dict, got {d!r}")
        top: dict[str, Any] = {}
        sections: dict[str, dict[str, Any]] = {name: {} for name in _SECTIONS}
        for key, value in d.items():
            _removed(key)
            if key == "formation":
                top[key] = value
            elif key in _SECTIONS:
                if not isinstance(value, dict):
                    raise ValueError(f"cambada option {key!r} is a section: give a dict of "
                                     f"{_leaves(key)}, got {value!r}")
                for leaf, v in value.items():
                    if leaf not in _leaves(key):
                        raise ValueError(f"unknown cambada option {key}.{leaf}; {key} has {_leaves(key)}")
                    _put(sections[key], leaf, v, f"{key}.{leaf}")
            else:
                section, leaf = _locate(key)
                _put(sections[section], leaf, value, key)
        return cls(**top, **{name: _SECTIONS[name](**kw) for name, kw in sections.items()})

    @classmethod
    def parse(cls, text: str) -> CambadaParams:
        """Parameters from a ``"key=value,key=value"`` string, the argument of the
        ``"cambada:..."`` team spec (``make_team("cambada:strategy=explicit,formation=defensive")``).

        A key is dotted into its section (``coordination.strategy``, ``striker.tackle``) or
        any flat name `from_dict` accepts (``formation``, ``tackle``, ``striker_tackle``).
        A value is ``true``/``false``, a number, a bracketed list of numbers
        (``support.guard_distances=[1.0,2.0]``) or else a string. An empty string gives
        the defaults. ValueError for anything wrong, naming the valid options (a value of
        the wrong type, TypeError from the checks, is reported as ValueError too)."""
        if not isinstance(text, str):
            raise ValueError(f"cambada spec must be a string, got {text!r}")
        options: dict[str, Any] = {}
        seen: set[str] = set()
        for item in _split_items(text):
            key, eq, value = (s.strip() for s in item.partition("="))
            if not eq or not key:
                raise ValueError(f"cambada spec item {item!r}: write key=value (e.g. strategy=explicit); valid keys: "
                                 f"{_dotted_names()}")
            if key in seen:
                raise ValueError(f"cambada spec key {key!r} given twice")
            seen.add(key)
            section, dot, leaf = key.partition(".")
            if dot:
                if section not in _SECTIONS or "." in leaf:
                    raise ValueError(f"unknown cambada option {key!r}; valid keys: {_dotted_names()}")
                if leaf not in _leaves(section):
                    raise ValueError(f"unknown cambada option {key!r}; {section} has {_leaves(section)}")
                options.setdefault(section, {})
                if not isinstance(options[section], dict):
                    raise ValueError(f"cambada spec key {key!r}: {section} given as a value too")
                options[section][leaf] = _spec_value(value)
            else:
                if key in _SECTIONS:
                    raise ValueError(f"cambada option {key!r} is a section: give its options as {key}.<option>, one "
                                     f"of {_leaves(key)}")
                if key not in CambadaParams.option_names():
                    raise ValueError(f"unknown cambada option {key!r}; valid keys: {_dotted_names()} (or a leaf "
                                     f"name alone when unique, e.g. tackle, or <section>_<leaf>)")
                options[key] = _spec_value(value)
        try:
            return cls.from_dict(options)
        except TypeError as err:
            raise ValueError(f"cambada spec {text!r}: {err}") from None

    def to_dict(self) -> dict:
        """Nested dict of every option (sections as dicts, guard distances as a list), the
        inverse of `from_dict`."""
        out = dataclasses.asdict(self)
        out["support"]["guard_distances"] = list(out["support"]["guard_distances"])
        return out

    @staticmethod
    def option_names() -> list[str]:
        """Every accepted flat name: ``formation``, the section names, the leaf names
        unique across sections and ``<section>_<leaf>``."""
        names = ["formation", *_SECTIONS]
        for section in _SECTIONS:
            for leaf in _leaves(section):
                if _owners(leaf) == [section]:
                    names.append(leaf)
                names.append(f"{section}_{leaf}")
        return sorted(set(names))


_SECTIONS: dict[str, type] = {"coordination": CoordinationParams, "striker": StrikerParams,
                              "support": SupportParams, "setplays": SetPlayParams}

_RADIO_LEAVES = ("quality", "latency", "period")
"""The leaves of CAMBADA's former ``radio`` section (now the env's radio section)."""


def _removed(key: str) -> None:
    """ValueError for an option of the removed ``radio`` section, naming the env's."""
    if key == "radio" or key in _RADIO_LEAVES or (key.startswith("radio_") and key[6:] in _RADIO_LEAVES):
        raise ValueError(f"cambada option {key!r} is gone: CAMBADA's radio is the env's radio section now; give "
                         "radio={'quality': ..., 'latency': ..., 'period': ...} to the env (soccer_env.vector_env, "
                         "play_match, EnvConfig; per team {'blue': {...}, 'yellow': {...}}, soccer_env.sensing.RadioSpec)")


def _leaves(section: str) -> list[str]:
    return [f.name for f in dataclasses.fields(_SECTIONS[section])]


def _owners(leaf: str) -> list[str]:
    return [s for s in _SECTIONS if leaf in _leaves(s)]


def _locate(key: str) -> tuple[str, str]:
    """(section, leaf) of a flat option name; ValueError naming it when unknown or ambiguous."""
    owners = _owners(key)
    if len(owners) == 1:
        return owners[0], key
    if len(owners) > 1:
        raise ValueError(f"cambada option {key!r} is ambiguous (in {owners}); give it as a section dict")
    for section in _SECTIONS:
        prefix = section + "_"
        if key.startswith(prefix) and key[len(prefix):] in _leaves(section):
            return section, key[len(prefix):]
    raise ValueError(f"unknown cambada option {key!r}; valid options: {CambadaParams.option_names()}")


def _dotted_names() -> list[str]:
    """Every option as ``section.leaf`` (and ``formation``): the keys of `CambadaParams.parse`."""
    return ["formation", *(f"{s}.{leaf}" for s in _SECTIONS for leaf in _leaves(s))]


def _split_items(text: str) -> list[str]:
    """``text`` split at commas outside brackets; empty items dropped."""
    items, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        if ch == "[":
            depth += 1
        elif ch == "]":
            depth -= 1
            if depth < 0:
                raise ValueError(f"cambada spec {text!r}: unbalanced ']'")
        elif ch == "," and depth == 0:
            items.append(text[start:i])
            start = i + 1
    if depth:
        raise ValueError(f"cambada spec {text!r}: unbalanced '['")
    items.append(text[start:])
    return [s.strip() for s in items if s.strip()]


def _spec_value(text: str) -> Any:
    """A spec value: true/false, a number, a bracketed list of numbers, else the string."""
    low = text.lower()
    if low in ("true", "false"):
        return low == "true"
    if text.startswith("[") and text.endswith("]"):
        return [_spec_value(s.strip()) for s in text[1:-1].split(",") if s.strip()]
    try:
        return float(text)
    except ValueError:
        return text


def _put(section: dict, leaf: str, value: Any, given_as: str) -> None:
    if leaf in section:
        raise ValueError(f"cambada option {given_as!r} given twice")
    section[leaf] = value


DOC = pathlib.Path(__file__).resolve().parents[2] / "docs" / "cambada.md"
"""The page whose ``cambada_options`` block is generated from `CambadaParams`."""


def options_table() -> str:
    """Markdown table of every CAMBADA option (name, default, meaning), from the dataclasses."""
    from soccer_env.docs import option_rows

    return "\n".join(["| option | default | meaning |", "|---|---|---|", *option_rows(CambadaParams)])


def render_doc(text: str) -> str:
    """``text`` (docs/cambada.md) with its ``cambada_options`` block regenerated."""
    from soccer_env.docs import replace_block

    return replace_block(text, "cambada_options", options_table(), DOC.name)


__all__ = ["CambadaParams", "CoordinationParams", "SetPlayParams", "StrikerParams", "SupportParams",
           "options_table", "render_doc"]


if __name__ == "__main__":  # python -m agents.cambada.params --write
    import sys

    if "--write" in sys.argv[1:]:
        DOC.write_text(render_doc(DOC.read_text()))
        print(f"updated {DOC}")
    else:
        print(options_table())
