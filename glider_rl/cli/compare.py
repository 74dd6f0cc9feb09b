"""``glider-compare``: the options checked, the comparison flown and resumed, and its files and figures written."""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from pathlib import Path

from glider_rl.cli.runner import (
    airframe,
    airframe_arguments,
    argument_parser,
    check_folder_and_backend,
    command,
    fail,
    worker_jobs,
)
from glider_rl.common.termination import stopped_by
from glider_rl.controllers.variants import BASELINES, GUIDANCE_BASELINES, TARGET_GUIDANCE, VARIANTS
from glider_rl.envs.observations import OBSERVATIONS
from glider_rl.sim.assets import AircraftNotFoundError
from glider_rl.sim.launch import (
    LAUNCH_CONDITIONS,
    UnknownLaunchConditionError,
    get_launch,
)
from glider_rl.sim.simulator import GliderSim, SimulationError


@command("glider-compare")
def main(argv: list[str] | None = None) -> int:
    """``glider-compare``: fly controllers on identical seeded scenarios; write CSVs, stats and figures.

    Exit status: 0 when every run was flown, 1 when some ended in an error (the summary is still
    written and the errors are listed), 2 for bad input, 130 when interrupted (143 after SIGTERM; the runs flown so
    far are kept in --out; ``--resume`` flies the rest).
    """
    from glider_rl.common.records import OutputDirectoryError, RunDirectory
    from glider_rl.evaluation import rollout, scenarios
    from glider_rl.parallel.cluster import BACKENDS, BackendError
    from glider_rl.sim.conditions import UnknownConditionError

    parser = argument_parser("glider-compare", main.__doc__)
    parser.add_argument("--list", action="store_true", help="list the launches, conditions and controllers, and exit")
    controllers = parser.add_argument_group("controllers", "what flies (a learned --policy and the baselines)")
    controllers.add_argument("--controllers", nargs="+", default=None,
                             help=f"any of {', '.join(scenarios.CONTROLLERS)} ('learned' or 'ddpg' is the --policy); "
                                  f"--task target: {', '.join(TARGET_GUIDANCE)} or learned (a target policy such as "
                                  f"target.pt) (default: the baselines of the task, "
                                  f"{' and '.join(GUIDANCE_BASELINES)})")
    controllers.add_argument("--policy", default=None,
                             help="the learned controller: a glider-train checkpoint (.pt), a Stable-Baselines3 model "
                                  "(.zip: TD3, SAC, DDPG, PPO or A2C trained on a GliderEnv observation), or "
                                  "module:attr naming a Policy (reset(), __call__(obs) -> action), a class or a "
                                  "factory")
    controllers.add_argument("--label", default=None,
                             help="the learned controller's name in tables and files (default: the model's algorithm, "
                                  "e.g. ddpg, td3, sac; for module:attr the attr)")
    controllers.add_argument("--vecnormalize", default=None, metavar="FILE",
                             help="an SB3 VecNormalize statistics file saved with the .zip model: observations are "
                                  "normalised as in training")
    controllers.add_argument("--observation", default=None, choices=OBSERVATIONS,
                             help="the observation the model was trained on (default: from the model)")
    controllers.add_argument("--control-hz", type=float, default=None,
                             help="the control rate the model was trained at (default: from a .pt checkpoint or "
                                  "the glider-benchmark result.json beside a .zip, else 10)")
    scenarios_group = parser.add_argument_group("scenarios", "the scenarios every controller flies")
    scenarios_group.add_argument("--task", default="glide", choices=("glide", "target"),
                                 help="glide: the maximum-range glide along the course; target: glide to an aim point "
                                      "drawn per run over 15-90 %% of the footprint (the miss, CEP50 about the aim)")
    scenarios_group.add_argument("--footprint-bearings", type=int, default=36,
                                 help="--task target: the bearings of the footprint aim points are drawn in")
    scenarios_group.add_argument("--footprint-nodes", type=int, default=80,
                                 help="--task target: the footprint's collocation intervals per bearing")
    scenarios_group.add_argument("--launch", nargs="+", default=["LC1", "LC2"], help="launch conditions")
    scenarios_group.add_argument("--condition", nargs="+", default=["calm"],
                                 help="calm, wind, random-wind (0-30 kt drawn per run), turbulence, gusts or a + mix")
    scenarios_group.add_argument("--runs", type=int, default=5,
                                 help=f"dispersed runs per launch and condition (at most {scenarios.MAX_RUNS})")
    scenarios_group.add_argument("--uncertainty", nargs="+", default=["none"], metavar="LEVEL",
                                 help="what the controllers do not know, drawn per run: none, light, moderate or "
                                      "severe "
                                      "(model error, actuators, sensors; the same runs at every level)")
    scenarios_group.add_argument("--seed", type=int, default=0, help="base seed of the scenarios (non-negative)")
    scenarios_group.add_argument("--no-dispersion", action="store_true", help="fly every run from the nominal launch")
    scenarios_group.add_argument("--max-flight-time-s", type=float, default=None,
                                 help="truncate glides (default: the env's)")
    scenarios_group.add_argument("--limit", default="run", choices=scenarios.LIMITS,
                                 help="range limit per run: from its own launch state (run, about 5 s of IPOPT per new "
                                      "launch state, cached), from the nominal launch (nominal), or not at all (none)")
    scenarios_group.add_argument("--course-tolerance-km", type=float, default=rollout.COURSE_TOLERANCE_KM,
                                 help="a run is on course when abs(cross-track) at the end is under this; success = "
                                      "reached the ground inside the envelope and on course")
    airframe_arguments(scenarios_group)
    output = parser.add_argument_group("output", "what is written")
    output.add_argument("--out", type=Path, default=None,
                        help="output directory, required (locked while the run writes)")
    output.add_argument("--force", action="store_true", help="clear a non-empty --out first")
    output.add_argument("--resume", action="store_true",
                        help="keep the runs an interrupted comparison flew into --out and fly the rest")
    output.add_argument("--figures", nargs="+", default=["all"], metavar="LAUNCH:CONDITION",
                        help="the cells to draw, each in figures/<launch>_<condition>/: all, none, or e.g. LC1:calm")
    output.add_argument("--figure-run", type=int, default=0, help="the run whose trajectories the figures show")
    output.add_argument("--acmi", action="store_true",
                        help="also write Tacview ACMI: each trajectory (trajectories/*.acmi) and each cell's run with "
                             "every controller (trajectories/cell_*.acmi); --task target adds the run's aim point")
    output.add_argument("--quiet", action="store_true", help="no progress bar")
    execution = parser.add_argument_group("execution", "where the glides run")
    execution.add_argument("--jobs", type=int, default=None,
                           help="worker processes, at most the cores (default: the cores)")
    execution.add_argument("--backend", default="pool", choices=BACKENDS,
                           help="pool: processes on this machine (--jobs); ray: Ray tasks, one CPU each, on a local "
                                "Ray instance or the cluster at --address (needs the ray extra)")
    execution.add_argument("--address", default=None, help="with --backend ray: a running cluster, e.g. HOST:6379")
    args = parser.parse_args(argv)
    from glider_rl.rl.ddpg import CheckpointError  # torch: imported once the options are parsed, not for --help
    if args.list:
        print(_listing())
        return 0
    if args.out is None:
        return fail("glider-compare", ValueError("--out is required (the output directory)"))
    folder = RunDirectory(args.out)
    try:
        learner = _check_compare_args(args)
        folder.prepare(force=args.force, resume=args.resume)
        return _run_comparison(args, argv, learner)
    except (scenarios.CompareError, CheckpointError, UnknownLaunchConditionError, UnknownConditionError,
            OutputDirectoryError, BackendError, AircraftNotFoundError, SimulationError) as error:
        return fail("glider-compare", error)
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


