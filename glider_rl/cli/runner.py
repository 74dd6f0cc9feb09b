"""What every command shares: its skeleton (SIGTERM, warnings, a closed pipe), one-line errors, the airframe
options and the --out checks."""

from __future__ import annotations

import argparse
import functools
import os
import signal
import sys
import threading
import warnings
from collections.abc import Callable
from pathlib import Path

from glider_rl.sim.simulator import GliderSim


def command(prog: str) -> Callable[[Callable[[list[str] | None], int]], Callable[[list[str] | None], int]]:
    """The skeleton every command shares: SIGTERM as Ctrl-C (exit 143), warnings as one line, a closed pipe.

    A reader that closes the pipe (``| head``) ends the command quietly with 141 (128 + SIGPIPE),
    as a shell tool does, instead of a ``BrokenPipeError`` traceback.
    """
    def wrap(main: Callable[[list[str] | None], int]) -> Callable[[list[str] | None], int]:
        @functools.wraps(main)
        def run(argv: list[str] | None = None) -> int:
            from glider_rl.common import termination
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


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """--help with each default said once: ``(default: X)`` only where the help does not already say it and there
    is a value to show (not None, not a flag's False); a required option says ``(required)``."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        if action.required and action.option_strings:
            return f"{text} (required)"
        if "default" in text or action.default in (None, False, argparse.SUPPRESS) or not action.option_strings:
            return text
        return super()._get_help_string(action)


def plain(doc: str | None) -> str:
    """A docstring as --help prints it: no reStructuredText literals."""
    return (doc or "").replace("``", "")


def argument_parser(prog: str, doc: str | None, epilog: str | None = None) -> argparse.ArgumentParser:
    """A command's parser: its docstring as the description, the defaults said once (:class:`HelpFormatter`)."""
    return argparse.ArgumentParser(prog=prog, description=plain(doc), epilog=epilog, formatter_class=HelpFormatter)


def fail(prog: str, error: Exception) -> int:
    print(f"{prog}: error: {error}", file=sys.stderr)
    return 2


def airframe_arguments(parser: argparse.ArgumentParser) -> None:
    from glider_rl.sim.assets import AIRCRAFT_NAME

    parser.add_argument("--aircraft", default=AIRCRAFT_NAME,
                        help="the JSBSim aircraft to fly (aircraft/<name>/<name>.xml under --root)")
    parser.add_argument("--root", default=None,
                        help="the JSBSim root holding aircraft/ (default: the one glider-rl ships)")


def airframe(args: argparse.Namespace) -> dict[str, str]:
    """The env keywords of --root/--aircraft, checked by loading the aircraft (AircraftNotFoundError,
    SimulationError)."""
    from glider_rl.sim.assets import AIRCRAFT_NAME

    if args.root is None and args.aircraft == AIRCRAFT_NAME:
        return {}
    root = str(Path(args.root).resolve()) if args.root is not None else None
    GliderSim(root, args.aircraft)
    return {"root": root, "aircraft": args.aircraft} if root is not None else {"aircraft": args.aircraft}


def check_force_or_resume(args: argparse.Namespace, error: type[Exception]) -> None:
    if args.force and args.resume:
        raise error("--force clears --out and --resume continues it: give one of them")


def check_folder_and_backend(args: argparse.Namespace, error: type[Exception]) -> None:
    """--force with --resume, and --address without Ray, refused (``error`` names the command's own class)."""
    from glider_rl.parallel.cluster import require_ray

    check_force_or_resume(args, error)
    if args.backend == "ray":
        require_ray()
    elif args.address is not None:
        raise error("--address names a Ray cluster: it needs --backend ray")


def worker_jobs(prog: str, asked: int | None, error: type[Exception]) -> int:
    """--jobs as every command takes it: None is the cores; under 1 is refused (``error``); more than the cores is
    capped at them, said once on stderr (more processes would only share the cores)."""
    from glider_rl.parallel.workers import available_cores

    cores = available_cores()
    if asked is None:
        return cores
    if asked < 1:
        raise error(f"--jobs must be at least 1, got {asked}")
    if asked > cores:
        print(f"{prog}: --jobs {asked} capped at the {cores} cores available", file=sys.stderr)
    return min(asked, cores)
