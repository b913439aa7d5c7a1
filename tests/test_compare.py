"""The intercomparison metrics on synthetic runs whose answers are known.

Two progressive linear waves eta = a cos(kx - w t) (Boussinesq) and
(1 + e) a cos(kx - w (t - tau)) (SPH) on the paper's geometry: the comparison must
return the lag tau, the height ratio 1 + e, zero set-up and the right region masks.
"""

import f90nml
import numpy as np
import pytest
import xarray as xr

from pywrap.analysis.compare import compare, metrics_table, wave_height

T = 1.4
A = 0.01
K = 2 * np.pi / 1.745
TAU = 0.21
GAIN = 1.1


def _nml_text(groups: dict) -> str:
    return str(f90nml.Namelist(groups))


def _bous(t: np.ndarray) -> xr.Dataset:
    x = -4.0 + 0.05 * np.arange(156)
    eta = A * np.cos(K * x[None, :] - 2 * np.pi / T * t[:, None])
    sigma = np.linspace(-1, 0, 21)
    u = np.repeat(eta[:, :, None], sigma.size, axis=2)
    return xr.Dataset(
        {"eta": (("time", "x"), eta), "wet": (("time", "x"), np.ones_like(eta, np.int8)),
         "breaking": (("time", "x"), np.zeros_like(eta, np.int8)),
         "u_sigma": (("time", "x", "sigma"), u),
         "shoreline_elevation": ("time_gauge", np.full(t.size, 0.012))},
        coords={"x": x, "time": t, "sigma": sigma, "time_gauge": t},
        attrs={"namelist": _nml_text({"wavemaker": {"period": T}})},
    )


def _sph(t: np.ndarray) -> xr.Dataset:
    xe = np.arange(0.005, 3.75, 0.01)
    eta = GAIN * A * np.cos(K * xe[None, :] - 2 * np.pi / T * (t[:, None] - TAU))
    # fluid resting on the beach (centres dx/2 above the bed line): a pair whose shoreward
    # particle climbs from x = 3.2 m to 3.3 m at t = 14 s and back, one particle further
    # inside, and a lone droplet at x = 3.5 m that the shoreline must ignore
    tip = 3.2 + 0.1 * np.clip(1.0 - np.abs(t - 14.0) / 7.0, 0.0, None)
    xp = np.stack([np.full(t.size, 3.0), tip - 0.01, tip, np.full(t.size, 3.5)], axis=1)
    zp = (xp - 1.0) / 13.5 + 0.005
    return xr.Dataset(
        {"eta": (("time", "x_eta"), eta), "x": (("time", "particle"), xp),
         "z": (("time", "particle"), zp), "u": (("time", "particle"), np.zeros_like(xp)),
         "w": (("time", "particle"), np.zeros_like(xp)),
         "kind": (("time", "particle"), np.zeros(xp.shape, np.int8))},
        coords={"time": t, "x_eta": xe},
        attrs={"namelist": _nml_text({
            "geometry": {"still_water_level": 0.18, "bed_z": 0.0, "beach_x0": 1.0,
                         "beach_slope": 1 / 13.5},
            "domain": {"dx": 0.01, "h": 0.013}, "wavemaker": {"period": T}})},
    )


def test_wave_height_of_a_sinusoid() -> None:
    t = np.arange(0, 7.0, 0.01)
    eta = 0.3 + A * np.sin(2 * np.pi / T * t)
    assert wave_height(t, eta[:, None], T)[0] == pytest.approx(2 * A, rel=1e-3)


def test_compare_recovers_lag_gain_and_regions() -> None:
    t = np.round(np.arange(0, 30.0 + 1e-9, 0.07), 10)
    cmp = compare(_bous(t), _sph(t))
    assert np.allclose(cmp.time_compare, [28.0, 28.7, 29.4], atol=0.036)
    assert cmp.phase_lag.values == pytest.approx(TAU, abs=0.01)
    h = cmp.wave_height
    assert float(h.sel(model="boussinesq").mean()) == pytest.approx(2 * A, rel=0.02)
    assert float((h.sel(model="sph") / h.sel(model="boussinesq")).mean()) == pytest.approx(
        GAIN, rel=0.02)
    assert np.abs(cmp.mean_water_level).max() < 0.05 * A
    assert float(cmp.height_bias.sel(region="flat")) == pytest.approx((GAIN - 1) * 2 * A,
                                                                       rel=0.05)
    # the rise of the bed under the waterline particle since t = 0: (3.3 - 3.2) / 13.5
    assert float(cmp.runup.sel(model="sph")) == pytest.approx(0.1 / 13.5, abs=1e-9)
    assert float(cmp.shoreline_sph[0]) == 0.0
    assert float(cmp.runup.sel(model="boussinesq")) == pytest.approx(0.012)
    # after the phase shift only the 10 % amplitude difference remains: RMS 0.1 A / sqrt(2)
    assert float(cmp.eta_rmse_aligned.sel(region="flat")) == pytest.approx(
        (GAIN - 1) * A / np.sqrt(2), rel=0.1)
    assert float(cmp.eta_correlation_aligned.sel(region="flat")) > 0.99
    assert float(cmp.eta_rmse.sel(region="flat")) > 5 * float(
        cmp.eta_rmse_aligned.sel(region="flat"))
    assert "flat" in metrics_table(cmp)


