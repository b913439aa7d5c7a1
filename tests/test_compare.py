"""The intercomparison metrics on synthetic runs whose answers are known.

Two progressive linear waves eta = a cos(kx - w t) (Boussinesq) and
off + (1 + e) a cos(kx - w (t - tau)) (SPH) on the paper's geometry, sampled every 0.05 s:
the comparison must return the lag tau (0.2137 s: no whole number of output intervals),
the height ratio 1 + e, the SPH still level off, zero set-up from each still level, and
the right region masks. The SPH water body also holds a film of particles on the beach whose
edge climbs and falls by a known amount. Both models are still until t = 5 s.
"""

import math

import f90nml
import numpy as np
import pytest
import xarray as xr

from pywrap.analysis.compare import compare, metrics_table, region_split

T = 1.4
A = 0.005
K = 2 * np.pi / 1.745
TAU = 0.2137
GAIN = 1.1
OFFSET = 0.003  # m: the SPH still level above its datum
SLOPE = 1 / 13.5
DT = 0.05
T_START = 5.0  # s: the waves and the swash start here


def _times(t_end: float = 30.0) -> np.ndarray:
    return np.round(np.arange(0, t_end + 1e-9, DT), 10)


def _nml_text(groups: dict) -> str:
    return str(f90nml.Namelist(groups))


def _bed(x: np.ndarray) -> np.ndarray:
    """Bed elevation above still water."""
    return -0.18 + np.maximum(np.asarray(x) - 1.0, 0.0) * SLOPE


def _bous(t: np.ndarray) -> xr.Dataset:
    x = -4.0 + 0.05 * np.arange(156)
    eta = A * np.cos(K * x[None, :] - 2 * np.pi / T * t[:, None]) * (t[:, None] >= T_START)
    wet = (eta - _bed(x) > 0).astype(np.int8)
    sigma = np.linspace(-1, 0, 21)
    u = np.repeat(eta[:, :, None], sigma.size, axis=2)
    return xr.Dataset(
        {"eta": (("time", "x"), np.where(wet > 0, eta, _bed(x))), "wet": (("time", "x"), wet),
         "depth": ("x", -_bed(x)), "breaking": (("time", "x"), np.zeros_like(eta, np.int8)),
         "u_sigma": (("time", "x", "sigma"), u)},
        coords={"x": x, "time": t, "sigma": sigma},
        attrs={"namelist": _nml_text({"wavemaker": {"period": T}})},
    )


def _film(t: np.ndarray, dx: float, rise: float) -> np.ndarray:
    """x of a film of three particle layers from x = 0.5 m up the beach to a tip at the still
    shoreline (3.43 m) plus a climb of rise/slope that swings once a period."""
    swing = 0.5 * (1.0 - np.cos(2 * np.pi / T * (t - T_START))) * (t >= T_START)
    tip = 3.43 + rise / SLOPE * swing
    n = int(round(2.93 / dx))
    cols = tip[:, None] - dx * np.arange(n)[None, ::-1]
    return np.concatenate([cols, cols, cols], axis=1)


def _sph(t: np.ndarray, dx: float = 0.01, rise: float = 0.006) -> xr.Dataset:
    xe = np.arange(0.005, 3.75, 0.01)
    eta = OFFSET + GAIN * A * np.cos(K * xe[None, :] - 2 * np.pi / T * (t[:, None] - TAU)) * (
        t[:, None] >= T_START)
    xp = _film(t, dx, rise)
    zp = 0.18 + _bed(xp) + 0.5 * dx
    return xr.Dataset(
        {"eta": (("time", "x_eta"), eta), "x": (("time", "particle"), xp),
         "z": (("time", "particle"), zp), "u": (("time", "particle"), np.zeros_like(xp)),
         "w": (("time", "particle"), np.zeros_like(xp)),
         "kind": (("time", "particle"), np.zeros(xp.shape, np.int8))},
        coords={"time": t, "x_eta": xe},
        attrs={"namelist": _nml_text({
            "geometry": {"still_water_level": 0.18, "bed_z": 0.0, "beach_x0": 1.0,
                         "beach_slope": SLOPE, "fluid_z1": 0.18},
            "domain": {"dx": dx, "h": 1.3 * dx}, "wavemaker": {"period": T, "x": 0.0}})},
    )


