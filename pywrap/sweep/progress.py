"""The progress line of a sweep: members done, running and failed, and an ETA.

``sweep [########      ] 9/16 done, 2 running, 1 failed  ETA 12s`` on stderr, redrawn in
place, only when stderr is a terminal. The ETA is the members left times the wall time per
member finished in this session (so it includes the cluster's concurrency).
"""

from __future__ import annotations

import math
import sys
import time

WIDTH = 20


def clock(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "?"
    s = int(round(seconds))
    if s >= 3600:
        return f"{s // 3600}h{s // 60 % 60:02d}m"
    return f"{s // 60}m{s % 60:02d}s" if s >= 60 else f"{s}s"


class SweepProgress:
    def __init__(self, total: int, enabled: bool | None = None) -> None:
        self.total = total
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self.done = self.failed = self.interrupted = 0
        self.fresh = 0  # members finished or failed in this session
        self.start = time.perf_counter()
        self._shown = False

    def count(self, state: str, fresh: bool = False) -> None:
        if state == "finished":
            self.done += 1
        elif state == "failed":
            self.failed += 1
        else:
            self.interrupted += 1
        self.fresh += fresh

    def eta(self) -> float:
        left = self.total - self.done - self.failed - self.interrupted
        if left <= 0:
            return 0.0
        if self.fresh == 0:
            return math.nan
        return (time.perf_counter() - self.start) / self.fresh * left

    def text(self, running: int) -> str:
        frac = (self.done + self.failed) / self.total if self.total else 1.0
        bar = "#" * int(WIDTH * frac)
        return (f"sweep [{bar:<{WIDTH}}] {self.done}/{self.total} done, {running} running, "
                f"{self.failed} failed  ETA {clock(self.eta())}")

    def draw(self, running: int) -> None:
        if self.enabled:
            sys.stderr.write("\r" + self.text(running) + "\033[K")
            sys.stderr.flush()
            self._shown = True

    def clear(self) -> None:
        if self.enabled and self._shown:
            sys.stderr.write("\r\033[K")
            sys.stderr.flush()
            self._shown = False

    def close(self) -> None:
        self.clear()
