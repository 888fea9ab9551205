import numpy as np
import pytest

from soccer_env.vector import SoccerVectorEnv


@pytest.fixture
def scripted():
    """A 2v2 field, both teams controlled, for scripted rule situations."""

    def make(**options):
        opts = dict(team_size=2, controlled="both", kickoff_team="blue") | options
        kickoff = opts.pop("kickoff_team")
        rules = opts.pop("rules", {})
        rules = ({"preset": rules} if isinstance(rules, str) else rules) | {"kickoff_team": kickoff, "start_noise": 0.0}
        env = SoccerVectorEnv(num_fields=1, autoreset=False, rules=rules, **opts)
        env.reset(seed=0)
        return env

    return make


def idle(env):
    """Zero actions for every controlled robot."""
    return np.zeros((env.num_fields, len(env.agents), 6))


def run(env, steps, actions=None):
    """Step ``steps`` times; returns the summed events (name -> (B, 2))."""
    total = {}
    for _ in range(steps):
        a = idle(env) if actions is None else actions(env)
        _, _, _, _, info = env.step(a)
        for k, v in info["events"].items():
            total[k] = total.get(k, 0) + v
    return total


def same(a, b) -> None:
    """``a`` and ``b`` are equal bit for bit: same shape, same dtype, same values (nan equal
    to nan for floats); the check of the compiled kernels against their numpy references."""
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape and a.dtype == b.dtype, (a.shape, b.shape, a.dtype, b.dtype)
    assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f")


def same_command(a, b) -> None:
    """Two CAMBADA `behaviours.Command`s equal bit for bit (`same` on each array)."""
    for name in ("vel", "kick", "lob", "dribble"):
        same(getattr(a, name), getattr(b, name))


def assert_stays_in_half_at_kickoff(make) -> None:
    """A team kept in its own half at both kickoffs: ``make(kickoff_team)`` gives (env, team)
    with the team playing blue (robots 0-4) against a static opponent. No blue robot's
    centre crosses x = 0 while a kickoff is not in play, no ``kickoff_position`` offence, and
    our own kickoff is taken."""
    from soccer_env.referee import KICKOFF

    for kicking in ("blue", "yellow"):
        env, team = make(kicking)
        xs = []
        for _ in range(200):
            if env.referee.phase[0] == KICKOFF:
                xs.append(env.physics.robot_pose()[0, :5, 0].max())
            _, _, _, _, info = env.step(team.act(env.team_view(0)))
            assert info["events"]["kickoff_position"][0, 0] == 0
            if kicking == "yellow" and env.referee.phase[0] == KICKOFF and len(xs) > 60:
                break  # the static opponent never kicks: enough waiting
        assert xs and max(xs) < 0.0
        if kicking == "blue":
            assert env.referee.phase[0] != KICKOFF  # our kickoff was taken, from our half


def random_set_piece_view(B: int, n: int, m: int, rng, rules, phases, field):
    """Random inputs for a stand-in `Cycle` of the CAMBADA kernel tests: balls (B, 2) m (an
    eighth at the centre for kickoffs, an eighth deep in our half), robots near them, the
    phase of each field drawn from ``phases``, the restart side (-1 theirs, 0 none, 1 ours)
    and a stand-in TeamView of those (``field``, ``rules``, 0.04 s). Returns ball, pos,
    opps, phase, ours, setpiece (phase is not PLAY), view."""
    import types

    from soccer_env.referee import PLAY

    ball = rng.uniform(-10, 10, (B, 2))
    ball[: B // 8] = 0.0  # kickoffs at the centre
    ball[B // 8: B // 4] = [-9.0, 5.0]  # deep in our half
    pos = ball[:, None, :] + rng.uniform(-1.5, 1.5, (B, n, 2)) * rng.choice([0.3, 1.0, 3.0], (B, n, 1))
    opps = ball[:, None, :] + rng.uniform(-4, 4, (B, m, 2))
    phase = rng.choice(phases, B)
    ours = rng.choice([-1, 0, 1], B)
    yaw = rng.uniform(-4, 4, (B, n))
    vel = rng.uniform(-1, 1, (B, n, 3)) * rng.choice([0.1, 1.0], (B, n, 1))
    view = types.SimpleNamespace(pos=pos, yaw=yaw, vel=vel, field=field, phase=phase, restart_ours=ours, dt=0.04,
                                 rules=rules, num_fields=B, n=n, m=m)
    return ball, pos, opps, phase, ours, phase != PLAY, view
