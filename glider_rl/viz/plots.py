"""The paper's figures from comparison trajectories: Figs. 2-7 overlays, 9/10 ground tracks, impacts.

Each function takes ``{controller: trajectory DataFrame}`` (the CSV columns of
``rollout.TRAJECTORY_COLUMNS``) and writes one PNG atomically. ``reference``, where given, is
the maximum-range glide's schedule (``optimal.SCHEDULE_COLUMNS``), drawn as a dashed black
line in the glide-path, altitude, velocity and alpha figures.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from glider_rl.common.records import atomic_write
from glider_rl.common.units import FT_TO_M, KT_TO_FPS
from glider_rl.dynamics.optimal import reference_body_states

Trajectories = Mapping[str, pd.DataFrame]
REFERENCE_LABEL = "optimal (limit)"
_REFERENCE_STYLE = {"color": "black", "ls": "--", "lw": 1.0, "label": REFERENCE_LABEL}
# figure file -> (title, [(column, axis label)])
TIME_FIGURES: dict[str, tuple[str, list[tuple[str, str]]]] = {
    "fig2_rates.png": ("Body rates (cf. Fig. 2)", [("P_dps", "P [deg/s]"), ("Q_dps", "Q [deg/s]"),
                                                   ("R_dps", "R [deg/s]")]),
    "fig3_euler.png": ("Euler angles (cf. Fig. 3)", [("phi_deg", "phi [deg]"), ("theta_deg", "theta [deg]"),
                                                     ("psi_deg", "psi [deg]")]),
    "fig5_alpha_beta.png": ("Angle of attack and sideslip (cf. Fig. 5)", [("alpha_deg", "alpha [deg]"),
                                                                          ("beta_deg", "beta [deg]")]),
    "fig6_velocity.png": ("Body velocities (cf. Fig. 6)", [("U_fps", "U [ft/s]"), ("V_fps", "V [ft/s]"),
                                                           ("W_fps", "W [ft/s]")]),
    "fig7_altitude.png": ("Altitude (cf. Fig. 7)", [("h_ft", "h [ft]")]),
    "fins.png": ("Fin deflections (the paper shows none)", [("rcf_deg", "RCF [deg]"), ("lcf_deg", "LCF [deg]")]),
}
# figures whose launch transient would flatten the glide: their axes hold the flight after it
_TRANSIENT_S = 10.0
_SETTLED_FIGURES = ("fig2_rates.png", "fins.png")


_LINE_STYLES = ("-", "--", "-.", ":")


def styles(controllers: Sequence[str]) -> dict[str, dict[str, object]]:
    """One colour and line style per controller, the same in every figure (lines that overlap stay visible)."""
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    return {c: {"color": colours[i % len(colours)], "ls": _LINE_STYLES[i % len(_LINE_STYLES)],
                "lw": 1.6 if i % len(_LINE_STYLES) else 1.0} for i, c in enumerate(controllers)}


def _column(t: pd.DataFrame, column: str) -> np.ndarray:
    """A trajectory column as plotted: the heading unwrapped (no jump between 359 and 0 deg)."""
    if column == "psi_deg":
        return np.degrees(np.unwrap(np.radians(t[column].to_numpy())))
    return t[column].to_numpy()


def _save(fig: plt.Figure, path: Path) -> None:
    fig.tight_layout()
    atomic_write(path, lambda f: fig.savefig(f, format="png", dpi=90))
    plt.close(fig)


def _decorate(ax: plt.Axes, xlabel: str, ylabel: str, title: str, legend: bool = True) -> None:
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    if legend:
        ax.legend(fontsize=8)


def reference_columns(schedule: pd.DataFrame) -> pd.DataFrame:
    """The optimal schedule with the trajectory columns it has an answer for (U, V, W in still air, ft/s)."""
    body = reference_body_states(schedule)
    return schedule.assign(U_fps=body.U_fps.to_numpy(), V_fps=0.0, W_fps=body.W_fps.to_numpy(), crossrange_m=0.0)


def _settled_limits(ax: plt.Axes, settled: Sequence[np.ndarray], min_span: float = 1.0) -> None:
    """y-limits that hold the settled flight (the launch transient may leave them), at least ``min_span`` wide."""
    values = np.concatenate([v[np.isfinite(v)] for v in settled]) if settled else np.array([])
    if not len(values):
        return
    low, high = np.percentile(values, [0.5, 99.5])
    middle, half = (low + high) / 2.0, max((high - low) * 0.6, min_span / 2.0)
    ax.set_ylim(middle - half, middle + half)


def time_histories(trajectories: Trajectories, out: Path, label: str,
                   reference: pd.DataFrame | None = None) -> list[Path]:
    """Figs. 2, 3, 5, 6, 7: each quantity against time, the controllers overlaid."""
    written = []
    ref = reference_columns(reference) if reference is not None else None
    style = styles(list(trajectories))
    for name, (title, panels) in TIME_FIGURES.items():
        fig, axes = plt.subplots(len(panels), 1, figsize=(7, 2.2 * len(panels) + 0.6), sharex=True, squeeze=False)
        for ax, (column, ylabel) in zip(axes[:, 0], panels, strict=True):
            if ref is not None and column in ref:
                ax.plot(ref.t_s, ref[column], **_REFERENCE_STYLE)
            for controller, t in trajectories.items():
                ax.plot(t.t_s, _column(t, column), label=controller, **style[controller])
            if name in _SETTLED_FIGURES:
                settled = [_column(t, column)[t.t_s.to_numpy() > _TRANSIENT_S] for t in trajectories.values()]
                _settled_limits(ax, settled)
            ax.set_ylabel(ylabel)
            ax.grid(alpha=0.3)
        if name in _SETTLED_FIGURES:
            title += f"; axes fit after the first {_TRANSIENT_S:.0f} s"
        axes[0, 0].set_title(f"{title}: {label}")
        axes[0, 0].legend(fontsize=8)
        axes[-1, 0].set_xlabel("time [s]")
        _save(fig, out / name)
        written.append(out / name)
    return written


def glide_path(trajectories: Trajectories, out: Path, label: str, reference: pd.DataFrame | None = None) -> Path:
    """Fig. 4: the glide path in 3-D beside its ground track."""
    fig = plt.figure(figsize=(11, 4.5))
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    ax2 = fig.add_subplot(1, 2, 2)
    style = styles(list(trajectories))
    for controller, t in trajectories.items():
        ax3.plot(t.crossrange_m / 1000, t.downrange_m / 1000, t.h_ft * FT_TO_M / 1000, label=controller,
                 **style[controller])
        ax2.plot(t.crossrange_m / 1000, t.downrange_m / 1000, label=controller, **style[controller])
    if reference is not None:  # drawn last and heavier, so it shows over the glides it bounds
        ax3.plot(np.zeros(len(reference)), reference.downrange_m / 1000, reference.h_ft * FT_TO_M / 1000,
                 **{**_REFERENCE_STYLE, "lw": 2.0})
    # cross-range on a span of its own (at least +-2 km): metres of drift would otherwise fill the box
    cross = max((float(np.abs(t.crossrange_m).max()) for t in trajectories.values()), default=0.0) / 1000
    for ax in (ax3, ax2):
        ax.set_xlim(-max(2.0, 1.2 * cross), max(2.0, 1.2 * cross))
    ax3.set_box_aspect((1.0, 2.5, 1.0))
    ax3.set_xlabel("cross-range [km]")
    ax3.set_ylabel("downrange [km]")
    ax3.set_zlabel("altitude [km]")
    ax3.set_title(f"Glide path (cf. Fig. 4): {label}")
    ax3.legend(fontsize=8, loc="upper left")
    _decorate(ax2, "cross-range [km]", "downrange [km]", "Ground track")
    _save(fig, out / "fig4_glide_path.png")
    return out / "fig4_glide_path.png"


def ground_tracks(trajectories: Trajectories, out: Path, label: str) -> Path:
    """Figs. 9 and 10: the controllers' ground tracks side by side, on the same axes limits."""
    fig, axes = plt.subplots(1, len(trajectories), figsize=(4 * len(trajectories), 4.5), sharey=True,
                             squeeze=False)
    xmax = max(float(np.abs(t.crossrange_m).max()) for t in trajectories.values()) / 1000 * 1.2 + 0.1
    style = styles(list(trajectories))
    for ax, (controller, t) in zip(axes[0], trajectories.items(), strict=True):
        ax.plot(t.crossrange_m / 1000, t.downrange_m / 1000, **style[controller])
        ax.axvline(0.0, color="grey", lw=0.8, ls="--")
        ax.set_xlim(-xmax, xmax)
        _decorate(ax, "cross-range [km]", "", f"{controller} (cf. Figs. 9-10)", legend=False)
    axes[0, 0].set_ylabel(f"downrange [km] ({label})")
    _save(fig, out / "fig9_10_ground_tracks.png")
    return out / "fig9_10_ground_tracks.png"


