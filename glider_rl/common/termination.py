"""SIGTERM handled as Ctrl-C is: what Slurm, Kubernetes and ``timeout`` send gets the same final checkpoint.

:func:`sigterm_as_interrupt` installs a SIGTERM handler that hands the signal to whatever
handles SIGINT at that instant: Python's default raises ``KeyboardInterrupt``, the trainer's
sets its stop flag, the worker pool's sets its poll flag, and an ignored SIGINT (while a
checkpoint is written) ignores it too. The command then ends as an interrupted one does,
with ``128 + SIGTERM`` = 143 as its status (:func:`interrupted_status`) instead of 130.
"""

from __future__ import annotations

import signal
import threading
from types import FrameType

INTERRUPTED_STATUS = 130  # 128 + SIGINT, what a shell reports for Ctrl-C
TERMINATED_STATUS = 143  # 128 + SIGTERM
_received: list[int] = []


def _forward(signum: int, frame: FrameType | None) -> None:
    _received.append(signum)
    handler = signal.getsignal(signal.SIGINT)
    if handler is signal.SIG_IGN:
        return
    if callable(handler):
        handler(signal.SIGINT, frame)
    else:  # SIG_DFL
        raise KeyboardInterrupt


def sigterm_as_interrupt() -> None:
    """From now on, SIGTERM in this process acts as Ctrl-C (main thread only; elsewhere a no-op).

    A SIGINT ignored from the start is given Python's default handler first. A POSIX shell without job control
    starts its background jobs so (``cmd &`` in a script, ``nohup``), and forwarded to that ignore, SIGTERM was
    ignored too: such a comparison ran on to its end through ``kill`` and ``timeout``.
    """
    _received.clear()
    if threading.current_thread() is threading.main_thread():
        if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
            signal.signal(signal.SIGINT, signal.default_int_handler)
        signal.signal(signal.SIGTERM, _forward)


def terminated() -> bool:
    """Whether a SIGTERM arrived since :func:`sigterm_as_interrupt`."""
    return bool(_received)


def interrupted_status() -> int:
    """The exit status of a command that stopped early: 143 after SIGTERM, else 130."""
    return TERMINATED_STATUS if terminated() else INTERRUPTED_STATUS


def stopped_by() -> str:
    """How the command was stopped, for its one-line message."""
    return "terminated (SIGTERM)" if terminated() else "interrupted"
