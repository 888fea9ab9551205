"""Stable-Baselines3 `VecEnv` over a `SoccerVectorEnv`: one slot per (field, controlled robot).

    from stable_baselines3 import PPO
    from training.vec_env import SoccerSB3VecEnv

    venv = SoccerSB3VecEnv(num_fields=16, team_size=3, opponent="chase", duration=60.0)
    model = PPO("MlpPolicy", venv, n_steps=128, batch_size=256).learn(100_000)

Parameter sharing: every controlled robot on every field is one SB3 environment slot, so
one policy drives all of them, each from its own observation (its team's attacking frame,
see the observation table of docs/api.md). Slot ``i`` is field ``i // A``, agent ``i % A`` of the
vector env (``A = len(agents)``, blue before yellow; `slot_field`, `slot_agent`). The
uncontrolled team is the ``opponent`` TeamPolicy, run inside the vector env as usual;
``controlled="both"`` gives self-play with one shared policy for both teams.

Spaces: ``observation_space`` = the vector env's ``single_observation_space`` (float32,
``obs_dim``); ``action_space`` = Box(-1, 1, (6 + k,)) at ``action_level="motion"`` (see
`soccer_env.actions`; k = ``radio.message_dims`` learned message values, 0 by default) or
Discrete(8) at ``action_level="role"`` (9 with ``role_auto``) (`agents.cambada.ROLES`), or
with ``radio.message_dims = k`` there MultiDiscrete([K] + [L] * k) (the role, then k message
levels, L = ``radio.message_levels``; actions (num_envs, 1 + k)).

Episode ends (the vector env autoresets each field): all slots of an ended field are
``done`` together and their ``infos[i]`` hold

* ``terminal_observation``: the slot's last observation of the ended episode;
* ``TimeLimit.truncated``: True when the match clock ran out (``duration``) without a
  terminating goal, so PPO bootstraps from the terminal observation; False when the
  episode terminated (``end_on_goal=True`` and a goal);
* ``episode``: ``{"r": return, "l": length in steps, "t": wall time since construction, s}``
  as SB3's ``Monitor`` writes it (so ``ep_rew_mean`` / ``ep_len_mean`` are logged and
  ``env_is_wrapped(Monitor)`` answers True).

Role level: `action_masks()` gives the (num_envs, 8 or 9) bool mask of available roles for the
current observations (rules in `agents.cambada.role_layer.role_masks`) for sb3-contrib's
MaskablePPO; ``env_method("action_masks")`` gives the same, one row per slot. With learned
messages (MultiDiscrete) the mask is what MaskablePPO wants for that space: per slot the
role mask (K), then all True for each message value (L each), (num_envs, K + k * L).

Speed: use ``torch.set_num_threads(1)`` for small MLP policies; torch's and MuJoCo's thread
pools compete for the cores (see docs/training.md for figures).

Seeding: `seed(s)` (SB3's convention, applied at the next `reset`) seeds the whole vector
env with ``s``: one seed fixes physics, referee, opponents and the CAMBADA layer of every
field. All slots share one simulation, so `get_attr` / `env_method` are answered by the
vector env (the same value for each requested slot, a method is called once), and
`set_attr` must address all slots.
"""

from __future__ import annotations

import time
from typing import Any, Sequence

import numpy as np
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import VecEnv

from soccer_env.actions import ACT_DIM
from soccer_env.vector import SoccerVectorEnv


