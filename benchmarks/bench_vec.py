"""Env steps per second of SB3's ``SubprocVecEnv`` with 2 envs against one env, interleaved.

Run by hand: ``.venv/bin/python benchmarks/bench_vec.py``; writes results/benchmarks/bench_vec.json.
Both sides step the Stabilise rung (``glider_rl/VTailGlider-Stabilise-v0``) at curriculum level 0
with LC2's trimmed fins, so every episode glides its full 90 s and resets itself, for the same
number of env steps per env; one
env runs in this process (``DummyVecEnv``, as SB3 wraps a single env), the two in worker
processes. The ratio is the pair's env steps per second over the single env's: what a learner
collecting from two envs gains on a 2-core machine.

Beside it, the cost of one of ``SubprocVecEnv``'s round trips with no work in it (``get_attr`` of
both workers, the pipes and pickling a step uses): a step of the pair takes at least one env's
step plus that, so ``ratio_ceiling`` = 2 t_one / (t_one + t_ipc) bounds the ratio from above.
"""

from __future__ import annotations

import numpy as np
from common import interleaved, save
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

import glider_rl
from glider_rl.dynamics.trim import trim_glide
from glider_rl.sim.simulator import GliderSim

STEPS = 3_000  # per env: over three episodes, so the resets are in it
ROUNDS = 5


def _stepper(vec, steps: int, fins: tuple[float, float]):
    action = np.tile(np.array(fins, dtype=np.float32), (vec.num_envs, 1))

    def run() -> None:
        vec.reset()
        for _ in range(steps):
            vec.step(action)

    return run


def _round_trips(vec, calls: int):
    def run() -> None:
        for _ in range(calls):
            vec.get_attr("render_mode")

    return run


def main() -> None:
    trim = trim_glide(GliderSim(), "LC2")
    fins = (trim.rcf_cmd_norm, trim.lcf_cmd_norm)
    kwargs = {"stabilise": {"level": 0.0}, "initial_fins": fins}
    one = make_vec_env(glider_rl.STABILISE_ENV_ID, n_envs=1, seed=0, vec_env_cls=DummyVecEnv, env_kwargs=kwargs)
    two = make_vec_env(glider_rl.STABILISE_ENV_ID, n_envs=2, seed=0, vec_env_cls=SubprocVecEnv, env_kwargs=kwargs)
    try:
        best = interleaved({"one": _stepper(one, STEPS, fins), "two": _stepper(two, STEPS, fins),
                            "ipc": _round_trips(two, STEPS)}, ROUNDS)
    finally:
        two.close()
    t_one, t_ipc = best["one"] / STEPS, best["ipc"] / STEPS
    save("bench_vec", {
        "one_env_steps_per_s": STEPS / best["one"],
        "subproc_2_env_steps_per_s": 2 * STEPS / best["two"],
        "ratio_two_over_one": 2 * best["one"] / best["two"],
        "ipc_round_trip_us": t_ipc * 1e6,
        "ratio_ceiling": 2 * t_one / (t_one + t_ipc),
        "steps_per_env": STEPS,
        "rounds": ROUNDS,
    })


if __name__ == "__main__":
    main()
