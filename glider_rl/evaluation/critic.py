"""What a learner's critic expects along a whole glide, against the return that followed.

A ``glider-benchmark`` trial of the Glide (its folder: ``model.zip``, ``vecnormalize.pkl``,
``result.json``) is flown from the launch on the env it trained on (its ``env_kwargs``: the
reward, the observation, the control rate), for the whole glide rather than its 120 s episodes.
At every step the critic's value ``V(s_t)`` is set beside the discounted return that followed,

    G_t = r_t + gamma G_{t+1}        (G of the last step: its reward)

with the learner's own ``gamma``, both in the reward's units (km for ``glide``; a critic trained
on VecNormalize's scaled reward is scaled back by the return's standard deviation that scaled it).
A critic that has learned the glide has ``V - G`` near 0 all the way down; where it is large the
learner's advantage estimates, and so its policy's gradient, steer by a wrong map.
:func:`value_bands` sums it up per altitude band, as ``evaluation.bands`` does the range.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from glider_rl.common.records import read_json
from glider_rl.controllers.learned import Learned, PolicyError, PolicySource, SB3Policy, load
from glider_rl.envs.glide import GlideEnv
from glider_rl.envs.glider_env import MAX_FLIGHT_TIME_S
from glider_rl.evaluation.bands import by_band, check_band_ft

TRIAL_FILES = ("model.zip", "result.json")  # vecnormalize.pkl as well where the trial normalised


def trial(folder: Path, launch: str) -> tuple[SB3Policy, dict[str, Any]]:
    """A Glide trial's policy and the ``env_kwargs`` it trained on; PolicyError naming what is missing or wrong."""
    missing = [name for name in TRIAL_FILES if not (folder / name).is_file()]
    if missing:
        raise PolicyError(f"{folder} is not a glider-benchmark trial folder (no {', '.join(missing)})")
    result = read_json(folder / "result.json", "the trial's result")
    if result.get("rung") != "Glide":
        raise PolicyError(f"{folder} trained on the {result.get('rung')!r} rung; the critic is read along a Glide")
    normalise = folder / "vecnormalize.pkl"
    learned: Learned = load(PolicySource(str(folder / "model.zip"),
                                         str(normalise) if normalise.is_file() else None), 0.0, launch)
    if not hasattr(learned.policy.model.policy, "predict_values"):
        raise PolicyError(f"{folder} is a {learned.label.upper()} trial, whose critic values actions; this reads the "
                          "state value of PPO or A2C")
    return learned.policy, dict(result.get("hyperparams", {}).get("env_kwargs") or {})


def whole_glide(env_kwargs: Mapping[str, Any], launch: str, condition: str) -> GlideEnv:
    """The Glide rung with a trial's ``env_kwargs``, flown whole from ``launch`` in ``condition``: level 0, no
    truncation before ``GliderEnv``'s 1500 s, no score to solve."""
    kwargs = dict(env_kwargs)
    glide = {**kwargs.pop("glide", {}), "level": 0.0, "episode_s": MAX_FLIGHT_TIME_S, "launches": [launch],
             "conditions": [condition], "score": False}  # at level 0 every episode starts at the launch
    return GlideEnv(glide=glide, **kwargs)


def reward_scale(policy: SB3Policy) -> float:
    """The factor from the critic's units to the reward's: VecNormalize's return standard deviation, or 1."""
    normalise = policy.normalise
    if normalise is None or not normalise.norm_reward:
        return 1.0
    return float(np.sqrt(normalise.ret_rms.var + normalise.epsilon))


def values_along(policy: SB3Policy, env: GlideEnv, seed: int = 0) -> pd.DataFrame:
    """One row per step of the deterministic policy's glide: ``t_s``, ``h_ft``, ``mach``, ``alpha_deg`` at the step's
    start, its ``reward``, the critic's ``value`` there and the discounted ``return`` that followed (reward units).
    ``attrs`` holds how the glide ended: ``termination``, ``downrange_m``, ``crossrange_m``."""
    import torch

    model, scale = policy.model, reward_scale(policy)
    obs, info = env.reset(seed=seed)
    rows, done = [], False
    while not done:
        seen = policy.normalised(obs)
        with torch.no_grad():
            value = float(model.policy.predict_values(torch.as_tensor(seen[None], dtype=torch.float32))[0, 0])
        row = {"t_s": info["time_s"], "h_ft": info["h_ft"], "mach": info["mach"], "alpha_deg": info["alpha_deg"],
               "value": value * scale}
        obs, reward, terminated, truncated, info = env.step(model.predict(seen, deterministic=True)[0])
        rows.append({**row, "reward": float(reward)})
        done = terminated or truncated
    frame = pd.DataFrame(rows)
    frame["return"] = _discounted(frame["reward"].to_numpy(), float(model.gamma))
    frame.attrs.update({k: info[k] for k in ("termination", "downrange_m", "crossrange_m")})
    return frame


def _discounted(rewards: np.ndarray, gamma: float) -> np.ndarray:
    """G_t = r_t + gamma G_{t+1}, from the last step back: the filter 1 / (1 - gamma z^-1) on reversed time."""
    from scipy.signal import lfilter

    return lfilter([1.0], [1.0, -gamma], rewards[::-1])[::-1]


def value_bands(frame: pd.DataFrame, band_ft: float = 4000.0) -> pd.DataFrame:
    """Per altitude band, from the top: the steps' time, the mean ``value`` and ``return``, and the critic's error
    ``value - return`` (mean and root mean square)."""
    check_band_ft(band_ft)
    error = frame["value"] - frame["return"]
    rows = []
    for low_ft, high_ft, group in by_band(frame.assign(error=error, squared=error ** 2), band_ft):
        rows.append({"h_low_ft": low_ft, "h_high_ft": high_ft, "steps": len(group),
                     "value_mean": group["value"].mean(), "return_mean": group["return"].mean(),
                     "error_mean": group["error"].mean(), "error_rms": math.sqrt(group["squared"].mean())})
    return pd.DataFrame(rows)
