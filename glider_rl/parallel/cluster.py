"""Ray, for work beyond one machine: connecting to a cluster and flying glides as Ray tasks.

``run_tasks`` has the contract of ``workers.run_tasks``: it yields each task's result as it
lands and turns a task Ray gave up on into ``on_lost(task, error)``. Each task asks for one CPU;
Ray retries a task whose worker died (``MAX_RETRIES``), on any node. Results come back to the
driver, which writes every file, so the nodes need no shared file system for a comparison.

Without an address a local Ray instance is started on the cores this process may use. With
one (``ray://...`` or ``HOST:PORT`` of a running cluster, e.g. from ``ray start --head``) the
tasks go to that cluster; every node needs ``glider-rl`` installed (same version).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from typing import Any

BACKENDS = ("pool", "ray")  # where glides run: this machine's process pool (workers), or Ray tasks
MAX_RETRIES = 3


class BackendError(RuntimeError):
    """Ray was asked for but is missing or cannot be reached."""


def require_ray() -> Any:
    """The ``ray`` module, or BackendError with the one line that says how to get it."""
    try:
        import ray
    except ImportError:
        raise BackendError("--backend ray needs Ray: pip install 'glider-rl[ray]'") from None
    return ray


def connect(address: str | None = None) -> Any:
    """Start (or join, with ``address``) a Ray cluster for this process; returns the ``ray`` module."""
    from glider_rl.parallel.workers import available_cores

    ray = require_ray()
    if ray.is_initialized():
        return ray
    # No runtime_env: building one costs seconds per worker. A local instance's workers inherit this
    # process's environment (the cache folder, test hooks); Ray gives each task OMP_NUM_THREADS = its 1 CPU.
    kwargs: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False, "configure_logging": False}
    if address is None:
        kwargs["num_cpus"] = available_cores()
    try:
        ray.init(address=address, **kwargs)
    except (ConnectionError, RuntimeError, ValueError) as error:
        raise BackendError(f"cannot reach the Ray cluster at {address}: {error}") from None
    return ray


def _with_node(fn: Callable[[Any], Any], task: Any) -> tuple[Any, str]:
    import ray

    return fn(task), ray.get_runtime_context().get_node_id()


def run_tasks(fn: Callable[[Any], Any], tasks: Sequence[Any], on_lost: Callable[[Any, Exception], Any],
              address: str | None = None, nodes: dict[str, int] | None = None) -> Iterator[Any]:
    """Yield ``fn(task)`` for every task as Ray finishes it; ``nodes`` counts the tasks each node ran.

    A few tasks per cluster CPU are in flight at a time, so that 40,000 glides cost neither
    40,000 pending objects nor a wait over all of them per result.
    """
    ray = connect(address)
    remote = ray.remote(num_cpus=1, max_retries=MAX_RETRIES)(_with_node)
    fn_ref = ray.put(fn)
    window = max(4, 2 * int(ray.cluster_resources().get("CPU", 1)))
    queue = iter(tasks)
    pending: dict[Any, Any] = {}
    try:
        while True:
            for task in queue:
                pending[remote.remote(fn_ref, task)] = task
                if len(pending) >= window:
                    break
            if not pending:
                return
            ready, _ = ray.wait(list(pending), num_returns=1)
            task = pending.pop(ready[0])
            try:
                result, node = ray.get(ready[0])
            except (ray.exceptions.WorkerCrashedError, ray.exceptions.NodeDiedError,
                    ray.exceptions.RayTaskError) as error:
                yield on_lost(task, RuntimeError(f"Ray gave up after {MAX_RETRIES} retries: "
                                                 f"{type(error).__name__}"))
                continue
            if nodes is not None:
                nodes[node] = nodes.get(node, 0) + 1
            yield result
    finally:
        for ref in pending:
            ray.cancel(ref, force=True)
