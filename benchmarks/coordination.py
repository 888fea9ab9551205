"""The seed's implicit-coordination experiments (docs/domain.md §4), reproduced.

    python -m benchmarks.coordination [static|dynamic|all] [--quick] [--out out/coordination]
    python -m benchmarks.coordination static --ray [ADDRESS] [--chunk 5000]   (docs/cluster.md)
    soccer-env bench coordination ...

**Static experiment** (the seed's "simulation experiment", its figure 2): teams of
``--robots`` robots (default 3) at random poses and velocities on the MSL field, the ball
at a random spot; every robot decides from its own information whether it goes for the
ball (`agents.cambada.coordination`); a trial succeeds when exactly one robot goes. Grid:
radio quality 0-100 % (11 steps) x field of view 0-360 deg (9 steps) x the three strategies,
``--trials`` per point (default 200), all trials of a strategy batched as fields of one
array computation. Choices the seed leaves open (documented here and in the note):

* every robot knows the ball (the experiment is about knowing the *teammates*; the ball
  is what the whole team tracks), perception limits only what it knows of teammates;
* perception: `soccer_env.perception.snapshot` with the field of view of the grid point,
  unlimited range, no occlusion, position noise std ``0.05 + 0.02 d`` m at distance d
  (``--noise-base``, ``--noise-per-m``); teammates' headings and velocities as perceived
  are exact;
* common random numbers: every grid point (and strategy) plays the same ``--trials``
  scenes with the same noise and packet draws, so differences between grid points come
  from quality and field of view, not from sampling (a point's own binomial error is still
  up to 3.5 points at 200 trials);
* self-localisation: each robot believes itself at its true position plus a Gaussian error
  of std ``--loc-std`` (0.05 m); it predicts its own time from that belief;
* radio: one packet per teammate per trial, arriving with probability = quality,
  independently per link; a packet carries the sender's believed pose, its velocity and
  its own predicted time;
* implicit+belief fuses a sighting and a report of the same teammate by inverse variance
  (see `agents.cambada.coordination`);
* times: `agents.cambada.prediction.LearnedTimeToBall` (the shipped model) when
  available, else the analytic model (``--predictor``).

Writes ``static.csv`` (strategy, quality, fov, trials, success) and ``static.png`` (three
heat maps), and prints the shape figures: Pearson r of success with quality (explicit) and
with FOV (implicit), their spread along the other axis, and the margin of
implicit+belief over the better of the other two at every point.

**Dynamic experiment** (the seed's real-play experiment, its figure 1): see `dynamic`.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import dataclasses
import json
import pathlib
import time
from typing import Any, Callable

import numpy as np

from agents.cambada.coordination import STRATEGIES, knowledge, success
from agents.cambada.roles import implicit_striker
from agents.cambada.worldmodel import fuse
from soccer_env.field import FieldSpec
from soccer_env.perception import snapshot
from soccer_env.plan import RAY_HELP
from soccer_env.sensing import SensingSpec

QUALITIES = np.linspace(0.0, 1.0, 11)
FOVS = np.linspace(0.0, 360.0, 9)


def make_predictor(name: str = "learned"):
    """The time-to-ball model by name ("learned" falls back to "analytic" when no model ships)."""
    from agents.cambada import prediction

    if name == "learned" and hasattr(prediction, "LearnedTimeToBall"):
        try:
            return prediction.LearnedTimeToBall()
        except (FileNotFoundError, OSError):
            pass
    if name not in ("learned", "analytic"):
        raise ValueError(f"unknown predictor {name!r}: 'learned' or 'analytic'")
    return prediction.AnalyticTimeToBall()


def random_scenes(trials: int, robots: int, field: FieldSpec, rng: np.random.Generator) -> dict:
    """``trials`` random situations (team frame): robot poses and velocities, ball at rest,
    and the trial's draws for perception noise and packet arrival."""
    L, W = field.half_length, field.half_width
    pos = rng.uniform([-L, -W], [L, W], (trials, robots, 2))
    yaw = rng.uniform(-np.pi, np.pi, (trials, robots))
    speed = rng.uniform(0.0, 2.0, (trials, robots))
    heading = rng.uniform(-np.pi, np.pi, (trials, robots))
    vel = np.stack([np.cos(heading), np.sin(heading)], -1) * speed[..., None]
    ball = rng.uniform([-L, -W], [L, W], (trials, 2))
    noise = rng.standard_normal((trials, robots, robots, 2))
    loc = rng.standard_normal((trials, robots, 2))
    u = rng.random((trials, robots, robots))
    return dict(pos=pos, yaw=yaw, vel=vel, ball=ball, noise=noise, loc=loc, u=u)


