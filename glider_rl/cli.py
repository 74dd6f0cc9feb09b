"""Command-line entry points: ``glider-trim`` (trim, modes and the JSON report)."""

from __future__ import annotations

import argparse
import json
import sys

from glider_rl.assets import AircraftNotFoundError
from glider_rl.launch import LAUNCH_CONDITIONS, UnknownLaunchConditionError
from glider_rl.linearise import linearise, modes
from glider_rl.sim import GliderSim, SimulationError
from glider_rl.trim import TrimError

_TRIM_KEYS = ("alpha_deg", "theta_deg", "gamma_deg", "l_over_d", "rcf_deg", "lcf_deg", "residual")


def _fail(prog: str, error: Exception) -> int:
    print(f"{prog}: error: {error}", file=sys.stderr)
    return 2


def trim_main(argv: list[str] | None = None) -> int:
    """``glider-trim --launch LC2 [--json]``: the steady glide and its modal table."""
    parser = argparse.ArgumentParser(prog="glider-trim", description=trim_main.__doc__)
    parser.add_argument("--launch", default="LC2", help=f"launch condition: {', '.join(LAUNCH_CONDITIONS)}")
    parser.add_argument("--altitude-ft", type=float, default=None, help="trim altitude (default: the launch's)")
    parser.add_argument("--mach", type=float, default=None, help="trim Mach number (default: the launch's)")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of tables")
    args = parser.parse_args(argv)
    overrides = {k: v for k, v in (("altitude_ft", args.altitude_ft), ("mach", args.mach)) if v is not None}
    try:
        trim, model = linearise(GliderSim(), args.launch, **overrides)
    except (UnknownLaunchConditionError, TrimError, SimulationError, AircraftNotFoundError) as error:
        return _fail("glider-trim", error)
    table = modes(model)
    if args.json:
        report = {**trim.as_dict(), "modes": [m.as_dict() for m in table]}
        print(json.dumps(report, indent=2, allow_nan=False, default=str))
        return 0
    print(f"Trimmed glide at {trim.launch}: {trim.altitude_ft:.0f} ft, Mach {trim.mach:.3f}")
    for key in _TRIM_KEYS:
        print(f"  {key:<10} {getattr(trim, key):>12.6g}")
    print(f"\n  {'mode':<13}{'real 1/s':>10}{'imag rad/s':>12}{'damping':>9}{'period s':>10}  stable")
    for m in table:
        period = f"{m.period_s:10.2f}" if m.imag else f"{'-':>10}"
        print(f"  {m.name:<13}{m.real:>10.4f}{m.imag:>12.4f}{m.damping:>9.3f}{period}  {'yes' if m.stable else 'NO'}")
    return 0
