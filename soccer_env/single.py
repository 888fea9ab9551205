"""SingleRobotEnv: a Gymnasium env in which one robot learns and everybody else is scripted.

    from soccer_env.single import SingleRobotEnv
    env = SingleRobotEnv(team_size=3, teammates="cambada", opponent="chase")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

or ``gymnasium.make("soccer_env/SingleRobot-v0", team_size=3)`` (registered on ``import
soccer_env``; in a process that has not imported it, ``gymnasium.make(
"soccer_env:soccer_env/SingleRobot-v0")``: Gymnasium >= 1.0 loads no plugin entry points).
Instances pickle and deep-copy (the copy steps exactly like the original).

The learning robot is robot ``robot`` of team ``team`` (default: robot 1 of a team of two
or more, the first field player, since CAMBADA's robot 0 is the goalie; robot 0 of a team
of one). Its teammates are driven by the ``teammates`` TeamPolicy ("cambada", "chase",
"static", "random" or an object), the other team by ``opponent``; both act every control
cycle on the robot's field, as in `SoccerVectorEnv`.

* Observation: the robot's own observation vector (its team's attacking frame; the docs/api.md
  observation table), float32, bounds from that table.
* Action, ``action_level="motion"``: Box(-1, 1, (6,)) float32 (`soccer_env.actions`:
  robot-frame velocity, kick, lob, dribbler); out-of-range values are clipped, NaN/inf raise.
  With ``radio={"message_dims": k}`` Box(-1, 1, (6 + k,)): the learner's k learned message
  values follow (its scripted teammates send zeros).
  ``action_level="role"``: Discrete(8), a CAMBADA role (`agents.cambada.ROLES`) executed by
  CAMBADA's world model and behaviours for this robot, through the role layer every front
  end uses (`agents.cambada.role_layer.RoleLayer`, built from the env's action-layer
  registry): with ``teammates="cambada"`` the layer's CAMBADA team drives everybody (the
  teammates keep CAMBADA's own roles), otherwise it drives only the learner. A role is held
  for ``role_period`` control cycles (one step, rewards summed); ``role_auto=True`` adds
  action 8 ("auto": CAMBADA's own choice) and ``cambada={...}`` sets the options of the
  executing CAMBADA (`RoleSpec`); `action_masks()` and ``info["action_mask"]`` give the
  roles available now (`agents.cambada.role_layer.role_masks`). With ``radio={"message_dims":
  k}`` MultiDiscrete([K] + [L] * k): the role, then k message levels (L =
  ``radio.message_levels``; level l sends ``-1 + 2 l / (L - 1)``; the scripted teammates send
  zeros); ``info["action_mask"]`` stays the role mask (K,), `action_masks()` gives
  MaskablePPO's form for that space (K + k * L: the role mask, then all True).
* Reward: this robot's reward (`RewardSpec`; by default +1 / -1 per goal for / against).
* Episode end: truncated at ``duration`` s, terminated at the first goal with
  ``end_on_goal=True``.
* ``info`` (``info_format="numeric"``, the default): flat numpy values under fixed keys from
  ``reset()`` on, as in the PettingZoo env (`soccer_env.infos.INFO_KEYS`): ``score`` int64 (2,)
  [blue, yellow], ``phase`` int64 () (index into `PHASES`), ``clock`` float64 () s,
  ``event_<name>`` int64 (2,) counts over the step, ``reward_<term>`` float64 () this robot's
  terms summed over the step, and ``action_mask`` int8 (8 or 9,) at the role level.
  ``info_format="rich"``: ``score`` (list), ``phase`` (name), ``clock``, ``events`` (name ->
  [blue, yellow]), ``reward_terms`` (the computed terms) and ``action_mask``.
* ``observation_format="dict"`` (role level only): the observation is
  ``{"observation": <the vector>, "action_mask": <int8 (K,)>}`` in a Dict space.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np

import dataclasses

from soccer_env.actions import ACT_DIM, MessageActionSpace
from soccer_env.config import ROLE_SHORTCUTS, TEAMS, EnvConfig, RoleSpec
from soccer_env.infos import check_formats, numeric_common, numeric_infos, reward_matrix
from soccer_env.referee import EVENTS, PHASES
from soccer_env.teams import ActionLayer, TeamPolicy, make_action_layer, make_team
from soccer_env.vector import SoccerVectorEnv

_OWN_OPTIONS = ("controlled", "action_level")


class SingleRobotEnv(gymnasium.Env):
    """One learning robot among scripted teammates and opponents (see module docstring).

    Args:
        render_mode: None or "rgb_array" (top-down view, no OpenGL).
        team: "blue" or "yellow", the learner's team.
        robot: index of the learner in its team (None: see module docstring).
        teammates: TeamPolicy or name for the learner's teammates. At the role level a team
            the role layer can execute roles with (a `CambadaTeam`, or "cambada") plays the
            teammates and the learner's roles alike (one team, one radio).
        action_level: "motion" or "role".
        info_format: "numeric" (flat arrays, fixed keys) or "rich" (see module docstring).
        observation_format: "box" or, at the role level, "dict" (observation + action_mask).
        role: the role level's options (`RoleSpec` or a dict: period, auto, cambada), or
            the flat shortcuts ``role_period``, ``role_auto`` and ``cambada``, exactly as in
            `EnvConfig` (role level only).
        **options: other `EnvConfig` options (team_size, opponent, duration, end_on_goal,
            reward, rules, ...); ``controlled`` is set by ``team``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 25}

    def __init__(self, render_mode: str | None = None, team: str = "blue", robot: int | None = None,
                 teammates: str | TeamPolicy = "cambada", action_level: str = "motion",
                 role: RoleSpec | dict | None = None, info_format: str = "numeric",
                 observation_format: str = "box", **options: Any) -> None:
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if team not in TEAMS:
            raise ValueError(f"team must be 'blue' or 'yellow', got {team!r}")
        clash = [k for k in _OWN_OPTIONS if k in options]
        if clash:
            raise TypeError(f"SingleRobotEnv sets {clash} itself (use team= and action_level=)")
        if action_level not in ("motion", "role"):
            raise ValueError(f"action_level must be 'motion' or 'role', got {action_level!r}")
        check_formats(info_format, observation_format, action_level == "role")
        self.info_format, self.observation_format = info_format, observation_format
        # The role options, validated as the env validates them; the vector env itself runs
        # at the motion level (the learner's role is executed here, for one robot).
        role_options = {k: options.pop(k) for k in ROLE_SHORTCUTS if k in options}
        if role is not None:
            role_options["role"] = role
        role_cfg = EnvConfig.from_dict({"action_level": action_level, **role_options})
        spec = role_cfg.role
        self.render_mode = render_mode
        self.vec = SoccerVectorEnv(num_fields=1, autoreset=False, controlled=team, action_level="motion", **options)
        self.config = self.vec.config
        self.team = TEAMS.index(team)
        n = self.vec.sizes[self.team]
        if robot is None:
            robot = 1 if n >= 2 else 0
        if isinstance(robot, bool) or not isinstance(robot, (int, np.integer)) or not 0 <= robot < n:
            raise ValueError(f"robot must be an int in [0, {n}) (team {team} has {n} robots), got {robot!r}")
        self.robot = int(robot)
        self.agent = f"{team}_{self.robot}"
        self.role_level = action_level == "role"
        self.role_period = spec.period
        # The role layer executes the learner's roles; with teammates="cambada" its CAMBADA
        # (with this env's robot limits) also plays the teammates, at either level; a team
        # the layer can execute roles with plays both at the role level.
        self.layer: ActionLayer | None = None
        if self.role_level or teammates == "cambada":
            self.layer = make_action_layer("role", dataclasses.replace(self.config, action_level="role", role=spec))
        self._layer_plays_mates = teammates == "cambada"
        self.teammates: TeamPolicy | None = None if self._layer_plays_mates else make_team(teammates)
        if self.role_level and self.teammates is not None and getattr(self.layer, "adopt", None) is not None:
            if self.layer.adopt(self.teammates):
                self._layer_plays_mates, self.teammates = True, None
        self._keep = np.arange(n) != self.robot
        self.message_dims = self.vec.message_dims
        """The learner's learned message values (``radio.message_dims`` of its team)."""
        self.message_levels = self.config.radio.of(self.team).message_levels if self.message_dims else 0
        """Levels of each message value at the role level (``radio.message_levels``)."""
        if self.role_level and self.message_dims:
            self.action_space = MessageActionSpace([int(self.layer.action_space.n)]
                                                               + [self.message_levels] * self.message_dims)
        elif self.role_level:
            self.action_space = self.layer.action_space
        else:
            self.action_space = self.vec.single_action_space  # Box(6 + radio.message_dims)
        obs = self.vec.observer
        self.observation_space = gymnasium.spaces.Box(obs.lows[self.team], obs.highs[self.team], dtype=np.float32)
        if observation_format == "dict":
            mask = gymnasium.spaces.Box(0, 1, (self.layer.action_space.n,), dtype=np.int8)
            self.observation_space = gymnasium.spaces.Dict({"observation": self.observation_space,
                                                            "action_mask": mask})
        self.metadata = dict(self.metadata, render_fps=max(1, int(round(1.0 / (self.config.control_period
                                                                                * self.role_period)))))
        self._running = False

    # ------------------------------------------------------------------ Gymnasium API
    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[np.ndarray, dict]:
        """Start a match (kickoff). ``seed`` fixes physics, referee and every scripted team."""
        super().reset(seed=seed)
        if options:
            raise ValueError(f"SingleRobotEnv.reset takes no options, got {options!r}")
        obs, _ = self.vec.reset(seed=seed)
        sizes = (self.vec.sizes[self.team], self.vec.sizes[1 - self.team])
        team_seeds = self.np_random.integers(2**31, size=2)
        if self.teammates is not None:
            self.teammates.reset(int(team_seeds[0]), TEAMS[self.team], sizes, 1)
        if self.layer is not None:
            self.layer.reset(int(team_seeds[0 if self._layer_plays_mates else 1]), TEAMS[self.team], sizes, 1)
        self._running = True
        info = self._info(self.vec.last_events[:, 0], {})  # the opening kickoff
        return self._observe(obs[0, self.robot], info), info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        if not self._running:
            raise RuntimeError("the episode has ended (or reset() was not called): call reset() before step()")
        own = self._check(action)
        cycles = self.role_period if self.role_level else 1
        if self.role_level:
            self.layer.decide(np.full((1, len(self._keep)), own), keep=self._keep)
        reward = 0.0
        events = np.zeros((len(EVENTS), 2), dtype=np.int64)
        terms: dict[str, float] = {}
        for _ in range(cycles):
            obs, rew, term, trunc, info = self.vec.step(self._team_actions(own))
            reward += float(rew[0, self.robot])
            events += np.stack([info["events"][e][0] for e in EVENTS])
            for k, v in info["reward_terms"].items():
                terms[k] = terms.get(k, 0.0) + float(v[0, self.robot])
            terminated, truncated = bool(term[0]), bool(trunc[0])
            if terminated or truncated:
                self._running = False
                break
        info = self._info(events, terms)
        return self._observe(obs[0, self.robot], info), reward, terminated, truncated, info

    def action_masks(self) -> np.ndarray:
        """(8,) bool, (9,) with role_auto: roles available to the learner now (role level
        only; for MaskablePPO); with learned messages (K + k * L,): the role mask, then all
        True for every level of every message value (MaskablePPO's MultiDiscrete form)."""
        if not self.role_level:
            raise AttributeError("action_masks: only at action_level='role' (the motion level is a Box)")
        mask = self._role_mask()
        if self.message_dims:
            mask = np.concatenate([mask, np.ones(self.message_dims * self.message_levels, dtype=bool)])
        return mask

    def _role_mask(self) -> np.ndarray:
        """(K,) bool: the roles available to the learner now."""
        return self.layer.action_mask(self.vec.team_view(self.team))[0, self.robot]

    def render(self) -> np.ndarray | None:
        """Top-down RGB image (H, W, 3) uint8 of the field, or None without render_mode."""
        if self.render_mode is None:
            return None
        return self.vec.render(0)

    def close(self) -> None:
        self.vec.close()

    # ------------------------------------------------------------------ helpers
    def _check(self, action: Any) -> Any:
        if self.role_level and self.message_dims:
            a = np.asarray(action)
            k, L = self.message_dims, self.message_levels
            if a.shape != (1 + k,) or not np.issubdtype(a.dtype, np.integer):
                raise ValueError(f"action of {self.agent!r} must be {1 + k} integers (a role, then {k} message "
                                 f"levels), got {action!r}")
            role = int(self.layer.check(a[:1].reshape(1, 1), [self.agent])[0, 0])
            bad = np.flatnonzero((a[1:] < 0) | (a[1:] >= L))
            if len(bad):
                raise ValueError(f"message level {bad[0]} of {self.agent!r} must be in [0, {L}) "
                                 f"(radio.message_levels), got {a[1 + bad[0]]}")
            self._message = -1.0 + 2.0 * a[1:].astype(np.float64) / (L - 1)
            return role
        if self.role_level:
            a = np.asarray(action)
            if a.shape not in ((), (1,)) or not np.issubdtype(a.dtype, np.integer):
                raise ValueError(f"role action of {self.agent!r} must be one integer, got {action!r}")
            return int(self.layer.check(a.reshape(1, 1), [self.agent])[0, 0])
        a = np.asarray(action, dtype=np.float64)
        dim = ACT_DIM + self.vec.message_dims
        if a.shape != (dim,):
            extra = f" ({ACT_DIM} motion values, then {self.vec.message_dims} message values)" if dim > ACT_DIM else ""
            raise ValueError(f"action of {self.agent!r} must have shape ({dim},){extra}, got {a.shape}")
        if not np.isfinite(a).all():
            raise ValueError(f"action of {self.agent!r} is not finite: {a.tolist()}")
        return a

    def _team_actions(self, own: Any) -> np.ndarray:
        """(1, n, 6 + message_dims) actions of the learner's team for this cycle: the teammates'
        (the role layer's CAMBADA or the ``teammates`` team; learned message values 0), the
        learner's own (motion level) or the role layer's for the learner (role level)."""
        view, k = self.vec.team_view(self.team), self.robot
        if self._layer_plays_mates:
            acts = np.array(self.layer.act(view), dtype=np.float64)
        else:
            acts = np.array(self.teammates.act(view), dtype=np.float64)
        want = (1, self.vec.sizes[self.team], ACT_DIM)
        if acts.shape != want:
            who = type(self.teammates if self.teammates is not None else self.layer).__name__
            raise ValueError(f"teammates {who}.act returned shape {acts.shape}, "
                             f"expected {want}")
        if self.vec.message_dims:
            acts = np.concatenate([acts, np.zeros(acts.shape[:2] + (self.vec.message_dims,))], axis=2)
        if not self.role_level:
            acts[0, k] = own
        elif not self._layer_plays_mates:
            acts[0, k, :ACT_DIM] = self.layer.act(view)[0, k]
        if self.role_level and self.message_dims:
            acts[0, k, ACT_DIM:] = self._message
        return acts

    def _info(self, events: np.ndarray, terms: dict[str, float]) -> dict:
        """The step's info in ``self.info_format`` (events (len(EVENTS), 2) and terms summed
        over the step)."""
        ref = self.vec.referee
        if self.info_format == "rich":
            info = {"score": ref.score[0].tolist(), "phase": PHASES[int(ref.phase[0])], "clock": float(ref.clock[0]),
                    "events": {e: events[i].tolist() for i, e in enumerate(EVENTS)}, "reward_terms": terms}
        else:
            info = numeric_infos(numeric_common(ref.score[0], ref.phase[0], ref.clock[0], events),
                                 reward_matrix(terms, 1))[0]
        if self.role_level:
            info["action_mask"] = self._role_mask().astype(np.int8)
        return info

    def _observe(self, obs: np.ndarray, info: dict) -> np.ndarray | dict:
        if self.observation_format == "dict":
            return {"observation": obs, "action_mask": info["action_mask"]}
        return obs


ENV_ID = "soccer_env/SingleRobot-v0"
if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="soccer_env.single:SingleRobotEnv")

__all__ = ["SingleRobotEnv", "ENV_ID"]