def decide(strategy: str, scene: dict, fov: np.ndarray, quality: np.ndarray, predictor, sensor: SensingSpec,
           loc_std: float = 0.05) -> np.ndarray:
    """(B, n) bool: who goes for the ball in each trial (``fov``, ``quality`` per trial, shape (B,)).

    The scene carries the trial's random draws (``noise``: standard normals (B, n, n, 2) for
    the perception noise, ``loc``: (B, n, 2) for each robot's self-localisation error of std
    ``loc_std`` m, ``u``: uniforms (B, n, n) for the packets), so that grid points can share
    them (common random numbers)."""
    pos, yaw, vel, ball = scene["pos"], scene["yaw"], scene["vel"], scene["ball"]
    B, n = yaw.shape
    ball_b = np.broadcast_to(ball[:, None, None, :], (B, n, n, 2))
    zero = np.zeros((B, n, n, 2))
    yaw_b, vel_b = np.broadcast_to(yaw[:, None], (B, n, n)), np.broadcast_to(vel[:, None], (B, n, n, 2))
    # Each robot's own localisation (what it uses for itself and reports), and its sightings.
    me = pos + scene["loc"] * loc_std
    own = predictor.predict(me, yaw, vel, ball[:, None, :], np.zeros((B, n, 2)))
    shot = snapshot(pos, yaw, pos, SensingSpec(fov=sensor.fov, range=sensor.range), fov=fov)
    # A sighting is relative to the observer, so it carries the observer's own localisation error.
    seen_std = sensor.noise_base + sensor.noise_per_m * shot.distance
    seen_pos = shot.pos + (me - pos)[:, :, None, :] + scene["noise"] * seen_std[..., None]
    perceived = predictor.predict(seen_pos, yaw_b, vel_b, ball_b, zero)
    heard = scene["u"] < quality[:, None, None]
    announced = np.broadcast_to(own[:, None, :], (B, n, n))  # = the time from the reported state
    fused_pos, _ = fuse(seen_pos, seen_std**2 + loc_std**2, np.broadcast_to(me[:, None], (B, n, n, 2)),
                        np.full((B, n, n), loc_std**2))
    fused = predictor.predict(fused_pos, yaw_b, vel_b, ball_b, zero) if strategy == "implicit+belief" else None
    times, known = knowledge(strategy, own, perceived=perceived, sees=shot.seen, announced=announced,
                             reported=announced, heard=heard, fused=fused)
    return implicit_striker(times, known, np.zeros((B, n, n), bool), 0.0)


@dataclasses.dataclass(frozen=True)
class StaticChunk:
    """A task of the static grid (`static`): rows ``start:stop`` of one strategy's trials
    (grid point-major: quality, then field of view, then trial), with everything needed to
    redraw its scenes (``seed``: the common random numbers of the whole grid)."""

    strategy: str
    start: int
    stop: int
    robots: int
    trials: int
    qualities: tuple[float, ...]
    fovs: tuple[float, ...]
    seed: int
    predictor: str
    noise_base: float
    noise_per_m: float
    loc_std: float


_PREDICTORS: dict[str, Any] = {}


def _predictor(name: str):
    """`make_predictor` once per process (a Ray worker runs many chunks)."""
    if name not in _PREDICTORS:
        _PREDICTORS[name] = make_predictor(name)
    return _PREDICTORS[name]


