"""The Striker: shot aim, shoot > pass > clear > dribble > catch, lob, poke and fight kicks,
and the tackle. Positions in the team frame (x towards the goal attacked), metres.

* **Aim** (`shot_aim`): the side of the goal away from the opponent closest to its centre.
* **Behaviours by priority with commitment** (`behaviours.arbitrate`): shoot (held ball,
  aim within ``shot_range`` with a clear path), pass (a good receiver, `passing`), clear
  (under pressure: kick towards the open direction), dribble (carry towards the goal),
  catch (approach the free ball); a lob at the goal beyond 4.8 m, up to ``empty_goal_lob``
  m when the goal is unguarded, 12.5 m otherwise.
* **Poke** (`poke`): a loose ball in the kick zone with the aim point within
  ``poke_angle`` of the heading and a clear path is kicked at once; in a fight for the ball
  (an opponent within `FIGHT_DISTANCE` of it) it is kicked at once when the heading lies
  within `FIGHT_KICK_ANGLE` of the attacking direction.
* **Tackle**: a ball an opponent holds is approached straight, facing it, so a side-on
  contact puts it in our kick zone, which breaks the hold (and the fight kick sends it away).
"""

from __future__ import annotations

import numpy as np

from agents.cambada import behaviours as bh
from agents.cambada import kernels_striker as ks
from agents.cambada.cycle import DRIBBLE_BRAKING, DRIBBLE_MARGIN, Cycle
from agents.cambada.geometry import norm2
from agents.cambada.kernels import shot_aim_rows
from agents.cambada.params import StrikerParams
from agents.cambada.passing import NONE, PassProtocol
from soccer_env.config import RobotSpec

FIGHT_KICK_ANGLE = np.radians(90.0)
"""A fought-for loose ball in the kick zone is kicked at once when the heading lies within
this angle of the attacking direction (+x), rad."""
FIGHT_DISTANCE = 0.7
"""An opponent this close to the ball makes it a fight for the ball, m."""
GUARDED_LOB = 12.5
"""Longest lob at a guarded goal, m (it lands about a metre before the goal line)."""
RELEASE_POWER = 0.15
"""Kick power of the release before the dribble limit (`Striker.release`): the ball rolls
about 2 m/s ahead and the robot takes it again in a new contact."""
RELEASE_TOLERANCE = np.radians(35.0)
"""Heading error within which the release kick fires, rad."""
BACK_PASS = -3.0
"""While a goal would not count (`cycle.Cycle.goal_counts`) a pass may go to a teammate
up to this far behind the passer (x, m; normally it must be 0.5 m ahead)."""
SHOOT, PASS, CLEAR, DRIBBLE, CATCH, LOB = range(6)
"""The Striker's behaviours, in priority order (`behaviours.arbitrate`)."""


def shot_aim(c: Cycle) -> np.ndarray:
    """(B, n, 2) every robot's shot target: 0.3 m behind the goal line, 60 % of the half goal
    width to the side away from the opponent closest to the goal's centre in the robot's
    own estimate (`Cycle.opps`); compiled (`kernels.shot_aim_rows`), equal to `shot_aim_numpy`."""
    fs = c.view.field
    out = np.empty(c.opps.shape[:2] + (2,))
    shot_aim_rows(c.opps, float(fs.half_length), float(fs.goal_width), out)
    return out


def shot_aim_numpy(c: Cycle) -> np.ndarray:
    """The numpy reference of `shot_aim`."""
    fs, B, n = c.view.field, c.B, c.n
    gx = fs.half_length
    opp = c.opps                                                        # (B, n, m, 2)
    d = norm2(opp - np.array([gx, 0.0]))
    keeper_y = np.take_along_axis(opp[..., 1], np.argmin(d, axis=2)[..., None], 2)[..., 0]
    y = np.where(keeper_y > 0, -0.6, 0.6) * fs.goal_width / 2
    return np.stack([np.full((B, n), gx + 0.3), y], -1)


def on_fields(f: np.ndarray, B: int, n: int, fn, *args, **kwargs) -> bh.Command:
    """``fn`` (a behaviour returning a Command) evaluated on fields ``f`` only; elsewhere a
    Command that stands still without kicking. Array arguments with a leading field
    dimension ``B`` are sliced."""
    def cut(x):
        return x[f] if isinstance(x, np.ndarray) and x.ndim and x.shape[0] == B else x

    part = fn(*[cut(a) for a in args], **{k: cut(v) for k, v in kwargs.items()})
    out = bh.Command.zeros(B, n)
    out.vel[f], out.kick[f], out.lob[f], out.dribble[f] = part.vel, part.kick, part.lob, part.dribble
    return out