def _listing() -> str:
    from glider_rl.evaluation import scenarios
    from glider_rl.sim.conditions import PRESETS

    launches = "\n".join(f"  {lc.name:<6} {lc.altitude_ft:.0f} ft, Mach {lc.mach:g}, alpha {lc.alpha_deg:g} deg"
                         for lc in LAUNCH_CONDITIONS.values())
    conditions = ", ".join(PRESETS) + " (combine with +, e.g. wind+turbulence)"
    from glider_rl.controllers.variants import ORACLES
    from glider_rl.sim.uncertainty import LEVELS, PARTS

    controllers = ", ".join(VARIANTS) + f"; learned (alias ddpg): the --policy ({', '.join(ORACLES)} is told the " \
        "true launch, wind and aircraft: for analysis, not a baseline)"
    return f"launches:\n{launches}\nconditions: {conditions}\ncontrollers: {controllers}\n" + \
        f"--task target controllers: {', '.join(TARGET_GUIDANCE)}\n" + \
        f"uncertainty: {', '.join(LEVELS)}; one part of a level: LEVEL-PART, PART one of {', '.join(PARTS)}\n" + \
        f"limits: {', '.join(scenarios.LIMITS)}"


def _check_compare_args(args: argparse.Namespace) -> tuple[str, object] | None:
    """Every option checked before anything is flown (CompareError names the option); the learner
    (its label and PolicySource) if a learned controller is compared."""

    from glider_rl.evaluation import scenarios

    _check_task(args)
    scenarios.check_inputs(args.controllers, args.launch, args.condition, args.runs, args.policy, args.limit,
                           args.uncertainty, (*scenarios.LEARNED, *TARGET_GUIDANCE) if args.task == "target"
                           else scenarios.CONTROLLERS)
    if not (math.isfinite(args.course_tolerance_km) and args.course_tolerance_km > 0):
        raise scenarios.CompareError(f"--course-tolerance-km must be a positive number, got {args.course_tolerance_km}")
    args.env_kwargs = airframe(args)
    if args.task == "target":
        from glider_rl.dynamics.footprint import FootprintConfig
        from glider_rl.envs.target import TargetConfig

        args.env_kwargs["target"] = TargetConfig(footprint=FootprintConfig(bearings=args.footprint_bearings,
                                                                           nodes=args.footprint_nodes))
    if args.max_flight_time_s is not None:
        args.env_kwargs["max_flight_time_s"] = args.max_flight_time_s
    args.cells = _figure_cells(args.figures, [a.upper() for a in args.launch], args.condition)
    learner = _learner(args)
    _check_numbers(args)
    check_folder_and_backend(args, scenarios.CompareError)
    args.jobs = worker_jobs("glider-compare", args.jobs, scenarios.CompareError)  # last: said of good input only
    return learner