def static_chunk(spec: StaticChunk) -> np.ndarray:
    """(stop - start,) bool: whether each trial of the chunk succeeded."""
    Q, F, T = len(spec.qualities), len(spec.fovs), spec.trials
    rows = np.arange(spec.start, spec.stop)
    base = random_scenes(T, spec.robots, FieldSpec(), np.random.default_rng(spec.seed))
    part = {key: v[rows % T] for key, v in base.items()}  # every grid point plays the same T scenes
    q = np.asarray(spec.qualities, float)[rows // (F * T)]
    f = np.asarray(spec.fovs, float)[(rows // T) % F]
    sensor = SensingSpec(noise_base=spec.noise_base, noise_per_m=spec.noise_per_m)
    return success(decide(spec.strategy, part, f, q, _predictor(spec.predictor), sensor, spec.loc_std))


def static(robots: int = 3, trials: int = 200, qualities=QUALITIES, fovs=FOVS, seed: int = 0,
           predictor: str = "learned", noise_base: float = 0.05, noise_per_m: float = 0.02,
           loc_std: float = 0.05, progress: bool = True, chunk: int = 20000, ray: str | None = None,
           store: str | pathlib.Path | None = None) -> dict:
    """Run the static grid; returns {"rows": [...], "success": {strategy: (Q, F) array}, ...}.

    The grid is a plan of tasks (`StaticChunk`: ``chunk`` trials of one strategy each) run
    here one after the other, or with ``ray`` ("local" or a cluster address) as Ray tasks,
    with the same figures (`soccer_env.plan.run_plan`; ``store`` keeps finished chunks)."""
    from soccer_env.plan import run_plan

    model = make_predictor(predictor)
    qualities, fovs = np.asarray(qualities, float), np.asarray(fovs, float)
    Q, F = len(qualities), len(fovs)
    n = Q * F * trials
    # Common random numbers: every grid point and strategy plays the same ``trials`` scenes
    # with the same noise and packet draws, so differences between points come from the
    # quality and field of view alone, not from sampling.
    specs = [StaticChunk(strategy, a, min(a + chunk, n), robots, trials, tuple(qualities.tolist()),
                         tuple(fovs.tolist()), seed, predictor, noise_base, noise_per_m, loc_std)
             for strategy in STRATEGIES for a in range(0, n, chunk)]
    out: dict = {"rows": [], "success": {}, "robots": robots, "trials": trials, "qualities": qualities.tolist(),
                 "fovs": fovs.tolist(), "predictor": type(model).__name__}
    start = time.perf_counter()
    with _progress(progress) as bar:
        task = bar.add_task(f"static grid ({len(specs)} tasks)", total=len(specs)) if bar else None
        parts = run_plan(specs, static_chunk, ray=ray, store=store,
                         progress=(lambda done, total: bar.update(task, completed=done)) if bar else None)
    for strategy in STRATEGIES:
        ok = np.concatenate([p for s, p in zip(specs, parts) if s.strategy == strategy])
        rate = ok.reshape(Q, F, trials).mean(-1)
        out["success"][strategy] = rate
        for i, q in enumerate(qualities):
            for j, f in enumerate(fovs):
                out["rows"].append((strategy, float(q), float(f), trials, float(rate[i, j])))
    out["seconds"] = time.perf_counter() - start
    out["shape"] = shape_figures(out["success"], qualities, fovs)
    return out


def shape_figures(rates: dict, qualities: np.ndarray, fovs: np.ndarray) -> dict:
    """The seed's figure-2 shape as numbers (success in points, 0-100)."""
    ex, im, be = (100 * rates[s] for s in STRATEGIES)
    Q, F = ex.shape
    qq = np.repeat(qualities, F)
    ff = np.tile(fovs, Q)
    return {"explicit_r_quality": float(np.corrcoef(qq, ex.ravel())[0, 1]),
            "implicit_r_fov": float(np.corrcoef(ff, im.ravel())[0, 1]), **independence_figures(ex, im, be)}


def independence_figures(ex: np.ndarray, im: np.ndarray, be: np.ndarray) -> dict:
    """The parts of the figure-2 shape shared by every grid (quality x FOV arrays in points):
    explicit's largest spread over the field of view, implicit's over quality, and
    implicit+belief's smallest margin over the better of the other two."""
    return {
        "explicit_fov_spread": float((ex.max(1) - ex.min(1)).max()),
        "implicit_quality_spread": float((im.max(0) - im.min(0)).max()),
        "belief_margin_min": float((be - np.maximum(ex, im)).min()),
    }


def independence_failures(shape: dict, spread_max: float, margin_min: float) -> list[str]:
    """The `independence_figures` criteria not met."""
    bad = []
    if shape["explicit_fov_spread"] > spread_max:
        bad.append(f"explicit varies with FOV by {shape['explicit_fov_spread']:.1f} > {spread_max} points")
    if shape["implicit_quality_spread"] > spread_max:
        bad.append(f"implicit varies with quality by {shape['implicit_quality_spread']:.1f} > {spread_max} points")
    if shape["belief_margin_min"] < margin_min:
        bad.append(f"implicit+belief falls {-shape['belief_margin_min']:.1f} points below the better strategy")
    return bad


def check_shape(shape: dict, r_min: float = 0.9, spread_max: float = 5.0, margin_min: float = -3.0) -> list[str]:
    """Failed shape criteria (empty when the grid has the seed's shape)."""
    bad = []
    if shape["explicit_r_quality"] < r_min:
        bad.append(f"explicit vs quality r = {shape['explicit_r_quality']:.3f} < {r_min}")
    if shape["implicit_r_fov"] < r_min:
        bad.append(f"implicit vs FOV r = {shape['implicit_r_fov']:.3f} < {r_min}")
    return bad + independence_failures(shape, spread_max, margin_min)


def write_static(result: dict, out: pathlib.Path) -> list[pathlib.Path]:
    out.mkdir(parents=True, exist_ok=True)
    csv_path = out / "static.csv"
    with csv_path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["strategy", "quality", "fov_deg", "trials", "success"])
        w.writerows(result["rows"])
    paths = [csv_path]
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return paths
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), sharey=True, constrained_layout=True)
    q, f = np.array(result["qualities"]), np.array(result["fovs"])
    for ax, s in zip(axes, STRATEGIES):
        im = ax.imshow(100 * result["success"][s], origin="lower", aspect="auto", vmin=0, vmax=100, cmap="viridis",
                       extent=(f[0] - 22.5, f[-1] + 22.5, 100 * q[0] - 5, 100 * q[-1] + 5))
        ax.set_title(s)
        ax.set_xlabel("field of view (deg)")
    axes[0].set_ylabel("communication quality (% packets arriving)")
    fig.colorbar(im, ax=axes, label="coordination success (%)")
    fig.suptitle(f"Static coordination experiment: {result['robots']} robots, {result['trials']} trials per point")
    png = out / "static.png"
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return paths + [png]


