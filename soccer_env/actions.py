"""The motion action level: one Box(-1, 1, (6,)) per robot.

| index | name    | meaning (robot frame: x forward/kicker, y left)                       |
|-------|---------|------------------------------------------------------------------------|
| 0     | vx      | forward velocity, fraction of `RobotSpec.max_speed` (3 m/s)            |
| 1     | vy      | leftward velocity, fraction of max_speed; the norm of (vx, vy) is       |
|       |         | clipped to max_speed (ball_max_speed while holding)                    |
| 2     | omega   | turn rate, fraction of `max_turn_rate` (9.4 rad/s; pi while holding)   |
| 3     | kick    | > 0: kick with power = this value (0..1]; <= 0: no kick                |
| 4     | lob     | > 0: the kick is a lob (37 deg) instead of flat                        |
| 5     | dribble | > 0: dribbler on                                                       |

Out-of-range values are clipped to [-1, 1]; NaN or infinite values raise ValueError.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np

from soccer_env import kernels
from soccer_env.config import RobotSpec

ACTION_NAMES: tuple[str, ...] = ("vx", "vy", "omega", "kick", "lob", "dribble")
ACT_DIM = len(ACTION_NAMES)


def decode(actions: np.ndarray, robot: RobotSpec) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Map clipped (B, N, 6) actions to physical commands for `Physics.control`.

    Returns command (B, N, 3) in m/s, m/s, rad/s; kick power (B, N) in [0, 1];
    lob (B, N) bool; dribble (B, N) bool.
    """
    shape = actions.shape[:-1]
    command = np.empty(shape + (3,))
    kick = np.empty(shape)
    lob = np.empty(shape, dtype=bool)
    dribble = np.empty(shape, dtype=bool)
    kernels.decode(actions, robot.max_speed, robot.max_turn_rate, command, kick, lob, dribble)
    return command, kick, lob, dribble


class MessageActionSpace(gymnasium.spaces.MultiDiscrete):
    """MultiDiscrete([K] + [L] * k): an action layer's Discrete(K) action, then k learned
    message levels of L each (``radio.message_dims``, ``radio.message_levels``; level l sends
    ``-1 + 2 l / (L - 1)``). A MultiDiscrete in every respect, except that `sample` also takes
    the layer's mask alone, (K,) int8 (e.g. ``info["action_mask"]``): the action then comes
    from that mask and the levels are uniform."""

    def sample(self, mask: Any = None, probability: Any = None) -> np.ndarray:
        if mask is not None and not isinstance(mask, tuple):
            m = np.asarray(mask, dtype=np.int8)
            if m.shape != (int(self.nvec[0]),):
                raise ValueError(f"mask of {self}: a tuple of one mask per dimension or the layer's mask "
                                 f"({int(self.nvec[0])},), got shape {m.shape}")
            mask = (m,) + tuple(np.ones(int(n), dtype=np.int8) for n in self.nvec[1:])
        return super().sample(mask=mask, probability=probability)
