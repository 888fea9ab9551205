"""FieldOfView and Communication wrappers: identity, perception, radio, seeding, API, bad input."""

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

import soccer_env
from soccer_env.scenario import place
from soccer_env.wrappers import Communication, FieldOfView
from soccer_env.wrappers.base import column

DT = 0.04


def _random_rollout(env, steps, seed=0, action_seed=1):
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(action_seed)
    out = [np.concatenate([obs[a] for a in env.possible_agents])]
    for _ in range(steps):
        if not env.agents:
            obs, _ = env.reset()
        obs, *_ = env.step({a: rng.uniform(-1, 1, 6).astype(np.float32) for a in env.agents})
        out.append(np.concatenate([obs[a] for a in env.possible_agents]))
        for a in env.possible_agents:
            assert env.observation_space(a).contains(obs[a]), a
    return np.array(out)


@pytest.mark.parametrize("options", [dict(team_size=3, opponent="random"),
                                     dict(team_size=(2, 3), controlled="both")])
def test_full_view_is_the_identity(options):
    base = soccer_env.parallel_env(**options)
    env = FieldOfView(soccer_env.parallel_env(**options), fov=360.0, seed=3)
    a = _random_rollout(base, 60)
    b = _random_rollout(env, 60)
    A = len(base.possible_agents)
    D = base.observation_space(base.possible_agents[0]).shape[0]
    wide = b.reshape(len(b), A, -1)
    assert np.array_equal(wide[:, :, :D], a.reshape(len(a), A, D))
    assert (wide[:, :, D:] == 0).all()
    n_objects = sum(options["team_size"]) if isinstance(options["team_size"], tuple) else 2 * options["team_size"]
    assert wide.shape[2] == D + n_objects  # one age per ball, teammate and opponent


def _scene(wrap, team_size=1, **place_kwargs):
    """A wrapped env whose field is set to a scripted situation (opponent static, start noise off)."""
    env = wrap(soccer_env.parallel_env(team_size=team_size, opponent="static", rules={"start_noise": 0.0}))
    env.reset(seed=0)
    place(env.unwrapped.vec, **place_kwargs)
    return env


def _idle(env):
    return {a: np.zeros(6, np.float32) for a in env.agents}


def test_ball_behind_is_not_seen_and_ages():
    env = _scene(lambda e: FieldOfView(e, fov=180.0), ball=(2.0, 0.5), robots={"blue_0": (0.0, 0.0, 0.0)})
    feats = env.observation_features("blue_0")
    bx, age, dist = column(feats, "ball_x"), column(feats, "age_ball"), column(feats, "ball_dist")
    obs, *_ = env.step(_idle(env))
    assert obs["blue_0"][age] == 0.0 and obs["blue_0"][bx] == pytest.approx(2.0, abs=1e-3)
    place(env.unwrapped.vec, ball=(-3.0, 0.0))                     # now behind the robot
    for k in range(1, 6):
        obs, *_ = env.step(_idle(env))
        o = obs["blue_0"]
        assert o[age] == pytest.approx(k * DT, abs=1e-5)
        assert o[bx] == pytest.approx(2.0, abs=1e-3)               # the last perceived ball
        assert o[dist] == pytest.approx(np.hypot(2.0, 0.5), abs=1e-3)  # consistent with it
    place(env.unwrapped.vec, robots={"blue_0": (0.0, 0.0, np.pi)})  # turn round: seen again
    obs, *_ = env.step(_idle(env))
    assert obs["blue_0"][age] == 0.0 and obs["blue_0"][bx] == pytest.approx(-3.0, abs=1e-3)


def test_occlusion_hides_a_robot_behind_another():
    robots = {"blue_0": (0.0, 0.0, 0.0), "yellow_0": (2.0, 0.0, np.pi), "yellow_1": (4.0, 0.1, np.pi)}
    for occlusion, hidden in ((True, True), (False, False)):
        env = _scene(lambda e, o=occlusion: FieldOfView(e, occlusion=o), team_size=(1, 2), ball=(1.0, -2.0),
                     robots=robots)
        feats = env.observation_features("blue_0")
        for _ in range(3):
            obs, *_ = env.step(_idle(env))
        o = obs["blue_0"]
        assert o[column(feats, "age_opp0")] == 0.0 and o[column(feats, "age_ball")] == 0.0
        assert (o[column(feats, "age_opp1")] > 0) == hidden


