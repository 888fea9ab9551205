"""A Stable-Baselines3 policy as a team: `LearnedTeam`, and the metadata its checkpoints carry.

    from soccer_env.match import play_match
    result = play_match("learned:runs/role_vs_chase/model.zip", "cambada", team_size=3)
    env = soccer_env.parallel_env(team_size=3, opponent="learned:runs/role_vs_chase/model.zip")

A policy trained with `training.vec_env.SoccerSB3VecEnv` (PPO, or sb3-contrib's
MaskablePPO) drives every robot of its team on every field from that robot's own
observation vector, the very vector the training env gave it (`TeamView.obs`, the team's
attacking frame, so the policy plays either side), in one batched ``predict`` over all
fields x robots:

* ``action_level="motion"``: the predicted (vx, vy, omega, kick, lob, dribble) actions are
  the team's actions.
* ``action_level="role"``: the predicted role indices (`agents.cambada.ROLES`) are executed
  by the role layer the training env used (`agents.cambada.role_layer.RoleLayer`: CAMBADA's
  world model and behaviours, with the checkpoint's ``role_auto`` and ``cambada`` options).
  A decision is held for ``role_period`` control cycles (counted per field from each
  episode start, `RoleLayer.due`), as in training. A MaskablePPO policy gets the layer's
  action masks (`agents.cambada.role_layer.role_masks`).

**Metadata.** Every checkpoint written by `save_policy` (what ``training.train`` uses)
carries a `PolicyMeta` (algorithm, action level, team sizes, role period, observation
layout, env options) as a ``soccer_env.json`` member of the zip and as a sidecar JSON
beside it (``model.zip`` -> ``model.json``). `LearnedTeam` reads it and refuses, with a
message saying what differs, a match the policy was not trained for: other team sizes,
another observation layout, or a model whose spaces disagree with the metadata.

**Partial observability.** The metadata records the ``sensing`` and ``radio`` sections of
the learner's own team (and, as a record, the training opponent's) in plain form. The
layout check compares the observation columns the env gives (`TeamView.obs_features`, with
the columns the sections add) with the trained ones: another layout (sections switched on
or off, another radio.message_dims, ...) raises, naming the sections trained under and
played under; the same layout under other parameters (field of view 90 instead of 120,
another packet loss) warns once. Checkpoints written before the sections existed were
trained with them off. At the motion level a policy trained with ``radio.message_dims = k``
returns (B, n, 6 + k) actions: its learned messages follow the motion values. At the role
level such a policy's actions are MultiDiscrete([K] + [L] * k) (a role, then k message
levels, L = ``radio.message_levels``): the team plays the role and also returns (B, n, 6 + k)
actions, the k message values (``-1 + 2 l / (L - 1)``, held with the role) after the motion
values the role layer gives, so the env broadcasts them on the team's radio.
"""

from __future__ import annotations

import dataclasses
import io
import json
import os
import pathlib
import warnings
import zipfile
from typing import Any

import numpy as np

from agents.cambada.role_layer import RoleLayer
from agents.cambada.roles import ROLES
from soccer_env.config import EnvConfig, RoleSpec
from soccer_env.plan import atomic_write
from soccer_env.teams import TeamView

META_MEMBER = "soccer_env.json"
"""Name of the metadata member inside a checkpoint zip."""
META_FORMAT = "soccer_env.learned/1"
"""Version of the metadata format itself."""
OBS_VERSION = 1
"""Version of the meaning of the per-robot observation vector (`soccer_env.observation`).
The feature names are checked too; bump this when a feature keeps its name but changes its
meaning (frame, unit, scaling), so old checkpoints are refused."""
ALGOS = ("ppo", "maskable_ppo")