def _check_task(args: argparse.Namespace) -> None:
    """The task's controllers (its baselines by default) and its options."""
    from glider_rl.evaluation.scenarios import CompareError

    if args.controllers is None:
        args.controllers = list(GUIDANCE_BASELINES if args.task == "target" else BASELINES)
    if args.task == "target":
        if args.footprint_bearings < 4:
            raise CompareError(f"--footprint-bearings must be at least 4, got {args.footprint_bearings}")
        if args.footprint_nodes < 10:
            raise CompareError(f"--footprint-nodes must be at least 10, got {args.footprint_nodes}")


def _learner(args: argparse.Namespace) -> tuple[str, object] | None:
    """The learned controller's label and PolicySource (loaded once, so a bad policy fails here); the
    learned names in --controllers become that label."""
    from glider_rl.controllers.learned import PolicyError, PolicySource
    from glider_rl.evaluation import runner, scenarios

    if not any(c in scenarios.LEARNED for c in args.controllers):
        if args.policy or args.label or args.vecnormalize:
            raise scenarios.CompareError("--policy, --label and --vecnormalize need 'learned' in --controllers")
        return None
    source = PolicySource(args.policy, args.vecnormalize, args.observation, args.control_hz)
    try:
        label, _ = runner.learned_controller(source, args.label)
    except PolicyError as error:
        raise scenarios.CompareError(str(error)) from None
    args.controllers = list(dict.fromkeys(label if c in scenarios.LEARNED else c for c in args.controllers))
    return label, source


