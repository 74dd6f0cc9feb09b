"""``glider-sweep``: seeds x a config grid of glider-train, then one shared evaluation."""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

from glider_rl.cli.runner import argument_parser, check_folder_and_backend, command, fail, worker_jobs
from glider_rl.common.termination import stopped_by
from glider_rl.sim.launch import (
    UnknownLaunchConditionError,
)


@command("glider-sweep")
def main(argv: list[str] | None = None) -> int:
    """``glider-sweep``: glider-train over seeds x a config grid (Ray Tune, or locally), then one shared evaluation.

    Exit status: 0 when every trial finished and was evaluated, 2 for bad input, 130 when
    interrupted (143 after SIGTERM; finished trials and every trial's last.pt are kept; ``--resume`` continues).
    """
    from glider_rl.common.records import OutputDirectoryError, RunDirectory, read_json, run_metadata, write_json
    from glider_rl.evaluation import scenarios
    from glider_rl.parallel.cluster import BackendError
    from glider_rl.training import sweep

    parser = argument_parser("glider-sweep", main.__doc__)
    trials = parser.add_argument_group("the trials", "one glider-train run per seed and grid point")
    trials.add_argument("--config", type=Path, required=True, help="JSON file of TrainConfig fields: the base recipe")
    trials.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4], help="one trial per seed and point")
    trials.add_argument("--grid", nargs="*", default=[], metavar="KEY=V1,V2",
                        help="config values to sweep, dotted for the agent (agent.actor_lr=1e-4,3e-4)")
    evaluation = parser.add_argument_group("the evaluation", "every trial's best.pt on the same scenarios")
    evaluation.add_argument("--eval-launch", nargs="+", default=list(sweep.Matrix.launches),
                            help="evaluation launches")
    evaluation.add_argument("--eval-condition", nargs="+", default=list(sweep.Matrix.conditions),
                            help="evaluation conditions")
    evaluation.add_argument("--eval-runs", type=int, default=sweep.Matrix.runs,
                            help="dispersed runs per evaluation cell")
    evaluation.add_argument("--eval-max-flight-time-s", type=float, default=None, help="truncate evaluation glides")
    output = parser.add_argument_group("output", "the sweep directory")
    output.add_argument("--out", type=Path, required=True, help="sweep directory (trials/, tune/, sweep.csv, ...)")
    output.add_argument("--resume", action="store_true", help="continue a stopped sweep in --out (Tune's restore)")
    output.add_argument("--force", action="store_true", help="clear a non-empty --out first")
    execution = parser.add_argument_group("execution", "where the trials and glides run")
    execution.add_argument("--backend", default="ray", choices=("ray", "local"),
                           help="ray: Ray Tune trials of one CPU each; local: one after another in this process")
    execution.add_argument("--address", default=None, help="with --backend ray: a running cluster, e.g. HOST:6379")
    execution.add_argument("--jobs", type=int, default=None,
                           help="evaluation worker processes (local), at most the cores (default: the cores)")
    args = parser.parse_args(argv)
    folder = RunDirectory(args.out)
    try:
        check_folder_and_backend(args, sweep.SweepError)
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
        scenarios.check_inputs([], args.eval_launch, args.eval_condition, args.eval_runs, None)
        identity = {"config": base, "seeds": sorted(args.seeds), "grid": grid,
                    "eval_launch": [a.upper() for a in args.eval_launch], "eval_condition": args.eval_condition,
                    "eval_runs": args.eval_runs, "eval_max_flight_time_s": args.eval_max_flight_time_s}
        args.jobs = worker_jobs("glider-sweep", args.jobs, sweep.SweepError)  # last: said of good input only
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
    except (sweep.SweepError, scenarios.CompareError, BackendError, OutputDirectoryError, UnknownLaunchConditionError,
            ValueError, OSError) as error:
        return fail("glider-sweep", error)
    except KeyboardInterrupt:
        print(f"glider-sweep: {stopped_by()}; every trial's last.pt kept in {args.out} (continue with --resume)",
              file=sys.stderr)
        return 130
    finally:
        folder.release()
    print(markdown, end="")
    print(f"glider-sweep: wrote {args.out / 'sweep.csv'}, sweep.md, learning_curves.png")
    return 0
