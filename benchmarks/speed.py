"""Speed of the env against raw MuJoCo on the very same model, measured in one run.

    python -m benchmarks.speed [--fields 256] [--threads 2] [--seconds 3] [--json]

Rows (5v5, random motion actions for all ten robots: the blue team from the caller,
the yellow team by the built-in random TeamPolicy):

* ``parallel``: `SoccerParallelEnv.step` (one field, one MjData) in env-steps/s, against
  ``mj_step(model, data, nstep=substeps)`` with random controls written each step.
* ``vector``: `SoccerVectorEnv.step` with B fields on T threads, in field-steps/s, against
  ``mujoco.batch.Batch(model, B, T).step(nstep=substeps)`` with random controls.

The ratio env / raw is the figure of merit (targets: >= 0.5 and >= 0.7). Rates are
`soccer_env.evaluation.throughput` (calls/s after a warm-up).
"""

from __future__ import annotations

import argparse
import json

import mujoco
import numpy as np

import soccer_env
from soccer_env.evaluation import env_throughput, random_actions, throughput


def bench_parallel(seconds: float, team_size: int = 5) -> dict:
    env = soccer_env.parallel_env(team_size=team_size, controlled="blue", opponent="random")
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

    env_rate = throughput(env_step, seconds, warmup=20)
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

    raw_rate = throughput(raw_step, seconds, warmup=20)
    return {"name": "parallel (B=1)", "env_steps_per_s": env_rate, "raw_steps_per_s": raw_rate,
            "ratio": env_rate / raw_rate, "target": 0.5}


def bench_vector(seconds: float, fields: int, threads: int, team_size: int = 5) -> dict:
    from mujoco import batch as mjbatch

    env = soccer_env.vector_env(num_fields=fields, nthread=threads, team_size=team_size, controlled="blue",
                                opponent="random")
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    env_rate = env_throughput(env, random_actions(env, rng, pool=17), seconds, warmup=3)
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

    raw_rate = throughput(raw_step, seconds, warmup=3) * fields
    return {"name": f"vector (B={fields}, {threads} threads)", "env_steps_per_s": env_rate,
            "raw_steps_per_s": raw_rate, "ratio": env_rate / raw_rate, "target": 0.7}


def run(seconds: float = 3.0, fields: int = 256, threads: int = 2, team_size: int = 5) -> dict:
    """Both rows: ``{"team_size", "rows": [parallel, vector]}``."""
    return {"team_size": team_size, "rows": [bench_parallel(seconds, team_size),
                                             bench_vector(seconds, fields, threads, team_size)]}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--fields", type=int, default=256)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--seconds", type=float, default=3.0, help="measuring time per row and side")
    parser.add_argument("--team-size", type=int, default=5)
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.add_argument("--check", action="store_true", help="exit with status 1 if a ratio misses its target")
    args = parser.parse_args(argv)
    rows = run(args.seconds, args.fields, args.threads, args.team_size)["rows"]
    failed = args.check and any(r["ratio"] < r["target"] for r in rows)
    if args.json:
        print(json.dumps({"team_size": args.team_size, "rows": rows}, indent=2))
        return int(failed)
    from rich.console import Console
    from rich.table import Table

    table = Table(title=f"soccer_env speed, {args.team_size}v{args.team_size}, random motion actions")
    for col in ("benchmark", "env steps/s", "raw MuJoCo steps/s", "env / raw", "target"):
        table.add_column(col, justify="right")
    for r in rows:
        ok = "[green]" if r["ratio"] >= r["target"] else "[red]"
        table.add_row(r["name"], f"{r['env_steps_per_s']:,.0f}", f"{r['raw_steps_per_s']:,.0f}",
                      f"{ok}{r['ratio']:.2f}", f">= {r['target']}")
    Console().print(table)
    return int(failed)


if __name__ == "__main__":
    raise SystemExit(main())