def impact_scatter(summary: pd.DataFrame, condition: str, out: Path, label: str,
                   order: Sequence[str] | None = None) -> Path:
    """One launch's impact points in one condition, a panel per controller on its own scale: every run, the
    CEP50 circle about their mean (+ its centre) and the nominal calm impact (x) ``cep50_about_nominal_km`` is
    measured from. The title names the cell (its launch and condition), not ``label``'s figure run: the panels
    hold every run."""
    from glider_rl.evaluation.scenarios import NOMINAL_RUN
    from glider_rl.evaluation.statistics import cep50

    runs = summary[(summary.run >= 0) & (summary.condition == condition)].dropna(subset=["impact_north_km"])
    groups = list(runs.groupby("controller"))
    fig, axes = plt.subplots(1, max(len(groups), 1), figsize=(4.2 * max(len(groups), 1), 4.4), squeeze=False)
    style = styles(list(order) if order is not None else sorted(summary.controller.unique()))  # the others' colours
    for ax, (controller, group) in zip(axes[0], groups, strict=False):
        colour = style[controller]["color"]
        pts = group[["impact_east_km", "impact_north_km"]].to_numpy()
        ax.plot(pts[:, 0], pts[:, 1], "o", ms=4, color=colour, label=f"{len(pts)} runs")
        center = pts.mean(axis=0)
        ax.plot(*center, "+", ms=10, color=colour)
        radius = cep50(pts) if len(pts) > 1 else 0.0
        if radius > 0.0:
            ax.add_patch(plt.Circle(center, radius, fill=False, color=colour, lw=1.2,
                                    label=f"CEP50 {radius:.2f} km"))
        nominal = summary[(summary.controller == controller) & (summary.run == NOMINAL_RUN)
                          ].dropna(subset=["impact_north_km"])
        shown = pts
        if len(nominal):
            nominal_pt = nominal[["impact_east_km", "impact_north_km"]].to_numpy()[0]
            ax.plot(*nominal_pt, "x", ms=9, color=colour, label="nominal")
            shown = np.vstack([pts, nominal_pt])
        half = max(0.5, 1.3 * float(np.abs(shown - center).max()), 1.3 * radius)  # at least +-0.5 km
        ax.set_xlim(center[0] - half, center[0] + half)
        ax.set_ylim(center[1] - half, center[1] + half)
        ax.set_aspect("equal")
        _decorate(ax, "east [km]", "north [km]", controller)
    cell = f"{summary.launch.iloc[0]} {condition}" if len(summary) else label
    fig.suptitle(f"Impacts of all {len(runs)} runs, CEP50 about their mean (+), nominal calm (x): {cell}",
                 fontsize=10)
    _save(fig, out / "impacts_cep.png")
    return out / "impacts_cep.png"


