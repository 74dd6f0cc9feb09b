"""The env's ``rgb_array`` frame: an attitude view with the fins, the ground track and the altitude so far.

Drawn with matplotlib's Agg canvas on a figure of its own (no pyplot state), so frames can be
rendered in any process, including Gymnasium's ``RecordVideo`` and SB3's vector envs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from glider_rl.common.units import FT_TO_M, RAD_TO_DEG

FRAME_SHAPE = (360, 960, 3)  # height, width, RGB
SKY_RGB = (135, 190, 235)
GROUND_RGB = (150, 110, 70)
_DPI = 80
_PITCH_PER_UNIT_DEG = 30.0  # the attitude view's vertical scale: the horizon moves 1 half-height per 30 deg


@dataclass(frozen=True)
class Snapshot:
    """What one frame shows: the attitude, the fins and the flight so far (SI and degrees)."""

    time_s: float
    phi_rad: float
    theta_rad: float
    rcf_deg: float
    lcf_deg: float
    alpha_deg: float
    beta_deg: float
    mach: float
    h_ft: float
    downrange_m: float
    crossrange_m: float


@dataclass
class FlightPicture:
    """Keeps the flight's history and draws frames of it."""

    history: list[Snapshot] = field(default_factory=list)

    def clear(self) -> None:
        self.history.clear()

    def add(self, snapshot: Snapshot) -> None:
        self.history.append(snapshot)

    def frame(self) -> np.ndarray:
        """The latest snapshot as a ``FRAME_SHAPE`` uint8 RGB array."""
        if not self.history:
            raise RuntimeError("nothing to render: call reset() first")
        height, width, _ = FRAME_SHAPE
        fig = Figure(figsize=(width / _DPI, height / _DPI), dpi=_DPI)
        canvas = FigureCanvasAgg(fig)
        attitude, track, altitude = fig.subplots(1, 3, gridspec_kw={"width_ratios": [1.0, 1.2, 1.2]})
        now = self.history[-1]
        _attitude(attitude, now)
        downrange_km = [s.downrange_m / 1000.0 for s in self.history]
        track.plot(downrange_km, [s.crossrange_m / 1000.0 for s in self.history], color="tab:blue")
        track.set(xlabel="downrange [km]", ylabel="cross-range [km], right +", title="ground track")
        altitude.plot(downrange_km, [s.h_ft * FT_TO_M / 1000.0 for s in self.history], color="tab:green")
        altitude.set(xlabel="downrange [km]", ylabel="altitude [km]", title="altitude")
        for ax in (track, altitude):
            ax.grid(alpha=0.3)
        fig.suptitle(f"t {now.time_s:6.1f} s   Mach {now.mach:.3f}   alpha {now.alpha_deg:5.2f} deg   "
                     f"beta {now.beta_deg:5.2f} deg   h {now.h_ft:7.0f} ft", fontsize=11)
        fig.subplots_adjust(left=0.03, right=0.98, bottom=0.14, top=0.86, wspace=0.3)
        canvas.draw()
        return np.asarray(canvas.buffer_rgba())[:, :, :3].copy()


def _attitude(ax, s: Snapshot) -> None:
    """Looking forward from behind the glider: the horizon rolled and pitched, the wing and the inverted V."""
    ax.set_xlim(-1.0, 1.0)
    ax.set_ylim(-1.0, 1.0)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_facecolor(np.array(SKY_RGB) / 255.0)
    # the ground's half-plane, in the horizon's frame, then rolled by phi about the view's centre
    offset = -s.theta_rad * RAD_TO_DEG / _PITCH_PER_UNIT_DEG
    corners = np.array([[-4.0, offset], [4.0, offset], [4.0, offset - 8.0], [-4.0, offset - 8.0]])
    c, sn = math.cos(s.phi_rad), math.sin(s.phi_rad)
    rolled = corners @ np.array([[c, sn], [-sn, c]])
    ax.fill(rolled[:, 0], rolled[:, 1], color=np.array(GROUND_RGB) / 255.0, zorder=1)
    ax.plot([-0.8, 0.8], [0.0, 0.0], color="black", lw=3, zorder=3)  # the wing
    for side, fin_deg in ((1.0, s.rcf_deg), (-1.0, s.lcf_deg)):  # inverted V: the fins point down and out
        tip = (side * 0.3, -0.3)
        ax.plot([0.0, tip[0]], [0.0, tip[1]], color="black", lw=2, zorder=3)
        ax.text(tip[0], tip[1] - 0.12, f"{'RCF' if side > 0 else 'LCF'} {fin_deg:+.1f} deg", ha="center",
                va="top", fontsize=9, zorder=4)
    ax.set_title(f"roll {s.phi_rad * RAD_TO_DEG:+.1f} deg, pitch {s.theta_rad * RAD_TO_DEG:+.1f} deg")
