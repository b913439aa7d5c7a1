"""The standing-wave benchmark of the SPH model: how much of its energy a standing wave in
a closed tank keeps in its mode (tools/bench_standing_wave.py prints it; docs/benchmarks.md).

Linear theory (Dean & Dalrymple 1991, sec. 4.9): in a tank of length L and depth d with
walls at x = 0 and L, eta = a cos(kx) sin(omega t), k = 2 pi / L, omega^2 = g k tanh(kd),
and at t = 0 the surface is flat and the velocity is
u = -a omega cosh(kz)/sinh(kd) sin(kx), w = a omega sinh(kz)/sinh(kd) cos(kx) (z from the
bed). The run starts from that state (hydrostatic density, the still_tank case otherwise) and
projects the fluid particles' velocity on the mode's shape: the mode's part of the kinetic
energy against the total. In an inviscid fluid the mode keeps its energy; what the mode loses
while the total stays has gone into other motion (particle disorder).
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from .. import sph
from . import wave_decay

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
                 for group, keys in wave_decay.setting(setting).items()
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
