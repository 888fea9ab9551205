"""The schema-based hierarchical team (Pagello, D'Angelo, Menegatti) as a batched TeamPolicy.

Every control cycle runs the levels bottom up (docs/schema.md); each level reads the
levels below it and records what it decided in ``SchemaTeam.last`` (per field and robot):

0. **perception**: the robot's own perception (``view.perception``) and the distributed
   vision (`vision.fuse`: teammates' ball measurements from the radio, fused in the field
   frame); every perceptual schema of `schemas.PERCEPTUAL` evaluated;
1. **reactive**: the rule filters every motor command passes last (kickoff half, their
   set-piece circle, goal and penalty areas), recorded as the filters that acted;
2. **implicit coordination**: nearestToBall, from the robot's own belief alone;
3. **individual goal triggering**: each robot's goal (keep, wait, attack, support);
4. **dynamic role assignment**: master/supporter over the radio (`exchange.Exchange`);
5. **deliberative**: the ball holder's choice of shot, pass (and to whom) or release;
6. **learning**: the hook ``learning(view, last) -> (B, n) behaviour index or -1``
   (`BEHAVIOURS`), None by default, which replaces the behaviour the levels below chose
   (see docs/schema.md for how it relates to CAMBADA's role level).

A behaviour is one perceptual schema (its activation) and one motor schema (`BEHAVIOURS`);
the first activated behaviour in priority order fires and inhibits the ones after it.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from agents.cambada import behaviours as bh
from agents.cambada.geometry import norm2
from agents.cambada.passing import kick_power
from agents.cambada.setplay import KICKOFF_TAKER_LINE
from agents.cambada.setplays import respect_their_circle
from agents.schema import schemas as S
from agents.schema import vision
from agents.schema.exchange import MASTER, PACKET, SUPPORTER, Exchange
from agents.schema.params import SchemaParams
from soccer_env.config import RobotSpec
from soccer_env.referee import DROPPED_BALL, PLAY
from soccer_env.teams import TeamView

BEHAVIOURS = (
    ("keepGoal", "isGoalie", "keepGoal"),
    ("standOff", "theirSetPiece", "standOff"),
    ("kickNow", "inKickZone & mustRelease", "kickNow"),
    ("shoot", "haveBall & goalCounts & inShotRange & shotChosen", "kickToGoal"),
    ("pass", "haveBall & passChosen", "passTo"),
    ("longKick", "haveBall & mayTouch & ~ourSetPiece & (pressed | nearDribbleLimit) & ~releaseChosen", "kickForward"),
    ("release", "haveBall & (nearDribbleLimit | ~mayTouch)", "releaseBall"),
    ("carry", "haveBall", "carryBall"),
    ("giveWay", "(~mayTouch & ballNear) | (nearDribbleLimit & ~haveBall)", "giveWay"),
    ("takeSetPiece", "ourSetPiece & isMaster & mayTouch & ballKnown", "takeSetPiece"),
    ("receive", "isMaster & mayTouch & ballComing", "receiveBall"),
    ("chase", "isMaster & mayTouch & ballKnown", "chaseBall"),
    ("support", "isSupporter & ballKnown", "approachBall"),
    ("defend", "true", "playDefensive"),
)
"""(behaviour, perceptual schema that activates it, motor schema), highest priority first."""
B_IDX = {name: k for k, (name, _, _) in enumerate(BEHAVIOURS)}
GOALS = ("keep", "wait", "attack", "support")

_NV = len(vision.REPORT)
_NP = len(PACKET)
MSG_SIZE = _NV + _NP + 3
"""Packet: vision report, protocol part, holding flag, own position x, y."""
_HOLD, _X, _Y = _NV + _NP, _NV + _NP + 1, _NV + _NP + 2
AREA_MARGIN = 0.3
AREA_STAY = 8.0
TURN_COST = 1.5
"""Pass-target score cost per radian the holder must turn to face the teammate (m of
forward position)."""
TARGET_BONUS = 1.0
"""Score bonus (m of forward position) of the holder's pass target of the last cycle."""
GIVE_WAY = 2.0
"""The barred set-piece taker backs off while the ball is nearer than this, m."""