def dynamic(fields: int = 32, duration: float = 120.0, team_size: int = 5, seed: int = 0,
            predictor: str = "learned", noise_base: float = 0.05, noise_per_m: float = 0.02,
            opponent: str = "cambada", progress: bool = True) -> dict:
    """The seed's real-play experiment: CAMBADA (blue) plays ``opponent`` on ``fields``
    fields with full information (field of view 360 deg, lossless radio) but each robot's
    own noisy perception (``noise_base + noise_per_m * d`` m, the env's sensing section,
    on CAMBADA's teams), as on real robots whose world models differ slightly. Every control cycle in play with the ball
    free is a decision; it succeeds when exactly one field player goes for the ball (the
    team's ``approaching``: Striker, or a Receiver catching a pass). Each decision
    is logged with dt = the difference of the two smallest times to the ball of the field
    players (every robot's own prediction from its exact pose: the reference times).

    Returns {"dt": (N,), "ok": (N,) bool, "success": rate, "tree": `fit_tree` output, ...}.
    """
    from agents.cambada import CambadaTeam
    from soccer_env.config import EnvConfig
    from soccer_env.match import play_match

    model = make_predictor(predictor)
    team = CambadaTeam(predictor=model)
    opp = CambadaTeam(predictor=model) if opponent == "cambada" else opponent
    # The noise is the env's sensing section (360 deg, no range limit, no occlusion), for
    # CAMBADA's teams only (another opponent plays with full information, as before).
    noise = {"noise_base": noise_base, "noise_per_m": noise_per_m}
    sensing = noise if opponent == "cambada" else {"blue": noise}
    start = time.perf_counter()
    with _progress(progress) as bar:
        steps = int(round(duration / EnvConfig().control_period))
        task = bar.add_task("dynamic play", total=steps) if bar else None
        log = DecisionLog(team, None if bar is None else lambda: bar.advance(task))
        play_match(team, opp, team_size=team_size, duration=duration, seed=seed, fields=fields, on_step=log,
                   team_seed=seed + 1, sensing=sensing)
    dt, ok = np.concatenate(log.dts), np.concatenate(log.oks)
    return {"dt": dt, "ok": ok, "success": float(ok.mean()), "decisions": int(len(ok)),
            "seconds": time.perf_counter() - start, "tree": fit_tree(dt, ok), "fields": fields,
            "duration": duration, "team_size": team_size, "opponent": opponent, "predictor": type(model).__name__}