def test_noise_grows_with_distance():
    env = _scene(lambda e: FieldOfView(e, noise_base=0.01, noise_per_m=0.05, seed=0), ball=(1.0, 0.0),
                 robots={"blue_0": (0.0, 0.0, 0.0), "yellow_0": (8.0, 0.0, 0.0)})
    feats = env.observation_features("blue_0")
    cols = [column(feats, n) for n in ("ball_x", "ball_y", "opp0_x", "opp0_y")]
    vals = np.array([env.step(_idle(env))[0]["blue_0"][cols] for _ in range(150)])
    near = np.concatenate([vals[:, 0] - 1.0, vals[:, 1]]).std()
    far = np.concatenate([vals[:, 2] - 8.0, vals[:, 3]]).std()
    assert near == pytest.approx(0.06, rel=0.25) and far == pytest.approx(0.41, rel=0.25)


def _stacked(seed_fov, seed_com, **options):
    env = soccer_env.parallel_env(team_size=3, opponent="random", **options)
    return Communication(FieldOfView(env, fov=150.0, noise_per_m=0.05, occlusion=True, seed=seed_fov),
                         period=0.08, quality=0.6, latency=0.04, seed=seed_com)


def test_same_seeds_same_observations():
    a = _random_rollout(_stacked(1, 2), 40)
    assert np.array_equal(a, _random_rollout(_stacked(1, 2), 40))
    assert not np.array_equal(a, _random_rollout(_stacked(7, 2), 40))
    assert not np.array_equal(a, _random_rollout(_stacked(1, 7), 40))
    assert not np.array_equal(a, _random_rollout(_stacked(1, 2), 40, seed=5))


@pytest.mark.parametrize("options", [dict(team_size=3, opponent="random", duration=3.0),
                                     dict(team_size=(2, 3), controlled="both")])
def test_api_with_both_wrappers(options):
    env = soccer_env.parallel_env(**options)
    env = Communication(FieldOfView(env, fov=150.0, noise_per_m=0.05, occlusion=True, seed=0), period=0.08,
                        quality=0.6, latency=0.04, seed=0)
    parallel_api_test(env, num_cycles=120)


def test_bad_actions_are_reported_by_the_env():
    env = Communication(FieldOfView(soccer_env.parallel_env(team_size=2)))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="blue_1"):
        env.step({"blue_0": np.zeros(6), "blue_1": np.zeros(3)})
    with pytest.raises(KeyError, match="missing"):
        env.step({"blue_0": np.zeros(6)})


def _message_columns(env, agent):
    feats = env.observation_features(agent)
    n_mates = sum(f.name.endswith("_intention") for f in feats)
    fields = ("x", "y", "cos_yaw", "sin_yaw", "ball_x", "ball_y", "ball_age", "intention", "age")
    return np.array([[column(feats, f"msg{k}_{f}") for f in fields] for k in range(n_mates)])


def _sent(obs, env, agent, intention):
    """What ``agent`` broadcasts from this observation (module doc of Communication)."""
    feats = env.observation_features(agent)
    cols = [column(feats, n) for n in ("self_x", "self_y", "self_cos_yaw", "self_sin_yaw", "ball_x", "ball_y")]
    age = obs[agent][column(feats, "age_ball")] if any(f.name == "age_ball" for f in feats) else 0.0
    return np.concatenate([obs[agent][cols], [age, intention]]).astype(np.float32)


def _radio_rollout(env, steps, seed=0):
    """Observations and intentions per step; dribbler on for blue_1 every other step."""
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(2)
    history = [(obs, {a: -1.0 for a in env.possible_agents})]
    for t in range(steps):
        acts = {a: rng.uniform(-1, 1, 6).astype(np.float32) for a in env.agents}
        acts["blue_1"][5] = 1.0 if t % 2 == 0 else -1.0
        obs, *_ = env.step(acts)
        history.append((obs, {a: float(acts[a][5] > 0) for a in acts}))
    return history


@pytest.mark.parametrize("inner_fov", [False, True])
def test_lossless_radio(inner_fov):
    env = soccer_env.parallel_env(team_size=3, opponent="random")
    if inner_fov:
        env = FieldOfView(env, fov=120.0, seed=0)
    env = Communication(env, period=0.1, quality=1.0, latency=0.0, seed=0)
    agents = env.possible_agents
    history = _radio_rollout(env, 40)
    last_send = {}
    for t, (obs, intent) in enumerate(history):
        for a in agents:
            mates = [b for b in agents if b != a]
            cols = _message_columns(env, a)
            for k, b in enumerate(mates):
                got, age = obs[a][cols[k, :-1]], obs[a][cols[k, -1]]
                if age == 0.0:                                      # sent this step: what b says now
                    assert np.array_equal(got, _sent(obs, env, b, intent[b]))
                    last_send[(a, b)] = t
                else:                                               # the last message sent, its age
                    s = last_send[(a, b)]
                    assert np.array_equal(got, _sent(history[s][0], env, b, history[s][1][b]))
                    assert age == pytest.approx((t - s) * DT, abs=1e-5) and age < 0.1 + DT
    intents = [obs["blue_0"][_message_columns(env, "blue_0")[0, 7]] for obs, _ in history]
    assert {-1.0, 0.0, 1.0} <= set(intents)                         # blue_1's dribbler intention heard


