"""A learned controller from a file or a module, with the env it was trained on: ``glider-compare --policy``.

Three kinds of source (a shipped policy by name, e.g. ``ddpg_lc1``, is the first kind):

- a ``glider-train`` checkpoint (``.pt``): the actor, and the observation mode and control rate
  stored with it (older checkpoints: ``state`` at 10 Hz, the only ones ``glider-train`` writes);
  one trained with ``"action": "commands"`` flies over its inner loop, ``lqr-glide`` for the
  launch (``controllers.commanded``);
- a Stable-Baselines3 model (``.zip``): the algorithm is read from the zip's saved data (TD3, SAC,
  DDPG, PPO, A2C), the observation mode from its observation space (the shape and bounds of one
  of GliderEnv's twelve: ``state``, ``extended`` or ``navigation``, with or without the position, with or without
  the low altitude), the control
  rate from ``control_hz`` (SB3 does not store it), else from a ``glider-benchmark`` trial's ``result.json``
  beside the zip (its ``env_kwargs``), else 10 Hz; ``vecnormalize`` applies the statistics a
  ``VecNormalize`` wrapper saved during training;
- ``module:attr``: a :class:`~glider_rl.controllers.policy.Policy`, a class or a factory returning one, with
  the current directory importable.

A model whose spaces do not match GliderEnv is refused (:class:`PolicyError`) before anything flies.
"""

from __future__ import annotations

import importlib
import importlib.util
import itertools
import json
import re
import sys
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from glider_rl.common.records import read_json
from glider_rl.controllers.policy import Policy
from glider_rl.envs.glider_env import CONTROL_HZ, GliderEnv
from glider_rl.envs.observations import OBSERVATIONS, check_observation
from glider_rl.sim.assets import policies_dir, shipped_policies

SB3_ALGORITHMS = ("TD3", "SAC", "DDPG", "PPO", "A2C")
LABEL_PATTERN = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


class PolicyError(ValueError):
    """A policy that cannot be loaded, or that was trained for another env."""


@dataclass(frozen=True)
class PolicySource:
    """What ``--policy`` and its options name; picklable, so each worker loads the policy itself."""

    spec: str
    vecnormalize: str | None = None
    observation: str | None = None  # None: from the model (its spaces or its checkpoint)
    control_hz: float | None = None  # None: from the checkpoint, else the env's default
    exclude_position: bool | None = None


@dataclass
class Learned:
    """A loaded learned controller, its default label and the env options it needs."""

    policy: Policy
    label: str
    env: dict[str, Any] = field(default_factory=dict)  # GliderEnv keywords: observation, control_hz, ...


def load(source: PolicySource, course_deg: float, launch: str = "LC1") -> Learned:
    """Load ``source`` to fly from ``launch`` (its course ``course_deg``); raises PolicyError (or CheckpointError for
    a damaged .pt) naming the problem."""
    spec = source.spec
    if spec in shipped_policies():
        spec = str(policies_dir() / f"{spec}.pt")
    if spec.endswith(".zip"):
        learned = _sb3(source)
    elif spec.endswith(".pt"):
        learned = _checkpoint(spec, course_deg, launch)
    elif ":" in spec:
        learned = _module(spec)
    else:
        raise PolicyError(f"policy {spec!r}: expected a .pt checkpoint, an SB3 .zip or module:attr")
    if source.vecnormalize is not None and not spec.endswith(".zip"):
        raise PolicyError("--vecnormalize applies to a Stable-Baselines3 .zip model only")
    overrides = {"observation": source.observation, "control_hz": source.control_hz,
                 "exclude_position": source.exclude_position}
    learned.env.update({k: v for k, v in overrides.items() if v is not None})
    _check_env_options(learned.env)
    return learned


def _check_env_options(options: dict[str, Any]) -> None:
    try:
        check_observation(options.get("observation", "state"))
        GliderEnv(max_flight_time_s=1.0, **options).close()
    except ValueError as error:
        raise PolicyError(str(error)) from None


