"""Who goes for the ball: the three strategies, the team using them, and the seed's
experiments at small scale (benchmarks/coordination.py)."""

import numpy as np
import pytest

from agents.cambada import CambadaTeam
from agents.cambada.coordination import STRATEGIES, knowledge, success
from agents.cambada.roles import implicit_striker
from benchmarks import coordination as bench
from soccer_env.scenario import place
from soccer_env.vector import SoccerVectorEnv

OWN = np.array([[1.0, 2.0, 3.0]])  # robot 0 is the fastest
NONE = np.zeros((1, 3, 3), bool)
ALL = ~np.eye(3, dtype=bool)[None]
TIMES = np.broadcast_to(OWN[:, None, :], (1, 3, 3))


def _goers(strategy, sees=NONE, heard=NONE):
    times, known = knowledge(strategy, OWN, perceived=TIMES, sees=sees, announced=TIMES, reported=TIMES, heard=heard)
    return implicit_striker(times, known, NONE, 0.0)[0].tolist()


def test_explicit_nothing_received_means_everybody_goes():
    assert _goers("explicit") == [True, True, True]
    assert _goers("explicit", heard=ALL) == [True, False, False]
    assert _goers("explicit", sees=ALL) == [True, True, True]  # perception is not used


def test_implicit_uses_only_perception():
    assert _goers("implicit", heard=ALL) == [True, True, True]
    assert _goers("implicit", sees=ALL) == [True, False, False]
    # robot 2 sees robot 1 but not robot 0: robots 0 and 1 both go
    sees = np.zeros((1, 3, 3), bool)
    sees[0, 2, 1] = True
    sees[0, 1, 2] = True
    assert _goers("implicit", sees=sees) == [True, True, False]


def test_belief_combines_perception_and_radio():
    sees = np.zeros((1, 3, 3), bool)
    heard = np.zeros((1, 3, 3), bool)
    sees[0, 1, 0] = True   # robot 1 sees the fastest robot
    heard[0, 2, 0] = True  # robot 2 only hears from it
    assert _goers("implicit", sees=sees) == [True, False, True]
    assert _goers("explicit", heard=heard) == [True, True, False]
    assert _goers("implicit+belief", sees=sees, heard=heard) == [True, False, False]
    assert success(np.array([[True, False, False]])).tolist() == [True]


def test_unknown_strategy_is_a_clear_error():
    with pytest.raises(ValueError, match="implicit"):
        knowledge("telepathy", OWN)
    with pytest.raises(ValueError, match="strategy"):
        CambadaTeam({"coordination": {"strategy": "telepathy"}})


def _strikers(sensing=None, radio=None, **params):
    """Striker count after a few cycles: three field players around a free ball (``params``
    for `CambadaParams.from_dict`; ``sensing``, ``radio``: the blue team's env sections)."""
    env = SoccerVectorEnv(num_fields=1, team_size=4, controlled="blue", opponent="static", autoreset=False,
                          sensing=None if sensing is None else {"blue": sensing},
                          radio=None if radio is None else {"blue": radio})
    env.reset(seed=0)
    # All three face the ball (so a narrow view still sees it) and none faces another.
    place(env, ball=(2.0, 0.0), robots={"blue_1": (0.0, 3.0, -0.98), "blue_2": (0.5, -5.0, 1.28),
                                        "blue_3": (4.5, 0.5, 2.94)})
    team = CambadaTeam(params)
    team.reset(0, "blue", env.sizes, 1)
    for _ in range(4):
        env.step(team.act(env.team_view(0)))
    return int(team.approaching[0, 1:].sum())


def test_team_strategies_with_and_without_information():
    assert _strikers() == 1
    for s in STRATEGIES:
        assert _strikers(strategy=s) == 1
    # No radio: explicit robots hear nothing and all go; implicit is unaffected.
    assert _strikers(strategy="explicit", radio={"quality": 0.0}) == 3
    assert _strikers(strategy="implicit", radio={"quality": 0.0}) == 1
    # Tunnel vision (the ball, no teammate): implicit robots all go; belief uses the radio.
    blind = {"fov": 30.0}
    assert _strikers(strategy="implicit", sensing=blind) == 3
    assert _strikers(strategy="implicit+belief", sensing=blind) == 1


