"""Raw ``fdm.run()`` rate against GliderSim's step + state read for the same substeps.

Run by hand: ``.venv/bin/python benchmarks/bench_sim.py``; writes results/benchmarks/bench_sim.json.
"""

from __future__ import annotations

from common import best_of, save

from glider_rl.dynamics.trim import trim_glide
from glider_rl.sim.simulator import GliderSim

SUBSTEPS = 12  # one 10 Hz agent step at 120 Hz
AGENT_STEPS = 3000


def main() -> None:
    sim = GliderSim()

    def reset() -> None:
        trim = trim_glide(sim, "LC2")
        sim.set_fins(trim.rcf_cmd_norm, trim.lcf_cmd_norm)

    def raw() -> None:
        reset()
        run = sim.fdm.run
        for _ in range(AGENT_STEPS * SUBSTEPS):
            run()

    def wrapped() -> None:
        reset()
        for _ in range(AGENT_STEPS):
            sim.set_fins(-0.27, -0.27)
            sim.step(SUBSTEPS)
            sim.state()

    raw_s, wrapped_s = best_of(raw), best_of(wrapped)
    frames = AGENT_STEPS * SUBSTEPS
    result = {
        "raw_frames_per_s": frames / raw_s,
        "wrapper_frames_per_s": frames / wrapped_s,
        "ratio_wrapper_over_raw": raw_s / wrapped_s,
        "substeps": SUBSTEPS,
        "agent_steps": AGENT_STEPS,
    }
    save("bench_sim", result)


if __name__ == "__main__":
    main()
