"""The compiled CAMBADA kernels (agents/cambada/kernels.py) against their numpy references,
bit for bit: on random inputs, and on every call during short games (the MSL rules, and
partial perception with a lossy radio), so the play and the fingerprints stay the same."""

import copy

import numpy as np
import pytest

import soccer_env
from agents.cambada import behaviours as bh
from agents.cambada import roles
from agents.cambada import setplay as setplay_module
from agents.cambada import setplays as sp
from agents.cambada import striker as st
from agents.cambada.cycle import Cycle
from agents.cambada.passing import PassProtocol
from agents.cambada.positioning import assign, assign_numpy
from agents.cambada.team import CambadaTeam
from agents.cambada.worldmodel import WorldModel
from soccer_env.config import RobotSpec
from soccer_env.evaluation import team_actions
from soccer_env.field import FieldSpec
from tests.conftest import same as _same

F = FieldSpec()
RNG = np.random.default_rng(7)


def _points(*shape: int, spread: float = 9.0) -> np.ndarray:
    return RNG.uniform(-spread, spread, shape + (2,))


def test_keep_away_and_barrier_spots_random():
    ball = np.concatenate([_points(200), np.zeros((1, 2)), [[F.half_length - 0.1, F.half_width - 0.1]]])
    p = ball[:, None] + RNG.uniform(-4, 4, (len(ball), 6, 2))
    _same(sp.keep_away(p, ball, 3.7, F), sp.keep_away_numpy(p, ball, 3.7, F))
    _same(sp.barrier_spots(ball, F), sp.barrier_spots_numpy(ball, F))


def test_replacer_spot_random():
    ball = np.concatenate([_points(200), np.zeros((1, 2)), [[0.1, -0.1]]])
    corner = RNG.random(len(ball)) < 0.3
    _same(sp.replacer_spot(ball, corner, F), sp.replacer_spot_numpy(ball, corner, F))


def test_goalie_defend_random():
    robot = RobotSpec()
    pos, ball, vel = _points(50, 3), _points(50, 3), _points(50, 3, spread=4.0)
    yaw = RNG.uniform(-4, 4, (50, 3))
    _same(bh.goalie_defend(pos, yaw, ball, vel, F.half_length, F.goal_width, robot),
          bh.goalie_defend_numpy(pos, yaw, ball, vel, F.half_length, F.goal_width, robot))


def test_their_circle_random():
    robot = RobotSpec()
    pos, ball, actual = _points(40, 5), _points(40), _points(40, 5, spread=3.0)
    yaw, vel = RNG.uniform(-4, 4, (40, 5)), RNG.uniform(-1, 1, (40, 5, 3))
    ball[:10] = pos[:10, 0] + 1.0  # some inside the circle
    _same(sp.respect_their_circle(pos, yaw, vel, actual, ball, robot),
          sp.respect_their_circle_numpy(pos, yaw, vel, actual, ball, robot))


def test_believed_fastest_random():
    times = RNG.uniform(0, 3, (200, 5, 5))
    times[:20, :, 1] = times[:20, :, 2]  # ties
    eligible, last = RNG.random((200, 5, 5)) < 0.7, RNG.random((200, 5, 5)) < 0.2
    _same(roles.believed_fastest(times, eligible, last, 0.3), roles.believed_fastest_numpy(times, eligible, last, 0.3))


def test_assign_and_receiver_random():
    targets, robots = _points(100, 4), _points(100, 5)
    active = RNG.random((100, 5)) < 0.8
    order = np.argsort(RNG.random((100, 4)), 1)
    _same(assign(targets, robots, active, order), assign_numpy(targets, robots, active, order))
    p = PassProtocol(100, 5)
    pos, mates, opps = _points(100, 5), _points(100, 5, 5), _points(100, 5, 5)
    mate_ok, opp_ok, eligible = RNG.random((100, 5, 5)) < 0.9, RNG.random((100, 5, 5)) < 0.8, RNG.random((100, 5)) < 0.9
    for ahead in (0.5, -3.0):
        _same(p.choose_receiver(pos, mates, mate_ok, opps, opp_ok, eligible, ahead),
              p.choose_receiver_numpy(pos, mates, mate_ok, opps, opp_ok, eligible, ahead))


