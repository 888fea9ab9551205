"""SoccerVectorEnv: B fields with the same options, arrays in and out.

This is the one implementation of the game: `SoccerParallelEnv`, `play_match`, training
and benchmarks all run on it.

    env = SoccerVectorEnv(num_fields=256, nthread=2, team_size=5, controlled="blue")
    obs, info = env.reset(seed=0)                 # (B, A, obs_dim) float32
    obs, rew, term, trunc, info = env.step(act)   # act: (B, A, 6); rew: (B, A); term/trunc: (B,)

``A`` is the number of controlled robots (`agents`, blue before yellow). With
``autoreset=True`` a field whose episode ended is reset in the same call: the returned
observation is the new episode's first one, and ``info["final_observation"]`` holds the
last observation of the ended episode for the fields flagged in
``info["_final_observation"]`` (B,). Events of that final step are in ``info["events"]``;
the kickoff that starts the new episode is not counted.

``info`` per step: ``events`` (dict event name -> (B, 2) int counts for blue, yellow this
step), ``score`` (B, 2), ``phase`` (B,) index into `PHASES`, ``clock`` (B,) s,
``reward_terms`` (dict name -> (B, A)). At an action level with masks (the role level)
also ``action_mask`` (B, A, K) bool: the actions available for the *returned* observations
(after an autoreset, the new episode's), see `SoccerVectorEnv.action_masks`; also given by
`reset`.

**Action layers.** ``action_level="motion"``: ``act`` is (B, A, 6) motion actions. Any other
level is an `soccer_env.teams.ActionLayer`, one per controlled team, built by name from the
registry (``"role"``: CAMBADA's role layer, `agents.cambada.role_layer.RoleLayer`, options
in ``config.role``): ``act`` is (B, A) actions of the layer, which turns them into motion
actions every control cycle. With ``period = k > 1`` one step runs k control cycles with the
same decision (the layer and the opponent act every cycle) and returns the rewards, reward
terms and events summed over them; a field whose episode ends inside the period reports
the cycle it ended in (see `SoccerVectorEnv._held`).
With ``radio.message_dims = k > 0`` a layer with a Discrete(K) space (the role level)
takes MultiDiscrete([K] + [L] * k) actions, (B, A, 1 + k) ints: the layer's action, then
k message levels (L = ``radio.message_levels``; level l sends ``-1 + 2 l / (L - 1)``); the
masks stay (B, A, K), over the layer's part.

Both teams' observations have the same length (25 + 7 * total robots), also when the
team sizes differ.

**Partial observability.** The ``sensing`` and ``radio`` sections (docs/sensing.md) add
per team a `soccer_env.partial.TeamSenses` (``env.senses[t]``): every control cycle it
perceives, and the team's observations, `TeamView.perception` and `TeamView.radio` come
from it; the added columns follow the env's own (``observer.features[t]``). With
``radio.message_dims = k`` the motion actions have 6 + k values, the last k broadcast.
"""

from __future__ import annotations

import dataclasses

from typing import Any

import gymnasium
import numpy as np

from soccer_env.actions import ACT_DIM, MessageActionSpace, decode
from soccer_env import kernels
from soccer_env.config import TEAMS, EnvConfig
from soccer_env.observation import ObservationBuilder
from soccer_env.partial import Radio, TeamSenses, added_features, full_perception
from soccer_env.physics import Physics
from soccer_env.referee import EVENTS, PHASES, Referee
from soccer_env.reward import Reward
from soccer_env.teams import ActionLayer, TeamPolicy, TeamView, fill_sections, make_action_layer, make_team


