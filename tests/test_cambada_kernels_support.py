"""The compiled Supporter, Barrier, Goalie and coach kernels (agents/cambada/kernels_support.py)
against their numpy references, bit for bit: on random inputs (fake cycles), and on every call
during short games (the MSL rules; partial perception with a lossy radio), so the play and the
behaviour fingerprints stay the same."""

import copy
import types

import numpy as np
import pytest

import soccer_env
from agents.cambada import goalie as goalie_module
from agents.cambada import support as support_module
from agents.cambada import team as team_module
from agents.cambada.formation import Formation, available
from agents.cambada.params import SupportParams
from agents.cambada.positioning import Coach
from agents.cambada.roles import R
from agents.cambada.team import CambadaTeam
from soccer_env.config import RobotSpec
from soccer_env.evaluation import team_actions
from soccer_env.field import FieldSpec
from soccer_env.referee import DROPPED_BALL, FREE_KICK, PLAY
from tests.conftest import same as _same
from tests.conftest import same_command as _same_command

F = FieldSpec()
ROBOT = RobotSpec()
RNG = np.random.default_rng(11)


def _cycle(B: int, n: int = 5, m: int = 5, near: bool = False) -> types.SimpleNamespace:
    """A random stand-in for `cycle.Cycle` with what the Supporter, Barrier and Goalie read;
    ``near``: the balls close to our goal (the goalie's clearing) and opponents at the ball."""
    spread = np.array([F.half_length, F.half_width])
    pos = RNG.uniform(-1, 1, (B, n, 2)) * spread
    ball = RNG.uniform(-1, 1, (B, n, 2)) * spread
    team_ball = RNG.uniform(-1, 1, (B, 2)) * spread
    if near:
        ball[: B // 2] = RNG.uniform(-1, 1, (B // 2, n, 2)) * [1.5, 2.5] + [-F.half_length + 1.0, 0.0]
        pos[: B // 2, 0] = ball[: B // 2, 0] + RNG.uniform(-0.6, 0.6, (B // 2, 2))
    team_opps = RNG.uniform(-1, 1, (B, m, 2)) * spread
    team_opps[: B // 2, 0] = team_ball[: B // 2] + RNG.uniform(-0.4, 0.4, (B // 2, 2))
    phase = RNG.choice([PLAY, PLAY, DROPPED_BALL, FREE_KICK], B)
    restart = RNG.choice([-1, 1], B)
    setpiece = (phase != PLAY) & (phase != DROPPED_BALL)
    opp_sp = setpiece & (restart < 0)
    mates = pos[:, None] + RNG.normal(0, 0.3, (B, n, n, 2))
    mates[:, np.arange(n), np.arange(n)] = pos
    wm = types.SimpleNamespace(ball=ball, ball_vel=RNG.uniform(-1.5, 1.5, (B, n, 2)) * (RNG.random((B, n, 1)) < 0.7),
                               mates=mates, mate_ok=RNG.random((B, n, n)) < 0.85)
    view = types.SimpleNamespace(pos=pos, yaw=RNG.uniform(-4, 4, (B, n)), vel=RNG.uniform(-2, 2, (B, n, 3)),
                                 phase=phase, holding=RNG.random((B, n)) < 0.3, field=F, num_fields=B, n=n, m=m)
    field_player = np.arange(n) != 0
    obstacles = np.concatenate([mates, team_opps[:, None].repeat(n, 1)], 2)
    obstacle_ok = RNG.random((B, n, n + m)) < 0.8
    obstacle_ok[:, np.arange(n), np.arange(n)] = False
    c = types.SimpleNamespace(view=view, wm=wm, B=B, n=n, m=m, k=int(field_player.sum()), field_player=field_player,
                              team_ball=team_ball, team_opps=team_opps, opp_sp=opp_sp, own_sp=setpiece & ~opp_sp,
                              obstacles=obstacles, obstacle_ok=obstacle_ok,
                              their_circle=np.where(opp_sp[:, None, None], ball, np.full_like(ball, 1e6)))
    return c


def _roles(B: int, n: int = 5) -> np.ndarray:
    role = RNG.choice([R["supporter"], R["supporter"], R["striker"], R["barrier"], R["receiver"]], (B, n))
    role[:, 0] = R["goalie"]
    return role


@pytest.mark.parametrize("name", available())
def test_supporter_random(name):
    B = 120
    c = _cycle(B)
    formation = Formation(name, F)
    positioning = RNG.integers(-1, c.k, (B, 5))
    role, mask = _roles(B), RNG.random((B, 5)) < 0.8
    for params in (SupportParams(), SupportParams(guards=False), SupportParams(guard_distances=(0.8, 1.9, 3.0))):
        _same(support_module.supporter(c, params, ROBOT, formation, positioning, role, mask),
              support_module.supporter_numpy(c, params, ROBOT, formation, positioning, role, mask))
    c.k, c.field_player = 0, np.zeros(5, bool)  # no field players: everyone stays
    _same(support_module.supporter(c, SupportParams(), ROBOT, formation, positioning, role, mask),
          support_module.supporter_numpy(c, SupportParams(), ROBOT, formation, positioning, role, mask))


def test_barrier_random():
    B = 150
    c = _cycle(B)
    role = _roles(B)
    got, ref = support_module.barrier_roles(c, role.copy()), support_module.barrier_roles_numpy(c, role.copy())
    _same(got[0], ref[0])
    _same(got[1], ref[1])
    mask = RNG.random((B, 5)) < 0.6
    _same(support_module.barrier(c, ROBOT, got[1], mask), support_module.barrier_numpy(c, ROBOT, got[1], mask))
    # Every robot believing the same (exact perception; the kernel reuses the assignment), on
    # some fields all but the last robot.
    c.wm.mates[:] = c.wm.mates[:, :1]
    c.wm.mate_ok[:] = c.wm.mate_ok[:, :1]
    c.wm.mates[::3, -1] += 0.5
    got, ref = support_module.barrier_roles(c, role.copy()), support_module.barrier_roles_numpy(c, role.copy())
    _same(got[0], ref[0])
    _same(got[1], ref[1])
    c.opp_sp = np.zeros(B, bool)
    got, ref = support_module.barrier_roles(c, role), support_module.barrier_roles_numpy(c, role)
    _same(got[0], ref[0])
    _same(got[1], ref[1])


def test_goalie_random():
    B = 200
    c = _cycle(B, near=True)
    role = _roles(B)
    for keeper in (0, 2, -1):
        _same_command(goalie_module.goalie(c, role, keeper, ROBOT), goalie_module.goalie_numpy(c, role, keeper, ROBOT))
    role[:7, 3] = R["goalie"]  # an override: computed for all
    _same_command(goalie_module.goalie(c, role, 0, ROBOT), goalie_module.goalie_numpy(c, role, 0, ROBOT))
    # Keepers facing the clearing point with a free corridor: some kicks fire.
    away_y = np.where(c.wm.ball[:, 0, 1] > 0, F.half_width * 0.6, -F.half_width * 0.6)
    c.view.yaw[:, 0] = np.arctan2(away_y - c.view.pos[:, 0, 1], -c.view.pos[:, 0, 0]) + RNG.normal(0, 0.1, B)
    c.obstacle_ok[::2, 0] = False
    c.view.holding[:, 0] = True
    c.__dict__.pop("_ball_heading", None)
    role = _roles(B)
    got = goalie_module.goalie(c, role, 0, ROBOT)
    _same_command(got, goalie_module.goalie_numpy(c, role, 0, ROBOT))
    assert (got.kick > 0).any()


@pytest.mark.parametrize("name", available())
def test_coach_random(name):
    B, n = 100, 5
    coach, ref = Coach(name, 1.0), Coach(name, 1.0)
    field_player = np.arange(n) != 0
    for c in (coach, ref):
        c.reset(B, n, field_player)
        c.load(F)
    view = types.SimpleNamespace(dt=0.4, pos=RNG.uniform(-9, 9, (B, n, 2)))
    for step in range(6):
        ball = RNG.uniform(-9, 9, (B, 2))
        if step == 3:
            coach.reset_fields(np.arange(0, B, 3))
            ref.reset_fields(np.arange(0, B, 3))
        coach.update(view, ball)
        ref.update_numpy(view, ball)
        _same(coach.positioning, ref.positioning)
        _same(coach.clock, ref.clock)


@pytest.mark.parametrize("options", [{}, {"sensing": {"fov": 120.0, "range": 9.0, "noise_base": 0.05,
                                                      "noise_per_m": 0.02, "occlusion": True},
                                          "radio": {"quality": 0.6, "latency": 0.08}}], ids=["msl", "sensing"])
def test_support_kernels_match_numpy_in_play(monkeypatch, options):
    """Every compiled Supporter, Barrier, Goalie and coach call in 400 control cycles of CAMBADA
    vs CAMBADA equals its numpy reference."""
    calls: dict[str, int] = {}

    def paired(name, fast, ref, compare=_same):
        def f(*a, **k):
            out = fast(*a, **k)
            calls[name] = calls.get(name, 0) + 1
            expect = ref(*copy.deepcopy(a), **k) if name == "barrier_roles" else ref(*a, **k)
            if isinstance(out, tuple):
                for x, y in zip(out, expect):
                    compare(x, y)
            else:
                compare(out, expect)
            return out
        return f

    monkeypatch.setattr(team_module, "supporter",
                        paired("supporter", support_module.supporter, support_module.supporter_numpy))
    monkeypatch.setattr(team_module, "barrier", paired("barrier", support_module.barrier, support_module.barrier_numpy))
    monkeypatch.setattr(team_module, "barrier_roles",
                        paired("barrier_roles", lambda c, role: support_module.barrier_roles(c, role.copy()),
                               lambda c, role: support_module.barrier_roles_numpy(c, role.copy())))
    monkeypatch.setattr(team_module, "goalie",
                        paired("goalie", goalie_module.goalie, goalie_module.goalie_numpy, _same_command))
    update = Coach.update

    def update_checked(self, view, ball):
        other = copy.deepcopy(self)
        update(self, view, ball)
        other.update_numpy(view, ball)
        calls["coach"] = calls.get("coach", 0) + 1
        _same(self.positioning, other.positioning)
        _same(self.clock, other.clock)

    monkeypatch.setattr(Coach, "update", update_checked)
    # These calls sit in the former glue, `_behave_reference` (the fused `_behave` equals it bit
    # for bit: tests/test_cambada_fused_behave.py).
    monkeypatch.setattr(CambadaTeam, "_behave", lambda self, c, role: self._finish_reference(
        c.view, role, *self._behave_reference(c, role)))
    env = soccer_env.vector_env(num_fields=4, team_size=5, opponent="cambada", nthread=1, **options)
    env.reset(seed=5)
    act = team_actions(env, "cambada", 4)
    for _ in range(400):
        env.step(act())
    for name in ("supporter", "barrier", "barrier_roles", "goalie", "coach"):
        assert calls.get(name, 0) > 0, name
