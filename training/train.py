"""Train a team policy with PPO / MaskablePPO on `SoccerSB3VecEnv`: ``soccer-env train``.

    soccer-env train                                   # training/configs/role_5v5_vs_chase.yaml
    soccer-env train --config motion_smoke --total-steps 2000 --name smoke
    soccer-env train --config role_vs_chase --opponent self --seed 3 --env duration=60
    soccer-env train --resume runs/role_vs_chase__0__20250101-120000   # continue a killed run
    soccer-env train --config motion_smoke --seeds 0 1 2 [--ray [ADDRESS]]   # one run per seed (docs/cluster.md)

(or ``python -m training.train ...``). Precedence: `TrainConfig` defaults < the YAML file
(``--config``: a path, or a name in ``training/configs/``; default ``role_5v5_vs_chase``) <
command-line flags (one per `TrainConfig` field, ``--n-steps 64``; ``--env KEY=VALUE``
sets one `EnvConfig` option of the training env, dotted keys for sections:
``--env reward.ball_progress=0.1``; values are parsed as YAML). Partial observability:
``--env sensing.fov=120 --env radio.quality=0.5`` (both teams) or ``--env sensing.blue.fov=120``
(the learner only; it is blue in training); evaluation matches play each side under its
training sections (`side_options`) and the checkpoint records them (docs/training.md).

One shared policy drives every controlled robot (blue) on every field (parameter sharing,
see `training.vec_env`). Steps below are SB3 timesteps: one per controlled robot per env
step (an env step lasts ``role_period`` control cycles at the role level).

Opponents: any team name (``chase``, ``cambada``, ``random``, ``static``,
``learned:path.zip``) or ``self``: a pool of the policy's own past checkpoints (the
``pool_size`` most recent, the untrained policy first), one drawn uniformly at the start of
every rollout, playing with sampled actions (``opponent_deterministic``).

Output, ``runs/<name>/`` (``<name>`` defaults to ``<config>__<seed>__<date-time>``):

* ``config.yaml``: the resolved `TrainConfig`;
* ``checkpoints/step_<n>.zip`` (+ sidecar ``.json``, `agents.learned.save_policy`) every
  ``checkpoint_every`` steps, and ``checkpoints/state.json``: the training state (step
  count, latest checkpoint, self-play pool, RNG states, next evaluation); every file is
  written to a temporary file and `os.replace`-d, and ``state.json`` last, so a run killed
  at any moment resumes (``--resume``) from its last complete checkpoint: the step count,
  optimiser, torch RNG and pool continue; the matches restart (seeded by seed + step);
  rows of ``train.csv`` / ``eval.csv`` past the checkpoint are dropped;
* ``eval.csv`` (and ``eval/*`` in tensorboard): every ``eval_every`` steps (and at step 0 and
  the end) ``eval_matches`` matches of ``eval_duration`` s against ``eval_opponent``
  (default: the training opponent; for ``self`` the oldest pool member) via `play_match` with
  `LearnedTeam` (deterministic), half as blue, half as yellow, same seeds every time:
  wins, draws, losses, win rate, mean goal difference (the learner's view);
* ``reference.json``: ``eval_reference`` (default CAMBADA's own coordination) in the same
  evaluation matches, once at the start: the yardstick drawn in ``curves.png``;
* ``train.csv``: per rollout, mean episode reward and length (last 100 episodes, SB3's
  ``ep_info_buffer``), collection speed and overall speed;
* ``tb/`` (or ``--logdir``): tensorboard logs (SB3's ``rollout/``, ``train/``, ``time/``,
  plus ``eval/`` and ``speed/``);
* ``model.zip`` + ``model.json``: the final policy (``learned:runs/<name>/model.zip``);
* ``curves.png``: episode reward and evaluation win rate vs steps; ``summary.json``:
  final figures, including ``raw_robot_steps_per_s`` and ``raw_robot_steps_per_s_end``
  (the same vector env stepped with random valid actions for ``raw_bench_seconds`` before
  and after training; the machine's load may differ between them) next to
  ``collect_robot_steps_per_s`` (PPO's rollout collection) and ``overall_robot_steps_per_s``
  (including updates and evaluations).
"""

from __future__ import annotations

import argparse
import base64
import csv
import dataclasses
import datetime
import json
import pathlib
import re
import sys
import time
import typing
from typing import Any

import numpy as np

CONFIG_DIR = pathlib.Path(__file__).parent / "configs"
DEFAULT_CONFIG = "role_5v5_vs_chase"
TOP_LEVEL_ENV = ("team_size", "controlled", "opponent", "action_level", "role_period")
"""`EnvConfig` options `TrainConfig` sets itself (not allowed in ``env``)."""
EVAL_ENV = ("field", "robot", "ball", "control_period", "physics_step", "physics", "rules")
"""Training env options that evaluation matches use too (not reward, duration, end_on_goal)."""
CHOICES = {"algo": ("ppo", "maskable_ppo"), "action_level": ("role", "motion")}
RESUMABLE = ("total_steps", "eval_every", "eval_matches", "eval_duration", "checkpoint_every", "progress",
             "raw_bench_seconds")
"""Fields a ``--resume`` may change on the command line (the rest is the run's config)."""


class ConfigError(ValueError):
    """A bad training configuration (file, flag or resume override)."""


