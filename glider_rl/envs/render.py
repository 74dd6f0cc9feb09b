"""The env's ``rgb_array`` frame: an attitude view with the fins, the ground track and the altitude so far.

Drawn with matplotlib's Agg canvas on a figure of its own (no pyplot state), so frames can be
rendered in any process, including Gymnasium's ``RecordVideo`` and SB3's vector envs. The figure
is built once per env and blitted: the axes, ticks and labels are a cached background, redrawn only
when the flight outgrows an axis (its span then steps up to the next of ``_SPANS_KM``); each frame
draws only what moves (the values, not their labels). A frame costs about 10 ms (``benchmarks/bench_render.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from glider_rl.common.units import FT_TO_M, RAD_TO_DEG

FRAME_SHAPE = (360, 960, 3)  # height, width, RGB
SKY_RGB = (135, 190, 235)
GROUND_RGB = (150, 110, 70)
_DPI = 80
_PITCH_PER_UNIT_DEG = 30.0  # the attitude view's vertical scale: the horizon moves 1 half-height per 30 deg
# the spans an axis steps through (km): fixed minimums, so metre-scale noise never fills an axis
_SPANS_KM = (0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0)
# the header: (label drawn once into the background, value format); Agg draws text at about 0.1 ms a character,
# so only the values are drawn per frame
_HEADER = (("t [s]", "{:.1f}"), ("h [km]", "{:.2f}"), ("V [kt]", "{:.0f}"), ("Mach", "{:.3f}"),
           ("alpha [°]", "{:+.2f}"), ("beta [°]", "{:+.2f}"), ("gamma [°]", "{:+.2f}"), ("course error [°]", "{:+.2f}"))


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
    airspeed_kt: float = math.nan
    gamma_deg: float = math.nan  # flight-path angle over the ground
    course_error_deg: float = math.nan  # ground track minus course


def _span(value_km: float) -> float:
    """The smallest of ``_SPANS_KM`` that holds ``value_km`` (the largest, beyond them)."""
    return next((s for s in _SPANS_KM if abs(value_km) <= s), _SPANS_KM[-1])


@dataclass
class FlightPicture:
    """Keeps the flight's history and draws frames of it on one reused, blitted figure."""

    history: list[Snapshot] = field(default_factory=list)

    def __post_init__(self) -> None:
        self._canvas: FigureCanvasAgg | None = None
        self._spans: tuple[float, float, float] | None = None

    def clear(self) -> None:
        self.history.clear()

    def add(self, snapshot: Snapshot) -> None:
        self.history.append(snapshot)

    def frame(self) -> np.ndarray:
        """The latest snapshot as a ``FRAME_SHAPE`` uint8 RGB array."""
        if not self.history:
            raise RuntimeError("nothing to render: call reset() first")
        if self._canvas is None:
            self._build()
        downrange = np.array([s.downrange_m for s in self.history]) / 1000.0
        crossrange = np.array([s.crossrange_m for s in self.history]) / 1000.0
        altitude = np.array([s.h_ft for s in self.history]) * FT_TO_M / 1000.0
        spans = (_span(downrange.max(initial=0.0)), _span(np.abs(crossrange).max(initial=0.0)),
                 _span(altitude.max(initial=0.0)))
        if spans != self._spans:  # the flight outgrew an axis: new limits, ticks and background
            self._set_spans(spans)
        self._update(self.history[-1], downrange, crossrange, altitude)
        canvas = self._canvas
        canvas.restore_region(self._background)
        for artist in self._moving:
            self._fig.draw_artist(artist)
        return np.asarray(canvas.buffer_rgba())[:, :, :3].copy()

    def _build(self) -> None:
        height, width, _ = FRAME_SHAPE
        self._fig = fig = Figure(figsize=(width / _DPI, height / _DPI), dpi=_DPI)
        self._canvas = FigureCanvasAgg(fig)
        attitude, self._track_ax, self._altitude_ax = fig.subplots(1, 3, gridspec_kw={"width_ratios": [1.0, 1.2, 1.2]})
        _attitude_axes(attitude)
        self._ground = Polygon(np.zeros((4, 2)), closed=True, color=np.array(GROUND_RGB) / 255.0, zorder=1,
                               animated=True)
        attitude.add_patch(self._ground)
        attitude.plot([-0.8, 0.8], [0.0, 0.0], color="black", lw=3, zorder=3, animated=True)  # the wing
        for side in (1.0, -1.0):  # inverted V: the fins point down and out
            attitude.plot([0.0, side * 0.3], [0.0, -0.3], color="black", lw=2, zorder=3, animated=True)
        # the fin labels sit on their own sides, clear of each other at any deflection (drawn over the moving ground)
        self._rcf = attitude.text(0.95, -0.55, "", ha="right", va="top", fontsize=9, zorder=4, animated=True)
        self._lcf = attitude.text(-0.95, -0.55, "", ha="left", va="top", fontsize=9, zorder=4, animated=True)
        attitude.text(0.5, 1.04, "roll, pitch [°]", ha="right", va="bottom", fontsize=10, transform=attitude.transAxes)
        self._attitude_title = attitude.text(0.53, 1.04, "", ha="left", va="bottom", fontsize=10,
                                             transform=attitude.transAxes, animated=True)
        self._track, = self._track_ax.plot([], [], color="tab:blue", animated=True)
        self._track_ax.set(xlabel="downrange [km]", ylabel="cross-range [km], right +", title="ground track")
        self._altitude, = self._altitude_ax.plot([], [], color="tab:green", animated=True)
        self._altitude_ax.set(xlabel="downrange [km]", ylabel="altitude [km]", title="altitude")
        for ax in (self._track_ax, self._altitude_ax):
            ax.grid(alpha=0.3)
            ax.ticklabel_format(useOffset=False, style="plain")
        self._header = []
        for i, (label, _) in enumerate(_HEADER):
            x = 0.01 + i / len(_HEADER)
            fig.text(x, 0.97, label, ha="left", va="top", fontsize=10)
            self._header.append(fig.text(x, 0.91, "", ha="left", va="top", fontsize=11, animated=True))
        fig.subplots_adjust(left=0.03, right=0.98, bottom=0.14, top=0.78, wspace=0.3)
        self._moving = [*attitude.patches, *attitude.lines, self._rcf, self._lcf, self._attitude_title, self._track,
                        self._altitude, *self._header]

    def _set_spans(self, spans: tuple[float, float, float]) -> None:
        downrange, crossrange, altitude = spans
        self._track_ax.set(xlim=(0.0, downrange), ylim=(-crossrange, crossrange))
        self._altitude_ax.set(xlim=(0.0, downrange), ylim=(0.0, altitude))
        self._canvas.draw()  # the animated artists are left out of it: this is the background
        self._background = self._canvas.copy_from_bbox(self._fig.bbox)
        self._spans = spans

    def _update(self, s: Snapshot, downrange: np.ndarray, crossrange: np.ndarray, altitude: np.ndarray) -> None:
        # the ground's half-plane, in the horizon's frame, then rolled by phi about the view's centre
        offset = -s.theta_rad * RAD_TO_DEG / _PITCH_PER_UNIT_DEG
        corners = np.array([[-4.0, offset], [4.0, offset], [4.0, offset - 8.0], [-4.0, offset - 8.0]])
        c, sn = math.cos(s.phi_rad), math.sin(s.phi_rad)
        self._ground.set_xy(corners @ np.array([[c, sn], [-sn, c]]))
        self._rcf.set_text(f"RCF {s.rcf_deg:+.1f}°")
        self._lcf.set_text(f"LCF {s.lcf_deg:+.1f}°")
        self._attitude_title.set_text(f"{s.phi_rad * RAD_TO_DEG:+.1f}, {s.theta_rad * RAD_TO_DEG:+.1f}")
        self._track.set_data(downrange, crossrange)
        self._altitude.set_data(downrange, altitude)
        values = (s.time_s, s.h_ft * FT_TO_M / 1000.0, s.airspeed_kt, s.mach, s.alpha_deg, s.beta_deg, s.gamma_deg,
                  s.course_error_deg)
        for text, (_, fmt), value in zip(self._header, _HEADER, values, strict=True):
            text.set_text(fmt.format(value))


def _attitude_axes(ax) -> None:
    """Looking forward from behind the glider: a fixed square view, the sky behind the moving ground."""
    ax.set_xlim(-1.0, 1.0)
    ax.set_ylim(-1.0, 1.0)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_facecolor(np.array(SKY_RGB) / 255.0)
