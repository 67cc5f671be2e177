"""One computation per cache key: a lock file beside the entry, with a stale-lock timeout.

The run that creates ``<key>.lock`` (a hard link to its holder's record, which fails if the
file exists) computes; a second run of the same key waits for the file to go and then reads the
entry. The holder refreshes the file's time every :data:`HEARTBEAT_S`; a lock not refreshed for
``stale_s`` (a run killed on another host), or held by a process that no longer exists on this
host, is broken.
"""
from __future__ import annotations

import contextlib
import json
import os
import socket
import threading
import time
from pathlib import Path

STALE_S = 60.0      # a lock not refreshed for this long belongs to a dead run
HEARTBEAT_S = 5.0   # how often the holder refreshes it
POLL_S = 0.5        # how often a waiting run looks again


def _holder(path: Path) -> dict:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return {}  # being written or just removed


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def is_stale(path: Path, stale_s: float = STALE_S) -> bool:
    """Whether the lock at ``path`` belongs to a run that is gone."""
    try:
        age = time.time() - path.stat().st_mtime
    except FileNotFoundError:
        return False
    holder = _holder(path)
    if holder.get("host") == socket.gethostname() and isinstance(holder.get("pid"), int):
        return not _pid_alive(holder["pid"]) or age > stale_s
    return age > stale_s


def _try_create(path: Path) -> bool:
    """Take the lock: its file appears with the holder already written (a temporary file hard-linked
    to ``path``, which fails if the lock exists), so a waiting run never reads it half written."""
    tmp = path.with_name(f"{path.name}.{os.getpid()}-{threading.get_ident()}.tmp")
    tmp.write_text(json.dumps({"pid": os.getpid(), "host": socket.gethostname(), "since": time.time()}))
    try:
        os.link(tmp, path)
    except FileExistsError:
        return False
    finally:
        tmp.unlink(missing_ok=True)
    return True


def _break(path: Path, stale_s: float) -> None:
    """Remove a stale lock, unless another run replaced it meanwhile."""
    try:
        ino = path.stat().st_ino
        aside = path.with_name(f"{path.name}.stale-{os.getpid()}")
        os.replace(path, aside)
    except FileNotFoundError:
        return
    if aside.stat().st_ino != ino or not is_stale(aside, stale_s):  # took a fresh lock: give it back
        with contextlib.suppress(OSError):
            os.link(aside, path)
    aside.unlink(missing_ok=True)


def _heartbeat(path: Path, stop: threading.Event) -> None:
    while not stop.wait(HEARTBEAT_S):
        with contextlib.suppress(OSError):
            os.utime(path)


@contextlib.contextmanager
def hold(path, stale_s: float = STALE_S, on_wait=None):
    """Hold the lock ``path`` for the ``with`` block, waiting while another run holds it.

    ``on_wait(holder: dict)`` is called once, when the lock is first found taken.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    told = False
    while not _try_create(path):
        if is_stale(path, stale_s):
            _break(path, stale_s)
            continue
        if not told and on_wait is not None:
            on_wait(_holder(path))
            told = True
        time.sleep(POLL_S)
    stop = threading.Event()
    beat = threading.Thread(target=_heartbeat, args=(path, stop), daemon=True)
    beat.start()
    try:
        yield
    finally:
        stop.set()
        beat.join()
        if _holder(path).get("pid") == os.getpid():  # not a lock another run took after breaking ours
            path.unlink(missing_ok=True)
