"""The info dicts of `SoccerParallelEnv` and `SingleRobotEnv`: numeric (default) or rich.

``info_format="numeric"`` (the default) gives flat dicts whose values are numpy arrays
(shape (2,) or (K,)) or numpy scalars (``np.int64``, ``np.float64``: shape ()) of a fixed
shape and dtype under a fixed set of keys, the same at ``reset()`` and at every
step, so that libraries which turn infos into tensors or specs (TorchRL's
``PettingZooWrapper`` and BenchMARL on it, Tianshou's ``Collector``, Gymnasium's vector
envs) take them as they are:

* ``score`` int64 (2,), ``phase`` int64 (), ``clock`` float64 ();
* ``event_<name>`` int64 (2,) for every name in `soccer_env.EVENTS`;
* ``reward_<term>`` float64 () for every term of `soccer_env.RewardSpec`;
* ``action_mask`` int8 (K,) at the role level.

`INFO_KEYS` describes each one (the docs/api.md table is generated from it,
`soccer_env.docs.infos_table`).
``info_format="rich"`` keeps the readable form: ``events`` (a list of
``{"event", "team", "count"}``; a dict name -> [blue, yellow] in `SingleRobotEnv`),
``score`` (a list), ``phase`` (the name), ``clock`` (a float), ``reward_terms`` (a dict of the
computed terms) and ``action_mask``.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from soccer_env.config import RewardSpec
from soccer_env.referee import EVENTS

INFO_FORMATS: tuple[str, ...] = ("numeric", "rich")
"""Values of the ``info_format`` option."""
OBSERVATION_FORMATS: tuple[str, ...] = ("box", "dict")
"""Values of the ``observation_format`` option (``"dict"``: role level only)."""

REWARD_TERMS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(RewardSpec))
"""The reward terms, in `RewardSpec` order; each is an info key ``reward_<term>``."""
EVENT_KEYS: tuple[str, ...] = tuple(f"event_{e}" for e in EVENTS)
REWARD_KEYS: tuple[str, ...] = tuple(f"reward_{t}" for t in REWARD_TERMS)


@dataclasses.dataclass(frozen=True)
class InfoKey:
    """One key of the numeric infos."""

    name: str
    dtype: type
    shape: str
    """``"()"``, ``"(2,)"`` ([blue, yellow]) or ``"(K,)"`` (K actions of the role level)."""
    meaning: str


def _event_meaning(name: str) -> str:
    return f"`{name}` events this step, [blue, yellow]"


INFO_KEYS: tuple[InfoKey, ...] = (
    InfoKey("score", np.int64, "(2,)", "goals so far, [blue, yellow]"),
    InfoKey("phase", np.int64, "()", "game phase, index into `soccer_env.PHASES`"),
    InfoKey("clock", np.float64, "()", "match clock, s"),
    *(InfoKey(k, np.int64, "(2,)", _event_meaning(e)) for k, e in zip(EVENT_KEYS, EVENTS)),
    *(InfoKey(k, np.float64, "()", f"this robot's `{t}` reward term before weighting, summed over the step "
                                   f"(0 at reset{'' if t == 'goal' else ' and while its weight is 0'})")
      for k, t in zip(REWARD_KEYS, REWARD_TERMS)),
    InfoKey("action_mask", np.int8, "(K,)", "role level only: 1 = the role is available now (8 roles, 9 with "
                                            "`role_auto`)"),
)
"""Every key of the numeric infos, in order (``action_mask`` only at the role level)."""


def check_formats(info_format: str, observation_format: str, role_level: bool) -> None:
    """Validate the two format options of the PettingZoo and single-robot front ends."""
    if info_format not in INFO_FORMATS:
        raise ValueError(f"info_format must be one of {INFO_FORMATS}, got {info_format!r}")
    if observation_format not in OBSERVATION_FORMATS:
        raise ValueError(f"observation_format must be one of {OBSERVATION_FORMATS}, got {observation_format!r}")
    if observation_format == "dict" and not role_level:
        raise ValueError("observation_format='dict' (observation + action_mask) needs action_level='role': "
                         "the motion level has no action mask")


def numeric_common(score: np.ndarray, phase: int, clock: float, events: np.ndarray) -> dict[str, Any]:
    """The keys every robot shares: score, phase, clock and the ``event_*`` counts (fresh
    arrays; the scalars are numpy scalars).

    Args:
        score: (2,) goals [blue, yellow]. phase: index into `PHASES`. clock: s.
        events: (len(EVENTS), 2) counts this step.
    """
    out = {"score": np.array(score, dtype=np.int64), "phase": np.int64(phase), "clock": np.float64(clock)}
    out.update(zip(EVENT_KEYS, np.array(events, dtype=np.int64)))
    return out


def reward_matrix(terms: dict, agents: int) -> np.ndarray:
    """(agents, len(REWARD_TERMS)) float64 of the computed terms (``name -> (agents,)``),
    0 for the terms that were not computed."""
    out = np.zeros((len(REWARD_TERMS), agents))
    for t, name in enumerate(REWARD_TERMS):
        if name in terms:
            out[t] = terms[name]
    return out.T


def numeric_infos(common: dict[str, Any], rewards: np.ndarray) -> list[dict[str, Any]]:
    """One info per row of a `reward_matrix`: ``common`` and that agent's ``reward_*`` keys."""
    out = []
    for row in rewards:
        info = common.copy()
        info.update(zip(REWARD_KEYS, row))
        out.append(info)
    return out


__all__ = ["INFO_FORMATS", "OBSERVATION_FORMATS", "INFO_KEYS", "InfoKey", "REWARD_TERMS", "EVENT_KEYS",
           "REWARD_KEYS", "check_formats", "numeric_common", "reward_matrix", "numeric_infos"]
