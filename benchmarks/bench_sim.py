"""Raw ``fdm.run()`` rate against GliderSim's step + state read for the same substeps.

Run by hand: ``.venv/bin/python benchmarks/bench_sim.py``; writes results/benchmarks/bench_sim.json.
"""

from __future__ import annotations

import json
import platform
import time
from pathlib import Path

import jsbsim

from glider_rl.sim import GliderSim
from glider_rl.trim import trim_glide

SUBSTEPS = 12  # one 10 Hz agent step at 120 Hz
AGENT_STEPS = 3000
REPEATS = 5


def _best_of(fn) -> float:
    best = float("inf")
    for _ in range(REPEATS):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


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

    raw_s, wrapped_s = _best_of(raw), _best_of(wrapped)
    frames = AGENT_STEPS * SUBSTEPS
    result = {
        "raw_frames_per_s": frames / raw_s,
        "wrapper_frames_per_s": frames / wrapped_s,
        "ratio_wrapper_over_raw": raw_s / wrapped_s,
        "substeps": SUBSTEPS,
        "agent_steps": AGENT_STEPS,
        "jsbsim": jsbsim.__version__,
        "python": platform.python_version(),
        "machine": platform.machine(),
    }
    out = Path(__file__).resolve().parents[1] / "results" / "benchmarks" / "bench_sim.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(result, indent=2) + "\n")
    tmp.replace(out)
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
