"""``glider-train``: train the DDPG agent, resume a run, and the run config from --config or the run directory."""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

from glider_rl.cli.runner import argument_parser, check_force_or_resume, command, fail, worker_jobs
from glider_rl.common.termination import stopped_by
from glider_rl.sim.launch import (
    LAUNCH_CONDITIONS,
    UnknownLaunchConditionError,
    get_launch,
)


@command("glider-train")
def main(argv: list[str] | None = None) -> int:
    """``glider-train``: train the DDPG agent (Sec. 2.3) on the glider env and keep the best model.

    Exit status: 0 finished, 2 bad input, 130 interrupted (143 after SIGTERM; ``last.pt`` holds the run up to the last
    whole episode; ``--resume`` continues it to the same result).
    """
    from glider_rl.common.records import OutputDirectoryError, RunDirectory
    from glider_rl.envs.reward import UnknownRewardError
    from glider_rl.sim.conditions import UnknownConditionError

    epilog = ("A budget (--episodes or --steps) is required unless --config or --resume gives one. Shipped "
              "recipes (--config NAME): " + "; ".join(_recipes()) + ". paper is the paper's Sec. 2.3 "
              "configuration (DDPG 400-300, batch norm, the eqs. 7-8 reward); ddpg trained the shipped policy.")
    parser = argument_parser("glider-train", main.__doc__, epilog)
    task = parser.add_argument_group("the task", "what is learned: a --config, and options that override its fields")
    task.add_argument("--config", default=None,
                      help="a JSON file of TrainConfig fields (agent: DDPGConfig), or a shipped recipe by name "
                           "(--list-configs): ddpg is the shipped policy's, paper the paper's Sec. 2.3 setup")
    task.add_argument("--launch", default=None,
                      help=f"launch condition: {', '.join(LAUNCH_CONDITIONS)} (default: --config's, else LC1)")
    task.add_argument("--condition", default=None,
                      help="calm, wind, random-wind, turbulence, gusts or a + combination "
                           "(default: --config's, else calm)")
    task.add_argument("--reward", default=None, help="paper (eqs. 7-8) or range (default: --config's, else paper)")
    task.add_argument("--seed", type=int, default=None,
                      help="seed of the env, the networks and the noise (default: --config's, else 0)")
    budget_group = parser.add_argument_group("the budget", "one of them, here or in --config")
    budget = budget_group.add_mutually_exclusive_group()
    budget.add_argument("--episodes", type=int, default=None,
                        help="training budget in episodes (a budget is required, here or in --config)")
    budget.add_argument("--steps", type=int, default=None, help="training budget in env steps")
    budget_group.add_argument("--dagger-rounds", type=int, default=None,
                              help="DAgger rounds after the budget (TrainConfig.dagger_rounds); with --resume, a "
                                   "finished run is extended to this many in all")
    run = parser.add_argument_group("the run", "where it is written, and how")
    run.add_argument("--out", type=Path, default=None, help="run directory, required (locked while the run writes)")
    run.add_argument("--resume", action="store_true", help="continue the run in --out from its last.pt")
    run.add_argument("--force", action="store_true", help="clear a non-empty run directory first")
    run.add_argument("--no-save-buffer", action="store_true",
                     help="leave the replay buffer out of last.pt (about 100 bytes per transition); a resume "
                          "then starts from an empty buffer and is not a continuation")
    run.add_argument("--jobs", type=int, default=None,
                     help="processes that fly a DAgger round's glides, at most the cores (default: the cores); the "
                          "run does not depend on it")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--list-configs", action="store_true", help="list the shipped recipes and exit")
    args = parser.parse_args(argv)
    from glider_rl.parallel.workers import WorkerLost
    from glider_rl.rl.ddpg import CheckpointError  # torch: imported once the options are parsed, not for --help

    if args.list_configs:
        return _list_configs()
    if args.out is None:
        return fail("glider-train", ValueError("--out is required (the run directory)"))
    folder = RunDirectory(args.out)
    try:
        if args.resume and args.config is not None:
            raise ValueError("--resume continues the run with its own config.json; --config cannot change it")
        check_force_or_resume(args, ValueError)
        config = _train_config(args)
        args.jobs = worker_jobs("glider-train", args.jobs, ValueError)  # last: a capped --jobs is said of good input
        folder.prepare(force=args.force, resume=args.resume)
    except (UnknownLaunchConditionError, UnknownConditionError, UnknownRewardError, CheckpointError,
            OutputDirectoryError, ValueError, OSError) as error:
        folder.release()
        return fail("glider-train", error)
    try:
        return _train(args, config)
    except OSError as error:  # a full disk, a vanished folder: the run failed; last.pt is the last whole one
        print(f"glider-train: error: {error}", file=sys.stderr)
        return 1
    except (UnknownLaunchConditionError, UnknownConditionError, UnknownRewardError, CheckpointError,
            ValueError) as error:
        return fail("glider-train", error)
    except WorkerLost as error:  # a DAgger glide killed its worker twice; last.pt holds the last checkpoint
        print(f"glider-train: error: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:  # before the loop took over Ctrl-C (building the env, loading a checkpoint)
        print(f"glider-train: {stopped_by()} before training started; nothing was changed", file=sys.stderr)
        return 130
    finally:
        folder.release()


def _train(args: argparse.Namespace, config) -> int:
    from glider_rl.training.trainer import Trainer, configure_torch

    configure_torch(config.torch_threads)
    trainer = Trainer(config, args.out, save_buffer=not args.no_save_buffer, jobs=args.jobs)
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


def _list_configs() -> int:
    """The shipped recipes, one per line."""
    for line in _recipes():
        print(line)
    return 0


def _recipes() -> list[str]:
    """Each shipped recipe as ``name: budget, launches, condition, reward, observation, exploration[, task][,
    action]``."""
    from glider_rl.common.records import read_json
    from glider_rl.sim.assets import configs_dir, shipped_configs

    lines = []
    for name in shipped_configs():
        data = read_json(configs_dir() / f"{name}.json", "a shipped recipe")
        budget = f"{data['steps']} steps" if data.get("steps") else f"{data.get('episodes')} episodes"
        launches = "+".join(data.get("launches") or [data.get("launch", "LC1")])
        target = data.get("task") == "target"  # rewarded by its env: the miss at the aim point
        lines.append(f"{name}: {budget}, {launches}, {data.get('condition', 'calm')}, reward "
                     f"{'target' if target else data.get('reward', 'paper')}, observation "
                     f"{data.get('observation', 'state')}, exploration {data.get('exploration', 'random')}"
                     + (", task target" if target else "")
                     + (f", action {data['action']}" if data.get("action", "fins") != "fins" else ""))
    return lines


def _train_config(args: argparse.Namespace):
    from glider_rl.common.records import read_json
    from glider_rl.envs.reward import make_reward
    from glider_rl.sim.assets import config_file
    from glider_rl.sim.conditions import get_conditions
    from glider_rl.training.config import TrainConfig

    if args.resume:
        base = _resumed_train_config(args.out / "config.json")
    elif args.config is not None:
        base = TrainConfig.from_dict(read_json(config_file(args.config), "--config"))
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
    if args.dagger_rounds is not None:
        overrides["dagger_rounds"] = args.dagger_rounds
    config = dataclasses.replace(base, **overrides)
    for name in config.training_launches():  # name errors first
        get_launch(name)
    get_conditions(config.condition), make_reward(config.reward)
    config.validate()
    return config


def _resumed_train_config(saved: Path):
    """The TrainConfig a run directory was started with, or an error saying why it is not a training run."""
    from glider_rl.common.records import read_json
    from glider_rl.training.config import TrainConfig

    if not saved.is_file():
        raise FileNotFoundError(f"cannot resume: {saved} does not exist")
    record = read_json(saved, "the run's config")
    if not isinstance(record, dict) or not isinstance(record.get("train"), dict):
        raise ValueError(f"cannot resume: {saved} is not a glider-train run's config (no 'train' entry; is "
                         f"{saved.parent} a comparison's or a sweep's folder?)")
    return TrainConfig.from_dict(record["train"])
