"""soccer_env.evaluation: the pairing plan (sides swapped, seeds by place), interval95,
throughput, and the import rule (the env package's evaluation imports no team code)."""

import math
import re
import subprocess
import sys

import numpy as np
import pytest

from soccer_env.evaluation import (batches, interval95, play_pairing, random_actions, t975, team_actions,
                                   throughput)
from soccer_env.match import play_match

# chase (2 robots) against random (1 robot) scores within a few seconds; random is seeded,
# so a match is fixed by (blue team, yellow team, sizes, seed) like every other.
PAIR = dict(matches=4, duration=8.0, fields=2, rules="lenient")  # lenient: chase scores alone


def _swap(x):
    """A per-match (M, 2, ...) array from the other team's perspective: team axis reversed."""
    return x[:, ::-1]


def test_exchanging_the_teams_mirrors_the_pairing_on_a_common_seed():
    ab = play_pairing("chase", "random", team_size=(2, 1), seed=2, seed_step=0, **PAIR)
    ba = play_pairing("random", "chase", team_size=(1, 2), seed=2, seed_step=0, **PAIR)
    assert ab.a_blue.tolist() == [True, True, False, False] == ba.a_blue.tolist()
    assert ab.goals.sum() > 0  # something to mirror
    # B-blue matches of (random, chase) are the A-blue matches of (chase, random), and back.
    perm = [2, 3, 0, 1]
    for key in ("goals", "held", "last_touch", "possession", "free", "one", "deflected", "goal_origin"):
        assert np.array_equal(getattr(ba, key), _swap(getattr(ab, key)[perm])), key
    for name, v in ab.events.items():
        assert np.array_equal(ba.events[name], _swap(v[perm])), name
    f, g = ab.figures(), ba.figures()
    assert (f["wins"], f["draws"], f["losses"]) == (g["losses"], g["draws"], g["wins"])
    assert f["goal_difference"] == -g["goal_difference"]
    assert f["gd_ci95"] == pytest.approx([-g["gd_ci95"][1], -g["gd_ci95"][0]])
    assert f["a"] | {"team": None} == g["b"] | {"team": None}
    assert f["a_as_blue"]["goal_difference"] == -g["a_as_yellow"]["goal_difference"]


def test_batch_seeds_depend_only_on_the_place_in_the_plan():
    ab = play_pairing("chase", "random", team_size=(2, 1), seed=5, **PAIR)   # A blue on 5, yellow on 6
    ba = play_pairing("random", "chase", team_size=(1, 2), seed=4, **PAIR)   # chase blue on 5 (2nd batch)
    assert ab.batch_seed.tolist() == [5, 5, 6, 6] and ba.batch_seed.tolist() == [4, 4, 5, 5]
    assert ab.field.tolist() == [0, 1, 0, 1]
    assert np.array_equal(ab.goals[:2], _swap(ba.goals[2:]))
    assert np.array_equal(ab.possession[:2], _swap(ba.possession[2:]))
    # the same batch played alone, straight through play_match: the very same match
    direct = play_match("chase", "random", team_size=(2, 1), duration=8.0, seed=5, fields=2)
    assert np.array_equal(direct.goals, ab.goals[:2])


def test_plan_sides_and_batches():
    assert batches(5, 2) == [(True, 2), (True, 1), (False, 2)]   # A blue in ceil(5 / 2)
    assert batches(4, 8) == [(True, 2), (False, 2)]
    assert batches(1, 3) == [(True, 1)]
    with pytest.raises(ValueError):
        batches(0, 2)
    r = play_pairing("static", "random", matches=3, duration=0.4, team_size=1, fields=1, seed=10)
    assert r.a_blue.tolist() == [True, True, False] and r.batch_seed.tolist() == [10, 11, 12]


