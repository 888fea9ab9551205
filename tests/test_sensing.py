"""The ``sensing`` and ``radio`` sections of the core env (soccer_env/sensing.py,
soccer_env/partial.py, soccer_env/comms.py): identity when off, perception (field of view,
occlusion, range, noise, memory and ages), the radio (drop rate, latency, per-field
quality), per-episode ranges, per-team sections, the learned message, seeding, and the
front ends (PettingZoo API, SB3 VecEnv, SingleRobotEnv, play_match, pickling).

These replace the tests of the removed ``soccer_env.wrappers`` (FieldOfView, Communication).
"""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest

import soccer_env
from soccer_env.comms import TeamRadio
from soccer_env.scenario import place

DT = 0.04  # default control period, s
STILL = {"start_noise": 0.0, "kickoff_team": "blue"}  # rules: a start that does not depend on the seed


def col(env, name, team=0):
    """Index of observation column ``name`` of ``team`` in a vector env."""
    names = [f.name for f in env.observer.features[team]]
    return names.index(name)


def base_dim(team_size=2, opp_size=None):
    """Length of the env's own observation vector (no sections)."""
    env = soccer_env.vector_env(num_fields=1, team_size=team_size if opp_size is None else (team_size, opp_size))
    return env.single_observation_space.shape[0]


def rollout(env, steps, seed=0, action_seed=1, check_space=False):
    """(steps + 1, B, A, D) observations under uniform random actions."""
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(action_seed)
    shape = (env.num_fields, len(env.agents)) + env.single_action_space.shape
    out = [obs]
    for _ in range(steps):
        obs, *_ = env.step(rng.uniform(-1, 1, shape))
        out.append(obs)
        if check_space:
            for o in obs.reshape(-1, obs.shape[-1]):
                assert env.single_observation_space.contains(o)
    return np.array(out)


def idle(env):
    return np.zeros((env.num_fields, len(env.agents)) + env.single_action_space.shape)


def scene(num_fields=1, team_size=1, **options):
    """A vector env of static opponents, no start noise, reset and ready for `place`."""
    env = soccer_env.vector_env(num_fields=num_fields, team_size=team_size, opponent="static", rules=STILL,
                                **options)
    env.reset(seed=0)
    return env


# ---------------------------------------------------------------------- identity
@pytest.mark.parametrize("options", [dict(team_size=3, opponent="random"),
                                     dict(team_size=(2, 3), controlled="both")])
@pytest.mark.parametrize("off", [dict(sensing=None, radio=None), dict(sensing={"blue": None}, radio=False)])
def test_sections_off_is_the_plain_env(options, off):
    plain = soccer_env.vector_env(num_fields=3, **options)
    env = soccer_env.vector_env(num_fields=3, **options, **off)
    assert env.single_observation_space == plain.single_observation_space
    a, b = rollout(plain, 200), rollout(env, 200)
    assert a.dtype == b.dtype and np.array_equal(a, b)


@pytest.mark.parametrize("options", [dict(team_size=3, opponent="random"),
                                     dict(team_size=(2, 3), controlled="both")])
def test_full_view_keeps_the_env_columns_exactly(options):
    plain = soccer_env.vector_env(num_fields=3, **options)
    env = soccer_env.vector_env(num_fields=3, sensing={"fov": 360}, **options)
    a, b = rollout(plain, 200), rollout(env, 200)
    D = a.shape[-1]
    sizes = options["team_size"]
    objects = 1 + (sum(sizes) if isinstance(sizes, tuple) else 2 * sizes) - 1  # ball, mates, opponents
    assert b.shape[-1] == D + objects
    assert np.array_equal(b[..., :D], a)
    assert (b[..., D:] == 0).all()  # every age 0: everything is seen all the time
    assert [f.name for f in env.observer.features[0]][D:][0] == "age_ball"


