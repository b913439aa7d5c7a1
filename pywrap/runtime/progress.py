"""A one-line progress bar for long runs: simulated time, steps/s and ETA.

It writes to stderr and only when stdout is a terminal (never in logs or tests).
"""

from __future__ import annotations

import math
import sys
import time


class Progress:
    """Progress of a run from 0 to t_end (simulated seconds)."""

    def __init__(self, t_end: float, label: str = "", enabled: bool | None = None) -> None:
        self.t_end = t_end
        self.label = label
        self.enabled = sys.stdout.isatty() if enabled is None else enabled
        self.start = time.perf_counter()
        self._last = 0.0

    def update(self, t: float, steps: int, force: bool = False) -> None:
        if not self.enabled:
            return
        now = time.perf_counter()
        if not force and now - self._last < 0.5:
            return
        self._last = now
        wall = now - self.start
        frac = min(max(t / self.t_end, 0.0), 1.0) if self.t_end > 0 else 1.0
        eta = wall * (1.0 - frac) / frac if frac > 0 else float("nan")
        bar = "#" * int(30 * frac)
        sys.stderr.write(
            f"\r{self.label} [{bar:<30}] t = {t:8.3f} / {self.t_end:g} s  "
            f"{steps / max(wall, 1e-9):8.0f} steps/s  ETA {eta:6.0f} s"
        )
        sys.stderr.flush()

    def close(self) -> None:
        if self.enabled:
            sys.stderr.write("\n")
            sys.stderr.flush()


def _clock(seconds: float) -> str:
    if math.isnan(seconds) or math.isinf(seconds):  # not known yet
        return "?"
    s = int(round(seconds))
    return f"{s // 3600}h{s // 60 % 60:02d}m" if s >= 3600 else (
        f"{s // 60}m{s % 60:02d}s" if s >= 60 else f"{s}s")


class JobProgress:
    """One line for a whole job of several models run in turn (run-both, resume), redrawn in
    place on stderr: ``run-both  [2/2] sph  [#####     ] t = 12.3 / 30 s  ETA 3m20s``.

    ``callback(model)`` is the progress(t, t_end, nstep) callback of one model's run. The ETA
    is the current model's remaining wall time at its rate since its first call; the models
    still to run are named after it ('ETA 2s + sph': their cost is not known before they
    start). The line is cleared when a model finishes, so that the job's log lines print
    above it."""

    def __init__(self, label: str, models: list[str], enabled: bool | None = None,
                 stream=None) -> None:
        self.label = label
        self.models = list(models)
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self.t_end: dict[str, float] = {}
        self.rate: dict[str, float] = {}  # wall seconds per simulated second
        self._start: dict[str, tuple[float, float]] = {}  # wall time and t of the first call
        self._last = 0.0
        self._width = 0

    def callback(self, model: str):
        def update(t: float, t_end: float, nstep: int) -> None:
            self.update(model, t, t_end, nstep)
        return update

    def update(self, model: str, t: float, t_end: float, nstep: int) -> None:
        now = time.perf_counter()
        # the rate from the first call on (a resumed run starts at its checkpoint's t)
        t0, t_first = self._start.setdefault(model, (now, t))
        self.t_end[model] = t_end
        done = t >= t_end * (1 - 1e-6)
        if t > t_first and now > t0:
            self.rate[model] = (now - t0) / (t - t_first)
        if not self.enabled:
            return
        if done:
            self.clear()
            return
        if now - self._last < 0.5:
            return
        self._last = now
        frac = min(max(t / t_end, 0.0), 1.0) if t_end > 0 else 1.0
        eta = self.rate[model] * (t_end - t) if model in self.rate else float("nan")
        later = self.models[self.models.index(model) + 1:] if model in self.models else []
        i = self.models.index(model) + 1 if model in self.models else 0
        bar = "#" * int(20 * frac)
        text = (f"{self.label}  [{i}/{len(self.models)}] {model:<10} [{bar:<20}] "
                f"t = {t:7.2f} / {t_end:g} s  ETA {_clock(eta)}"
                + "".join(f" + {m}" for m in later))
        self._write("\r" + text.ljust(self._width))
        self._width = len(text)

    def phase(self, text: str) -> None:
        """A step after the models (e.g. the comparison), on the same line."""
        if self.enabled:
            line = f"{self.label}  {text}"
            self._write("\r" + line.ljust(self._width))
            self._width = len(line)

    def clear(self) -> None:
        if self.enabled and self._width:
            self._write("\r" + " " * self._width + "\r")
            self._width = 0

    def _write(self, text: str) -> None:
        self.stream.write(text)
        self.stream.flush()


class ProgressLine:
    """A run's progress callback progress(t, t_end, nstep) drawing a Progress line (stderr);
    the line is closed when t reaches t_end, or by close()."""

    def __init__(self, label: str, enabled: bool | None = None) -> None:
        self.label = label
        self.enabled = enabled
        self.bar: Progress | None = None
        self.closed = False

    def __call__(self, t: float, t_end: float, nstep: int) -> None:
        if self.bar is None:
            self.bar = Progress(t_end, self.label, self.enabled)
        done = t >= t_end * (1 - 1e-6)  # t is a sum of steps
        self.bar.update(t, nstep, force=done)
        if done:
            self.close()

    def close(self) -> None:
        if self.bar is not None and not self.closed:
            self.bar.close()
            self.closed = True