def optimal_glide(schedule: pd.DataFrame, png: Path, label: str) -> Path:
    """The maximum-range glide: altitude over downrange, then alpha and Mach against time."""
    fig, (ax_h, ax_a, ax_m) = plt.subplots(3, 1, figsize=(7, 7.5))
    ax_h.plot(schedule.downrange_m / 1000, schedule.h_ft * FT_TO_M / 1000, color="black")
    _decorate(ax_h, "downrange [km]", "altitude [km]", f"Maximum-range glide: {label}", legend=False)
    ax_a.plot(schedule.t_s, schedule.alpha_deg, color="black", drawstyle="steps-post")
    _decorate(ax_a, "time [s]", "alpha [deg]", "", legend=False)
    ax_m.plot(schedule.t_s, schedule.mach, color="black")
    _decorate(ax_m, "time [s]", "Mach", "", legend=False)
    _save(fig, png)
    return png


def _ring(boundary: pd.DataFrame) -> tuple[np.ndarray, np.ndarray]:
    """A footprint's boundary in bearing order, km along and across the course."""
    b = boundary.assign(a=np.radians(boundary.bearing_deg) % (2 * np.pi)).sort_values("a")
    return b.downrange_m.to_numpy() / 1000.0, b.crossrange_m.to_numpy() / 1000.0


