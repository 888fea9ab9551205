"""The fused Striker (`striker.Striker.command`, agents/cambada/kernels_striker.py) against
its numpy reference `Striker.command_numpy`, bit for bit: on random inputs (every behaviour,
the release and the back-off near the dribble limit), and on every call during short games
(the MSL rules, and partial perception with a lossy radio), so play and the fingerprints
stay the same."""

import copy
import types

import numpy as np
import pytest

import soccer_env
from agents.cambada import kernels_striker as ks
from agents.cambada import striker as st
from agents.cambada.cycle import Cycle
from agents.cambada.params import StrikerParams
from agents.cambada.passing import PassProtocol
from agents.cambada.team import CambadaTeam
from soccer_env.config import RobotSpec
from soccer_env.evaluation import team_actions
from soccer_env.field import FieldSpec
from tests.conftest import same as _same

RNG = np.random.default_rng(11)


def _both(strk: st.Striker, c, passes, aim, mask, was) -> tuple:
    """Run `command` and `command_numpy` from the same commitment state; check that the
    Commands, pass starts, receivers and new states agree. Returns the reference's choice
    state and outputs."""
    ref = copy.deepcopy(strk)
    got = strk.command(c, passes, aim, mask, was)
    want = ref.command_numpy(c, passes, aim, mask, was)
    for g, w in ((got[0].vel, want[0].vel), (got[0].kick, want[0].kick), (got[0].lob, want[0].lob),
                 (got[0].dribble, want[0].dribble), (got[1], want[1]), (got[2], want[2]),
                 (strk.behaviour, ref.behaviour)):
        _same(g, w)
    return ref.behaviour, want


def _random_cycle(B: int, n: int, m: int, rules, rng: np.random.Generator):
    """A stand-in for `cycle.Cycle` with random estimates (team frame, m) on B fields under
    ``rules`` (goal_touches, dribble_limit; None: no rules)."""
    f = FieldSpec()
    pos = rng.uniform([-f.half_length, -f.half_width], [f.half_length, f.half_width], (B, n, 2))
    ball = pos + rng.normal(0, 0.6, (B, n, 2))
    opps = pos[:, :, None] + rng.normal(0, 2.0, (B, n, m, 2))
    opp_known = rng.random((B, n, m)) < 0.85
    opps = np.where(opp_known[..., None], opps, 1e6)
    mates = pos[:, None] + rng.normal(0, 0.2, (B, n, n, 2))
    mate_ok = rng.random((B, n, n)) < 0.9
    obstacles = np.concatenate([mates, opps], axis=2)
    obstacle_ok = np.concatenate([mate_ok & ~np.eye(n, dtype=bool)[None], opp_known], axis=2)
    holding = rng.random((B, n)) < 0.35
    view = types.SimpleNamespace(pos=pos, yaw=rng.uniform(-4, 4, (B, n)), vel=rng.normal(0, 1.0, (B, n, 3)),
                                 holding=holding, field=f, touched=rng.random((B, n)) < 0.4,
                                 carried=rng.uniform(0, 3.5, (B, n)))
    wm = types.SimpleNamespace(mates=mates, mate_ok=mate_ok, opps=opps + rng.normal(0, 0.05, opps.shape),
                               ball=ball, ball_vel=rng.normal(0, 1.5, (B, n, 2)))
    field_player = np.ones(n, bool)
    field_player[0] = False
    c = types.SimpleNamespace(view=view, wm=wm, opps=opps, opp_known=opp_known, field_player=field_player,
                              goal_open_own=rng.random((B, n)) < 0.3, obstacles=obstacles, obstacle_ok=obstacle_ok,
                              rules=rules, B=B, n=n)
    c.goal_counts = Cycle.goal_counts.func(c)  # as the Cycle's (the reference reads them)
    c.near_dribble_limit = Cycle.near_dribble_limit.func(c)
    return c


@pytest.mark.parametrize("params", [StrikerParams(), StrikerParams(tackle=False, shot_range=8.0, poke_angle=60.0)],
                         ids=["default", "variant"])
