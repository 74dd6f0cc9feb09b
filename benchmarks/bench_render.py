"""The env's ``rgb_array`` frame: the blitted figure against one built afresh per frame, on the same glide.

Run by hand: ``.venv/bin/python benchmarks/bench_render.py``; writes results/benchmarks/bench_render.json.
An LQR glide from LC2 is flown once with rendering on, keeping its snapshots; then the two ways of drawing
them alternate, round by round, best of each: ``FlightPicture.frame`` on one picture (what the env does), and
a new ``FlightPicture`` per frame (what every frame cost before issue 27: a figure built and fully drawn).
"""

from __future__ import annotations

import time

import numpy as np
from common import save

from glider_rl.controllers.lqr import make_lqr
from glider_rl.envs.glider_env import GliderEnv
from glider_rl.envs.render import FlightPicture

FRAMES = 200  # from the glide's second half: the longest histories
ROUNDS = 3


def main() -> None:
    env = GliderEnv(launch="LC2", render_mode="rgb_array")
    obs, _ = env.reset(seed=0)
    policy = make_lqr("lqr", "LC2")
    done = False
    while not done:
        obs, _, terminated, truncated, _ = env.step(policy(obs))
        done = terminated or truncated
    history = list(env._picture.history)
    start = len(history) - FRAMES

    def blitted() -> float:
        picture = FlightPicture(history[:start])
        picture.frame()  # built once, as the env's first frame builds it
        began = time.perf_counter()
        for snapshot in history[start:]:
            picture.add(snapshot)
            picture.frame()
        return (time.perf_counter() - began) / FRAMES

    def rebuilt() -> float:
        began = time.perf_counter()
        for i in range(start, start + FRAMES // 10):  # a tenth as many: each costs a figure
            FlightPicture(history[: i + 1]).frame()
        return (time.perf_counter() - began) / (FRAMES // 10)

    best = {"blitted": np.inf, "rebuilt": np.inf}
    for _ in range(ROUNDS):  # interleaved: the machine's noise lands on both sides
        best["blitted"] = min(best["blitted"], blitted())
        best["rebuilt"] = min(best["rebuilt"], rebuilt())
    save("bench_render", {
        "blitted_ms_per_frame": best["blitted"] * 1e3,
        "rebuilt_ms_per_frame": best["rebuilt"] * 1e3,
        "speedup": best["rebuilt"] / best["blitted"],
        "glide_frames": len(history),
        "glide_render_s_blitted": len(history) * best["blitted"],
        "rounds": ROUNDS,
    })


if __name__ == "__main__":
    main()
