"""The irregular run-both comparison (pywrap.analysis.sea) on synthetic runs of known answer:
the same JONSWAP sea in both models' datasets, the SPH one 0.9 times the Boussinesq one with
white noise of 0.05 Hm0, must give an SPH/Boussinesq Hm0 and H1/3 ratio of 0.9 (within the
noise's 1 %), the same Tp, and run-up R2 % of a shoreline series of known run-up events
(n/a below 50 events); the windows and snapshot times an irregular run prints; ``pywrap
stats DIR`` prints the gauge statistics of a run folder."""

from __future__ import annotations

from pathlib import Path

import f90nml
import numpy as np
import pytest
import xarray as xr

from pywrap import irregular, linear_theory
from pywrap.__main__ import main
from pywrap.analysis import sea

TP = 1.4
GAUGES = np.array([0.5, 1.5, 2.5])
GAIN = 0.9
SWASH_PERIOD = 2.3  # s: the synthetic Boussinesq shoreline, a sine of 1 cm


def _sea_eta(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    c = irregular.discretise("jonswap", 0.02, TP, 3.3, 0.5 / TP, 3 / TP, 120,
                             "equal_energy", 9)
    k = (2 * np.pi * c.frequency) ** 2 / 9.81 / np.tanh(0.6)  # rough, fixed: any k will do
    return np.stack([c.eta(t, xx - 0.5, k) for xx in x], axis=1)


def _bous(t_end: float = 140.0) -> xr.Dataset:
    tg = np.round(np.arange(0.0, t_end + 1e-9, 0.01), 10)
    ts = np.round(np.arange(0.0, t_end + 1e-9, 0.05), 10)
    x = np.arange(-1.0, 3.0 + 1e-9, 0.1)
    nml = {"wavemaker": {"kind": "spectrum", "peak_period": TP, "x_source": -2.5,
                         "ramp_periods": 2.0}, "bathymetry": {"depth": 0.18}}
    shore = 0.01 * np.sin(2 * np.pi * tg / SWASH_PERIOD)
    return xr.Dataset(
        {"eta_gauge": (("station", "time_gauge"), _sea_eta(tg, GAUGES).T),
         "eta": (("time", "x"), _sea_eta(ts, x)),
         "wet": (("time", "x"), np.ones((ts.size, x.size), np.int8)),
         "shoreline_elevation": ("time_gauge", shore)},
        coords={"time_gauge": tg, "time": ts, "x": x, "station": np.arange(GAUGES.size),
                "x_gauge": ("station", GAUGES)},
        attrs={"namelist": str(f90nml.Namelist(nml))})


def _sph(t_end: float = 70.0) -> xr.Dataset:
    t = np.round(np.arange(0.0, t_end + 1e-9, 0.05), 10)
    xe = np.arange(0.005, 3.75, 0.01)
    rng = np.random.default_rng(1)
    noise = 0.05 * 0.02
    nml = {"wavemaker": {"kind": "piston_flap", "sea": "spectrum", "peak_period": TP,
                         "x": 0.13, "ramp_time": 2.8},
           "geometry": {"still_water_level": 0.18, "bed_z": 0.0}}
    g = GAIN * _sea_eta(t, GAUGES).T
    return xr.Dataset(
        {"eta_gauge": (("station", "time_gauge"), g + rng.normal(0, noise, g.shape)),
         "eta": (("time", "x_eta"), GAIN * _sea_eta(t, xe) + rng.normal(0, noise, (t.size,
                                                                                  xe.size)))},
        coords={"time_gauge": t, "time": t, "x_eta": xe, "station": np.arange(GAUGES.size),
                "x_gauge": ("station", GAUGES)},
        attrs={"namelist": str(f90nml.Namelist(nml))})


def test_runup_statistics_of_known_events() -> None:
    """Events of known maxima (bumps between up-crossings of the mean) through
    pywrap.analysis.shoreline's run-up statistics on a window: R2 % is their 0.98 quantile,
    R_max the highest, the event count theirs."""
    rng = np.random.default_rng(5)
    peaks = rng.rayleigh(0.01, 200) + 0.02  # every event above the series' mean
    t = np.arange(peaks.size * 100) * 0.01
    z = np.concatenate([p * np.sin(np.pi * np.arange(100) / 100) ** 2 for p in peaks])
    r = sea.runup_statistics(t, z)
    found = peaks[1:-1]  # the first and last bumps are not whole events
    assert r["events"] == pytest.approx(peaks.size - 1, abs=1)
    assert r["r2"] == pytest.approx(float(np.quantile(found, 0.98)), rel=1e-3)
    assert r["r_max"] == pytest.approx(float(found.max()), rel=1e-3)


def _bumps(peaks: np.ndarray, samples: int = 100) -> tuple[np.ndarray, np.ndarray]:
    """(t, z): one sin^2 bump of each height in peaks, every bump above the series' mean,
    sampled every 0.01 s; the first and last bumps are no whole event (an up-crossing of
    the mean inside each bump), so there are peaks.size - 1 events."""
    z = np.concatenate([p * np.sin(np.pi * np.arange(samples) / samples) ** 2 for p in peaks])
    return np.arange(z.size) * 0.01, z


@pytest.mark.parametrize("n_events", [49, 50, 173])
def test_r2_needs_fifty_run_up_events(n_events: int) -> None:
    """R2 % is the level 2 % of the run-up events exceed: with 49 of them that is less
    than one event, so R2 % is NaN and the table says "n/a (49 events, need 50)"; from 50
    it is their 0.98 quantile (with 50, exceeded by one: 2 %)."""
    rng = np.random.default_rng(n_events)
    peaks = rng.rayleigh(0.007, n_events + 1) + 0.02
    t, z = _bumps(peaks)
    r = sea.runup_statistics(t, z)
    assert r["events"] == n_events
    assert r["r_max"] == pytest.approx(float(peaks[1:].max()), rel=1e-9)
    events = peaks[1:]  # the bump before the first up-crossing of the mean is no event
    if n_events < 50:
        assert np.isnan(r["r2"])
        assert sea.runup_cell(r["r2"], r["events"]) == "n/a (49 events, need 50)"
        return
    assert r["r2"] == pytest.approx(float(np.quantile(events, 0.98)), rel=1e-3)
    assert np.mean(events > r["r2"]) == pytest.approx(0.02, abs=1.0 / n_events)
    assert sea.runup_cell(r["r2"], r["events"]) == f"{1e3 * r['r2']:.3g}"


def test_own_window_run_up_rests_on_the_longer_series() -> None:
    """The comparison's series covers the common times (here 60 s: 45 events of a 1.3 s
    swash), the Boussinesq model's own series its whole run (140 s: 106 events): the own
    window's R2 % comes from the own series, the common one stays n/a, and the counts in
    the dataset are those of each series."""
    swash = 1.3
    t_own = np.round(np.arange(0.0, 140.0 + 1e-9, 0.05), 10)
    z_own = 0.008 * np.sin(2 * np.pi * t_own / swash - 0.4)
    t_cmp = t_own[t_own <= 60.0 + 1e-9]
    cmp = xr.Dataset({"shoreline_elevation": (("model", "time_shore"), np.stack(
        [z_own[: t_cmp.size], np.full(t_cmp.size, np.nan)]))},
        coords={"model": ["boussinesq", "sph"], "time_shore": t_cmp})
    bounds = {"boussinesq": {"common": (0.0, 60.0), "own": (0.0, 140.0)},
              "sph": {"common": (0.0, 60.0), "own": (0.0, 60.0)}}
    out = sea._runup(cmp, bounds, (t_own, z_own)).assign_coords(model=list(sea.MODELS),
                                                               window=list(sea.WINDOWS))
    ev = out.sea_runup_events.sel(model="boussinesq")
    for w, t1 in (("common", 60.0), ("own", 140.0)):  # L / T up-crossings +-1, less one
        assert int(ev.sel(window=w)) == pytest.approx(t1 / swash - 1, abs=1)
    r2 = out.sea_runup_2pc.sel(model="boussinesq")
    assert np.isnan(float(r2.sel(window="common")))
    # the crest's nearest sample lies within dt / 2 of it: up to 1 - cos(pi dt / T) low
    assert float(r2.sel(window="own")) == pytest.approx(0.008, rel=1 - np.cos(np.pi * 0.05
                                                                              / swash))
    assert out.sea_runup_2pc.attrs["min_events"] == 50
    assert out.sea_runup_events.attrs["units"] == "1"


def test_own_shoreline_is_the_comparisons_definition_on_the_models_snapshots() -> None:
    """Still water raised to z_s(t) over a 1:10 slope from x = 1 m, in Boussinesq snapshots
    on x in [-1, 4] m: the shoreline stands where the depth normal to the bed is
    shoreline_depth (2 mm), at bed = z_s - 2 mm / cos(beta), above shoreline_still."""
    slope, x0, delta, still = 0.1, 1.0, 0.002, -0.0021
    x = np.arange(-1.0, 4.0 + 1e-9, 0.05)
    h = 0.2 - np.maximum(x - x0, 0.0) * slope
    t = np.arange(0.0, 30.0, 0.05)
    zs = 0.0123 * np.sin(2 * np.pi * t / 1.7) + 0.004
    eta = np.maximum(zs[:, None], -h[None, :])
    bous = xr.Dataset({"eta": (("time", "x"), eta), "depth": ("x", h),
                       "wet": (("time", "x"), (eta + h > 0).astype(np.int8))},
                      coords={"time": t, "x": x})
    xc = x[(x >= 0.2) & (x <= 3.7)]
    cmp = xr.Dataset({"shoreline_elevation": (("model", "time_shore"), np.zeros((2, 5))),
                      "shoreline_still": ("model", [still, 0.0])},
                     coords={"model": ["boussinesq", "sph"], "x": xc,
                             "time_shore": t[:5]}, attrs={"shoreline_depth": delta})
    ts, z = sea.own_shoreline(bous, cmp, x0)
    assert np.array_equal(ts, t)
    cos_b = 1.0 / np.sqrt(1.0 + slope**2)
    assert z == pytest.approx(zs - delta / cos_b - still, abs=1e-12)
    assert sea.own_shoreline(bous, None, x0) is None


@pytest.fixture(scope="module")
def known_pair() -> xr.Dataset:
    """sea_comparison of the synthetic pair, with a Boussinesq shoreline series of 1 cm."""
    b, s = _bous(), _sph()
    shore = np.stack([b.shoreline_elevation.values,
                      np.full(b.sizes["time_gauge"], np.nan)])  # the comparison's series
    cmp = xr.Dataset({"shoreline_elevation": (("model", "time_shore"), shore)},
                     coords={"model": ["boussinesq", "sph"],
                             "time_shore": b.time_gauge.values})
    return sea.sea_comparison(b, s, cmp)


def test_sea_comparison_of_a_known_pair(known_pair: xr.Dataset) -> None:
    out = known_pair
    common = out.sel(window="common")
    ratio = common.sea_hm0.sel(model="sph") / common.sea_hm0.sel(model="boussinesq")
    assert np.allclose(ratio, GAIN, rtol=0.01)
    h13 = common.sea_h_third.sel(model="sph") / common.sea_h_third.sel(model="boussinesq")
    assert np.allclose(h13, GAIN, rtol=0.02)
    assert np.allclose(common.sea_tp.sel(model="sph"), common.sea_tp.sel(model="boussinesq"),
                       rtol=0.02)
    # the spin-up: ramp 2.8 s + travel to x = 2.5 m from x = -2.5 m at c_g + 2 Tp
    assert out.attrs["sea_t_start"] == pytest.approx(
        2.8 + 5.0 / linear_theory.group_velocity(TP, 0.18) + 2 * TP)
    # along the flume, on the SPH tank: the same ratio, within 3 % at every point (56 s
    # records with noise of 0.05 Hm0: the noise's share of the band fluctuates by 1-2 %)
    hx = out.sea_hm0_x.sel(model="sph") / out.sea_hm0_x.sel(model="boussinesq")
    assert np.nanmax(np.abs(hx.values - GAIN)) < 0.03
    assert abs(float(np.nanmedian(hx.values)) - GAIN) < 0.01
    # the Boussinesq shoreline, a sine of 1 cm: R2 % and max 1 cm over the own window
    # (10.9-140 s: 55 events of 2.3 s), n/a over the common one (10.9-70 s: 25 events). A
    # window of L holds L / T up-crossings give or take one, one fewer whole events.
    ev = out.sea_runup_events.sel(model="boussinesq")
    t0 = out.attrs["sea_t_start"]
    for w, t1 in (("own", 140.0), ("common", 70.0)):
        assert int(ev.sel(window=w)) == pytest.approx((t1 - t0) / SWASH_PERIOD - 1, abs=1)
    r2 = out.sea_runup_2pc.sel(model="boussinesq")
    assert float(r2.sel(window="own")) == pytest.approx(0.01, rel=1e-3)
    assert np.isnan(float(r2.sel(window="common")))
    assert float(out.sea_runup_max.sel(model="boussinesq", window="common")) == pytest.approx(
        0.01, rel=1e-3)
    assert np.isnan(float(out.sea_runup_2pc.sel(model="sph", window="own")))
    text = sea.sea_table(out)
    assert "Hm0 mm" in text
    n_common = int(ev.sel(window="common"))
    assert f"n/a ({n_common} events, need 50)" in text


def test_sea_figures(known_pair: xr.Dataset, tmp_path: Path) -> None:
    """The spectra and along-flume figures of a comparison with sea statistics."""
    from pywrap.analysis import sea_plots

    figs = sea_plots.sea_figures(known_pair, tmp_path)
    assert [f.name for f in figs] == ["sea_spectra.png", "sea_along_x.png"]
    assert all(f.stat().st_size > 10_000 for f in figs)
    assert sea_plots.sea_figures(xr.Dataset(), tmp_path) == []


def test_stats_command(tmp_path: Path, capsys) -> None:
    """pywrap stats DIR on a Boussinesq run of a small sea: one row per gauge, the
    statistics of pywrap.analysis.statistics."""
    from pywrap import boussinesq

    boussinesq.run("plane_beach", {"wavemaker": {"kind": "spectrum", "hm0": 0.005,
                                                 "delta": 0.6, "n_components": 30,
                                                 "x_source": -1.5},
                                   "grid": {"dx": 0.025, "nx": 311}},
                   t_end=25.0, out_dir=tmp_path, progress=False)
    assert main(["stats", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    rows = [ln for ln in text.splitlines() if ln.startswith("boussinesq")]
    assert len(rows) == 8  # plane_beach's gauges
    assert main(["stats", str(tmp_path / "nowhere")]) == 2


def test_irregular_summary_gives_its_windows_and_snapshots_inside_the_run(
        known_pair: xr.Dataset) -> None:
    """What an irregular run prints above its statistics instead of the regular-wave table:
    the windows (from the spin-up, ramp 2.8 s + travel 5 m at c_g + 2 Tp, to the end of the
    shorter run, 70 s; 'own' to 140 and 70 s) and snapshot times in the last peak period of
    the common record (70 - Tp, 70 - Tp / 2, 70 s), not the paper's 28-29.4 s."""
    times = sea.snapshot_times(_bous(), _sph())
    assert times == pytest.approx((70.0 - TP, 70.0 - TP / 2, 70.0), abs=1e-12)
    cmp = xr.Dataset({"still_level": ("model", [0.0, -7.1e-4]),
                      "sph_film_resolved": np.int8(0), "swash_film_thickness": 0.0026},
                     coords={"model": ["boussinesq", "sph"], "time_compare": list(times)},
                     attrs={"window": "63 to 70 s (5 periods)", "sph_film_needed": 0.02})
    text = sea.sea_summary(cmp.merge(known_pair, combine_attrs="override").assign_attrs(
        {**cmp.attrs, **known_pair.attrs}))
    t0 = 2.8 + 5.0 / linear_theory.group_velocity(TP, 0.18) + 2 * TP
    assert f"'common' {t0:.4g} to 70 s" in text
    assert "boussinesq 140 s, sph 70 s" in text
    assert "snapshots (eta, u_sigma, figures) at t = 68.6, 69.3, 70 s" in text
    assert "sph -0.71 mm" in text and "dx <= 1.3 mm would resolve it" in text
    assert "28.7" not in text