@dataclasses.dataclass
class TrainConfig:
    """One training run. Steps are SB3 timesteps (one per controlled robot per env step)."""

    name: str | None = None
    """Run name, the directory under ``runs_dir`` (None: ``<config>__<seed>__<date-time>``)."""
    algo: str | None = None
    """"ppo" or "maskable_ppo" (None: maskable_ppo at the role level, ppo at the motion level)."""
    action_level: str = "role"
    """"role" (the policy picks CAMBADA roles) or "motion" (velocities, kick, dribbler)."""
    team_size: int = 3
    """Robots per side (1-5)."""
    opponent: str = "chase"
    """Training opponent: a team name ("chase", "cambada", "random", "static",
    "learned:path.zip"), "self" (pool of the policy's past checkpoints) or "league:a+b+..."
    (a league: the teams a, b, ... and the self-play pool, each on its own block of fields)."""
    seed: int = 0
    """Seed of the policy initialisation, the matches and the self-play draws."""
    total_steps: int = 4_000_000
    """SB3 timesteps to train (rounded up to whole rollouts)."""
    num_fields: int = 32
    """Fields simulated together (SB3 slots = num_fields x team_size)."""
    role_period: int = 5
    """Role level: control cycles (40 ms) a role decision is held."""
    nthread: int = 0
    """MuJoCo threads (0: one per core)."""
    torch_threads: int = 1
    """torch threads (1: small MLPs are fastest so, and MuJoCo keeps the cores)."""
    env: dict = dataclasses.field(default_factory=dict)
    """Further `EnvConfig` options of the training env (duration, reward, rules, ...)."""
    learning_rate: float = 3e-4
    """Adam step size."""
    n_steps: int = 128
    """Env steps per slot per rollout (rollout = n_steps x slots timesteps)."""
    batch_size: int = 1024
    """Minibatch size, timesteps."""
    n_epochs: int = 10
    """Passes over each rollout."""
    gamma: float = 0.99
    """Discount per env step."""
    gae_lambda: float = 0.95
    """GAE lambda."""
    clip_range: float = 0.2
    """PPO ratio clip."""
    ent_coef: float = 0.01
    """Entropy bonus weight."""
    vf_coef: float = 0.5
    """Value loss weight."""
    max_grad_norm: float = 0.5
    """Gradient norm clip."""
    net_arch: list = dataclasses.field(default_factory=lambda: [128, 128])
    """Hidden layer widths of the policy and value MLPs."""
    auto_prior: float | None = None
    """With ``env: {role_auto: true}``: the initial probability of the "auto" action (keep
    CAMBADA's choice) when every action is available, so the policy starts close to CAMBADA
    and learns where overriding it pays (a residual-policy start). None: SB3's near-uniform
    initial policy."""
    eval_every: int = 250_000
    """Steps between evaluations (also one at step 0 and one at the end; 0: only those)."""
    eval_matches: int = 8
    """Matches per evaluation (half with the learner as blue, half as yellow)."""
    eval_duration: float = 60.0
    """Simulated seconds per evaluation match."""
    eval_opponent: str | None = None
    """Evaluation opponent (None: the training opponent, for a league its first team; "self":
    the oldest pool member)."""
    eval_env: dict = dataclasses.field(default_factory=dict)
    """Env options that override ``env`` in evaluation matches, e.g. the sensing and radio
    sections to evaluate under (needed when ``env`` gives per-field values, whose length
    fits the training fields only)."""
    eval_reference: str | None = "cambada"
    """A team evaluated once, at the start, in the same matches (same opponent, sides and
    seeds) as a yardstick for the curves: "cambada" = CAMBADA's own coordination (None: none)."""
    checkpoint_every: int = 100_000
    """Steps between checkpoints (at rollout boundaries)."""
    pool_size: int = 8
    """Self-play: the most recent checkpoints the opponent is drawn from."""
    opponent_deterministic: bool = False
    """Self-play: the pool opponent plays its most likely actions (else it samples)."""
    imitation_samples: int = 0
    """Role level, plain roles: before PPO, clone CAMBADA's role choices from about this many
    robot decisions (`training.imitation`: actor by cross-entropy, critic on the returns), so
    the policy starts as CAMBADA (0: off)."""
    imitation_epochs: int = 5
    """Passes over the cloning samples."""
    imitation_anchor: int = 0
    """With ``imitation_samples``: minibatches (2,048 cloning samples each, actor only) of
    cross-entropy on CAMBADA's roles after every PPO update, keeping the policy near
    CAMBADA unless PPO's advantage says otherwise (`training.imitation.Anchor`; 0: off)."""
    raw_bench_seconds: float = 5.0
    """Seconds of random-action stepping of the vector env before training, for the raw
    speed figure (0: skip)."""
    runs_dir: str = "runs"
    """Parent directory of the run directories."""
    logdir: str | None = None
    """Tensorboard directory (None: ``<run>/tb``)."""
    progress: bool = True
    """Show a rich progress bar."""

    def __post_init__(self) -> None:
        from agents.learned import check_algo

        if self.action_level not in ("role", "motion"):
            raise ConfigError(f"action_level must be 'role' or 'motion', got {self.action_level!r}")
        if self.algo is None:
            self.algo = "maskable_ppo" if self.action_level == "role" else "ppo"
        try:
            check_algo(self.algo, self.action_level)
        except ValueError as e:
            raise ConfigError(str(e)) from None
        if not isinstance(self.env, dict):
            raise ConfigError(f"env must be a mapping of EnvConfig options, got {self.env!r}")
        clash = sorted(set(self.env) & set(TOP_LEVEL_ENV))
        if isinstance(self.env.get("role"), dict) and "period" in self.env["role"]:
            clash.append("role_period (env.role.period)")
        if clash:
            raise ConfigError(f"set {clash} as top-level options, not under env")
        for key in ("total_steps", "num_fields", "n_steps", "batch_size", "n_epochs", "eval_matches", "pool_size",
                    "torch_threads"):
            if getattr(self, key) < 1:
                raise ConfigError(f"{key} must be >= 1, got {getattr(self, key)}")
        if self.eval_opponent == "self" and self.opponent != "self":
            raise ConfigError("eval_opponent='self' needs opponent='self' (the pool of past checkpoints)")
        if self.auto_prior is not None and not 0.0 < self.auto_prior < 1.0:
            raise ConfigError(f"auto_prior must be a probability in (0, 1), got {self.auto_prior}")
        if self.eval_every < 0 or self.checkpoint_every < 1:
            raise ConfigError("eval_every must be >= 0 and checkpoint_every >= 1")
        # A mix of k teams needs k fields wherever it plays: training fields, and evaluation
        # matches per side (the smaller side has eval_matches // 2).
        def members(spec: str | None) -> int:
            if spec and spec.startswith("league:"):
                return len(league_members(spec)) + 1
            return len([m for m in spec[4:].split("+") if m]) if spec and spec.startswith("mix:") else 0

        k_train, k_eval = members(self.opponent), members(self.evaluation_opponent)
        if k_train > self.num_fields:
            raise ConfigError(f"opponent {self.opponent!r} mixes {k_train} teams: num_fields must be >= {k_train}")
        if k_eval > self.eval_matches // 2:
            raise ConfigError(f"the evaluation opponent mixes {k_eval} teams: eval_matches must be >= {2 * k_eval}")
        from soccer_env.config import EnvConfig

        try:
            env_cfg = EnvConfig.from_dict({k: v for k, v in self.env_options.items() if k != "opponent"})
        except (TypeError, ValueError) as e:
            raise ConfigError(f"env options: {e}") from None
        if self.auto_prior is not None and not env_cfg.role.auto:
            raise ConfigError("auto_prior needs env: {role_auto: true} (or env: {role: {auto: true}}; the auto action)")
        if self.imitation_samples < 0 or self.imitation_epochs < 1:
            raise ConfigError("imitation_samples must be >= 0 and imitation_epochs >= 1")
        if self.imitation_samples and (self.action_level != "role" or env_cfg.role.auto):
            raise ConfigError("imitation_samples clones CAMBADA's roles into a plain-role policy: it needs "
                              "action_level 'role' without role_auto")
        if self.opponent.startswith("league:"):
            league_members(self.opponent)  # raises on an empty league

    @property
    def evaluation_opponent(self) -> str:
        """The evaluation opponent's spec (`eval_opponent`, else the training opponent; for a
        league its first team)."""
        if self.eval_opponent:
            return self.eval_opponent
        return league_members(self.opponent)[0] if self.opponent.startswith("league:") else self.opponent

    # ------------------------------------------------------------------ derived
    @property
    def env_options(self) -> dict[str, Any]:
        """JSON-able `EnvConfig` options of the training env (opponent by name)."""
        opts: dict[str, Any] = {"team_size": self.team_size, "controlled": "blue", "opponent": self.opponent,
                                "action_level": self.action_level}
        if self.action_level == "role":
            opts["role_period"] = self.role_period
        return opts | dict(self.env)

    @property
    def eval_options(self) -> dict[str, Any]:
        """Options of the evaluation matches (the training env's physics and rules)."""
        opts = {k: v for k, v in self.env.items() if k in EVAL_ENV}
        if isinstance(opts.get("rules"), dict):
            opts["rules"] = {k: v for k, v in opts["rules"].items() if k not in ("duration", "end_on_goal")}
        return opts