# ---------------------------------------------------------------------- perception
def test_ball_behind_is_not_seen_and_ages():
    env = scene(sensing={"fov": 90})
    bx, by, age, dist = (col(env, n) for n in ("ball_x", "ball_y", "age_ball", "ball_dist"))
    place(env, ball=(2.0, 0.5), robots={"blue_0": (0.0, 0.0, 0.0)})
    o = env.step(idle(env))[0][0, 0]
    assert o[age] == 0.0 and o[bx] == pytest.approx(2.0, abs=1e-3) and o[by] == pytest.approx(0.5, abs=1e-3)
    place(env, ball=(-3.0, 0.0))                                       # now behind the robot (outside +-45 deg)
    for k in range(1, 8):
        o = env.step(idle(env))[0][0, 0]
        assert o[age] == pytest.approx(k * DT, abs=1e-5)
        assert o[bx] == pytest.approx(2.0, abs=1e-3) and o[by] == pytest.approx(0.5, abs=1e-3)  # last perceived
        assert o[dist] == pytest.approx(np.hypot(2.0, 0.5), abs=1e-2)   # consistent with the held ball
    place(env, robots={"blue_0": (0.0, 0.0, np.pi)})                   # turn round: seen again
    o = env.step(idle(env))[0][0, 0]
    assert o[age] == 0.0 and o[bx] == pytest.approx(-3.0, abs=1e-3)


def test_ball_at_the_edge_of_the_field_of_view():
    """Bearing 40 deg is inside fov=90 (+-45), bearing 50 deg outside."""
    for bearing, seen in ((40.0, True), (50.0, False)):
        env = scene(sensing={"fov": 90})
        b = np.radians(bearing)
        place(env, ball=(3 * np.cos(b), 3 * np.sin(b)), robots={"blue_0": (0.0, 0.0, 0.0)})
        for _ in range(3):
            o = env.step(idle(env))[0][0, 0]
        assert (o[col(env, "age_ball")] == 0.0) == seen


@pytest.mark.parametrize("occlusion", [True, False])
def test_occlusion_hides_a_robot_behind_another(occlusion):
    env = scene(team_size=(1, 2), sensing={"occlusion": occlusion})
    place(env, ball=(1.0, -2.0), robots={"blue_0": (0.0, 0.0, 0.0), "yellow_0": (2.0, 0.0, np.pi),
                                         "yellow_1": (4.0, 0.1, np.pi)})
    for _ in range(5):
        o = env.step(idle(env))[0][0, 0]
    assert o[col(env, "age_opp0")] == 0.0 and o[col(env, "age_ball")] == 0.0
    assert (o[col(env, "age_opp1")] > 0) == occlusion
    per = env.team_view(0).perception
    assert bool(per.sees_opp[0, 0, 1]) == (not occlusion) and bool(per.sees_opp[0, 0, 0])


def test_range_limits_perception():
    env = scene(sensing={"range": 3.0})
    place(env, ball=(2.0, 0.0), robots={"blue_0": (0.0, 0.0, 0.0), "yellow_0": (5.0, 0.0, np.pi)})
    for _ in range(3):
        o = env.step(idle(env))[0][0, 0]
    assert o[col(env, "age_ball")] == 0.0 and o[col(env, "age_opp0")] > 0
    place(env, ball=(4.0, 0.0))
    o = env.step(idle(env))[0][0, 0]
    assert o[col(env, "age_ball")] == pytest.approx(DT, abs=1e-5)
    assert o[col(env, "ball_x")] == pytest.approx(2.0, abs=1e-3)        # held at the last sighting


def test_noise_std_grows_with_distance():
    base, per_m = 0.01, 0.05
    fields = 8
    env = scene(num_fields=fields, sensing={"noise_base": base, "noise_per_m": per_m})
    for f in range(fields):
        place(env, field=f, ball=(1.0, 0.0), robots={"blue_0": (0.0, 0.0, 0.0), "yellow_0": (6.0, 0.0, np.pi)})
    cols = [col(env, n) for n in ("ball_x", "ball_y", "opp0_x", "opp0_y")]
    vals = np.array([env.step(idle(env))[0][:, 0][:, cols] for _ in range(60)]).reshape(-1, 4)
    pos = env.team_view(0).perception.pos[:, 0]
    assert np.abs(pos).max() < 1e-2                                     # the observer stayed put
    near = np.concatenate([vals[:, 0] - 1.0, vals[:, 1]])
    far = np.concatenate([vals[:, 2] - 6.0, vals[:, 3]])
    n = len(near)                                                       # 960 samples each
    # std of a sample std ~ sigma / sqrt(2 n): 2.3 % here; 4 sigma tolerance.
    tol = 4 / np.sqrt(2 * n)
    assert near.std() == pytest.approx(base + per_m * 1.0, rel=tol)
    assert far.std() == pytest.approx(base + per_m * 6.0, rel=tol)
    assert abs(near.mean()) < 4 * 0.06 / np.sqrt(n) and abs(far.mean()) < 4 * 0.31 / np.sqrt(n)