def _check_numbers(args: argparse.Namespace) -> None:
    from glider_rl.evaluation.scenarios import CompareError

    if args.seed < 0:
        raise CompareError(f"--seed must be a non-negative integer, got {args.seed}")
    if args.max_flight_time_s is not None and not (math.isfinite(args.max_flight_time_s)
                                                   and args.max_flight_time_s > 0):
        raise CompareError(f"--max-flight-time-s must be a positive number, got {args.max_flight_time_s}")
    if not 0 <= args.figure_run < args.runs:
        raise CompareError(f"--figure-run must be between 0 and --runs - 1 = {args.runs - 1}, got {args.figure_run}")


def _figure_cells(figures: list[str], launches: list[str], conditions: list[str]) -> list[tuple[str, str]]:
    """--figures as (launch, condition) cells of the comparison."""
    from glider_rl.evaluation import scenarios
    every = [(launch, condition) for launch in launches for condition in conditions]
    if figures == ["all"]:
        return every
    if figures == ["none"]:
        return []
    cells = []
    for item in figures:
        launch, _, condition = item.partition(":")
        if (launch.upper(), condition) not in every:
            raise scenarios.CompareError(f"--figures {item!r} is not a cell of this comparison; use all, none or "
                                       f"LAUNCH:CONDITION with {', '.join(f'{a}:{b}' for a, b in every)}")
        cells.append((launch.upper(), condition))
    return cells


def _run_comparison(args: argparse.Namespace, argv: list[str] | None, learner) -> int:

    from tqdm import tqdm

    from glider_rl.common import cache
    from glider_rl.common.records import run_metadata, write_json, write_text
    from glider_rl.evaluation import reports, runner, scenarios, statistics
    from glider_rl.viz import plots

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
    if args.task == "target":
        return _run_target(args, argv, launches, learner)
    todo = scenarios.grid(args.controllers, launches, args.condition, args.runs, args.seed, args.uncertainty)
    runs_dir = args.out / "runs"
    done, damaged = _kept_rows(todo, runs_dir)
    remaining = [s for s in todo if s.name not in done]
    if done or damaged:
        note = f" ({damaged} damaged run files flown again)" if damaged else ""
        print(f"glider-compare: resuming: {len(done)} runs kept, {len(remaining)} to fly{note}", file=sys.stderr)

    def bar(it):
        return tqdm(it, total=len(remaining), unit="glide", disable=args.quiet, dynamic_ncols=True)

    def keep(row: dict) -> None:
        write_json(runs_dir / f"{scenarios.scenario_of(row).name}.json", row)

    nodes: dict[str, int] = {}
    summary = runner.run_all(remaining, learner, args.out / "trajectories", args.jobs,
                              disperse=not args.no_dispersion, progress=bar, env_kwargs=args.env_kwargs,
                              limit_mode=args.limit, on_row=keep, done=list(done.values()),
                              backend=args.backend, address=args.address, nodes=nodes)
    if nodes:
        write_json(args.out / "ray_nodes.json", nodes)
    summary = statistics.judge(summary, args.course_tolerance_km)
    stats = statistics.per_cell(summary)
    write_text(args.out / "summary.csv", summary.to_csv(index=False))
    write_text(args.out / "stats.csv", stats.to_csv(index=False))
    write_text(args.out / "summary.md", reports.markdown(stats))
    write_json(args.out / "config.json", {"argv": argv if argv is not None else sys.argv[1:],
                                          "scenarios": len(todo), "learned": learner[0] if learner else None,
                                          **run_metadata(args.seed)})
    if args.acmi:
        _write_acmi(todo, args.out / "trajectories")
    drawn = _compare_figures(args, summary, args.out, plots)
    if len(args.uncertainty) > 1:
        write_text(args.out / "robustness.md", reports.degradation(stats))
        plots.robustness(stats, args.out / "figures" / "robustness.png")
    print(reports.text_table(stats), end="")
    print(f"glider-compare: wrote {args.out}/: summary.csv, stats.csv, summary.md, trajectories/"
          f"{' (with .acmi)' if args.acmi else ''}{f', figures/ ({drawn} cells)' if drawn else ''}")
    return _said_errors(summary)