def league_members(spec: str) -> list[str]:
    """The fixed teams of a ``"league:a+b+..."`` opponent (the self-play pool is the league's
    last member, not listed). Raises ConfigError if there are none or one is "self"."""
    members = [m for m in spec[len("league:"):].split("+") if m]
    if not members or "self" in members:
        raise ConfigError(f"a league needs its fixed teams, e.g. 'league:cambada+chase' (the self-play pool is "
                          f"added), got {spec!r}")
    return members


def set_auto_prior(model: Any, p: float) -> None:
    """Shift the bias of the last action logit (the "auto" action of ``role_auto``) so that,
    with all k actions available and the other logits equal, auto has probability ``p``.
    SB3 initialises the action head with gain 0.01, so the logits start close to equal.
    With learned messages (MultiDiscrete: the role, then the message levels) the role's
    logits come first, and auto is the last of them."""
    import torch

    space = model.action_space
    k = int(space.n) if hasattr(space, "n") else int(space.nvec[0])
    with torch.no_grad():
        model.policy.action_net.bias[k - 1] += float(np.log(p * (k - 1) / (1.0 - p)))


# ---------------------------------------------------------------------- configuration
def _field_types() -> dict[str, Any]:
    return typing.get_type_hints(TrainConfig)


def config_path(spec: str) -> pathlib.Path:
    """A config file: a path, or a name of ``training/configs/<name>.yaml``."""
    p = pathlib.Path(spec)
    if p.is_file():
        return p
    named = CONFIG_DIR / f"{spec}.yaml"
    if named.is_file():
        return named
    known = sorted(q.stem for q in CONFIG_DIR.glob("*.yaml"))
    raise FileNotFoundError(f"no config {spec!r} (not a file, not one of {known})")


def read_yaml(path: str | pathlib.Path) -> dict[str, Any]:
    """A YAML mapping of `TrainConfig` fields; unknown keys raise ConfigError."""
    import yaml

    data = yaml.safe_load(pathlib.Path(path).read_text()) or {}
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping of options, got {type(data).__name__}")
    _check_keys(data, str(path))
    return data


def _check_keys(data: dict[str, Any], source: str) -> None:
    names = [f.name for f in dataclasses.fields(TrainConfig)]
    unknown = sorted(set(data) - set(names))
    if unknown:
        raise ConfigError(f"{source}: unknown option(s) {unknown}; valid: {names}")


def _coerce(name: str, value: Any, source: str) -> Any:
    """Check a value's type against the field (ints may stand for floats)."""
    hint = _field_types()[name]
    allowed = typing.get_args(hint) or (hint,)
    if value is None and type(None) in allowed:
        return None
    for t in allowed:
        origin = typing.get_origin(t) or t
        if origin is float and isinstance(value, (int, float)) and not isinstance(value, bool):
            return float(value)
        if origin is int and isinstance(value, int) and not isinstance(value, bool):
            return value
        if origin is int and isinstance(value, float) and value.is_integer():
            return int(value)
        if origin in (str, bool, dict, list) and isinstance(value, origin):
            return value
    raise ConfigError(f"{source}: {name} must be {hint}, got {value!r}")


def make_config(base: dict[str, Any] | None = None, overrides: dict[str, Any] | None = None) -> TrainConfig:
    """`TrainConfig` from a file's values overridden by ``overrides`` (both checked)."""
    values: dict[str, Any] = {}
    for source, data in (("config file", base or {}), ("command line", overrides or {})):
        _check_keys(data, source)
        for k, v in data.items():
            values[k] = _coerce(k, v, source)
    return TrainConfig(**values)


def _set_dotted(target: dict[str, Any], key: str, value: Any) -> None:
    *parents, last = key.split(".")
    for p in parents:
        target = target.setdefault(p, {})
        if not isinstance(target, dict):
            raise ConfigError(f"--env {key}: {p} is not a section")
    target[last] = value


