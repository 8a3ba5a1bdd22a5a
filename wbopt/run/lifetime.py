"""Worker processes die with the process that started them (kill -9 included, which leaves it
no chance to stop them), so that no orphan keeps running jobs or rollouts into run folders; what
a job had done is in its checkpoint.

Two mechanisms: the reaper, a small process the `wbopt` command starts first (Linux): it
records the descendants of `wbopt` every 0.2 s and, once its pipe from `wbopt` closes (its exit,
or its death), kills those still alive — launcher workers included, even one killed mid-start-up
before any code of ours ran (`python -m wbopt.run.lifetime PID`); and `die_with_parent`, which
the rollout pool's workers call, so that a pool started from Python without the command dies
with its process too (the kernel's parent-death signal on Linux, a watching thread elsewhere)."""

from __future__ import annotations

import os
import select
import shutil
import signal
import subprocess
import sys
import threading
import time

_watching = False


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def die_with_parent(parent: int) -> None:
    """Call in the child, with the pid of the process that should outlive it (once per process)."""
    global _watching
    if _watching or os.getpid() == parent:
        return
    if os.getppid() != parent:
        if not _alive(parent):  # orphaned before this ran (killed while the worker started)
            os._exit(1)
        return  # a grandchild (submitit's jobs run under its own process): its parent is not ours to watch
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


def _processes() -> dict[int, tuple[int, str]]:
    """pid → (parent pid, start time) of every process, from /proc."""
    table = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as fh:
                    fields = fh.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            table[int(entry)] = (int(fields[1]), fields[19])  # ppid, starttime
    return table


def _descendants(root: int, table: dict) -> dict[int, str]:
    found, frontier = {}, [root]
    while frontier:
        parent = frontier.pop()
        for pid, (ppid, start) in table.items():
            if ppid == parent and pid not in found:
                found[pid] = start
                frontier.append(pid)
    return found


def _is_resource_tracker(pid: int) -> bool:
    """A multiprocessing/loky resource tracker: it ends by itself once the processes that hold its
    pipe are gone, after freeing what they left; killed first, the command's exit handlers find it
    dead, relaunch it, and the new one prints a KeyError traceback for every resource it never saw."""
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as fh:
            return b"resource_tracker" in fh.read()
    except OSError:
        return False


def reap(root: int, before: dict[int, str], period: float = 0.2, cleanup: str | None = None) -> None:
    """Record root's descendants until stdin closes, then SIGKILL those still alive (same start
    time), except those it had when it started the reaper (`before`); then remove the folder
    `cleanup` (the command's temporary folder, which a killed command cannot remove itself)."""
    known: dict[int, str] = {}
    while not select.select([sys.stdin], [], [], period)[0] or sys.stdin.read(1):  # until EOF
        known.update(_descendants(root, _processes()))
    known.update(_descendants(root, _processes()))
    known = {pid: start for pid, start in known.items()
             if before.get(pid) != start and pid != os.getpid() and not _is_resource_tracker(pid)}
    table = _processes()
    for pid, start in known.items():
        if pid in table and table[pid][1] == start:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
    if cleanup:
        shutil.rmtree(cleanup, ignore_errors=True)


def start_reaper(cleanup: str | os.PathLike | None = None):
    """The reaper for this process (Linux; None elsewhere); `cleanup`: a folder it removes at the end."""
    if not os.path.isdir("/proc"):
        return None
    before = ",".join(f"{pid}:{start}" for pid, start in _descendants(os.getpid(), _processes()).items())
    return subprocess.Popen([sys.executable, "-m", "wbopt.run.lifetime", str(os.getpid()), before,
                             str(cleanup or "")],
                            stdin=subprocess.PIPE, start_new_session=True)  # a Ctrl-C here is not its


if __name__ == "__main__":
    reap(int(sys.argv[1]), {int(pid): start for pid, start in (item.split(":") for item in sys.argv[2].split(",") if item)},
         cleanup=sys.argv[3] if len(sys.argv) > 3 else None)
