"""SoccerVectorEnv: shapes, per-field autoreset with the final observation, opponents."""

import numpy as np

import soccer_env


def test_shapes_and_spaces():
    env = soccer_env.vector_env(num_fields=4, team_size=3)
    obs, info = env.reset(seed=0)
    assert obs.shape == (4, 3, env.obs_dim) and obs.dtype == np.float32
    obs, rew, term, trunc, info = env.step(np.zeros((4, 3, 6)))
    assert rew.shape == (4, 3) and term.shape == (4,) and trunc.shape == (4,)
    assert set(info["events"]) == set(soccer_env.EVENTS)
    assert all(v.shape == (4, 2) for v in info["events"].values())
    assert all(env.single_observation_space.contains(o) for o in obs.reshape(-1, env.obs_dim))


def test_autoreset_keeps_final_observation():
    env = soccer_env.vector_env(num_fields=2, team_size=2, duration=0.4)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(10):
        obs, _, term, trunc, info = env.step(rng.uniform(-1, 1, (2, 2, 6)))
    assert trunc.all() and not term.any()
    assert info["_final_observation"].all()
    final = info["final_observation"]
    t_left = [f.name for f in env.observer.features[0]].index("time_left")
    assert np.allclose(final[..., t_left], 0.0)  # the ended episode's last observation
    assert np.allclose(obs[..., t_left], 0.4)  # the new episode's first observation
    assert (env.referee.clock == 0).all() and (env.referee.phase == 1).all()  # kickoff
    obs, _, _, trunc, info = env.step(np.zeros((2, 2, 6)))
    assert not trunc.any() and "final_observation" not in info


def test_asymmetric_selfplay_same_length():
    env = soccer_env.vector_env(num_fields=2, team_size=(1, 3), controlled="both")
    obs, _ = env.reset(seed=0)
    assert obs.shape == (2, 4, 25 + 7 * 4)
    assert env.obs_dims == [25 + 7 * 4] * 4


def test_chase_beats_static():
    r = soccer_env.play_match("chase", "static", team_size=1, duration=60.0, seed=0, fields=4)
    assert r.goals.shape == (4, 2)
    assert r.goals[:, 0].sum() >= 2 and r.goals[:, 1].sum() == 0 and (r.goals[:, 0] >= r.goals[:, 1]).all()
    assert r.events["goal"][:, 0].sum() == r.goals[:, 0].sum()
    assert r.events["kick"][:, 0].sum() > 0 and r.events["shot"][:, 0].sum() > 0


def test_play_match_result_and_determinism():
    a = soccer_env.play_match("chase", "random", team_size=3, duration=20.0, seed=3, fields=2)
    b = soccer_env.play_match("chase", "random", team_size=3, duration=20.0, seed=3, fields=2)
    assert set(a.events) == set(soccer_env.EVENTS)
    assert np.array_equal(a.goals, b.goals)
    assert all(np.array_equal(a.events[k], b.events[k]) for k in a.events)
    assert a.events["kickoff"].sum() >= 2  # the opening kickoff of each field is counted
    s = a.summary()
    assert s["fields"] == 2 and s["blue_wins"] + s["draws"] + s["yellow_wins"] == 2