def build_parser() -> argparse.ArgumentParser:
    """The command line: ``--config``, ``--resume``, ``--env KEY=VALUE`` and one flag per
    `TrainConfig` field (defaults None: only given flags override)."""
    from soccer_env.docs import field_docs

    docs = field_docs(TrainConfig)
    parser = argparse.ArgumentParser(prog="soccer-env train", description=__doc__.split("\n")[0])
    parser.add_argument("--config", default=None,
                        help=f"YAML file or name in training/configs (default {DEFAULT_CONFIG})")
    parser.add_argument("--resume", default=None, metavar="RUN_DIR", help="continue a run from its last checkpoint")
    parser.add_argument("--env", action="append", default=[], metavar="KEY=VALUE",
                        help="an EnvConfig option of the training env (dotted for sections), value as YAML")
    for f in dataclasses.fields(TrainConfig):
        if f.name == "env":
            continue
        hint = _field_types()[f.name]
        args = typing.get_args(hint)
        base = next((a for a in args if a is not type(None)), hint) if args else hint
        flag = "--" + f.name.replace("_", "-")
        default = f.default if f.default is not dataclasses.MISSING else f.default_factory()  # type: ignore[misc]
        help_ = f"{docs.get(f.name, '')} [class default {default!r}]".replace("%", "%%")
        if base is bool:
            parser.add_argument(flag, dest=f.name, action=argparse.BooleanOptionalAction, default=None, help=help_)
        elif (typing.get_origin(base) or base) is list:
            parser.add_argument(flag, dest=f.name, type=int, nargs="+", default=None, help=help_)
        else:
            kind = _or_none(base) if type(None) in args else base
            parser.add_argument(flag, dest=f.name, type=kind, default=None, help=help_, choices=CHOICES.get(f.name))
    return parser


_NONE = object()
"""A flag given as ``none`` / ``null`` for an optional field (None itself means "not given")."""


def _or_none(base: type) -> Any:
    def convert(text: str) -> Any:
        return _NONE if text.lower() in ("none", "null") else base(text)

    convert.__name__ = base.__name__
    return convert


def parse_args(argv: list[str] | None) -> tuple[TrainConfig | None, dict[str, Any], argparse.Namespace]:
    """Parse the command line. Returns (config, overrides, args); config is None with
    ``--resume`` (the run directory holds it)."""
    import yaml

    parser = build_parser()
    args = parser.parse_args(argv)
    overrides = {f.name: getattr(args, f.name) for f in dataclasses.fields(TrainConfig)
                 if f.name != "env" and getattr(args, f.name, None) is not None}
    overrides = {k: None if v is _NONE else v for k, v in overrides.items()}
    env_over: dict[str, Any] = {}
    for item in args.env:
        key, eq, value = item.partition("=")
        if not eq or not key:
            parser.error(f"--env wants KEY=VALUE, got {item!r}")
        _set_dotted(env_over, key, yaml.safe_load(value))
    if args.resume:
        if args.config:
            parser.error("--resume takes the run's own config; do not give --config")
        if env_over:
            overrides["env"] = env_over
        return None, overrides, args
    spec = args.config or DEFAULT_CONFIG
    base = read_yaml(config_path(spec))
    if env_over:
        overrides["env"] = _merge(base.get("env", {}), env_over)
    if "name" not in overrides and base.get("name") is None:
        stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
        seed = overrides.get("seed", base.get("seed", 0))
        overrides["name"] = f"{pathlib.Path(spec).stem}__{seed}__{stamp}"
    return make_config(base, overrides), overrides, args


def _merge(a: dict, b: dict) -> dict:
    out = dict(a)
    for k, v in b.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


# ---------------------------------------------------------------------- pieces
def _opponent(spec: str, meta: Any, path: pathlib.Path | None, deterministic: bool) -> Any:
    """A TeamPolicy for a name, or a `LearnedTeam` on a pool checkpoint for "self"."""
    from soccer_env.teams import make_team
    from agents.learned import LearnedTeam

    if spec != "self":
        return make_team(spec)
    if path is None:
        raise RuntimeError("self-play opponent without a pool checkpoint")
    team = LearnedTeam(path, deterministic=deterministic, torch_threads=None)
    if team.meta.team_size != (meta.team_size[1], meta.team_size[0]):
        raise ValueError("self-play needs equal team sizes")
    return team


