"""Command-line entry points: glider-trim, glider-optimal, glider-train, glider-compare and glider-sweep."""

from __future__ import annotations

import argparse
import dataclasses
import functools
import json
import os
import signal
import sys
import threading
import warnings
from collections.abc import Callable
from pathlib import Path

from glider_rl.assets import AircraftNotFoundError
from glider_rl.env import OBSERVATIONS
from glider_rl.launch import (
    LAUNCH_CONDITIONS,
    LaunchOutsideEnvelopeError,
    UnknownLaunchConditionError,
    check_launch,
    get_launch,
)
from glider_rl.linearise import linearise, modes
from glider_rl.lqr import VARIANTS, DesignPoint, design, loop_margins, variant_config
from glider_rl.sim import GliderSim, SimulationError
from glider_rl.termination import stopped_by
from glider_rl.trim import TrimError

_TRIM_KEYS = ("alpha_deg", "theta_deg", "gamma_deg", "l_over_d", "rcf_deg", "lcf_deg", "residual")


def _command(prog: str) -> Callable[[Callable[[list[str] | None], int]], Callable[[list[str] | None], int]]:
    """The skeleton every command shares: SIGTERM as Ctrl-C (exit 143), warnings as one line, a closed pipe.

    A reader that closes the pipe (``| head``) ends the command quietly with 141 (128 + SIGPIPE),
    as a shell tool does, instead of a ``BrokenPipeError`` traceback.
    """
    def wrap(main: Callable[[list[str] | None], int]) -> Callable[[list[str] | None], int]:
        @functools.wraps(main)
        def run(argv: list[str] | None = None) -> int:
            from glider_rl import termination

            previous_term = signal.getsignal(signal.SIGTERM)
            previous_show = warnings.showwarning
            termination.sigterm_as_interrupt()
            warnings.showwarning = lambda message, *_args, **_kw: print(f"{prog}: warning: {message}",
                                                                         file=sys.stderr)
            try:
                status = main(argv)
            except BrokenPipeError:
                devnull = os.open(os.devnull, os.O_WRONLY)
                os.dup2(devnull, sys.stdout.fileno())  # so the interpreter's final flush does not fail again
                return 141
            finally:
                warnings.showwarning = previous_show
                if threading.current_thread() is threading.main_thread():
                    signal.signal(signal.SIGTERM, previous_term)
            return termination.interrupted_status() if status == termination.INTERRUPTED_STATUS else status
        return run
    return wrap


def _plain(doc: str | None) -> str:
    """A docstring as --help prints it: no reStructuredText literals."""
    return (doc or "").replace("``", "")


def _fail(prog: str, error: Exception) -> int:
    print(f"{prog}: error: {error}", file=sys.stderr)
    return 2