def _run_target(args: argparse.Namespace, argv: list[str] | None, launches: list[str], learner) -> int:
    """``--task target``: the footprints solved once here, the runs flown (and resumed) as the glide's, the miss
    tables and a figure per cell written."""
    from tqdm import tqdm

    from glider_rl.common.records import run_metadata, write_json, write_text
    from glider_rl.dynamics.footprint import footprint
    from glider_rl.evaluation import runner, scenarios, targeting
    from glider_rl.viz import plots

    config = args.env_kwargs["target"]
    footprints = {launch: footprint(launch, config=config.footprint) for launch in launches}  # before the workers
    todo = targeting.grid(args.controllers, launches, args.condition, args.runs, args.seed, args.uncertainty)
    runs_dir = args.out / "runs"
    done, damaged = _kept_rows(todo, runs_dir, targeting.TARGET_COLUMNS)
    remaining = [s for s in todo if s.name not in done]
    if done or damaged:
        note = f" ({damaged} damaged run files flown again)" if damaged else ""
        print(f"glider-compare: resuming: {len(done)} runs kept, {len(remaining)} to fly{note}", file=sys.stderr)

    def keep(row: dict) -> None:
        write_json(runs_dir / f"{scenarios.scenario_of(row).name}.json", row)

    summary = runner.run_all(remaining, learner, args.out / "trajectories", args.jobs, disperse=not args.no_dispersion,
                             progress=lambda it: tqdm(it, total=len(remaining), unit="glide", disable=args.quiet,
                                                      dynamic_ncols=True),
                             env_kwargs=args.env_kwargs, on_row=keep, done=list(done.values()), backend=args.backend,
                             address=args.address, task="target")
    stats = targeting.per_cell(summary)
    write_text(args.out / "summary.csv", summary.to_csv(index=False))
    write_text(args.out / "stats.csv", stats.to_csv(index=False))
    write_text(args.out / "summary.md", targeting.markdown(stats))
    write_json(args.out / "config.json", {"argv": argv if argv is not None else sys.argv[1:], "task": "target",
                                          "scenarios": len(todo), **run_metadata(args.seed)})
    if args.acmi:
        _write_acmi(todo, args.out / "trajectories", _aims_ne_ft(summary))
    drawn = 0
    for launch, condition in args.cells:
        cell = summary[(summary.launch == launch) & (summary.condition == condition)
                       & (summary.uncertainty == args.uncertainty[0])]
        tracks = _target_tracks(args, cell)
        stem = f"{launch}_{condition.replace('+', '-')}"
        plots.target_cell(footprints[launch].boundary, cell, tracks, args.out / "figures" / f"{stem}.png",
                          f"{launch} {condition}")
        drawn += 1
    print(targeting.markdown(stats), end="")
    print(f"glider-compare: wrote {args.out}/: summary.csv, stats.csv, summary.md, trajectories/"
          f"{' (with .acmi)' if args.acmi else ''}{f', figures/ ({drawn} cells)' if drawn else ''}")
    return _said_errors(summary)


def _aims_ne_ft(summary) -> dict[tuple[str, str, int, str], tuple[float, float]]:
    """Each run's aim point (common to its controllers), ft north and east of the launch point, by (launch,
    condition, run, uncertainty): the summary's m along and across the course, the launch's heading (the env's)."""
    from glider_rl.common.units import M_TO_FT, from_course_frame

    aims = {}
    for row in summary.to_dict("records"):
        if math.isfinite(row["aim_downrange_m"]):  # a run that failed before its reset has none
            aims[(row["launch"], row["condition"], int(row["run"]), row["uncertainty"])] = from_course_frame(
                row["aim_downrange_m"] * M_TO_FT, row["aim_crossrange_m"] * M_TO_FT,
                math.radians(get_launch(row["launch"]).heading_deg))
    return aims


