"""A linear standing wave in a closed SPH tank (tools/bench_standing_wave.py) keeps its energy
in its mode with SPHysics' Wendland kernel at h = 2.0 dx and its laminar + SPS viscosity
(the decay benchmark's `wendland_sps` setting, tools/bench_wave_decay.py).

Linear theory (Dean & Dalrymple 1991, sec. 4.9): eta = a cos(kx) sin(omega t) in a tank of
length L = 1.76 m and depth d = 0.18 m, a = 10 mm, started flat with its velocity field. An
inviscid fluid keeps the mode's energy; the laminar decay, 4 nu k^2 t with nu = 1e-6 m2/s,
takes 7e-5 of it over a period. At dx = 0.02 m the SPH mode keeps 0.92 of its kinetic energy
after one period; with artificial viscosity alpha = 0.01 (h = 1.7 dx) it keeps 0.74, and with
the cubic spline at h = 1.3 dx of SPHysics' Case 3 0.10 (docs/benchmarks.md). The bound,
0.88, lets through the last bits that differ between machines and thread counts.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

_SPEC = importlib.util.spec_from_file_location(
    "bench_standing_wave", Path(__file__).parents[1] / "tools" / "bench_standing_wave.py")
assert _SPEC is not None and _SPEC.loader is not None
bench = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(bench)


@pytest.mark.slow
def test_wendland_laminar_sps_keeps_the_standing_mode() -> None:
    setting = "wendland_sps"
    nml = bench.namelist(0.02, bench.decay_bench.H_RATIO[setting], [], setting)
    (_, _, first), (_, _, last) = bench.run(nml, bench.A, [0.0, bench.T])
    assert last / first >= 0.88