def test_short_run_compares_at_the_last_snapshots_and_says_so() -> None:
    t = np.round(np.arange(0, 3.0 + 1e-9, 0.07), 10)
    cmp = compare(_bous(t), _sph(t))
    assert cmp.time_compare.values[-1] == pytest.approx(t[-1])
    assert "last available snapshots" in cmp.attrs["note"]


def test_incident_wave_is_separated_from_the_reflected_one() -> None:
    """SPH: the progressive wave plus a reflected wave K_R = 0.3 (a partial standing wave,
    whose total H varies from gauge to gauge); the separation at the flat-bed gauges returns
    each model's incident height, K_R and the incident wave's lag TAU."""
    t = np.round(np.arange(0, 30.0 + 1e-9, 0.07), 10)
    sph = _sph(t)
    xe = sph.x_eta.values
    sph["eta"] = sph.eta + 0.3 * GAIN * A * np.cos(-K * xe[None, :] - 2 * np.pi / T * t[:, None]
                                                   + 1.0)
    cmp = compare(_bous(t), sph)
    ratio = cmp.incident_height.sel(model="sph") / cmp.incident_height.sel(model="boussinesq")
    assert float(ratio.max() - ratio.min()) > 0.2  # the totals are not the incident wave
    assert cmp.incident_height_separated.values == pytest.approx([2 * A, 2 * GAIN * A],
                                                                 rel=0.01)
    assert cmp.reflection_coefficient.values == pytest.approx([0.0, 0.3], abs=0.01)
    assert float(cmp.incident_phase_lag_separated) == pytest.approx(TAU, abs=0.01)
    assert "reflection coefficient" in metrics_table(cmp)


def test_gauges_that_cannot_separate_leave_the_other_metrics() -> None:
    t = np.round(np.arange(0, 30.0 + 1e-9, 0.07), 10)
    # both gauges fall on the same Boussinesq point (dx = 0.05 m): nothing to separate with
    with pytest.warns(UserWarning, match="half a wavelength"):
        cmp = compare(_bous(t), _sph(t), flat_gauges=(0.5, 0.51))
    assert "reflection_coefficient" not in cmp
    assert cmp.phase_lag.values == pytest.approx(TAU, abs=0.01)


def test_columns_the_paddle_reaches_are_left_out() -> None:
    """A paddle (moving boundary particles below still water) swinging between x = 0.12 and
    0.14 m, with the SPH eta spoiled (-50 mm, as the columns it sweeps read) up to 0.15 m:
    the comparison starts one kernel support (2h = 0.026 m) shoreward of its furthest
    position, and the flat-bed metrics are those of the undisturbed run."""
    t = np.round(np.arange(0, 30.0 + 1e-9, 0.07), 10)
    clean = compare(_bous(t), _sph(t))
    sph = _sph(t)
    n = 5
    xp = 0.13 + 0.01 * np.sin(2 * np.pi / T * t)[:, None] + np.zeros(n)
    zp = np.tile(np.linspace(0.02, 0.16, n), (t.size, 1))
    paddle = {"x": xp, "z": zp, "u": np.zeros_like(xp), "w": np.zeros_like(xp),
              "kind": np.full(xp.shape, 2, np.int8)}
    extra = xr.Dataset({k: (("time", "particle"), v) for k, v in paddle.items()},
                       coords={"time": t})
    sph = xr.concat([sph, extra], dim="particle", data_vars="minimal", coords="minimal",
                    compat="override")
    sph["eta"] = sph.eta.where(sph.x_eta > 0.15, -0.05)
    cmp = compare(_bous(t), sph)
    assert float(cmp.x.min()) == pytest.approx(0.2)  # the first Boussinesq point > 0.166 m
    for v in ("eta_rmse", "height_rmse"):  # the 10 % gain and the lag alone
        assert float(cmp[v].sel(region="flat")) == pytest.approx(
            float(clean[v].sel(region="flat")), rel=0.05), v
    # the three spoiled Boussinesq points would pull the bias to about -9 mm
    assert abs(float(cmp.eta_bias.sel(region="flat"))) < 0.05e-3
