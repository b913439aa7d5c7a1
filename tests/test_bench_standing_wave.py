"""The analysis of pywrap.benchmarks.standing_wave on velocity fields sampled on a lattice:

- the mode's initial velocity field carries the linear standing wave's energy
  rho g a^2 L / 4 (Dean & Dalrymple 1991: half kinetic, half potential over a period; all
  kinetic at the flat phase), to the midpoint rule's accuracy (0.2 % at dx = 5 mm);
- the projection gives the mode's part of a field exactly, and a uniform current, orthogonal
  to the mode's shape over the tank, adds its energy to the total but not to the mode's.
"""

from __future__ import annotations

import numpy as np
import pytest

from pywrap.benchmarks import standing_wave as bench


def lattice(dx: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    xs = np.arange(0.5 * dx, bench.L, dx)
    zs = np.arange(0.5 * dx, bench.D, dx)
    x, z = (v.ravel() for v in np.meshgrid(xs, zs, indexing="ij"))
    return x, z, np.full(x.size, 1000.0 * dx * dx)


def test_mode_carries_the_linear_energy() -> None:
    x, z, m = lattice(0.005)
    su, sw = bench.mode_shape(x, z)
    aw = bench.A * bench.OMEGA
    total, mode = bench.energies(x, z, aw * su, aw * sw, m)
    assert total == pytest.approx(0.25 * 1000.0 * bench.G * bench.A**2 * bench.L, rel=2e-3)
    assert mode == pytest.approx(total, rel=1e-12)


def test_projection_separates_a_uniform_current() -> None:
    x, z, m = lattice(0.01)
    su, sw = bench.mode_shape(x, z)
    u0 = 0.03
    total, mode = bench.energies(x, z, 0.5 * su + u0, 0.5 * sw, m)
    _, pure = bench.energies(x, z, 0.5 * su, 0.5 * sw, m)
    assert mode == pytest.approx(pure, rel=1e-9)
    assert total == pytest.approx(pure + 0.5 * u0**2 * m.sum(), rel=1e-9)