def test_drop_rate_matches_quality():
    quality = 0.6
    env = Communication(soccer_env.parallel_env(team_size=5, opponent="static"), period=0.0, quality=quality,
                        seed=3)
    obs, _ = env.reset(seed=0)
    age_cols = {a: _message_columns(env, a)[:, -1] for a in env.possible_agents}
    arrived = total = 0
    idle = {a: np.zeros(6, np.float32) for a in env.possible_agents}
    for _ in range(300):
        obs, *_ = env.step(idle)
        for a in env.possible_agents:
            ages = obs[a][age_cols[a]]
            arrived += int((ages == 0).sum())
            total += len(ages)
    assert total == 300 * 20
    sigma = np.sqrt(quality * (1 - quality) / total)
    assert abs(arrived / total - quality) < 4 * sigma


def test_latency_delays_arrival():
    latency = 0.2
    env = Communication(soccer_env.parallel_env(team_size=2, opponent="random"), period=0.1, latency=latency)
    history = _radio_rollout(env, 30)
    cols = _message_columns(env, "blue_0")[0]
    ages = np.array([obs["blue_0"][cols[-1]] for obs, _ in history])
    first = int(np.argmax(ages < env.max_age))
    assert first == round(latency / DT) and (ages[:first] == env.max_age).all()
    assert (ages[first:] >= latency - 1e-5).all()
    for t in range(first, len(history)):                             # the content is from when it was sent
        s = t - int(round(ages[t] / DT))
        assert np.array_equal(history[t][0]["blue_0"][cols[:-1]], _sent(history[s][0], env, "blue_1",
                                                                         history[s][1]["blue_1"]))


def test_role_level_intention_is_the_role():
    env = Communication(soccer_env.parallel_env(team_size=2, opponent="static", action_level="role"), period=0.0)
    env.reset(seed=0)
    col = _message_columns(env, "blue_0")[0, 7]
    assert env.observation_space("blue_0").high[col] == env.action_space("blue_0").n - 1
    obs, *_ = env.step({"blue_0": 0, "blue_1": 2})
    assert obs["blue_0"][col] == 2.0 and obs["blue_1"][col] == 0.0


def test_spaces_and_feature_tables():
    env = Communication(FieldOfView(soccer_env.parallel_env(team_size=(2, 4), controlled="both")))
    for a in env.possible_agents:
        space = env.observation_space(a)
        assert space is env.observation_space(a)
        assert space.shape == (len(env.observation_features(a)),)
    assert env.observation_space("blue_0").shape[0] != env.observation_space("yellow_0").shape[0]  # 1 vs 3 mates
    names = [f.name for f in env.observation_features("yellow_0")]
    assert names[-9:] == ["msg2_x", "msg2_y", "msg2_cos_yaw", "msg2_sin_yaw", "msg2_ball_x", "msg2_ball_y",
                          "msg2_ball_age", "msg2_intention", "msg2_age"]
    assert "age_mate2" in names and "age_opp1" in names and "age_opp2" not in names


@pytest.mark.parametrize("kwargs", [dict(fov=-1.0), dict(fov=360.5), dict(range=-1.0), dict(noise_base=-0.1),
                                    dict(noise_per_m=-0.01), dict(max_age=0.0), dict(seed=-3)])
def test_field_of_view_bad_arguments(kwargs):
    with pytest.raises(ValueError):
        FieldOfView(soccer_env.parallel_env(team_size=1), **kwargs)


@pytest.mark.parametrize("kwargs, word", [(dict(quality=1.5), "quality"), (dict(quality=-0.1), "quality"),
                                          (dict(latency=-0.1), "latency"), (dict(period=-1.0), "period")])
def test_communication_bad_arguments(kwargs, word):
    with pytest.raises(ValueError, match=word):
        Communication(soccer_env.parallel_env(team_size=2), **kwargs)


def test_wrapping_something_else_is_a_type_error():
    with pytest.raises(TypeError, match="soccer_env.parallel_env"):
        FieldOfView(object())