# ----------------------------------------------------------------------------- glider-train checkpoints
def _checkpoint(spec: str, course_deg: float, launch: str) -> Learned:
    from glider_rl.rl.ddpg import DDPGPolicy, load_checkpoint

    state = load_checkpoint(spec)  # read once: the actor and the env it was trained on
    policy: Policy = DDPGPolicy.from_checkpoint(state, spec, course_deg)
    if state.get("action", "fins") == "commands":  # a heading and an alpha for the LQR (controllers.commanded)
        from glider_rl.controllers.commanded import CommandedPolicy, commanded_flight

        policy = CommandedPolicy(policy, commanded_flight(launch))
    env = dict(state.get("env", {"observation": "state", "control_hz": CONTROL_HZ}))
    return Learned(policy, "ddpg", env)  # the agent of glider_rl.rl.ddpg, TD3 options or not


# ----------------------------------------------------------------------------- Stable-Baselines3
class SB3Policy:
    """A Stable-Baselines3 model as a Policy: deterministic actions, observations normalised if trained so."""

    def __init__(self, model: Any, normalise: Any = None) -> None:
        self.model, self.normalise = model, normalise

    def reset(self) -> None:
        """Stateless."""

    def normalised(self, obs: np.ndarray) -> np.ndarray:
        """What the model reads: ``obs`` through the saved VecNormalize statistics, or as it is without them."""
        return obs if self.normalise is None else self.normalise.normalize_obs(obs)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.model.predict(self.normalised(obs), deterministic=True)[0]


def sb3_algorithm(path: str) -> str:
    """The algorithm that saved an SB3 zip, from its ``data`` (the policy class's module and the algorithm's fields)."""
    try:
        with zipfile.ZipFile(path) as archive:
            data = json.loads(archive.read("data"))
    except (zipfile.BadZipFile, KeyError, ValueError, OSError) as error:
        raise PolicyError(f"policy {path} is not a Stable-Baselines3 model: {error}") from None
    module = str(data.get("policy_class", {}).get("__module__", ""))
    parts = module.split(".")
    family = parts[1] if len(parts) > 2 and parts[0] == "stable_baselines3" else ""
    if family == "sac":
        return "SAC"
    if family == "td3":  # DDPG is TD3 with one critic update per actor update and no target smoothing
        return "DDPG" if data.get("policy_delay") == 1 and data.get("target_noise_clip") == 0.0 else "TD3"
    if family in ("common", "ppo", "a2c") and "n_steps" in data:
        return "PPO" if "clip_range" in data else "A2C"
    raise PolicyError(f"policy {path} was saved by {module or 'an unknown class'}; glider-compare reads "
                      f"Stable-Baselines3 {', '.join(SB3_ALGORITHMS)} models")


def _sb3(source: PolicySource) -> Learned:
    path = source.spec
    if not Path(path).is_file():
        raise PolicyError(f"policy {path} does not exist")
    try:
        import stable_baselines3 as sb3
        from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize
    except ImportError:
        raise PolicyError("an SB3 .zip needs Stable-Baselines3: pip install 'glider-rl[sb3]'") from None
    algorithm = sb3_algorithm(path)
    model = getattr(sb3, algorithm).load(path, device="cpu")
    env = {**_env_for_spaces(path, model.observation_space, model.action_space), **_trial_rate(path)}
    if source.observation is not None:
        env["observation"] = source.observation
    normalise = None
    if source.vecnormalize is not None:
        if not Path(source.vecnormalize).is_file():
            raise PolicyError(f"--vecnormalize {source.vecnormalize} does not exist")
        venv = DummyVecEnv([lambda: GliderEnv(max_flight_time_s=1.0, **env)])
        try:
            normalise = VecNormalize.load(source.vecnormalize, venv)
        except (ValueError, AssertionError, EOFError, TypeError, AttributeError) as error:
            raise PolicyError(f"--vecnormalize {source.vecnormalize}: {error}") from None
        normalise.training = False
    return Learned(SB3Policy(model, normalise), algorithm.lower(), env)


def _trial_rate(path: str) -> dict[str, float]:
    """``{"control_hz": ...}`` from the ``result.json`` that ``glider-benchmark`` writes beside a trial's model, where
    its ``env_kwargs`` set one (a policy that acts at 5 Hz flown at 10 would fly another controller); else empty."""
    record = Path(path).with_name("result.json")
    if not record.is_file():
        return {}
    try:
        kwargs = read_json(record, "the file").get("hyperparams", {}).get("env_kwargs") or {}
    except (ValueError, OSError, AttributeError) as error:
        raise PolicyError(f"{record} beside policy {path} is not a glider-benchmark result: {error}") from None
    return {"control_hz": float(kwargs["control_hz"])} if "control_hz" in kwargs else {}


