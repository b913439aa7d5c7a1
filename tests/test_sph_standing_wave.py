"""A linear standing wave in a closed SPH tank (pywrap.benchmarks.standing_wave) keeps its energy
in its mode with SPHysics' Wendland kernel at h = 2.0 dx and its laminar + SPS viscosity
(the decay benchmark's `wendland_sps` setting, pywrap.benchmarks.wave_decay), and
plane_beach@comparison's physics keeps more of it without the viscous fluid-wall terms.

Linear theory (Dean & Dalrymple 1991, sec. 4.9): eta = a cos(kx) sin(omega t) in a tank of
length L = 1.76 m and depth d = 0.18 m, a = 10 mm, started flat with its velocity field. An
inviscid fluid keeps the mode's energy; the laminar decay, 4 nu k^2 t with nu = 1e-6 m2/s,
takes 7e-5 of it over a period. At dx = 0.02 m the SPH mode keeps 0.92 of its kinetic energy
after one period; with artificial viscosity alpha = 0.01 (h = 1.7 dx) it keeps 0.74, and with
the cubic spline at h = 1.3 dx of SPHysics' Case 3 0.10 (docs/benchmarks.md). The bound,
0.88, lets through the last bits that differ between machines and thread counts.
"""

from __future__ import annotations

import pytest

from pywrap.benchmarks import standing_wave as bench
from pywrap.benchmarks import wave_decay


@pytest.mark.slow
def test_wendland_laminar_sps_keeps_the_standing_mode() -> None:
    setting = "wendland_sps"
    nml = bench.namelist(0.02, wave_decay.h_ratio(setting), [], setting)
    (_, _, first), (_, _, last) = bench.run(nml, bench.A, [0.0, bench.T])
    assert last / first >= 0.88


@pytest.mark.slow
def test_comparison_physics_without_wall_terms_keeps_more_of_the_mode() -> None:
    """plane_beach@comparison's physics (Wendland at h = 2.0 dx, SPS, alpha 0.005 between
    fluid particles, no viscous fluid-wall terms): after two periods at dx = 0.02 m the mode
    keeps 0.78 of its kinetic energy; with SPHysics' viscous fluid-wall terms
    (physics.visco_bound_factor = 1) 0.72; at dx = 0.01 m 0.87 without them, 0.80 with them
    (the same figures on 1 and 2 threads; docs/benchmarks.md). An inviscid fluid keeps 1.0,
    the laminar decay takes 1.4e-4 of it over the two periods."""
    setting = "comparison"
    kept = {}
    for factor in (0.0, 1.0):
        nml = bench.namelist(0.02, wave_decay.h_ratio(setting),
                             [f"physics.visco_bound_factor={factor}"], setting)
        (_, _, first), (_, _, last) = bench.run(nml, bench.A, [0.0, 2.0 * bench.T])
        kept[factor] = last / first
    assert kept[0.0] >= 0.75, kept
    assert kept[0.0] - kept[1.0] >= 0.03, kept  # measured 0.059