@dataclasses.dataclass(frozen=True)
class PolicyMeta:
    """What a checkpoint was trained on: enough to rebuild its inputs and refuse mismatches."""

    algo: str
    """"ppo" (stable_baselines3.PPO) or "maskable_ppo" (sb3_contrib.MaskablePPO)."""
    action_level: str
    """"motion" (Box(-1, 1, (6,)) per robot) or "role" (Discrete over `agents.cambada.ROLES`)."""
    team_size: tuple[int, int]
    """(own robots, opponent robots) the policy was trained with."""
    role_period: int
    """Control cycles a role decision was held (1 at the motion level)."""
    obs_dim: int
    """Length of the per-robot observation vector."""
    obs_features: tuple[str, ...]
    """Names of its entries, in order (`soccer_env.observation.observation_features`)."""
    control_period: float
    """Control period of the training env, s."""
    obs_version: int = OBS_VERSION
    """`OBS_VERSION` at training time."""
    env_options: dict = dataclasses.field(default_factory=dict)
    """The JSON-able `EnvConfig` options of the training env (robot, field, reward, ...)."""
    num_timesteps: int = 0
    """SB3 timesteps (one per controlled robot per env step) trained when saved."""
    sensing: dict | None = None
    """The learner's own team's ``sensing`` section it was trained under, plain form
    (`soccer_env.sensing.SensingSpec.to_dict`); None: off (full information; metadata
    written before the sections existed reads None)."""
    radio: dict | None = None
    """The learner's own team's ``radio`` section (`RadioSpec.to_dict`); None: off."""
    opponent_sensing: dict | None = None
    """The training opponent's ``sensing`` section (None: off); a record, not checked."""
    opponent_radio: dict | None = None
    """The training opponent's ``radio`` section (None: off); a record, not checked."""
    format: str = META_FORMAT
    """Metadata format version."""

    def to_json(self) -> str:
        return json.dumps(dataclasses.asdict(self), indent=1)

    @classmethod
    def from_dict(cls, data: dict[str, Any], source: str = "metadata") -> PolicyMeta:
        """Parse; raises ValueError naming ``source`` for another format or missing keys."""
        if data.get("format") != META_FORMAT:
            raise ValueError(f"{source}: metadata format {data.get('format')!r}, this code reads {META_FORMAT!r}")
        names = {f.name for f in dataclasses.fields(cls)}
        missing = sorted(n for n in names if n not in data and
                         cls.__dataclass_fields__[n].default is dataclasses.MISSING
                         and cls.__dataclass_fields__[n].default_factory is dataclasses.MISSING)
        if missing:
            raise ValueError(f"{source}: metadata lacks {missing}")
        values = {k: v for k, v in data.items() if k in names}
        values["team_size"] = tuple(int(s) for s in values["team_size"])
        values["obs_features"] = tuple(values["obs_features"])
        for key in ("radio", "opponent_radio"):  # metadata from before radio.message_levels
            if isinstance(values.get(key), dict):
                values[key] = {**values[key], "message_levels": values[key].get("message_levels", 3)}
        return cls(**values)

    @classmethod
    def from_vector_env(cls, venv: Any, algo: str, env_options: dict | None = None,
                        num_timesteps: int = 0) -> PolicyMeta:
        """Metadata of a policy trained on ``venv`` (a `SoccerVectorEnv`, or a
        `SoccerSB3VecEnv` over one) for one controlled team."""
        venv = getattr(venv, "venv", venv)
        if len(venv.controlled_teams) != 1 and venv.sizes[0] != venv.sizes[1]:
            raise ValueError("controlled='both' with uneven team sizes: one policy, two layouts")
        t = venv.controlled_teams[0]
        cfg = venv.config

        def plain(section: Any) -> dict | None:
            return None if section is None else section.to_dict()

        return cls(algo=check_algo(algo, cfg.action_level), action_level=cfg.action_level,
                   team_size=(venv.sizes[t], venv.sizes[1 - t]), role_period=cfg.role.period,
                   obs_dim=venv.observer.dims[t], obs_features=tuple(f.name for f in venv.observer.features[t]),
                   control_period=cfg.control_period, env_options=dict(env_options or {}),
                   num_timesteps=int(num_timesteps), sensing=plain(cfg.sensing.of(t)), radio=plain(cfg.radio.of(t)),
                   opponent_sensing=plain(cfg.sensing.of(1 - t)), opponent_radio=plain(cfg.radio.of(1 - t)))

    @property
    def message_dims(self) -> int:
        """Learned message values after the 6 motion values of each action (``radio.message_dims``)."""
        return int((self.radio or {}).get("message_dims", 0))

    @property
    def message_levels(self) -> int:
        """Levels of each message value at the role level (``radio.message_levels``)."""
        return int((self.radio or {}).get("message_levels", 3))

    def sections_text(self) -> str:
        """The sections the policy was trained under, for messages."""
        return sections_text({"sensing": self.sensing, "radio": self.radio})


