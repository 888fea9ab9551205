"""The fused role-choice and pass-protocol kernels (agents/cambada/kernels_roles.py) against
their numpy references, bit for bit: on random inputs, and on every call during short games
under the three coordination strategies (full information and the MSL rules; limited,
noisy perception with a lossy radio), so the play and the fingerprints stay the same."""

import copy

import numpy as np
import pytest

import soccer_env
from agents.cambada import passing
from agents.cambada import team as team_module
from agents.cambada.kernels_roles import rounds_to
from agents.cambada.params import CambadaParams
from agents.cambada.passing import NONE, TRYING, PassProtocol
from agents.cambada.prediction import AnalyticTimeToBall, LearnedTimeToBall
from agents.cambada.team import CambadaTeam
from agents.cambada.worldmodel import MSG, MSG_SIZE
from soccer_env.evaluation import team_actions
from tests.conftest import same as _same
from tests.conftest import same_command as _same_cmd

RNG = np.random.default_rng(11)


def _same_protocol(p: PassProtocol, q: PassProtocol) -> None:
    for k in ("flag", "target", "clock", "origin"):
        _same(getattr(p, k), getattr(q, k))


def test_rounds_to_is_numpy_round():
    x = np.concatenate([np.arange(-8, 8, 0.25), RNG.uniform(-5, 5, 500), [np.nan, np.inf, -np.inf, -0.0, 0.5 - 1e-17,
                                                                           np.nextafter(0.5, 1), np.nextafter(1.5, 1)]])
    for k in range(-3, 8):
        assert [rounds_to(v, k) for v in x] == list(np.round(x) == k)


def _random_radio(B: int, n: int):
    inbox = RNG.normal(0, 1, (B, n, n, MSG_SIZE))
    inbox[..., MSG["pass_flag"]] = RNG.integers(0, 4, (B, n, n)) + RNG.choice([0.0, 0.3, -0.3, 0.5], (B, n, n))
    inbox[..., MSG["pass_target"]] = RNG.integers(-1, n, (B, n, n)) + RNG.choice([0.0, 0.2, 0.5, -0.5], (B, n, n))
    inbox[..., MSG["role"]] = RNG.integers(0, 8, (B, n, n)) + RNG.choice([0.0, 0.4, 0.5], (B, n, n))
    return inbox, RNG.random((B, n, n)) < 0.8


def test_pass_roles_random():
    B, n = 300, 5
    p = PassProtocol(B, n)
    p.flag = RNG.integers(0, 4, (B, n))
    inbox, fresh = _random_radio(B, n)
    role = RNG.integers(0, 8, (B, n))
    got, ref = passing.pass_roles(p, role, inbox, fresh), passing.pass_roles_numpy(p, role, inbox, fresh)
    for g, r in zip(got, ref):
        _same(g, r)


def test_update_passers_random():
    B, n = 400, 5
    p = PassProtocol(B, n)
    p.flag = RNG.integers(0, 4, (B, n))
    p.target = np.where(p.flag == NONE, -1, RNG.integers(0, n, (B, n)))
    p.clock = RNG.uniform(0, 10, (B, n))
    p.clock[:20] = 1.5  # at the limit
    p.origin = RNG.uniform(-5, 5, (B, n, 2))
    q = copy.deepcopy(p)
    kick = np.where(RNG.random((B, n)) < 0.5, RNG.uniform(0, 1, (B, n)), -1.0)
    pos, ball, rpos = (RNG.uniform(-5, 5, (B, n, 2)) for _ in range(3))
    ball[:100] = p.origin[:100] + (rpos[:100] - p.origin[:100]) * RNG.uniform(-0.3, 1.3, (100, n, 1))
    holding, rholds = RNG.random((B, n)) < 0.7, RNG.random((B, n)) < 0.2
    _same(p.update_passers(0.04, kick, pos, holding, ball, rpos, rholds),
          q.update_passers_numpy(0.04, kick, pos, holding, ball, rpos, rholds))
    _same_protocol(p, q)


def test_times_numpy_for_another_model():
    """A learned time model goes by the numpy path (the kernels are the analytic model's)."""
    team = CambadaTeam(predictor=LearnedTimeToBall())
    env = soccer_env.vector_env(num_fields=2, team_size=3, opponent="chase", nthread=1)
    env.reset(seed=1)
    act = team_actions(env, team, 1)
    for _ in range(5):
        env.step(act())
    c = team.cycle
    _same(team._times(c, c.view.perception)[0], team._times_numpy(c, c.view.perception)[0])


