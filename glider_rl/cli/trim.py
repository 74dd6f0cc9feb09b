"""``glider-trim``: the steady glide, its modal table, and optionally the LQR design with its gains and margins."""

from __future__ import annotations

import dataclasses
import json

from glider_rl.cli.runner import airframe_arguments, argument_parser, command, fail
from glider_rl.controllers.variants import LQR_VARIANTS
from glider_rl.sim.assets import AircraftNotFoundError
from glider_rl.sim.launch import (
    LAUNCH_CONDITIONS,
    LaunchOutsideEnvelopeError,
    UnknownLaunchConditionError,
    check_launch,
    get_launch,
)
from glider_rl.sim.simulator import GliderSim, SimulationError

_TRIM_KEYS = ("alpha_deg", "theta_deg", "gamma_deg", "l_over_d", "rcf_deg", "lcf_deg", "residual")


@command("glider-trim")
def main(argv: list[str] | None = None) -> int:
    """``glider-trim --launch LC2 [--json]``: the steady glide and its modal table."""
    parser = argument_parser("glider-trim", main.__doc__)
    parser.add_argument("--launch", default="LC2", help=f"launch condition: {', '.join(LAUNCH_CONDITIONS)}")
    parser.add_argument("--altitude-ft", type=float, default=None, help="trim altitude (default: the launch's)")
    parser.add_argument("--mach", type=float, default=None, help="trim Mach number (default: the launch's)")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of tables")
    parser.add_argument("--lqr", nargs="?", const="lqr", choices=LQR_VARIANTS, default=None,
                        help="also design the LQR (default variant: lqr) and print eigenvalues, gains, margins")
    airframe_arguments(parser)
    args = parser.parse_args(argv)
    # SciPy and python-control: imported once the options are parsed, not for --help
    from glider_rl.controllers.lqr import design, variant_config
    from glider_rl.dynamics.linearise import linearise, modes
    from glider_rl.dynamics.trim import TrimError
    overrides = {k: v for k, v in (("altitude_ft", args.altitude_ft), ("mach", args.mach)) if v is not None}
    try:
        launch = get_launch(args.launch)
        sim = GliderSim(args.root, args.aircraft)
        check_launch(dataclasses.replace(launch, **overrides))
        trim, model = linearise(sim, args.launch, **overrides)
        table = modes(model)
        points = design(args.launch, variant_config(args.lqr), sim) if args.lqr else []
    except (UnknownLaunchConditionError, LaunchOutsideEnvelopeError, TrimError, SimulationError,
            AircraftNotFoundError) as error:
        return fail("glider-trim", error)
    if args.json:
        report = {**trim.as_dict(), "modes": [m.as_dict() for m in table]}
        if points:
            report["lqr"] = _lqr_report(args.lqr, points)
        print(json.dumps(report, indent=2, allow_nan=False, default=str))
        return 0
    print(f"Trimmed glide at {trim.launch}: {trim.altitude_ft:.0f} ft, Mach {trim.mach:.3f}")
    for key in _TRIM_KEYS:
        print(f"  {key:<10} {getattr(trim, key):>12.6g}")
    print(f"\n  {'mode':<13}{'real 1/s':>10}{'imag rad/s':>12}{'damping':>9}{'period s':>10}  stable")
    for m in table:
        period = f"{m.period_s:10.2f}" if m.imag else f"{'-':>10}"
        print(f"  {m.name:<13}{m.real:>10.4f}{m.imag:>12.4f}{m.damping:>9.3f}{period}  {'yes' if m.stable else 'NO'}")
    if points:
        _print_lqr(args.lqr, points)
    return 0


def _eigs(values) -> list[list[float]]:
    return [[float(v.real), float(v.imag)] for v in sorted(values, key=lambda v: (v.real, v.imag))]


def _lqr_report(variant: str, points: list) -> dict:
    from glider_rl.controllers.lqr import loop_margins, variant_config

    top = points[0]
    return {
        "variant": variant,
        "states": list(variant_config(variant).states),
        "K": top.K.tolist(),
        "open_loop_eigenvalues": _eigs(top.open_loop_eigenvalues),
        "closed_loop_eigenvalues": _eigs(top.closed_loop_eigenvalues),
        "margins": [m.__dict__ for m in loop_margins(top)],
        "schedule": [{"altitude_ft": p.trim.altitude_ft, "mach": p.trim.mach, "alpha_deg": p.trim.alpha_deg,
                      "max_closed_loop_real": float(max(p.closed_loop_eigenvalues.real))} for p in points],
    }


def _print_lqr(variant: str, points: list) -> None:
    report = _lqr_report(variant, points)
    top = points[0]
    print(f"\n{variant} at {top.trim.altitude_ft:.0f} ft, Mach {top.trim.mach:.3f}: states {report['states']}")
    print(f"  {'open loop':>24}  {'closed loop':>24}")
    pairs = zip(report["open_loop_eigenvalues"], report["closed_loop_eigenvalues"], strict=True)
    for (o_re, o_im), (c_re, c_im) in pairs:
        print(f"  {o_re:>11.4f} {o_im:>+11.4f}j  {c_re:>11.4f} {c_im:>+11.4f}j")
    print("  K (fin command per unit state; ft/s, rad, rad/s, ft):")
    print("       " + "".join(f"{s:>11}" for s in report["states"]))
    for name, row in zip(("RCF", "LCF"), report["K"], strict=True):
        print(f"  {name:<5}" + "".join(f"{k:>11.4g}" for k in row))
    print("  margins, each fin loop broken at the plant input (gain margin < 0 dB: gain may fall that far):")
    for m in report["margins"]:
        print(f"  {m['loop']:<5} GM {m['gain_margin_db']:7.1f} dB  PM {m['phase_margin_deg']:6.1f} deg  "
              f"crossover {m['gain_crossover_rad_s']:.2f} rad/s")
    print("  schedule (trimmed at the launch's dynamic pressure):")
    for row in report["schedule"]:
        print(f"  {row['altitude_ft']:>8.0f} ft  Mach {row['mach']:.3f}  alpha {row['alpha_deg']:5.2f} deg  "
              f"max Re(closed loop) {row['max_closed_loop_real']:.4f}")
