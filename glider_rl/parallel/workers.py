"""A process pool that survives its workers and dies with its parent: what ``glider-compare`` flies on.

``run_tasks`` keeps exactly one task per worker in flight, so when a worker dies (``kill -9``,
the OOM killer, a crash inside JSBSim) the tasks that fail with it are the ones that were
really running. Those are flown again one at a time in a fresh pool; a task that kills its
worker alone as well is reported through ``on_lost`` instead of hanging the run.

Workers fork from a forkserver that has imported the task's module (and ``preload``) once: a
worker then starts in milliseconds instead of importing torch, python-control and the package
again (3-5 s of CPU each, on every pool of every comparison). They ignore SIGINT and SIGTERM
(the terminal sends Ctrl-C, and ``timeout`` or Slurm SIGTERM, to the whole process group; the
parent decides), run torch on one thread (the workers are the parallelism), and watch their
parent: when it is gone they exit within ``PARENT_POLL_S``, so a killed comparison stops writing.

In the parent, Ctrl-C while a pool runs only sets a flag; the pool loop raises
``KeyboardInterrupt`` itself at its next poll (``INTERRUPT_POLL_S``), where it holds none of
``concurrent.futures``' locks. Raised asynchronously inside ``submit`` or ``wait``, it could
leave a lock held, and the shutdown then waited on it for ever. The shutdown joins the pool's
manager thread (bounded) after killing the workers, so that the interpreter's exit hook
(``concurrent.futures.process._python_exit``) does not race that thread for its wake-up pipe:
on Python 3.11 the race printed a traceback at exit, or hung there.
"""

from __future__ import annotations

import contextlib
import ctypes
import multiprocessing as mp
import os
import signal
import sys
import threading
import time
import warnings
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from glider_rl.common.cache import CacheWarning

PARENT_POLL_S = 0.5
INTERRUPT_POLL_S = 0.5  # how often the pool loop looks at the Ctrl-C flag
MANAGER_JOIN_S = 5.0  # the longest a shutdown waits for the pool's manager thread
_PR_SET_PDEATHSIG = 1


class WorkerLost(RuntimeError):
    """A task whose worker process died under it, twice."""


def parent_alive(pid: int) -> bool:
    """Whether process ``pid`` still exists (signal 0 probes without sending anything)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _watch_parent(pid: int) -> None:
    while parent_alive(pid):
        time.sleep(PARENT_POLL_S)
    os._exit(1)  # the comparison is gone: write nothing more


def _init_worker(parent_pid: int) -> None:
    os.environ["OMP_NUM_THREADS"] = "1"  # before torch is imported here
    if "torch" in sys.modules:  # preloaded by the forkserver, before the line above could reach it
        sys.modules["torch"].set_num_threads(1)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # SIGTERM to the process group (timeout, Slurm) is the parent's to handle, as Ctrl-C is: it stops the pool
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    warnings.simplefilter("ignore", CacheWarning)  # the command has said it once (cache.probe)
    try:  # Linux: killed with the forkserver, which exits with the parent
        ctypes.CDLL(None).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
    except (OSError, AttributeError):
        pass
    threading.Thread(target=_watch_parent, args=(parent_pid,), daemon=True).start()


def available_cores() -> int:
    """The cores this process may run on (its affinity), at least 1."""
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except AttributeError:
        return os.cpu_count() or 1


def run_tasks(fn: Callable[[Any], Any], tasks: Sequence[Any], jobs: int,
              on_lost: Callable[[Any, Exception], Any], preload: Sequence[str] = ()) -> Iterator[Any]:
    """Yield ``fn(task)`` for every task as it finishes (any order); a task lost twice yields ``on_lost(task, error)``.

    ``fn`` must be picklable (a module-level function). With ``jobs == 1`` the tasks run in this process.
    ``preload``: modules besides ``fn``'s that the tasks import (the forkserver imports them once, when this
    process first starts a pool; later pools fork from that same server).
    """
    if jobs == 1:
        for task in tasks:
            yield fn(task)
        return
    mp.get_context("forkserver").set_forkserver_preload([fn.__module__, *preload])
    suspects: list[Any] = []
    yield from _pool_pass(fn, list(tasks), jobs, suspects.append)
    for task in suspects:  # alone now: if it kills its worker again, it is the culprit
        lost: list[Any] = []
        yield from _pool_pass(fn, [task], 1, lost.append)
        for culprit in lost:
            yield on_lost(culprit, WorkerLost("its worker process died twice (killed, or crashed)"))


def _pool_pass(fn: Callable[[Any], Any], tasks: list[Any], jobs: int,
               on_broken: Callable[[Any], None]) -> Iterator[Any]:
    """One pool; tasks in flight when a worker dies go to ``on_broken``, the rest to a fresh pool."""
    queue = deque(tasks)
    with _ctrl_c_as_flag() as interrupted:
        while queue:
            yield from _one_pool(fn, queue, jobs, on_broken, interrupted)


def _one_pool(fn: Callable[[Any], Any], queue: deque, jobs: int, on_broken: Callable[[Any], None],
              interrupted: threading.Event) -> Iterator[Any]:
    """Run the queue on one pool until it is empty or the pool breaks (what was lost goes to ``on_broken``)."""
    executor = _executor(jobs)
    running: dict[Future, Any] = {}
    broken = False
    try:
        while queue or running:
            while queue and len(running) < jobs and not broken:
                task = queue.popleft()
                try:
                    running[executor.submit(fn, task)] = task
                except BrokenProcessPool:  # a worker died since the last wait: this task never started
                    queue.appendleft(task)  # so it goes to the next pool, not among the suspects
                    broken = True
            if not running:
                break
            finished, _ = wait(running, timeout=INTERRUPT_POLL_S, return_when=FIRST_COMPLETED)
            if interrupted.is_set():
                raise KeyboardInterrupt  # here no lock of concurrent.futures is held
            for future in finished:
                task = running.pop(future)
                try:
                    yield future.result()
                except BrokenProcessPool:
                    broken = True
                    on_broken(task)
            if broken and not running:
                break
    finally:
        shutdown(executor)


@contextlib.contextmanager
def _ctrl_c_as_flag() -> Iterator[threading.Event]:
    """In the main thread: SIGINT sets the flag instead of raising wherever the thread happens to be."""
    flag = threading.Event()
    if threading.current_thread() is not threading.main_thread():
        yield flag  # signals reach the main thread only; there is nothing to take over
        return
    previous = signal.signal(signal.SIGINT, lambda signum, frame: flag.set())
    try:
        yield flag
    finally:
        signal.signal(signal.SIGINT, previous)
    if flag.is_set():
        raise KeyboardInterrupt  # pressed after the last poll: honoured all the same


def _executor(jobs: int) -> ProcessPoolExecutor:
    # forkserver: a fork of a process that has run torch can deadlock in its thread pool
    return ProcessPoolExecutor(max_workers=jobs, mp_context=mp.get_context("forkserver"),
                               initializer=_init_worker, initargs=(os.getpid(),))


def shutdown(executor: ProcessPoolExecutor) -> None:
    """Stop at once: cancel what has not started and kill the workers (a glide in flight is abandoned)."""
    processes = list(getattr(executor, "_processes", {}).values())
    manager = getattr(executor, "_executor_manager_thread", None)  # shutdown() forgets it
    executor.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            process.kill()
    for process in processes:
        process.join(timeout=5)
    if manager is not None:
        manager.join(timeout=MANAGER_JOIN_S)
