"""``env.step`` at 10 Hz against raw ``fdm.run()`` for the same 12 substeps, on the same glide.

Run by hand: ``.venv/bin/python benchmarks/bench_env.py``; writes results/benchmarks/bench_env.json.
Both loops fly the trimmed LC2 fins from the same reset, so JSBSim does identical work and
the difference is the env's Python overhead (action check, state read, reward, info).
"""

from __future__ import annotations

import numpy as np
from common import best_of, save

from glider_rl.dynamics.trim import trim_glide
from glider_rl.envs.glider_env import GliderEnv

AGENT_STEPS = 1500  # 150 s: the open-loop Dutch roll diverges later (glider-trim)


def main() -> None:
    env = GliderEnv(launch="LC2", reward="paper")
    trim = trim_glide(env.sim, "LC2")
    fins = np.array([trim.rcf_cmd_norm, trim.lcf_cmd_norm], dtype=np.float32)
    env = GliderEnv(launch="LC2", reward="paper", initial_fins=(trim.rcf_cmd_norm, trim.lcf_cmd_norm))

    def raw() -> None:
        env.reset(seed=0)
        run, substeps = env.sim.fdm.run, env.substeps
        for _ in range(AGENT_STEPS):
            env.sim.set_fins(trim.rcf_cmd_norm, trim.lcf_cmd_norm)
            for _ in range(substeps):
                run()

    def stepped() -> None:
        env.reset(seed=0)
        for _ in range(AGENT_STEPS):
            _, _, terminated, truncated, _ = env.step(fins)
            if terminated or truncated:
                raise RuntimeError("the benchmark glide ended early; shorten AGENT_STEPS")

    raw_s, env_s = best_of(raw), best_of(stepped)
    save("bench_env", {
        "raw_agent_steps_per_s": AGENT_STEPS / raw_s,
        "env_steps_per_s": AGENT_STEPS / env_s,
        "ratio_env_over_raw": raw_s / env_s,
        "overhead_us_per_step": (env_s - raw_s) / AGENT_STEPS * 1e6,
        "substeps": env.substeps,
        "agent_steps": AGENT_STEPS,
    })


if __name__ == "__main__":
    main()
