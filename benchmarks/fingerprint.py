"""Behaviour fingerprints: SHA-256 of whole trajectories, to show a refactor changed nothing.

    python -m benchmarks.fingerprint [--steps 3000] [--fields 24] [--only cambada_vs_chase] [--rules lenient]

Each case plays a fixed-seed run and hashes, after every control step, the global state
(`SoccerVectorEnv.state`, world frame), the score and the phase of every field, plus the
rewards the env returned. Two runs of the same code give the same digest; a change of
behaviour anywhere (physics, referee, a team's decisions) changes it. The digests depend
on the numpy / MuJoCo / numba builds and on the CPU (numpy picks SIMD code by its
instruction set: two machines with the same builds gave different digests), so compare
them on one machine, before and after.

Cases:

* ``cambada_vs_chase``: CAMBADA (blue) vs chase-ball (yellow), 5v5, through `play_match`.
* ``shipped_vs_chase``: the shipped learned role policy (on top of CAMBADA) vs chase, 5v5.
* ``role_level``: the vector env at the role level (role_auto, role_period 3, a CAMBADA
  option set), blue controlled by a seeded random role sequence, vs CAMBADA.
* ``single_role``: `SingleRobotEnv` at the role level (3v3, teammates CAMBADA), a seeded
  random role sequence for the learner, vs chase.
* ``both_role``: both teams controlled at the role level, uneven sides (2v3), role_auto,
  role_period 2, seeded random roles.
* ``single_chase_mates``: `SingleRobotEnv` at the role level with chase teammates (the
  learner alone is played by CAMBADA), vs CAMBADA.
* ``cambada_variants``: non-default CAMBADA teams against each other: a lossy, late radio
  with limited, noisy perception and pure implicit coordination (blue) against explicit
  coordination with the volley, guards and open set plays off and a lossy radio (yellow),
  3v3; the perception and the radios are the env's ``sensing`` and ``radio`` sections.
* ``observations``: the vector env's observations, state and rewards at the motion level
  (5v5 vs CAMBADA, seeded random actions, 30 s episodes with autoreset).
"""

from __future__ import annotations

import argparse
import hashlib
import json
from typing import Callable

import numpy as np

import soccer_env


RULES: dict = {}
"""Env options every case adds (``--rules PRESET`` sets ``{"rules": PRESET}``)."""


class _Hasher:
    def __init__(self) -> None:
        self.h = hashlib.sha256()

    def add(self, *arrays: np.ndarray) -> None:
        for a in arrays:
            self.h.update(np.ascontiguousarray(a).tobytes())

    def hexdigest(self) -> str:
        return self.h.hexdigest()[:16]


def _hash_env(h: _Hasher, env) -> None:
    ref = env.referee
    h.add(env.state().astype(np.float64), ref.score, ref.phase)


def match_case(blue: str, yellow: str, steps: int, fields: int, team_size: int = 5, seed: int = 0) -> str:
    """Digest of ``steps`` control steps of ``blue`` vs ``yellow`` on ``fields`` fields."""
    h = _Hasher()
    soccer_env.play_match(blue, yellow, team_size=team_size, duration=steps * 0.04, seed=seed, fields=fields,
                          nthread=1, on_step=lambda env: _hash_env(h, env), **RULES)
    return h.hexdigest()