def _noisy(seed, noise=True):
    env = soccer_env.vector_env(num_fields=2, team_size=2, opponent="static", rules=STILL,
                                sensing={"fov": 150, "noise_per_m": 0.05 if noise else 0.0, "occlusion": True},
                                radio={"quality": 0.6, "latency": 0.04, "period": 0.08})
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for _ in range(40):
        out.append(env.step(idle(env))[0])
    return np.array(out)


def test_equal_seeds_equal_observations_different_seeds_different_noise():
    a = _noisy(1)
    assert np.array_equal(a, _noisy(1))
    # Without noise the run does not depend on the seed (no start noise, idle robots)...
    assert np.array_equal(_noisy(1, noise=False)[..., :25], _noisy(2, noise=False)[..., :25])
    # ... with noise it does: the perceived columns differ.
    assert not np.array_equal(a, _noisy(2))


# ---------------------------------------------------------------------- radio
def test_team_radio_drop_rate_per_link():
    quality, packets = 0.6, 6000
    radio = TeamRadio(num_fields=1, robots=3, size=1, period=0.0, quality=quality, seed=4)
    arrived = np.zeros((3, 3))
    for k in range(packets):
        radio.send(k * DT, np.full((1, 3, 1), float(k)))
        _, age = radio.receive(k * DT)
        arrived += age[0] == 0.0
    sigma = np.sqrt(quality * (1 - quality) / packets)
    rate = arrived / packets
    links = ~np.eye(3, dtype=bool)
    assert (np.abs(rate[links] - quality) < 4 * sigma).all(), rate
    assert (rate[~links] == 0).all()                                   # nobody hears itself
    assert radio.counts["sent"][0] == 6 * packets
    assert radio.counts["arrived"][0] == arrived.sum()


def test_drop_rate_end_to_end():
    """Every cycle each robot broadcasts (period 0); the msg age column is 0 iff this
    cycle's packet arrived."""
    quality, fields, steps = 0.6, 64, 80
    env = soccer_env.vector_env(num_fields=fields, team_size=3, opponent="static",
                                radio={"quality": quality, "period": 0.0})
    env.reset(seed=0)
    ages = [col(env, f"msg{k}_age") for k in range(2)]
    arrived = np.zeros((3, 2))
    for _ in range(steps):
        obs, _, term, trunc, _ = env.step(idle(env))
        assert not (term | trunc).any()
        arrived += (obs[..., ages] == 0).sum(0)
    packets = fields * steps                                            # 5120 per (receiver, sender) link
    sigma = np.sqrt(quality * (1 - quality) / packets)
    assert (np.abs(arrived / packets - quality) < 4 * sigma).all(), arrived / packets
    counts = env.senses[0].obs_radio.counts
    assert counts["sent"].sum() == fields * 6 * (steps + 1)             # + the reset's broadcast
    rate = counts["arrived"].sum() / counts["sent"].sum()
    assert abs(rate - quality) < 4 * np.sqrt(quality * (1 - quality) / counts["sent"].sum())


def test_per_field_quality_grid():
    q = np.array([0.0, 0.5, 1.0])
    env = soccer_env.vector_env(num_fields=3, team_size=3, opponent="static",
                                radio={"quality": q, "period": 0.0})
    env.reset(seed=0)
    ages = [col(env, f"msg{k}_age") for k in range(2)]
    fresh = np.zeros(3)
    steps = 400
    for _ in range(steps):
        obs = env.step(idle(env))[0]
        fresh += (obs[..., ages] == 0).sum((1, 2))
    links = steps * 6
    assert fresh[0] == 0 and fresh[2] == links
    assert abs(fresh[1] / links - 0.5) < 4 * np.sqrt(0.25 / links)
    assert (obs[0][..., ages] == env.config.radio.blue.max_age).all()   # field 0 never heard anybody
    c = env.senses[0].obs_radio.counts
    assert c["arrived"][0] == 0 and c["arrived"][2] == c["sent"][2]


def _sender_self(obs_history, step, field, agent, name_col):
    return obs_history[step][field, agent, name_col]


