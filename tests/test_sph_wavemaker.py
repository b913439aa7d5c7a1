"""Flap and piston wavemakers against linear wavemaker theory (Biesel 1951; Dean & Dalrymple
1991 sec. 6.2): H/S from tests/data/wavemaker_transfer_functions.csv (with its source header),
interpolated at the case's kd.

Setup: the flat part of plane_beach_flap (d = 0.18 m, T = 1.4 s, dx = 0.01 m, the case's physics)
continued as a flat 2.5 m flume, so that no reflection reaches the gauge during the
measurement window; symplectic integration instead of the case's predictor-corrector (both
are tested in test_sph_integrators.py) for speed. The wave height is the least-squares
sinusoid at the paddle frequency fitted to eta(t) at x = 0.35 m (1.2 depths from the
paddle, where the evanescent modes have decayed below 3 %) over t in [2.1, 3.5] s, after the
one-half-period ramp and the travel time, before the reflection from the far wall
(t > 4 s). Criterion: within 10 % of linear theory.
"""

from __future__ import annotations

import pytest
import validation_cases as vc

from pywrap import linear_theory


@pytest.mark.slow  # 40-100 s of CPU each; the paddle's motion is tested in test_sph_paddle.py
@pytest.mark.parametrize("kind", ["flap", "piston", "piston_flap"])
def test_wave_height(kind: str) -> None:
    """piston_flap (SPHysics' type 2) with its pivot at the bed (flap_length = 0) and the
    stroke measured at the still-water level moves its particles as the hinged flap does to
    first order in the stroke: the table's flap column."""
    case = vc.sph_wavemaker(kind)
    kd, hs = case.data["kd"], case.data["hs"]
    # the driver's own transfer function agrees with the table
    assert linear_theory.wavemaker_transfer(kind, vc.WAVEMAKER_T, vc.WAVEMAKER_D) \
        == pytest.approx(hs, rel=0.01)
    check = case.checks[0]
    print(f"{kind}: kd = {kd:.3f}, H/S = {hs:.3f}, S = {case.data['stroke']:.4f} m, "
          f"H = {check.text}")
    assert abs(check.value) <= check.bound
    assert int(case.data["ds"].removed[-1]) == 0