def _target_tracks(args: argparse.Namespace, cell) -> dict:
    """The ground tracks of a target cell's runs, by (controller, run), read back from the trajectory CSVs."""
    import pandas as pd

    from glider_rl.evaluation.scenarios import scenario_of

    tracks = {}
    for row in cell.to_dict("records"):
        path = args.out / "trajectories" / f"{scenario_of(row).name}.csv"
        if path.is_file():
            tracks[(row["controller"], int(row["run"]))] = pd.read_csv(path, usecols=["downrange_m", "crossrange_m"])
    return tracks


def _kept_rows(todo: list, runs_dir: Path, columns: tuple[str, ...] | None = None) -> tuple[dict[str, dict], int]:
    """The rows an interrupted comparison left in ``runs/`` (by scenario name), and how many files were damaged."""
    done, damaged = {}, 0
    for scenario in todo:
        path = runs_dir / f"{scenario.name}.json"
        if path.is_file():
            row = _kept_row(path, scenario, columns)
            if row is None:
                damaged += 1
            else:
                done[scenario.name] = row
    return done, damaged


def _said_errors(summary) -> int:
    """Exit status 1 and the first few errors on stderr if any run ended in one, else 0."""
    errors = summary[summary.termination.astype(str).str.startswith("error")]
    if not len(errors):
        return 0
    print(f"glider-compare: {len(errors)} of {len(summary)} runs ended in an error:", file=sys.stderr)
    for row in errors.head(5).itertuples():
        print(f"  {row.controller} {row.launch} {row.condition} run {row.run}: {row.termination}", file=sys.stderr)
    return 1


_IDENTITY = ("task", "controllers", "launch", "condition", "uncertainty", "runs", "seed", "policy", "vecnormalize",
             "observation",
             "control_hz", "no_dispersion", "max_flight_time_s", "limit", "root", "aircraft")


def _comparison_identity(args: argparse.Namespace, learner) -> dict:
    """Everything a comparison's rows depend on: its options, and the content of the policy and aircraft files."""
    from glider_rl.controllers.learned import source_digests
    from glider_rl.sim.assets import aircraft_digest

    identity = {k: getattr(args, k) for k in _IDENTITY}
    identity.update(source_digests(learner[1]) if learner is not None else {})
    identity["aircraft_sha256"] = aircraft_digest(args.env_kwargs.get("root"), args.aircraft)
    return identity


def _check_same_comparison(record: Path, identity: dict) -> None:
    """CompareError unless ``record`` (comparison.json) describes the same comparison as ``identity``."""
    from glider_rl.common.records import changed_keys, read_record
    from glider_rl.evaluation import scenarios

    try:
        changed = changed_keys(read_record(record, "comparison"), identity)
    except ValueError as error:
        raise scenarios.CompareError(str(error)) from None
    if changed:
        names = {"policy_sha256": "the --policy file's content", "vecnormalize_sha256": "the --vecnormalize file's "
                 "content", "aircraft_sha256": "the aircraft's XML files"}
        raise scenarios.CompareError(f"--resume: {record.parent} holds a different comparison (differs in "
                                   f"{', '.join(names.get(k, '--' + k.replace('_', '-')) for k in changed)})")


def _kept_row(path: Path, scenario, columns: tuple[str, ...] | None = None) -> dict | None:
    """A run file of an interrupted comparison, if it holds that scenario's whole row (else None: fly it again)."""
    from glider_rl.evaluation import scenarios
    try:
        row = json.loads(path.read_text())
    except (ValueError, OSError):
        return None
    if not isinstance(row, dict) or set(row) != set(columns or scenarios.SUMMARY_COLUMNS):
        return None
    try:
        return row if scenarios.scenario_of(row) == scenario else None
    except (KeyError, TypeError, ValueError):
        return None