class DecisionLog:
    """``on_step`` hook of `play_match` for `dynamic`: logs the blue CAMBADA team's
    free-ball decisions (dt of its field players' two smallest own times, and whether
    exactly one of them is ``approaching``).

    A decision is the team's ``act`` on the state before a step; the hook runs after the
    step, so it judges "ball free" on the state the next ``act`` will see and pairs it with
    that act's records one step later. The state before the first step (a kickoff, never
    in play) holds no decision.
    """

    def __init__(self, team: Any, advance: Callable[[], None] | None = None) -> None:
        self.team, self.advance = team, advance
        self.dts: list[np.ndarray] = []
        self.oks: list[np.ndarray] = []
        self._free: np.ndarray | None = None  # ball free in the state the team decided on

    def __call__(self, env: Any) -> None:
        from soccer_env.referee import PLAY

        team, free = self.team, self._free
        if free is not None and free.any():
            players = team.field_player
            own = np.diagonal(team.last_times, axis1=1, axis2=2)[free][:, players]
            two = np.sort(own, axis=1)[:, :2]
            self.dts.append(two[:, 1] - two[:, 0])
            self.oks.append(team.approaching[free][:, players].sum(1) == 1)
        self._free = (env.referee.phase == PLAY) & ~env.physics.holding.any(1)
        if self.advance is not None:
            self.advance()


def fit_tree(dt: np.ndarray, ok: np.ndarray, depth: int = 2, min_leaf: float = 0.02) -> dict:
    """A class-balanced decision tree (Gini) on the time difference, as in the seed.

    Returns the sorted thresholds (s), the leaves (dt range, decisions, success rate,
    predicted class), and ``fail_below`` / ``success_above``: the upper edge of the
    leaves predicted Fail starting at dt = 0, and the lower edge of the leaves predicted
    Success that reach dt = inf (the seed's grey zone lies between them).
    """
    from sklearn.tree import DecisionTreeClassifier

    x = dt.reshape(-1, 1)
    tree = DecisionTreeClassifier(max_depth=depth, class_weight="balanced",
                                  min_samples_leaf=max(1, int(min_leaf * len(dt))), random_state=0)
    tree.fit(x, ok.astype(int))
    t = tree.tree_
    thresholds = sorted(float(v) for v, c in zip(t.threshold, t.children_left) if c != -1)
    edges = [0.0] + thresholds + [np.inf]
    leaves = []
    for a, b in zip(edges[:-1], edges[1:]):
        sel = (dt > a) & (dt <= b) if a > 0 else dt <= b
        mid = np.array([[min(b, a + 1e-3) if np.isfinite(b) else a + 1.0]])
        leaves.append({"from": a, "to": b, "decisions": int(sel.sum()),
                       "success": float(ok[sel].mean()) if sel.any() else float("nan"),
                       "predicts": "success" if tree.predict(mid)[0] == 1 else "fail"})
    fail_below = 0.0
    for leaf in leaves:
        if leaf["predicts"] != "fail":
            break
        fail_below = leaf["to"]
    success_above = np.inf
    for leaf in reversed(leaves):
        if leaf["predicts"] != "success":
            break
        success_above = leaf["from"]
    return {"thresholds": thresholds, "leaves": leaves, "fail_below": fail_below, "success_above": success_above}