def role_level_case(steps: int, fields: int, seed: int = 0) -> str:
    """Digest of the vector env at the role level under a seeded random role sequence."""
    env = soccer_env.vector_env(num_fields=fields, nthread=1, team_size=5, opponent="cambada",
                                action_level="role", role_auto=True, role_period=3,
                                cambada={"protect_volley": True}, duration=steps * 0.04, **RULES)
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    h = _Hasher()
    n = env.single_action_space.n
    for _ in range(steps // 3):
        _, rew, _, _, info = env.step(rng.integers(0, n, (fields, len(env.agents))))
        _hash_env(h, env)
        h.add(rew, info["action_mask"])
    return h.hexdigest()


def single_role_case(steps: int, seed: int = 0) -> str:
    """Digest of `SingleRobotEnv` at the role level under a seeded random role sequence."""
    env = soccer_env.SingleRobotEnv(team_size=3, opponent="chase", action_level="role", role_period=2,
                                    duration=steps * 0.04, **RULES)
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    h = _Hasher()
    for _ in range(steps // 2):
        obs, rew, term, trunc, info = env.step(int(rng.integers(0, env.action_space.n)))
        h.add(obs, np.array([rew]), info["action_mask"])
        _hash_env(h, env.vec)
        if term or trunc:
            env.reset()
    return h.hexdigest()


def both_role_case(steps: int, fields: int, seed: int = 0) -> str:
    """Digest of both teams at the role level (2v3, auto, period 2), seeded random roles."""
    env = soccer_env.vector_env(num_fields=fields, nthread=1, team_size=(2, 3), controlled="both",
                                action_level="role", role_auto=True, role_period=2, duration=steps * 0.04, **RULES)
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    h = _Hasher()
    for _ in range(steps // 2):
        _, rew, _, _, info = env.step(rng.integers(0, 9, (fields, len(env.agents))))
        _hash_env(h, env)
        h.add(rew, info["action_mask"])
    return h.hexdigest()


def single_chase_mates_case(steps: int, seed: int = 0) -> str:
    """Digest of `SingleRobotEnv` at the role level with chase teammates, vs CAMBADA."""
    env = soccer_env.SingleRobotEnv(team_size=3, teammates="chase", opponent="cambada", action_level="role",
                                    duration=steps * 0.04, **RULES)
    rng = np.random.default_rng(seed)
    env.reset(seed=seed)
    h = _Hasher()
    for _ in range(steps):
        obs, rew, term, trunc, info = env.step(int(rng.integers(0, env.action_space.n)))
        h.add(obs, np.array([rew]))
        _hash_env(h, env.vec)
        if term or trunc:
            env.reset()
    return h.hexdigest()


def observations_case(steps: int, fields: int, seed: int = 0) -> str:
    """Digest of the observations, state and rewards of the vector env at the motion level
    (5v5 vs CAMBADA, seeded uniform random actions, autoreset): the sections-off identity."""
    env = soccer_env.vector_env(num_fields=fields, nthread=1, team_size=5, opponent="cambada", duration=30.0, **RULES)
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    h = _Hasher()
    h.add(obs)
    for _ in range(steps):
        obs, rew, term, trunc, _ = env.step(rng.uniform(-1, 1, (fields, len(env.agents), 6)))
        h.add(obs, rew, term, trunc)
        _hash_env(h, env)
    return h.hexdigest()


def _cambada(options: dict):
    """A CambadaTeam with flat ``options`` (``strategy`` for the coordination strategy)."""
    from agents.cambada import CambadaParams, CambadaTeam

    return CambadaTeam(CambadaParams.from_dict(options))


def cambada_variants_case(steps: int, fields: int, seed: int = 0) -> str:
    """Digest of two non-default CAMBADA teams (see module doc), 3v3. Their perception and
    radios are the env's sections (the digest changed when they moved there from
    CAMBADA's own ``sensor=`` and ``radio_*`` options)."""
    blue = _cambada({"strategy": "implicit", "hysteresis": 0.5})
    yellow = _cambada({"strategy": "explicit", "volley": False, "guards": False, "open_setplays": False})
    sensing = {"blue": {"fov": 120.0, "range": 9.0, "noise_base": 0.05, "noise_per_m": 0.02, "occlusion": True}}
    radio = {"blue": {"quality": 0.6, "latency": 0.08}, "yellow": {"quality": 0.8}}
    h = _Hasher()
    soccer_env.play_match(blue, yellow, team_size=3, duration=steps * 0.04, seed=seed, fields=fields, nthread=1,
                          on_step=lambda env: _hash_env(h, env), sensing=sensing, radio=radio, **RULES)
    return h.hexdigest()


CASES: dict[str, Callable[[int, int], str]] = {
    "cambada_vs_chase": lambda steps, fields: match_case("cambada", "chase", steps, fields),
    "shipped_vs_chase": lambda steps, fields: match_case("shipped", "chase", steps, fields),
    "role_level": lambda steps, fields: role_level_case(steps, fields),
    "single_role": lambda steps, fields: single_role_case(steps),
    "both_role": lambda steps, fields: both_role_case(steps, fields),
    "single_chase_mates": lambda steps, fields: single_chase_mates_case(steps),
    "cambada_variants": lambda steps, fields: cambada_variants_case(steps, fields),
    "observations": lambda steps, fields: observations_case(steps, fields),
}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=3000)
    p.add_argument("--fields", type=int, default=24)
    p.add_argument("--only", action="append", choices=sorted(CASES))
    p.add_argument("--json", action="store_true")
    p.add_argument("--rules", choices=("msl", "lenient"), default=None,
                   help="play every case under this rules preset (default: the env's default rules)")
    a = p.parse_args(argv)
    RULES.clear()
    if a.rules:
        RULES["rules"] = a.rules
    out = {}
    for name in a.only or CASES:
        out[name] = CASES[name](a.steps, a.fields)
        if not a.json:
            print(f"{name:18s} {out[name]}", flush=True)
    if a.json:
        print(json.dumps({"steps": a.steps, "fields": a.fields, "digests": out}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