def _write_acmi(todo, folder: Path, aims: dict[tuple[str, str, int, str], tuple[float, float]] | None = None) -> None:
    """An .acmi beside each trajectory CSV, and per cell and run one with every controller (cell_<...>.acmi); with
    ``aims`` (by launch, condition, run and level: ft north and east of the launch), each run's aim point in both."""
    import pandas as pd

    from glider_rl.common.records import write_text
    from glider_rl.evaluation.scenarios import cell_name
    from glider_rl.viz.acmi import cell_acmi, to_acmi

    aims = aims or {}  # the glide task's runs have none
    controllers = list(dict.fromkeys(s.controller for s in todo))  # in --controllers order: one id, one colour each
    cells: dict[tuple[str, str, int, str], dict[str, pd.DataFrame]] = {}
    for scenario in todo:
        csv = folder / f"{scenario.name}.csv"
        if csv.is_file():
            trajectory = pd.read_csv(csv)  # read once, for its own file and its cell's
            key = (scenario.launch, scenario.condition, scenario.run, scenario.uncertainty)
            write_text(csv.with_suffix(".acmi"), to_acmi(trajectory, get_launch(scenario.launch), scenario.controller,
                                                         title=scenario.name,
                                                         index=controllers.index(scenario.controller),
                                                         aim_ne_ft=aims.get(key)))
            cells.setdefault(key, {})[scenario.controller] = trajectory
    for (launch, condition, run, level), flown in cells.items():
        stem = cell_name(launch, condition, run, level)
        ordered = {c: flown[c] for c in controllers if c in flown}
        write_text(folder / f"cell_{stem}.acmi", cell_acmi(ordered, get_launch(launch), title=f"cell {stem}",
                                                          indices={c: controllers.index(c) for c in ordered},
                                                          aim_ne_ft=aims.get((launch, condition, run, level))))


def _compare_figures(args: argparse.Namespace, summary, out: Path, plots) -> int:
    """The figures of each --figures cell in figures/<launch>_<condition>/ (at the first --uncertainty level); the
    number of cells drawn."""
    import pandas as pd

    from glider_rl.evaluation import scenarios
    progress = [Path(args.policy).parent / "progress.csv"] if args.policy and args.policy.endswith(".pt") else []
    drawn, level = 0, args.uncertainty[0]
    summary = summary[(summary.uncertainty == level) | (summary.run == scenarios.NOMINAL_RUN)]
    for launch, condition in args.cells:
        trajectories = {}
        for controller in args.controllers:
            name = scenarios.Scenario(controller, launch, condition, args.figure_run, seed=0, uncertainty=level).name
            path = out / "trajectories" / f"{name}.csv"
            if path.is_file():
                trajectories[controller] = pd.read_csv(path)
        if not trajectories:
            continue
        cell = summary[(summary.launch == launch) & ((summary.condition == condition) | (summary.run == -1))]
        plots.all_figures(trajectories, cell, condition, out / "figures" / f"{launch}_{condition.replace('+', '-')}",
                          f"{launch} {condition} run {args.figure_run}", [p for p in progress if p.is_file()],
                          reference_schedule(args, summary, launch, condition))
        drawn += 1
    return drawn


def reference_schedule(args: argparse.Namespace, summary, launch: str, condition: str):
    """The optimal schedule for the figure run's launch state (cached by the comparison) in its steady wind (the
    run's own, where the condition draws one per run), or None."""
    from glider_rl.common.units import KT_TO_FPS
    from glider_rl.evaluation import runner
    from glider_rl.sim.conditions import Wind, get_conditions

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
    optimum = runner.range_limit(lc, conditions, GliderSim(args.env_kwargs.get("root"), args.aircraft))
    return optimum.schedule if optimum is not None else None