def check_algo(algo: str, action_level: str) -> str:
    """Validate an algorithm name for an action level (MaskablePPO needs the role level)."""
    if algo not in ALGOS:
        raise ValueError(f"algo must be one of {ALGOS}, got {algo!r}")
    if algo == "maskable_ppo" and action_level != "role":
        raise ValueError("maskable_ppo needs action_level='role' (the motion level has no discrete actions to mask)")
    return algo


def algo_class(algo: str) -> type:
    """The SB3 class of an algorithm name."""
    if algo == "maskable_ppo":
        from sb3_contrib import MaskablePPO

        return MaskablePPO
    if algo == "ppo":
        from stable_baselines3 import PPO

        return PPO
    raise ValueError(f"algo must be one of {ALGOS}, got {algo!r}")


def sidecar_path(path: str | os.PathLike) -> pathlib.Path:
    """The sidecar JSON of a checkpoint: ``model.zip`` -> ``model.json``."""
    return pathlib.Path(path).with_suffix(".json")


def save_policy(model: Any, path: str | os.PathLike, meta: PolicyMeta) -> pathlib.Path:
    """Save an SB3 ``model`` to ``path`` (.zip) with ``meta`` inside (member `META_MEMBER`)
    and as the sidecar JSON, both written atomically. Returns the zip path."""
    path = pathlib.Path(path)
    if path.suffix != ".zip":
        raise ValueError(f"checkpoint path must end in .zip, got {path}")
    path.parent.mkdir(parents=True, exist_ok=True)
    meta = dataclasses.replace(meta, num_timesteps=int(model.num_timesteps))
    buf = io.BytesIO()
    model.save(buf, exclude=["_last_obs", "_last_original_obs", "_last_episode_starts"])  # env state
    with zipfile.ZipFile(buf, mode="a") as archive:
        archive.writestr(META_MEMBER, meta.to_json())
    atomic_write(path, buf.getvalue())
    atomic_write(sidecar_path(path), meta.to_json().encode())
    return path


def load_meta(path: str | os.PathLike) -> PolicyMeta:
    """The `PolicyMeta` of a checkpoint: its zip member, else its sidecar JSON.

    Raises:
        FileNotFoundError: no such checkpoint.
        ValueError: no metadata (a model not saved by `save_policy`), or another format.
    """
    path = pathlib.Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no checkpoint at {path}")
    with zipfile.ZipFile(path) as archive:
        if META_MEMBER in archive.namelist():
            return PolicyMeta.from_dict(json.loads(archive.read(META_MEMBER)), str(path))
    side = sidecar_path(path)
    if side.is_file():
        return PolicyMeta.from_dict(json.loads(side.read_text()), str(side))
    raise ValueError(f"{path} has no soccer_env metadata (no {META_MEMBER} member, no {side.name}); save models "
                     "with agents.learned.save_policy (training.train does) or write that sidecar from "
                     "PolicyMeta.from_vector_env(training_env, algo).to_json()")


def check_model(model: Any, meta: PolicyMeta, source: str) -> None:
    """Raise ValueError if the model's spaces disagree with its metadata."""
    import gymnasium

    obs_shape = tuple(model.observation_space.shape or ())
    if obs_shape != (meta.obs_dim,):
        raise ValueError(f"{source}: model observation shape {obs_shape} != metadata ({meta.obs_dim},)")
    space = model.action_space
    if meta.action_level == "role":
        auto = role_spec(meta).auto
        want = len(ROLES) + auto
        k = meta.message_dims
        if k:
            nvec = [want] + [meta.message_levels] * k
            if not isinstance(space, gymnasium.spaces.MultiDiscrete) or list(space.nvec) != nvec:
                raise ValueError(f"{source}: role-level metadata wants MultiDiscrete({nvec}) (role_auto={auto}, "
                                 f"radio.message_dims={k}, radio.message_levels={meta.message_levels}), the model's "
                                 f"action space is {space}")
        elif not isinstance(space, gymnasium.spaces.Discrete) or int(space.n) != want:
            raise ValueError(f"{source}: role-level metadata wants Discrete({want}) (role_auto="
                             f"{auto}), the model's action space is {space}")
    if meta.action_level == "motion":
        if not isinstance(space, gymnasium.spaces.Box):
            raise ValueError(f"{source}: motion-level metadata but the model's action space is {space}")
        want = (6 + meta.message_dims,)
        if tuple(space.shape) != want:
            raise ValueError(f"{source}: motion-level metadata wants Box{want} (radio.message_dims="
                             f"{meta.message_dims}), the model's action space is {space}")