class _TruthView(TeamView):
    """The `TeamView` of a team playing without the sensing section: its true-state arrays
    (`_TRUTH_NAMES`) are computed all at once on the first read of any of them by one
    compiled call (`kernels.team_truth`, the same numbers as the sources of
    `SoccerVectorEnv._truth`), and ``perception`` (`partial.full_perception`) is built from
    them; everything else as `TeamView`."""

    def __getattr__(self, name: str):
        if name == "_vel2":
            self._compute_truth()
            return self.__dict__[name]
        return TeamView.__getattr__(self, name)

    def _lazy(self, name: str):
        if name in _TRUTH_SET:
            self._compute_truth()
            return self.__dict__[name]
        if name == "perception":
            d = self.__dict__
            if "_vel2" not in d:
                self._compute_truth()
            # Each read as a plain attribute would be (a value set on the view wins).
            d["perception"] = per = full_perception(self.pos, self.yaw, d["_vel2"], self.ball_pos, self.ball_vel,
                                                    self.opp_pos)
            return per
        return TeamView._lazy(self, name)

    def _compute_truth(self) -> None:
        d = self.__dict__
        phys, first, opp_first, sign, turn = d["_truth_args"]
        B, n, m = self.num_fields, self.n, self.m
        pos, yaw, vel, vel2 = np.empty((B, n, 2)), np.empty((B, n)), np.empty((B, n, 3)), np.empty((B, n, 2))
        opp_pos, opp_yaw, ball_pos, ball_vel = np.empty((B, m, 2)), np.empty((B, m)), np.empty((B, 3)), np.empty((B, 3))
        kernels.team_truth(phys.robot_pose(), phys.robot_vel(), phys.ball_pos(), phys.ball_vel(), first, opp_first,
                           sign, turn, pos, yaw, vel, vel2, opp_pos, opp_yaw, ball_pos, ball_vel)
        # Values already on the view (set by its user) are kept.
        for name, value in (("pos", pos), ("yaw", yaw), ("vel", vel), ("_vel2", vel2), ("opp_pos", opp_pos),
                            ("opp_yaw", opp_yaw), ("ball_pos", ball_pos), ("ball_vel", ball_vel)):
            if name not in d:
                d[name] = value


_TRUTH_NAMES = ("pos", "yaw", "vel", "opp_pos", "opp_yaw", "ball_pos", "ball_vel")
"""The true-state arrays a `_TruthView` computes at once."""
_TRUTH_SET = frozenset(_TRUTH_NAMES)