def write_dynamic(result: dict, out: pathlib.Path) -> list[pathlib.Path]:
    out.mkdir(parents=True, exist_ok=True)
    csv_path = out / "dynamic.csv"
    with csv_path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["dt_s", "success"])
        w.writerows(zip(np.round(result["dt"], 4).tolist(), result["ok"].astype(int).tolist()))
    paths = [csv_path]
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return paths
    dt, ok, tree = result["dt"], result["ok"], result["tree"]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True, constrained_layout=True)
    bins = np.linspace(0, min(6.0, float(np.percentile(dt, 99)) + 0.25), 49)
    a1.hist([dt[ok], dt[~ok]], bins=bins, stacked=True, label=["success", "fail"], color=["tab:green", "tab:red"])
    a1.set_yscale("log")
    a1.set_ylabel("decisions")
    a1.legend()
    idx = np.clip(np.digitize(dt, bins) - 1, 0, len(bins) - 2)
    cnt = np.bincount(idx, minlength=len(bins) - 1)
    rate = np.bincount(idx, weights=ok, minlength=len(bins) - 1) / np.maximum(cnt, 1)
    centers = (bins[:-1] + bins[1:]) / 2
    a2.plot(centers[cnt > 0], 100 * rate[cnt > 0], "o-")
    a2.set_ylabel("success (%)")
    a2.set_xlabel("difference of the two smallest predicted times (s)")
    for ax in (a1, a2):
        for th in tree["thresholds"]:
            ax.axvline(th, color="k", ls="--", lw=1)
    fig.suptitle(f"Dynamic experiment: {result['success'] * 100:.1f} % success over {result['decisions']} decisions; "
                 f"tree thresholds {', '.join(f'{t:.2f}' for t in tree['thresholds'])} s")
    png = out / "dynamic.png"
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return paths + [png]


def _progress(enabled: bool):
    if not enabled:
        return contextlib.nullcontext()
    from rich.progress import Progress

    return Progress(transient=True)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="benchmarks.coordination", description=__doc__.split("\n\n")[0])
    parser.add_argument("which", nargs="?", default="all", choices=["static", "dynamic", "all"])
    parser.add_argument("--quick", action="store_true", help="small sizes (tests)")
    parser.add_argument("--robots", type=int, default=3)
    parser.add_argument("--trials", type=int, default=200, help="static trials per grid point")
    parser.add_argument("--predictor", default="learned", choices=["learned", "analytic"])
    parser.add_argument("--noise-base", type=float, default=0.05)
    parser.add_argument("--noise-per-m", type=float, default=0.02)
    parser.add_argument("--loc-std", type=float, default=0.05, help="static: self-localisation error std, m")
    parser.add_argument("--fields", type=int, default=32, help="dynamic: matches played at once")
    parser.add_argument("--duration", type=float, default=120.0, help="dynamic: simulated seconds per match")
    parser.add_argument("--team-size", type=int, default=5, help="dynamic: robots per team")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default="out/coordination")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    parser.add_argument("--chunk", type=int, default=20000, help="static: trials per task (of one strategy)")
    parser.add_argument("--ray", nargs="?", const="local", default=None, metavar="ADDRESS",
                        help="static: " + RAY_HELP + "; every chunk of every strategy is a task")
    parser.add_argument("--store", default=None, metavar="DIR",
                        help="static: keep finished chunks in DIR; a rerun with the same DIR resumes")
    return parser


