"""Speed of the env against raw MuJoCo on the very same model, measured in one run.

    python -m benchmarks.speed [--fields 256] [--threads 2] [--seconds 3] [--only ROW] [--json]

Rows (5v5, random motion actions for all ten robots: the blue team from the caller,
the yellow team by the built-in random TeamPolicy):

* ``parallel``: `SoccerParallelEnv.step` (one field, one MjData) in env-steps/s, against
  ``mj_step(model, data, nstep=substeps)`` with random controls written each step.
* ``vector``: `SoccerVectorEnv.step` with B fields on T threads, in field-steps/s, against
  ``mujoco.batch.Batch(model, B, T).step(nstep=substeps)`` with random controls.

* ``cambada opponent``: `SoccerParallelEnv.step` (B = 1) with the CAMBADA team as the
  opponent against the same env with the random opponent, in rounds alternating between
  the two (median of the rounds): CAMBADA's fixed per-call cost (target >= 0.5).
* ``cambada vs cambada``: `SoccerVectorEnv.step` with CAMBADA on both sides on B fields
  against the raw env of the same size (random motion actions, a static opponent), in
  alternating rounds (`soccer_env.evaluation.teams_vs_raw`; target >= 0.8).
* ``sensing``: `SoccerVectorEnv.step` under the partial-observability sections
  (`SENSING_OPTIONS`: field of view 180 deg with occlusion, radio quality 0.5; both teams)
  against the same env without them, at B fields and at B = 1, in rounds alternating
  between the two (median of the rounds), so both sides see the same machine load.

The ratio env / reference is the figure of merit (targets: >= 0.5, >= 0.7, and >= 0.75
for the sections at B = 64). Rates are `soccer_env.evaluation.throughput` (calls/s after
a warm-up). Every row measures its two sides in rounds alternating between them (3 by
default, ``--seconds`` in all per side) and takes the median of each side's rounds, so
both sides see the same machine load.
"""

from __future__ import annotations

import argparse
import json

import mujoco
import numpy as np

import soccer_env
from soccer_env.evaluation import env_throughput, random_actions, throughput


def _parallel_stepper(team_size: int, opponent: str):
    """A `SoccerParallelEnv` (B = 1) vs ``opponent`` and a function stepping it once with
    random motion actions (reset when the episode ends)."""
    env = soccer_env.parallel_env(team_size=team_size, controlled="blue", opponent=opponent)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    pool = rng.uniform(-1, 1, (997, len(env.possible_agents), 6))
    agents = env.possible_agents
    i = [0]

    def env_step() -> None:
        if not env.agents:
            env.reset()
        a = pool[i[0] % len(pool)]
        i[0] += 1
        env.step({name: a[k] for k, name in enumerate(agents)})

    return env, env_step


def _alternating(steppers: dict, seconds: float, warmup: int, rounds: int) -> dict[str, float]:
    """Calls/s of each stepper (name -> function), measured in ``rounds`` rounds alternating
    between them (``seconds`` in all per stepper): the median of each one's rounds, so that
    all see the same machine load."""
    rates: dict[str, list[float]] = {name: [] for name in steppers}
    for _ in range(rounds):
        for name, step in steppers.items():
            rates[name].append(throughput(step, seconds / rounds, warmup=warmup))
    return {name: float(np.median(r)) for name, r in rates.items()}


def bench_parallel(seconds: float, team_size: int = 5, rounds: int = 3) -> dict:
    env, env_step = _parallel_stepper(team_size, "random")
    rng = np.random.default_rng(0)
    phys = env.vec.physics
    model = phys.model
    data = mujoco.MjData(model)
    data.qpos[:] = phys.qpos[0]
    ctrl = rng.uniform(-3, 3, (997, model.nu))
    j = [0]

    def raw_step() -> None:
        data.ctrl[:] = ctrl[j[0] % len(ctrl)]
        j[0] += 1
        mujoco.mj_step(model, data, nstep=phys.substeps)

    r = _alternating({"env": env_step, "raw": raw_step}, seconds, 20, rounds)
    return {"name": "parallel (B=1)", "env_steps_per_s": r["env"], "raw_steps_per_s": r["raw"],
            "ratio": r["env"] / r["raw"], "target": 0.5}


def bench_vector(seconds: float, fields: int, threads: int, team_size: int = 5, rounds: int = 3) -> dict:
    from mujoco import batch as mjbatch

    env = soccer_env.vector_env(num_fields=fields, nthread=threads, team_size=team_size, controlled="blue",
                                opponent="random")
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    acts = random_actions(env, rng, pool=17)
    phys = env.physics
    raw = mjbatch.Batch(phys.model, fields, threads)
    raw.bind("qpos")[:] = phys.qpos
    ctrl_view = raw.bind("ctrl")
    ctrl = rng.uniform(-3, 3, (17, fields, phys.model.nu))
    j = [0]

    def raw_step() -> None:
        ctrl_view[:] = ctrl[j[0] % len(ctrl)]
        j[0] += 1
        raw.step(nstep=phys.substeps)

    r = _alternating({"env": lambda: env.step(acts()), "raw": raw_step}, seconds, 3, rounds)
    return {"name": f"vector (B={fields}, {threads} threads)", "env_steps_per_s": r["env"] * fields,
            "raw_steps_per_s": r["raw"] * fields, "ratio": r["env"] / r["raw"], "target": 0.7}


