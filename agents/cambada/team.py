"""The CAMBADA team as a TeamPolicy over any number of fields.

Layers per control cycle (DOMAIN.md section 3), all numpy over fields (loops only over
the <= 5 robots where it reads better):

1. perception -> world model (`worldmodel`): each robot's own belief, fused with the
   teammates' radio reports (`soccer_env.comms.TeamRadio`, lossless by default);
2. coach (`positioning`), every ``coach_period`` s: positionings of the formation
   (`formation`) assigned to the field players;
3. roles (`roles`), every cycle, locally: Striker by implicit coordination on predicted
   times to the ball (`prediction`), Passer/Receiver from the pass protocol (`passing`),
   Toucher/Replacer at our set pieces and Barrier at theirs (`setplays`);
4. behaviours (`behaviours`) -> motion actions.

``act(view, roles=...)`` accepts a (B, n) array of role indices (`ROLES`; -1 keeps
CAMBADA's own choice): this is the hook through which a learned policy replaces exactly
the coordination layer while perception, world model and behaviours stay CAMBADA's.

``stats`` counts decision cycles for the coordination-success figure: cycles in play with
the ball free (nobody holding it), and those with exactly one robot going for the ball
(``approaching``: the Striker, a Passer without a pass under way, or a Receiver catching a
pass that left).
"""

from __future__ import annotations

import numpy as np

from agents.cambada.geometry import norm2

from soccer_env.teams import TeamView
from agents.cambada import behaviours as bh
from agents.cambada.coordination import check_strategy, knowledge
from agents.cambada.formation import Formation
from agents.cambada.passing import NONE, PASSED, READY, TRYING, PassProtocol
from agents.cambada.positioning import assign, priority_order
from agents.cambada.prediction import AnalyticTimeToBall, TimeToBall
from agents.cambada.roles import R, ROLES, believed_fastest, fastest_two
from agents.cambada.setplays import (BARRIER_DISTANCE, barrier_spots, keep_away, open_spot, replacer_spot,
                                     toucher_spot, volley_point, volley_spot)
from agents.cambada.worldmodel import MSG, MSG_SIZE, WorldModel, full_perception
from soccer_env.comms import TeamRadio
from soccer_env.config import RobotSpec
from soccer_env.perception import SensorSpec, TeamPerception
from soccer_env.referee import CORNER, DROPPED_BALL, FREE_KICK, KICKOFF, PLAY, THROW_IN


