"""Full LQR glides: range, cross-track, effort and wall time per glide, with and without scheduling.

Run by hand: ``.venv/bin/python benchmarks/bench_lqr.py``; writes results/benchmarks/bench_lqr.json.
"""

from __future__ import annotations

import time

from common import save

from glider_rl.controllers.lqr import LQRConfig, make_lqr
from glider_rl.envs.glider_env import GliderEnv
from glider_rl.evaluation.rollout import fly

SEED = 0


def main() -> None:
    runs = []
    for launch in ("LC1", "LC2"):
        for condition in ("calm", "turbulence"):
            for name in ("lqr", "lqr-decoupled"):
                for scheduled in (True, False):
                    env = GliderEnv(launch=launch, condition=condition)
                    controller = make_lqr(name, launch, LQRConfig(scheduled=scheduled), sim=env.sim)
                    start = time.perf_counter()
                    summary = fly(env, controller, seed=SEED).summary
                    wall = time.perf_counter() - start
                    runs.append({"controller": name, "scheduled": scheduled, "launch": launch,
                                 "condition": condition, "wall_s": wall, **summary.as_dict()})
                    print(f"{name:<14} sched={scheduled!s:<5} {launch} {condition:<10} range {summary.range_km:6.1f} km"
                          f"  xt {summary.crosstrack_km:7.3f} km  t {summary.flight_time_s:5.0f} s"
                          f"  alpha {summary.mean_alpha_deg:5.2f}  effort {summary.fin_effort:.4f}"
                          f"  {summary.termination}  {wall:.2f} s wall")
    save("bench_lqr", {"seed": SEED, "runs": runs,
                       "mean_wall_s_per_glide": sum(r["wall_s"] for r in runs) / len(runs)})


if __name__ == "__main__":
    main()