class Striker:
    """The Striker behaviour with its commitment state (the running behaviour per robot)."""

    def __init__(self, params: StrikerParams, robot: RobotSpec) -> None:
        self.p, self.robot = params, robot
        self.poke_angle = np.radians(params.poke_angle)
        self._prm_src = None  # what the cached parameter vector was made for (`_params`)

    def reset(self, B: int, n: int) -> None:
        """New team of n robots on B fields."""
        self.behaviour = np.full((B, n), -1)  # the running behaviour (SHOOT..LOB), -1 none

    def reset_fields(self, fields: np.ndarray) -> None:
        self.behaviour[fields] = -1

    def command(self, c: Cycle, passes: PassProtocol, aim: np.ndarray, mask: np.ndarray,
                was_striker: np.ndarray) -> tuple[bh.Command, np.ndarray, np.ndarray]:
        """Commands of the robots in ``mask`` (B, n) playing as Striker, towards ``aim``
        (B, n, 2); ``was_striker`` (B, n) had the role last cycle (its behaviour commitment
        carries over). Returns the Command, the robots that start a pass this cycle (B, n)
        bool and their receivers (B, n) (to `PassProtocol.start`). Compiled
        (`kernels_striker.striker_decide` and ``striker_finish``, numpy's arctan2 between
        them), equal to `command_numpy` bit for bit."""
        view, wm = c.view, c.wm
        pos, yaw, vel = view.pos, view.yaw, view.vel
        B, n = yaw.shape
        d = aim - pos
        h_aim = np.arctan2(d[..., 1], d[..., 0])
        prm = self._params(view.field, passes, c.rules, n)
        out_vel, out_kick = np.empty((B, n, 3)), np.empty((B, n))
        outb, info = np.empty((3, B, n), bool), np.empty((7, B, n), np.int64)
        P, CI = np.empty((5, 3 * B * n)), np.empty(B * n, np.int64)
        hold = view.holding
        R, Rc = ks.striker_decide(pos, yaw, hold, mask, was_striker, self.behaviour, aim, h_aim, c.opps, c.opp_known,
                                  wm.mates, wm.mate_ok, wm.opps, c.field_player,
                                  np.asarray(view.touched, bool) if prm[ks.P_NEED_TOUCHES] > 1 else hold,
                                  c.goal_open_own, c.obstacles, c.obstacle_ok, wm.ball, wm.ball_vel, vel,
                                  view.carried if prm[ks.P_DRIBBLE_ON] else out_kick, passes.flag, prm, out_vel,
                                  out_kick, outb, info, P, CI)
        if R:  # the kicks' and moves' headings by numpy's arctan2, then the rest compiled
            ang = np.arctan2(P[0, :R], P[1, :R])
            face_clear = ang
            if Rc:  # the clearances: the heading that sends the ball there with the robot's motion
                sp = prm[ks.P_MIN_KICK] + 0.8 * (prm[ks.P_FLAT_KICK] - prm[ks.P_MIN_KICK])
                out = ang[CI[:Rc]]
                face_clear = np.arctan2(np.sin(out) * sp - P[2, :Rc], np.cos(out) * sp - P[3, :Rc])
            ks.striker_finish(pos, yaw, hold, aim, wm.ball, c.obstacles, c.obstacle_ok, ang, face_clear, info, P, prm,
                              out_vel, out_kick, outb)
        return bh.Command(out_vel, out_kick, outb[0], outb[1]), outb[2], info[ks.I_RECEIVER]

    def _params(self, field, passes: PassProtocol, rules, n: int) -> np.ndarray:
        """The parameter vector of `kernels_striker` (its ``P_*`` layout) for the field (a
        `FieldSpec`), the pass protocol's distances and clearance, the rules in force (a
        `RulesSpec` or None) and n robots, cached. The goal touches needed and the dribble
        limit's margin as `cycle.Cycle.goal_counts` and ``near_dribble_limit`` (the kernel
        computes those)."""
        src = self._prm_src
        if (src is not None and src[0] is field and src[1] is rules and src[2] == n
                and src[3] == (passes.min_distance, passes.max_distance, passes.clearance)):
            return self._prm
        half_length = float(field.half_length)
        need = 0 if rules is None else min(rules.goal_touches, n)
        limit = 0.0 if rules is None else rules.dribble_limit
        p, rb = self.p, self.robot
        offsets = np.linspace(-np.radians(100), np.radians(100), ks.N_OFFSETS)  # open_direction's candidates
        top = [p.shot_range, p.shot_clearance, self.poke_angle, p.empty_goal_lob, 1.0 if p.tackle else 0.0,
               GUARDED_LOB, FIGHT_DISTANCE, FIGHT_KICK_ANGLE, RELEASE_POWER, RELEASE_TOLERANCE, BACK_PASS,
               passes.min_distance, passes.max_distance, passes.clearance, half_length,
               bh.OBSTACLE_RADIUS + rb.radius + 0.35, rb.max_speed, rb.max_turn_rate, rb.max_turn_accel,
               rb.max_accel, rb.ball_max_turn_accel, rb.ball_max_turn_rate, rb.grab_distance,
               np.tan(rb.grab_angle), rb.flat_kick_speed, rb.lob_kick_speed, rb.min_kick_speed,
               np.cos(rb.lob_angle), np.sin(2 * rb.lob_angle), bh.KICK_TOLERANCE, np.radians(15), need,
               1.0 if limit > 0 else 0.0, limit - DRIBBLE_MARGIN, 2 * DRIBBLE_BRAKING]
        assert len(top) == ks.P_OFFSETS
        self._prm = np.array(top + list(offsets), float)
        self._prm_src = (field, rules, n, (passes.min_distance, passes.max_distance, passes.clearance))
        return self._prm

    def command_numpy(self, c: Cycle, passes: PassProtocol, aim: np.ndarray, mask: np.ndarray,
                      was_striker: np.ndarray) -> tuple[bh.Command, np.ndarray, np.ndarray]:
        """The numpy reference of `command`."""
        rb, wm, view = self.robot, c.wm, c.view
        B, n = c.B, c.n
        pos, yaw, hold = view.pos, view.yaw, view.holding
        obstacles, obstacle_ok = c.obstacles, c.obstacle_ok
        goal = np.array([view.field.half_length, 0.0])
        opp, opp_ok = c.opps, c.opp_known  # each robot's own estimate
        goal_dist = norm2(aim - pos)
        # Shot, pass and clearance choices matter only on fields where a Striker holds the ball.
        f = np.flatnonzero((hold & mask).any(1))
        shot_clear = np.zeros((B, n), bool)
        receiver = np.full((B, n), -1)
        escape = yaw.copy()
        if len(f):
            shot_clear[f] = bh.path_clear(pos[f], aim[f], opp[f], opp_ok[f], clearance=self.p.shot_clearance)
            receiver[f] = passes.choose_receiver(pos[f], wm.mates[f], wm.mate_ok[f], wm.opps[f], opp_ok[f],
                                                 np.broadcast_to(c.field_player, (len(f), n)))
            lone = ~c.goal_counts[f]  # a goal needs another touch first: passes backwards too
            if lone.any():
                back = passes.choose_receiver(pos[f], wm.mates[f], wm.mate_ok[f], wm.opps[f], opp_ok[f],
                                              np.broadcast_to(c.field_player, (len(f), n)), ahead=BACK_PASS)
                receiver[f] = np.where(lone & (receiver[f] < 0), back, receiver[f])
            escape[f] = bh.open_direction(pos[f], yaw[f], opp[f], opp_ok[f], prefer=bh.heading_to(pos[f], aim[f]),
                                          turn_cost=0.6)
        choice = self._choose(c, hold, goal_dist, shot_clear, receiver, opp, was_striker)
        catch = self._catch(c, aim, mask)
        no_pass = np.zeros((B, n), bool)
        if not hold.any():  # nobody has the ball: only the approach matters
            return self.back_off(c, self.poke(c, catch, aim, goal_dist, opp, opp_ok), mask), no_pass, receiver
        # Every behaviour's command is computed only if some robot chose it (they are pure;
        # a Command.where with no robot chosen changes nothing).
        vel2 = view.vel[..., :2]
        chose = {k: bool((choice == k).any()) for k in (SHOOT, PASS, CLEAR, DRIBBLE, LOB)}
        start = (choice == PASS) & (passes.flag == NONE)
        release = mask & hold & c.near_dribble_limit & (choice != SHOOT) & (choice != LOB) & (choice != PASS)
        if chose[CLEAR] or release.any():
            out_point = pos + 5.0 * np.stack([np.cos(escape), np.sin(escape)], -1)
        cmd = catch
        if chose[DRIBBLE] or start.any():
            carry = bh.dribble(pos, yaw, np.broadcast_to(goal, pos.shape), bh.heading_to(pos, aim), obstacles,
                               obstacle_ok, rb, speed=0.6, mask=mask & hold)
            cmd = cmd.where(choice == DRIBBLE, carry)
        if chose[CLEAR]:
            clear = on_fields(f, B, n, bh.kick_at, pos, yaw, out_point, hold, np.full(yaw.shape, 0.8), obstacles,
                              obstacle_ok, rb, tolerance=np.radians(15), vel=vel2, clear_length=0.6)
            # Until the kick is possible, carry the ball out of the crowd towards the open side.
            escape_run = bh.dribble(pos, yaw, out_point, escape, obstacles, obstacle_ok, rb, speed=0.8,
                                    mask=mask & hold)
            clear.vel[..., :2] = np.where((clear.kick > 0)[..., None], clear.vel[..., :2], escape_run.vel[..., :2])
            cmd = cmd.where(choice == CLEAR, clear)
        if chose[SHOOT]:
            shoot = on_fields(f, B, n, bh.kick_at, pos, yaw, aim, hold, np.ones(yaw.shape), obstacles, obstacle_ok,
                              rb, vel=vel2)
            cmd = cmd.where(choice == SHOOT, shoot)
        if chose[LOB]:
            lob = on_fields(f, B, n, bh.kick_at, pos, yaw, aim, hold, bh.lob_power(goal_dist - 1.0, rb), obstacles,
                            obstacle_ok, rb, vel=vel2, lob=True, clear_length=0.4)
            cmd = cmd.where(choice == LOB, lob)
        cmd = self.poke(c, cmd, aim, goal_dist, opp, opp_ok)
        if release.any():
            cmd = cmd.where(release, self.release(c, out_point, obstacles, obstacle_ok))
        cmd = self.back_off(c, cmd, mask & ~hold)
        # Start a pass: the protocol takes over from the next cycle (role Passer); meanwhile carry.
        if start.any():
            cmd = cmd.where(start, carry)
        return cmd, start, receiver

    def release(self, c: Cycle, point: np.ndarray, obstacles: np.ndarray, obstacle_ok: np.ndarray) -> bh.Command:
        """Let the held ball go before the dribble limit (``rules.dribble_limit``): stop,
        turn towards ``point`` (B, n, 2) and kick it softly (`RELEASE_POWER`) once within
        `RELEASE_TOLERANCE`; the dribbler is off meanwhile."""
        view = c.view
        cmd = bh.kick_at(view.pos, view.yaw, point, view.holding, np.full(view.yaw.shape, RELEASE_POWER), obstacles,
                         obstacle_ok, self.robot, tolerance=RELEASE_TOLERANCE, clear_length=0.3)
        cmd.dribble[:] = False
        return cmd

    def back_off(self, c: Cycle, cmd: bh.Command, mask: np.ndarray) -> bh.Command:
        """``cmd`` with the robots in ``mask`` (B, n) that push a loose ball near the dribble
        limit (`cycle.Cycle.near_dribble_limit`, contact without holding) stepping back from
        it, facing it, dribbler off and no kick: the contact ends and a new one starts afresh."""
        go = mask & c.near_dribble_limit
        if not go.any():
            return cmd
        pos, ball = c.view.pos, c.wm.ball
        away = pos - ball
        away = away / np.maximum(norm2(away), 1e-9)[..., None]
        vel = bh.move(pos, c.view.yaw, ball + 0.9 * away, bh.heading_to(pos, ball), c.obstacles, c.obstacle_ok,
                      self.robot, max_speed=0.5, mask=go)
        return cmd.where(go, bh.Command.moving(vel))

    def _choose(self, c: Cycle, hold: np.ndarray, goal_dist: np.ndarray, shot_clear: np.ndarray,
                receiver: np.ndarray, opp: np.ndarray, was_striker: np.ndarray) -> np.ndarray:
        """(B, n) the behaviour (SHOOT..LOB) by priority with commitment; updates the
        commitment state of last cycle's Strikers."""
        pos, rng = c.view.pos, self.p.shot_range
        counts = c.goal_counts  # no shot or lob whose goal would be disallowed (rules.goal_touches)
        can_shoot = hold & (goal_dist < rng) & shot_clear & counts
        lob_max = np.where(c.goal_open_own, self.p.empty_goal_lob, GUARDED_LOB)  # the robot's own estimate
        can_lob = hold & ~can_shoot & (goal_dist > 4.8) & (goal_dist < lob_max) & counts
        can_pass = hold & (receiver >= 0) & ~can_shoot & ~can_lob
        near_opp = norm2(opp - pos[..., None, :]).min(-1) < 1.0
        pressured = hold & near_opp & ~can_shoot & ~can_pass
        inv = np.stack([can_shoot, can_pass, pressured, hold, ~hold, can_lob], -1)
        inv[..., 2:5] &= ~can_lob[..., None]
        com = np.stack([hold & shot_clear & (goal_dist < rng + 1) & counts, can_pass, hold & near_opp, hold, ~hold,
                        hold & (goal_dist > 4.0) & (goal_dist < lob_max + 0.5) & counts], -1)
        running = np.where(was_striker, self.behaviour, -1)
        choice = bh.arbitrate(running, com, inv)
        self.behaviour = np.where(was_striker, choice, self.behaviour)
        return choice

    def _catch(self, c: Cycle, aim: np.ndarray, mask: np.ndarray) -> bh.Command:
        """Approach and catch the free ball: straight for a contested one (an opponent within
        1.5 m), else from 0.5 m behind it; a ball an opponent holds (within 0.42 m) is
        tackled, facing it (``tackle``)."""
        wm, view = c.wm, c.view
        pos, hold = view.pos, view.holding
        contested = norm2(c.opps - wm.ball[..., None, :]).min(-1) < 1.5
        catch_aim = aim
        if self.p.tackle:
            to_ball = wm.ball - pos
            to_ball = to_ball / np.maximum(norm2(to_ball), 1e-9)[..., None]
            theirs = (norm2(c.opps - wm.ball[..., None, :]).min(-1) < 0.42) & ~hold.any(1)[:, None]
            catch_aim = np.where(theirs[..., None], pos + 10.0 * to_ball, aim)
        return bh.approach_and_catch(pos, view.yaw, wm.ball, wm.ball_vel, catch_aim, c.obstacles, c.obstacle_ok,
                                     self.robot, behind=np.where(contested, 0.0, 0.5)[..., None], mask=mask & ~hold)

    def poke(self, c: Cycle, cmd: bh.Command, aim: np.ndarray, goal_dist: np.ndarray, opp: np.ndarray,
             opp_ok: np.ndarray) -> bh.Command:
        """Full-power kick of a loose ball in the kick zone: towards ``aim`` with a clear path
        (within ``poke_angle``, ``goal_dist`` < ``shot_range`` + 4 m), or forwards in a fight."""
        rb, wm, view = self.robot, c.wm, c.view
        pos, yaw, hold = view.pos, view.yaw, view.holding
        rel = wm.ball - pos
        fwd = np.cos(yaw) * rel[..., 0] + np.sin(yaw) * rel[..., 1]
        side = -np.sin(yaw) * rel[..., 0] + np.cos(yaw) * rel[..., 1]
        in_zone = (fwd > 0) & (np.hypot(fwd, side) < rb.grab_distance) & (np.abs(side) < fwd * np.tan(rb.grab_angle))
        toward = np.abs(bh.wrap(bh.heading_to(pos, aim) - yaw)) < self.poke_angle
        poke = ~hold & in_zone & toward & (goal_dist < self.p.shot_range + 4) & c.goal_counts
        if poke.any():
            poke &= bh.path_clear(pos, aim, opp, opp_ok, clearance=0.3)
        fight = norm2(opp - wm.ball[..., None, :]).min(-1) < FIGHT_DISTANCE
        poke |= in_zone & fight & (np.abs(bh.wrap(yaw)) < FIGHT_KICK_ANGLE) & ~hold
        if poke.any():
            cmd.kick = np.where(poke, 1.0, cmd.kick)
        return cmd
