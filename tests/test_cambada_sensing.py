"""CAMBADA under the env's sensing and radio sections: it perceives through
``view.perception``, talks through ``view.radio``, and decides from its own estimates
(`agents.cambada.cycle.Cycle`), never from the true state."""

import numpy as np
import pytest

import soccer_env
from agents.cambada import CambadaParams, CambadaTeam
from soccer_env.perception import Perception
from soccer_env.vector import SoccerVectorEnv

SENSING = {"fov": 120, "occlusion": True}
RADIO = {"quality": 0.5}


def _match(blue, yellow, steps: int = 150, fields: int = 2, **sections) -> np.ndarray:
    """(steps, fields, state_dim) global states of a 3v3 match."""
    states = []
    soccer_env.play_match(blue, yellow, team_size=3, duration=steps * 0.04, seed=3, fields=fields, nthread=1,
                          on_step=lambda env: states.append(env.state().copy()), **sections)
    return np.array(states)


def test_sensed_match_never_reads_the_true_state():
    """A few hundred steps of CAMBADA vs CAMBADA under sensing and a lossy radio: the
    TeamView gate raises on any read of the true state, so finishing proves none."""
    blue, yellow = CambadaTeam(), CambadaTeam()
    seen = []

    def check(env):
        view = env.team_view(0)
        assert view.sensed
        with pytest.raises(AttributeError, match="sensing"):
            view.ball_pos
        seen.append(blue.radio.quality.copy())

    soccer_env.play_match(blue, yellow, team_size=3, duration=300 * 0.04, seed=0, fields=2, nthread=1,
                          on_step=check, sensing=SENSING, radio=RADIO)
    assert blue.stats["free_ball_cycles"] > 0
    assert np.all(np.array(seen) == 0.5)              # CAMBADA's radio is the env's channel
    assert (blue.radio.counts["arrived"] < blue.radio.counts["sent"]).all()  # and it loses packets


def test_mixed_team_with_cambada_under_sensing():
    _match("mix:cambada+chase", CambadaTeam(), steps=60, fields=2, sensing=SENSING, radio=RADIO)


def test_behaviour_under_sensing_differs_from_full_information():
    full = _match(CambadaTeam(), CambadaTeam())
    sensed = _match(CambadaTeam(), CambadaTeam(), sensing=SENSING, radio=RADIO)
    assert not np.array_equal(full, sensed)


def test_full_information_option_under_sensing():
    """``full_information`` reads the truth through view.true: it plays under sensing (the
    gate would raise on a plain read) and differently from the honest team."""
    oracle = CambadaTeam({"full_information": True})
    states = []

    def check(env):
        c = oracle.cycle
        states.append(env.state().copy())
        assert c.team_opps.shape == (2, 3, 2) and c.opps.shape == (2, 3, 3, 2)

    soccer_env.play_match(oracle, CambadaTeam(), team_size=3, duration=150 * 0.04, seed=3, fields=2, nthread=1,
                          on_step=check, sensing=SENSING, radio=RADIO)
    honest = _match(CambadaTeam(), CambadaTeam(), sensing=SENSING, radio=RADIO)
    assert not np.array_equal(np.array(states), honest)


def test_estimates_are_the_truth_without_the_sensing_section():
    env = SoccerVectorEnv(num_fields=3, team_size=4, controlled="blue", opponent="cambada", autoreset=False)
    env.reset(seed=1)
    team = CambadaTeam()
    team.reset(1, "blue", env.sizes, 3)
    for _ in range(60):
        view = env.team_view(0)
        act = team.act(view)
        c = team.cycle
        ball, opp = view.ball_pos[:, :2], view.opp_pos
        assert np.array_equal(c.team_ball, ball) and np.array_equal(c.team_ball_vel, view.ball_vel[:, :2])
        assert np.array_equal(c.team_opps, opp) and c.team_opp_known.all() and c.opp_known.all()
        assert np.array_equal(c.ball, np.broadcast_to(ball[:, None], c.ball.shape))
        assert np.array_equal(c.opps, np.broadcast_to(opp[:, None], c.opps.shape))
        env.step(act)


def test_env_perception_is_the_old_full_perception_bit_for_bit():
    env = SoccerVectorEnv(num_fields=2, team_size=3, controlled="blue", opponent="chase", autoreset=False)
    env.reset(seed=2)
    rng = np.random.default_rng(0)
    for _ in range(20):
        env.step(rng.uniform(-1, 1, (2, 3, 6)))
    view = env.team_view(0)
    B, n, m = 2, 3, 3
    pos, yaw, vel = view.pos, view.yaw, view.vel[..., :2]
    old = Perception(  # what agents.cambada.worldmodel.full_perception(view) computed
        pos=pos, yaw=yaw, vel=vel, ball=np.broadcast_to(view.ball_pos[:, None, :2], (B, n, 2)),
        ball_vel=np.broadcast_to(view.ball_vel[:, None, :2], (B, n, 2)), sees_ball=np.ones((B, n), bool),
        mates=np.broadcast_to(pos[:, None], (B, n, n, 2)), mate_yaw=np.broadcast_to(yaw[:, None], (B, n, n)),
        mate_vel=np.broadcast_to(vel[:, None], (B, n, n, 2)), sees_mate=np.ones((B, n, n), bool),
        opps=np.broadcast_to(view.opp_pos[:, None], (B, n, m, 2)), sees_opp=np.ones((B, n, m), bool))
    new = view.perception
    for name in Perception.__dataclass_fields__:
        a, b = getattr(old, name), getattr(new, name)
        assert (a is None) == (b is None), name
        if a is not None:
            assert np.asarray(a).tobytes() == np.asarray(b).tobytes(), name


def test_sight_noise_is_the_env_sensing_sections_per_field():
    noise = np.array([0.0, 0.05])
    env = SoccerVectorEnv(num_fields=2, team_size=3, controlled="blue", opponent="chase", autoreset=False,
                          sensing={"blue": {"noise_base": noise, "noise_per_m": 0.02}})
    env.reset(seed=0)
    team = CambadaTeam()
    team.reset(0, "blue", env.sizes, 2)
    env.step(team.act(env.team_view(0)))
    assert np.array_equal(team.wm.sight_noise, np.stack([noise, [0.02, 0.02]], -1))
    plain = SoccerVectorEnv(num_fields=2, team_size=3, controlled="blue", opponent="chase", autoreset=False)
    plain.reset(seed=0)
    assert not plain.team_view(0).sensing_noise.any()


def test_old_keywords_and_radio_options_are_clear_errors():
    with pytest.raises(TypeError, match="sensing"):
        CambadaTeam(sensor=object())
    with pytest.raises(TypeError, match="perception_seed"):
        CambadaTeam(perception_seed=1)
    for options in ({"radio_quality": 0.5}, {"radio": {"quality": 0.5}}, {"radio_latency": 0.1},
                    {"radio_period": 0.2}, {"quality": 0.5}):
        with pytest.raises(ValueError, match="env's radio section"):
            CambadaParams.from_dict(options)
    with pytest.raises(ValueError, match="env's radio section"):
        soccer_env.vector_env(team_size=2, action_level="role", cambada={"radio_quality": 0.5})
