"""``env.step`` at 10 Hz against raw ``fdm.run()`` for the same 12 substeps, on the same glide, interleaved.

Run by hand: ``.venv/bin/python benchmarks/bench_env.py``; writes results/benchmarks/bench_env.json.
Both loops fly the trimmed LC2 fins from the same reset, so JSBSim does identical work and
the difference is the env's Python overhead (action check, state read, termination, reward,
observation, info). The two sides alternate, round by round; the best of each is kept.
"""

from __future__ import annotations

import numpy as np
from common import interleaved, save

from glider_rl.dynamics.trim import trim_glide
from glider_rl.envs.glider_env import GliderEnv

AGENT_STEPS = 1500  # 150 s: the open-loop Dutch roll diverges later (glider-trim)
ROUNDS = 9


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

    best = interleaved({"raw": raw, "env": stepped}, ROUNDS)
    save("bench_env", {
        "raw_agent_steps_per_s": AGENT_STEPS / best["raw"],
        "env_steps_per_s": AGENT_STEPS / best["env"],
        "ratio_env_over_raw": best["raw"] / best["env"],
        "overhead_us_per_step": (best["env"] - best["raw"]) / AGENT_STEPS * 1e6,
        "substeps": env.substeps,
        "agent_steps": AGENT_STEPS,
        "rounds": ROUNDS,
    })


if __name__ == "__main__":
    main()
