"""PPO with RLlib (new API stack) on the PettingZoo env, on one machine or a Ray cluster.

    python -m training.rllib_ppo --out runs/rllib_approach                  # local Ray, 2 env runners
    python -m training.rllib_ppo --total-steps 200000 --env-runners 2 --num-envs-per-runner 2
    python -m training.rllib_ppo --ray auto --env-runners 16 --out runs/cluster   # join a running cluster

One shared policy (module ``"shared"``) is mapped to every controlled robot; the env is
``soccer_env.parallel_env(...)`` wrapped in RLlib's ``ParallelPettingZooEnv``, stepped by
``--env-runners`` Ray actors with ``--num-envs-per-runner`` fields each (0 runners: sample in
the driver). The learner runs in the driver (``num_learners=0``).

The default task is the one of ``training/configs/motion_approach.yaml`` at 2v2: the motion
level, two blue robots against a static yellow team, 20 s episodes (500 env steps), reward =
goal + approach (metres of distance to the ball closed), so the curve is directly comparable
with ``soccer-env train --config motion_approach --team-size 2`` (``training/compare_rllib_sb3.py``
plots both). The PPO hyperparameters mirror that config (lr 3e-4, 4,096 robot-steps per
iteration, minibatches of 1,024, 5 epochs, 64x64 tanh MLPs, separate value net, entropy 0.01).

Steps: an *env step* advances one field (one sub-env of an env runner) by one control
cycle (RLlib's ``num_env_steps_sampled``); a *robot step* is one decision of one controlled
robot (= SB3 timesteps): robot steps = env steps x controlled robots.

Output (``--out DIR``):

* ``curve.csv``: one row per training iteration: ``iteration``, ``env_steps``, ``robot_steps``
  (lifetime, sampled), ``ep_return_mean`` (mean episode return *per robot*, RLlib's window of
  the last 100 episodes, the same quantity as SB3's ``ep_rew_mean`` in ``train.csv``),
  ``reward_per_robot_step`` (that return / the mean episode length), ``episodes`` (lifetime),
  ``wall_s`` (since the algorithm was built);
* ``summary.json``: the options, totals, ``env_steps_per_s`` and ``robot_steps_per_s``
  (overall: sampling and learning, since the algorithm was built), ``steady_*_per_s`` (the
  same without the first iteration: actor start-up), and the first and last curve values.

Ray is imported lazily (the main test suite has no ray).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import pathlib
import time
from typing import Any

ENV_NAME = "soccer_rllib"
POLICY = "shared"

DEFAULT_ENV: dict[str, Any] = {
    "team_size": 2,
    "opponent": "static",
    "action_level": "motion",
    "duration": 20.0,
    "reward": {"goal": 1.0, "approach": 1.0},
}
"""The env of the default task (`soccer_env.parallel_env` options), as motion_approach.yaml at 2v2."""


def make_env(env_config: dict[str, Any]) -> Any:
    """RLlib env creator: `soccer_env.parallel_env(**env_config)` in ``ParallelPettingZooEnv``.

    Runs in every env runner process, where it also pins torch to one thread (small MLPs are
    fastest so and MuJoCo keeps the cores, see docs/training.md)."""
    import torch
    from ray.rllib.env.wrappers.pettingzoo_env import ParallelPettingZooEnv

    import soccer_env

    torch.set_num_threads(1)
    return ParallelPettingZooEnv(soccer_env.parallel_env(**dict(env_config)))


def map_to_shared(agent_id: Any, episode: Any = None, **kwargs: Any) -> str:
    """Policy mapping: every controlled robot uses the one shared module."""
    return POLICY


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(prog="python -m training.rllib_ppo", description=__doc__.split("\n")[0])
    p.add_argument("--out", default="runs/rllib_ppo", help="output directory (curve.csv, summary.json)")
    p.add_argument("--ray", default=None, metavar="ADDRESS",
                   help="join a Ray cluster (an address such as 'auto' or 'ray://head:10001'); default: a local Ray")
    p.add_argument("--env-runners", type=int, default=2, help="env runner actors (0: sample in the driver)")
    p.add_argument("--num-envs-per-runner", type=int, default=8, help="fields stepped by each env runner")
    p.add_argument("--num-cpus", type=int, default=None,
                   help="CPUs of the local Ray (default: max(cores, env runners)); ignored with --ray")
    stop = p.add_argument_group("stop (whichever comes first; neither: 10 iterations)")
    stop.add_argument("--iterations", type=int, default=None, help="training iterations")
    stop.add_argument("--total-steps", type=int, default=None, help="robot steps (SB3 timesteps) to sample")
    task = p.add_argument_group("task")
    task.add_argument("--team-size", type=int, default=DEFAULT_ENV["team_size"])
    task.add_argument("--opponent", default=DEFAULT_ENV["opponent"])
    task.add_argument("--duration", type=float, default=DEFAULT_ENV["duration"], help="s per episode")
    task.add_argument("--approach", type=float, default=1.0, help="weight of the approach reward term")
    task.add_argument("--ball-progress", type=float, default=0.0, help="weight of the ball_progress reward term")
    task.add_argument("--env-json", default=None, help="further parallel_env options as a JSON object")
    ppo = p.add_argument_group("PPO")
    ppo.add_argument("--batch-robot-steps", type=int, default=4096,
                     help="robot steps per iteration (train batch = this / controlled robots env steps)")
    ppo.add_argument("--minibatch-size", type=int, default=1024)
    ppo.add_argument("--num-epochs", type=int, default=5)
    ppo.add_argument("--lr", type=float, default=3e-4)
    ppo.add_argument("--gamma", type=float, default=0.99)
    ppo.add_argument("--lambda", dest="lambda_", type=float, default=0.95)
    ppo.add_argument("--clip", type=float, default=0.2)
    ppo.add_argument("--entropy", type=float, default=0.01)
    ppo.add_argument("--vf-coef", type=float, default=0.5)
    ppo.add_argument("--grad-clip", type=float, default=0.5)
    ppo.add_argument("--hidden", type=int, nargs="+", default=[64, 64], help="hidden layer widths")
    ppo.add_argument("--seed", type=int, default=0)
    return p.parse_args(argv)


def env_config(args: argparse.Namespace) -> dict[str, Any]:
    cfg = dict(DEFAULT_ENV, team_size=args.team_size, opponent=args.opponent, duration=args.duration,
               reward={"goal": 1.0, "approach": args.approach, "ball_progress": args.ball_progress})
    if args.env_json:
        cfg.update(json.loads(args.env_json))
    return cfg


def controlled_robots(cfg: dict[str, Any]) -> int:
    """Controlled robots per field of the env `cfg` (its PettingZoo agents)."""
    import soccer_env

    env = soccer_env.parallel_env(**cfg)
    try:
        return len(env.possible_agents)
    finally:
        env.close()


def build_config(args: argparse.Namespace, cfg: dict[str, Any], robots: int) -> Any:
    """The `PPOConfig` (new API stack, one shared module for every robot)."""
    from ray.rllib.algorithms.ppo import PPOConfig

    batch_env_steps = max(1, args.batch_robot_steps // robots)
    samplers = max(1, args.env_runners) * args.num_envs_per_runner
    return (
        PPOConfig()
        .environment(ENV_NAME, env_config=cfg)
        .multi_agent(policies={POLICY}, policy_mapping_fn=map_to_shared)
        .env_runners(num_env_runners=args.env_runners, num_envs_per_env_runner=args.num_envs_per_runner,
                     rollout_fragment_length=max(1, math.ceil(batch_env_steps / samplers)),
                     num_cpus_per_env_runner=1)
        .learners(num_learners=0)
        .training(train_batch_size_per_learner=batch_env_steps, minibatch_size=args.minibatch_size,
                  num_epochs=args.num_epochs, lr=args.lr, gamma=args.gamma, lambda_=args.lambda_,
                  clip_param=args.clip, entropy_coeff=args.entropy, vf_loss_coeff=args.vf_coef,
                  grad_clip=args.grad_clip, grad_clip_by="global_norm")
        .rl_module(model_config={"fcnet_hiddens": list(args.hidden), "fcnet_activation": "tanh",
                                 "vf_share_layers": False})
        .debugging(seed=args.seed)
    )


def _get(d: dict, *keys: str, default: Any = None) -> Any:
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return default
        d = d[k]
    return d


def curve_row(result: dict[str, Any], iteration: int, wall: float, robots: int) -> dict[str, Any]:
    """One ``curve.csv`` row from an `Algorithm.train` result."""
    runners = result.get("env_runners", {})
    env_steps = result.get("num_env_steps_sampled_lifetime", _get(runners, "num_env_steps_sampled_lifetime", default=0))
    robot_steps = result.get("num_agent_steps_sampled_lifetime",
                             _get(runners, "num_agent_steps_sampled_lifetime", default=None))
    if isinstance(robot_steps, dict):  # per agent
        robot_steps = sum(robot_steps.values())
    if robot_steps is None:
        robot_steps = env_steps * robots
    per_agent = runners.get("agent_episode_returns_mean") or {}
    vals = [float(v) for v in per_agent.values() if v is not None]
    if vals:
        ret = sum(vals) / len(vals)
    else:  # the whole episode's return (sum over robots)
        ret = float(runners.get("episode_return_mean", float("nan"))) / robots
    length = float(runners.get("episode_len_mean", float("nan")))
    return {"iteration": iteration, "env_steps": int(env_steps), "robot_steps": int(robot_steps),
            "ep_return_mean": round(ret, 5),
            "reward_per_robot_step": round(ret / length, 7) if length and length == length else float("nan"),
            "episodes": int(runners.get("num_episodes_lifetime", 0) or 0), "wall_s": round(wall, 2)}


def _finite(x: Any) -> bool:
    return isinstance(x, (int, float)) and math.isfinite(x)


def main(argv: list[str] | None = None) -> dict[str, Any]:
    """Train; write ``curve.csv`` and ``summary.json`` in ``--out``; return the summary."""
    args = parse_args(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.iterations is None and args.total_steps is None:
        args.iterations = 10
    cfg = env_config(args)
    robots = controlled_robots(cfg)

    import ray
    import torch
    from ray.tune.registry import register_env

    torch.set_num_threads(1)
    started_ray = False
    if not ray.is_initialized():
        if args.ray:
            ray.init(address=args.ray)
        else:
            cpus = args.num_cpus or max(os.cpu_count() or 1, args.env_runners)
            ray.init(num_cpus=cpus, include_dashboard=False, log_to_driver=False)
        started_ray = True
    register_env(ENV_NAME, make_env)

    algo = build_config(args, cfg, robots).build_algo()
    rows: list[dict[str, Any]] = []
    t0 = time.perf_counter()
    try:
        with (out / "curve.csv").open("w", newline="") as f:
            writer = None
            it = 0
            while True:
                it += 1
                result = algo.train()
                row = curve_row(result, it, time.perf_counter() - t0, robots)
                rows.append(row)
                if writer is None:
                    writer = csv.DictWriter(f, fieldnames=list(row))
                    writer.writeheader()
                writer.writerow(row)
                f.flush()
                print(f"iter {it:4d}  env steps {row['env_steps']:8d}  robot steps {row['robot_steps']:8d}  "
                      f"return/robot {row['ep_return_mean']:+.3f}  {row['wall_s']:7.1f} s", flush=True)
                if args.iterations is not None and it >= args.iterations:
                    break
                if args.total_steps is not None and row["robot_steps"] >= args.total_steps:
                    break
    finally:
        algo.stop()
        if started_ray:
            ray.shutdown()
    wall = rows[-1]["wall_s"] if rows else float("nan")
    last = rows[-1]
    finite = [r for r in rows if _finite(r["ep_return_mean"])]
    summary: dict[str, Any] = {
        "framework": "rllib", "algo": "PPO (new API stack)", "policy": "one shared module for every robot",
        "env": cfg, "controlled_robots": robots, "env_runners": args.env_runners,
        "num_envs_per_runner": args.num_envs_per_runner, "ray": args.ray or "local",
        "iterations": len(rows), "env_steps": last["env_steps"], "robot_steps": last["robot_steps"],
        "wall_s": wall,
        "env_steps_per_s": round(last["env_steps"] / wall, 1) if wall else float("nan"),
        "robot_steps_per_s": round(last["robot_steps"] / wall, 1) if wall else float("nan"),
        "first_ep_return_mean": finite[0]["ep_return_mean"] if finite else None,
        "last_ep_return_mean": finite[-1]["ep_return_mean"] if finite else None,
        "ppo": {k: v for k, v in vars(args).items() if k in (
            "batch_robot_steps", "minibatch_size", "num_epochs", "lr", "gamma", "lambda_", "clip", "entropy",
            "vf_coef", "grad_clip", "hidden", "seed")},
    }
    if len(rows) > 1:  # without the first iteration (actor start-up, first forward passes)
        dt = rows[-1]["wall_s"] - rows[0]["wall_s"]
        summary["steady_env_steps_per_s"] = round((rows[-1]["env_steps"] - rows[0]["env_steps"]) / dt, 1)
        summary["steady_robot_steps_per_s"] = round((rows[-1]["robot_steps"] - rows[0]["robot_steps"]) / dt, 1)
    summary = {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in summary.items()}
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    return summary


if __name__ == "__main__":
    main()