@pytest.fixture(scope="module")
def synthetic() -> xr.Dataset:
    t = _times()
    return compare(_bous(t), _sph(t))


def test_lag_is_found_between_samples_at_every_station(synthetic: xr.Dataset) -> None:
    """Both estimators return tau = 0.2137 s (4.27 output intervals) within 1 ms, and the
    regular record's one-period values agree to the same: a standard error below 1 ms."""
    cmp = synthetic
    assert cmp.phase_lag.values == pytest.approx(TAU, abs=1e-3)
    assert cmp.phase_lag_harmonic.values == pytest.approx(TAU, abs=1e-3)
    assert np.all(cmp.phase_lag_uncertainty.values < 1e-3)
    assert cmp.incident_phase_lag.values == pytest.approx(TAU, abs=1e-3)


def test_heights_and_levels_from_each_still_level(synthetic: xr.Dataset) -> None:
    cmp = synthetic
    assert np.allclose(cmp.time_compare, [28.0, 28.7, 29.4], atol=0.026)
    flat = cmp.x < 1.0
    h = cmp.wave_height.where(flat)
    # read at the record's 28 phases a period: within 1 - cos(pi / 28) = 0.6 % of the crest
    assert float(h.sel(model="boussinesq").mean()) == pytest.approx(2 * A, rel=6e-3)
    assert float((h.sel(model="sph") / h.sel(model="boussinesq")).mean()) == pytest.approx(
        GAIN, rel=1e-3)
    # the still level: the SPH flume's mean over its still surface (points dry at the shore
    # count as water to the bed: they move it by less than 0.1 mm here)
    assert cmp.still_level.values == pytest.approx([0.0, OFFSET], abs=1e-4)
    assert float(np.abs(cmp.mean_water_level.where(flat)).max()) < 0.05 * A
    assert float(cmp.eta_bias.sel(region="flat")) == pytest.approx(0.0, abs=1e-4)
    assert float(cmp.eta_bias_datum.sel(region="flat")) == pytest.approx(OFFSET, abs=1e-4)
    assert float(cmp.height_bias.sel(region="flat")) == pytest.approx((GAIN - 1) * 2 * A,
                                                                       rel=0.01)
    # after the phase shift only the 10 % amplitude difference remains: RMS 0.1 A / sqrt(2)
    assert float(cmp.eta_rmse_aligned.sel(region="flat")) == pytest.approx(
        (GAIN - 1) * A / np.sqrt(2), rel=0.02)
    assert float(cmp.eta_correlation_aligned.sel(region="flat")) > 0.999
    assert float(cmp.eta_rmse.sel(region="flat")) > 5 * float(
        cmp.eta_rmse_aligned.sel(region="flat"))
    table = metrics_table(cmp)
    assert "flat" in table and "±" in table and "+3.00 mm (SPH settling)" in table


def test_one_shoreline_in_both_models(synthetic: xr.Dataset) -> None:
    """The SPH film's edge climbs 6 mm above its still position once a period: SPH run-up
    6 mm within the reading grid (dx / 4 along the bed); the Boussinesq wave of amplitude A
    runs up to A above its still shoreline (the threshold depth lowers both alike), within
    the level-surface reading's error on a sloping wave surface (0.4 mm here). The
    Boussinesq film at the still shoreline (A) is thinner than 2 SPH spacings (20 mm): not
    resolved."""
    cmp = synthetic
    dz = 0.25 * 0.01 * SLOPE
    assert float(cmp.runup.sel(model="sph")) == pytest.approx(0.006, abs=dz)
    assert float(cmp.swash_range.sel(model="sph")) == pytest.approx(0.006, abs=2 * dz)
    assert float(cmp.runup.sel(model="boussinesq")) == pytest.approx(A, abs=4e-4)
    cos_b = 1.0 / math.sqrt(1.0 + SLOPE**2)  # still water: the bed delta / cos(beta) below it
    assert float(cmp.shoreline_still.sel(model="boussinesq")) == pytest.approx(-1e-3 / cos_b,
                                                                              abs=1e-9)
    assert float(cmp.swash_film_thickness) == pytest.approx(A, abs=2e-4)
    assert int(cmp.sph_film_resolved) == 0
    assert "not resolved" in metrics_table(cmp)