def evaluate(team: Any, opponent: Any, sizes: tuple[int, int], cfg: TrainConfig, label: str) -> dict[str, Any]:
    """``cfg.eval_matches`` matches of ``team`` against ``opponent`` (factories of fresh
    TeamPolicies), ``team`` blue in the first half (ceil), yellow in the rest; ``sizes`` =
    (team's, opponent's) robots; fixed seeds (the same matches every time: both sides'
    batches seeded ``cfg.seed + 7777``, `soccer_env.evaluation.batches`). ``team`` plays
    under the learner's sensing and radio sections of the training env and ``opponent``
    under the training opponent's, on either side (`side_options`). Returns counts and
    rates from ``team``'s point of view."""
    from soccer_env.evaluation import batches
    from soccer_env.match import play_match

    t0 = time.perf_counter()
    goals = []
    for a_blue, count in batches(cfg.eval_matches, (cfg.eval_matches + 1) // 2):
        me, them = team(), opponent()
        blue, yellow = (me, them) if a_blue else (them, me)
        r = play_match(blue, yellow, team_size=sizes if a_blue else sizes[::-1], duration=cfg.eval_duration,
                       seed=cfg.seed + 7_777, fields=count, nthread=cfg.nthread, **side_options(cfg, a_blue))
        goals.append(r.goals if a_blue else r.goals[:, ::-1])
    g = np.concatenate(goals)
    d = g[:, 0] - g[:, 1]
    return {"opponent": label, "matches": len(d), "wins": int((d > 0).sum()), "draws": int((d == 0).sum()),
            "losses": int((d < 0).sum()), "win_rate": float((d > 0).mean()), "goal_diff": float(d.mean()),
            "goals_for": int(g[:, 0].sum()), "goals_against": int(g[:, 1].sum()),
            "eval_seconds": round(time.perf_counter() - t0, 2)}


SECTIONS = ("sensing", "radio")
"""Env sections an evaluation match plays under per side (`side_options`)."""


def side_options(cfg: TrainConfig, learner_blue: bool) -> dict[str, Any]:
    """Options of an evaluation match with the learner blue (or yellow): `eval_options` plus
    the training env's ``sensing`` and ``radio`` sections, the learner's own (blue in
    training) on the learner's side and the training opponent's on the other."""
    from soccer_env.config import EnvConfig

    opts = cfg.eval_options
    merged = _merge(cfg.env, cfg.eval_env)
    if not any(k in merged for k in SECTIONS):
        return opts
    env = EnvConfig.from_dict({k: v for k, v in merged.items() if k in SECTIONS})
    for name in SECTIONS:
        per_team = getattr(env, name)
        if not per_team.any:
            continue
        mine, theirs = (None if s is None else s.to_dict() for s in (per_team.blue, per_team.yellow))
        opts[name] = {"blue": mine, "yellow": theirs} if learner_blue else {"blue": theirs, "yellow": mine}
    return opts


def raw_bench(vec: Any, seconds: float, seed: int) -> dict[str, float]:
    """Step the `SoccerVectorEnv` ``vec`` with random (valid) actions for ``seconds``:
    field-steps/s and robot-steps/s (SB3 timesteps/s) of the bare env
    (`soccer_env.evaluation.env_throughput`)."""
    if seconds <= 0:
        return {}
    from soccer_env.evaluation import env_throughput, random_actions

    vec.reset(seed=seed)
    rate = env_throughput(vec, random_actions(vec, seed), seconds, warmup=5)
    return {"raw_field_steps_per_s": rate, "raw_robot_steps_per_s": rate * len(vec.agents)}


def _csv_append(path: pathlib.Path, row: dict[str, Any]) -> None:
    new = not path.exists()
    with path.open("a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(row))
        if new:
            w.writeheader()
        w.writerow(row)


def _csv_truncate(path: pathlib.Path, step: int) -> None:
    """Drop rows past ``step`` (written by a killed run after its last checkpoint)."""
    if not path.exists():
        return
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return
    keep = [r for r in rows if int(r["step"]) <= step]
    tmp = path.with_suffix(".tmp")
    with tmp.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(keep)
    tmp.replace(path)


def read_csv(path: pathlib.Path) -> list[dict[str, str]]:
    if not path.exists():
        return []
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def plot_curves(run: pathlib.Path) -> pathlib.Path:
    """``curves.png``: mean episode reward (train.csv) and evaluation win rate and goal
    difference (eval.csv) against steps, with the reference team's figures (dotted)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    train = [r for r in read_csv(run / "train.csv") if r["ep_rew_mean"] not in ("", "nan")]
    ev = read_csv(run / "eval.csv")
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    a.plot([int(r["step"]) for r in train], [float(r["ep_rew_mean"]) for r in train])
    a.set_xlabel("steps (robot decisions)")
    a.set_ylabel("mean episode reward")
    a.set_title("training")
    a.grid(alpha=0.3)
    if ev:
        steps = [int(r["step"]) for r in ev]
        b.plot(steps, [float(r["win_rate"]) for r in ev], "o-", label="win rate")
        b.set_ylim(-0.05, 1.05)
        b2 = b.twinx()
        b2.plot(steps, [float(r["goal_diff"]) for r in ev], "s--", color="tab:red", label="goal difference")
        b2.set_ylabel("mean goal difference", color="tab:red")
        b.set_title(f"evaluation vs {ev[-1]['opponent'].split(':')[0]} ({ev[-1]['matches']} matches)")
        ref_file = run / "reference.json"
        if ref_file.exists():
            ref = json.loads(ref_file.read_text())
            b.axhline(ref["win_rate"], color="tab:blue", ls=":", label=f"{ref['team']} win rate")
            b2.axhline(ref["goal_diff"], color="tab:red", ls=":", label=f"{ref['team']} goal difference")
        lines = b.get_legend_handles_labels(), b2.get_legend_handles_labels()
        b.legend(lines[0][0] + lines[1][0], lines[0][1] + lines[1][1], fontsize=8, loc="best")
    b.set_xlabel("steps (robot decisions)")
    b.set_ylabel("win rate")
    b.grid(alpha=0.3)
    fig.tight_layout()
    out = run / "curves.png"
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out


# ---------------------------------------------------------------------- the run
class Trainer:
    """One run: builds env and model (or restores them), runs SB3's ``learn`` with a callback
    that checkpoints, evaluates, swaps self-play opponents and shows progress."""

    def __init__(self, cfg: TrainConfig, run: pathlib.Path, state: dict[str, Any] | None = None) -> None:
        import torch

        from agents.learned import PolicyMeta, algo_class
        from training.vec_env import SoccerSB3VecEnv

        torch.set_num_threads(cfg.torch_threads)
        self.cfg, self.run, self.state = cfg, run, state
        self.ckpt_dir = run / "checkpoints"
        self.ckpt_dir.mkdir(parents=True, exist_ok=True)
        self.pool: list[str] = list(state["pool"]) if state else []
        self.pool_rng = np.random.default_rng(cfg.seed + 1)
        if state:
            self.pool_rng.bit_generator.state = state["pool_rng"]
        self.opp_label = cfg.opponent
        self.speed: dict[str, float] = {}
        self.collect_time = 0.0
        self.collect_steps = 0
        step = state["step"] if state else 0
        self.league = cfg.opponent.startswith("league:")
        self.self_play = cfg.opponent == "self" or self.league
        # The opponent of a self-play run is built once a pool checkpoint exists.
        options = cfg.env_options
        if self.self_play:
            from agents.simple import StaticTeam

            options["opponent"] = StaticTeam()  # placeholder until the first checkpoint
        self.venv = SoccerSB3VecEnv(num_fields=cfg.num_fields, nthread=cfg.nthread, **options)
        self.meta = PolicyMeta.from_vector_env(self.venv, cfg.algo, cfg.env_options)
        if not state and cfg.raw_bench_seconds > 0:
            self.speed = raw_bench(self.venv.venv, cfg.raw_bench_seconds, cfg.seed)
        cls = algo_class(cfg.algo)
        if state:
            self.model = cls.load(str(self.ckpt_dir / state["checkpoint"]), env=self.venv, device="cpu")
            if int(self.model.num_timesteps) != step:
                raise RuntimeError(f"checkpoint {state['checkpoint']} holds {self.model.num_timesteps} steps, "
                                   f"state.json says {step}")
            self.model._last_obs = None  # the matches restart: learn() resets the env
            torch.set_rng_state(torch.tensor(np.frombuffer(base64.b64decode(state["torch_rng"]), np.uint8)))
            self.speed = dict(state.get("speed", {}))
        else:
            self.model = cls("MlpPolicy", self.venv, learning_rate=cfg.learning_rate, n_steps=cfg.n_steps,
                             batch_size=cfg.batch_size, n_epochs=cfg.n_epochs, gamma=cfg.gamma,
                             gae_lambda=cfg.gae_lambda, clip_range=cfg.clip_range, ent_coef=cfg.ent_coef,
                             vf_coef=cfg.vf_coef, max_grad_norm=cfg.max_grad_norm,
                             policy_kwargs={"net_arch": list(cfg.net_arch)}, seed=cfg.seed, device="cpu", verbose=0)
            if cfg.auto_prior is not None:
                set_auto_prior(self.model, cfg.auto_prior)
            if cfg.imitation_samples:
                self.imitation, data = self.clone_cambada()
                from training.imitation import save_samples

                if cfg.imitation_anchor:
                    save_samples(self.run / "imitation.npz", data)
        self.anchor = None
        if cfg.imitation_samples and cfg.imitation_anchor:
            from training.imitation import Anchor, load_samples

            if state:
                data = load_samples(self.run / "imitation.npz")
            self.anchor = Anchor(self.model, data, cfg.imitation_anchor, lr=cfg.learning_rate, seed=cfg.seed + step)
        self.venv.seed(cfg.seed + step)
        from stable_baselines3.common.logger import configure

        self.tb = pathlib.Path(cfg.logdir) if cfg.logdir else run / "tb"
        self.model.set_logger(configure(str(self.tb), ["tensorboard"]))
        self.next_ckpt = state["next_checkpoint"] if state else cfg.checkpoint_every
        self.next_eval = state["next_eval"] if state else 0
        self.last_ckpt = step if state else -1
        self.last_eval = state.get("last_eval", -1) if state else -1
        self.resumes = state.get("resumes", 0) + 1 if state else 0
        self.wall0 = time.time() - (state.get("wall_time", 0.0) if state else 0.0)
        if self.self_play:
            if not self.pool:
                self.checkpoint()
            self.pool_team = _opponent("self", self.meta, self.ckpt_dir / self.pool[-1], cfg.opponent_deterministic)
            if self.league:
                from agents.mix import MixTeam

                self.opponent_team = MixTeam(league_members(cfg.opponent) + [self.pool_team])
            else:
                self.opponent_team = self.pool_team
            self.venv.venv.opponent = self.opponent_team
        if not state and cfg.eval_reference:
            self.reference()

    def clone_cambada(self) -> tuple[dict[str, Any], dict[str, np.ndarray]]:
        """`training.imitation.imitate` on the training env (a league's or a self-play run's
        fixed teams as the opponent: CAMBADA for plain self-play); writes ``imitation.json``;
        returns its figures and the samples."""
        from training.imitation import imitate

        cfg = self.cfg
        options = cfg.env_options
        if self.league:
            options["opponent"] = "mix:" + "+".join(league_members(cfg.opponent))
        elif cfg.opponent == "self":
            options["opponent"] = "cambada"
        from rich.progress import Progress

        with Progress(disable=not cfg.progress, transient=True) as bar:
            task = bar.add_task("cloning CAMBADA's roles", total=None)
            fig, data = imitate(self.model, options, cfg.num_fields, cfg.imitation_samples, cfg.imitation_epochs,
                          cfg.seed + 4_242, cfg.gamma, cfg.role_period, nthread=cfg.nthread,
                          progress=lambda done, total: bar.update(task, completed=done, total=total))
        (self.run / "imitation.json").write_text(json.dumps(fig, indent=1))
        return fig, data

    def reference(self) -> None:
        """Evaluate ``eval_reference`` once in the evaluation matches: ``reference.json``."""
        from soccer_env.teams import make_team

        cfg = self.cfg
        spec = cfg.evaluation_opponent
        if spec == "self":
            name = self.pool[0]
            opp = lambda: _opponent("self", self.meta, self.ckpt_dir / name, True)  # noqa: E731
            spec = f"self:{name}"
        else:
            opp = lambda: make_team(spec)  # noqa: E731
        row = {"team": cfg.eval_reference} | evaluate(lambda: make_team(cfg.eval_reference), opp,
                                                      self.meta.team_size, cfg, spec)
        (self.run / "reference.json").write_text(json.dumps(row, indent=1))

    # ---------------------------------------------------------------- pieces
    @property
    def step(self) -> int:
        return int(self.model.num_timesteps)

    def _pool_draw(self) -> str:
        """A pool checkpoint name, uniformly."""
        return self.pool[int(self.pool_rng.integers(len(self.pool)))]

    def _swap_opponent(self) -> None:
        name = self._pool_draw()
        self.pool_team.load(self.ckpt_dir / name)
        self.opp_label = f"{self.cfg.opponent}+self:{name}" if self.league else f"self:{name}"

    def checkpoint(self) -> None:
        """Write the model, then the training state (the commit point), atomically."""
        import torch

        from agents.learned import atomic_write, save_policy

        name = f"step_{self.step:010d}.zip"
        save_policy(self.model, self.ckpt_dir / name, self.meta)
        if self.self_play:
            self.pool = (self.pool + [name])[-self.cfg.pool_size:]
        state = {"step": self.step, "checkpoint": name, "pool": self.pool,
                 "pool_rng": self.pool_rng.bit_generator.state,
                 "torch_rng": base64.b64encode(torch.get_rng_state().numpy().tobytes()).decode(),
                 "next_checkpoint": self.next_ckpt, "next_eval": self.next_eval, "last_eval": self.last_eval,
                 "resumes": self.resumes, "wall_time": time.time() - self.wall0, "speed": self.speed}
        atomic_write(self.ckpt_dir / "state.json", json.dumps(state, indent=1).encode())
        self.last_ckpt = self.step

    def evaluate(self) -> dict[str, Any]:
        cfg = self.cfg
        spec = cfg.evaluation_opponent
        if spec == "self":  # the oldest pool member: progress against the policy of pool_size checkpoints ago
            name = self.pool[0]
            label = f"self:{name}"
            opp = lambda: _opponent("self", self.meta, self.ckpt_dir / name, True)  # noqa: E731
        else:
            from soccer_env.teams import make_team

            label = spec
            opp = lambda: make_team(spec)  # noqa: E731
        from agents.learned import LearnedTeam

        me = lambda: LearnedTeam.from_model(self.model, self.meta, deterministic=True)  # noqa: E731
        result = evaluate(me, opp, self.meta.team_size, cfg, label)
        row = {"step": self.step, "wall_s": round(time.time() - self.wall0, 1)} | result
        _csv_append(self.run / "eval.csv", row)
        lg = self.model.logger
        for k in ("win_rate", "goal_diff", "goals_for", "goals_against"):
            lg.record(f"eval/{k}", row[k])
        lg.record("eval/draw_rate", row["draws"] / row["matches"])
        lg.dump(self.step)
        self.last_eval = self.step
        return row

    def on_rollout_start(self) -> None:
        cfg = self.cfg
        if self.anchor is not None and self.step > getattr(self, "_anchored", self.step if self.resumes else 0):
            self._anchored = self.step  # a PPO update happened since the last rollout
            self.model.logger.record("train/anchor_cross_entropy", self.anchor())
        if self.step >= self.next_ckpt and self.step != self.last_ckpt:
            while self.next_ckpt <= self.step:
                self.next_ckpt += cfg.checkpoint_every
            self.checkpoint()
        if self.step >= self.next_eval and self.step != self.last_eval:
            while self.next_eval <= self.step:
                self.next_eval += cfg.eval_every if cfg.eval_every else cfg.total_steps + 1
            self.last_row = self.evaluate()
        if self.self_play:
            self._swap_opponent()

    def on_rollout_end(self, seconds: float, steps: int) -> None:
        self.collect_time += seconds
        self.collect_steps += steps
        buf = self.model.ep_info_buffer
        rew = float(np.mean([e["r"] for e in buf])) if buf else float("nan")
        length = float(np.mean([e["l"] for e in buf])) if buf else float("nan")
        elapsed = time.time() - self.wall0
        row = {"step": self.step, "wall_s": round(elapsed, 1), "ep_rew_mean": round(rew, 5),
               "ep_len_mean": round(length, 1), "collect_steps_per_s": round(steps / max(seconds, 1e-9), 1),
               "opponent": self.opp_label}
        if self.anchor is not None:
            row["anchor_cross_entropy"] = round(self.anchor.last_loss, 4)
        _csv_append(self.run / "train.csv", row)
        self.model.logger.record("speed/collect_robot_steps_per_s", row["collect_steps_per_s"])

    def learn(self) -> None:
        from stable_baselines3.common.callbacks import BaseCallback

        trainer = self
        remaining = self.cfg.total_steps - self.step
        if remaining <= 0:
            return
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
        from rich.progress import TimeRemainingColumn

        progress = Progress(TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
                            TextColumn("{task.fields[fps]:>6.0f} steps/s"), TimeElapsedColumn(), TimeRemainingColumn(),
                            TextColumn("{task.fields[info]}"), disable=not self.cfg.progress)

        class Callback(BaseCallback):
            def _on_training_start(self) -> None:
                self.task = progress.add_task(trainer.run.name, total=trainer.cfg.total_steps,
                                              completed=trainer.step, fps=0.0, info="")
                self.t_start, self.s_start = time.perf_counter(), trainer.step

            def _on_rollout_start(self) -> None:
                trainer.on_rollout_start()
                row = getattr(trainer, "last_row", None)
                info = f"eval {row['wins']}-{row['draws']}-{row['losses']} gd {row['goal_diff']:+.2f}" if row else ""
                progress.update(self.task, info=info)
                self.t_roll, self.s_roll = time.perf_counter(), trainer.step

            def _on_step(self) -> bool:
                fps = (trainer.step - self.s_start) / max(time.perf_counter() - self.t_start, 1e-9)
                progress.update(self.task, completed=trainer.step, fps=fps)
                return True

            def _on_rollout_end(self) -> None:
                trainer.on_rollout_end(time.perf_counter() - self.t_roll, trainer.step - self.s_roll)

        with progress:
            self.model.learn(remaining, callback=Callback(), reset_num_timesteps=False, progress_bar=False)

    def finish(self, t_run: float, s_run: int) -> dict[str, Any]:
        """Last checkpoint and evaluation, the final model, curves and summary."""
        from agents.learned import save_policy

        if self.step != self.last_ckpt:
            self.checkpoint()
        if self.step != self.last_eval:
            self.last_row = self.evaluate()
        final = save_policy(self.model, self.run / "model.zip", self.meta)
        if self.cfg.raw_bench_seconds > 0 and not self.self_play:  # again, under the machine's load now
            end = raw_bench(self.venv.venv, self.cfg.raw_bench_seconds, self.cfg.seed)
            self.speed |= {f"{k}_end": v for k, v in end.items()}
        curves = plot_curves(self.run)
        summary = {"run": str(self.run), "model": str(final), "curves": str(curves), "steps": self.step,
                   "algo": self.cfg.algo, "action_level": self.cfg.action_level,
                   "slots": self.venv.num_envs, "fields": self.cfg.num_fields, "resumes": self.resumes,
                   "last_eval": getattr(self, "last_row", None)} | self.speed
        if (self.run / "imitation.json").exists():
            summary["imitation"] = json.loads((self.run / "imitation.json").read_text())
        if (self.run / "reference.json").exists():
            summary["reference"] = json.loads((self.run / "reference.json").read_text())
        if self.collect_time > 0:
            summary["collect_robot_steps_per_s"] = round(self.collect_steps / self.collect_time, 1)
            summary["collect_field_steps_per_s"] = round(self.collect_steps / self.collect_time
                                                         / self.venv.num_agents, 1)
        if t_run > 0 and s_run > 0:
            summary["overall_robot_steps_per_s"] = round(s_run / t_run, 1)
        (self.run / "summary.json").write_text(json.dumps(summary, indent=1))
        return summary


def train(cfg: TrainConfig | None = None, resume: str | pathlib.Path | None = None,
          overrides: dict[str, Any] | None = None) -> dict[str, Any]:
    """Run (or, with ``resume`` = a run directory, continue) a training; returns the summary.

    Raises:
        FileNotFoundError: ``resume`` has no ``config.yaml`` or no checkpoint yet.
        ConfigError: a ``resume`` override of a field not in `RESUMABLE`.
    """
    import yaml

    if resume is not None:
        run = pathlib.Path(resume)
        if not (run / "config.yaml").is_file():
            raise FileNotFoundError(f"{run} is not a run directory (no config.yaml)")
        state_file = run / "checkpoints" / "state.json"
        if not state_file.is_file():
            raise FileNotFoundError(f"{run} has no checkpoint yet ({state_file} missing); start it again instead")
        base = yaml.safe_load((run / "config.yaml").read_text())
        over = dict(overrides or {})
        bad = sorted(k for k in over if k not in RESUMABLE and over[k] != base.get(k))
        if bad:
            raise ConfigError(f"--resume cannot change {bad} (only {list(RESUMABLE)}); start a new run instead")
        cfg = make_config(base, {k: v for k, v in over.items() if k in RESUMABLE})
        state = json.loads(state_file.read_text())
        for stale in (run / "checkpoints").glob(".*.tmp"):
            stale.unlink()
        for name in ("train.csv", "eval.csv"):
            _csv_truncate(run / name, state["step"])
    else:
        if cfg is None:
            cfg = make_config(read_yaml(config_path(DEFAULT_CONFIG)), {})
        if cfg.name is None:
            cfg.name = f"run__{cfg.seed}__{datetime.datetime.now().strftime('%Y%m%d-%H%M%S')}"
        run = pathlib.Path(cfg.runs_dir) / cfg.name
        if (run / "checkpoints" / "state.json").exists():
            raise FileExistsError(f"{run} already holds a run; --resume it or choose another --name")
        run.mkdir(parents=True, exist_ok=True)
        state = None
    (run / "config.yaml").write_text(yaml.safe_dump(dataclasses.asdict(cfg), sort_keys=False))
    trainer = Trainer(cfg, run, state)
    t0, s0 = time.perf_counter(), trainer.step
    trainer.learn()
    return trainer.finish(time.perf_counter() - t0, trainer.step - s0)


def _seed_task(cfg: TrainConfig) -> dict[str, Any]:
    """A task of a multi-seed plan (``--seeds``): one training run, its summary."""
    return train(cfg)


def seed_configs(cfg: TrainConfig, seeds: list[int], named: bool) -> list[TrainConfig]:
    """One config per seed: ``seed`` set, the run directory ``<name>__seed<k>`` when a
    ``--name`` was given, else the default ``<config>__<seed>__<date-time>``, and
    ``runs_dir`` absolute (a Ray worker may run elsewhere; on a cluster give a shared one)."""
    out = []
    for k in seeds:
        c = dataclasses.replace(cfg, seed=int(k), runs_dir=str(pathlib.Path(cfg.runs_dir).resolve()))
        parts = (cfg.name or "run").split("__")
        c.name = f"{cfg.name}__seed{k}" if named else "__".join([parts[0], str(k), *parts[2:]])
        out.append(c)
    return out


def train_seeds(argv: list[str], seeds: list[int], ray: str | None) -> int:
    """``soccer-env train ... --seeds 0 1 2 [--ray [ADDRESS]]``: one training run per seed,
    each its own run directory, as tasks of a plan (`soccer_env.plan.run_plan`): here one
    after the other, or as Ray tasks (one CPU each) on this machine or a cluster."""
    from rich.console import Console
    from rich.progress import MofNCompleteColumn, Progress

    from soccer_env.plan import run_plan

    c = Console()
    try:
        cfg, _, args = parse_args(argv)
        if args.resume:
            raise ConfigError("--seeds starts new runs; --resume one run directory at a time")
        named = ("--name" in argv or any(a.startswith("--name=") for a in argv)
                 or not re.fullmatch(r".*__-?\d+__\d{8}-\d{6}", cfg.name or ""))
        configs = seed_configs(cfg, seeds, named)
        for conf in configs:
            if (pathlib.Path(conf.runs_dir) / conf.name / "checkpoints" / "state.json").exists():
                raise FileExistsError(f"{conf.runs_dir}/{conf.name} already holds a run; choose another --name")
        with Progress(*Progress.get_default_columns(), MofNCompleteColumn(), console=c) as bar:
            task = bar.add_task(f"{len(seeds)} training runs" + ("" if ray is None else " on Ray"), total=len(seeds))
            summaries = run_plan(configs, _seed_task, ray=ray,
                                 progress=lambda done, total: bar.update(task, completed=done))
    except (ConfigError, FileNotFoundError, FileExistsError, ImportError) as e:
        c.print(f"[red]soccer-env train: {e}[/red]")
        return 2
    for conf, summary in zip(configs, summaries):
        ev = summary.get("last_eval") or {}
        line = f"seed {conf.seed}: [bold]{summary['run']}[/bold], {summary['steps']:,} steps"
        if ev:
            line += f"; last evaluation vs {ev['opponent']}: goal difference {ev['goal_diff']:+.2f} per match"
        c.print(line)
    return 0


def _split_seeds(argv: list[str]) -> tuple[list[str], list[int] | None, str | None]:
    """Take ``--seeds K [K ...]`` and ``--ray [ADDRESS]`` out of ``argv``."""
    rest, seeds, ray = [], None, None
    i = 0
    while i < len(argv):
        a = argv[i]
        if a == "--seeds":
            seeds, i = [], i + 1
            while i < len(argv) and not argv[i].startswith("--"):
                seeds.append(int(argv[i]))
                i += 1
            continue
        if a == "--ray":
            ray, i = "local", i + 1
            if i < len(argv) and not argv[i].startswith("--"):
                ray, i = argv[i], i + 1
            continue
        if a.startswith("--ray="):
            ray = a.split("=", 1)[1]
        else:
            rest.append(a)
        i += 1
    return rest, seeds, ray


def main(argv: list[str] | None = None) -> int:
    from rich.console import Console

    c = Console()
    argv = list(sys.argv[1:] if argv is None else argv)
    if "-h" in argv or "--help" in argv:
        build_parser().print_help()
        from soccer_env.plan import RAY_HELP

        print("\nseveral seeds: --seeds K [K ...] runs one training per seed (each its own run directory "
              "<config>__K__<date-time>, or <name>__seedK with --name); --ray [ADDRESS]: " + RAY_HELP)
        return 0
    rest, seeds, ray = _split_seeds(argv)
    if ray is not None and not seeds:
        c.print("[red]soccer-env train: --ray runs several seeds: give --seeds K [K ...][/red]")
        return 2
    if seeds:
        if "--seed" in rest:
            c.print("[red]soccer-env train: give --seeds or --seed, not both[/red]")
            return 2
        return train_seeds(rest, seeds, ray)
    try:
        cfg, overrides, args = parse_args(argv)
        summary = train(cfg, resume=args.resume, overrides=overrides)
    except (ConfigError, FileNotFoundError, FileExistsError) as e:
        c.print(f"[red]soccer-env train: {e}[/red]")
        return 2
    ev = summary.get("last_eval") or {}
    c.print(f"[bold]{summary['run']}[/bold]: {summary['steps']:,} steps, model {summary['model']}")
    if ev:
        c.print(f"last evaluation vs {ev['opponent']}: W-D-L {ev['wins']}-{ev['draws']}-{ev['losses']}, "
                f"goal difference {ev['goal_diff']:+.2f} per match")
    speeds = {k: summary[k] for k in ("raw_robot_steps_per_s", "raw_robot_steps_per_s_end",
                                      "collect_robot_steps_per_s", "overall_robot_steps_per_s") if k in summary}
    if speeds:
        c.print("robot-steps/s: " + ", ".join(f"{k.replace('_robot_steps_per_s', '')} {v:,.0f}"
                                             for k, v in speeds.items()))
    c.print(f"curves: {summary['curves']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