def _env_for_spaces(path: str, observation_space: Any, action_space: Any) -> dict[str, Any]:
    """GliderEnv's options whose spaces are the model's; PolicyError if none are."""
    if getattr(action_space, "shape", None) != (2,) or not (np.allclose(action_space.low, -1.0)
                                                           and np.allclose(action_space.high, 1.0)):
        raise PolicyError(f"policy {path} acts in {action_space}, not GliderEnv's Box(-1, 1, (2,)) fin commands")
    candidates = []
    for observation, exclude, low in itertools.product(OBSERVATIONS, (False, True), (False, True)):
        options = {"observation": observation, "exclude_position": exclude, "low_altitude": low}
        space = GliderEnv(max_flight_time_s=1.0, **options).observation_space
        candidates.append(f"{space.shape} ({observation}{', no position' if exclude else ''}"
                          f"{', low altitude' if low else ''})")
        if (space.shape == getattr(observation_space, "shape", None)
                and np.allclose(space.low, observation_space.low)
                and np.allclose(space.high, observation_space.high)):
            return options
    raise PolicyError(f"policy {path} observes {observation_space}, which is none of GliderEnv's observation "
                      f"spaces: {'; '.join(candidates)}")


# ----------------------------------------------------------------------------- module:attr
def _module(spec: str) -> Learned:
    module, _, attr = spec.partition(":")
    if "" not in sys.path and str(Path.cwd()) not in sys.path:
        sys.path.insert(0, str(Path.cwd()))  # as `python -m` would: the user's own module beside them
    try:
        obj = getattr(importlib.import_module(module), attr)
    except SyntaxError as error:
        raise PolicyError(f"cannot import policy {spec!r}: syntax error in {error.filename} line {error.lineno}: "
                          f"{error.msg}") from None
    except (Exception, SystemExit) as error:  # a user's module may raise anything (or exit) as it is imported
        raise PolicyError(f"cannot import policy {spec!r}: {_described(error)}") from None
    # a class (which passes the protocol check itself) or a factory is called; an instance is used as it is
    try:
        policy = obj() if isinstance(obj, type) or (callable(obj) and not isinstance(obj, Policy)) else obj
    except (Exception, SystemExit) as error:
        raise PolicyError(f"policy {spec!r} could not be built: {_described(error)}") from None
    if not isinstance(policy, Policy):
        raise PolicyError(f"{spec} is not a Policy (needs reset() and __call__(obs) -> action)")
    return Learned(policy, attr.lower())


def _described(error: BaseException) -> str:
    if isinstance(error, SystemExit):
        return f"it called sys.exit({error.code!r})"
    return f"{type(error).__name__}: {error}"


def source_digests(source: PolicySource) -> dict[str, str | None]:
    """Content hashes of what a policy source loads: the model file, the VecNormalize file, a module's source.

    A resumed comparison compares them, so that a checkpoint overwritten in place is not mixed into
    the runs of the one it replaced.
    """
    from glider_rl.sim.assets import file_digest

    spec = source.spec
    if spec in shipped_policies():
        spec = str(policies_dir() / f"{spec}.pt")
    if ":" in spec and not spec.endswith((".pt", ".zip")):
        found = importlib.util.find_spec(spec.partition(":")[0])
        model = file_digest(found.origin) if found is not None and found.origin and Path(found.origin).is_file() \
            else None
    else:
        model = file_digest(spec) if Path(spec).is_file() else None
    normalise = file_digest(source.vecnormalize) if source.vecnormalize and Path(source.vecnormalize).is_file() \
        else None
    return {"policy_sha256": model, "vecnormalize_sha256": normalise}


def check_label(label: str, taken: tuple[str, ...]) -> str:
    """A controller label for tables and file names: letters, digits, ``_ . -``, not a built-in's name."""
    if not LABEL_PATTERN.match(label):
        raise PolicyError(f"--label {label!r}: use letters, digits and _ . - (it names files)")
    if label in taken:
        raise PolicyError(f"--label {label!r} is a built-in controller's name; choose another")
    return label
