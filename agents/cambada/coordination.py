"""Who goes for the ball: the three coordination strategies (docs/domain.md §4).

All three end in the same rule (`roles.implicit_striker`): robot i goes for the ball
when its own predicted time is the smallest of the times it *knows* for its teammates.
They differ only in what robot i knows about teammate j (`knowledge`):

* ``explicit``: the time j announced over the radio (its own prediction when it sent it),
  compared with the robot's own last announcement (the team broadcasts in the same radio
  period, so with a lossless radio every robot compares the same numbers). A teammate
  whose packets did not arrive is unknown, so a robot that hears nothing assumes it is
  the one and goes (the seed's explicit scheme relies on the radio alone: there is no
  other source for a teammate's time).
* ``implicit``: the time robot i predicts itself for each teammate it perceives (field
  of view, range, noise), from its own perception only; no radio.
* ``implicit+belief``: as implicit for the teammates it perceives; for the others, the
  time it predicts from the state they reported over the radio (their own pose and
  velocity), extrapolated by the packet's age; for a teammate it both perceives and hears,
  the time from the two estimates fused by inverse variance (``fused``; the world model's
  `worldmodel.fuse`). The seed uses perception alone for robots in view; fusing is our
  choice: a teammate's report of its own localisation is usually more precise than a
  distant sighting, and ignoring it made belief exchange fall below explicit coordination
  at full information.

Teammates a robot knows nothing about cannot compete in its decision, so limited
information makes several robots go at once (two "Strikers"), never none.
"""

from __future__ import annotations

import numpy as np

STRATEGIES: tuple[str, ...] = ("explicit", "implicit", "implicit+belief")


def check_strategy(name: str) -> str:
    if name not in STRATEGIES:
        raise ValueError(f"unknown coordination strategy {name!r}; choose one of {STRATEGIES}")
    return name


def knowledge(strategy: str, own: np.ndarray, perceived: np.ndarray | None = None, sees: np.ndarray | None = None,
              announced: np.ndarray | None = None, reported: np.ndarray | None = None,
              heard: np.ndarray | None = None, fused: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Each robot's view of its teammates' times to the ball under ``strategy``.

    Args (B fields, n robots; ``[b, i, j]`` is robot i's view of teammate j):
        own: (B, n) every robot's prediction of its own time, s.
        perceived: (B, n, n) time robot i predicts for teammate j from its perception, s.
        sees: (B, n, n) bool, robot i perceives teammate j.
        announced: (B, n, n) time teammate j announced, as received by robot i, s.
        reported: (B, n, n) time robot i predicts from teammate j's reported state, s.
        heard: (B, n, n) bool, a fresh packet from j reached i.
        fused: (B, n, n) time from the fused estimate where j is both perceived and heard, s
            (default: ``perceived``).

    Returns:
        times (B, n, n) s and known (B, n, n) bool; the diagonal is the robot's own time.
    """
    check_strategy(strategy)
    n = own.shape[-1]
    eye = np.eye(n, dtype=bool)
    if strategy == "explicit":
        times, known = announced, heard
    elif strategy == "implicit":
        times, known = perceived, sees
    else:
        both = perceived if fused is None else np.where(heard, fused, perceived)
        times = np.where(sees, both, reported)
        known = sees | heard
    times = np.where(eye, own[:, :, None], times)
    return times, known | eye


def success(approach: np.ndarray, eligible: np.ndarray | None = None) -> np.ndarray:
    """(B,) bool: exactly one robot (among ``eligible`` (B, n), default all) goes for the ball."""
    if eligible is not None:
        approach = approach & eligible
    return approach.sum(-1) == 1


__all__ = ["STRATEGIES", "check_strategy", "knowledge", "success"]