@pytest.mark.parametrize("period, latency", [(0.0, 0.1), (0.08, 0.2), (0.0, 0.0), (0.12, 0.04)])
def test_latency_delays_delivery(period, latency):
    """A packet sent at t is first visible at the first step at or after t + latency; the
    columns then show what was sent at t and its age."""
    env = soccer_env.vector_env(num_fields=1, team_size=2, opponent="random", radio={"period": period,
                                                                                    "latency": latency})
    obs, _ = env.reset(seed=0)
    rng = np.random.default_rng(0)
    hist = [obs]
    for _ in range(40):
        hist.append(env.step(rng.uniform(-1, 1, (1, 2, 6)))[0])
    sx, sy, mx, my, age = (col(env, n) for n in ("self_x", "self_y", "msg0_x", "msg0_y", "msg0_age"))
    per = round(period / DT) if period else 1
    assert per * DT == pytest.approx(period or DT)
    sends = [s for s in range(len(hist)) if s % per == 0]
    lag = int(np.ceil(latency / DT - 1e-6))                             # steps until the first step >= t + latency
    max_age = env.config.radio.blue.max_age
    for t, o in enumerate(hist):
        due = [s for s in sends if s + lag <= t]
        if not due:
            assert o[0, 0, age] == max_age, t
            continue
        s = due[-1]
        assert o[0, 0, age] == pytest.approx((t - s) * DT, abs=1e-5), t
        assert o[0, 0, mx] == hist[s][0, 1, sx] and o[0, 0, my] == hist[s][0, 1, sy], t
        assert o[0, 1, mx] == hist[s][0, 0, sx], t                      # and the other way round


def test_equal_seeds_equal_drops():
    def drops(seed):
        env = soccer_env.vector_env(num_fields=4, team_size=3, opponent="random", radio={"quality": 0.5})
        rollout(env, 60, seed=seed)
        return env.senses[0].obs_radio.counts["arrived"].copy(), rollout(env, 60, seed=seed)

    (c1, o1), (c2, o2), (c3, o3) = drops(5), drops(5), drops(6)
    assert np.array_equal(c1, c2) and np.array_equal(o1, o2)
    assert not np.array_equal(c1, c3) and not np.array_equal(o1, o3)


def test_radio_intention_and_ball_estimate():
    """Packets carry the sender's dribbler intention (-1 before its first action) and its
    ball estimate with the estimate's age."""
    env = soccer_env.vector_env(num_fields=1, team_size=2, opponent="static", rules=STILL,
                                sensing={"fov": 90}, radio={"period": 0.0})
    obs, _ = env.reset(seed=0)
    it, bx, bage = (col(env, n) for n in ("msg0_intention", "msg0_ball_x", "msg0_ball_age"))
    assert obs[0, 0, it] == -1.0
    for flag in (1.0, -1.0, 1.0):
        a = idle(env)
        a[0, 1, 5] = flag
        obs = env.step(a)[0]
        assert obs[0, 0, it] == float(flag > 0) and obs[0, 1, it] == 0.0
        assert obs[0, 0, bx] == obs[0, 1, col(env, "ball_x")]
        assert obs[0, 0, bage] == obs[0, 1, col(env, "age_ball")]


# ---------------------------------------------------------------------- ranges
def _fov_draws(seed, steps=0, **options):
    env = soccer_env.vector_env(num_fields=16, team_size=1, opponent="static", sensing={"fov": [90, 270]},
                                **options)
    env.reset(seed=seed)
    draws = [env.senses[0].params["fov"].copy()]
    for _ in range(steps):
        env.step(idle(env))
        draws.append(env.senses[0].params["fov"].copy())
    return env, np.array(draws)


def test_ranges_are_drawn_per_field_and_episode():
    env, d = _fov_draws(3)
    fov = d[0]
    assert ((fov >= 90) & (fov <= 270)).all() and len(np.unique(fov)) == 16
    assert np.array_equal(fov, _fov_draws(3)[1][0])                    # equal reset seeds, equal draws
    assert not np.array_equal(fov, _fov_draws(4)[1][0])
    yellow = env.senses[1].params["fov"]                               # the section applies to both teams,
    assert ((yellow >= 90) & (yellow <= 270)).all() and not np.array_equal(yellow, fov)  # drawn for each
    env.reset()                                                         # a new episode without a seed: new draws
    assert not np.array_equal(env.senses[0].params["fov"], fov)


def test_ranges_are_redrawn_at_autoreset():
    steps = round(0.2 / DT)
    _, d = _fov_draws(3, steps=steps + 2, duration=0.2)
    assert all(np.array_equal(d[0], d[k]) for k in range(steps))        # constant within the episode
    assert not np.isclose(d[steps], d[0]).any()                         # every field's episode ended: redrawn
    assert ((d[steps] >= 90) & (d[steps] <= 270)).all()
    _, again = _fov_draws(3, steps=steps + 2, duration=0.2)
    assert np.array_equal(d, again)


