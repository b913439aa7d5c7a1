"""A standing wave in a closed tank: how much of its energy the SPH model keeps in the mode.

Linear theory (Dean & Dalrymple 1991, sec. 4.9): in a tank of length L and depth d with
walls at x = 0 and L, eta = a cos(kx) sin(omega t), k = 2 pi / L, omega^2 = g k tanh(kd),
and at t = 0 the surface is flat and the velocity is
u = -a omega cosh(kz)/sinh(kd) sin(kx), w = a omega sinh(kz)/sinh(kd) cos(kx) (z from the
bed). The run starts from that state (hydrostatic density, the case's still tank otherwise)
and every 0.1 s projects the fluid particles' velocity on the mode's shape: the mode's part of
the kinetic energy against the total. In an inviscid fluid the mode keeps its energy; the
script prints the mode's part at its kinetic-energy maxima (t = 0, T/2, T, ...) as a fraction
of the first. What the mode loses while the total stays has gone into other motion (particle
disorder), whatever the dissipative terms then make of it. No paddle, no bed friction of a
flume: the bulk of the scheme alone. Not a test: run it by hand, e.g.

    OMP_NUM_THREADS=1 .venv/bin/python tools/bench_standing_wave.py --dx 0.02 \\
        --set physics.kernel=wendland --h-ratio 1.7
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from pywrap import sph

# the decay benchmark's settings (its 'shipped' physics is the default here, --setting)
_SPEC = importlib.util.spec_from_file_location(
    "bench_wave_decay", Path(__file__).with_name("bench_wave_decay.py"))
assert _SPEC is not None and _SPEC.loader is not None
decay_bench = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(decay_bench)

D, A, L, G = 0.18, 0.01, 1.76, 9.81
K = 2.0 * math.pi / L
OMEGA = math.sqrt(G * K * math.tanh(K * D))
T = 2.0 * math.pi / OMEGA


def mode_shape(x: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(u, w) of the mode per unit a omega at the phase of zero elevation (z from the bed)."""
    return (-np.cosh(K * z) / np.sinh(K * D) * np.sin(K * x),
            np.sinh(K * z) / np.sinh(K * D) * np.cos(K * x))


def energies(x: np.ndarray, z: np.ndarray, u: np.ndarray, w: np.ndarray, m: np.ndarray
             ) -> tuple[float, float]:
    """Total kinetic energy of the particles and that of their projection on the mode."""
    su, sw = mode_shape(x, z)
    norm = np.sum(m * (su * su + sw * sw))
    c = np.sum(m * (u * su + w * sw)) / norm
    return float(0.5 * np.sum(m * (u * u + w * w))), float(0.5 * c * c * norm)


def namelist(dx: float, h_ratio: float, overrides: list[str], setting: str = "shipped"
             ) -> dict:
    """The tank's namelist with one of the decay benchmark's settings, then `overrides`
    ("group.key=value")."""
    base = {"domain.xmax": L, "domain.dx": dx, "domain.h": h_ratio * dx, "domain.zmax": 0.4,
            "domain.zmin": -0.05, "geometry.fluid_x1": [L], "geometry.fluid_z1": [D],
            "geometry.still_water_level": D, "physics.viscosity": "combined"}
    base.update({f"{group}.{key}": value
                 for group, keys in decay_bench.SETTINGS[setting].items()
                 for key, value in keys.items()})
    return sph.load_namelist("still_tank", {**base, **dict(o.split("=", 1) for o in overrides)})


def run(nml: dict, a: float, times: list[float]) -> Iterator[tuple[float, float, float]]:
    """Start the tank flat with the mode's linear velocity field of amplitude a and advance it
    through `times`, yielding (t, total kinetic energy, the mode's part) at each (J/m)."""
    st = sph.initial_state(nml)
    f = st.kind == 0
    su, sw = mode_shape(st.x[f], st.z[f])
    st.u[f], st.w[f] = a * OMEGA * su, a * OMEGA * sw
    for t in times:
        if t > 0.0:
            sph.advance(st, nml, t)
        f = st.kind == 0
        yield (t, *energies(st.x[f], st.z[f], st.u[f], st.w[f], st.mass[f]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.02)
    ap.add_argument("--setting", default="shipped", choices=list(decay_bench.SETTINGS),
                    help="the decay benchmark's setting to start from")
    ap.add_argument("--h-ratio", type=float, help="h / dx (default: the setting's)")
    ap.add_argument("--periods", type=float, default=1.0)
    ap.add_argument("--amplitude", type=float, default=A,
                    help="a (m); the default 0.01 m is an Ursell number H L^2 / d^3 of 10.6")
    ap.add_argument("--set", dest="overrides", action="append", default=[],
                    metavar="GROUP.KEY=VALUE", help="change one namelist key (repeatable)")
    args = ap.parse_args()
    h_ratio = args.h_ratio or decay_bench.H_RATIO[args.setting]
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