class SoccerSB3VecEnv(VecEnv):
    """SB3 VecEnv with ``num_fields x len(agents)`` slots (see module docstring).

    Args:
        num_fields: fields simulated together (B).
        nthread: MuJoCo threads (0: one per core, as `SoccerVectorEnv`).
        venv: an existing `SoccerVectorEnv` with ``autoreset=True`` to adapt instead of
            building one (then give no other options).
        render_mode: None or "rgb_array" (top-down view of each slot's field).
        **options: `EnvConfig` options (team_size, controlled, opponent, action_level,
            role_period, duration, end_on_goal, reward, ...).

    Raises:
        TypeError: unknown options, or options together with ``venv``.
        ValueError: bad values, ``venv`` without autoreset, an unknown render mode.
    """

    def __init__(self, num_fields: int = 1, nthread: int = 0, venv: SoccerVectorEnv | None = None,
                 render_mode: str | None = None, **options: Any) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if venv is None:
            venv = SoccerVectorEnv(num_fields=num_fields, nthread=nthread, autoreset=True, **options)
        else:
            if options:
                raise TypeError(f"give either venv or env options, not both (got options {sorted(options)})")
            if not isinstance(venv, SoccerVectorEnv):
                raise TypeError(f"venv must be a SoccerVectorEnv, got {type(venv).__name__}")
            if not venv.autoreset:
                raise ValueError("venv must have autoreset=True (SB3 expects ended slots to restart)")
        self.venv = venv
        self._render_mode = render_mode
        B, A = venv.num_fields, len(venv.agents)
        self.num_fields, self.num_agents = B, A
        self.role_level = bool(venv.action_layers)
        self.slot_field = np.repeat(np.arange(B), A)
        """(num_envs,) field of each slot."""
        self.slot_agent = np.tile(np.arange(A), B)
        """(num_envs,) index into the vector env's ``agents`` of each slot."""
        self._actions: np.ndarray | None = None
        self._ep_return = np.zeros(B * A, dtype=np.float64)
        self._ep_length = np.zeros(B * A, dtype=np.int64)
        self._t0 = time.time()
        self._has_reset = False
        super().__init__(B * A, venv.single_observation_space, venv.single_action_space)

    # ------------------------------------------------------------------ VecEnv API
    def reset(self) -> np.ndarray:
        """Start new matches on every field; returns observations (num_envs, obs_dim) float32."""
        if any(self._options):
            raise ValueError(f"SoccerSB3VecEnv.reset takes no options, got {self._options[0]!r}")
        seed = next((s for s in self._seeds if s is not None), None)
        obs, info = self.venv.reset(seed=seed)
        self._reset_seeds()
        self._ep_return[:] = 0.0
        self._ep_length[:] = 0
        self._has_reset = True
        self.reset_infos = [{} for _ in range(self.num_envs)]
        return obs.reshape(self.num_envs, -1)

    def step_async(self, actions: np.ndarray) -> None:
        """Remember ``actions``: (num_envs, 6 + message_dims) motion, (num_envs,) role indices or,
        with learned messages at the role level, (num_envs, 1 + message_dims)."""
        self._actions = actions

    def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict]]:
        """Step every field one env step; returns obs (N, obs_dim), rewards (N,) float32,
        dones (N,) bool and one info dict per slot (see module docstring)."""
        if not self._has_reset:
            raise RuntimeError("call reset() before step()")
        if self._actions is None:
            raise RuntimeError("step_wait() without step_async(actions)")
        acts, self._actions = self._shape_actions(self._actions), None
        obs, rew, term, trunc, info = self.venv.step(acts)
        N = self.num_envs
        rewards = rew.reshape(N)
        self._ep_return += rewards
        self._ep_length += 1
        ended = term | trunc
        dones = np.repeat(ended, self.num_agents)
        infos: list[dict] = [{} for _ in range(N)]
        if np.count_nonzero(ended):
            final = info["final_observation"]
            now = round(time.time() - self._t0, 6)
            A = self.num_agents
            for f in np.flatnonzero(ended):
                truncated = bool(trunc[f] and not term[f])
                for k in range(A):
                    i = f * A + k
                    infos[i]["terminal_observation"] = final[f, k]
                    infos[i]["TimeLimit.truncated"] = truncated
                    infos[i]["episode"] = {"r": float(self._ep_return[i]), "l": int(self._ep_length[i]), "t": now}
            self._ep_return[dones] = 0.0
            self._ep_length[dones] = 0
        return obs.reshape(N, -1), rewards, dones, infos

    def action_masks(self) -> np.ndarray:
        """(num_envs, K) bool: actions available to each slot now (K = 8 roles, 9 with
        role_auto; levels with masks only); with learned messages (num_envs, K + k * L): the
        role mask, then all True for every level of every message value."""
        masks = self.venv.action_masks() if self.role_level else None
        if masks is None:
            raise AttributeError(f"action_masks: action_level={self.venv.config.action_level!r} has no action masks "
                                 "(the role level has)")
        masks = masks.reshape(self.num_envs, -1)
        k, L = self.venv.message_dims, self.venv.message_levels
        if k:
            masks = np.concatenate([masks, np.ones((self.num_envs, k * L), dtype=bool)], axis=1)
        return masks

    def seed(self, seed: int | None = None) -> Sequence[int | None]:
        """Seed the next `reset` with ``seed`` (the whole vector env; see module docstring).
        Returns SB3's per-slot list ``[seed, seed + 1, ...]``; only ``seed`` is used."""
        if seed is not None and (not isinstance(seed, (int, np.integer)) or seed < 0):
            raise ValueError(f"seed must be a non-negative int or None, got {seed!r}")
        return super().seed(None if seed is None else int(seed))

    def close(self) -> None:
        self.venv.close()

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        """``attr_name`` for each slot in ``indices``: ``render_mode``, ``field``, ``agent``
        (the slot's agent name) and ``action_masks`` (a callable per slot) per slot, anything
        else from the shared vector env."""
        idx = self._indices(indices)
        if attr_name == "render_mode":
            return [self._render_mode] * len(idx)
        if attr_name == "field":
            return [int(self.slot_field[i]) for i in idx]
        if attr_name == "agent":
            return [self.venv.agents[self.slot_agent[i]] for i in idx]
        if attr_name == "action_masks":
            if not self.role_level:
                raise AttributeError("action_masks: only at action_level='role'")
            return [lambda i=i: self.action_masks()[i] for i in idx]
        value = getattr(self.venv, attr_name)
        return [value] * len(idx)

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        """Set ``attr_name`` on the shared vector env; ``indices`` must cover all slots."""
        idx = self._indices(indices)
        if sorted(set(idx)) != list(range(self.num_envs)):
            raise ValueError(f"set_attr({attr_name!r}): all {self.num_envs} slots share one SoccerVectorEnv, "
                             f"so an attribute can only be set for all of them (got indices {idx[:8]}...)")
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any) -> list[Any]:
        """``action_masks``: one mask row per slot. Any other method of the vector env is
        called once and its result repeated for each slot in ``indices``."""
        idx = self._indices(indices)
        if method_name == "action_masks":
            masks = self.action_masks()
            return [masks[i] for i in idx]
        result = getattr(self.venv, method_name)(*method_args, **method_kwargs)
        return [result] * len(idx)

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        """True only for SB3's ``Monitor``: the adapter writes its ``episode`` infos itself."""
        return [wrapper_class is Monitor] * len(self._indices(indices))

    def get_images(self) -> Sequence[np.ndarray | None]:
        """Top-down RGB image (H, W, 3) uint8 of each slot's field (None without render_mode)."""
        if self._render_mode is None:
            return [None] * self.num_envs
        frames = {f: self.venv.render(f) for f in range(self.num_fields)}
        return [frames[int(f)] for f in self.slot_field]

    # ------------------------------------------------------------------ helpers
    def _indices(self, indices: Any) -> list[int]:
        if indices is None:
            return list(range(self.num_envs))
        idx = [int(indices)] if isinstance(indices, (int, np.integer)) else [int(i) for i in indices]
        bad = [i for i in idx if not 0 <= i < self.num_envs]
        if bad:
            raise IndexError(f"slot indices {bad} out of range [0, {self.num_envs})")
        return idx

    def _shape_actions(self, actions: Any) -> np.ndarray:
        a = np.asarray(actions)
        N, B, A = self.num_envs, self.num_fields, self.num_agents
        if self.role_level and self.venv.message_dims:
            dim = 1 + self.venv.message_dims
            if a.shape != (N, dim):
                raise ValueError(f"role actions with messages must have shape (num_envs, 1 + message_dims) = "
                                 f"({N}, {dim}) (a role, then {dim - 1} message levels), got {a.shape}")
            return a.reshape(B, A, dim)
        if self.role_level:
            if a.shape not in ((N,), (N, 1)):
                raise ValueError(f"role actions must have shape (num_envs,) = ({N},), got {a.shape}")
            return a.reshape(B, A)
        dim = ACT_DIM + self.venv.message_dims
        if a.shape != (N, dim):
            extra = f" ({ACT_DIM} motion values, then {self.venv.message_dims} message values)" if dim > ACT_DIM else ""
            raise ValueError(f"motion actions must have shape (num_envs, {dim}) = ({N}, {dim}){extra}, got {a.shape}")
        return a.reshape(B, A, dim)


__all__ = ["SoccerSB3VecEnv"]