@_command("glider-trim")
def trim_main(argv: list[str] | None = None) -> int:
    """``glider-trim --launch LC2 [--json]``: the steady glide and its modal table."""
    parser = argparse.ArgumentParser(prog="glider-trim", description=_plain(trim_main.__doc__),
                                     formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--launch", default="LC2", help=f"launch condition: {', '.join(LAUNCH_CONDITIONS)}")
    parser.add_argument("--altitude-ft", type=float, default=None, help="trim altitude (default: the launch's)")
    parser.add_argument("--mach", type=float, default=None, help="trim Mach number (default: the launch's)")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of tables")
    parser.add_argument("--lqr", nargs="?", const="lqr", choices=VARIANTS, default=None,
                        help="also design the LQR (default variant: lqr) and print eigenvalues, gains, margins")
    _airframe_arguments(parser)
    args = parser.parse_args(argv)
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
        return _fail("glider-trim", error)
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


def _lqr_report(variant: str, points: list[DesignPoint]) -> dict:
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


def _print_lqr(variant: str, points: list[DesignPoint]) -> None:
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


@_command("glider-train")
def train_main(argv: list[str] | None = None) -> int:
    """``glider-train``: train the DDPG agent (Sec. 2.3) on the glider env and keep the best model.

    Exit status: 0 finished, 2 bad input, 130 interrupted (143 after SIGTERM; ``last.pt`` holds the run up to the last
    whole episode; ``--resume`` continues it to the same result).
    """
    from glider_rl.conditions import UnknownConditionError
    from glider_rl.ddpg import CheckpointError
    from glider_rl.records import OutputDirectoryError, RunDirectory
    from glider_rl.reward import UnknownRewardError

    parser = argparse.ArgumentParser(prog="glider-train", description=_plain(train_main.__doc__),
                                     formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--launch", default=None, help=f"launch condition: {', '.join(LAUNCH_CONDITIONS)} (LC1)")
    parser.add_argument("--condition", default=None,
                        help="calm, wind, random-wind, turbulence, gusts or a + combination (calm)")
    parser.add_argument("--reward", default=None, help="paper (eqs. 7-8) or range (paper)")
    budget = parser.add_mutually_exclusive_group()
    budget.add_argument("--episodes", type=int, default=None, help="training budget in episodes")
    budget.add_argument("--steps", type=int, default=None, help="training budget in env steps")
    parser.add_argument("--seed", type=int, default=None, help="seed of the env, the networks and the noise (0)")
    parser.add_argument("--out", type=Path, required=True, help="run directory (locked while the run writes)")
    parser.add_argument("--resume", action="store_true", help="continue the run in --out from its last.pt")
    parser.add_argument("--force", action="store_true", help="clear a non-empty run directory first")
    parser.add_argument("--config", type=Path, default=None, help="JSON file of TrainConfig fields (agent: DDPGConfig)")
    parser.add_argument("--no-save-buffer", action="store_true",
                        help="leave the replay buffer out of last.pt (about 100 bytes per transition); a resume "
                             "then starts from an empty buffer and is not a continuation")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    folder = RunDirectory(args.out)
    try:
        if args.resume and args.config is not None:
            raise ValueError("--resume continues the run with its own config.json; --config cannot change it")
        _check_force_or_resume(args, ValueError)
        config = _train_config(args)
        folder.prepare(force=args.force, resume=args.resume)
    except (UnknownLaunchConditionError, UnknownConditionError, UnknownRewardError, CheckpointError,
            OutputDirectoryError, ValueError, OSError) as error:
        folder.release()
        return _fail("glider-train", error)
    try:
        return _train(args, config)
    except OSError as error:  # a full disk, a vanished folder: the run failed; last.pt is the last whole one
        print(f"glider-train: error: {error}", file=sys.stderr)
        return 1
    except (UnknownLaunchConditionError, UnknownConditionError, UnknownRewardError, CheckpointError,
            ValueError) as error:
        return _fail("glider-train", error)
    except KeyboardInterrupt:  # before the loop took over Ctrl-C (building the env, loading a checkpoint)
        print(f"glider-train: {stopped_by()} before training started; nothing was changed", file=sys.stderr)
        return 130
    finally:
        folder.release()


def _train(args: argparse.Namespace, config) -> int:
    from glider_rl.train import Trainer, configure_torch

    configure_torch(config.torch_threads)
    trainer = Trainer(config, args.out, save_buffer=not args.no_save_buffer)
    if args.resume:
        trainer.resume()
        if trainer.finished():
            print(f"glider-train: {args.out} already finished ({trainer.episode} episodes); nothing to do")
            return 0
    trainer.write_config()
    outcome = trainer.run(progress=not args.quiet)
    trainer.write_config()  # now with the calibrated reward weights
    where = args.out / "last.pt"
    if outcome == "interrupted":
        print(f"glider-train: {stopped_by()} after {trainer.episode} episodes; saved {where} (continue with --resume)",
              file=sys.stderr)
        return 130
    print(f"glider-train: {trainer.episode} episodes, {trainer.env_steps} env steps in {trainer.wall_s:.0f} s; "
          f"best evaluation return {trainer.best_score:.6g} in {args.out / 'best.pt'}")
    return 0


def _train_config(args: argparse.Namespace):
    from glider_rl.conditions import get_conditions
    from glider_rl.launch import get_launch
    from glider_rl.records import read_json
    from glider_rl.reward import make_reward
    from glider_rl.train import TrainConfig

    if args.resume:
        base = _resumed_train_config(args.out / "config.json")
    elif args.config is not None:
        base = TrainConfig.from_dict(read_json(args.config, "--config"))
    else:
        base = TrainConfig(episodes=None, steps=None)
    overrides = {k: getattr(args, k) for k in ("launch", "condition", "reward", "seed") if getattr(args, k) is not None}
    if args.resume:  # the task is the run's own: only the budget may be extended
        started = {"launch": ",".join(base.training_launches()), "condition": base.condition, "reward": base.reward,
                   "seed": base.seed}
        changed = [f"--{k} (the run has {started[k]!r})" for k, v in overrides.items()
                   if str(v).upper() != str(started[k]).upper()]
        if changed:
            raise ValueError(f"--resume continues {args.out} as it was started: it cannot change {', '.join(changed)}")
        overrides = {}
    if args.launch is not None:  # one launch asked for replaces a config's several
        overrides["launches"] = ()
    if args.episodes is not None or args.steps is not None:  # a budget given replaces the other kind
        overrides.update(episodes=args.episodes, steps=args.steps)
    config = dataclasses.replace(base, **overrides)
    for name in config.training_launches():  # name errors first
        get_launch(name)
    get_conditions(config.condition), make_reward(config.reward)
    config.validate()
    return config


def _resumed_train_config(saved: Path):
    """The TrainConfig a run directory was started with, or an error saying why it is not a training run."""
    from glider_rl.records import read_json
    from glider_rl.train import TrainConfig

    if not saved.is_file():
        raise FileNotFoundError(f"cannot resume: {saved} does not exist")
    record = read_json(saved, "the run's config")
    if not isinstance(record, dict) or not isinstance(record.get("train"), dict):
        raise ValueError(f"cannot resume: {saved} is not a glider-train run's config (no 'train' entry; is "
                         f"{saved.parent} a comparison's or a sweep's folder?)")
    return TrainConfig.from_dict(record["train"])


@_command("glider-compare")
def compare_main(argv: list[str] | None = None) -> int:
    """``glider-compare``: fly controllers on identical seeded scenarios; write CSVs, stats and figures.

    Exit status: 0 when every run was flown, 1 when some ended in an error (the summary is still
    written and the errors are listed), 2 for bad input, 130 when interrupted (143 after SIGTERM; the runs flown so
    far are kept in --out; ``--resume`` flies the rest).
    """
    from glider_rl import compare
    from glider_rl.cluster import BackendError
    from glider_rl.conditions import UnknownConditionError
    from glider_rl.ddpg import CheckpointError
    from glider_rl.records import OutputDirectoryError, RunDirectory
    from glider_rl.workers import available_cores

    parser = argparse.ArgumentParser(prog="glider-compare", description=_plain(compare_main.__doc__),
                                     formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--list", action="store_true", help="list the launches, conditions and controllers, and exit")
    parser.add_argument("--policy", default=None,
                        help="the learned controller: a glider-train checkpoint (.pt), a Stable-Baselines3 model "
                             "(.zip: TD3, SAC, DDPG, PPO or A2C trained on a GliderEnv observation), or "
                             "module:attr naming a Policy (reset(), __call__(obs) -> action), a class or a factory")
    parser.add_argument("--label", default=None,
                        help="the learned controller's name in tables and files (default: the model's algorithm, "
                             "e.g. ddpg, td3, sac; for module:attr the attr)")
    parser.add_argument("--vecnormalize", default=None, metavar="FILE",
                        help="an SB3 VecNormalize statistics file saved with the .zip model: observations are "
                             "normalised as in training")
    parser.add_argument("--observation", default=None, choices=OBSERVATIONS,
                        help="the observation the model was trained on (default: from the model)")
    parser.add_argument("--control-hz", type=float, default=None,
                        help="the control rate the model was trained at (default: from a .pt checkpoint, else 10)")
    parser.add_argument("--controllers", nargs="+", default=list(VARIANTS),
                        help=f"any of {', '.join(compare.CONTROLLERS)} ('learned' or 'ddpg' is the --policy)")
    parser.add_argument("--launch", nargs="+", default=["LC1", "LC2"], help="launch conditions")
    parser.add_argument("--condition", nargs="+", default=["calm"],
                        help="calm, wind, random-wind (0-30 kt drawn per run), turbulence, gusts or a + mix")
    parser.add_argument("--runs", type=int, default=5,
                        help=f"dispersed runs per launch and condition (at most {compare.MAX_RUNS})")
    parser.add_argument("--seed", type=int, default=0, help="base seed of the scenarios (non-negative)")
    parser.add_argument("--out", type=Path, default=None, help="output directory, required (locked while the run "
                                                                "writes)")
    parser.add_argument("--force", action="store_true", help="clear a non-empty --out first")
    parser.add_argument("--resume", action="store_true",
                        help="keep the runs an interrupted comparison flew into --out and fly the rest")
    parser.add_argument("--jobs", type=int, default=available_cores(), help="worker processes (capped at the cores)")
    parser.add_argument("--backend", default="pool", choices=compare.BACKENDS,
                        help="pool: processes on this machine (--jobs); ray: Ray tasks, one CPU each, on a local "
                             "Ray instance or the cluster at --address (needs the ray extra)")
    parser.add_argument("--address", default=None, help="with --backend ray: a running cluster, e.g. HOST:6379")
    parser.add_argument("--no-dispersion", action="store_true", help="fly every run from the nominal launch")
    parser.add_argument("--figure-run", type=int, default=0, help="the run whose trajectories the figures show")
    parser.add_argument("--max-flight-time-s", type=float, default=None, help="truncate glides (default: the env's)")
    parser.add_argument("--limit", default="run", choices=compare.LIMITS,
                        help="range limit per run: from its own launch state (run, about 5 s of IPOPT per new "
                             "launch state, cached), from the nominal launch (nominal), or not at all (none)")
    parser.add_argument("--course-tolerance-km", type=float, default=compare.COURSE_TOLERANCE_KM,
                        help="a run is on course when abs(cross-track) at the end is under this; success = reached "
                             "the ground inside the envelope and on course")
    parser.add_argument("--figures", nargs="+", default=["all"], metavar="LAUNCH:CONDITION",
                        help="the cells to draw, each in figures/<launch>_<condition>/: all, none, or e.g. LC1:calm")
    parser.add_argument("--acmi", action="store_true",
                        help="also write each trajectory as Tacview ACMI (trajectories/*.acmi)")
    _airframe_arguments(parser)
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    if args.list:
        print(_listing())
        return 0
    if args.out is None:
        return _fail("glider-compare", ValueError("--out is required (the output directory)"))
    folder = RunDirectory(args.out)
    try:
        learner = _check_compare_args(args)
        folder.prepare(force=args.force, resume=args.resume)
        return _run_comparison(args, argv, learner)
    except (compare.CompareError, CheckpointError, UnknownLaunchConditionError, UnknownConditionError,
            OutputDirectoryError, BackendError, AircraftNotFoundError, SimulationError) as error:
        return _fail("glider-compare", error)
    except KeyboardInterrupt:
        print(f"glider-compare: {stopped_by()}; {_kept(args.out)} runs kept in {args.out} (continue with --resume)",
              file=sys.stderr)
        return 130
    except OSError as error:  # a full disk, a vanished folder: what was written stays
        print(f"glider-compare: error: {error}; {_kept(args.out)} runs kept in {args.out} (free the space, then "
              "--resume)", file=sys.stderr)
        return 1
    finally:
        folder.release()


def _kept(out: Path) -> int:
    return len(list((out / "runs").glob("*.json"))) if out.is_dir() else 0


def _airframe_arguments(parser: argparse.ArgumentParser) -> None:
    from glider_rl.assets import AIRCRAFT_NAME

    parser.add_argument("--aircraft", default=AIRCRAFT_NAME,
                        help="the JSBSim aircraft to fly (aircraft/<name>/<name>.xml under --root)")
    parser.add_argument("--root", default=None,
                        help="the JSBSim root holding aircraft/ (default: the one glider-rl ships)")


def _airframe(args: argparse.Namespace) -> dict[str, str]:
    """The env keywords of --root/--aircraft, checked by loading the aircraft (AircraftNotFoundError,
    SimulationError)."""
    from glider_rl.assets import AIRCRAFT_NAME

    if args.root is None and args.aircraft == AIRCRAFT_NAME:
        return {}
    root = str(Path(args.root).resolve()) if args.root is not None else None
    GliderSim(root, args.aircraft)
    return {"root": root, "aircraft": args.aircraft} if root is not None else {"aircraft": args.aircraft}


def _listing() -> str:
    from glider_rl import compare
    from glider_rl.conditions import PRESETS

    launches = "\n".join(f"  {lc.name:<6} {lc.altitude_ft:.0f} ft, Mach {lc.mach:g}, alpha {lc.alpha_deg:g} deg"
                         for lc in LAUNCH_CONDITIONS.values())
    conditions = ", ".join(PRESETS) + " (combine with +, e.g. wind+turbulence)"
    controllers = ", ".join(VARIANTS) + "; learned (alias ddpg): the --policy"
    return f"launches:\n{launches}\nconditions: {conditions}\ncontrollers: {controllers}\n" + \
        f"limits: {', '.join(compare.LIMITS)}"


def _check_compare_args(args: argparse.Namespace) -> tuple[str, object] | None:
    """Every option checked before anything is flown (CompareError names the option); the learner
    (its label and PolicySource) if a learned controller is compared."""
    import math

    from glider_rl import compare
    from glider_rl.learned import PolicyError, PolicySource
    from glider_rl.workers import available_cores

    compare.check_inputs(args.controllers, args.launch, args.condition, args.runs, args.policy, args.limit)
    if not (math.isfinite(args.course_tolerance_km) and args.course_tolerance_km > 0):
        raise compare.CompareError(f"--course-tolerance-km must be a positive number, got {args.course_tolerance_km}")
    args.env_kwargs = _airframe(args)
    if args.max_flight_time_s is not None:
        args.env_kwargs["max_flight_time_s"] = args.max_flight_time_s
    args.cells = _figure_cells(args.figures, [a.upper() for a in args.launch], args.condition)
    learner = None
    if any(c in compare.LEARNED for c in args.controllers):
        source = PolicySource(args.policy, args.vecnormalize, args.observation, args.control_hz)
        try:
            label, _ = compare.learned_controller(source, args.label)
        except PolicyError as error:
            raise compare.CompareError(str(error)) from None
        learner = (label, source)
        args.controllers = list(dict.fromkeys(label if c in compare.LEARNED else c for c in args.controllers))
    elif args.policy or args.label or args.vecnormalize:
        raise compare.CompareError("--policy, --label and --vecnormalize need 'learned' in --controllers")
    if args.seed < 0:
        raise compare.CompareError(f"--seed must be a non-negative integer, got {args.seed}")
    if args.jobs < 1:
        raise compare.CompareError(f"--jobs must be at least 1, got {args.jobs}")
    if args.max_flight_time_s is not None and not (math.isfinite(args.max_flight_time_s)
                                                   and args.max_flight_time_s > 0):
        raise compare.CompareError(f"--max-flight-time-s must be a positive number, got {args.max_flight_time_s}")
    if not 0 <= args.figure_run < args.runs:
        raise compare.CompareError(f"--figure-run must be between 0 and --runs - 1 = {args.runs - 1}, "
                                   f"got {args.figure_run}")
    _check_folder_and_backend(args, compare.CompareError)
    cores = available_cores()
    if args.jobs > cores:
        print(f"glider-compare: --jobs {args.jobs} capped at the {cores} cores available", file=sys.stderr)
        args.jobs = cores
    return learner


def _figure_cells(figures: list[str], launches: list[str], conditions: list[str]) -> list[tuple[str, str]]:
    """--figures as (launch, condition) cells of the comparison."""
    from glider_rl import compare

    every = [(launch, condition) for launch in launches for condition in conditions]
    if figures == ["all"]:
        return every
    if figures == ["none"]:
        return []
    cells = []
    for item in figures:
        launch, _, condition = item.partition(":")
        if (launch.upper(), condition) not in every:
            raise compare.CompareError(f"--figures {item!r} is not a cell of this comparison; use all, none or "
                                       f"LAUNCH:CONDITION with {', '.join(f'{a}:{b}' for a, b in every)}")
        cells.append((launch.upper(), condition))
    return cells


def _check_force_or_resume(args: argparse.Namespace, error: type[Exception]) -> None:
    if args.force and args.resume:
        raise error("--force clears --out and --resume continues it: give one of them")


def _check_folder_and_backend(args: argparse.Namespace, error: type[Exception]) -> None:
    """--force with --resume, and --address without Ray, refused (``error`` names the command's own class)."""
    from glider_rl.cluster import require_ray

    _check_force_or_resume(args, error)
    if args.backend == "ray":
        require_ray()
    elif args.address is not None:
        raise error("--address names a Ray cluster: it needs --backend ray")


def _run_comparison(args: argparse.Namespace, argv: list[str] | None, learner) -> int:

    from tqdm import tqdm

    from glider_rl import compare, plots
    from glider_rl.records import run_metadata, write_json, write_text

    from glider_rl import cache

    cache.probe()  # an unwritable cache is said here, once; the workers stay quiet about it
    identity = _comparison_identity(args, learner)
    record = args.out / "comparison.json"
    if args.resume:
        _check_same_comparison(record, identity)
    write_json(record, identity)
    if learner is not None:
        import torch

        torch.set_num_threads(1)  # as in every pool worker: --jobs 1 and --jobs N fly the same numbers
    launches = [a.upper() for a in args.launch]
    todo = compare.scenarios(args.controllers, launches, args.condition, args.runs, args.seed)
    runs_dir = args.out / "runs"
    done, damaged = {}, 0
    for scenario in todo:
        path = runs_dir / f"{scenario.name}.json"
        if path.is_file():
            row = _kept_row(path, scenario)
            if row is None:
                damaged += 1
            else:
                done[scenario.name] = row
    remaining = [s for s in todo if s.name not in done]
    if done or damaged:
        note = f" ({damaged} damaged run files flown again)" if damaged else ""
        print(f"glider-compare: resuming: {len(done)} runs kept, {len(remaining)} to fly{note}", file=sys.stderr)

    def bar(it):
        return tqdm(it, total=len(remaining), unit="glide", disable=args.quiet, dynamic_ncols=True)

    def keep(row: dict) -> None:
        write_json(runs_dir / f"{compare.scenario_of(row).name}.json", row)

    nodes: dict[str, int] = {}
    summary = compare.run_all(remaining, learner, args.out / "trajectories", args.jobs,
                              disperse=not args.no_dispersion, progress=bar, env_kwargs=args.env_kwargs,
                              limit_mode=args.limit, on_row=keep, done=list(done.values()),
                              backend=args.backend, address=args.address, nodes=nodes)
    if nodes:
        write_json(args.out / "ray_nodes.json", nodes)
    summary = compare.judge(summary, args.course_tolerance_km)
    stats = compare.statistics(summary)
    write_text(args.out / "summary.csv", summary.to_csv(index=False))
    write_text(args.out / "stats.csv", stats.to_csv(index=False))
    write_text(args.out / "summary.md", compare.markdown(stats))
    write_json(args.out / "config.json", {"argv": argv if argv is not None else sys.argv[1:],
                                          "scenarios": len(todo), "learned": learner[0] if learner else None,
                                          **run_metadata(args.seed)})
    if args.acmi:
        _write_acmi(todo, args.out / "trajectories")
    drawn = _compare_figures(args, summary, args.out, plots)
    print(compare.text_table(stats), end="")
    print(f"glider-compare: wrote {args.out}/: summary.csv, stats.csv, summary.md, trajectories/"
          f"{' (with .acmi)' if args.acmi else ''}{f', figures/ ({drawn} cells)' if drawn else ''}")
    errors = summary[summary.termination.astype(str).str.startswith("error")]
    if len(errors):
        print(f"glider-compare: {len(errors)} of {len(summary)} runs ended in an error:", file=sys.stderr)
        for row in errors.head(5).itertuples():
            print(f"  {row.controller} {row.launch} {row.condition} run {row.run}: {row.termination}", file=sys.stderr)
        return 1
    return 0


_IDENTITY = ("controllers", "launch", "condition", "runs", "seed", "policy", "vecnormalize", "observation",
             "control_hz", "no_dispersion", "max_flight_time_s", "limit", "root", "aircraft")


def _comparison_identity(args: argparse.Namespace, learner) -> dict:
    """Everything a comparison's rows depend on: its options, and the content of the policy and aircraft files."""
    from glider_rl.assets import aircraft_digest
    from glider_rl.learned import source_digests

    identity = {k: getattr(args, k) for k in _IDENTITY}
    identity.update(source_digests(learner[1]) if learner is not None else {})
    identity["aircraft_sha256"] = aircraft_digest(args.env_kwargs.get("root"), args.aircraft)
    return identity


def _check_same_comparison(record: Path, identity: dict) -> None:
    """CompareError unless ``record`` (comparison.json) describes the same comparison as ``identity``."""
    from glider_rl import compare
    from glider_rl.records import read_json

    if not record.is_file():
        raise compare.CompareError(f"--resume: {record.parent} holds no comparison to continue ({record.name} "
                                   "missing)")
    try:
        stored = read_json(record, "--resume:")
    except ValueError as error:
        raise compare.CompareError(str(error)) from None
    if not isinstance(stored, dict):
        raise compare.CompareError(f"--resume: {record} is not a comparison's record")
    changed = sorted(k for k in identity if stored.get(k) != identity[k])
    if changed:
        names = {"policy_sha256": "the --policy file's content", "vecnormalize_sha256": "the --vecnormalize file's "
                 "content", "aircraft_sha256": "the aircraft's XML files"}
        raise compare.CompareError(f"--resume: {record.parent} holds a different comparison (differs in "
                                   f"{', '.join(names.get(k, '--' + k.replace('_', '-')) for k in changed)})")


def _kept_row(path: Path, scenario) -> dict | None:
    """A run file of an interrupted comparison, if it holds that scenario's whole row (else None: fly it again)."""
    from glider_rl import compare

    try:
        row = json.loads(path.read_text())
    except (ValueError, OSError):
        return None
    if not isinstance(row, dict) or set(row) != set(compare.SUMMARY_COLUMNS):
        return None
    try:
        return row if compare.scenario_of(row) == scenario else None
    except (KeyError, TypeError, ValueError):
        return None


def _write_acmi(todo, folder: Path) -> None:
    from glider_rl.acmi import write_acmi
    from glider_rl.launch import get_launch

    for scenario in todo:
        csv = folder / f"{scenario.name}.csv"
        if csv.is_file():
            write_acmi(csv, get_launch(scenario.launch), name=scenario.controller)


def _compare_figures(args: argparse.Namespace, summary, out: Path, plots) -> int:
    """The figures of each --figures cell in figures/<launch>_<condition>/; the number of cells drawn."""
    import pandas as pd

    from glider_rl import compare

    progress = [Path(args.policy).parent / "progress.csv"] if args.policy and args.policy.endswith(".pt") else []
    drawn = 0
    for launch, condition in args.cells:
        trajectories = {}
        for controller in args.controllers:
            name = compare.Scenario(controller, launch, condition, args.figure_run, seed=0).name
            path = out / "trajectories" / f"{name}.csv"
            if path.is_file():
                trajectories[controller] = pd.read_csv(path)
        if not trajectories:
            continue
        cell = summary[(summary.launch == launch) & ((summary.condition == condition) | (summary.run == -1))]
        plots.all_figures(trajectories, cell, condition, out / "figures" / f"{launch}_{condition.replace('+', '-')}",
                          f"{launch} {condition} run {args.figure_run}", [p for p in progress if p.is_file()],
                          _reference(args, summary, launch, condition))
        drawn += 1
    return drawn


def _reference(args: argparse.Namespace, summary, launch: str, condition: str):
    """The optimal schedule for the figure run's launch state (cached by the comparison) in its steady wind (the
    run's own, where the condition draws one per run), or None."""
    from glider_rl import compare
    from glider_rl.conditions import Wind, get_conditions
    from glider_rl.launch import get_launch
    from glider_rl.units import KT_TO_FPS

    if args.limit == "none":
        return None
    rows = summary[(summary.launch == launch) & (summary.condition == condition) & (summary.run == args.figure_run)
                   ].dropna(subset=["launch_h_ft"])
    lc, conditions = get_launch(launch), get_conditions(condition)
    if args.limit == "run" and len(rows):
        lc = dataclasses.replace(lc, altitude_ft=float(rows.launch_h_ft.iloc[0]), mach=float(rows.launch_mach.iloc[0]))
    if conditions.wind is not None and conditions.wind.max_speed_fps is not None:  # drawn per run
        if not len(rows):
            return None
        wind = Wind(float(rows.wind_kt.iloc[0]) * KT_TO_FPS, float(rows.wind_from_deg.iloc[0]))
        conditions = dataclasses.replace(conditions, wind=wind)
    optimum = compare.range_limit(lc, conditions, GliderSim(args.env_kwargs.get("root"), args.aircraft))
    return optimum.schedule if optimum is not None else None


@_command("glider-optimal")
def optimal_main(argv: list[str] | None = None) -> int:
    """``glider-optimal``: the maximum-range glide (the range limit) from a launch, by direct collocation."""
    from glider_rl import optimal
    from glider_rl.conditions import UnknownConditionError, get_conditions
    from glider_rl.launch import get_launch
    from glider_rl.records import run_metadata, write_json, write_text

    parser = argparse.ArgumentParser(prog="glider-optimal", description=_plain(optimal_main.__doc__),
                                     formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--launch", default="LC1", help=f"launch condition: {', '.join(LAUNCH_CONDITIONS)}")
    parser.add_argument("--condition", default="calm", help="its steady wind is used: calm, wind, ...")
    parser.add_argument("--wind-kt", type=float, default=None, help="steady wind speed, kt (default: the condition's)")
    parser.add_argument("--wind-from-deg", type=float, default=None,
                        help="where the wind blows from, deg off the course: 0 headwind, 90 from the right, "
                             "180 tailwind (default: the condition's)")
    parser.add_argument("--nodes", type=int, default=optimal.OptimalConfig.nodes, help="collocation intervals")
    parser.add_argument("--max-iterations", type=int, default=optimal.OptimalConfig.max_iterations,
                        help="IPOPT's iteration limit")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--out", type=Path, default=None, help="write schedule.csv, report.json and optimal_glide.png")
    args = parser.parse_args(argv)
    try:
        launch = get_launch(args.launch)
        get_conditions(args.condition)
        if args.nodes < 10:
            raise ValueError(f"--nodes must be at least 10, got {args.nodes}")
        if args.max_iterations < 1:
            raise ValueError(f"--max-iterations must be at least 1, got {args.max_iterations}")
        if args.wind_kt is not None and not 0.0 <= args.wind_kt < 200.0:
            raise ValueError(f"--wind-kt must be in [0, 200), got {args.wind_kt}")
        if args.out is not None and args.out.exists() and not args.out.is_dir():
            raise ValueError(f"--out {args.out} is a file, not a folder")
        wind = optimal.wind_for(args.condition, args.wind_kt, args.wind_from_deg)
    except (UnknownLaunchConditionError, UnknownConditionError, ValueError) as error:
        return _fail("glider-optimal", error)
    try:
        config = optimal.OptimalConfig(nodes=args.nodes, max_iterations=args.max_iterations)
        glide = optimal.limit(launch, wind, config=config)
    except optimal.OptimalControlError as error:
        print(f"glider-optimal: error: {error}", file=sys.stderr)
        return 1
    report = glide.report()
    if args.out is not None:
        from glider_rl import plots

        try:
            write_text(args.out / "schedule.csv", glide.schedule.to_csv(index=False, float_format="%.6g"))
            write_json(args.out / "report.json", {**report, "argv": argv if argv is not None else sys.argv[1:],
                                                  **run_metadata(None)})
            plots.optimal_glide(glide.schedule, args.out / "optimal_glide.png", f"{launch.name}, {args.condition}")
        except OSError as error:
            return _fail("glider-optimal", OSError(f"cannot write --out {args.out}: {error.strerror or error}"))
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    print(f"Maximum-range glide from {launch.name} ({launch.altitude_ft:.0f} ft, Mach {launch.mach:.2f}), wind "
          f"{wind.along_fps:+.1f} ft/s along, {wind.cross_fps:+.1f} ft/s across the course:")
    print(f"  range_km        {glide.range_km:10.3f}")
    print(f"  flight_time_s   {glide.flight_time_s:10.1f}")
    print(f"  flare_share     {glide.flare_share:10.3f}   (range flown after the final pull-up starts, "
          f"at {glide.flare_start_km:.1f} km)")
    print(f"  solver          {glide.status} ({glide.iterations} iterations, {glide.solve_time_s:.1f} s, "
          f"{glide.nodes} intervals)")
    if args.out is not None:
        print(f"  wrote {args.out}/schedule.csv, report.json, optimal_glide.png")
    return 0


@_command("glider-sweep")
def sweep_main(argv: list[str] | None = None) -> int:
    """``glider-sweep``: glider-train over seeds x a config grid (Ray Tune, or locally), then one shared evaluation.

    Exit status: 0 when every trial finished and was evaluated, 2 for bad input, 130 when
    interrupted (143 after SIGTERM; finished trials and every trial's last.pt are kept; ``--resume`` continues).
    """
    from glider_rl import compare, sweep
    from glider_rl.cluster import BackendError
    from glider_rl.records import OutputDirectoryError, RunDirectory, read_json, run_metadata, write_json
    from glider_rl.workers import available_cores

    parser = argparse.ArgumentParser(prog="glider-sweep", description=_plain(sweep_main.__doc__),
                                     formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("--config", type=Path, required=True, help="JSON file of TrainConfig fields: the base recipe")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4], help="one trial per seed and point")
    parser.add_argument("--grid", nargs="*", default=[], metavar="KEY=V1,V2",
                        help="config values to sweep, dotted for the agent (agent.actor_lr=1e-4,3e-4)")
    parser.add_argument("--out", type=Path, required=True, help="sweep directory (trials/, tune/, sweep.csv, ...)")
    parser.add_argument("--backend", default="ray", choices=("ray", "local"),
                        help="ray: Ray Tune trials of one CPU each; local: one after another in this process")
    parser.add_argument("--address", default=None, help="with --backend ray: a running cluster, e.g. HOST:6379")
    parser.add_argument("--resume", action="store_true", help="continue a stopped sweep in --out (Tune's restore)")
    parser.add_argument("--force", action="store_true", help="clear a non-empty --out first")
    parser.add_argument("--eval-launch", nargs="+", default=list(sweep.Matrix.launches), help="evaluation launches")
    parser.add_argument("--eval-condition", nargs="+", default=list(sweep.Matrix.conditions),
                        help="evaluation conditions")
    parser.add_argument("--eval-runs", type=int, default=sweep.Matrix.runs, help="dispersed runs per evaluation cell")
    parser.add_argument("--eval-max-flight-time-s", type=float, default=None, help="truncate evaluation glides")
    parser.add_argument("--jobs", type=int, default=available_cores(), help="evaluation worker processes (local)")
    args = parser.parse_args(argv)
    folder = RunDirectory(args.out)
    try:
        _check_folder_and_backend(args, sweep.SweepError)
        if any(seed < 0 for seed in args.seeds):
            raise sweep.SweepError(f"--seeds must be non-negative, got {args.seeds}")
        repeated = [s for i, s in enumerate(args.seeds) if s in args.seeds[:i]]
        if repeated:
            raise sweep.SweepError(f"--seeds gives {repeated[0]} twice; each seed is one trial")
        base = read_json(args.config, "--config")
        grid = sweep.parse_grid(args.grid)
        todo = sweep.trials(sorted(args.seeds), grid)
        for trial in todo:
            sweep.trial_config(base, trial)  # every trial's config is checked before anything runs
        compare.check_inputs([], args.eval_launch, args.eval_condition, args.eval_runs, None)
        identity = {"config": base, "seeds": sorted(args.seeds), "grid": grid,
                    "eval_launch": [a.upper() for a in args.eval_launch], "eval_condition": args.eval_condition,
                    "eval_runs": args.eval_runs, "eval_max_flight_time_s": args.eval_max_flight_time_s}
        folder.prepare(force=args.force, resume=args.resume)
        if args.resume:
            sweep.check_resume(args.out, identity)
        write_json(args.out / sweep.RECORD, identity)
        if args.backend == "ray":
            unfinished = sweep.run_ray(todo, base, args.out, args.address, args.resume)
        else:
            unfinished = sweep.run_local(todo, base, args.out)
        if unfinished:
            print(f"glider-sweep: {stopped_by()}; {len(todo) - len(unfinished)} of {len(todo)} trials finished, "
                  f"every trial's last.pt kept in {args.out} (continue with --resume)", file=sys.stderr)
            return 130
        matrix = sweep.Matrix(tuple(a.upper() for a in args.eval_launch), tuple(args.eval_condition),
                              args.eval_runs, max_flight_time_s=args.eval_max_flight_time_s)
        evaluation_backend = "ray" if args.backend == "ray" else "pool"
        table = sweep.evaluate(todo, args.out, matrix, args.jobs, evaluation_backend, args.address)
        markdown = sweep.write_results(table, todo, args.out, {"argv": argv if argv is not None else sys.argv[1:],
                                                                "trials": [t.name for t in todo],
                                                                "matrix": dataclasses.asdict(matrix),
                                                                **run_metadata(None)})
    except (sweep.SweepError, compare.CompareError, BackendError, OutputDirectoryError, UnknownLaunchConditionError,
            ValueError, OSError) as error:
        return _fail("glider-sweep", error)
    except KeyboardInterrupt:
        print(f"glider-sweep: {stopped_by()}; every trial's last.pt kept in {args.out} (continue with --resume)",
              file=sys.stderr)
        return 130
    finally:
        folder.release()
    print(markdown, end="")
    print(f"glider-sweep: wrote {args.out / 'sweep.csv'}, sweep.md, learning_curves.png")
    return 0


@_command("glider-replay")
def replay_main(argv: list[str] | None = None) -> int:
    """``glider-replay CSV... --acmi``: trajectory CSVs as Tacview ACMI files (open them in Tacview)."""
    from glider_rl.acmi import ReplayError, write_acmi

    parser = argparse.ArgumentParser(prog="glider-replay", description=_plain(replay_main.__doc__),
                                     formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("csv", nargs="+", type=Path, help="trajectory CSVs written by glider-compare")
    parser.add_argument("--acmi", action="store_true", required=True, help="write <csv stem>.acmi (Tacview)")
    parser.add_argument("--launch", default=None,
                        help="the launch whose latitude and longitude place the glide (default: read from the "
                             "file name <controller>_<launch>_..., else LC1)")
    parser.add_argument("--out", type=Path, default=None, help="folder for the .acmi files (default: beside each CSV)")
    args = parser.parse_args(argv)
    written = []
    try:
        if args.out is not None and args.out.exists() and not args.out.is_dir():
            raise ReplayError(f"--out {args.out} is a file, not a folder")
        for csv in args.csv:
            if not csv.is_file():
                raise ReplayError(f"{csv} does not exist")
            launch = get_launch(args.launch or _launch_in_name(csv.stem))
            target = (args.out / f"{csv.stem}.acmi") if args.out is not None else None
            written.append(write_acmi(csv, launch, target))
    except (ReplayError, UnknownLaunchConditionError) as error:
        return _fail("glider-replay", error)
    for path in written:
        print(f"glider-replay: wrote {path}")
    return 0


def _launch_in_name(stem: str) -> str:
    """The launch in a comparison trajectory's name (``<controller>_<launch>_<condition>_<run>``), else LC1."""
    names = [part for part in stem.split("_") if part.upper() in LAUNCH_CONDITIONS]
    return names[-1].upper() if names else "LC1"


@_command("glider-jsbsim")
def jsbsim_main(argv: list[str] | None = None) -> int:
    """``glider-jsbsim SCRIPT --out DIR``: fly a stock JSBSim script of the installed aircraft, no project code.

    What ``jsbsim --root <root> scripts/SCRIPT.xml`` does from a checkout, for an installed package: the
    script runs in JSBSim against the bundled root, and its output files land in --out.
    """
    from glider_rl.assets import jsbsim_root, run_script, stock_scripts

    parser = argparse.ArgumentParser(prog="glider-jsbsim", description=_plain(jsbsim_main.__doc__),
                                     formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    parser.add_argument("script", nargs="?", default=None,
                        help=f"a stock script name or file: {', '.join(stock_scripts())}")
    parser.add_argument("--out", type=Path, default=Path("."), help="folder for the script's output files")
    parser.add_argument("--flightgear", action="store_true",
                        help="also stream to FlightGear (data_output/flightgear.xml: UDP localhost:5550, watch with "
                             "fgfs --fdm=null --native-fdm=socket,in,60,,5550,udp)")
    parser.add_argument("--list", action="store_true", help="list the stock scripts and the JSBSim root, and exit")
    args = parser.parse_args(argv)
    if args.list or args.script is None:
        print(f"JSBSim root: {jsbsim_root()}\nscripts: {', '.join(stock_scripts())}")
        return 0 if args.list else 2
    try:
        written = run_script(args.script, args.out, flightgear=args.flightgear)
    except (AircraftNotFoundError, SimulationError, OSError) as error:
        return _fail("glider-jsbsim", error)
    for path in written:
        print(f"glider-jsbsim: wrote {path}")
    return 0