def _checked(monkeypatch) -> dict[str, int]:
    """Wrap every fused call of the teams with a comparison against its numpy reference;
    returns the call counts (filled while playing)."""
    calls: dict[str, int] = {}

    def count(name):
        calls[name] = calls.get(name, 0) + 1

    times, striker_roles, had_role = CambadaTeam._times, CambadaTeam._striker_roles, CambadaTeam._had_role

    def times_checked(self, c, seen):
        out = times(self, c, seen)
        if type(self.predictor) is AnalyticTimeToBall:
            count("times_" + self.params.coordination.strategy)
        for g, r in zip(out, self._times_numpy(c, seen)):
            _same(g, r)
        return out

    def striker_roles_checked(self, c, t, known):
        other = copy.copy(self)
        other._believed = self._believed.copy()
        ref = other._striker_roles_numpy(c, t, known)
        out = striker_roles(self, c, t, known)
        count("striker_roles_" + self.params.coordination.strategy)
        for g, r in zip(out, ref):
            _same(g, r)
        _same(self._believed, other._believed)
        return out

    def had_role_checked(self, role_id, c):
        out = had_role(self, role_id, c)
        count("had_role")
        _same(out, self._had_role_numpy(role_id, c))
        return out

    def pass_roles_checked(p, role, inbox, fresh):
        out = passing.pass_roles(p, role, inbox, fresh)
        count("pass_roles")
        for g, r in zip(out, passing.pass_roles_numpy(p, role, inbox, fresh)):
            _same(g, r)
        return out

    def passer_checked(c, p, robot, role_is_passer, cmd):
        q = copy.deepcopy(p)
        count("passer")
        if (p.flag == TRYING).any():
            count("passer_aiming")
        ref = passing.passer_numpy(c, q, robot, role_is_passer, cmd)
        out = passing.passer(c, p, robot, role_is_passer, cmd)
        _same_cmd(out, ref)
        _same_protocol(p, q)
        return out

    def receiver_checked(c, p, robot, incoming, aim, mask=None):
        q = copy.deepcopy(p)
        ref, ref_catching = passing.receiver_numpy(c, q, robot, incoming, aim, mask=mask)
        out, catching = passing.receiver(c, p, robot, incoming, aim, mask=mask)
        count("receiver")
        if catching.any():
            count("receiver_catching")
        _same_cmd(out, ref)
        _same(catching, ref_catching)
        _same_protocol(p, q)
        return out, catching

    monkeypatch.setattr(CambadaTeam, "_times", times_checked)
    monkeypatch.setattr(CambadaTeam, "_striker_roles", striker_roles_checked)
    monkeypatch.setattr(CambadaTeam, "_had_role", had_role_checked)
    monkeypatch.setattr(team_module, "pass_roles", pass_roles_checked)
    monkeypatch.setattr(team_module, "passer", passer_checked)
    monkeypatch.setattr(team_module, "receiver", receiver_checked)
    return calls


@pytest.mark.parametrize("strategy", ["implicit+belief", "implicit", "explicit"])
@pytest.mark.parametrize("options", [{}, {"sensing": {"fov": 120.0, "range": 9.0, "noise_base": 0.05,
                                                      "noise_per_m": 0.02, "occlusion": True},
                                          "radio": {"quality": 0.6, "latency": 0.08}}], ids=["msl", "sensing"])
def test_roles_match_numpy_in_play(monkeypatch, strategy, options):
    """Every fused role and pass call in 300 or more control cycles of CAMBADA (``strategy``,
    blue) vs CAMBADA (default, yellow) equals its numpy reference, and every path is taken."""
    calls = _checked(monkeypatch)
    blue = CambadaTeam(CambadaParams.from_dict({"strategy": strategy}))
    env = soccer_env.vector_env(num_fields=6, team_size=5, opponent="cambada", nthread=1, **options)
    env.reset(seed=5)
    act = team_actions(env, blue, 5)
    names = [f"times_{strategy}", f"striker_roles_{strategy}", "times_implicit+belief", "had_role", "pass_roles",
             "passer", "passer_aiming", "receiver"] + (["receiver_catching"] if not options else [])
    # At least 300 cycles, and on until every path has been checked (how soon a pass is
    # caught depends on the MuJoCo build's trajectories).
    for cycle in range(1500):
        env.step(act())
        if cycle >= 300 and all(calls.get(name, 0) > 0 for name in names):
            break
    for name in names:
        assert calls.get(name, 0) > 0, (name, calls)