def sections_text(sections: dict | None) -> str:
    """``sensing ... , radio ...`` of a `TeamView.sections` / metadata dict, for messages."""
    if sections is None:
        return "unknown sections"
    return ", ".join(f"{name} " + ("off" if sections.get(name) is None else json.dumps(sections[name]))
                     for name in ("sensing", "radio"))


def _plain(value: Any) -> Any:
    """JSON round trip: a section as a checkpoint stores it (lists, not tuples)."""
    return json.loads(json.dumps(value))


_ROLE_OPTIONS = ("robot", "role", "role_period", "role_auto", "cambada")


def role_spec(meta: PolicyMeta) -> RoleSpec:
    """The role level a checkpoint was trained at (`RoleSpec`; ``period`` from the metadata),
    from its env options in either spelling (``role={...}`` or the flat shortcuts)."""
    return dataclasses.replace(_role_config(meta).role, period=int(meta.role_period))


def _role_config(meta: PolicyMeta) -> EnvConfig:
    opts = {k: v for k, v in meta.env_options.items() if k in _ROLE_OPTIONS}
    return EnvConfig.from_dict(opts | {"action_level": "role"})


class LearnedTeam:
    """A TeamPolicy that plays an SB3 checkpoint (see module docstring).

    Args:
        path: the checkpoint zip (written by `save_policy` / ``training.train``).
        deterministic: play the policy's most likely action (else sample; samples draw from
            torch's global RNG).
        device: torch device of the policy.
        torch_threads: set ``torch.set_num_threads`` to this at load (None leaves it): small
            MLPs run fastest on one thread, and torch's pool competes with MuJoCo's for cores.

    Raises:
        FileNotFoundError, ValueError: no checkpoint, no or mismatched metadata (at load);
        ValueError at `reset` / `act` for a match the policy was not trained for.
    """

    def __init__(self, path: str | os.PathLike, deterministic: bool = True, device: str = "cpu",
                 torch_threads: int | None = 1) -> None:
        self.path = pathlib.Path(path)
        self.deterministic, self.device = deterministic, device
        if torch_threads is not None:
            import torch

            torch.set_num_threads(torch_threads)
        self.meta = load_meta(self.path)
        self.model = algo_class(self.meta.algo).load(str(self.path), device=device)
        check_model(self.model, self.meta, str(self.path))
        self._setup()

    @classmethod
    def from_model(cls, model: Any, meta: PolicyMeta, deterministic: bool = True, name: str = "model") -> LearnedTeam:
        """A LearnedTeam over an SB3 model in memory (e.g. the one being trained)."""
        team = cls.__new__(cls)
        team.path = pathlib.Path(name)
        team.deterministic, team.device = deterministic, str(model.device)
        team.meta, team.model = meta, model
        check_model(model, meta, name)
        team._setup()
        return team

    def load(self, path: str | os.PathLike) -> None:
        """Swap in the weights of another checkpoint with the same metadata (self-play pools);
        per-match state (held roles, the CAMBADA layer) is kept."""
        meta = load_meta(path)
        self._check_same(meta, str(path))
        self.model.set_parameters(str(path), exact_match=True, device=self.device)
        self.path = pathlib.Path(path)
        self.meta = meta

    def _check_same(self, meta: PolicyMeta, source: str) -> None:
        keys = ("algo", "action_level", "team_size", "role_period", "obs_dim", "obs_features", "obs_version",
                "sensing", "radio")  # metadata without the sections reads None (off) for both
        diff = [k for k in keys if getattr(meta, k) != getattr(self.meta, k)]
        if self.role_level:
            theirs, ours = role_spec(meta), role_spec(self.meta)
            if theirs != ours:
                diff.append(f"role options ({theirs} vs {ours})")
        if diff:
            raise ValueError(f"{source}: differs from the loaded policy in {diff}")

    def _setup(self) -> None:
        m = self.meta
        if m.obs_version != OBS_VERSION:
            raise ValueError(f"{self.path}: trained on observation layout version {m.obs_version}, this soccer_env "
                             f"builds version {OBS_VERSION}; retrain the policy")
        self.role_level = m.action_level == "role"
        self.masked = m.algo == "maskable_ppo"
        self._checked = False
        self._warned: set[str] = set()
        self.layer: RoleLayer | None = None
        if self.role_level:
            cfg = _role_config(m)
            self.layer = RoleLayer(dataclasses.replace(cfg.role, period=int(m.role_period)), cfg.robot)

    @property
    def auto(self) -> bool:
        """The policy has the "auto" action (keep CAMBADA's own choice)."""
        return self.layer is not None and self.layer.auto

    @property
    def decisions(self) -> np.ndarray:
        """Role decisions taken so far, per action index (ROLES, then "auto"), over all matches."""
        return self.layer.decisions if self.layer is not None else np.zeros(0, dtype=np.int64)

    @property
    def sections_needed(self) -> dict[str, dict | None] | None:
        """The sections this policy's side needs when the caller gives none: its trained
        ``sensing`` and ``radio`` sections at full information (360 deg, no noise, unlimited
        range, no occlusion; every packet arrives, no latency), so it plays with the
        observation layout it was trained on (`soccer_env.teams.fill_sections`). None for a
        policy trained with both sections off."""
        m = self.meta
        if m.sensing is None and m.radio is None:
            return None
        sensing = None if m.sensing is None else dict(m.sensing) | {
            "fov": 360.0, "range": "inf", "noise_base": 0.0, "noise_per_m": 0.0, "occlusion": False}
        radio = None if m.radio is None else dict(m.radio) | {"quality": 1.0, "latency": 0.0}
        return {"sensing": sensing, "radio": radio}

    def _is_full_information(self, sections: dict) -> bool:
        """``sections`` (a view's plain form) are `sections_needed` (perfect sensing, lossless radio)."""
        from soccer_env.sensing import RadioSpec, SensingSpec

        needed = self.sections_needed or {}
        for name, cls in (("sensing", SensingSpec), ("radio", RadioSpec)):
            want, got = needed.get(name), sections.get(name)
            if (want is None) != (got is None):
                return False
            if want is not None and _plain(cls(**want).to_dict()) != _plain(got):
                return False
        return True

    def roles_now(self) -> Any:
        """At the role level the roles played this cycle (`RoleLayer.roles_now`, for the
        role-level coordination figure); None for a motion-level policy."""
        return self.layer.roles_now() if self.layer is not None else None

    # ------------------------------------------------------------------ TeamPolicy
    def reset(self, seed: int | None, team: str, sizes: tuple[int, int], num_fields: int) -> None:
        """Prepare a match; raises ValueError if ``sizes`` are not the trained (own, opponent)."""
        sizes = (int(sizes[0]), int(sizes[1]))
        if sizes != tuple(self.meta.team_size):
            n, m = self.meta.team_size
            raise ValueError(f"{self.path}: policy trained for {n}v{m} (own v opponent robots), "
                             f"this match is {sizes[0]}v{sizes[1]} for {team}")
        self.B, self.n = num_fields, sizes[0]
        self._checked = False
        self._message = np.zeros((num_fields, sizes[0], self.meta.message_dims))
        if self.layer is not None:
            self.layer.reset(seed, team, sizes, num_fields)

    def act(self, view: TeamView) -> np.ndarray:
        """(B, n, 6) motion actions for every robot on every field ((B, n, 6 + k) with k =
        radio.message_dims learned message values; at the role level the values of the held
        decision's levels)."""
        if not self._checked:
            self._check_view(view)
        if not self.role_level:
            obs = view.obs.reshape(-1, self.meta.obs_dim)
            actions, _ = self.model.predict(obs, deterministic=self.deterministic)
            return np.asarray(actions, dtype=np.float64).reshape(view.num_fields, view.n, -1)
        layer = self.layer
        due = layer.due(view)
        if due.any():
            obs = view.obs[due].reshape(-1, self.meta.obs_dim)
            kwargs = {}
            k = self.meta.message_dims
            if self.masked:
                masks = layer.action_mask(view)[due].reshape(len(obs), -1)
                if k:  # MultiDiscrete: every message level is available
                    masks = np.concatenate([masks, np.ones((len(obs), k * self.meta.message_levels), bool)], axis=1)
                kwargs["action_masks"] = masks
            actions, _ = self.model.predict(obs, deterministic=self.deterministic, **kwargs)
            actions = np.asarray(actions, dtype=np.int64)
            if k:
                levels = actions.reshape(-1, view.n, 1 + k)[..., 1:]
                self._message[due] = -1.0 + 2.0 * levels / (self.meta.message_levels - 1)
                actions = actions[..., 0]
            layer.decide(actions.reshape(-1, view.n), fields=due)
        if self.meta.message_dims:
            return np.concatenate([layer.act(view), self._message], axis=-1)
        return layer.act(view)

    def _check_view(self, view: TeamView) -> None:
        """Observation layout of the first view against the metadata: the layout the env
        gives (``view.obs_features``, including the columns of the sensing and radio sections)
        must be the trained one; sections that keep the layout but differ from the trained
        ones (another field of view, packet loss, ...) give one warning."""
        from soccer_env.config import RulesSpec
        from soccer_env.observation import observation_features

        if not hasattr(self, "B"):
            raise RuntimeError("LearnedTeam.act before reset")
        if view.num_fields != self.B or view.n != self.n:
            raise ValueError(f"{self.path}: reset for {self.B} fields x {self.n} robots, the view has "
                             f"{view.num_fields} x {view.n}")
        names = getattr(view, "obs_features", None)
        if names is None:  # a view that does not say: the full-information layout
            names = tuple(f.name for f in observation_features(view.field, RulesSpec(), view.n, view.m))
        names = tuple(names)
        sections = getattr(view, "sections", None)
        dim = view.obs.shape[-1]
        if dim != self.meta.obs_dim or names != tuple(self.meta.obs_features):
            first = next((i for i, (a, b) in enumerate(zip(names, self.meta.obs_features)) if a != b),
                         min(len(names), len(self.meta.obs_features)))
            ours, theirs = self.meta.obs_features, names
            detail = (f"trained {ours[first]!r}" if first < len(ours) else "trained: no column") + ", playing " + (
                repr(theirs[first]) if first < len(theirs) else "no column")
            raise ValueError(f"{self.path}: observation layout differs from training (length {dim} vs "
                             f"{self.meta.obs_dim}; first difference at index {first}: {detail}); trained under "
                             f"{self.meta.sections_text()}, playing {view.team} under {sections_text(sections)}")
        if sections is not None:
            trained = {"sensing": self.meta.sensing, "radio": self.meta.radio}
            differ = [k for k in ("sensing", "radio") if _plain(sections.get(k)) != _plain(trained[k])]
            if differ and self._is_full_information(sections):
                differ = []  # its own full-information sections (`sections_needed`): nothing to warn about
            key = json.dumps(_plain(sections), sort_keys=True)
            if differ and key not in self._warned:
                self._warned.add(key)
                warnings.warn(f"{self.path}: playing {view.team} under other {' and '.join(differ)} parameters than "
                              f"trained (same observation layout): trained under {self.meta.sections_text()}, "
                              f"playing under {sections_text(sections)}", stacklevel=3)
        if abs(view.dt - self.meta.control_period) > 1e-9:
            warnings.warn(f"{self.path}: trained with control period {self.meta.control_period} s, "
                          f"playing at {view.dt} s", stacklevel=3)
        self._checked = True


