"""The range limit: IPOPT solve time per launch and wind, and the mesh-refinement check (N against 2N).

Run by hand: ``.venv/bin/python benchmarks/bench_optimal.py``; writes results/benchmarks/bench_optimal.json.
Every solve is fresh (no cache); the polar comes from the cache (about 1 s to compute once).
"""

from __future__ import annotations

from common import save

from glider_rl.common.units import KT_TO_FPS
from glider_rl.dynamics.optimal import OptimalConfig, SteadyWind, solve
from glider_rl.dynamics.polar import load_polar

WINDS = {"calm": SteadyWind(), "headwind 20 kt": SteadyWind.from_speed(20 * KT_TO_FPS, 0.0),
         "tailwind 20 kt": SteadyWind.from_speed(20 * KT_TO_FPS, 180.0),
         "crosswind 20 kt (the wind condition)": SteadyWind.from_speed(20 * KT_TO_FPS, 90.0)}


def main() -> None:
    polar = load_polar()
    nodes = OptimalConfig().nodes
    runs = []
    for launch in ("LC1", "LC2"):
        for label, wind in WINDS.items():
            glide = solve(launch, wind, polar)
            row = {"launch": launch, "wind": label, "nodes": nodes, **glide.report()}
            if label == "calm":
                fine = solve(launch, wind, polar, OptimalConfig(nodes=2 * nodes))
                row.update(range_km_2n=fine.range_km, solve_time_s_2n=fine.solve_time_s,
                           refinement_rel=abs(fine.range_km - glide.range_km) / fine.range_km)
            runs.append(row)
            extra = ""
            if "range_km_2n" in row:
                extra = f"  2N: {row['range_km_2n']:.3f} km ({100 * row['refinement_rel']:.3f} %)"
            print(f"{launch} {label:<38} {glide.range_km:8.3f} km  {glide.flight_time_s:6.1f} s  flare "
                  f"{glide.flare_share:.3f}  {glide.status}  {glide.solve_time_s:5.1f} s solve{extra}")
    save("bench_optimal", {"runs": runs, "max_solve_time_s": max(r["solve_time_s"] for r in runs)})


if __name__ == "__main__":
    main()
