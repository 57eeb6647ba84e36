"""Tasks for the pool tests: module-level, so spawned workers unpickle them by name."""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path


def square(x):
    return x * x


def slow_square(x):
    """Later items finish first, so ordering is the pool's doing."""
    time.sleep(0.02 * (x % 4 == 0))
    return x * x


def logged(folder, item):
    """Logs each run (item, pid, start, end) to a file of its own, then acts on the item.

    ``("exit", n)`` exits with code 3, ``("segv", n)`` dies of SIGSEGV, ``("once", n)``
    exits the first time it runs and returns ``n`` the second; any other item is squared.
    """
    kind, n = item if isinstance(item, tuple) else ("ok", item)
    start = time.time()
    runs = list(Path(folder).glob(f"{kind}-{n}-*"))
    mark = Path(folder) / f"{kind}-{n}-{len(runs)}-{os.getpid()}"
    mark.write_text(f"{start}\n")
    if kind == "exit":
        os._exit(3)
    if kind == "segv":
        os.kill(os.getpid(), signal.SIGSEGV)
    if kind == "once" and not runs:
        os._exit(5)
    time.sleep(0.05)
    mark.write_text(f"{start}\n{time.time()}\n")
    return n * n


def always_dies(x):
    os._exit(7)


def fails_on_three(x):
    if x == 3:
        raise ValueError(f"bad item {x}")
    return x


class CountedContext:
    """A context that records, in a folder, every process that unpickles it."""

    def __init__(self, folder, value):
        self.folder, self.value = str(folder), value

    def __setstate__(self, state):
        self.__dict__.update(state)
        Path(self.folder, f"unpickled-{os.getpid()}-{time.monotonic_ns()}").touch()


def add_context(ctx, x):
    return ctx.value + x


def sleep_forever(folder, x):
    """Marks that it started, then sleeps for ten minutes."""
    Path(folder, f"started-{x}-{os.getpid()}").touch()
    time.sleep(600)
    return x