def test_interval95_against_a_hand_computation():
    x = [1.0, 2.0, 3.0, 4.0]
    s = math.sqrt(((1.5**2 + 0.5**2) * 2) / 3)          # sample std, n - 1 = 3
    half = 3.182 * s / 2                                  # t(0.975, 3) s / sqrt(4)
    m, lo, hi = interval95(np.array(x))
    assert m == 2.5 and lo == pytest.approx(2.5 - half, abs=1e-12) and hi == pytest.approx(2.5 + half, abs=1e-12)
    assert interval95([3.0]) == (3.0, 3.0, 3.0)
    assert interval95([2.0, 2.0, 2.0]) == (2.0, 2.0, 2.0)
    with pytest.raises(ValueError):
        interval95([])
    assert t975(1) == 12.706 and t975(30) == 2.042
    assert t975(31) == pytest.approx(2.0395, abs=2e-4) and t975(10_000) == pytest.approx(1.96, abs=1e-3)
    with pytest.raises(ValueError):
        t975(0)


def test_throughput_returns_a_positive_rate_and_rejects_bad_arguments():
    calls = []
    rate = throughput(lambda: calls.append(1), seconds=0.02, warmup=3)
    assert rate > 0 and len(calls) > 3
    assert throughput(lambda: None, seconds=0.01, warmup=0) > 0
    for bad in (0, -1.0, float("nan"), float("inf"), "1", True):
        with pytest.raises(ValueError):
            throughput(lambda: None, seconds=bad)
    for bad in (-1, 1.5, None):
        with pytest.raises(ValueError):
            throughput(lambda: None, seconds=0.01, warmup=bad)
    with pytest.raises(TypeError):
        throughput(42, seconds=0.01)


def test_random_and_team_actions_are_valid_for_the_env():
    import soccer_env

    env = soccer_env.vector_env(num_fields=3, team_size=2, opponent="static")
    env.reset(seed=0)
    for act in (random_actions(env, 0), random_actions(env, 0, pool=4), team_actions(env, "chase")):
        a = act()
        assert a.shape == (3, 2, 6) and np.all(np.abs(a) <= 1.0)
        env.step(a)
    role = soccer_env.vector_env(num_fields=2, team_size=2, opponent="static", action_level="role")
    role.reset(seed=0)
    act = random_actions(role, 1)
    for _ in range(3):
        a = act()
        assert a.shape == (2, 2)
        assert np.take_along_axis(role.action_masks(), a[..., None], -1).all()  # only available roles
        role.step(a)


def test_play_match_team_seed_defaults_to_the_documented_seed():
    """The blue team is reset with ``team_seed`` (default ``seed + 1_000_003``): the random
    team's trajectory is the same with that seed given explicitly, and another one changes it."""
    def states(**kw) -> np.ndarray:
        seen = []
        play_match("random", "static", team_size=2, duration=1.0, seed=3, on_step=lambda env: seen.append(env.state()),
                   **kw)
        return np.stack(seen)

    default = states()
    assert np.array_equal(default, states(team_seed=3 + 1_000_003))
    assert not np.array_equal(default, states(team_seed=4))


def test_evaluation_module_imports_no_team_code():
    code = ("import sys, soccer_env\n"
            "before = set(sys.modules)\n"
            "import soccer_env.evaluation\n"
            "print(sorted(m for m in set(sys.modules) - before if m.split('.')[0] in "
            "('agents', 'training', 'benchmarks')))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout
    import soccer_env.evaluation

    src = open(soccer_env.evaluation.__file__).read()  # no deferred (in-function) imports either
    assert not re.findall(r"^\s*(?:from|import)\s+(?:agents|training|benchmarks)\b", src, re.M)


def test_teams_vs_raw_alternates_rounds():
    from soccer_env.evaluation import teams_vs_raw

    r = teams_vs_raw("chase", "chase", fields=2, team_size=2, seconds=0.3, warmup=2, rounds=2)
    assert r["team_steps_per_s"] > 0 and r["raw_steps_per_s"] > 0
    assert len(r["rounds"]) == 2 and all(x > 0 for x in r["rounds"])
    assert r["ratio"] == pytest.approx(r["team_steps_per_s"] / r["raw_steps_per_s"])
    with pytest.raises(ValueError, match="rounds"):
        teams_vs_raw("chase", "chase", fields=1, team_size=1, rounds=0)
