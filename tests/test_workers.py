"""The worker pool under glider-compare: Ctrl-C taken at a safe point, nothing left running after it."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest

from glider_rl.parallel import workers


def test_ctrl_c_raises_at_the_next_poll_and_leaves_no_worker_or_manager_thread(monkeypatch) -> None:
    """SIGINT while two workers sleep: KeyboardInterrupt comes out of the loop within a poll, the workers are killed,
    the pool's manager thread has ended (nothing left for the exit hook to race) and the handler is restored."""
    pools = []  # (workers, manager thread) of each pool, as the shutdown found them
    shutdown = workers.shutdown
    monkeypatch.setattr(workers, "shutdown", lambda ex: pools.append((list(ex._processes.values()),
                                                                      ex._executor_manager_thread)) or shutdown(ex))
    handler = signal.getsignal(signal.SIGINT)
    threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT)).start()  # once both workers have started
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        for _ in workers.run_tasks(time.sleep, [30.0, 30.0, 30.0], jobs=2, on_lost=lambda task, error: None):
            pass
    assert time.monotonic() - started < 1.0 + workers.INTERRUPT_POLL_S + workers.MANAGER_JOIN_S
    ((processes, manager),) = pools
    assert len(processes) == 2 and not any(p.is_alive() for p in processes)
    assert not manager.is_alive()
    assert signal.getsignal(signal.SIGINT) is handler