def run(argv: list[str] | None = None) -> tuple[dict, list[str]]:
    """The experiments the command line ``argv`` asks for: (report, the seed's shape
    conditions not met). With ``--json`` nothing is printed; the figure files are
    written to ``--out`` either way."""
    args = _parser().parse_args(argv)
    out = pathlib.Path(args.out)
    report: dict = {}
    failed: list[str] = []
    if args.which in ("static", "all"):
        trials = 100 if args.quick else args.trials
        res = static(args.robots, trials, seed=args.seed, predictor=args.predictor, noise_base=args.noise_base,
                     noise_per_m=args.noise_per_m, loc_std=args.loc_std, progress=not args.json,
                     chunk=args.chunk, ray=args.ray, store=args.store)
        files = write_static(res, out)
        report["static"] = {"seconds": res["seconds"], "trials": trials, "robots": args.robots,
                            "predictor": res["predictor"], **res["shape"],
                            "files": [str(p) for p in files]}
        failed += check_shape(res["shape"], r_min=0.85 if args.quick else 0.9,
                              spread_max=12.0 if args.quick else 5.0, margin_min=-6.0 if args.quick else -3.0)
        if not args.json:
            _print_static(res, trials)
    if args.which in ("dynamic", "all"):
        fields, duration = (4, 20.0) if args.quick else (args.fields, args.duration)
        res = dynamic(fields, duration, args.team_size, seed=args.seed, predictor=args.predictor,
                      noise_base=args.noise_base, noise_per_m=args.noise_per_m, progress=not args.json)
        files = write_dynamic(res, out)
        tree = res["tree"]
        report["dynamic"] = {"success": res["success"], "decisions": res["decisions"], "seconds": res["seconds"],
                             "thresholds": tree["thresholds"], "fail_below": tree["fail_below"],
                             "success_above": tree["success_above"], "leaves": tree["leaves"],
                             "files": [str(p) for p in files], "seed_reference": {"success": 0.96, "fail_below": 0.48,
                                                                                  "success_above": 1.48}}
        if not args.json:
            _print_dynamic(res)
    return report, failed


def main(argv: list[str] | None = None) -> int:
    report, failed = run(argv)
    if _parser().parse_args(argv).json:
        print(json.dumps(report, indent=2, default=float))
    for line in failed:
        print("SHAPE NOT MET:", line)
    return 1 if failed else 0


def _print_static(res: dict, trials: int) -> None:
    q, f = res["qualities"], res["fovs"]
    print(f"static grid: {len(STRATEGIES)} strategies x {len(q)} qualities x {len(f)} FOVs x {trials} trials, "
          f"{res['robots']} robots, predictor {res['predictor']}: {res['seconds']:.1f} s")
    for s in STRATEGIES:
        print(f"\n{s} (success %, rows: quality, columns: FOV deg)")
        print("   q\\fov " + " ".join(f"{x:5.0f}" for x in f))
        for i, qi in enumerate(q):
            print(f"  {100 * qi:5.0f}  " + " ".join(f"{100 * v:5.1f}" for v in res["success"][s][i]))
    print()
    for k, v in res["shape"].items():
        print(f"{k:26s} {v:8.3f}")


def _print_dynamic(res: dict) -> None:
    tree = res["tree"]
    print(f"\ndynamic: {res['fields']} x {res['duration']:.0f} s, {res['team_size']}v{res['team_size']} vs "
          f"{res['opponent']}, {res['decisions']} decisions in {res['seconds']:.0f} s")
    print(f"  coordination success {100 * res['success']:.1f} %   (seed: 96 %)")
    print(f"  tree thresholds {', '.join(f'{t:.2f}' for t in tree['thresholds'])} s; fail below "
          f"{tree['fail_below']:.2f} s (seed 0.48), success above {tree['success_above']:.2f} s (seed 1.48)")
    for leaf in tree["leaves"]:
        print(f"    dt in ({leaf['from']:.2f}, {leaf['to']:.2f}] s: {leaf['decisions']:6d} decisions, "
              f"{100 * leaf['success']:5.1f} % success -> {leaf['predicts']}")


if __name__ == "__main__":
    raise SystemExit(main())