def test_command_random(monkeypatch, params):
    robot = RobotSpec()
    flags = np.zeros(6, int)
    decide = ks.striker_decide

    def spy(*a):
        out = decide(*a)
        fl = a[-3][ks.I_FLAGS][a[3]]  # the flags of the Strikers
        flags[:] += [((fl >> k) & 1).sum() for k in range(6)]
        return out

    monkeypatch.setattr(ks, "striker_decide", spy)
    B, n, m = 40, 5, 5
    strk = st.Striker(params, robot)
    strk.reset(B, n)
    passes = PassProtocol(B, n)
    seen = np.zeros(7, int)
    for step in range(60):
        rules = (None, types.SimpleNamespace(goal_touches=2, dribble_limit=3.0),
                 types.SimpleNamespace(goal_touches=3, dribble_limit=0.0))[step % 3]
        c = _random_cycle(B, n, m, rules, RNG)
        if step % 2 == 0:  # aim near the robots: shots, lobs and pokes in range
            aim = c.view.pos + RNG.normal(0, 5.0, (B, n, 2))
        else:
            aim = np.broadcast_to(np.array([FieldSpec().half_length + 0.3, 0.6]), (B, n, 2)).copy()
        if step % 4 == 0:
            c.view.holding[:] = False  # nobody holds the ball
        passes.flag = RNG.integers(0, 4, (B, n)) * (RNG.random((B, n)) < 0.3)
        mask = RNG.random((B, n)) < 0.7
        was = RNG.random((B, n)) < 0.7
        if step % 5 == 0:
            strk.behaviour = RNG.integers(-1, 6, (B, n))
        choice, _ = _both(strk, c, passes, aim, mask, was)
        seen[choice[was] + 1] += 1
    assert (seen[1:] > 0).all(), seen  # every behaviour chosen
    assert (flags[:3] > 0).all(), flags  # pokes, releases and back-offs


@pytest.mark.parametrize("options", [{}, {"sensing": {"fov": 120.0, "range": 9.0, "noise_base": 0.05,
                                                      "noise_per_m": 0.02, "occlusion": True},
                                          "radio": {"quality": 0.6, "latency": 0.08}},
                                     {"rules": {"goal_touches": 0, "dribble_limit": 0.0, "area_rules": False,
                                                "kickoff_positions": False}}],
                         ids=["msl", "sensing", "no_rules"])
def test_command_matches_numpy_in_play(monkeypatch, options):
    """Every Striker command in 300 control cycles of CAMBADA vs CAMBADA equals its numpy reference."""
    calls = {"n": 0, "kick": 0}
    fast = st.Striker.command

    def checked(self, c, passes, aim, mask, was):
        ref = copy.deepcopy(self)
        out = fast(self, c, passes, aim, mask, was)
        want = ref.command_numpy(c, passes, aim, mask, was)
        for g, w in ((out[0].vel, want[0].vel), (out[0].kick, want[0].kick), (out[0].lob, want[0].lob),
                     (out[0].dribble, want[0].dribble), (out[1], want[1]), (out[2], want[2]),
                     (self.behaviour, ref.behaviour)):
            _same(g, w)
        calls["n"] += 1
        calls["kick"] += int((out[0].kick > 0).sum())
        return out

    monkeypatch.setattr(st.Striker, "command", checked)
    # These calls sit in the former glue, `_behave_reference` (the fused `_behave` equals it bit
    # for bit: tests/test_cambada_fused_behave.py).
    monkeypatch.setattr(CambadaTeam, "_behave", lambda self, c, role: self._finish_reference(
        c.view, role, *self._behave_reference(c, role)))
    env = soccer_env.vector_env(num_fields=4, team_size=5, opponent="cambada", nthread=1, **options)
    env.reset(seed=3)
    act = team_actions(env, "cambada", 4)
    for _ in range(300):
        env.step(act())
    assert calls["n"] > 0 and calls["kick"] > 0, calls