def footprint(boundary: pd.DataFrame, png: Path, label: str, wind_along_fps: float = 0.0,
              wind_cross_fps: float = 0.0, calm: pd.DataFrame | None = None) -> Path:
    """The reachable footprint (``footprint.FOOTPRINT_COLUMNS``): its boundary, the course and the wind arrow.

    Drawn in the course frame (km along the course, up; across it, positive right), from the launch at the origin;
    ``calm``, where given, is the calm-air boundary, dashed.
    """
    x, y = _ring(boundary)
    fig, ax = plt.subplots(figsize=(6.4, 6.4))
    if calm is not None:
        cx, cy = _ring(calm)
        ax.plot(np.append(cy, cy[0]), np.append(cx, cx[0]), color="gray", ls="--", lw=1.0, label="calm air")
    ax.fill(np.append(y, y[0]), np.append(x, x[0]), color="tab:blue", alpha=0.15, label="reachable")
    ax.plot(np.append(y, y[0]), np.append(x, x[0]), color="tab:blue", marker=".", lw=1.2, label="boundary")
    reach = float(np.max(np.hypot(x, y)))
    ax.annotate("", xy=(0.0, 0.35 * reach), xytext=(0.0, 0.0), arrowprops={"arrowstyle": "->", "color": "black"})
    ax.text(0.02 * reach, 0.3 * reach, "course", fontsize=8)
    ax.plot([0.0], [0.0], "k^", label="launch")
    speed = float(np.hypot(wind_along_fps, wind_cross_fps))
    if speed > 0.0:  # toward where the wind blows, from the upwind edge
        length = 0.25 * reach
        dx, dy = wind_cross_fps / speed * length, wind_along_fps / speed * length
        start = (-0.8 * reach * wind_cross_fps / speed, -0.8 * reach * wind_along_fps / speed)
        ax.annotate("", xy=(start[0] + dx, start[1] + dy), xytext=start,
                    arrowprops={"arrowstyle": "-|>", "color": "tab:red", "lw": 2})
        ax.text(start[0], start[1], f"wind {speed / KT_TO_FPS:.0f} kt", color="tab:red", fontsize=8)
    ax.set_aspect("equal")
    _decorate(ax, "cross-range [km], positive right", "downrange [km]", f"Reachable footprint: {label}")
    _save(fig, png)
    return png


def target_cell(boundary: pd.DataFrame, cell: pd.DataFrame, tracks: Mapping[tuple[str, int], pd.DataFrame],
                png: Path, label: str) -> Path:
    """A target cell: the calm footprint, each run's aim point (x, hollow where unreachable), the touchdowns (dots)
    and the ground tracks, one colour per controller; km along (up) and across (right) the course."""
    x, y = _ring(boundary)
    fig, ax = plt.subplots(figsize=(7, 7))
    ax.plot(np.append(y, y[0]), np.append(x, x[0]), color="gray", ls="--", lw=1.0, label="footprint (calm)")
    controllers = list(dict.fromkeys(cell.controller))
    look = styles(controllers)
    aims = cell.drop_duplicates("run")
    reachable = aims.aim_reachable.astype(bool)
    ax.scatter(aims.aim_crossrange_m[reachable] / 1000, aims.aim_downrange_m[reachable] / 1000, marker="x",
               color="black", s=40, label="aim point", zorder=3)
    ax.scatter(aims.aim_crossrange_m[~reachable] / 1000, aims.aim_downrange_m[~reachable] / 1000, marker="x",
               color="lightgray", s=40, label="aim point (unreachable)", zorder=3)
    for controller in controllers:
        colour = look[controller]["color"]
        for (name, _), track in tracks.items():
            if name == controller:
                ax.plot(track.crossrange_m / 1000, track.downrange_m / 1000, color=colour, lw=0.6, alpha=0.6)
        rows = cell[cell.controller == controller]
        ax.scatter(rows.impact_crossrange_m / 1000, rows.impact_downrange_m / 1000, color=colour, s=12,
                   label=f"{controller} touchdown", zorder=4)
    ax.plot([0.0], [0.0], "k^", label="launch")
    ax.set_aspect("equal")
    _decorate(ax, "cross-range [km], positive right", "downrange [km]", f"Glides to aim points: {label}")
    _save(fig, png)
    return png