def test_drawn_field_of_view_is_in_force():
    """A ball 100 deg off the heading is seen exactly on the fields whose fov >= 200."""
    env = soccer_env.vector_env(num_fields=16, team_size=1, opponent="static", rules=STILL,
                                sensing={"fov": [90, 270]})
    env.reset(seed=1)
    b = np.radians(100.0)
    for f in range(16):
        place(env, field=f, ball=(3 * np.cos(b), 3 * np.sin(b)), robots={"blue_0": (0.0, 0.0, 0.0)})
    for _ in range(3):
        obs = env.step(idle(env))[0]
    fov = env.senses[0].params["fov"]
    assert ((fov >= 200) & (fov <= 270)).any() and (fov < 200).any()
    assert np.array_equal(obs[:, 0, col(env, "age_ball")] == 0.0, fov >= 200)


def test_radio_quality_range():
    env = soccer_env.vector_env(num_fields=8, team_size=2, opponent="static", radio={"quality": [0.2, 0.9]})
    env.reset(seed=0)
    q = env.senses[0].obs_radio.quality
    assert ((q >= 0.2) & (q <= 0.9)).all() and len(np.unique(q)) == 8
    assert np.array_equal(q, env.senses[0].params["quality"])


# ---------------------------------------------------------------------- per team
def test_per_team_sensing():
    env = soccer_env.vector_env(num_fields=2, team_size=2, opponent="chase", sensing={"blue": {"fov": 90}})
    plain = soccer_env.vector_env(num_fields=2, team_size=2, opponent="chase")
    env.reset(seed=0)
    plain.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(50):
        a = rng.uniform(-1, 1, (2, 2, 6))
        env.step(a)
        plain.step(a)
        assert np.array_equal(env.observer.team(1), plain.observer.team(1))  # yellow: full information
    yellow, blue = env.team_view(1), env.team_view(0)
    assert not yellow.sensed and blue.sensed
    np.testing.assert_array_equal(yellow.ball_pos, plain.team_view(1).ball_pos)
    assert yellow.perception.sees_ball.all()
    with pytest.raises(AttributeError, match="sensing"):
        blue.ball_pos
    with pytest.raises(AttributeError):
        blue.opp_pos
    np.testing.assert_array_equal(blue.true("ball_pos"), plain.team_view(0).ball_pos)
    assert env.observer.dims[0] == env.observer.dims[1] + 4              # blue's age columns
    assert env.config.sensing.yellow is None and env.config.sensing.blue.fov == 90.0


# ---------------------------------------------------------------------- learned message
def test_learned_message():
    env = soccer_env.vector_env(num_fields=2, team_size=3, opponent="static",
                                radio={"message_dims": 2, "quality": 1.0, "latency": 0.0, "period": 0.0})
    assert env.single_action_space.shape == (8,)
    obs, _ = env.reset(seed=0)
    m = [[col(env, f"msg{k}_m{j}") for j in range(2)] for k in range(2)]
    assert (obs[..., m[0] + m[1]] == 0).all()
    rng = np.random.default_rng(0)
    for _ in range(20):
        a = rng.uniform(-2, 2, (2, 3, 8))
        obs = env.step(a)[0]
        sent = np.clip(a[..., 6:], -1, 1).astype(np.float32)
        # blue_0's teammate slots are robots 1, 2; blue_1's are 0, 2.
        np.testing.assert_array_equal(obs[:, 0, m[0]], sent[:, 1])
        np.testing.assert_array_equal(obs[:, 0, m[1]], sent[:, 2])
        np.testing.assert_array_equal(obs[:, 1, m[0]], sent[:, 0])
        np.testing.assert_array_equal(obs[:, 2, m[1]], sent[:, 1])
    with pytest.raises(ValueError, match="message values"):
        env.step(np.zeros((2, 3, 6)))


# ---------------------------------------------------------------------- front ends
SECTIONS = dict(sensing={"fov": 150, "noise_per_m": 0.05, "occlusion": True, "range": [6.0, 12.0]},
                radio={"quality": 0.6, "latency": 0.04, "period": 0.08})


@pytest.mark.parametrize("options", [dict(team_size=2, opponent="random", duration=2.0),
                                     dict(team_size=3, controlled="both"),
                                     dict(team_size=(2, 3), controlled="both", radio=None),
                                     dict(team_size=(3, 2), opponent="chase"),
                                     dict(team_size=2, opponent="static", radio={"message_dims": 2})])
