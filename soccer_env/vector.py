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
``reward_terms`` (dict name -> (B, A)). At the role level also ``action_mask`` (B, A, R)
bool: the roles available for the *returned* observations (after an autoreset, the new
episode's), see `SoccerVectorEnv.role_masks`; also given by `reset`.

Role level: ``act`` is (B, A) role indices. With ``role_period = k > 1`` one step runs k
control cycles with the same roles (CAMBADA's behaviours and the opponent act every cycle)
and returns the rewards, reward terms and events summed over them; a field whose episode
ends inside the period reports the cycle it ended in (see `SoccerVectorEnv._held`).

Both teams' observations have the same length (25 + 7 * total robots), also when the
team sizes differ.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import numpy as np

from agents.base import TeamPolicy, TeamView, make_team
from agents.cambada.roles import auto_to_keep, with_auto
from soccer_env.actions import ACT_DIM, decode
from soccer_env.config import TEAMS, EnvConfig
from soccer_env.observation import ObservationBuilder
from soccer_env.physics import Physics
from soccer_env.referee import DROPPED_BALL, EVENTS, PHASES, PLAY, Referee
from soccer_env.reward import Reward


def make_role_team(cfg: EnvConfig) -> Any:
    """The `CambadaTeam` that executes role actions: ``cfg.cambada`` options, ``cfg.robot``.
    Raises ValueError naming the bad option."""
    from agents.cambada import CambadaParams, CambadaTeam

    try:
        return CambadaTeam(CambadaParams.from_dict(cfg.cambada), robot=cfg.robot)
    except (TypeError, ValueError) as e:
        raise ValueError(f"cambada options {sorted(cfg.cambada)}: {e}") from None


class SoccerVectorEnv:
    """B MSL fields stepped together (see module docstring)."""

    def __init__(self, num_fields: int = 1, nthread: int = 0, autoreset: bool = True,
                 config: EnvConfig | None = None, **options: Any) -> None:
        if config is not None and options:
            raise TypeError("give either config or keyword options, not both")
        cfg = config if config is not None else EnvConfig.from_dict(options)
        if not isinstance(num_fields, (int, np.integer)) or num_fields < 1:
            raise ValueError(f"num_fields must be a positive int, got {num_fields!r}")
        self.config = cfg
        self.num_fields = int(num_fields)
        self.autoreset = autoreset
        nb, ny = cfg.sizes
        self.sizes = (nb, ny)
        self.physics = Physics(cfg.field, nb, ny, cfg.robot, cfg.ball, cfg.physics_step, cfg.substeps,
                               num_fields=self.num_fields, nthread=nthread)
        self.referee = Referee(self.physics, cfg.field, cfg.rules, cfg.robot, cfg.ball.radius)
        self.observer = ObservationBuilder(self.physics, self.referee, cfg.field, cfg.robot, cfg.rules)
        self.rewarder = Reward(cfg.reward, self.physics, self.referee)
        self.controlled_teams = (0, 1) if cfg.controlled == "both" else (TEAMS.index(cfg.controlled),)
        self.opponent_team = None if cfg.controlled == "both" else 1 - self.controlled_teams[0]
        self.opponent: TeamPolicy | None = None if self.opponent_team is None else make_team(cfg.opponent)
        members = self.observer.members
        self.agents: list[str] = [f"{TEAMS[t]}_{i}" for t in self.controlled_teams for i in range(self.sizes[t])]
        self.agent_robot = np.concatenate([members[t] for t in self.controlled_teams])
        # Controlled robots are blue, yellow or all: always one contiguous block.
        self._agent_slice = slice(int(self.agent_robot[0]), int(self.agent_robot[-1]) + 1)
        self.obs_dims = [self.observer.dims[t] for t in self.controlled_teams for _ in range(self.sizes[t])]
        self.obs_dim = max(self.obs_dims)
        low = np.zeros(self.obs_dim, np.float32)
        high = np.zeros(self.obs_dim, np.float32)
        t0 = self.controlled_teams[0]
        low[: self.observer.dims[t0]] = self.observer.lows[t0]
        high[: self.observer.dims[t0]] = self.observer.highs[t0]
        self.single_observation_space = gymnasium.spaces.Box(low, high, dtype=np.float32)
        self.role_level = cfg.action_level == "role"
        if self.role_level:
            from agents.cambada.roles import ROLES

            self.roles = ROLES + ("auto",) if cfg.role_auto else ROLES
            self._role_teams = {t: make_role_team(cfg) for t in self.controlled_teams}
            self.single_action_space = gymnasium.spaces.Discrete(len(self.roles))
        else:
            self.single_action_space = gymnasium.spaces.Box(-1.0, 1.0, (ACT_DIM,), dtype=np.float32)
        self.state_space = gymnasium.spaces.Box(self.observer.state_low, self.observer.state_high, dtype=np.float32)
        self._rng = np.random.default_rng()
        self._episode_start = np.ones(self.num_fields, dtype=bool)
        self._done = np.zeros(self.num_fields, dtype=bool)
        self._has_reset = False
        self._full = np.zeros((self.num_fields, self.physics.num_robots, ACT_DIM))
        self._hold = cfg.role_period if self.role_level else 1

    # ------------------------------------------------------------------ API
    def reset(self, seed: int | None = None) -> tuple[np.ndarray, dict]:
        """Start a match on every field. Returns observations (B, A, obs_dim) and info."""
        if seed is not None or not self._has_reset:
            self._rng = np.random.default_rng(seed)
        self._has_reset = True
        fields = np.arange(self.num_fields)
        self.referee.begin_step()
        self._reset_fields(fields)
        if self.role_level:
            for t, team in self._role_teams.items():
                team.reset(int(self._rng.integers(2**31)), TEAMS[t], (self.sizes[t], self.sizes[1 - t]),
                           self.num_fields)
        if self.opponent is not None:
            self.opponent.reset(int(self._rng.integers(2**31)), TEAMS[self.opponent_team],
                                (self.sizes[self.opponent_team], self.sizes[1 - self.opponent_team]),
                                self.num_fields)
        self._episode_start[:] = True
        self._done[:] = False
        self.last_events = self.referee.events.copy()
        info = self._info(self.last_events, {})
        if self.role_level:
            info["action_mask"] = self.role_masks()
        return self._observe(), info

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        """Advance every field one control period (see module docstring for the outputs)."""
        if not self._has_reset:
            raise RuntimeError("call reset() before step()")
        if np.count_nonzero(self._done):
            raise RuntimeError(f"fields {np.flatnonzero(self._done).tolist()} have ended (autoreset=False); "
                               "call reset()")
        return self._advance(self._check_actions(actions))

    def _advance(self, acts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        """`step` on validated actions: (B, A, 6) motion or (B, A) role indices."""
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
        if self.role_level:
            info["action_mask"] = self.role_masks()
        return obs, reward, terminated, truncated, info

    def _cycle(self, acts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        """One control cycle on every field (no autoreset): observations, rewards, ends, info."""
        full = self._full
        if self.role_level:
            for t, team in self._role_teams.items():
                roles = acts[:, self.observer._slices[t].start - self._agent_slice.start:][:, : self.sizes[t]]
                if self.config.role_auto:  # "auto" keeps CAMBADA's own choice
                    roles = auto_to_keep(roles)
                full[:, self.observer._slices[t]] = team.act(self.team_view(t), roles=roles)
        else:
            full[:, self._agent_slice] = acts
        if self.opponent is not None:
            t = self.opponent_team
            opp = np.asarray(self.opponent.act(self.team_view(t)), dtype=np.float64)
            want = (self.num_fields, self.sizes[t], ACT_DIM)
            if opp.shape != want:
                raise ValueError(f"opponent {type(self.opponent).__name__}.act returned shape {opp.shape}, "
                                 f"expected {want}")
            full[:, self.observer._slices[t]] = opp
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
        reward, terms = self.rewarder.compute(goals, ref.restarted, ref.violators)
        reward = reward[:, self._agent_slice].astype(np.float32)
        terms = {k: v[:, self._agent_slice] for k, v in terms.items()}
        self.last_events = events = ref.events.copy()
        obs = self._observe()
        info = self._info(events, terms)
        self._episode_start[:] = False
        return obs, reward, terminated, truncated, info

    def _held(self, acts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict]:
        """``role_period`` control cycles with the same role actions, summed (no autoreset).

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

    def role_masks(self, team: int | str | None = None) -> np.ndarray:
        """The action masks: which role actions (`roles`) are available to each robot now,
        (B, A, R) bool for the controlled agents (``team=None``) or (B, n, R) for one team
        ("blue"/"yellow"/0/1). With ``role_auto`` the last column ("auto", keep CAMBADA's
        choice) is always True; the others follow `cambada_role_masks`."""
        if team is None:
            parts = [self.role_masks(t) for t in self.controlled_teams]
            return parts[0] if len(parts) == 1 else np.concatenate(parts, axis=1)
        mask = self.cambada_role_masks(team)
        return with_auto(mask) if self.role_level and self.config.role_auto else mask

    def cambada_role_masks(self, team: int | str) -> np.ndarray:
        """Which CAMBADA roles (`agents.cambada.ROLES`) are available to each robot of ``team``
        ("blue"/"yellow"/0/1) now, (B, n, 8) bool (also `TeamView.role_mask`).

        Rules, from the team's point of view (the keeper is robot 0 of a team of two or more,
        as in CAMBADA; the others are field players):

        * goalie: the keeper, and only the goalie role for it;
        * supporter: field players, always (so every robot has at least one role);
        * striker: field players in open play (phase ``play`` or ``dropped_ball``);
        * passer: a field player holding the ball in open play, with another field player to
          pass to;
        * receiver: field players in open play when another field player of the team touched
          the ball last (a pass can only come from one);
        * toucher: field players at our set pieces (kickoff, free kick, goal kick, throw-in,
          corner awarded to us, before the ball is in play);
        * replacer: as toucher, when the team has two or more field players;
        * barrier: field players at the opponent's set pieces.

        The mask is advisory: a masked role is still executed (CAMBADA's behaviour for it).
        """
        from agents.cambada.roles import R, ROLES

        t = TEAMS.index(team) if isinstance(team, str) else int(team)
        ref, n = self.referee, self.sizes[t]
        mem = self.observer.members[t]
        keeper = 0 if n >= 2 else -1
        field = np.arange(n) != keeper
        fp = int(field.sum())
        setpiece = (ref.phase != PLAY) & (ref.phase != DROPPED_BALL)
        open_play = (~setpiece)[:, None] & field
        ours = (setpiece & (ref.restart_team == t))[:, None] & field
        theirs = (setpiece & (ref.restart_team == 1 - t))[:, None] & field
        last = ref.last_touch[:, None]
        mate_field = mem[field] if fp else np.zeros(0, dtype=int)
        by_mate = ((last == mate_field[None, :]).any(1)[:, None]) & (last != mem[None, :])
        mask = np.zeros((self.num_fields, n, len(ROLES)), dtype=bool)
        mask[:, ~field, R["goalie"]] = True
        mask[:, field, R["supporter"]] = True
        mask[..., R["striker"]] = open_play
        mask[..., R["passer"]] = open_play & self.physics.holding[:, mem] & (fp >= 2)
        mask[..., R["receiver"]] = open_play & by_mate
        mask[..., R["toucher"]] = ours
        mask[..., R["replacer"]] = ours & (fp >= 2)
        mask[..., R["barrier"]] = theirs
        return mask

    def state(self) -> np.ndarray:
        """(B, state_dim) global state, world frame (see `state_features`)."""
        return self.observer.state()

    def team_view(self, t: int | str) -> TeamView:
        """What team ``t`` ("blue"/"yellow" or 0/1) knows, in its own frame (full information)."""
        t = TEAMS.index(t) if isinstance(t, str) else t
        return TeamView(TEAMS[t], self.num_fields, self.sizes[t], self.sizes[1 - t], self.config.field,
                        self.config.control_period, lambda name: self._view_item(t, name))

    def _view_item(self, t: int, name: str) -> np.ndarray:
        """One TeamView attribute of team ``t`` (team frame), computed from the current state."""
        phys, ref = self.physics, self.referee
        sign = 1.0 if t == 0 else -1.0
        mem = self.observer.members[t] if not name.startswith("opp") else self.observer.members[1 - t]
        if name == "obs":
            return self.observer.team(t)
        if name in ("pos", "opp_pos"):
            return sign * phys.robot_pose()[:, mem, :2]
        if name in ("yaw", "opp_yaw"):
            yaw = phys.robot_pose()[:, mem, 2]
            return yaw if t == 0 else yaw + np.pi
        if name == "vel":
            return phys.robot_vel()[:, mem] * np.array([sign, sign, 1.0])
        if name == "holding":
            return phys.holding[:, mem].copy()
        if name in ("ball_pos", "ball_vel"):
            src = phys.ball_pos() if name == "ball_pos" else phys.ball_vel()
            return src * np.array([sign, sign, 1.0])
        if name == "phase":
            return ref.phase.copy()
        if name == "restart_ours":
            live = (ref.phase != 0) & (ref.restart_team >= 0)
            return np.where(live, np.where(ref.restart_team == t, 1, -1), 0)
        if name == "episode_start":
            return self._episode_start.copy()
        if name == "role_mask":
            return self.cambada_role_masks(t)
        raise AttributeError(name)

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

    def _check_actions(self, actions: Any) -> np.ndarray:
        if self.role_level:
            return self._check_roles(actions)
        a = np.asarray(actions, dtype=np.float64)
        want = (self.num_fields, len(self.agents), ACT_DIM)
        if a.shape != want:
            raise ValueError(f"actions must have shape (fields, agents, {ACT_DIM}) = {want}, got {a.shape}")
        if not np.isfinite(a).all():
            f, k, _ = np.argwhere(~np.isfinite(a))[0]
            raise ValueError(f"action of agent {self.agents[k]!r} on field {f} is not finite: {a[f, k].tolist()}")
        return a


    def _check_roles(self, actions: Any) -> np.ndarray:
        a = np.asarray(actions)
        want = (self.num_fields, len(self.agents))
        if a.shape != want:
            raise ValueError(f"role actions must have shape (fields, agents) = {want}, got {a.shape}")
        if not np.issubdtype(a.dtype, np.integer):
            if not (np.isfinite(a).all() and (a == np.round(a)).all()):
                f, k = np.argwhere(~np.isfinite(a) | (a != np.round(a)))[0]
                raise ValueError(f"role action of agent {self.agents[k]!r} on field {f} is not an integer: {a[f, k]}")
            a = a.astype(np.int64)
        bad = (a < 0) | (a >= len(self.roles))
        if bad.any():
            f, k = np.argwhere(bad)[0]
            raise ValueError(f"role action of agent {self.agents[k]!r} on field {f} must be in [0, {len(self.roles)}), "
                             f"got {a[f, k]}")
        return a


__all__ = ["SoccerVectorEnv", "EVENTS", "PHASES"]