@pytest.mark.parametrize("options", [{}, {"sensing": {"fov": 120.0, "range": 9.0, "noise_base": 0.05,
                                                      "noise_per_m": 0.02, "occlusion": True},
                                          "radio": {"quality": 0.6, "latency": 0.08}}], ids=["msl", "sensing"])
def test_kernels_match_numpy_in_play(monkeypatch, options):
    """Every compiled call in 300 control cycles of CAMBADA vs CAMBADA equals its numpy reference."""
    calls: dict[str, int] = {}

    def check(name, got, ref):
        calls[name] = calls.get(name, 0) + 1
        for g, r in zip(got, ref):
            _same(g, r)

    def paired(name, fast, ref):
        def f(*a, **k):
            out = fast(*a, **k)
            check(name, [out], [ref(*a, **k)])
            return out
        return f

    filters = CambadaTeam._last_filters

    def obey_checked(self, c, vel, role, circle):
        out = filters(self, c, vel, role, circle)
        ref = self._obey_rules_numpy(c, vel, role)
        check("obey_rules", [out], [self._keep_out_of_circle(c, ref) if circle else ref])
        return out

    integrate = WorldModel._integrate_ball

    def integrate_checked(self, seen, inbox, fresh):
        other = copy.copy(self)
        integrate(self, seen, inbox, fresh)
        other._integrate_numpy(seen, inbox, fresh)
        check("integrate_ball", [self.ball, self.ball_vel, self.ball_known],
              [other.ball, other.ball_vel, other.ball_known])

    build = Cycle.build.__func__
    names = ("obstacles", "obstacle_ok", "goal_open", "ball", "opps", "opp_known", "goal_open_own", "team_ball",
             "team_ball_vel", "team_opps", "team_opp_known", "fresh", "own_sp", "opp_sp")

    def build_checked(cls, view, wm, seen, inbox, age, field_player, full_information=False, numpy=False):
        out = build(cls, view, wm, seen, inbox, age, field_player, full_information)
        ref = build(cls, view, wm, seen, inbox, age, field_player, full_information, numpy=True)
        check("cycle", [getattr(out, k) for k in names], [getattr(ref, k) for k in names])
        return out

    double_touch = setplay_module.SetPlay._double_touch

    def double_touch_checked(self, c, prev_role, went_live):
        other = copy.copy(self)
        double_touch(self, c, prev_role, went_live)
        other._double_touch_numpy(c, prev_role, went_live)
        check("double_touch", [self.blocked, self.block_clock], [other.blocked, other.block_clock])

    monkeypatch.setattr(setplay_module.SetPlay, "_double_touch", double_touch_checked)
    kick_at = bh.kick_at

    def kick_checked(*a, **k):
        out, ref = kick_at(*a, **k), bh.kick_at_numpy(*a, **k)
        check("kick_at", [out.vel, out.kick, out.lob, out.dribble], [ref.vel, ref.kick, ref.lob, ref.dribble])
        return out

    monkeypatch.setattr(bh, "kick_at", kick_checked)
    monkeypatch.setattr(CambadaTeam, "_last_filters", obey_checked)
    # The per-call checks above sit in the former glue, `_behave_reference` (the fused `_behave`
    # equals it bit for bit: tests/test_cambada_fused_behave.py).
    monkeypatch.setattr(CambadaTeam, "_behave", lambda self, c, role: self._finish_reference(
        c.view, role, *self._behave_reference(c, role)))
    monkeypatch.setattr(WorldModel, "_integrate_ball", integrate_checked)
    monkeypatch.setattr(Cycle, "build", classmethod(build_checked))
    import agents.cambada.goalie as goalie_module
    import agents.cambada.support as support_module
    import agents.cambada.team as team_module
    monkeypatch.setattr(support_module, "keep_away", paired("keep_away", sp.keep_away, sp.keep_away_numpy))
    monkeypatch.setattr(support_module, "barrier_spots",
                        paired("barrier_spots", sp.barrier_spots, sp.barrier_spots_numpy))
    monkeypatch.setattr(setplay_module, "replacer_spot",
                        paired("replacer_spot", sp.replacer_spot, sp.replacer_spot_numpy))
    monkeypatch.setattr(team_module, "believed_fastest",
                        paired("believed_fastest", roles.believed_fastest, roles.believed_fastest_numpy))
    monkeypatch.setattr(team_module, "shot_aim", paired("shot_aim", st.shot_aim, st.shot_aim_numpy))
    monkeypatch.setattr(team_module, "respect_their_circle",
                        paired("their_circle", sp.respect_their_circle, sp.respect_their_circle_numpy))
    monkeypatch.setattr(goalie_module.bh, "goalie_defend",
                        paired("goalie_defend", bh.goalie_defend, bh.goalie_defend_numpy))
    choose = PassProtocol.choose_receiver
    monkeypatch.setattr(PassProtocol, "choose_receiver", lambda self, *a, **k: paired(
        "choose_receiver", lambda *b, **j: choose(self, *b, **j), self.choose_receiver_numpy)(*a, **k))

    env = soccer_env.vector_env(num_fields=4, team_size=5, opponent="cambada", nthread=1, **options)
    env.reset(seed=3)
    act = team_actions(env, "cambada", 4)
    for _ in range(300):
        env.step(act())
    for name in ("obey_rules", "integrate_ball", "cycle", "shot_aim"):
        assert calls.get(name, 0) > 0, name