def bench_cambada_opponent(seconds: float, team_size: int = 5, rounds: int = 3) -> dict:
    """Env-steps/s of `SoccerParallelEnv` vs CAMBADA against vs the random opponent (module doc)."""
    r = _alternating({name: _parallel_stepper(team_size, name)[1] for name in ("random", "cambada")}, seconds, 20,
                     rounds)
    return {"name": "parallel (B=1), CAMBADA opponent vs random", "env_steps_per_s": r["cambada"],
            "raw_steps_per_s": r["random"], "ratio": r["cambada"] / r["random"], "target": 0.5}


def bench_cambada_vs_cambada(seconds: float, fields: int, threads: int, team_size: int = 5,
                             rounds: int = 3) -> dict:
    """Field-steps/s of CAMBADA vs CAMBADA on ``fields`` fields against the raw env (module doc)."""
    from agents.cambada import CambadaTeam
    from soccer_env.evaluation import teams_vs_raw

    r = teams_vs_raw(CambadaTeam(), CambadaTeam(), fields=fields, team_size=team_size, nthread=threads,
                     seconds=seconds, warmup=3, rounds=rounds)
    return {"name": f"CAMBADA vs CAMBADA (B={fields}), vs raw", "env_steps_per_s": r["team_steps_per_s"],
            "raw_steps_per_s": r["raw_steps_per_s"], "ratio": r["ratio"], "target": 0.8}


SENSING_OPTIONS = {"sensing": {"fov": 180.0, "occlusion": True}, "radio": {"quality": 0.5}}
"""The sections of the ``sensing`` rows (docs/sensing.md)."""


def bench_sensing(seconds: float, fields: int, threads: int, team_size: int = 5, rounds: int = 3,
                  target: float = 0.75) -> dict:
    """Field-steps/s with `SENSING_OPTIONS` against the same env without them (module doc)."""
    envs = {name: soccer_env.vector_env(num_fields=fields, nthread=threads, team_size=team_size, opponent="random",
                                        **opts) for name, opts in (("off", {}), ("on", SENSING_OPTIONS))}
    acts = {}
    for name, env in envs.items():
        env.reset(seed=0)
        acts[name] = random_actions(env, 0, pool=17)
    r = _alternating({name: (lambda e=env, a=acts[name]: e.step(a())) for name, env in envs.items()}, seconds, 3,
                     rounds)
    on, off = r["on"] * fields, r["off"] * fields
    return {"name": f"sensing + radio (B={fields}), vs without", "env_steps_per_s": on, "raw_steps_per_s": off,
            "ratio": on / off, "target": target}


def run(seconds: float = 3.0, fields: int = 256, threads: int = 2, team_size: int = 5,
        sensing_fields: int = 64, only: list[str] | None = None) -> dict:
    """All rows (or those named in ``only``, of `ROWS`): ``{"team_size", "rows": [parallel,
    vector, cambada opponent, cambada vs cambada, sensing B, sensing 1]}``."""
    rows = {"parallel": lambda: bench_parallel(seconds, team_size),
            "vector": lambda: bench_vector(seconds, fields, threads, team_size),
            "cambada_opponent": lambda: bench_cambada_opponent(seconds, team_size),
            "cambada_vs_cambada": lambda: bench_cambada_vs_cambada(seconds, sensing_fields, threads, team_size),
            "sensing": lambda: bench_sensing(seconds, sensing_fields, threads, team_size),
            "sensing_1": lambda: bench_sensing(seconds, 1, threads, team_size, target=0.5)}
    return {"team_size": team_size, "rows": [make() for name, make in rows.items() if not only or name in only]}


ROWS = ("parallel", "vector", "cambada_opponent", "cambada_vs_cambada", "sensing", "sensing_1")
"""The row names ``--only`` takes."""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--fields", type=int, default=256)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--seconds", type=float, default=3.0, help="measuring time per row and side")
    parser.add_argument("--team-size", type=int, default=5)
    parser.add_argument("--sensing-fields", type=int, default=64,
                        help="fields of the sensing and CAMBADA vs CAMBADA rows")
    parser.add_argument("--only", action="append", choices=ROWS, help="run only these rows")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.add_argument("--check", action="store_true", help="exit with status 1 if a ratio misses its target")
    args = parser.parse_args(argv)
    rows = run(args.seconds, args.fields, args.threads, args.team_size, args.sensing_fields, args.only)["rows"]
    failed = args.check and any(r["ratio"] < r["target"] for r in rows)
    if args.json:
        print(json.dumps({"team_size": args.team_size, "rows": rows}, indent=2))
        return int(failed)
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"soccer_env speed, {args.team_size}v{args.team_size}, random motion actions")
    for col in ("benchmark", "env steps/s", "reference steps/s", "env / reference", "target"):
        table.add_column(col, justify="right")
    for r in rows:
        ok = "[green]" if r["ratio"] >= r["target"] else "[red]"
        table.add_row(r["name"], f"{r['env_steps_per_s']:,.0f}", f"{r['raw_steps_per_s']:,.0f}",
                      f"{ok}{r['ratio']:.2f}", f">= {r['target']}")
    Console().print(table)
    return int(failed)


if __name__ == "__main__":
    raise SystemExit(main())