class CambadaTeam:
    """CAMBADA's coordination as a batched TeamPolicy (see module doc).

    Args:
        formation: name of a formation file ("balanced", "defensive", "attacking").
        hysteresis: Striker hysteresis, s.
        coach_period: seconds between positioning assignments.
        radio_quality, radio_latency, radio_period: team radio (packet arrival probability,
            delay in s, broadcast period in s).
        predictor: a `TimeToBall` model (default: analytic). The shipped `LearnedTimeToBall`
            (used by the coordination experiments) predicts the uncontested approach better,
            but as the Striker choice in play it lost more against chase: 5v5, 2 x 96
            matches of 90 s, goal difference -0.66 vs -0.31 per match with the analytic one.
        robot: the robots' `RobotSpec` (limits used by behaviours and prediction).
        shot_range: largest distance to the goal for a shot, m.
        shot_clearance: a shot needs its path this far from every opponent, m.
        poke_angle: a loose ball in the kick zone is kicked at once when the goal lies within
            this angle of the heading (and the path is clear), degrees.
        guards: supporters block the shooting line while an opponent has the ball, at
            ``guard_distances`` (m) from the ball; with ``guard_in_fights`` also while the ball
            is fought for (an opponent at it, whoever else is).
        fight_kick_angle: a loose ball in the kick zone with an opponent within 0.7 m of it is
            kicked at once when the heading lies within this angle of the attacking direction,
            degrees (0 disables; over three seeds of 96 matches of 90 s vs chase 5v5 it made
            no measurable difference).
        coordination: who goes for the ball (`coordination.STRATEGIES`): "implicit+belief"
            (default: perception where a robot sees, radio where it does not), "implicit"
            (own perception only) or "explicit" (announced times over the radio only).
        sensor: each robot's perception (`soccer_env.perception.SensorSpec`: field of view,
            range, noise, occlusion); None is full, exact information.
        perception_seed: seed of the perception noise (default: the ``reset`` seed).
        open_setplays: at our throw-ins, goal kicks and free kicks deep in our half (ball x
            below ``clear_x`` times the half length, default -0.4) the Toucher clears the ball
            at full power to the most open spot ``open_spot_distance`` m away
            (`setplays.open_spot`, chosen when the set piece is called; the Replacer heads
            there) instead of pushing it 2 m towards the attacked goal, where the opponents
            wait round the circle.
        replacer_wait: the Toucher pushes only once its Replacer is within 0.8 m of its spot,
            or after this many seconds of the set piece (the rules give 7 s).
        empty_goal_lob: with no opponent within 2.5 m of the centre of the goal we attack, the
            Striker holding the ball lobs at it from up to this many metres (a full-power lob
            flies ~10.8 m over the robots and rolls on); with the goal guarded, 12.5 m. Against
            chase (no keeper) 24 m raised CAMBADA's goals from 19 to 34 in 32 matches of 90 s.
        tackle: the Striker goes for a ball an opponent holds facing the ball (not the goal),
            so a contact from the side puts it in our kick zone: the hold breaks (a ball fight)
            and the fight kick sends it away (+0.1 to +0.25 goals per 90 s vs chase 5v5 over
            two sets of 192 matches).
        volley, volley_time: at our free kicks and throw-ins with their goal unguarded, the
            lay-off-and-volley play (`setplays.volley_spot`): the Replacer waits 2.5 m from
            the ball facing the goal, the Toucher pushes the ball just in front of its mouth
            and the Replacer lobs it first time over the opponents round the circle (the
            Replacer is the second robot to touch the ball, so it may score). Nobody else
            goes for the ball for up to ``volley_time`` s after it is in play.
        safe_fight_kicks: also kick a fought-for ball in any direction whose line misses our
            goal mouth by 1.5 m (off: +0.1 goals per 90 s over 320 matches, within the noise).
        protect_volley: role overrides (``act(view, roles=...)``) do not apply on a field
            while its volley is live, so a learned coordination layer cannot break the set
            play off (off: the shipped chase-trained policy went from +0.24 to +0.53 goals per
            match vs chase 3v3 with it, 100 matches each on the same seeds, without retraining).
    """

    def __init__(self, formation: str = "balanced", hysteresis: float = 0.3, coach_period: float = 1.0,
                 radio_quality: float = 1.0, radio_latency: float = 0.0, radio_period: float = 0.1,
                 predictor: TimeToBall | None = None, robot: RobotSpec | None = None, shot_range: float = 20.0,
                 shot_clearance: float = 0.45, poke_angle: float = 20.0, guards: bool = True,
                 guard_distances: tuple[float, ...] = (1.2, 2.6), guard_in_fights: bool = True,
                 fight_kick_angle: float = 90.0, coordination: str = "implicit+belief",
                 sensor: SensorSpec | None = None, perception_seed: int | None = None,
                 open_setplays: bool = True, open_spot_distance: float = 8.0, clear_x: float = -0.4,
                 replacer_wait: float = 4.0, empty_goal_lob: float = 24.0,
                 tackle: bool = True, volley: bool = True, volley_time: float = 2.5,
                 safe_fight_kicks: bool = False, protect_volley: bool = False) -> None:
        self.safe_fight_kicks, self.protect_volley = safe_fight_kicks, protect_volley
        self.empty_goal_lob, self.tackle = empty_goal_lob, tackle
        self.volley, self.volley_time = volley, volley_time
        self.open_setplays, self.open_spot_distance = open_setplays, open_spot_distance
        self.clear_x, self.replacer_wait = clear_x, replacer_wait
        self.formation_name, self.hysteresis, self.coach_period = formation, hysteresis, coach_period
        self.radio_args = dict(period=radio_period, quality=radio_quality, latency=radio_latency)
        self.robot = robot or RobotSpec()
        self._set_piece_time = AnalyticTimeToBall(self.robot)
        self.predictor = predictor or self._set_piece_time
        self.shot_range, self.shot_clearance, self.poke_angle = shot_range, shot_clearance, np.radians(poke_angle)
        self.guards, self.guard_distances, self.guard_in_fights = guards, guard_distances, guard_in_fights
        self.fight_kick_angle = np.radians(fight_kick_angle)
        self.coordination = check_strategy(coordination)
        self.sensor, self.perception_seed = sensor, perception_seed
        self._ready = False

    # ------------------------------------------------------------------ TeamPolicy
    def reset(self, seed: int | None, team: str, sizes: tuple[int, int], num_fields: int) -> None:
        n, m = sizes
        B = num_fields
        self.n, self.m, self.B = n, m, B
        self.goalie = 0 if n >= 2 else -1
        self.field_player = np.arange(n) != self.goalie
        self.radio = TeamRadio(B, n, MSG_SIZE, seed=seed, **self.radio_args)
        noise = (0.0, 0.0) if self.sensor is None else (self.sensor.noise_base, self.sensor.noise_per_m)
        self.wm = WorldModel(B, n, m, goalie=self.goalie if self.goalie >= 0 else None, sight_noise=noise)
        self.perception = None if self.sensor is None else TeamPerception(
            self.sensor, self.perception_seed if self.perception_seed is not None else seed)
        self.passes = PassProtocol(B, n)
        self.role = np.full((B, n), R["supporter"])
        self._believed = np.full((B, n), -1)
        self._announced = np.full((B, n), np.inf)
        self.behaviour = np.full((B, n), -1)
        self.positioning = np.full((B, n), -1)
        self.coach_clock = np.full(B, np.inf)
        self.blocked = np.full(B, -1)        # toucher barred from touching again (double touch)
        self._sp_clock = np.zeros(B)         # s since our set piece was called
        self._open_spot = np.zeros((B, 2))
        self._clearing = np.zeros(B, bool)
        self._volley_sp = np.zeros(B, bool)        # our set piece is played as a lay-off and volley
        self._volley_spot = np.zeros((B, 2))
        self._volley_robot = np.full(B, -1)        # the volleying Replacer once the ball is live
        self._volley_clock = np.zeros(B)
        self._goal_open = np.zeros(B, bool)        # no opponent near the goal we attack (this cycle)
        self.block_clock = np.zeros(B)
        self.prev_phase = np.full(B, KICKOFF)
        self.prev_ours = np.zeros(B)
        self.now = 0.0
        self.stats = {"cycles": 0, "free_ball_cycles": 0, "one_striker_cycles": 0, "passes_tried": 0}
        self._formation: Formation | None = None

    def act(self, view: TeamView, roles: np.ndarray | None = None) -> np.ndarray:
        if self._formation is None:
            self._formation = Formation(self.formation_name, view.field)
        start = np.flatnonzero(view.episode_start)
        if len(start):
            self._reset_fields(start)
        wm = self.wm
        inbox, age = self.radio.receive(self.now)
        seen = full_perception(view) if self.perception is None else self.perception.perceive_view(view)
        wm.update(seen, inbox, age)
        self._goal_open = self._goal_empty(view)
        times, known = self._times(seen, inbox, age)
        self._coach(view)
        role = self._assign_roles(view, times, known, inbox, age)
        if roles is not None:
            keep = (self._volley_robot >= 0)[:, None] & self.protect_volley  # a live volley plays on
            role = np.where((roles >= 0) & ~keep, roles, role)
        self._catching = np.zeros((self.B, self.n), bool)
        cmd = self._behave(view, role, inbox, age)
        self.approaching = ((role == R["striker"]) | ((role == R["passer"]) & (self.passes.flag == NONE))
                            | ((role == R["receiver"]) & self._catching)
                            | ((role == R["replacer"]) & (self._volley_robot >= 0)[:, None]))
        self._record(view, role)
        self.role = role
        own_time = times[:, np.arange(self.n), np.arange(self.n)]
        self.last_times, self.last_known = times, known
        if self.radio.send(self.now, wm.message(role, self.passes.flag, self.passes.target, own_time)):
            self._announced = own_time.copy()
        self.now += view.dt
        self.prev_phase = view.phase.copy()
        self.prev_ours = view.restart_ours.copy()
        return cmd.to_actions()

    # ------------------------------------------------------------------ layers
    def _reset_fields(self, fields: np.ndarray) -> None:
        self.radio.reset(fields)
        self.passes.reset(fields)
        self.role[fields] = R["supporter"]
        self._believed[fields] = -1
        self._announced[fields] = np.inf
        self.behaviour[fields] = -1
        self.positioning[fields] = -1
        self.coach_clock[fields] = np.inf
        self.blocked[fields] = -1
        self.prev_phase[fields] = -1  # the first phase of the episode is a new one
        self.prev_ours[fields] = 0
        self._sp_clock[fields] = 0.0
        self._clearing[fields] = False
        self._volley_sp[fields] = False
        self._volley_robot[fields] = -1

    def _coach(self, view: TeamView) -> None:
        """Every coach period: positionings for the field players, greedy by priority."""
        self.coach_clock += view.dt
        due = self.coach_clock >= self.coach_period
        if not due.any():
            return
        k = int(self.field_player.sum())
        ball = view.ball_pos[:, :2]
        targets = self._formation.targets(ball, k)
        order = priority_order(targets, ball)
        active = np.broadcast_to(self.field_player, (self.B, self.n))
        new = assign(targets, view.pos, active, order)
        self.positioning = np.where(due[:, None], new, self.positioning)
        self.coach_clock[due] = 0.0

    def _times(self, seen, inbox: np.ndarray, age: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(B, observer, teammate) times to the ball and which of them the observer knows,
        by the coordination strategy (`coordination.knowledge`)."""
        wm, n = self.wm, self.n
        ball, bvel = wm.ball[:, :, None, :], wm.ball_vel[:, :, None, :]
        if self.coordination == "implicit+belief":  # the fused world model is exactly that
            times = self.predictor.predict(wm.mates, wm.mate_yaw, wm.mate_vel, ball, bvel)
            return times, wm.mate_ok | np.eye(n, dtype=bool)[None]
        own = self.predictor.predict(wm.pos, wm.yaw, wm.vel, wm.ball, wm.ball_vel)
        fresh = age <= wm.staleness
        if self.coordination == "implicit":
            perceived = self.predictor.predict(seen.mates, seen.mate_yaw, seen.mate_vel, ball, bvel)
            return knowledge("implicit", own, perceived=perceived, sees=seen.sees_mate)
        # Announced times only: a robot compares its own last announcement with the teammates'
        # (all sent in the same radio period), so with a lossless radio all decide alike.
        mine = np.where(np.isfinite(self._announced), self._announced, own)
        return knowledge("explicit", mine, announced=inbox[..., MSG["time_to_ball"]], heard=fresh)

    def _eligible(self, known: np.ndarray) -> np.ndarray:
        """(B, n, n) teammate j may take the ball in robot i's belief."""
        ok = known & self.field_player[None, None, :]
        blocked = (self.blocked[:, None, None] == np.arange(self.n)[None, None, :])
        return ok & ~blocked

    def _had_role(self, role_id: int, inbox: np.ndarray, fresh: np.ndarray) -> np.ndarray:
        """(B, n, n): robot i believes teammate j had ``role_id`` last cycle (its own role for
        itself, the last fresh radio report for the others)."""
        heard = fresh & (np.round(inbox[..., MSG["role"]]) == role_id)
        return np.where(np.eye(self.n, dtype=bool)[None], (self.role == role_id)[:, :, None], heard)

    def _assign_roles(self, view: TeamView, times: np.ndarray, known: np.ndarray, inbox: np.ndarray,
                      age: np.ndarray) -> np.ndarray:
        B, n = self.B, self.n
        phase, ours = view.phase, view.restart_ours
        setpiece = (phase != PLAY) & (phase != DROPPED_BALL)
        own_sp, opp_sp = setpiece & (ours > 0), setpiece & (ours < 0)
        # Our set piece went into play: the toucher may not touch again first.
        went_live = (self.prev_phase != PLAY) & (phase == PLAY)
        toucher_prev = np.argmax(self.role == R["toucher"], axis=1)
        had_toucher = (self.role == R["toucher"]).any(1)
        self.blocked = np.where(went_live & had_toucher, toucher_prev, self.blocked)
        self.block_clock = np.where(went_live & had_toucher, 0.0, self.block_clock + view.dt)
        # Anyone else touching the ball lifts the restriction.
        ball = view.ball_pos[:, None, :2]
        mate_touch = norm2(view.pos - ball) < 0.45
        mate_touch[np.arange(B), np.maximum(self.blocked, 0)] = False
        other_touch = mate_touch.any(1) | (norm2(view.opp_pos - ball) < 0.45).any(1)
        self.blocked = np.where((self.block_clock > 4.0) | other_touch, -1, self.blocked)
        self._update_volley(view, went_live)

        eligible = self._eligible(known)
        fresh = age <= self.wm.staleness
        # Hysteresis credit for the last Striker: its role as heard over the radio, or under
        # pure implicit coordination (no radio) the teammate the robot itself believed fastest.
        if self.coordination == "implicit":
            last = self._believed[..., None] == np.arange(n)[None, None, :]
        else:
            last = self._had_role(R["striker"], inbox, fresh)
        self._believed = believed_fastest(times, eligible, last, self.hysteresis)
        striker = self._believed == np.arange(n)[None, :]

        role = np.full((B, n), R["supporter"])
        role[striker] = R["striker"]
        # Pass protocol: my own flag makes me Passer; a teammate aiming at me makes me Receiver.
        passer = (self.passes.flag == TRYING) | (self.passes.flag == PASSED)
        incoming = self.passes.incoming(inbox[..., MSG["pass_flag"]], inbox[..., MSG["pass_target"]], fresh)
        role = np.where(passer, R["passer"], role)
        role = np.where((incoming >= 0) & ~passer, R["receiver"], role)
        self._incoming = incoming

        # Our set pieces: Toucher and Replacer (spots kept for role overrides at any time).
        ball = view.ball_pos[:, :2]
        spot = replacer_spot(ball, phase == CORNER, view.field)
        started = own_sp & ((self.prev_phase != phase) | (self.prev_ours <= 0))
        self._sp_clock = np.where(started, 0.0, self._sp_clock + view.dt)
        if self.open_setplays and started.any():
            self._open_spot[started] = open_spot(ball[started], view.opp_pos[started], view.field,
                                                 self.open_spot_distance)
        # Deep in our half the Toucher clears the ball long through the most open line.
        self._clearing = own_sp & (ball[:, 0] < self.clear_x * view.field.half_length) & (phase != CORNER) & (
            phase != KICKOFF) & self.open_setplays
        spot = np.where(self._clearing[:, None], self._open_spot, spot)
        if self.volley:
            # An unguarded goal: the Toucher lays the ball back to the Replacer, which lobs it
            # first time over the players round the ball (free kicks and throw-ins).
            # (decided when the set piece is called, on those fields only)
            st = np.flatnonzero(started)
            if len(st):
                vspot, inside = volley_spot(ball[st], view.field)
                kind = (phase[st] == FREE_KICK) | (phase[st] == THROW_IN)
                can = inside & self._goal_open[st] & kind & ~self._clearing[st]
                self._volley_sp[st] = can & (int(self.field_player.sum()) >= 2)  # a Toucher and a Replacer
                self._volley_spot[st] = vspot
            self._volley_sp &= own_sp
            spot = np.where((self._volley_sp | (self._volley_robot >= 0))[:, None], self._volley_spot, spot)
        self._replacer_spot = spot
        self._alone = np.broadcast_to((int(self.field_player.sum()) < 2), (B, n))
        if own_sp.any():
            d_spot = norm2(self.wm.mates - spot[:, None, None, :])
            was_toucher = self._had_role(R["toucher"], inbox, fresh)
            # The Toucher walks to a still ball at a set piece: the analytic time fits that
            # (the learned model predicts the open-play approach behaviour).
            wm = self.wm
            if self.predictor is self._set_piece_time and self.coordination == "implicit+belief":
                t_sp = times  # the same prediction on the same belief
            else:
                t_sp = self._set_piece_time.predict(wm.mates, wm.mate_yaw, wm.mate_vel, wm.ball[:, :, None, :],
                                                    wm.ball_vel[:, :, None, :])
            toucher, replacer = fastest_two(t_sp - 1.0 * was_toucher, eligible, d_spot)
            self._alone = np.where(own_sp[:, None], replacer < 0, self._alone)  # per observer: nobody to pass to
            mine = np.arange(n)[None, :]
            sp_role = np.where(toucher == mine, R["toucher"], np.where(replacer == mine, R["replacer"],
                                                                       R["supporter"]))
            role = np.where(own_sp[:, None], sp_role, role)
        # Their set pieces: Barrier spots for the field players, by each robot's belief.
        self._barrier_spot = pos_now = view.pos
        if opp_sp.any():
            spots = barrier_spots(view.ball_pos[:, :2], view.field)
            k = int(self.field_player.sum())
            spots_k = spots[:, :k]
            flat = assign(np.repeat(spots_k, n, axis=0), self.wm.mates.reshape(B * n, n, 2),
                          (self.wm.mate_ok & self.field_player[None, None]).reshape(B * n, n),
                          np.tile(np.arange(k), (B * n, 1))).reshape(B, n, n)
            own = flat[:, np.arange(n), np.arange(n)]
            self._barrier_spot = np.where((own >= 0)[..., None],
                                          np.take_along_axis(spots, np.maximum(own, 0)[..., None].repeat(2, -1),
                                                             axis=1), pos_now)
            role = np.where(opp_sp[:, None] & (own >= 0), R["barrier"], np.where(opp_sp[:, None], R["supporter"],
                                                                                   role))
        if self.goalie >= 0:
            role[:, self.goalie] = R["goalie"]
        # A live volley: the Replacer waits for the laid-off ball; nobody else goes for it.
        live = self._volley_robot >= 0
        if live.any():
            role = np.where(live[:, None] & (role == R["striker"]), R["supporter"], role)
            f = np.flatnonzero(live)
            role[f, self._volley_robot[f]] = R["replacer"]
        return role

    def _update_volley(self, view: TeamView, went_live: np.ndarray) -> None:
        """Start the live part of a volley set play when it goes into play; end it once the
        ball moves away from the volleying robot, an opponent reaches the ball, play stops or
        ``volley_time`` s have passed."""
        rep = self.role == R["replacer"]
        start = went_live & self._volley_sp & rep.any(1)  # _volley_sp: still last cycle's
        self._volley_robot = np.where(start, np.argmax(rep, axis=1), self._volley_robot)
        self._volley_clock = np.where(start, 0.0, self._volley_clock + view.dt)
        live = self._volley_robot >= 0
        if not live.any():
            return
        r = np.maximum(self._volley_robot, 0)
        me = view.pos[np.arange(self.B), r]
        ball, bvel = view.ball_pos[:, :2], view.ball_vel[:, :2]
        rel = ball - me
        away = ((rel * bvel).sum(-1) > 0) & (norm2(rel) > 0.6)
        stopped = (norm2(bvel) < 0.3) & (norm2(rel) > self.robot.grab_distance)  # the lay-off fell short
        theirs = (norm2(view.opp_pos - ball[:, None]) < 0.45).any(1)
        end = away | stopped | theirs | (view.phase != PLAY) | (self._volley_clock > self.volley_time)
        self._volley_robot = np.where(live & end, -1, self._volley_robot)

    # ------------------------------------------------------------------ behaviours
    def _behave(self, view: TeamView, role: np.ndarray, inbox: np.ndarray, age: np.ndarray) -> bh.Command:
        B, n, rb = self.B, self.n, self.robot
        wm, fs = self.wm, view.field
        pos, yaw = view.pos, view.yaw
        ball = wm.ball
        # Obstacles: the other robots (teammates as believed, opponents as seen).
        others = ~np.eye(n, dtype=bool)[None]
        obstacles = np.concatenate([wm.mates, wm.opps], axis=2)
        obstacle_ok = np.concatenate([wm.mate_ok & others, np.ones((B, n, self.m), bool)], axis=2)
        goal = np.array([fs.half_length, 0.0])
        aim = self._shot_aim(view)
        cmd = bh.Command.zeros(B, n)
        opp_sp = (view.phase != PLAY) & (view.phase != DROPPED_BALL) & (view.restart_ours < 0)
        # In their set pieces the ball circle is an obstacle for everybody.
        circle_ball = np.where(opp_sp[:, None, None], ball, np.full_like(ball, 1e6))

        # Supporters: formation positioning (kept out of the set-piece circle).
        k = int(self.field_player.sum())
        if k:
            targets = self._formation.targets(view.ball_pos[:, :2], k)
            idx = np.maximum(self.positioning, 0)
            tgt = np.take_along_axis(targets, idx[..., None].repeat(2, -1), axis=1)
            tgt = np.where((self.positioning >= 0)[..., None], tgt, pos)
        else:
            tgt = pos.copy()
        tgt = np.where(opp_sp[:, None, None], keep_away(tgt, view.ball_pos[:, :2], BARRIER_DISTANCE + 0.2, fs), tgt)
        idle_receiver = (role == R["receiver"]) & (self._incoming < 0)
        if self.guards:
            tgt = self._guard_targets(view, role, tgt, opp_sp)
        sup = bh.move(pos, yaw, tgt, bh.heading_to(pos, ball), obstacles, obstacle_ok, rb, ball=ball,
                      ball_radius=0.8, keep_out=circle_ball, keep_out_radius=BARRIER_DISTANCE,
                      velocity=view.vel[..., :2], mask=(role == R["supporter"]) | idle_receiver)
        cmd = cmd.where((role == R["supporter"]) | idle_receiver, bh.Command(sup, cmd.kick, cmd.lob, cmd.dribble))

        if (role == R["barrier"]).any():
            spot = self._barrier_spot
            bar = bh.move(pos, yaw, spot, bh.heading_to(pos, ball), obstacles, obstacle_ok, rb,
                          keep_out=circle_ball, keep_out_radius=BARRIER_DISTANCE, velocity=view.vel[..., :2],
                          mask=role == R["barrier"])
            cmd = cmd.where(role == R["barrier"], bh.Command(bar, cmd.kick, cmd.lob, cmd.dribble))

        if (role == R["goalie"]).any():
            cmd = cmd.where(role == R["goalie"], self._goalie(view, role, obstacles, obstacle_ok))

        # A Passer with no pass under way plays as the Striker (it may start one).
        striker = (role == R["striker"]) | ((role == R["passer"]) & (self.passes.flag == NONE))
        if striker.any():
            cmd = cmd.where(striker, self._striker(view, aim, goal, obstacles, obstacle_ok, striker))
        if (role == R["passer"]).any() or (self.passes.flag != NONE).any():
            cmd = self._passer(view, role, cmd, inbox, age, obstacles, obstacle_ok)
        if ((role == R["receiver"]) & ~idle_receiver).any():
            cmd = cmd.where((role == R["receiver"]) & ~idle_receiver,
                            self._receiver(view, inbox, obstacles, obstacle_ok, aim))
        if ((role == R["toucher"]) | (role == R["replacer"])).any():
            cmd = self._set_play(view, role, cmd, obstacles, obstacle_ok)
        if opp_sp.any():
            cmd.vel = self._keep_out_of_circle(view, cmd.vel, opp_sp)
        return cmd

    def _keep_out_of_circle(self, view: TeamView, vel: np.ndarray, opp_sp: np.ndarray) -> np.ndarray:
        """Last filter at their set pieces, whatever the behaviour (the goalie's included): no
        robot drives into the ``BARRIER_DISTANCE`` circle round the ball (`behaviours.respect_circle`)."""
        f = np.flatnonzero(opp_sp)
        yaw = view.yaw[f]
        c, s = np.cos(yaw), np.sin(yaw)
        v = vel[f]
        world = np.stack([c * v[..., 0] - s * v[..., 1], s * v[..., 0] + c * v[..., 1]], -1)
        world = bh.respect_circle(view.pos[f], world, np.broadcast_to(view.ball_pos[f, None, :2], world.shape),
                                  BARRIER_DISTANCE, self.robot, view.vel[f, :, :2])
        scale = np.maximum(np.hypot(world[..., 0], world[..., 1]), 1.0)  # stays a normalised command
        world = world / scale[..., None]
        out = vel.copy()
        out[f, :, 0] = c * world[..., 0] + s * world[..., 1]
        out[f, :, 1] = -s * world[..., 0] + c * world[..., 1]
        return out

    def _guard_targets(self, view: TeamView, role: np.ndarray, tgt: np.ndarray, opp_sp: np.ndarray) -> np.ndarray:
        """When an opponent has the ball in open play, the supporters closest to them step onto
        the line from the ball to our goal (at ``guard_distances`` from the ball) to block the shot."""
        fs = view.field
        ball = view.ball_pos[:, :2]
        opp_d = norm2(view.opp_pos - ball[:, None]).min(1)
        our_d = norm2(view.pos - ball[:, None]).min(1)
        theirs = (opp_d < 0.6) & ((our_d > 0.6) | self.guard_in_fights) & ~opp_sp & (view.phase == PLAY)
        if not theirs.any():
            return tgt
        goal = np.array([-fs.half_length, 0.0])
        u = goal - ball
        u = u / np.maximum(norm2(u), 1e-9)[:, None]
        dists = np.array(self.guard_distances)
        spots = ball[:, None, :] + dists[None, :, None] * u[:, None, :]
        free = (role == R["supporter"]) & self.field_player[None]
        got = assign(spots, view.pos, free, np.tile(np.arange(len(dists)), (self.B, 1)))
        g = np.take_along_axis(spots, np.maximum(got, 0)[..., None].repeat(2, -1), axis=1)
        return np.where((theirs[:, None] & (got >= 0))[..., None], g, tgt)

    def _shot_aim(self, view: TeamView) -> np.ndarray:
        """(B, n, 2) shot target: the side of the goal away from the opponent closest to it."""
        fs = view.field
        gx = fs.half_length
        opp = view.opp_pos
        d = norm2(opp - np.array([gx, 0.0]))
        keeper_y = np.take_along_axis(opp[..., 1], np.argmin(d, axis=1)[:, None], 1)[:, 0]
        y = np.where(keeper_y > 0, -0.6, 0.6) * fs.goal_width / 2
        return np.broadcast_to(np.stack([np.full(self.B, gx + 0.3), y], -1)[:, None, :], (self.B, self.n, 2))

    def _striker(self, view: TeamView, aim: np.ndarray, goal: np.ndarray, obstacles: np.ndarray,
                 obstacle_ok: np.ndarray, mask: np.ndarray) -> bh.Command:
        """Striker: shoot > pass > clear (under pressure) > dribble > catch, and lob, by priority with
        commitment (`behaviours.arbitrate`); a loose ball towards the goal is poked at once."""
        rb, wm = self.robot, self.wm
        pos, yaw, hold = view.pos, view.yaw, view.holding
        opp = np.broadcast_to(view.opp_pos[:, None], (self.B, self.n, self.m, 2))
        opp_ok = np.ones(opp.shape[:-1], bool)
        goal_dist = norm2(aim - pos)
        # Shot, pass and clearance choices matter only on fields where a Striker holds the ball.
        f = np.flatnonzero((hold & mask).any(1))
        shot_clear = np.zeros((self.B, self.n), bool)
        receiver = np.full((self.B, self.n), -1)
        escape = yaw.copy()
        if len(f):
            shot_clear[f] = bh.path_clear(pos[f], aim[f], opp[f], opp_ok[f], clearance=self.shot_clearance)
            receiver[f] = self.passes.choose_receiver(pos[f], wm.mates[f], wm.mate_ok[f], wm.opps[f],
                                                      np.ones((len(f), self.n, self.m), bool),
                                                      np.broadcast_to(self.field_player, (len(f), self.n)))
            escape[f] = bh.open_direction(pos[f], yaw[f], opp[f], opp_ok[f], prefer=bh.heading_to(pos[f], aim[f]),
                                          turn_cost=0.6)
        can_shoot = hold & (goal_dist < self.shot_range) & shot_clear
        # A lob over the robots in the way lands about a metre before the goal line.
        lob_max = np.where(self._goal_open, self.empty_goal_lob, 12.5)[:, None]
        can_lob = hold & ~can_shoot & (goal_dist > 4.8) & (goal_dist < lob_max)
        can_pass = hold & (receiver >= 0) & ~can_shoot & ~can_lob
        near_opp = norm2(opp - pos[..., None, :]).min(-1) < 1.0
        pressured = hold & near_opp & ~can_shoot & ~can_pass
        # Behaviours by priority: shoot, pass, clear (under pressure), dribble, catch, lob.
        inv = np.stack([can_shoot, can_pass, pressured, hold, ~hold, can_lob], -1)
        inv[..., 2:5] &= ~can_lob[..., None]
        com = np.stack([hold & shot_clear & (goal_dist < self.shot_range + 1), can_pass, hold & near_opp, hold, ~hold,
                        hold & (goal_dist > 4.0) & (goal_dist < lob_max + 0.5)], -1)
        running = np.where(self.role == R["striker"], self.behaviour, -1)
        choice = bh.arbitrate(running, com, inv)
        self.behaviour = np.where(self.role == R["striker"], choice, self.behaviour)
        # Go straight for a contested ball; come from behind it only when there is time.
        contested = norm2(wm.opps - wm.ball[..., None, :]).min(-1) < 1.5
        # A ball an opponent holds is tackled: straight at it, facing it (a side-on contact puts it
        # in our kick zone, which breaks the hold and lets the fight poke kick it away).
        catch_aim = aim
        if self.tackle:
            to_ball = wm.ball - pos
            to_ball = to_ball / np.maximum(norm2(to_ball), 1e-9)[..., None]
            theirs = (norm2(wm.opps - wm.ball[..., None, :]).min(-1) < 0.42) & ~hold.any(1)[:, None]
            catch_aim = np.where(theirs[..., None], pos + 10.0 * to_ball, aim)
        catch = bh.approach_and_catch(pos, yaw, wm.ball, wm.ball_vel, catch_aim, obstacles, obstacle_ok, rb,
                                      behind=np.where(contested, 0.0, 0.5)[..., None], mask=mask & ~hold)
        if not hold.any():  # nobody has the ball: only the approach matters
            cmd = catch
            return self._poke(cmd, view, aim, goal_dist, hold, opp, opp_ok)
        vel2 = view.vel[..., :2]
        shoot = self._on_fields(f, bh.kick_at, pos, yaw, aim, hold, np.ones(yaw.shape), obstacles, obstacle_ok, rb,
                                vel=vel2)
        out_point = pos + 5.0 * np.stack([np.cos(escape), np.sin(escape)], -1)
        clear = self._on_fields(f, bh.kick_at, pos, yaw, out_point, hold, np.full(yaw.shape, 0.8), obstacles,
                                obstacle_ok, rb, tolerance=np.radians(15), vel=vel2, clear_length=0.6)
        # Until the kick is possible, carry the ball out of the crowd towards the open side.
        escape_run = bh.dribble(pos, yaw, out_point, escape, obstacles, obstacle_ok, rb, speed=0.8,
                                mask=mask & hold)
        clear.vel[..., :2] = np.where((clear.kick > 0)[..., None], clear.vel[..., :2], escape_run.vel[..., :2])
        carry = bh.dribble(pos, yaw, np.broadcast_to(goal, pos.shape), bh.heading_to(pos, aim), obstacles,
                           obstacle_ok, rb, speed=0.6, mask=mask & hold)
        lob = self._on_fields(f, bh.kick_at, pos, yaw, aim, hold, bh.lob_power(goal_dist - 1.0, rb), obstacles,
                              obstacle_ok, rb, vel=vel2, lob=True, clear_length=0.4)
        cmd = catch.where(choice == 3, carry).where(choice == 2, clear).where(choice == 0, shoot)
        cmd = cmd.where(choice == 5, lob)
        cmd = self._poke(cmd, view, aim, goal_dist, hold, opp, opp_ok)
        # Start a pass: the protocol takes over from the next cycle (role Passer).
        start = (choice == 1) & (self.passes.flag == NONE)
        if start.any():
            self.passes.flag = np.where(start, TRYING, self.passes.flag)
            self.passes.target = np.where(start, receiver, self.passes.target)
            self.passes.clock = np.where(start, 0.0, self.passes.clock)
            self.stats["passes_tried"] += int(start.sum())
            cmd = cmd.where(start, carry)
        return cmd

    def _goal_empty(self, view: TeamView) -> np.ndarray:
        """(B,) bool: no opponent within 2.5 m of the centre of the goal we attack."""
        goal = np.array([view.field.half_length, 0.0])
        return (norm2(view.opp_pos - goal) > 2.5).all(1)

    def _on_fields(self, f: np.ndarray, fn, *args, **kwargs) -> bh.Command:
        """``fn`` (a behaviour returning a Command) evaluated on fields ``f`` only; elsewhere
        a Command that stands still without kicking. Array arguments with a leading field
        dimension are sliced."""
        def cut(x):
            return x[f] if isinstance(x, np.ndarray) and x.ndim and x.shape[0] == self.B else x

        part = fn(*[cut(a) for a in args], **{k: cut(v) for k, v in kwargs.items()})
        out = bh.Command.zeros(self.B, self.n)
        out.vel[f], out.kick[f], out.lob[f], out.dribble[f] = part.vel, part.kick, part.lob, part.dribble
        return out

    def _poke(self, cmd: bh.Command, view: TeamView, aim: np.ndarray, goal_dist: np.ndarray, hold: np.ndarray,
              opp: np.ndarray, opp_ok: np.ndarray) -> bh.Command:
        """A loose ball in the kick zone, towards the goal with a clear path: kick it at once."""
        rb, wm, pos, yaw = self.robot, self.wm, view.pos, view.yaw
        rel = wm.ball - pos
        fwd = np.cos(yaw) * rel[..., 0] + np.sin(yaw) * rel[..., 1]
        side = -np.sin(yaw) * rel[..., 0] + np.cos(yaw) * rel[..., 1]
        in_zone = (fwd > 0) & (np.hypot(fwd, side) < rb.grab_distance) & (np.abs(side) < fwd * np.tan(rb.grab_angle))
        toward = np.abs(bh.wrap(bh.heading_to(pos, aim) - yaw)) < self.poke_angle
        poke = ~hold & in_zone & toward & (goal_dist < self.shot_range + 4)
        if poke.any():
            poke &= bh.path_clear(pos, aim, opp, opp_ok, clearance=0.3)
        # In a fight for the ball (an opponent at it), kick it forwards at once.
        if self.fight_kick_angle > 0:
            fight = norm2(opp - wm.ball[..., None, :]).min(-1) < 0.7
            fwd_ok = np.abs(bh.wrap(yaw)) < self.fight_kick_angle
            if self.safe_fight_kicks:  # any heading whose line misses our goal mouth by >= 1.5 m
                fs = view.field
                back = np.cos(yaw) < -1e-3
                y_hit = wm.ball[..., 1] + (-fs.half_length - wm.ball[..., 0]) * np.tan(yaw)
                fwd_ok |= back & (np.abs(y_hit) > fs.goal_width / 2 + 1.5)
            poke |= in_zone & fight & fwd_ok & ~hold
        if poke.any():
            cmd.kick = np.where(poke, 1.0, cmd.kick)
        return cmd

    def _passer(self, view: TeamView, role: np.ndarray, cmd: bh.Command, inbox: np.ndarray, age: np.ndarray,
                obstacles: np.ndarray, obstacle_ok: np.ndarray) -> bh.Command:
        rb, p, wm = self.robot, self.passes, self.wm
        pos, yaw, hold = view.pos, view.yaw, view.holding
        p.clock += view.dt
        tgt = np.maximum(p.target, 0)
        rpos = np.take_along_axis(wm.mates, tgt[..., None, None].repeat(2, -1), axis=2)[:, :, 0]
        # The receiver's READY flag as heard over the radio.
        rflag = np.take_along_axis(inbox[..., MSG["pass_flag"]], tgt[..., None], axis=2)[..., 0]
        rfresh = np.take_along_axis(age, tgt[..., None], axis=2)[..., 0] <= wm.staleness
        ready = rfresh & (np.round(rflag) == READY)
        trying = p.flag == TRYING
        dist = norm2(rpos - pos)
        power = p.kick_power(dist, rb.min_kick_speed, rb.flat_kick_speed)
        k = bh.kick_at(pos, yaw, rpos, hold & ready, power, obstacles, obstacle_ok, rb, tolerance=np.radians(6),
                       vel=view.vel[..., :2])
        fire = trying & (k.kick > 0)
        p.origin = np.where(fire[..., None], pos, p.origin)
        # Abort: lost the ball while aligning, took too long, or the pass left its corridor.
        lost = trying & ~hold
        slow = trying & (p.clock > p.align_time)
        passed = p.flag == PASSED
        off = passed & p.off_corridor(wm.ball, rpos)
        # The receiver caught it (it holds the ball) or the flight took too long.
        caught = passed & np.take_along_axis(view.holding, tgt, axis=1)
        late = passed & (p.clock > p.flight_time)
        done = lost | slow | off | caught | late
        p.flag = np.where(fire, PASSED, np.where(done, NONE, p.flag))
        p.clock = np.where(fire, 0.0, p.clock)
        p.target = np.where(p.flag == NONE, -1, p.target)
        is_passer = role == R["passer"]
        return cmd.where(is_passer & trying, k)

    def _receiver(self, view: TeamView, inbox: np.ndarray, obstacles: np.ndarray, obstacle_ok: np.ndarray,
                  aim: np.ndarray) -> bh.Command:
        rb, wm = self.robot, self.wm
        pos, yaw = view.pos, view.yaw
        src = np.maximum(self._incoming, 0)
        ppos = np.take_along_axis(wm.mates, src[..., None, None].repeat(2, -1), axis=2)[:, :, 0]
        pflag = np.take_along_axis(inbox[..., MSG["pass_flag"]], src[..., None], axis=2)[..., 0]
        passed = np.round(pflag) == PASSED
        self._catching = (self._incoming >= 0) & passed
        wait = bh.move(pos, yaw, pos, bh.heading_to(pos, ppos), obstacles, obstacle_ok, rb)
        waiting = bh.Command.moving(wait, True)
        catch = bh.approach_and_catch(pos, yaw, wm.ball, wm.ball_vel, aim, obstacles, obstacle_ok, rb, behind=0.0)
        catch.dribble[:] = True
        aligned = np.abs(bh.wrap(bh.heading_to(pos, ppos) - yaw)) < np.radians(15)
        # READY once aligned to the passer; cleared when not receiving.
        self.passes.flag = np.where((self._incoming >= 0) & ~passed & aligned & (self.passes.flag == NONE), READY,
                                    np.where((self._incoming < 0) & (self.passes.flag == READY), NONE,
                                             self.passes.flag))
        return waiting.where(passed, catch)

    def _goalie(self, view: TeamView, role: np.ndarray, obstacles: np.ndarray, obstacle_ok: np.ndarray) -> bh.Command:
        """bGoalieDefend, and clearing a slow ball in our area; computed for the keeper's
        column only (the other robots get a zero Command) unless a role override gives the
        goalie role to another robot too (then for all)."""
        rb, wm, fs = self.robot, self.wm, view.field
        others = (role == R["goalie"]) & (np.arange(self.n) != self.goalie)[None]
        g = slice(self.goalie, self.goalie + 1) if self.goalie >= 0 and not others.any() else slice(None)
        pos, yaw, hold = view.pos[:, g], view.yaw[:, g], view.holding[:, g]
        obstacles, obstacle_ok = obstacles[:, g], obstacle_ok[:, g]
        ball, ball_vel = wm.ball[:, g], wm.ball_vel[:, g]
        defend = bh.goalie_defend(pos, yaw, ball, ball_vel, fs.half_length, fs.goal_width, rb)
        cmd = bh.Command.moving(defend)
        # Clear a slow ball in our penalty area when it is closest to it.
        in_area = (ball[..., 0] < -fs.half_length + fs.penalty_area_depth) & (
            np.abs(ball[..., 1]) < fs.penalty_area_width / 2)
        slow = norm2(ball_vel) < 1.0
        live = (view.phase == PLAY) | (view.phase == DROPPED_BALL)  # our set pieces: the Toucher's
        clear = in_area & slow & live[:, None]
        if clear.any():
            away = np.broadcast_to(np.array([0.0, 0.0]), pos.shape).copy()
            away[..., 1] = np.where(ball[..., 1] > 0, fs.half_width * 0.6, -fs.half_width * 0.6)
            catch = bh.approach_and_catch(pos, yaw, ball, ball_vel, away, obstacles, obstacle_ok, rb)
            kick = bh.kick_at(pos, yaw, away, hold, np.ones(yaw.shape), obstacles, obstacle_ok, rb,
                              tolerance=np.radians(20))
            cmd = cmd.where(clear, catch.where(hold, kick))
        out = bh.Command.zeros(self.B, self.n)
        out.vel[:, g], out.kick[:, g], out.lob[:, g], out.dribble[:, g] = cmd.vel, cmd.kick, cmd.lob, cmd.dribble
        return out

    def _set_play(self, view: TeamView, role: np.ndarray, cmd: bh.Command, obstacles: np.ndarray,
                  obstacle_ok: np.ndarray) -> bh.Command:
        """Toucher pushes the ball to the Replacer and withdraws; the Replacer waits, then plays.
        Computed on the fields with a Toucher or Replacer only."""
        f = np.flatnonzero(((role == R["toucher"]) | (role == R["replacer"])).any(1))
        sub = bh.Command(cmd.vel[f], cmd.kick[f], cmd.lob[f], cmd.dribble[f])
        # The Toucher pushes once the Replacer stands at its spot (or time runs short).
        rep = role[f] == R["replacer"]
        rep_d = np.where(rep, norm2(view.pos[f] - self._replacer_spot[f, None, :]), np.inf).min(1)
        volley = self._volley_sp[f] | (self._volley_robot[f] >= 0)
        goal = np.array([view.field.half_length + 0.3, 0.0])
        if volley.any():  # the volleying Replacer stands still, facing the goal
            err = np.abs(bh.wrap(bh.heading_to(view.pos[f], goal) - view.yaw[f]))
            steady = (err < np.radians(2.0)) & (norm2(view.vel[f, :, :2]) < 0.3)
            rep_d = np.where(volley & (~(rep & steady).any(1) | (rep_d > 0.3)), np.inf, rep_d)  # and on its spot
        ready = (rep_d < 0.8) | ~rep.any(1) | (self._sp_clock[f] > self.replacer_wait) | self._clearing[f]
        part = self._set_play_fields(sub, view.pos[f], view.yaw[f], view.ball_pos[f, :2], self._alone[f, 0],
                                     self._replacer_spot[f], role[f], obstacles[f], obstacle_ok[f], view.field,
                                     ready, self._clearing[f], volley, self._volley_robot[f] >= 0, goal)
        out = bh.Command(cmd.vel.copy(), cmd.kick.copy(), cmd.lob.copy(), cmd.dribble.copy())
        out.vel[f], out.kick[f], out.lob[f], out.dribble[f] = part.vel, part.kick, part.lob, part.dribble
        return out

    def _set_play_fields(self, cmd: bh.Command, pos: np.ndarray, yaw: np.ndarray, ball: np.ndarray,
                         alone: np.ndarray, replacer_spot: np.ndarray, role: np.ndarray, obstacles: np.ndarray,
                         obstacle_ok: np.ndarray, field, ready: np.ndarray, clearing: np.ndarray,
                         volley: np.ndarray, live: np.ndarray, goal: np.ndarray) -> bh.Command:
        """`_set_play` on a subset of fields: every argument has that leading dimension;
        ``ready`` (F,) the Toucher may push; ``clearing`` (F,) it kicks at full power;
        ``volley`` (F,) the lay-off-and-volley play (the Replacer lobs first time at ``goal``),
        ``live`` (F,) its ball is in play (the Replacer's lob is armed only then)."""
        rb = self.robot
        # Without a Replacer the Toucher plays the ball at the goal itself.
        spot = np.where(alone[:, None], np.array([field.half_length, 0.0]), replacer_spot)
        lay_off = volley & ~alone
        push_at = spot  # where the Toucher sends the ball
        if lay_off.any():  # just in front of the volleying Replacer's mouth, where it stands
            is_rep = role == R["replacer"]
            at = np.where(is_rep.any(1)[:, None], pos[np.arange(len(pos)), np.argmax(is_rep, 1)], spot)
            push_at = np.where(lay_off[:, None], volley_point(at, goal), spot)
        tspot = toucher_spot(ball, push_at, field)
        # Toucher: to its spot behind the ball (going round it), face the replacer, then
        # step in and push when aligned.
        rel = ball[:, None, :] - pos
        dist = norm2(rel)
        to_rep = push_at - ball
        to_rep = to_rep / np.maximum(norm2(to_rep)[..., None], 1e-9)
        b = (rel * to_rep[:, None, :]).sum(-1)  # how far behind the ball along the push, m
        behind = (b > 0.93 * dist) & (dist < 0.9)
        at_ball = behind | ((dist < 0.4) & (b > 0.7 * dist))  # not from aside
        # Not yet behind the ball: first to its side (a waypoint 0.85 m beside it, on the
        # robot's side), so the Toucher never runs through the ball to reach its spot.
        perp = np.stack([-to_rep[:, 1], to_rep[:, 0]], -1)[:, None, :]
        side = np.where(((pos - ball[:, None, :]) * perp).sum(-1) >= 0, 1.0, -1.0)[..., None]
        waypoint = ball[:, None, :] + 0.85 * side * perp - 0.5 * to_rep[:, None, :]  # b = 0.5 there
        lim = np.array([field.half_length + field.border - 0.3, field.half_width + field.border - 0.3])
        waypoint = np.clip(waypoint, -lim, lim)
        around = (b < 0.35) & (dist < 2.5) & ~at_ball
        target = np.where(around[..., None], waypoint, tspot[:, None, :])
        go = bh.move(pos, yaw, np.where((at_ball & ready[:, None])[..., None], ball[:, None, :], target),
                     bh.heading_to(pos, push_at[:, None, :]), obstacles, obstacle_ok, rb,
                     ball=np.where(at_ball[..., None], np.full_like(pos, 1e6),
                                   np.broadcast_to(ball[:, None], pos.shape)),
                     ball_radius=0.75, brake=3.0, max_speed=np.where(at_ball, 0.35, 1.0))
        push_d = norm2(push_at - ball)[:, None]
        arrive = np.where(lay_off, 2.5, 1.0)[:, None]  # a firmer lay-off: the volley needs no catch
        power = self.passes.kick_power(np.broadcast_to(push_d, dist.shape), rb.min_kick_speed, rb.flat_kick_speed,
                                       arrive=arrive)
        power = np.where(((alone | clearing) & ~lay_off)[:, None], 1.0, power)
        tolerance = np.where(lay_off, np.radians(3.0), np.radians(8.0))[:, None]  # the volley needs a precise lay-off
        aligned = np.abs(bh.wrap(bh.heading_to(pos, push_at[:, None, :]) - yaw)) < tolerance
        in_zone = at_ball & aligned & ready[:, None]
        toucher = bh.Command.moving(go)
        toucher.kick = np.where(in_zone, power, -1.0)
        cmd = cmd.where(role == R["toucher"], toucher)
        # Replacer: wait at the spot facing the ball, dribbler ready, keeping clear of the ball.
        # Volleying, it faces the goal; once the ball is live it stands its ground (no ball
        # avoidance), dribbler off, its lob armed.
        v = volley[:, None]
        face = np.where(v, bh.heading_to(pos, goal), bh.heading_to(pos, ball[:, None, :]))
        avoid = np.where((volley & live)[:, None, None], np.full_like(pos, 1e6), np.broadcast_to(ball[:, None], pos.shape))
        wait = bh.move(pos, yaw, np.broadcast_to(spot[:, None, :], pos.shape), face, obstacles, obstacle_ok, rb,
                       ball=avoid, ball_radius=0.8)
        replacer = bh.Command.moving(wait, ~np.broadcast_to(v, face.shape))
        if volley.any():
            lob = np.where((volley & live)[:, None], bh.lob_power(norm2(goal - pos) - 1.0, rb), -1.0)
            replacer.kick = np.where(v, lob, replacer.kick)
            replacer.lob = np.broadcast_to(v, face.shape).copy()
        return cmd.where(role == R["replacer"], replacer)

    def _record(self, view: TeamView, role: np.ndarray) -> None:
        free = (view.phase == PLAY) & ~view.holding.any(1)
        strikers = self.approaching.sum(1)
        self.stats["cycles"] += self.B
        self.stats["free_ball_cycles"] += int(free.sum())
        self.stats["one_striker_cycles"] += int((free & (strikers == 1)).sum())

    @property
    def coordination_success(self) -> float:
        """Fraction of free-ball cycles with exactly one robot going for the ball (nan before any)."""
        f = self.stats["free_ball_cycles"]
        return self.stats["one_striker_cycles"] / f if f else float("nan")


__all__ = ["CambadaTeam", "ROLES"]