def test_static_experiment_has_the_seeds_shape():
    res = bench.static(robots=3, trials=200, predictor="analytic", progress=False)
    sh = res["shape"]
    assert bench.check_shape(sh, r_min=0.85, spread_max=8.0, margin_min=-6.0) == [], sh
    ex, im, be = (res["success"][s] for s in STRATEGIES)
    assert ex[-1].min() == 1.0 and ex[0].max() == 0.0       # lossless radio: always; no radio: never
    assert im[:, 0].max() == 0.0 and im[:, -1].min() > 0.9  # blind: never; all-round view: nearly always
    assert be[0, 0] == 0.0 and be[-1, 0] == 1.0


def test_dynamic_experiment_logs_decisions_and_fits_a_tree(tmp_path):
    res = bench.dynamic(fields=2, duration=16.0, predictor="analytic", progress=False)
    assert res["decisions"] > 200
    assert 0.7 < res["success"] <= 1.0
    assert len(res["dt"]) == len(res["ok"]) == res["decisions"]
    assert (res["dt"] >= 0).all()
    tree = res["tree"]
    assert 1 <= len(tree["thresholds"]) <= 3
    assert sum(leaf["decisions"] for leaf in tree["leaves"]) == res["decisions"]
    files = bench.write_dynamic(res, tmp_path)
    assert all(p.exists() for p in files)


def test_tree_finds_a_planted_threshold():
    rng = np.random.default_rng(0)
    dt = rng.uniform(0, 3, 5000)
    ok = np.where(dt < 0.5, rng.random(5000) < 0.3, rng.random(5000) < 0.99)
    tree = bench.fit_tree(dt, ok)
    assert abs(tree["fail_below"] - 0.5) < 0.1


def test_coordination_benchmark_cli_quick(tmp_path, capsys):
    from soccer_env.cli import main

    code = main(["bench", "coordination", "static", "--quick", "--predictor", "analytic", "--out", str(tmp_path)])
    assert code == 0
    assert (tmp_path / "static.csv").exists()
    assert "explicit_r_quality" in capsys.readouterr().out


def test_real_play_grid_separates_radio_quality_for_explicit_coordination(tmp_path):
    """The comm x FOV grid in real play, tiny: with no packet arriving every explicit robot
    goes for the ball (success 0), with a lossless radio exactly one does nearly always;
    per-field sections give per-cell results in one batch, and the files are written."""
    from benchmarks.coordination_grid import check_shape, run_strategy, shape_figures, write

    res = run_strategy("explicit", (0.0, 1.0), (360.0,), fields=1, duration=6.0, seed=0, noise_base=0.05,
                       noise_per_m=0.02)
    assert res["decisions"].shape == (2, 1) and (res["decisions"] > 20).all()
    assert res["success"][0, 0] < 0.2 < 0.8 < res["success"][1, 0]
    rates = {"explicit": np.array([[0.0, 0.0], [1.0, 1.0]]), "implicit": np.array([[0.2, 0.9], [0.2, 0.9]]),
             "implicit+belief": np.array([[0.2, 0.9], [1.0, 1.0]])}
    shape = shape_figures(rates, np.array([0.0, 1.0]), np.array([90.0, 360.0]))
    assert shape["explicit_rise_quality"] == 100.0 and shape["implicit_quality_spread"] == 0.0
    assert check_shape(shape) == []
    assert check_shape(dict(shape, belief_margin_min=-20.0))
    files = write({"qualities": [0.0, 1.0], "fovs": [90.0, 360.0], "fields": 1, "duration": 6.0, "success": rates,
                   "decisions": {k: np.ones((2, 2), int) for k in rates}}, tmp_path)
    assert (tmp_path / "grid.csv").read_text().count("\n") == 1 + 3 * 4
    assert all(p.exists() for p in files)