def test_breaking_onset_is_the_most_seaward_flag_in_the_window(synthetic: xr.Dataset) -> None:
    """No point flagged: the onset is NaN and the table says the criterion never fired (its
    largest H is then no break point). Flags at x = 2.80 m in the window and at 1.00 m only
    before it: the onset is 2.80 m."""
    assert math.isnan(float(synthetic.x_breaking_onset))
    assert "never" in metrics_table(synthetic)
    t = _times()
    bous = _bous(t)
    flag = bous.breaking.values
    x, tt = bous.x.values, bous.time.values
    flag[(tt >= 25.3)[:, None] & (np.abs(x - 2.8) < 0.03)[None, :]] = 1
    flag[(tt < 20.0)[:, None] & (np.abs(x - 1.0) < 0.03)[None, :]] = 1
    cmp = compare(bous, _sph(t))
    assert float(cmp.x_breaking_onset) == pytest.approx(2.80, abs=1e-9)
    assert "2.800" in metrics_table(cmp)
    # the regions split at the Boussinesq onset, whatever the SPH's largest H
    assert cmp.attrs["x_break_for_regions"] == pytest.approx(2.80, abs=1e-9)


def test_regions_split_at_the_deterministic_model() -> None:
    """The Boussinesq onset first, then its largest H; the SPH's largest H only when the
    Boussinesq model has none (region_split)."""
    assert region_split(2.8, np.array([2.95, 1.2])) == 2.8
    assert region_split(math.nan, np.array([2.95, 1.2])) == 2.95
    assert region_split(math.nan, np.array([math.nan, 2.3])) == 2.3
    assert region_split(math.nan, np.array([math.nan, math.nan])) == math.inf


def test_a_film_thick_enough_resolves_the_sph_runup() -> None:
    t = _times(12.0)
    cmp = compare(_bous(t), _sph(t, dx=0.002))
    assert int(cmp.sph_film_resolved) == 1  # 5 mm of film against 2 x 2 mm
    assert "not resolved" not in metrics_table(cmp)
    assert float(cmp.runup.sel(model="sph")) == pytest.approx(0.006, abs=0.25 * 0.002 * SLOPE)


def test_short_run_compares_at_the_last_snapshots_and_says_so() -> None:
    t = _times(8.0)
    cmp = compare(_bous(t), _sph(t))
    assert cmp.time_compare.values[-1] == pytest.approx(t[-1])
    assert "last available snapshots" in cmp.attrs["note"]


def test_incident_wave_is_separated_from_the_reflected_one() -> None:
    """SPH: the progressive wave plus a reflected wave K_R = 0.3 (a partial standing wave,
    whose total H varies from gauge to gauge); the separation at the flat-bed gauges returns
    each model's incident height, K_R and the incident wave's lag TAU."""
    t = _times()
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
    assert float(cmp.incident_phase_lag_separated) == pytest.approx(TAU, abs=1e-3)
    assert "reflection coefficient" in metrics_table(cmp)


def test_gauges_that_cannot_separate_leave_the_other_metrics() -> None:
    t = _times()
    # both gauges fall on the same Boussinesq point (dx = 0.05 m): nothing to separate with
    with pytest.warns(UserWarning, match="half a wavelength"):
        cmp = compare(_bous(t), _sph(t), flat_gauges=(0.5, 0.51))
    assert "reflection_coefficient" not in cmp
    assert cmp.phase_lag.values == pytest.approx(TAU, abs=1e-3)


def test_columns_the_paddle_reaches_are_left_out() -> None:
    """A paddle (moving boundary particles below still water) swinging between x = 0.12 and
    0.14 m, with the SPH eta spoiled (-50 mm, as the columns it sweeps read) up to 0.15 m:
    the comparison starts one kernel support (2h = 0.026 m) shoreward of its furthest
    position, and the flat-bed metrics are those of the undisturbed run."""
    t = _times()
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


def test_bad_shoreline_depth_is_refused() -> None:
    t = _times(8.0)
    with pytest.raises(Exception, match=r"shoreline_depth = -0.001 m; allowed range \(0, inf\)"):
        compare(_bous(t), _sph(t), shoreline_depth=-0.001)
    assert math.isfinite(float(compare(_bous(t), _sph(t)).still_level.sel(model="sph")))
