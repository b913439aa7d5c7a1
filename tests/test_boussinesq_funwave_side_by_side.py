"""plane_beach on the paper's grid (dx = 0.05 m) against FUNWAVE-TVD's own run of it at
dx = 0.0125 m: the wave-height profile H(x) / H_flat.

Reference: tests/data/funwave_tvd_plane_beach_dx0.0125_H.csv (FUNWAVE-TVD's output; its
header gives the source commit, input.txt and command lines). H_flat is the mean H over
the flat bed inside the SPH flume (0 <= x <= 1 m), so the profile compares shoaling,
breaking and decay whatever the small difference of the two sources' heights (19.7 mm in
FUNWAVE-TVD, 20.0 mm here).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import read_csv

from pywrap import boussinesq as pb
from pywrap.analysis.harmonics import range_height as wave_height  # as the reference's H

FUNWAVE = Path(__file__).resolve().parent / "data" / "funwave_tvd_plane_beach_dx0.0125_H.csv"
T = 1.4
WINDOW = (23.0, 30.0)  # five periods, as the reference


def _profile(overrides: list[str]) -> tuple[np.ndarray, np.ndarray]:
    ds = pb.run("plane_beach", ["output.dt_snapshot=0.01", "output.t_snapshot_start=22.9",
                                *overrides])
    eta = ds.eta.sel(time=slice(WINDOW[0] - 1e-6, WINDOW[1] + 1e-6))
    wet = ds.wet.sel(time=eta.time) == 1
    h = wave_height(eta.time.values, np.where(wet, eta.values, np.nan), T)
    return ds.x.values, h


def _against_funwave(x: np.ndarray, h: np.ndarray, column: str) -> tuple[float, float]:
    """RMS of H/H_flat - H_ref/H_flat_ref where both are wet, and x of the largest H on
    x >= 0 minus the reference's."""
    ref = read_csv(FUNWAVE)
    xr, hr = ref["x_m"], ref[column]
    hm = np.interp(xr, x, h, left=np.nan, right=np.nan)
    flat = (xr >= 0.0) & (xr <= 1.0)
    both = (xr >= 0.0) & np.isfinite(hr) & np.isfinite(hm)
    rms = float(np.sqrt(np.mean((hm[both] / np.mean(hm[flat])
                                 - hr[both] / np.mean(hr[flat])) ** 2)))
    on = x >= 0.0
    x_peak = float(x[on][np.nanargmax(h[on])])
    x_peak_ref = float(xr[both][np.nanargmax(hr[both])])
    return rms, x_peak - x_peak_ref


def test_paper_grid_profile_follows_funwave_tvd() -> None:
    """H/H_flat within 10 % RMS of FUNWAVE-TVD's eddy-viscosity run (measured 8.5 %) and
    the largest H within 0.15 m of its position (measured +0.14 m: 2.90 against 2.76 m);
    against its shock-capturing run 10.1 % and 0.0 m (bound 11 %). The 8th-order Shapiro
    filter (filter.order = 8) leaves the shoaling wave its height; the 4th-order one (the
    model's filter until now) takes 13 % of H/H_flat before the break point (16 % RMS).
    No breaking criterion fires on this grid: the surf zone is still shaped by the
    dispersion taper and the swash viscosity (docs/boussinesq_surf_zone.md)."""
    x, h = _profile([])
    rms, shift = _against_funwave(x, h, "H_viscosity_m")
    assert rms < 0.10 and abs(shift) < 0.15, (rms, shift)
    rms_hybrid, shift_hybrid = _against_funwave(x, h, "H_hybrid_m")
    assert rms_hybrid < 0.11 and abs(shift_hybrid) < 0.15, (rms_hybrid, shift_hybrid)


def test_the_fourth_order_filter_flattens_the_shoaling_wave() -> None:
    """With filter.order = 4 the same grid loses the shoaling: H/H_flat 16 % RMS from
    FUNWAVE-TVD's, the largest H 0.84 of its (29.4 against 35.0 mm)."""
    x, h = _profile(["filter.order=4"])
    rms, _ = _against_funwave(x, h, "H_viscosity_m")
    ref = read_csv(FUNWAVE)
    assert rms > 0.13, rms
    assert np.nanmax(h[x >= 0]) / np.nanmax(ref["H_viscosity_m"]) == pytest.approx(0.84, abs=0.03)


@pytest.mark.parametrize(("order", "loss"), [(4, np.sin(np.pi / 23) ** 4),
                                             (8, np.sin(np.pi / 23) ** 8)])
def test_shapiro_filter_response(order: int, loss: float) -> None:
    """One pass of the Shapiro filter of order 4 or 8 (a step of 1e-9 s, so the equations
    move nothing) takes sin^order(pi / N) of a wave of N = 23 points per wavelength (3.4e-4
    and 1.2e-7: the paper grid's waves near breaking), removes the 2 dx mode and keeps the
    volume (walls, mirror ghosts)."""
    from bous_helpers import flat_setup

    for mode, expected in ((4, 1.0 - loss), (46, 0.0)):  # 4: N = 23 points a wavelength
        setup, state = flat_setup(4.6, 0.1, 1.0, filter={"every": 1, "order": order},
                                  time={"dt": 1e-9, "t_end": 1e-9})
        a = 1e-3
        state.eta[:] = a * np.cos(mode * np.pi * setup.x / 4.6)
        pb.advance(setup, state, 1e-9)
        gain = float(np.max(np.abs(state.eta))) / a
        assert gain == pytest.approx(expected, abs=1e-9), (order, mode, gain)
    assert abs(np.sum(state.eta[1:-1]) + 0.5 * (state.eta[0] + state.eta[-1])) < 1e-15


def test_filter_order_is_4_or_8() -> None:
    from pywrap.errors import CaseError

    with pytest.raises(CaseError, match="filter.order = 6 is not allowed; allowed 4 or 8"):
        pb.load_case("plane_beach", ["filter.order=6"])