def robustness(stats: pd.DataFrame, png: Path) -> Path:
    """Each controller's success and mean % of limit against the uncertainty level: a column per launch x condition.

    The level axis is ``glider_rl.sim.uncertainty.LEVELS`` in order; % of limit is over the runs that reached
    the ground (each against its own true aircraft's limit).
    """
    from glider_rl.sim.uncertainty import LEVELS

    order = [lv for lv in LEVELS if lv in set(stats.uncertainty)]
    cells = list(dict.fromkeys(zip(stats.launch, stats.condition, strict=True)))
    look = styles(list(dict.fromkeys(stats.controller)))
    fig, axes = plt.subplots(2, len(cells), figsize=(4.2 * len(cells), 6.4), squeeze=False, sharex=True)
    for j, (launch, condition) in enumerate(cells):
        cell = stats[(stats.launch == launch) & (stats.condition == condition)]
        for controller, rows in cell.groupby("controller", sort=False):
            rows = rows.set_index("uncertainty").reindex(order)
            x = np.arange(len(order))
            axes[0, j].plot(x, 100.0 * rows.success_rate, marker="o", label=controller, **look[controller])
            axes[1, j].plot(x, rows.range_pct_of_limit_mean, marker="o", label=controller, **look[controller])
        axes[0, j].set_title(f"{launch} {condition}")
        axes[0, j].set_ylim(-5, 105)
        axes[1, j].set_xticks(range(len(order)), order)
        axes[1, j].set_xlabel("uncertainty level")
        for ax in axes[:, j]:
            ax.grid(True, alpha=0.3)
    axes[0, 0].set_ylabel("success %")
    axes[1, 0].set_ylabel("mean % of range limit")
    axes[0, -1].legend(fontsize=8)
    _save(fig, png)
    return png


def plot_learning_curve(progress_csv: Path, png: Path) -> None:
    """Episode return against episode (the analogue of the paper's Fig. 8), evaluations marked; below it the range,
    or a target run's miss distance (an evaluation's: the median of its glides)."""
    rows = pd.read_csv(progress_csv)
    target = "miss_m" in rows and rows.miss_m.notna().any()
    fig, (ax_ret, ax_range) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    styles = (("train", dict(lw=0.8, alpha=0.7)), ("dagger", dict(marker=".", lw=0.8, alpha=0.7)),
              ("eval", dict(marker="o", lw=1.5)))  # dagger: the DAgger rounds' glides, after the budget
    for kind, style in styles:
        part = rows[rows.kind == kind]
        if part.empty:
            continue
        ax_ret.plot(part.episode, part["return"], label=kind, **style)
        ax_range.plot(part.episode, part.miss_m if target else part.range_km, label=kind, **style)
    ax_ret.set_ylabel("episode return")
    ax_range.set_ylabel("miss [m]" if target else "range [km]")
    if target:
        ax_range.set_yscale("log")
    ax_range.set_xlabel("episode")
    ax_ret.legend()
    ax_ret.set_title("Learning curve (cf. Fig. 8)")
    _save(fig, png)


def all_figures(trajectories: Trajectories, summary: pd.DataFrame, condition: str, out: Path,
                label: str, learning_curve_from: Sequence[Path] = (),
                reference: pd.DataFrame | None = None) -> list[Path]:
    """Every figure of one launch and condition (``summary``: that launch's rows, with the nominal glides);
    Fig. 8 when a training run's progress.csv is given."""
    written = [*time_histories(trajectories, out, label, reference), glide_path(trajectories, out, label, reference),
               ground_tracks(trajectories, out, label),
               impact_scatter(summary, condition, out, label, order=list(dict.fromkeys([*trajectories,
                                                                                       *summary.controller])))]
    for progress in learning_curve_from:
        plot_learning_curve(progress, out / "fig8_learning_curve.png")
        written.append(out / "fig8_learning_curve.png")
    return written
