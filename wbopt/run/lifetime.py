"""Worker processes die with the process that started them (kill -9 included, which leaves it
no chance to stop them), so that no orphan keeps running jobs or rollouts into run folders; what
a job had done is in its checkpoint. Linux: the kernel's parent-death signal; elsewhere a
thread that watches the parent."""

from __future__ import annotations

import os
import signal
import threading
import time

_watching = False


def die_with_parent(parent: int) -> None:
    """Call in the child, with the pid of the process that should outlive it (once per process)."""
    global _watching
    if _watching or os.getpid() == parent or os.getppid() != parent:  # not its direct child (submitit's jobs)
        return
    _watching = True
    try:
        import ctypes

        if ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL) == 0:  # PR_SET_PDEATHSIG
            if os.getppid() != parent:  # the parent died between the check and the call
                os._exit(1)
            return
    except (OSError, AttributeError):
        pass

    def watch():
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, name="wbopt-parent-watch", daemon=True).start()