def test_parallel_api(options):
    from pettingzoo.test import parallel_api_test

    options = {**SECTIONS, **options}
    env = soccer_env.parallel_env(**options)
    dims = 6 + (options["radio"] or {}).get("message_dims", 0)
    assert all(env.action_space(a).shape == (dims,) for a in env.possible_agents)
    parallel_api_test(env, num_cycles=50)


def test_self_play_radio_needs_equal_team_sizes():
    with pytest.raises(ValueError, match="team sizes"):
        soccer_env.parallel_env(team_size=(2, 3), controlled="both", radio={})


def test_observation_space_contains_every_observation():
    env = soccer_env.vector_env(num_fields=6, team_size=3, opponent="random", duration=3.0,
                                sensing={"fov": [60, 360], "noise_base": 0.3, "noise_per_m": 0.2, "occlusion": True},
                                radio={"quality": 0.5, "latency": [0.0, 0.2], "message_dims": 1})
    rollout(env, 120, check_space=True)


def test_parallel_env_columns_and_spaces():
    env = soccer_env.parallel_env(team_size=(4, 2), opponent="random", **SECTIONS)
    obs, _ = env.reset(seed=0)
    for a in env.possible_agents:
        space = env.observation_space(a)
        assert space is env.observation_space(a) and space.contains(obs[a])
    names = [f.name for f in env.vec.observer.features[0]]
    assert names[-9:] == ["msg2_x", "msg2_y", "msg2_cos_yaw", "msg2_sin_yaw", "msg2_ball_x", "msg2_ball_y",
                          "msg2_ball_age", "msg2_intention", "msg2_age"]
    assert "age_mate2" in names and "age_opp1" in names and "age_opp2" not in names


@pytest.mark.parametrize("dims", [0, 2])
def test_sb3_vec_env_under_the_sections(dims):
    from training.vec_env import SoccerSB3VecEnv

    venv = SoccerSB3VecEnv(num_fields=2, team_size=2, opponent="chase", duration=1.0, sensing=SECTIONS["sensing"],
                           radio={**SECTIONS["radio"], "message_dims": dims})
    assert venv.action_space.shape == (6 + dims,)
    obs = venv.reset()
    assert obs.shape == (4, venv.observation_space.shape[0]) and venv.observation_space.contains(obs[0])
    assert venv.observation_space.shape[0] > base_dim(2)
    for _ in range(30):
        obs, rew, done, infos = venv.step(np.array([venv.action_space.sample() for _ in range(4)]))
        assert all(venv.observation_space.contains(o) for o in obs)


def test_single_robot_env_under_the_sections():
    env = soccer_env.SingleRobotEnv(team_size=2, teammates="chase", opponent="random", duration=1.0, **SECTIONS)
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs) and obs.shape[0] > base_dim(2)
    for _ in range(30):
        obs, _, term, trunc, _ = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs)
        if term or trunc:
            obs, _ = env.reset()


def test_play_match_under_the_sections():
    result = soccer_env.play_match("chase", "random", team_size=2, duration=2.0, seed=0, fields=2, **SECTIONS)
    again = soccer_env.play_match("chase", "random", team_size=2, duration=2.0, seed=0, fields=2, **SECTIONS)
    assert result.goals.shape == (2, 2)
    np.testing.assert_array_equal(result.goals, again.goals)
    assert result.events == again.events if not isinstance(result.events, dict) else \
        all(np.array_equal(result.events[k], again.events[k]) for k in result.events)


def test_copies_step_exactly_like_the_original():
    env = soccer_env.vector_env(num_fields=3, team_size=2, opponent="chase", duration=3.0,
                                sensing={**SECTIONS["sensing"], "fov": [90, 270]},
                                radio={**SECTIONS["radio"], "message_dims": 1})
    rng = np.random.default_rng(0)
    shape = (3, 2, 7)
    env.reset(seed=3)
    for _ in range(41):
        env.step(rng.uniform(-1, 1, shape))
    copies = (env, pickle.loads(pickle.dumps(env)), copy.deepcopy(env))
    for _ in range(100):                                                # crosses an episode end (3 s)
        a = rng.uniform(-1, 1, shape)
        outs = [e.step(a) for e in copies]
        for o in outs[1:]:
            assert np.array_equal(outs[0][0], o[0]) and np.array_equal(outs[0][1], o[1])
        assert np.array_equal(copies[0].senses[0].params["fov"], copies[1].senses[0].params["fov"])
    assert not np.shares_memory(copies[1].senses[0].pos, env.senses[0].pos)
