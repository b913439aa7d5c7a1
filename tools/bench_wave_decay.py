"""Progressive-wave decay of the SPH model on a long flat flume (docs/benchmarks.md).

The flume, its gauges, its settings and the decay fit are pywrap.benchmarks.wave_decay's;
the measurement window opens --settle periods after the group front reaches the last gauge
and lasts --window periods (the flume ends just far enough away for no reflection in it).
The script prints, per resolution and setting: H/dx, the height loss over two wavelengths
(from a fit H = H0 exp(-kappa x)), the loss per wavelength, the same loss of inviscid linear
theory over the same window (the paddle's own signal, ramp included, propagated with the
exact dispersion relation: what the window's front transient alone accounts for), the mean
level over the window (mean of eta at the gauges) and the wall time. Settings: 'shipped',
'delta', 'mdbc', 'wendland_sps', 'comparison' (the module says what each is;
cases/plane_beach/sph.comparison.nml lists the last one's choices and says why).
Not a test: run it by hand, e.g.

    OMP_NUM_THREADS=2 .venv/bin/python tools/bench_wave_decay.py --dx 0.01 0.005 --heights \
        --keep decay_records

and one change at a time with --set, e.g. --set physics.boundary=repulsive.

(dx = 0.0025 m is 16x the particles of 0.01 m and about 8x its steps per particle: hours.)
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from pywrap import linear_theory, sph
from pywrap.benchmarks.wave_decay import (
    CG,
    SETTING_NAMES,
    WAVELENGTH,
    X_FIRST,
    X_GAUGES,
    D,
    H,
    T,
    decay,
    flume,
    linear_records,
    measurement,
    period_losses,
)


class Ticker:
    """Progress callback: a line on stderr every half simulated second (runs take hours)."""

    def __init__(self, t_start: float) -> None:
        self.t_start, self.next = t_start, 0.5

    def __call__(self, t: float, t_end: float, nstep: int) -> None:
        if t >= self.next:
            self.next += 0.5
            print(f"  t = {t:.2f} of {t_end:.2f} s, step {nstep}, "
                  f"{time.perf_counter() - self.t_start:.0f} s", file=sys.stderr, flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, nargs="+", default=[0.01, 0.005])
    ap.add_argument("--settings", nargs="+", default=list(SETTING_NAMES),
                    choices=SETTING_NAMES)
    ap.add_argument("--settle", type=float, default=2.0,
                    help="periods from the group front at the last gauge to the window")
    ap.add_argument("--window", type=float, default=1.0, help="window length in periods")
    ap.add_argument("--set", dest="overrides", action="append", default=[],
                    metavar="GROUP.KEY=VALUE", help="change one namelist key of every run "
                    "(repeatable), e.g. physics.boundary=repulsive")
    ap.add_argument("--keep", type=Path, help="folder to write each run's gauge records to")
    ap.add_argument("--heights", action="store_true",
                    help="after the table, each run's fitted H (mm) at every gauge")
    args = ap.parse_args()
    runs: list[tuple[str, np.ndarray, list[tuple[float, float]]]] = []
    print(f"T = {T} s, d = {D} m, H = {H} m, lambda = {WAVELENGTH:.3f} m, c_g = {CG:.3f} m/s; "
          f"gauges x = {X_FIRST} .. {X_GAUGES[-1]:.2f} m every lambda/8")
    t0, t1, x_end = measurement(args.settle, args.window)
    window = (t0, t1)
    stroke = H / linear_theory.wavemaker_transfer("piston", T, D)
    lin = decay(X_GAUGES, *linear_records(X_GAUGES, window[1], stroke), window, WAVELENGTH)
    print(f"window {window[0]:.2f}-{window[1]:.2f} s; flume {x_end:.2f} m; "
          f"inviscid linear theory over it: loss over 2 lambda {100 * lin['loss2']:+.2f} %")
    print("| dx (m) | setting | H/dx | H at x = 0.5 m (mm) | loss over 2 lambda | loss per lambda "
          "| linear theory, same window | mean level (mm) | particles | wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for dx in args.dx:
        for setting in args.settings:
            nml, window = flume(dx, setting, args.settle, args.window)
            counts = sph.count_particles(sph.load_namelist(nml, args.overrides))
            t_start = time.perf_counter()
            ds = sph.run(nml, args.overrides, progress=Ticker(t_start))
            wall = time.perf_counter() - t_start
            if ds.attrs["run_status"] != "completed":
                print(f"| {dx} | {setting} | - | run stopped: {ds.attrs['run_status']} |")
                continue
            if args.keep:
                args.keep.mkdir(parents=True, exist_ok=True)
                ds[["eta_gauge", "x_gauge"]].to_netcdf(args.keep / f"decay_dx{dx}_{setting}.nc")
            fit = decay(ds.x_gauge.values, ds.time_gauge.values, ds.eta_gauge.values, window,
                        WAVELENGTH)
            n = counts["fluid"] + counts["fixed"] + counts["moving"]
            print(f"| {dx} | {setting} | {H / dx:.0f} | {1e3 * fit['h'][0]:.1f} "
                  f"| {100 * fit['loss2']:.1f} % | {100 * fit['loss1']:.1f} % "
                  f"| {100 * lin['loss2']:+.1f} % | {1e3 * fit['mean'].mean():+.2f} | {n} "
                  f"| {wall:.0f} |", flush=True)
            trend = period_losses(ds.x_gauge.values, ds.time_gauge.values, ds.eta_gauge.values,
                                  WAVELENGTH)
            runs.append((f"dx = {dx} {setting}", fit["h"], trend))
    if args.heights:
        for name, hs, trend in runs:
            print(f"{name}: H (mm) = " + " ".join(f"{1e3 * v:.2f}" for v in hs))
            print(f"{name}: loss over 2 lambda in each period from t = "
                  + ", ".join(f"{t0:.1f} s: {100 * v:.1f} %" for t0, v in trend[2:]))


if __name__ == "__main__":
    main()