class SchemaTeam:
    """The schema-based team (see module doc).

    Args:
        params: `SchemaParams`, a dict of its options, or a ``"name=value,..."`` string
            (``make_team("schema:notify_time=0.2")``); None: the defaults.
        robot: the robots' `RobotSpec`.
        learning: the learning level's hook (module doc), or None.
        radio_channel: the name of the team's radio channel.
    """

    def __init__(self, params: SchemaParams | dict | str | None = None, *, robot: RobotSpec | None = None,
                 learning: Callable | None = None, radio_channel: str = "schema") -> None:
        if isinstance(params, str):
            params = SchemaParams.parse(params)
        elif not isinstance(params, SchemaParams):
            params = SchemaParams.from_dict(params)
        if learning is not None and not callable(learning):
            raise TypeError(f"learning must be callable(view, last) or None, got {type(learning).__name__}")
        self.params, self.robot, self.learning, self.radio_channel = params, robot or RobotSpec(), learning, radio_channel
        self.last: dict = {}

    # ------------------------------------------------------------------ TeamPolicy
    def reset(self, seed: int | None, team: str, sizes: tuple[int, int], num_fields: int) -> None:
        n, m = sizes
        self.B, self.n, self.m = num_fields, n, m
        self.goalie = 0 if n >= 2 else -1
        self.exchange = Exchange(num_fields, n)
        self.passed_until = np.full((num_fields, n), -np.inf)
        self.sp_ours = np.zeros(num_fields, bool)
        self.pa_clock = np.zeros((num_fields, n))
        self.prev_target = np.full((num_fields, n), -1)
        self.long_aim = np.full((num_fields, n, 2), np.nan)
        self.now = 0.0
        self.last = {}
        self.stats = {"play_cycles": 0, "two_master_cycles": 0, "no_master_cycles": 0, "passes": 0, "shots": 0,
                      "long_kicks": 0, "releases": 0}

    def act(self, view: TeamView) -> np.ndarray:
        p = self.params
        if view.rules is not None and 0 <= view.rules.goalkeeper < self.n:
            self.goalie = view.rules.goalkeeper
        field_player = np.arange(self.n) != self.goalie
        radio = view.radio.channel(self.radio_channel, MSG_SIZE)
        start = np.flatnonzero(view.episode_start)
        if len(start):
            radio.reset(start)
            self.exchange.reset_fields(start)
            self.passed_until[start] = -np.inf
            self.sp_ours[start] = False
            self.pa_clock[start] = 0.0
            self.prev_target[start] = -1
            self.long_aim[start] = np.nan
        inbox, age = radio.receive(self.now)
        # ---- level 0: perception and distributed vision
        w, fused = self._perceive(view, inbox, age, field_player)
        percepts = {name: fn(w) for name, fn in S.PERCEPTUAL.items()}
        # ---- level 2: implicit coordination
        nearest = percepts["nearestToBall"]
        # ---- level 3: individual goal triggering
        goal = np.where(percepts["isGoalie"], 0, np.where(percepts["theirSetPiece"] | percepts["kickoffWait"] & ~nearest,
                                                          1, np.where(nearest | percepts["haveBall"], 2, 3)))
        # ---- level 4: dynamic role assignment (master / supporter)
        masters, stamps, invited = self.exchange.heard(inbox[..., _NV:_NV + _NP], age, p.claim_timeout)
        recent = self.passed_until > self.now
        free_ok = percepts["mayTouch"] & percepts["ballKnown"] & ~recent
        d_me = S.ball_distance(w)
        d_mates = S.mate_ball_distance(w).min(-1)
        holder = percepts["haveBall"] & ~percepts["mateHasBall"]
        want = free_ok & (holder | (nearest & ~percepts["mateHasBall"]) | invited)
        keep = free_ok & ~percepts["mateHasBall"] & (percepts["haveBall"] | (d_me <= d_mates + p.yield_margin))
        eligible = np.broadcast_to(field_player[None], (self.B, self.n))
        self.exchange.step(self.now, want, keep, eligible, masters, stamps, p.notify_time)
        w.role = self.exchange.role
        percepts["isMaster"], percepts["isSupporter"] = S.is_master(w), S.is_supporter(w)
        # ---- level 5: deliberative (the ball holder's choice)
        target_idx, target_pos = self._pass_target(w)
        self._target_idx = target_idx
        has_target = target_idx >= 0
        need_pass = ~percepts["goalCounts"] | percepts["nearDribbleLimit"] | percepts["ourSetPiece"] | ~percepts["mayTouch"]
        # Once a goal would count, a holder out of shot range passes forward only to a
        # teammate at least `forward_pass` m nearer the goal line and within shot range (an
        # assist); otherwise it carries, unless pressed.
        ahead = np.take_along_axis(w.mates[..., 0], np.maximum(target_idx, 0)[..., None], 2)[..., 0]
        target_in_range = norm2(w.goal - target_pos) < p.shot_range
        forward = (percepts["goalCounts"] & ~percepts["inShotRange"] & (ahead > w.view.pos[..., 0] + p.forward_pass)
                   & target_in_range)
        pressed = percepts["pressed"]
        pass_chosen = has_target & (need_pass | forward | pressed)
        # Shoot when the goal would count, in range, and the path is clear (or the dribble
        # limit is near: a blocked shot beats a free kick to the opponents).
        shot_chosen = ~percepts["ourSetPiece"] & (percepts["shotClear"] | percepts["nearDribbleLimit"])
        # Near the dribble limit with nobody to pass to: a release (push ahead and catch it
        # again) when the way forward is open, else the long kick.
        release_chosen = ~pressed & self._way_open(w)
        # The set piece's taker pushes to the pass target, else to the nearest teammate.
        sp_target, sp_alone = self._set_piece_target(w, target_idx, target_pos)
        self._sp = (sp_target, sp_alone)
        self._w = w
        active = self._activation(percepts, pass_chosen, shot_chosen, release_chosen)
        chosen = np.where(active.any(-1), np.argmax(active, -1), B_IDX["defend"])
        # ---- level 6: learning (hook)
        learned = None
        if self.learning is not None:
            learned = self.learning(view, self.last)
            if learned is not None:
                learned = np.asarray(learned, int)
                if learned.shape != chosen.shape or learned.min() < -1 or learned.max() >= len(BEHAVIOURS):
                    raise ValueError(f"learning hook must return ({self.B}, {self.n}) ints in [-1, {len(BEHAVIOURS) - 1}]")
                chosen = np.where(learned >= 0, learned, chosen)
        # ---- motor schemas, then level 1: the reactive filters
        cmd = self._motor(w, chosen, target_pos, percepts)
        cmd.vel, filters = self._reactive(w, cmd.vel, percepts)
        self.long_aim[~((chosen == B_IDX["longKick"]) & percepts["haveBall"])] = np.nan
        # A kick is fired only where the command reaches a ball in the kicker's zone (the
        # set-piece taker commands its push while still stepping in).
        fires = (cmd.kick > 0) & percepts["inKickZone"]
        fired_pass = (chosen == B_IDX["pass"]) & fires
        fired_sp = (chosen == B_IDX["takeSetPiece"]) & fires & (self._sp_idx >= 0)
        target_idx = np.where(fired_sp, self._sp_idx, target_idx)
        fired_pass = fired_pass | fired_sp
        if fired_pass.any():
            self.passed_until = np.where(fired_pass, self.now + p.pass_time, self.passed_until)
            self.exchange.pass_to = np.where(fired_pass, target_idx, self.exchange.pass_to)
            self.exchange.pass_until = np.where(fired_pass, self.now + p.pass_time, self.exchange.pass_until)
            self.stats["passes"] += int(fired_pass.sum())
        self.stats["shots"] += int(((chosen == B_IDX["shoot"]) & fires).sum())
        self.stats["long_kicks"] += int(((chosen == B_IDX["longKick"]) & fires).sum())
        self.stats["releases"] += int(((chosen == B_IDX["release"]) & fires).sum())
        self.exchange.pass_to = np.where(self.exchange.pass_until > self.now, self.exchange.pass_to, -1)
        # ---- radio out: vision report, protocol, holding, pose
        own = vision.own_measurement(view.perception, view.pos)
        packet = np.concatenate([vision.report(*own), self.exchange.packet(),
                                 np.asarray(view.holding, float)[..., None], view.pos], -1)
        if radio.send(self.now, packet):
            self.exchange.sent(self.now)
        self.exchange.settle(self.now, p.notify_time)
        self._count(view)
        self.last = {
            "perception": {**percepts, "ball": fused.pos, "ball_std": fused.std, "ball_sources": fused.sources},
            "reactive": filters,
            "implicit": nearest,
            "goal": np.array(GOALS, object)[goal],
            "role": self.exchange.names(),
            "heard": masters,
            "deliberative": {"pass_target": np.where(pass_chosen, target_idx, -1), "shoot": shot_chosen,
                             "release": release_chosen},
            "learning": learned,
            "behaviour": np.array([b[0] for b in BEHAVIOURS], object)[chosen],
        }
        self.now += view.dt
        return cmd.to_actions()

    def describe(self, field: int = 0) -> list[dict]:
        """The last cycle's record of every robot of ``field``, level by level (inspection)."""
        L = self.last
        return [{"robot": i, "goal": L["goal"][field, i], "role": L["role"][field, i],
                 "behaviour": L["behaviour"][field, i], "pass_target": int(L["deliberative"]["pass_target"][field, i]),
                 "reactive": [k for k, v in L["reactive"].items() if v[field, i]],
                 "percepts": [k for k, v in L["perception"].items() if v.dtype == bool and v[field, i]]}
                for i in range(self.n)]

    @property
    def master_figures(self) -> dict:
        """Fractions of in-play cycles (per field) with two or more masters and with none."""
        c = max(self.stats["play_cycles"], 1)
        return {"play_cycles": self.stats["play_cycles"], "two_masters": self.stats["two_master_cycles"] / c,
                "no_master": self.stats["no_master_cycles"] / c}

    # ------------------------------------------------------------------ levels
    def _perceive(self, view: TeamView, inbox: np.ndarray, age: np.ndarray, field_player: np.ndarray):
        p, per = self.params, view.perception
        B, n = self.B, self.n
        own = vision.own_measurement(per, view.pos)
        fused = vision.fuse(own, inbox[..., :_NV], age, np.asarray(view.sensing_noise, float), p.vision_max_age,
                            p.vision_drift, p.vision_floor)
        others = ~np.eye(n, dtype=bool)[None]
        heard = (age < 1.0) & others
        seen_mate = per.sees_mate & others
        mates = np.where(seen_mate[..., None], per.mates, inbox[..., [_X, _Y]])
        mate_ok = seen_mate | heard
        # A teammate holds the ball: its fresh packet says so, or it is seen at the ball the robot sees.
        near = norm2(per.mates - per.ball[:, :, None, :]) < 0.35
        mate_holds = ((heard & (age <= p.claim_timeout) & (inbox[..., _HOLD] > 0.5))
                      | (seen_mate & near & per.sees_ball[..., None]))
        opp_age = per.opp_age if per.opp_age is not None else np.where(per.sees_opp, 0.0, np.inf)
        opp_ok = per.sees_opp | (opp_age < 2.0)
        obstacles = np.concatenate([mates, per.opps], 2)
        obstacle_ok = np.concatenate([mate_ok, opp_ok], 2)
        # The taker of our last set piece may not touch the ball before a teammate has.
        setpiece = (view.phase != PLAY) & (view.phase != DROPPED_BALL)
        self.sp_ours = np.where(setpiece, view.restart_ours > 0, np.where(view.phase == DROPPED_BALL, False,
                                                                            self.sp_ours))
        touched = np.asarray(view.touched, bool)
        barred = (self.sp_ours & (view.phase == PLAY))[:, None] & touched & (touched.sum(1) == 1)[:, None]
        w = S.World(view, p, self.robot, self.now, fused.pos, fused.vel, fused.known, per.sees_ball, mates, mate_ok,
                    mate_holds, obstacles, obstacle_ok, per.opps, opp_ok, field_player, self.goalie,
                    self.exchange.role, barred, self.sp_ours)
        passing = heard & (inbox[..., _NV + 2] >= 0) & (age <= p.pass_time)
        w.mate_out = barred[:, None, :] | passing
        return w, fused

    def _pass_target(self, w: S.World) -> tuple[np.ndarray, np.ndarray]:
        """(B, n) the teammate robot i would pass to (-1 none) and (B, n, 2) where it is: a
        known field player at pass_min..pass_max whose line is clear of known opponents by
        0.8 m, the furthest forward (supporters preferred)."""
        p = self.params
        pos = w.view.pos
        rel = w.mates - pos[:, :, None, :]
        d = norm2(rel)
        ok = w.mate_ok & w.field_player[None, None, :] & (d >= p.pass_min) & (d <= p.pass_max)
        if w.barred.any():
            ok &= ~w.barred[:, None, :]
        # Line clear: no known opponent within 0.8 m of the segment.
        u = rel / np.maximum(d, 1e-9)[..., None]
        orel = w.opps[:, :, None, :, :] - pos[:, :, None, None, :]               # (B, n, 1, m, 2)
        t = np.clip((orel * u[..., None, :]).sum(-1), 0.0, d[..., None])         # (B, n, n, m)
        gap = norm2(orel - u[..., None, :] * t[..., None])
        blocked = (w.opp_ok[:, :, None, :] & (gap < 0.8) & (t > 0.3)).any(-1)
        ok &= ~blocked
        # Forward is better, about 4 m is best, and a teammate the holder already faces
        # beats one it must turn to (turning with the ball is slow).
        turn = np.abs(bh.wrap(np.arctan2(rel[..., 1], rel[..., 0]) - w.view.yaw[..., None]))
        score = w.mates[..., 0] - 0.3 * np.abs(d - 4.0) - TURN_COST * turn
        # Commitment: the target of the last cycle keeps a bonus, so the holder turning to
        # it does not switch between teammates of about the same score.
        score = score + np.where(np.arange(self.n)[None, None, :] == self.prev_target[..., None], TARGET_BONUS, 0.0)
        score = np.where(ok, score, -np.inf)
        idx = np.argmax(score, -1)
        idx = np.where(np.isfinite(score.max(-1)), idx, -1)
        self.prev_target = np.where(np.asarray(w.view.holding, bool), idx, -1)
        target = np.take_along_axis(w.mates, np.maximum(idx, 0)[..., None, None], 2)[:, :, 0]
        return idx, target

    def _set_piece_target(self, w: S.World, idx: np.ndarray, pos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(B, n, 2) where the set-piece taker pushes the ball: its pass target, else the
        nearest known field teammate at 1 m or more; (B, n) bool none known (it plays at
        the goal)."""
        d = norm2(w.mates - w.view.pos[:, :, None, :])
        ok = w.mate_ok & w.field_player[None, None, :] & (d >= 1.0)
        near = np.argmin(np.where(ok, d, np.inf), -1)
        fallback = np.take_along_axis(w.mates, near[..., None, None], 2)[:, :, 0]
        have = ok.any(-1)
        target = np.where((idx >= 0)[..., None], pos, fallback)
        self._sp_idx = np.where(idx >= 0, idx, np.where(have, near, -1))
        return target, (idx < 0) & ~have

    def _long_aim(self, w: S.World, on: np.ndarray) -> np.ndarray:
        """(B, n, 2) the long kick's target, chosen when the robot starts it and kept while
        it holds the ball (the open direction would flicker while it turns)."""
        fresh = on & np.isnan(self.long_aim[..., 0])
        if fresh.any():
            self.long_aim = np.where(fresh[..., None], S.long_kick_target(w), self.long_aim)
        return np.where(np.isnan(self.long_aim), w.view.pos, self.long_aim)

    def _kick_now_aim(self, w: S.World, target: np.ndarray, P: dict) -> tuple[np.ndarray, np.ndarray]:
        """kickNow's target and power: the goal when a goal would count in shot range, else
        the pass target, else the release push forward."""
        rb = w.robot
        d = norm2(target - w.view.pos)
        have = (self._target_idx >= 0)[..., None]
        shot = (P["goalCounts"] & P["inShotRange"])[..., None]
        ahead = S.long_kick_target(w)
        aim = np.where(shot, S._aim(w), np.where(have, target, ahead))
        power = np.where(shot[..., 0], 1.0, np.where(have[..., 0], S.pass_power(d, w),
                                                     kick_power(norm2(ahead - w.view.pos), rb.min_kick_speed,
                                                                  rb.flat_kick_speed, arrive=1.0)))
        return aim, power

    def _way_open(self, w: S.World) -> np.ndarray:
        """(B, n) no known opponent within 1 m of the release push's path (`release_distance`
        + 1 m along the open forward direction)."""
        head = S._forward_open(w, self.params.release_distance + 1.0)
        end = w.view.pos + np.stack([np.cos(head), np.sin(head)], -1) * (self.params.release_distance + 1.0)
        return bh.path_clear(w.view.pos, end, w.opps, w.opp_ok, clearance=1.0)

    def _activation(self, P: dict, pass_chosen: np.ndarray, shot_chosen: np.ndarray,
                    release_chosen: np.ndarray) -> np.ndarray:
        """(B, n, len(BEHAVIOURS)) bool: each behaviour's perceptual schema (`BEHAVIOURS`)."""
        t = np.ones_like(P["haveBall"])
        conds = [P["isGoalie"], P["theirSetPiece"] & ~P["isGoalie"], P["inKickZone"] & P["mustRelease"] & ~P["isGoalie"],
                 P["haveBall"] & P["goalCounts"] & P["inShotRange"] & shot_chosen,
                 P["haveBall"] & pass_chosen,
                 P["haveBall"] & P["mayTouch"] & ~P["ourSetPiece"] & (P["pressed"] | P["nearDribbleLimit"]) & ~release_chosen,
                 P["haveBall"] & (P["nearDribbleLimit"] | ~P["mayTouch"]), P["haveBall"],
                 (~P["mayTouch"] & (S.ball_distance(self._w) < GIVE_WAY)) | (P["nearDribbleLimit"] & ~P["haveBall"]),
                 P["ourSetPiece"] & P["isMaster"] & P["mayTouch"] & P["ballKnown"],
                 P["isMaster"] & P["mayTouch"] & P["ballComing"],
                 P["isMaster"] & P["mayTouch"] & P["ballKnown"], P["isSupporter"] & P["ballKnown"], t]
        return np.stack(conds, -1)

    def _motor(self, w: S.World, chosen: np.ndarray, target: np.ndarray, P: dict) -> bh.Command:
        """The chosen behaviours' motor schemas (each computed only where chosen)."""
        cmd = bh.Command.zeros(self.B, self.n)
        rank = self._support_rank(w)
        def on(name):
            return chosen == B_IDX[name]
        if on("keepGoal").any():
            cmd = cmd.where(on("keepGoal"), S.keep_goal(w))
        if on("standOff").any():
            cmd = cmd.where(on("standOff"), S.stand_off(w, rank, on("standOff")))
        if on("shoot").any():
            cmd = cmd.where(on("shoot"), S.kick_to_goal(w, on("shoot")))
        if on("pass").any():
            cmd = cmd.where(on("pass"), S.pass_to(w, target))
        if on("kickNow").any():
            cmd = cmd.where(on("kickNow"), S.kick_now(w, *self._kick_now_aim(w, target, P)))
        if on("longKick").any():
            cmd = cmd.where(on("longKick"), S.kick_forward(w, self._long_aim(w, on("longKick"))))
        if on("release").any():
            cmd = cmd.where(on("release"), S.release_ball(w))
        if on("carry").any():
            cmd = cmd.where(on("carry"), S.carry_ball(w, on("carry")))
        if on("giveWay").any():
            cmd = cmd.where(on("giveWay"), S.give_way(w, on("giveWay")))
        if on("takeSetPiece").any():
            cmd = cmd.where(on("takeSetPiece"), S.take_set_piece(w, on("takeSetPiece"), *self._sp))
        if on("receive").any():
            cmd = cmd.where(on("receive"), S.receive_ball(w, on("receive")))
        if on("chase").any():
            cmd = cmd.where(on("chase"), S.chase_ball(w, on("chase")))
        if on("support").any():
            cmd = cmd.where(on("support"), S.approach_support(w, rank, on("support")))
        if on("defend").any():
            cmd = cmd.where(on("defend"), S.play_defensive(w, on("defend")))
        return cmd

    def _support_rank(self, w: S.World) -> np.ndarray:
        """(B, n) rank of each field player among the field players that are not master
        (robot index order), as every robot knows the roles (its own; the others are ranked
        by index, masters they heard of left out)."""
        nm = w.field_player[None, :] & (w.role != MASTER)
        return np.cumsum(nm, 1) - 1

    def _reactive(self, w: S.World, vel: np.ndarray, P: dict) -> tuple[np.ndarray, dict]:
        """(B, n, 3) ``vel`` through the rule filters, and name -> (B, n) bool where each acted."""
        view, r = w.view, w.view.rules
        B, n = self.B, self.n
        fs = view.field
        acted = {}
        boxes = []
        master = w.role == MASTER
        if P["kickoffWait"].any():
            line = np.where(master, KICKOFF_TAKER_LINE, -0.3)
            lo = np.stack([line, np.full(line.shape, -1e3)], -1)
            on = P["kickoffWait"]
            boxes.append(("kickoffHalf", np.where(on[..., None], lo, 1e4), np.full(lo.shape, 1e4 + 1.0), on))
        if r is not None and r.area_rules:
            in_pa = (np.abs(view.pos[..., 0]) > fs.half_length - fs.penalty_area_depth) & (
                np.abs(view.pos[..., 1]) < fs.penalty_area_width / 2)
            self.pa_clock = np.where(in_pa & ~P["isGoalie"], self.pa_clock + view.dt, 0.0)
            fresh = self.pa_clock < AREA_STAY
            fp = ~P["isGoalie"] & ~(P["ourSetPiece"] & master)
            hl, mg = fs.half_length, AREA_MARGIN
            for side in (-1.0, 1.0):
                ga = (np.array([hl - fs.goal_area_depth - mg, -fs.goal_area_width / 2 - mg]),
                      np.array([hl + 3.0, fs.goal_area_width / 2 + mg]))
                pa = (np.array([hl - fs.penalty_area_depth - mg, -fs.penalty_area_width / 2 - mg]),
                      np.array([hl + 3.0, fs.penalty_area_width / 2 + mg]))
                allowed = master & fresh  # only the master may enter a penalty area, for a while
                for name, (lo, hi), who in (("goalArea", ga, fp), ("penaltyArea", pa, fp & ~allowed)):
                    if side < 0:
                        lo, hi = np.array([-hi[0], lo[1]]), np.array([-lo[0], hi[1]])
                    boxes.append((name, np.where(who[..., None], lo, 1e4), np.where(who[..., None], hi, 1e4 + 1.0),
                                  who))
        actual = view.vel[..., :2]
        before = vel.copy()
        if boxes:
            def keep_out(world):
                for _, lo, hi, _ in boxes:
                    world = bh.respect_box(view.pos, world, lo, hi, self.robot, actual)
                return world
            vel = bh.in_world(vel, view.yaw, keep_out)
        changed = np.abs(vel - before).max(-1) > 1e-9
        for name, _, _, who in boxes:
            acted[name] = acted.get(name, np.zeros((B, n), bool)) | (who & changed)
        their = P["theirSetPiece"][:, 0]
        acted["theirCircle"] = np.zeros((B, n), bool)
        if their.any():
            f = np.flatnonzero(their)
            out = vel.copy()
            out[f] = respect_their_circle(view.pos[f], view.yaw[f], vel[f], actual[f], w.ball[f], self.robot)
            acted["theirCircle"][f] = np.abs(out[f] - vel[f]).max(-1) > 1e-9
            vel = out
        return vel, acted

    def _count(self, view: TeamView) -> None:
        play = view.phase == PLAY
        masters = (self.exchange.role == MASTER).sum(1)
        self.stats["play_cycles"] += int(play.sum())
        self.stats["two_master_cycles"] += int((play & (masters >= 2)).sum())
        self.stats["no_master_cycles"] += int((play & (masters == 0)).sum())


__all__ = ["SchemaTeam", "BEHAVIOURS", "GOALS", "MSG_SIZE"]
