"""SoccerParallelEnv: the PettingZoo parallel API over a `SoccerVectorEnv` of one field."""

from __future__ import annotations

import copy
from typing import Any

import gymnasium
import numpy as np
from pettingzoo import ParallelEnv

from soccer_env.config import TEAMS, EnvConfig
from soccer_env.infos import check_formats, numeric_common, numeric_infos, reward_matrix
from soccer_env.referee import EVENTS, PHASES
from soccer_env.vector import SoccerVectorEnv


class SoccerParallelEnv(ParallelEnv):
    """RoboCup Middle Size League soccer on a MuJoCo field (PettingZoo parallel API).

    ## Description
    Holonomic robots (``blue_0 .. blue_{n-1}``, ``yellow_0 ..``) and a ball on an MSL
    field (22 x 14 m by default) with the MSL restarts applied by a referee. The caller
    controls one team (or both, for self-play); the other is a built-in TeamPolicy.

    ## Action Space
    ``motion`` level: Box(-1, 1, (6,)) per robot: vx, vy, omega (robot frame, fractions
    of the speed limits), kick power (> 0 kicks), lob (> 0), dribbler (> 0). See
    `soccer_env.actions`. Out-of-range values are clipped; NaN/inf raise ValueError.
    ``role`` level: Discrete(8) per robot, a CAMBADA role (`agents.cambada.ROLES`) that the
    CAMBADA world model and behaviours execute for that robot (the role layer,
    `agents.cambada.role_layer.RoleLayer`; with ``role_auto`` Discrete(9): 8 = "auto",
    CAMBADA's own choice); out of range raises. A role is held for ``role_period`` control
    cycles (one step). ``infos[a]["action_mask"]`` (int8, length 8 or 9; 1 = available)
    marks the roles available in the current game state (rules in
    `agents.cambada.role_layer.role_masks`; advisory, a masked role still executes).
    With ``radio={"message_dims": k}`` at the role level: MultiDiscrete([K] + [L] * k), an
    int array (1 + k,): the role, then k message levels (L = ``radio.message_levels``, level
    l sends ``-1 + 2 l / (L - 1)`` to the teammates); ``action_mask`` stays the role mask (K,).

    ## Observation Space
    Box float32 per robot, in the team's attacking frame; every feature is listed in the
    docs/api.md table (generated from `soccer_env.observation.observation_features`).
    ``state()`` gives the global state (world frame, `state_features`). With
    ``observation_format="dict"`` (role level only) each observation is
    ``{"observation": <the Box vector>, "action_mask": <int8 (K,)>}`` in a Dict space (with
    learned messages the mask covers the role part of the MultiDiscrete action only).

    ## Rewards
    Sum of weighted named terms (`RewardSpec`): by default +1 per goal scored and -1 per
    goal conceded, for every robot of the team. Terms are in ``infos[a]["reward_<term>"]``.

    ## Infos
    ``info_format="numeric"`` (default): flat dicts of numpy arrays and scalars with fixed
    keys, shapes and dtypes from ``reset()`` on: ``score``, ``phase``, ``clock``, ``event_<name>``,
    ``reward_<term>`` and ``action_mask`` at the role level (`soccer_env.infos.INFO_KEYS`,
    the docs/api.md infos table). ``info_format="rich"``: ``events`` (list of dicts),
    ``score``, ``phase`` (name), ``clock``, ``reward_terms`` (dict), ``action_mask``.

    ## Starting State
    A kickoff: robots in their own half with ``start_noise`` uniform noise (seeded),
    ball on the centre spot; the kicking team is drawn from the seed unless set.

    ## Episode End
    Truncated when the match clock reaches ``duration`` or, with ``max_cycles=k``, after k
    env steps; terminated at the first goal with ``end_on_goal=True``. Stepping an ended
    episode raises RuntimeError.

    ## Arguments
    ``info_format`` ("numeric" or "rich") and ``observation_format`` ("box" or "dict"), the
    front end's own; every other option is an `EnvConfig` option (see `soccer_env.parallel_env`
    and the option table of docs/api.md).
    """

    metadata = {"render_modes": ["rgb_array", "rgb_array_3d", "human"], "name": "soccer_msl_v0", "render_fps": 25,
                "is_parallelizable": True}

    def __init__(self, render_mode: str | None = None, config: EnvConfig | None = None,
                 max_cycles: int | None = None, info_format: str = "numeric", observation_format: str = "box",
                 **options: Any) -> None:
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} or None, got {render_mode!r}")
        if max_cycles is not None and (isinstance(max_cycles, bool) or not isinstance(max_cycles, (int, np.integer))
                                       or max_cycles < 1):
            raise ValueError(f"max_cycles must be None or an int >= 1 (env steps per episode), got {max_cycles!r}")
        self.render_mode = render_mode
        self.max_cycles = None if max_cycles is None else int(max_cycles)
        """Env steps after which every agent is truncated (None: only the match clock ends it)."""
        self._cycles = 0
        self.vec = SoccerVectorEnv(num_fields=1, autoreset=False, config=config, **options)
        self.config = self.vec.config
        self.possible_agents = list(self.vec.agents)
        self.agents: list[str] = []
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self._dims = dict(zip(self.possible_agents, self.vec.obs_dims))
        obs = self.vec.observer
        self._obs_spaces = {}
        for a in self.possible_agents:
            t = TEAMS.index(a.split("_")[0])
            self._obs_spaces[a] = gymnasium.spaces.Box(obs.lows[t], obs.highs[t], dtype=np.float32)
        # One space object per agent (seeding one agent's space must not seed the others').
        self._act_spaces = {a: copy.deepcopy(self.vec.single_action_space) for a in self.possible_agents}
        self._layered = bool(self.vec.action_layers)
        self._formats(info_format, observation_format)
        self.state_space = self.vec.state_space
        self.metadata = dict(self.metadata, render_fps=max(1, int(round(1.0 / self.vec.step_period))))
        shape = (1, len(self.possible_agents)) + (self.vec.single_action_space.shape if not self._layered else
                                                   (1 + self.vec.message_dims,) if self.vec.message_dims else ())
        self._actions = np.zeros(shape)
        self._live_set = set(self.possible_agents)
        self._viewer3d = None
        self._human = None

    def observation_space(self, agent: str) -> gymnasium.spaces.Box | gymnasium.spaces.Dict:
        """Box of ``agent``'s observation, or the Dict of ``observation_format="dict"`` (the
        same object every call)."""
        return self._obs_spaces[self._known(agent)]

    def action_space(self, agent: str) -> gymnasium.spaces.Space:
        """Box(-1, 1, (6,)) motion action or Discrete(8) role (9 with role_auto; MultiDiscrete
        with learned messages): ``agent``'s own object, the same every call."""
        return self._act_spaces[self._known(agent)]

    def reset(self, seed: int | None = None, options: dict | None = None) -> tuple[dict, dict]:
        obs, info = self.vec.reset(seed=seed)
        self.agents = list(self.possible_agents)
        self._cycles = 0
        if self.render_mode == "human":  # human mode draws by itself, as PettingZoo defines it
            self.render()
        mask = self._mask(info)
        return self._split(obs[0], mask), self._infos(info, {}, mask)

    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        if not self.agents:
            raise RuntimeError("the episode has ended (or reset() was not called): call reset() before step()")
        if actions.keys() != self._live_set:
            self._explain_keys(actions)
        if self._layered:
            if self.vec.message_dims:
                self._explain_multi(actions)
            buf = np.array([actions[a] for a in self.possible_agents])[None]
            if buf.shape != self._actions.shape:
                raise ValueError(f"role actions must be one integer per agent, got shape {buf.shape[1:]}")
            return self._finish(*self.vec.step(buf))
        try:
            buf = np.array([actions[a] for a in self.possible_agents], dtype=np.float64)[None]
        except (ValueError, TypeError):
            buf = None
        if buf is None or buf.shape != self._actions.shape:
            self._explain_values(actions)
        return self._finish(*self.vec.step(buf))  # the vector env checks finiteness, naming the agent

    def _finish(self, obs: np.ndarray, rew: np.ndarray, term: np.ndarray, trunc: np.ndarray,
                info: dict) -> tuple[dict, dict, dict, dict, dict]:
        mask = self._mask(info)
        observations = self._split(obs[0], mask)
        rewards = dict(zip(self.possible_agents, rew[0].tolist()))
        terminations = dict.fromkeys(self.possible_agents, bool(term[0]))
        self._cycles += 1
        truncated = bool(trunc[0]) or (self.max_cycles is not None and self._cycles >= self.max_cycles
                                       and not term[0])
        truncations = dict.fromkeys(self.possible_agents, truncated)
        infos = self._infos(info, info["reward_terms"], mask)
        if term[0] or truncated:
            self.agents = []
        if self.render_mode == "human":
            self.render()
        return observations, rewards, terminations, truncations, infos

    def state(self) -> np.ndarray:
        """Global state (world frame), shape ``state_space.shape``."""
        return self.vec.state()[0]

    def render(self, mode: str | None = None) -> np.ndarray | None:
        """The frame of the current state: (H, W, 3) uint8 for "rgb_array" (top-down) and
        "rgb_array_3d" (MuJoCo camera, top-down without OpenGL); for "human" it is shown in a
        matplotlib window (updated at every call, paced to ``metadata["render_fps"]``) and None
        is returned; without a display "human" warns once and does nothing.

        ``mode`` is accepted for wrappers that pass one (RLlib's ``render(self.render_mode)``):
        None or the env's ``render_mode``; another value is ignored with a warning (the mode
        is fixed at construction).
        """
        if mode is not None and mode != self.render_mode:
            gymnasium.logger.warn(f"render({mode!r}) ignored: this env renders render_mode={self.render_mode!r} "
                                  "(set at construction)")
        if self.render_mode is None:
            gymnasium.logger.warn("render() called without render_mode; pass render_mode='rgb_array'")
            return None
        if self.render_mode == "human":
            if self._human is None:
                from soccer_env.render.human import HumanWindow

                self._human = HumanWindow(f"soccer_env {self.metadata['name']}", self.metadata["render_fps"])
            self._human.show(self.vec.render(0))
            return None
        if self.render_mode == "rgb_array_3d":
            from soccer_env.render.camera import render_3d

            frame = render_3d(self)
            if frame is not None:
                return frame
        return self.vec.render(0)

    def close(self) -> None:
        self.vec.close()
        if self._viewer3d is not None:
            self._viewer3d.close()
            self._viewer3d = None
        if self._human is not None:
            self._human.close()
            self._human = None

    _UNPICKLED = ("_viewer3d", "_human")
    """Render resources (the 3D view, a window): not copied, remade on use."""

    def __getstate__(self) -> dict:
        """Pickle and deep-copy support: the copy steps exactly as the original would (see
        `SoccerVectorEnv.__getstate__`); render resources are left behind (remade on use)."""
        return {k: v for k, v in self.__dict__.items() if k not in self._UNPICKLED}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._viewer3d = self._human = None

    # ------------------------------------------------------------------ helpers
    def _known(self, agent: str) -> str:
        if agent not in self._index:
            raise KeyError(f"unknown agent {agent!r}; agents: {self.possible_agents}")
        return agent

    def _formats(self, info_format: str, observation_format: str) -> None:
        """Validate the info and observation formats; wrap the observation spaces in Dicts
        for ``observation_format="dict"``."""
        discrete = self._layered and isinstance(self.vec.layer_action_space, gymnasium.spaces.Discrete)
        check_formats(info_format, observation_format, discrete)
        self.info_format, self.observation_format = info_format, observation_format
        self._dict_obs = observation_format == "dict"
        if self._dict_obs:
            k = self.vec.layer_action_space.n  # the role part (also with learned messages)
            self._obs_spaces = {a: gymnasium.spaces.Dict({"observation": box,  # a mask space per agent, too
                                                          "action_mask": gymnasium.spaces.Box(0, 1, (k,), np.int8)})
                                for a, box in self._obs_spaces.items()}

    def _split(self, obs: np.ndarray, mask: np.ndarray | None) -> dict[str, Any]:
        if self._dict_obs:
            if mask is None:
                raise RuntimeError("observation_format='dict' needs an action layer that reports masks")
            return {a: {"observation": obs[i, : self._dims[a]], "action_mask": mask[i]}
                    for i, a in enumerate(self.possible_agents)}
        return {a: obs[i, : self._dims[a]] for i, a in enumerate(self.possible_agents)}

    @staticmethod
    def _mask(info: dict) -> np.ndarray | None:
        """(A, K) int8 action masks of field 0, or None without masks (made once per step:
        the observations and the infos share the arrays)."""
        return info["action_mask"][0].astype(np.int8) if "action_mask" in info else None

    def _explain_keys(self, actions: dict[str, Any]) -> None:
        unknown = [a for a in actions if a not in self._index]
        if unknown:
            raise KeyError(f"unknown agent(s) {unknown}; live agents: {self.agents}")
        missing = [a for a in self.agents if a not in actions]
        raise KeyError(f"missing actions for agents {missing}")

    def _explain_multi(self, actions: dict[str, Any]) -> None:
        """Role level with messages: each action must be (1 + k,) integers (the vector env
        checks the ranges, naming the agent)."""
        want = (1 + self.vec.message_dims,)
        for agent, act in actions.items():
            a = np.asarray(act)
            if a.shape != want:
                raise ValueError(f"action of agent {agent!r} must have shape {want} (a role, then "
                                 f"{self.vec.message_dims} message levels), got {a.shape}")

    def _explain_values(self, actions: dict[str, Any]) -> None:
        for agent, act in actions.items():
            a = np.asarray(act, dtype=np.float64)
            want = self.vec.single_action_space.shape  # (6,), or (6 + radio.message_dims,)
            if a.shape != want:
                raise ValueError(f"action of agent {agent!r} must have shape {want}, got {a.shape}")
            if not np.isfinite(a).all():
                raise ValueError(f"action of agent {agent!r} is not finite: {a.tolist()}")
        raise ValueError("malformed actions")  # pragma: no cover

    def _infos(self, info: dict, terms: dict, mask: np.ndarray | None) -> dict[str, dict]:
        """Per-agent infos from the vector env's info (field 0), in ``self.info_format``."""
        ev = self.vec.last_events[:, 0]
        agents = self.possible_agents
        if self.info_format == "rich":
            events = [{"event": EVENTS[e], "team": TEAMS[t], "count": int(ev[e, t])} for e, t in zip(*np.nonzero(ev))]
            common = {"events": events, "score": info["score"][0].tolist(), "phase": PHASES[int(info["phase"][0])],
                      "clock": float(info["clock"][0])}
            values = {k: v[0].tolist() for k, v in terms.items()}
            infos = {a: dict(common, reward_terms={k: v[i] for k, v in values.items()}) for i, a in enumerate(agents)}
        else:
            common = numeric_common(info["score"][0], info["phase"][0], info["clock"][0], ev)
            rewards = reward_matrix({k: v[0] for k, v in terms.items()}, len(agents))
            infos = dict(zip(agents, numeric_infos(common, rewards)))
        if mask is not None:
            for i, a in enumerate(agents):
                infos[a]["action_mask"] = mask[i]
        return infos


__all__ = ["SoccerParallelEnv", "EVENTS"]
