"""A standing wave in a closed tank: how much of its energy the SPH model keeps in the mode.

The tank, its linear mode (Dean & Dalrymple 1991, sec. 4.9) and the projection of the
particles' velocity on it are pywrap.benchmarks.standing_wave's. The run starts flat with
the mode's velocity field; every 0.1 s the script prints the kinetic energy and the mode's
part of it, and at the kinetic-energy maxima (t = 0, T/2, T, ...) the mode's part as a
fraction of the first. What the mode loses while the total stays has gone into other motion
(particle disorder), whatever the dissipative terms then make of it. No paddle, no bed friction of a
flume: the bulk of the scheme alone. Not a test: run it by hand, e.g.

    OMP_NUM_THREADS=1 .venv/bin/python tools/bench_standing_wave.py --dx 0.02 \\
        --set physics.kernel=wendland --h-ratio 1.7
"""

from __future__ import annotations

import argparse
import time

from pywrap.benchmarks import wave_decay
from pywrap.benchmarks.standing_wave import A, G, L, T, namelist, run


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.02)
    ap.add_argument("--setting", default="shipped", choices=wave_decay.SETTING_NAMES,
                    help="the decay benchmark's setting to start from")
    ap.add_argument("--h-ratio", type=float, help="h / dx (default: the setting's)")
    ap.add_argument("--periods", type=float, default=1.0)
    ap.add_argument("--amplitude", type=float, default=A,
                    help="a (m); the default 0.01 m is an Ursell number H L^2 / d^3 of 10.6")
    ap.add_argument("--set", dest="overrides", action="append", default=[],
                    metavar="GROUP.KEY=VALUE", help="change one namelist key (repeatable)")
    args = ap.parse_args()
    h_ratio = args.h_ratio or wave_decay.h_ratio(args.setting)
    nml = namelist(args.dx, h_ratio, args.overrides, args.setting)
    a = args.amplitude
    e_mode = 0.25 * nml["physics"]["rho0"] * G * a * a * L
    print(f"T = {T:.4f} s; mode energy of linear theory rho g a^2 L / 4 = {e_mode:.4f} J/m")
    print("| t (s) | kinetic energy (J/m) | in the mode | mode's part at the maxima |")
    print("|---|---|---|---|")
    t_end = args.periods * T
    halves = [0.5 * T * j for j in range(int(t_end / (0.5 * T) + 1e-9) + 1)]
    times = sorted({round(0.1 * i, 9) for i in range(int(t_end / 0.1) + 1)} | set(halves))
    start = time.perf_counter()
    first = None
    for t, total, mode in run(nml, a, times):
        first = mode if first is None else first
        print(f"| {t:.3f} | {total:.4f} | {mode:.4f} | "
              f"{f'{mode / first:.2f}' if t in halves else ''} |", flush=True)
    print(f"wall time {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