class SoccerVectorEnv:
    """B MSL fields stepped together (see module docstring)."""

    def __init__(self, num_fields: int = 1, nthread: int = 0, autoreset: bool = True,
                 config: EnvConfig | None = None, **options: Any) -> None:
        if config is not None and options:
            raise TypeError("give either config or keyword options, not both")
        cfg = config if config is not None else EnvConfig.from_dict(options)
        if not isinstance(num_fields, (int, np.integer)) or num_fields < 1:
            raise ValueError(f"num_fields must be a positive int, got {num_fields!r}")
        opponent_side = None if cfg.controlled == "both" else TEAMS[1 - TEAMS.index(cfg.controlled)]
        opponent = None if opponent_side is None else make_team(cfg.opponent)
        if getattr(opponent, "sections_needed", None):  # e.g. a policy trained under sensing
            filled = fill_sections({"sensing": cfg.sensing, "radio": cfg.radio}, opponent_side, opponent)
            cfg = dataclasses.replace(cfg, sensing=filled["sensing"], radio=filled["radio"])
        self.config = cfg
        self.num_fields = int(num_fields)
        self.autoreset = autoreset
        nb, ny = cfg.sizes
        self.sizes = (nb, ny)
        self.physics = Physics(cfg.field, nb, ny, cfg.robot, cfg.ball, cfg.physics_step, cfg.substeps,
                               num_fields=self.num_fields, nthread=nthread, options=cfg.physics)
        self.referee = Referee(self.physics, cfg.field, cfg.rules, cfg.robot, cfg.ball.radius)
        self.observer = ObservationBuilder(self.physics, self.referee, cfg.field, cfg.robot, cfg.rules)
        self.rewarder = Reward(cfg.reward, self.physics, self.referee)
        self.controlled_teams = (0, 1) if cfg.controlled == "both" else (TEAMS.index(cfg.controlled),)
        self.opponent_team = None if cfg.controlled == "both" else 1 - self.controlled_teams[0]
        self.opponent: TeamPolicy | None = opponent
        members = self.observer.members
        self.agents: list[str] = [f"{TEAMS[t]}_{i}" for t in self.controlled_teams for i in range(self.sizes[t])]
        self.agent_robot = np.concatenate([members[t] for t in self.controlled_teams])
        # Controlled robots are blue, yellow or all: always one contiguous block.
        self._agent_slice = slice(int(self.agent_robot[0]), int(self.agent_robot[-1]) + 1)
        self.action_layers: dict[int, ActionLayer] = {}
        """Team index -> its `ActionLayer` (controlled teams, levels other than "motion")."""
        self.action_names: tuple[str, ...] | None = None
        """Names of the discrete actions of the action layer (the role level: `ROLES`, then
        "auto"), None at the motion level."""
        self.message_dims = 0
        """Learned message values of every controlled robot (``radio.message_dims``): at the
        end of its motion action, or at the role level the levels after its role."""
        self.message_levels = 0
        """Levels of each message value at an action layer (``radio.message_levels``; 0 without
        messages or at the motion level)."""
        if cfg.action_level != "motion":
            self.action_layers = {t: make_action_layer(cfg.action_level, cfg) for t in self.controlled_teams}
            first = self.action_layers[self.controlled_teams[0]]
            self.layer_action_space = first.action_space
            """The action layer's own space (Discrete(K) at the role level), also with messages."""
            self.single_action_space = first.action_space
            self.action_names = getattr(first, "actions", None)
            self._hold = int(first.period)
            self.message_dims = self._message_dims()
            if self.message_dims:
                self.message_levels = self._message_levels()
                if not isinstance(first.action_space, gymnasium.spaces.Discrete):
                    raise ValueError(f"radio.message_dims={self.message_dims} needs the motion level or an action "
                                     f"layer with a Discrete action space; action_level={cfg.action_level!r} has "
                                     f"{first.action_space}")
                self.single_action_space = MessageActionSpace(
                    [int(first.action_space.n)] + [self.message_levels] * self.message_dims)
        else:
            self.message_dims = self._message_dims()
            self.single_action_space = gymnasium.spaces.Box(-1.0, 1.0, (ACT_DIM + self.message_dims,),
                                                            dtype=np.float32)
            self._hold = 1
        self.senses = [self._make_senses(t) for t in (0, 1)]
        """Per team its `soccer_env.partial.TeamSenses`: perception and radio under the ``sensing``
        and ``radio`` sections, and the radio channels of the team's own payloads (`TeamView.radio`)."""
        self._sensed = [t for t in (0, 1) if cfg.sensing.of(t) is not None or cfg.radio.of(t) is not None]
        for t in self._sensed:
            self.observer.attach(t, self.senses[t], self._added_features(t))
        if cfg.controlled == "both" and self.observer.dims[0] != self.observer.dims[1]:
            raise ValueError("controlled='both' needs the same observation length for both teams: give both teams "
                             f"the same sections (sensing on for {[TEAMS[t] for t in (0, 1) if cfg.sensing.of(t)]}, "
                             f"radio on for {[TEAMS[t] for t in (0, 1) if cfg.radio.of(t)]}); the radio adds one "
                             f"block per teammate, so it also needs equal team sizes (got {self.sizes})")
        self.obs_dims = [self.observer.dims[t] for t in self.controlled_teams for _ in range(self.sizes[t])]
        self.obs_dim = max(self.obs_dims)
        t0 = self.controlled_teams[0]
        self.single_observation_space = gymnasium.spaces.Box(self.observer.lows[t0], self.observer.highs[t0],
                                                             dtype=np.float32)
        self._view_sources = [self._sources(t) for t in (0, 1)]
        self._obs_names = [tuple(f.name for f in self.observer.features[t]) for t in (0, 1)]
        self._sections = [{"sensing": None if s is None else s.to_dict(), "radio": None if r is None else r.to_dict()}
                          for s, r in ((cfg.sensing.of(t), cfg.radio.of(t)) for t in (0, 1))]
        self.state_space = gymnasium.spaces.Box(self.observer.state_low, self.observer.state_high, dtype=np.float32)
        self._rng = np.random.default_rng()
        self._episode_start = np.ones(self.num_fields, dtype=bool)
        self._done = np.zeros(self.num_fields, dtype=bool)
        self._has_reset = False
        self._full = np.zeros((self.num_fields, self.physics.num_robots, ACT_DIM))

    def _message_dims(self) -> int:
        """Learned message values per robot in the controlled teams' motion actions."""
        dims = {(self.config.radio.of(t).message_dims if self.config.radio.of(t) else 0) for t in self.controlled_teams}
        if len(dims) > 1:
            raise ValueError(f"both teams are controlled: give them the same radio.message_dims, got {sorted(dims)}")
        return dims.pop()

    def _message_levels(self) -> int:
        """Levels per message value at an action layer (``radio.message_levels``)."""
        levels = {self.config.radio.of(t).message_levels for t in self.controlled_teams}
        if len(levels) > 1:
            raise ValueError(f"both teams are controlled: give them the same radio.message_levels, got {sorted(levels)}")
        return levels.pop()

    def message_values(self, levels: np.ndarray) -> np.ndarray:
        """Message values in [-1, 1] of message ``levels`` (ints in [0, L)): ``-1 + 2 l / (L - 1)``."""
        return -1.0 + 2.0 * np.asarray(levels, dtype=np.float64) / (self.message_levels - 1)

    def _make_senses(self, t: int) -> TeamSenses:
        cfg, obs = self.config, self.observer
        return TeamSenses(t, cfg.sensing.of(t), cfg.radio.of(t), self.num_fields, self.sizes[t], self.sizes[1 - t],
                          list(obs.features[t]), obs.mates[t] - obs.members[t][0], self._truth(t),
                          cfg.control_period, obs.lows[t], obs.highs[t], self.physics,
                          np.concatenate([obs.members[t], obs.members[1 - t]]))

    def _added_features(self, t: int) -> list:
        """The observation columns team ``t``'s sections add (`soccer_env.partial.added_features`)."""
        if t in self.action_layers:
            top = float(self.layer_action_space.n - 1)
            text = "index of the action chosen (" + ", ".join(self.action_names or ()) + ")"
        else:
            top, text = 1.0, "1 if its dribbler command was on (going for or keeping the ball), else 0"
        return added_features(self.config.field, self.sizes[t], self.sizes[1 - t], self.config.sensing.of(t),
                              self.config.radio.of(t), top, text)

    @property
    def step_period(self) -> float:
        """Simulated time of one env step, s: the control period times the action layer's
        ``period`` (1 at the motion level)."""
        return self.config.control_period * self._hold

    # ------------------------------------------------------------------ API
    def reset(self, seed: int | None = None) -> tuple[np.ndarray, dict]:
        """Start a match on every field. Returns observations (B, A, obs_dim) and info."""
        if seed is not None or not self._has_reset:
            self._rng = np.random.default_rng(seed)
        self._has_reset = True
        for t, senses in enumerate(self.senses):
            senses.reseed(np.random.SeedSequence([seed, 0x5E45, t]) if seed is not None else senses.seed.spawn(1)[0])
        fields = np.arange(self.num_fields)
        self.referee.begin_step()
        self._reset_fields(fields)
        for t, layer in self.action_layers.items():
            layer.reset(int(self._rng.integers(2**31)), TEAMS[t], (self.sizes[t], self.sizes[1 - t]),
                        self.num_fields)
        if self.opponent is not None:
            self.opponent.reset(int(self._rng.integers(2**31)), TEAMS[self.opponent_team],
                                (self.sizes[self.opponent_team], self.sizes[1 - self.opponent_team]),
                                self.num_fields)
        self._episode_start[:] = True
        self._done[:] = False
        self.last_events = self.referee.events.copy()
        info = self._info(self.last_events, {})
        self._add_masks(info)
        return self._observe(), info

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        """Advance every field one control period (see module docstring for the outputs)."""
        if not self._has_reset:
            raise RuntimeError("call reset() before step()")
        if np.count_nonzero(self._done):
            raise RuntimeError(f"fields {np.flatnonzero(self._done).tolist()} have ended (autoreset=False); "
                               "call reset()")
        acts = self._check_actions(actions)
        for t, layer in self.action_layers.items():
            layer.decide(acts[:, self._team_columns(t)])
        for t in self._sensed:
            if t in self.controlled_teams:
                a = acts[:, self._team_columns(t)]
                if self.action_layers:
                    message = self._message[:, self._team_columns(t)] if self.message_dims else None
                    self.senses[t].set_actions(a.astype(np.float64), message)
                else:
                    self.senses[t].set_actions((a[..., 5] > 0).astype(np.float64), a[..., ACT_DIM:])
        if self._hold > 1:
            obs, reward, terminated, truncated, info = self._held(acts)
        else:
            obs, reward, terminated, truncated, info = self._cycle(acts)
        done = terminated | truncated
        if np.count_nonzero(done):
            if self.autoreset:
                info["final_observation"] = obs.copy()
                info["_final_observation"] = done.copy()
                info["final_score"] = info["score"].copy()
                self._reset_fields(np.flatnonzero(done))
                self._episode_start[done] = True
                obs = self._observe()
            else:
                self._done |= done
        self._add_masks(info)
        return obs, reward, terminated, truncated, info

    def _cycle(self, acts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        """One control cycle on every field (no autoreset): observations, rewards, ends, info."""
        full = self._full
        if self.action_layers:
            for t, layer in self.action_layers.items():
                full[:, self.observer.slices[t]] = layer.act(self.team_view(t))
        else:
            full[:, self._agent_slice] = acts[..., :ACT_DIM]
        if self.opponent is not None:
            t = self.opponent_team
            opp = np.asarray(self.opponent.act(self.team_view(t)), dtype=np.float64)
            want = (self.num_fields, self.sizes[t], ACT_DIM)
            k = self.config.radio.of(t).message_dims if self.config.radio.of(t) is not None else 0
            if opp.shape != want and not (k and opp.shape == want[:2] + (ACT_DIM + k,)):
                also = f" or {want[:2] + (ACT_DIM + k,)} (with its {k} message values)" if k else ""
                raise ValueError(f"opponent {type(self.opponent).__name__}.act returned shape {opp.shape}, "
                                 f"expected {want}{also}")
            full[:, self.observer.slices[t]] = opp[..., :ACT_DIM]
            if t in self._sensed:
                self.senses[t].set_actions((opp[..., 5] > 0).astype(np.float64), opp[..., ACT_DIM:])
        command, kick, lob, dribble = decode(full, self.config.robot)
        ref = self.referee
        ref.begin_step()
        result = self.physics.control(command, kick, lob, dribble, self.observer.geometry())
        ref.on_kick(result.kicked)
        self.physics.step()
        ref.tick()
        self.observer.invalidate()
        goals, terminated, truncated = ref.update(self._rng, self.observer.distances())
        if ref.dirty:
            self.observer.invalidate()
        for t in self._sensed:
            self.senses[t].update()
        reward, terms = self.rewarder.compute(goals, ref.restarted, ref.violators)
        reward = reward[:, self._agent_slice].astype(np.float32)
        terms = {k: v[:, self._agent_slice] for k, v in terms.items()}
        self.last_events = events = ref.events.copy()
        obs = self._observe()
        info = self._info(events, terms)
        self._episode_start[:] = False
        return obs, reward, terminated, truncated, info

    def _held(self, acts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        """The layer's ``period`` control cycles with the same decision, summed (no autoreset).

        A field whose episode ends inside the period reports the observation, score, phase
        and clock of the cycle it ended in, and only the rewards and events up to then; it
        is still simulated for the rest of the period (those cycles are discarded) and is
        reset at the period's end (autoreset) like any other ended field.
        """
        ended = np.zeros(self.num_fields, dtype=bool)
        obs, reward, terminated, truncated, info = self._cycle(acts)
        reward, terminated, truncated = reward.copy(), terminated.copy(), truncated.copy()
        events = self.last_events.copy()
        terms = {k: np.array(v, dtype=np.float64) for k, v in info["reward_terms"].items()}
        score, phase, clock = info["score"], info["phase"], info["clock"]
        ended |= terminated | truncated
        for _ in range(self._hold - 1):
            if ended.all():
                break
            live = ~ended
            o, r, te, tr, inf = self._cycle(acts)
            obs[live] = o[live]
            reward[live] += r[live]
            for k, v in inf["reward_terms"].items():
                terms[k][live] += v[live]
            events[:, live] += self.last_events[:, live]
            score[live], phase[live], clock[live] = inf["score"][live], inf["phase"][live], inf["clock"][live]
            terminated |= te & live
            truncated |= tr & live
            ended |= (te | tr) & live
        self.last_events = events
        info = {"events": {name: events[i] for i, name in enumerate(EVENTS)}, "score": score, "phase": phase,
                "clock": clock, "reward_terms": terms}
        return obs, reward, terminated, truncated, info

    def action_masks(self, team: int | str | None = None) -> np.ndarray | None:
        """The action layer's masks: which actions are available to each robot now, (B, A, K)
        bool for the controlled agents (``team=None``) or (B, n, K) for one controlled team
        ("blue"/"yellow"/0/1); None at the motion level or for a layer without masks. The role
        level's rules: `agents.cambada.role_layer.role_masks` (with ``role.auto`` the last
        column, "auto", is always True)."""
        if team is None:
            parts = [self.action_masks(t) for t in self.controlled_teams]
            if any(p is None for p in parts):
                return None
            return parts[0] if len(parts) == 1 else np.concatenate(parts, axis=1)
        t = TEAMS.index(team) if isinstance(team, str) else int(team)
        if t not in self.action_layers:
            if self.action_layers:
                raise ValueError(f"team {TEAMS[t]!r} is not controlled: it has no action layer")
            return None
        return self.action_layers[t].action_mask(self.team_view(t))

    def state(self) -> np.ndarray:
        """(B, state_dim) global state, world frame (see `state_features`)."""
        return self.observer.state()

    def team_view(self, t: int | str) -> TeamView:
        """What team ``t`` ("blue"/"yellow" or 0/1) knows, in its own frame: full information,
        or under the team's sensing section what its robots perceive (`TeamView.perception`;
        the true-state arrays then raise)."""
        t = TEAMS.index(t) if isinstance(t, str) else t
        sensed = self.config.sensing.of(t) is not None
        view = (TeamView if sensed else _TruthView)(
            TEAMS[t], self.num_fields, self.sizes[t], self.sizes[1 - t], self.config.field,
            self.config.control_period, self._view_sources[t], sensed=sensed, obs_features=self._obs_names[t],
            sections=self._sections[t], rules=self.config.rules)
        if not sensed:  # full information: the true state at once, and the perception from it
            own, opp = self.observer.members[t], self.observer.members[1 - t]
            view._truth_args = (self.physics, int(own[0]), int(opp[0]) if len(opp) else 0, 1.0 if t == 0 else -1.0,
                                t == 1)
        return view

    def _members(self, t: int) -> slice:
        """Team ``t``'s robots in the physics arrays: a contiguous range (`observation`'s
        ``members``, blue first)."""
        own = self.observer.members[t]
        return slice(int(own[0]), int(own[0]) + len(own))

    def _truth(self, t: int) -> dict:
        """The true state of team ``t``'s world in its frame, name -> function (what
        `TeamSenses` perceives): own ``pos``, ``yaw``, ``vel``; ``opp_pos``, ``opp_yaw``,
        ``opp_vel``; ``ball_pos``, ``ball_vel``."""
        phys = self.physics
        sign = 1.0 if t == 0 else -1.0
        flip = np.array([sign, sign, 1.0])
        # Sliced (not indexed by an index array, whose result is laid out field-last), every
        # array below is a new C-contiguous one, the layout the compiled teams are compiled for.
        own, opp = self._members(t), self._members(1 - t)

        def yaw(mem: slice) -> np.ndarray:
            y = phys.robot_pose()[:, mem, 2]
            return y.copy() if t == 0 else y + np.pi

        return {
            "pos": lambda: sign * phys.robot_pose()[:, own, :2],
            "yaw": lambda: yaw(own),
            "vel": lambda: phys.robot_vel()[:, own] * flip,
            "opp_pos": lambda: sign * phys.robot_pose()[:, opp, :2],
            "opp_yaw": lambda: yaw(opp),
            "opp_vel": lambda: phys.robot_vel()[:, opp] * flip,
            "ball_pos": lambda: phys.ball_pos() * flip,
            "ball_vel": lambda: phys.ball_vel() * flip,
        }

    def _sources(self, t: int) -> dict:
        """The `TeamView` arrays of team ``t`` (`soccer_env.teams.VIEW_FIELDS`), each a function
        of the current state in the team's frame (the true state from `_truth`)."""
        phys, ref, obs = self.physics, self.referee, self.observer
        members = self._members(t)
        truth = self._truth(t)

        def restart_ours() -> np.ndarray:
            out = np.empty(self.num_fields, np.int64)
            kernels.team_restart(ref.phase, ref.restart_team, t, out)
            return out

        def last_touch() -> np.ndarray:
            out = np.empty(self.num_fields, np.int64)
            kernels.team_touch(ref.last_touch, members.start, members.stop - members.start, out)
            return out

        sources = {
            "obs": lambda: obs.team(t),
            **{name: truth[name] for name in ("pos", "yaw", "vel", "opp_pos", "opp_yaw", "ball_pos", "ball_vel")},
            "holding": lambda: phys.holding[:, members].copy(),
            "phase": lambda: ref.phase.copy(),
            "restart_ours": restart_ours,
            "last_touch": last_touch,
            "episode_start": lambda: self._episode_start.copy(),
            "touched": lambda: ref.touched[:, members].copy(),
            "carried": lambda: ref.carried[:, members].copy(),
            "perception": lambda: self._perception(t),
            "radio": lambda: Radio(self.senses[t]),
            "sensing_noise": lambda: self._sensing_noise(t),
        }
        TeamView.check_sources(sources)
        return sources

    def _perception(self, t: int):
        """Team ``t``'s `soccer_env.perception.Perception` now: its senses' under the sensing
        section, else full information."""
        if self.config.sensing.of(t) is not None:
            return self.senses[t].perception()
        T = self.senses[t].truth
        return full_perception(T["pos"](), T["yaw"](), T["vel"]()[..., :2], T["ball_pos"](), T["ball_vel"](),
                               T["opp_pos"]())

    def _sensing_noise(self, t: int) -> np.ndarray:
        """(B, 2) team ``t``'s noise_base and noise_per_m in force per field (zeros: sensing off)."""
        p = self.senses[t].params
        out = np.zeros((self.num_fields, 2))
        if "noise_base" in p:
            out[:, 0] = p["noise_base"]
        if "noise_per_m" in p:
            out[:, 1] = p["noise_per_m"]
        return out

    def __getstate__(self) -> dict:
        """Pickle (and deep-copy) support: everything but the renderer and the `TeamView`
        sources (closures over this env's objects), which `__setstate__` rebuilds; the
        physics pickles its MuJoCo state (`Physics.__getstate__`). A copy steps exactly as
        the original would and is independent of it."""
        return {k: v for k, v in self.__dict__.items() if k not in ("_view_sources", "_renderer")}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._view_sources = [self._sources(t) for t in (0, 1)]
        for t, senses in enumerate(self.senses):
            senses.truth = self._truth(t)

    def render(self, field: int = 0) -> np.ndarray:
        """Top-down RGB image (H, W, 3) uint8 of one field; no OpenGL needed."""
        from soccer_env.render.topdown import TopDownRenderer

        if not hasattr(self, "_renderer"):
            self._renderer = TopDownRenderer(self.config.field, self.config.robot, self.config.ball.radius,
                                             self.sizes)
        return self._renderer.draw(self, field)

    def close(self) -> None:
        """Release the renderer (the simulation needs no explicit cleanup)."""
        self.__dict__.pop("_renderer", None)

    # ------------------------------------------------------------------ helpers
    def _reset_fields(self, fields: np.ndarray) -> None:
        rules = self.config.rules
        if rules.kickoff_team == "random":
            kick = self._rng.integers(0, 2, len(fields))
        else:
            kick = np.full(len(fields), TEAMS.index(rules.kickoff_team))
        self.physics.clear_motion(fields)
        self.referee.reset(fields, kick, self._rng)
        self.observer.invalidate()
        for senses in self.senses:
            senses.begin(fields)
        for t in self._sensed:
            self.senses[t].update(fields)
        self.rewarder.remember()
        self._done[fields] = False

    def _observe(self) -> np.ndarray:
        teams = self.controlled_teams
        if len(teams) == 1:
            return self.observer.team(teams[0])
        # Both teams' vectors have 25 + 7 (n_blue + n_yellow) entries: always the same length.
        return np.concatenate([self.observer.team(0), self.observer.team(1)], axis=1)

    def _info(self, events: np.ndarray, terms: dict) -> dict:
        ref = self.referee
        return {
            "events": {name: events[i] for i, name in enumerate(EVENTS)},
            "score": ref.score.copy(),
            "phase": ref.phase.copy(),
            "clock": ref.clock.copy(),
            "reward_terms": terms,
        }

    def _team_columns(self, t: int) -> slice:
        """Columns of team ``t``'s robots in the (B, A, ...) arrays of the controlled agents."""
        s = self.observer.slices[t]
        return slice(s.start - self._agent_slice.start, s.stop - self._agent_slice.start)

    def _add_masks(self, info: dict) -> None:
        if self.action_layers:
            mask = self.action_masks()
            if mask is not None:
                info["action_mask"] = mask

    def _check_actions(self, actions: Any) -> np.ndarray:
        """The checked actions: (B, A, 6 + k) motion actions, or the layer's (B, A) actions
        (with messages the mapped message values are left in ``self._message``)."""
        if self.action_layers and self.message_dims:
            return self._check_layer_messages(actions)
        if self.action_layers:
            want = (self.num_fields, len(self.agents))
            a = np.asarray(actions)
            if a.shape != want:
                raise ValueError(f"actions must have shape (fields, agents) = {want}, got {a.shape}")
            parts = [layer.check(a[:, self._team_columns(t)], self.agents[self._team_columns(t)])
                     for t, layer in self.action_layers.items()]
            return parts[0] if len(parts) == 1 else np.concatenate(parts, axis=1)
        a = np.asarray(actions, dtype=np.float64)
        dim = ACT_DIM + self.message_dims
        want = (self.num_fields, len(self.agents), dim)
        if a.shape != want:
            extra = f" ({ACT_DIM} motion values, then {self.message_dims} message values)" if self.message_dims else ""
            raise ValueError(f"actions must have shape (fields, agents, {dim}) = {want}{extra}, got {a.shape}")
        if not np.isfinite(a.sum()) and not np.isfinite(a).all():
            f, k, _ = np.argwhere(~np.isfinite(a))[0]
            raise ValueError(f"action of agent {self.agents[k]!r} on field {f} is not finite: {a[f, k].tolist()}")
        return a

    def _check_layer_messages(self, actions: Any) -> np.ndarray:
        """(B, A, 1 + k) integer actions at an action layer with messages: the layer checks
        column 0; the levels must be integers in [0, L). Returns the layer's (B, A) actions
        and sets ``self._message`` (B, A, k) to the message values."""
        k, L = self.message_dims, self.message_levels
        want = (self.num_fields, len(self.agents), 1 + k)
        a = np.asarray(actions)
        if a.shape != want:
            raise ValueError(f"actions must have shape (fields, agents, 1 + radio.message_dims) = {want} (the "
                             f"action of the {self.config.action_level} level, then {k} message levels), got "
                             f"{a.shape}")
        parts = [layer.check(a[:, self._team_columns(t), 0], self.agents[self._team_columns(t)])
                 for t, layer in self.action_layers.items()]
        levels = a[..., 1:]
        if not np.issubdtype(levels.dtype, np.integer):
            if levels.dtype == bool or not np.issubdtype(levels.dtype, np.number):
                raise ValueError(f"message levels must be integers, got dtype {levels.dtype}")
            bad = ~np.isfinite(levels) | (levels != np.round(levels))
            if bad.any():
                f, i, j = np.argwhere(bad)[0]
                raise ValueError(f"message level {j} of agent {self.agents[i]!r} on field {f} is not an integer: "
                                 f"{levels[f, i, j]}")
        bad = (levels < 0) | (levels >= L)
        if bad.any():
            f, i, j = np.argwhere(bad)[0]
            raise ValueError(f"message level {j} of agent {self.agents[i]!r} on field {f} must be in [0, {L}) "
                             f"(radio.message_levels), got {levels[f, i, j]}")
        self._message = self.message_values(levels)
        return parts[0] if len(parts) == 1 else np.concatenate(parts, axis=1)


__all__ = ["SoccerVectorEnv", "EVENTS", "PHASES"]