@pytest.mark.parametrize("rules", ["msl", "lenient"])
@pytest.mark.parametrize("tie", [False, True], ids=["no_tie", "tie"])
def test_obey_rules_fused_matches_numpy(tie, rules):
    """`CambadaTeam._last_filters` (one compiled call, advancing ``pa_clock``) equals the
    numpy clock (`_area_clock`), boxes (`_obey_rules_numpy`) and circle at their set pieces
    (`_keep_out_of_circle`), at a kickoff and in play, also when two robots are exactly as
    far from the ball (the numpy fallback), and with rules that draw no boxes."""
    env = soccer_env.vector_env(num_fields=4, team_size=5, opponent=CambadaTeam(), rules=rules)
    env.reset(seed=3)
    team = env.opponent
    seen_kickoff = False
    for step in range(60):
        env.step(np.zeros((4, 5, 6)))
        c = team.cycle
        seen_kickoff |= bool(c.kickoff_line.any())
        if step % 10 != 0:
            continue
        if tie:
            c.team_ball = np.tile([0.5, 0.25], (4, 1))
            pos = np.array(c.view.pos)
            pos[:, 1], pos[:, 2] = [1.5, 2.25], [-0.5, -1.75]  # both exactly hypot(1, 2) from the ball
            c.view.__dict__["pos"] = pos
        vel = RNG.uniform(-1, 1, (4, 5, 3))
        role = team.role
        clock = team.pa_clock.copy()
        for circle in (False, True):
            c.opp_sp = np.array([True, False, True, False]) if circle else c.opp_sp
            team.pa_clock = clock.copy()
            out = team._last_filters(c, vel, role, circle)
            advanced = team.pa_clock.copy()
            team.pa_clock = clock.copy()
            if c.rules.area_rules:
                team._area_clock(c, c.rules)
            _same(advanced, team.pa_clock)
            ref = team._obey_rules_numpy(c, vel, role)
            _same(out, team._keep_out_of_circle(c, ref) if circle else ref)
    assert seen_kickoff == (rules == "msl")