SHIPPED = pathlib.Path(__file__).parent / "policies"
"""Policies shipped with the package (`shipped_policy`)."""


def shipped_policy(name: str = "role_5v5_vs_chase") -> pathlib.Path:
    """Path of a checkpoint shipped in ``agents/policies`` (``make_team("shipped")`` plays the
    default one: role level on top of CAMBADA (``role_auto``), 5v5, MaskablePPO trained 4M
    robot decisions against chase with ``training/configs/role_5v5_vs_chase.yaml``; the
    others: ``role_3v3_vs_chase``, ``role_3v3_vs_cambada``)."""
    path = SHIPPED / f"{name}.zip"
    if not path.exists():
        known = sorted(p.stem for p in SHIPPED.glob("*.zip"))
        raise ValueError(f"no shipped policy {name!r}; shipped: {known}")
    return path


def team_from_spec(path: str = "") -> LearnedTeam:
    """``make_team("learned:path/to/model.zip")``."""
    if not path:
        raise ValueError("give the checkpoint: 'learned:path/to/model.zip'")
    return LearnedTeam(path)


def shipped_team(name: str = "") -> LearnedTeam:
    """``make_team("shipped")`` / ``make_team("shipped:role_3v3_vs_chase")``: a shipped policy."""
    return LearnedTeam(shipped_policy(name or "role_5v5_vs_chase"))


__all__ = ["LearnedTeam", "shipped_policy", "SHIPPED", "PolicyMeta", "save_policy", "load_meta", "atomic_write", "OBS_VERSION"]
