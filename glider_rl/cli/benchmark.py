"""``glider-benchmark``: SB3 SAC, TD3 and PPO from scratch on the ladder's rungs, through Ray Tune, as one table."""

from __future__ import annotations

import sys
from pathlib import Path

from glider_rl.cli.runner import argument_parser, check_folder_and_backend, command, fail


def _trials(args, benchmark) -> list:
    """Every (rung, algorithm, seed) trial, each algorithm's hyperparameters read (and checked) first."""
    from glider_rl.envs.ladder import LADDER

    todo = []
    for rung in args.rungs:
        for algo in args.algos:
            entry = benchmark.hyperparams(algo, LADDER[rung], args.hyperparams)
            benchmark.check_entry(algo, LADDER[rung], entry)
            steps = args.steps or int(entry.get("n_timesteps", 0))
            if steps <= 0:
                raise benchmark.BenchmarkError(f"{algo} on {rung}: no --steps and no n_timesteps in its entry")
            every = args.eval_every or max(steps // 10, 1)
            todo += [benchmark.BenchmarkTrial(algo, rung, seed, steps, every, args.curve_episodes, args.eval_episodes)
                     for seed in args.seeds]
    return todo


def _check(args, benchmark) -> None:
    check_folder_and_backend(args, benchmark.BenchmarkError)
    for name in ("steps", "eval_every"):
        if getattr(args, name) is not None and getattr(args, name) <= 0:
            raise benchmark.BenchmarkError(f"--{name.replace('_', '-')} must be a positive number of env steps")
    if args.curve_episodes < 1 or args.eval_episodes < 1:
        raise benchmark.BenchmarkError("--curve-episodes and --eval-episodes must be at least 1")
    if any(seed < 0 for seed in args.seeds) or len(set(args.seeds)) != len(args.seeds):
        raise benchmark.BenchmarkError(f"--seeds must be distinct and non-negative, got {args.seeds}")


@command("glider-benchmark")
def main(argv: list[str] | None = None) -> int:
    """``glider-benchmark``: SB3 learners trained from scratch on the ladder (no demonstrator, no LQR), on Ray Tune.

    Writes ``summary.csv``, ``summary.md`` (IQM across seeds with 95 % bootstrap intervals, the reference rows)
    and ``curves.png`` into ``--out``. Exit status: 0 when every trial finished, 2 for bad input, 130 when
    interrupted (143 after SIGTERM; finished trials are kept and ``--resume`` trains the others).
    """
    from glider_rl.common.records import OutputDirectoryError, RunDirectory, run_metadata, write_json, write_text
    from glider_rl.common.termination import stopped_by
    from glider_rl.parallel.cluster import BackendError
    from glider_rl.sim.assets import configs_dir
    from glider_rl.training import benchmark

    parser = argument_parser("glider-benchmark", main.__doc__)
    parser.add_argument("--algos", nargs="+", default=list(benchmark.FROM_SCRATCH), choices=benchmark.ALGOS,
                        help="SB3 algorithms (ddpg: the paper's hyperparameters)")
    parser.add_argument("--rungs", nargs="+", default=["Stabilise", "Heading"], choices=benchmark.RUNGS,
                        help="ladder rungs (glider_rl.envs.ladder)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4], help="one trial per seed")
    parser.add_argument("--steps", type=int, default=None, help="env steps per trial (default: n_timesteps)")
    parser.add_argument("--eval-every", type=int, default=None, help="env steps between curve points (steps / 10)")
    parser.add_argument("--curve-episodes", type=int, default=3, help="evaluation episodes per curve point")
    parser.add_argument("--eval-episodes", type=int, default=10, help="evaluation episodes of the final score")
    parser.add_argument("--hyperparams", type=Path, default=configs_dir() / "benchmark",
                        help="folder of rl-zoo3 files <algo>.yml")
    parser.add_argument("--out", type=Path, required=True, help="benchmark directory (trials/, tune/, summary.*)")
    parser.add_argument("--resume", action="store_true", help="keep the finished trials in --out, train the rest")
    parser.add_argument("--force", action="store_true", help="clear a non-empty --out first")
    parser.add_argument("--backend", default="ray", choices=("ray", "local"),
                        help="ray: Tune trials of one CPU each; local: one after another in this process")
    parser.add_argument("--address", default=None, help="with --backend ray: a running cluster, e.g. HOST:6379")
    args = parser.parse_args(argv)
    folder = RunDirectory(args.out)
    try:
        _check(args, benchmark)
        todo = _trials(args, benchmark)
        folder.prepare(force=args.force, resume=args.resume)
        if args.resume:
            print(f"glider-benchmark: resuming: {benchmark.check_kept(args.out, todo)} of {len(todo)} trials kept",
                  file=sys.stderr)
        write_json(args.out / "benchmark.json", {"argv": argv if argv is not None else sys.argv[1:],
                                                 "trials": [t.__dict__ for t in todo], **run_metadata(None)})
        run = benchmark.run_ray if args.backend == "ray" else benchmark.run_local
        unfinished = run(todo, args.out, args.hyperparams, **({"address": args.address} if args.backend == "ray"
                                                             else {}))
        if unfinished:
            print(f"glider-benchmark: {len(unfinished)} of {len(todo)} trials did not finish ({unfinished[0]}, ...); "
                  f"the finished ones are kept in {args.out} (continue with --resume)", file=sys.stderr)
            return 130
        results = [benchmark.kept_result(args.out / "trials" / t.name) for t in todo]
        table = benchmark.summary(results, benchmark.references(args.rungs, args.eval_episodes))
        write_text(args.out / "summary.csv", table.to_csv(index=False))
        markdown = benchmark.summary_markdown(table, args.eval_episodes)
        write_text(args.out / "summary.md", markdown)
        benchmark.curves_figure(todo, args.out, args.out / "curves.png")
    except (benchmark.BenchmarkError, BackendError, OutputDirectoryError, ValueError, OSError) as error:
        return fail("glider-benchmark", error)
    except KeyboardInterrupt:
        print(f"glider-benchmark: {stopped_by()}; finished trials kept in {args.out} (continue with --resume)",
              file=sys.stderr)
        return 130
    finally:
        folder.release()
    print(markdown, end="")
    print(f"glider-benchmark: wrote {args.out / 'summary.csv'}, summary.md, curves.png")
    return 0
