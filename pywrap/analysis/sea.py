"""The comparison of an irregular run-both: wave statistics of both models (spectral,
zero down-crossing, shape; pywrap.analysis.statistics) at the gauges and along the flume,
and run-up R2 % from the comparison's shoreline series.

Mean levels are above each model's still level (comparison.nc's ``still_level``). Spectra:
Welch segments of 8 peak periods (at most half the window).

Windows. Each model starts from rest; the statistics start once the sea has reached the
last gauge in both (``spin_up``: the start-up ramp, then the travel at the peak group
velocity from the wavemaker to the most shoreward gauge, plus two peak periods). Two
windows: 'common' (from there to the end of the shorter run: the two models on the same
waves) and 'own' (each model to the end of its own run: the Boussinesq run is the longer,
with the steadier statistics). Every statistic's f_cut and infragravity band use the sea's
peak frequency 1 / wavemaker.peak_period, not each record's own peak (an infragravity one
near the shore).

Run-up: the comparison's shoreline elevation series (comparison.nc's
``shoreline_elevation``, above each model's still shoreline, one definition for both
models: pywrap.analysis.shoreline; the Boussinesq 'own' window from the same shoreline on
its own snapshots, ``own_shoreline``) and its run-up statistics over each window: its maxima
between successive up-crossings of its mean are the run-up events (one per swash event, the
parts before the first and after the last up-crossing left out); R2 % is the level 2 % of
them exceed (their 0.98 quantile), R_max the highest, with the mean (set-up at the
shoreline) and the number of events R2 % rests on. With fewer than
shoreline.R2_MIN_EVENTS (50) events 2 % of them is less than one event: R2 % is then NaN
and the table prints "n/a (N events, need 50)" (R_max and the mean stand).

Printed (``sea_summary`` and ``sea_table``, in place of the regular-wave table, whose
phase-averaged metrics read a random sea as a wave of the peak period): the windows, the
snapshot times (``snapshot_times``: the last peak period of the common record, not the
paper's times for its regular wave), the still levels, the statistics at the gauges and the
run-up of both windows.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import xarray as xr

from .. import linear_theory
from ..errors import CaseError
from . import shoreline, statistics
from .compare import namelist_of

MODELS = ("boussinesq", "sph")
WINDOWS = ("common", "own")
SPIN_UP_PERIODS = 2.0  # peak periods after the sea reaches the last gauge
SEGMENT_PERIODS = 8.0  # Welch segments of 8 peak periods: df = fp / 8
ALONG_X_STEP = 0.05  # m: spacing of the along-flume statistics
# the statistics the table prints, with their header and scale to mm / s
TABLE = (("hm0", "Hm0 mm", 1e3), ("h_third", "H1/3 mm", 1e3), ("h_rms", "Hrms mm", 1e3),
         ("h_max", "Hmax mm", 1e3), ("tp", "Tp s", 1.0), ("tm02", "Tm02 s", 1.0),
         ("hm0_ig", "Hm0,ig mm", 1e3), ("skewness", "skew", 1.0), ("asymmetry", "asym", 1.0),
         ("mean_level", "mean mm", 1e3), ("n_waves", "N", 1.0))


def peak_period(ds: xr.Dataset) -> float:
    """wavemaker.peak_period of a run's namelist (CaseError for a regular run)."""
    w = namelist_of(ds).get("wavemaker", {})
    if "peak_period" not in w:
        raise CaseError("the run's namelist has no wavemaker.peak_period: not an irregular sea")
    return float(w["peak_period"])


def is_irregular(ds: xr.Dataset) -> bool:
    """Whether a run made an irregular sea (Boussinesq kind or SPH sea irregular)."""
    from .. import irregular

    w = namelist_of(ds).get("wavemaker", {})
    return w.get("kind") in irregular.KINDS or w.get("sea", "regular") in irregular.KINDS


def _wavemaker_x(ds: xr.Dataset) -> float:
    w = namelist_of(ds).get("wavemaker", {})
    return float(w["x_source"] if "x_source" in w else w.get("x", 0.0))


def _ramp(ds: xr.Dataset, tp: float) -> float:
    w = namelist_of(ds).get("wavemaker", {})
    if "ramp_periods" in w and "x_source" in w:
        return float(w["ramp_periods"]) * tp
    return float(w.get("ramp_time", 0.0)) or 2.0 * tp


def spin_up(runs: Mapping[str, xr.Dataset], depth: float, g: float = 9.81) -> float:
    """The start of the statistics (module docstring): over the runs, the largest ramp plus
    travel from the wavemaker to the most shoreward gauge at the peak group velocity on
    the flat depth, plus SPIN_UP_PERIODS peak periods."""
    starts = []
    for ds in runs.values():
        tp = peak_period(ds)
        x_far = float(np.max(ds["x_gauge"].values)) if "x_gauge" in ds else _wavemaker_x(ds)
        cg = linear_theory.group_velocity(tp, depth, g)
        travel = max(x_far - _wavemaker_x(ds), 0.0) / cg
        starts.append(_ramp(ds, tp) + travel + SPIN_UP_PERIODS * tp)
    return max(starts)


def runup_statistics(t: np.ndarray, z: np.ndarray, t_start: float = -math.inf,
                     t_end: float = math.inf) -> dict[str, float]:
    """R2 %, R_max, the mean and the number of run-up events of a shoreline-elevation
    series over [t_start, t_end]: pywrap.analysis.shoreline's run-up statistics (the swash
    maxima between up-crossings of the mean, their 0.98 quantile) on the window; R2 % NaN
    with fewer than shoreline.R2_MIN_EVENTS events."""
    t = np.asarray(t, dtype=np.float64)
    z = np.asarray(z, dtype=np.float64)
    m = (t >= t_start - 1e-9) & (t <= t_end + 1e-9) & np.isfinite(z)
    if m.sum() < 4:
        return {"r2": math.nan, "r_max": math.nan, "mean": math.nan, "events": 0}
    r = shoreline.runup_statistics(z[m])
    r2 = r.r2 if r.n_swash >= shoreline.R2_MIN_EVENTS else math.nan
    return {"r2": r2, "r_max": r.runup, "mean": r.mean, "events": r.n_swash}


def _window_bounds(runs: Mapping[str, xr.Dataset], t0: float) -> dict[str, dict[str, tuple]]:
    t_common = min(float(ds["time_gauge"].values[-1]) for ds in runs.values())
    return {name: {"common": (t0, t_common), "own": (t0, float(ds["time_gauge"].values[-1]))}
            for name, ds in runs.items()}


def _common_gauges(runs: Mapping[str, xr.Dataset]) -> np.ndarray:
    """x of the gauges every run has (to 1 mm)."""
    sets = [np.round(ds["x_gauge"].values, 3) for ds in runs.values()]
    common = sets[0]
    for s in sets[1:]:
        common = common[np.isin(common, s)]
    if common.size == 0:
        raise CaseError("the two runs share no gauge (output.gauges_x): nothing to compare")
    return np.sort(common)


def _segment(t0: float, t1: float, fp: float) -> float:
    """The Welch segment: SEGMENT_PERIODS peak periods, at most half the window."""
    return min(SEGMENT_PERIODS / fp, 0.5 * (t1 - t0))


def _gauge_block(ds: xr.Dataset, xg: np.ndarray, t0: float, t1: float, fp: float,
                 still: float) -> xr.Dataset:
    idx = [int(np.argmin(np.abs(ds["x_gauge"].values - x))) for x in xg]
    sub = ds.isel(station=idx)
    out = statistics.gauge_statistics(sub, t0, t1, fp=fp, segment=_segment(t0, t1, fp))
    out["mean_level"] = out["mean_level"] - still
    return out.drop_vars(["station", "x_gauge"]).rename(station="station_sea")


def _still_levels(cmp: xr.Dataset | None) -> dict[str, float]:
    """Each model's still level above its datum (comparison.nc's still_level; 0 without)."""
    if cmp is None or "still_level" not in cmp:
        return {m: 0.0 for m in MODELS}
    return {m: float(cmp["still_level"].sel(model=m)) for m in MODELS}


def sea_comparison(bous: xr.Dataset, sph: xr.Dataset, cmp: xr.Dataset | None = None,
                   t_start: float | None = None) -> xr.Dataset:
    """The statistics of both models of an irregular run-both (module docstring), as
    variables sea_<statistic> (model, window, station_sea), the spectra at the gauges
    (common window), the statistics along the flume (common window) and run-up from cmp's
    shoreline series when given."""
    runs = {"boussinesq": bous, "sph": sph}
    tp = peak_period(bous)
    fp = 1.0 / tp
    nml_s = namelist_of(sph)
    geo = nml_s.get("geometry", {})
    depth = float(geo.get("still_water_level", 0.18)) - float(geo.get("bed_z", 0.0))
    t0 = spin_up(runs, depth) if t_start is None else float(t_start)
    bounds = _window_bounds(runs, t0)
    if bounds["sph"]["common"][1] - t0 < 10 * tp:
        raise CaseError(f"the common record after the spin-up ({t0:.3g} s) holds "
                        f"{bounds['sph']['common'][1] - t0:.3g} s, fewer than 10 peak periods "
                        f"({10 * tp:g} s): run longer (--t-end)")
    xg = _common_gauges(runs)
    still = _still_levels(cmp)
    blocks = {(m, w): _gauge_block(runs[m], xg, *bounds[m][w], fp, still[m])
              for m in MODELS for w in WINDOWS}
    out = xr.Dataset(coords={"model": list(MODELS), "window": list(WINDOWS),
                             "station_sea": np.arange(xg.size),
                             "x_sea": ("station_sea", xg, {"units": "m",
                                                           "long_name": "x of the gauge"})})
    for name, (long_name, units) in statistics.FIELDS.items():
        vals = np.array([[blocks[(m, w)][name].values for w in WINDOWS] for m in MODELS])
        out[f"sea_{name}"] = (("model", "window", "station_sea"), vals,
                              {"long_name": long_name, "units": units})
    spec = [blocks[(m, "common")] for m in MODELS]
    freq = spec[0]["frequency"].values
    for var in ("spectral_density", "spectral_density_lower", "spectral_density_upper"):
        vals = np.array([s[var].interp(frequency=freq).values for s in spec])
        out[f"sea_{var}"] = (("model", "station_sea", "frequency_sea"), vals,
                             dict(spec[0][var].attrs))
    own_b = blocks[("boussinesq", "own")]
    out["sea_spectral_density_boussinesq_own"] = (
        ("station_sea", "frequency_boussinesq_own"), own_b["spectral_density"].values,
        {**own_b["spectral_density"].attrs,
         "long_name": "Welch spectral density of the Boussinesq eta over its own window"})
    out = out.assign_coords(frequency_sea=("frequency_sea", freq, {"units": "Hz"}),
                            frequency_boussinesq_own=("frequency_boussinesq_own",
                                                      own_b["frequency"].values,
                                                      {"units": "Hz"}))
    x_lo = float(cmp["x"].values.min()) if cmp is not None and "x" in cmp else -math.inf
    out = out.merge(_along_x(bous, sph, *bounds["sph"]["common"], fp, x_lo, still))
    x_toe = geo.get("beach_x0")
    out = out.merge(_runup(cmp, bounds, own_shoreline(bous, cmp, x_toe)))
    out.attrs.update(sea_t_start=t0, sea_t_end_common=bounds["sph"]["common"][1],
                     sea_peak_period=tp,
                     **{f"sea_t_end_own_{m}": bounds[m]["own"][1] for m in MODELS})
    return out


def _along_x(bous: xr.Dataset, sph: xr.Dataset, t0: float, t1: float, fp: float,
             x_lo: float, still: dict[str, float]) -> xr.Dataset:
    """Hm0, H1/3 and the mean level (above each model's still level) along the flume: both
    models on one x every ALONG_X_STEP, inside the SPH tank and shoreward of x_lo (the
    comparison's first point, clear of the paddle), over the common window."""
    lo = max(float(bous.x.values[0]), float(sph.x_eta.values[0]), x_lo)
    hi = min(float(bous.x.values[-1]), float(sph.x_eta.values[-1]))
    x = np.arange(math.ceil(lo / ALONG_X_STEP) * ALONG_X_STEP, hi + 1e-9, ALONG_X_STEP)
    ib = [int(np.argmin(np.abs(bous.x.values - v))) for v in x]
    js = [int(np.argmin(np.abs(sph.x_eta.values - v))) for v in x]
    seg = _segment(t0, t1, fp)
    sb = statistics.statistics_along_x(bous.isel(x=ib), t0, t1, fp=fp, segment=seg)
    ss = statistics.statistics_along_x(sph.isel(x_eta=js), t0, t1, fp=fp, segment=seg)
    sb["mean_level"] = sb["mean_level"] - still["boussinesq"]
    ss["mean_level"] = ss["mean_level"] - still["sph"]
    out = xr.Dataset(coords={"x_sea_along": ("x_sea_along", x, {"units": "m"})})
    for name in ("hm0", "h_third", "mean_level", "skewness", "asymmetry"):
        vals = np.stack([sb[name].values, ss[name].values])
        out[f"sea_{name}_x"] = (("model", "x_sea_along"), vals,
                                {**sb[name].attrs, "comment": "along the flume, common window"})
    return out


def own_shoreline(bous: xr.Dataset, cmp: xr.Dataset | None, x_toe: float | None
                  ) -> tuple[np.ndarray, np.ndarray] | None:
    """(t, z) of the Boussinesq shoreline elevation over its whole run, past the common
    times of the comparison's series: the comparison's one definition
    (pywrap.analysis.shoreline on the comparison's x, from the beach toe x_toe, with its
    shoreline_depth, above its shoreline_still) on the model's own snapshots: at the
    comparison's times, where its snapshots are (an irregular run's clocks are not
    shifted), the comparison's shoreline_elevation. None without a comparison or a toe (the
    SPH namelist's geometry.beach_x0, as the comparison's)."""
    need = ("shoreline_elevation", "shoreline_still", "x")
    if cmp is None or x_toe is None or not all(k in cmp for k in need) or "eta" not in bous:
        return None
    x = cmp["x"].values
    j = np.flatnonzero((bous.x.values >= x[0] - 1e-9) & (bous.x.values <= x[-1] + 1e-9))
    delta = float(cmp.attrs.get("shoreline_depth", shoreline.DELTA))
    line = shoreline.boussinesq_shoreline(
        bous.time.values, bous.x.values[j], bous.depth.values[j],
        bous.eta.transpose("time", "x").values[:, j],
        bous.wet.transpose("time", "x").values[:, j], float(x_toe), delta)
    still = float(cmp["shoreline_still"].isel(model=MODELS.index("boussinesq")))
    return line.t, line.elevation - still


def _runup(cmp: xr.Dataset | None, bounds: dict,
           own: tuple[np.ndarray, np.ndarray] | None = None) -> xr.Dataset:
    """R2 %, R_max, mean shoreline and events per model and window from cmp's shoreline
    series, the Boussinesq 'own' window from own (its series over its whole run; NaN
    without them)."""
    rows = {k: np.full((len(MODELS), len(WINDOWS)), np.nan) for k in ("r2", "r_max", "mean")}
    events = np.zeros((len(MODELS), len(WINDOWS)), dtype=np.int32)
    resolved = cmp is None or int(cmp.get("sph_film_resolved", 1)) == 1
    for i, m in enumerate(MODELS):
        if cmp is None or "shoreline_elevation" not in cmp:
            continue
        if m == "sph" and not resolved:  # the comparison's verdict: no SPH run-up to give
            continue
        series = cmp["shoreline_elevation"].sel(model=m)
        t = series["time_shore"].values
        for j, w in enumerate(WINDOWS):
            tz = (t, series.values) if m == "sph" or w == "common" or own is None else own
            st = runup_statistics(*tz, *bounds[m][w])
            for k in rows:
                rows[k][i, j] = st[k]
            events[i, j] = st["events"]
    attrs = {"units": "m"}
    need = shoreline.R2_MIN_EVENTS
    return xr.Dataset({
        "sea_runup_2pc": (("model", "window"), rows["r2"], {
            **attrs, "long_name": "run-up R2 %: the level exceeded by 2 % of the run-up "
            "events (maxima of the shoreline elevation between up-crossings of its mean)",
            "min_events": np.int32(need),
            "comment": f"NaN where sea_runup_events < min_events ({need}: 2 % of the events "
            "is then less than one), and for SPH where the comparison finds its swash film "
            "unresolved (sph_film_resolved = 0)"}),
        "sea_runup_max": (("model", "window"), rows["r_max"], {
            **attrs, "long_name": "highest run-up event"}),
        "sea_shoreline_mean": (("model", "window"), rows["mean"], {
            **attrs, "long_name": "mean shoreline elevation (set-up at the shoreline)"}),
        "sea_runup_events": (("model", "window"), events, {
            "units": "1", "long_name": "number of run-up events sea_runup_2pc rests on: "
            "maxima of the shoreline elevation between successive up-crossings of its mean "
            "(0 where there is no shoreline series or the SPH swash film is unresolved)"}),
    })


def snapshot_times(bous: xr.Dataset, sph: xr.Dataset) -> tuple[float, float, float]:
    """The comparison's snapshot times of an irregular run (eta, u_sigma, the snapshot
    figure) when none are asked for: the last peak period of the common record, every
    half peak period (the paper's spacing for its period), so inside both runs."""
    tp = peak_period(bous)
    t1 = min(float(bous.time.values[-1]), float(sph.time.values[-1]))
    return max(t1 - tp, 0.0), max(t1 - 0.5 * tp, 0.0), t1


def sea_summary(cmp: xr.Dataset) -> str:
    """What run-both and compare print above sea_table for an irregular sea, in place of the
    regular-wave table: the windows, the snapshot times, the still levels and, where the SPH
    film is too thin, why its run-up is not given."""
    from .table import film_line, still_level_line

    a = cmp.attrs
    own = ", ".join(f"{m} {a[f'sea_t_end_own_{m}']:.4g} s" for m in MODELS
                    if f"sea_t_end_own_{m}" in a)
    lines = [f"irregular sea (peak period {a['sea_peak_period']:g} s): statistics over "
             f"'common' {a['sea_t_start']:.4g} to {a['sea_t_end_common']:.4g} s (both models)"
             f" and 'own' (each to the end of its run: {own}); snapshots (eta, u_sigma, "
             "figures) at t = " + ", ".join(f"{t:g}" for t in cmp.time_compare.values) + " s",
             still_level_line(cmp)]
    if not bool(cmp.sph_film_resolved):
        lines.append(film_line(cmp))
    lines.append(f"the regular-wave metrics in comparison.nc (H(x), lags, norms, run-up; "
                 f"window {a['window']}) read the sea as a wave of the peak period and are "
                 "not printed")
    return "\n".join(lines)


def runup_cell(r2: float, events: int, need: int = shoreline.R2_MIN_EVENTS) -> str:
    """R2 % in mm as the table prints it: the value, or "n/a (N events, need 50)" where it
    rests on too few run-up events to be one."""
    if events < need or not math.isfinite(r2):
        return f"n/a ({events} event{'s' * (events != 1)}, need {need})"
    return f"{1e3 * r2:.3g}"


def _runup_table(ds: xr.Dataset) -> list[str]:
    """The run-up rows of sea_table, per model and window: R2 % with the number of events it
    rests on, R_max and the mean shoreline (mm above each model's still shoreline)."""
    need = int(ds["sea_runup_2pc"].attrs.get("min_events", shoreline.R2_MIN_EVENTS))
    lines = [f"run-up (shoreline elevation above each model's still shoreline; R2 % needs at "
             f"least {need} events)",
             f"{'model':<11}{'window':<8}{'R2% mm':>26}{'events':>8}{'max mm':>10}"
             f"{'mean mm':>10}"]
    for m in ds["model"].values:
        for w in ds["window"].values:
            r = {k: float(ds[f"sea_{k}"].sel(model=m, window=w))
                 for k in ("runup_2pc", "runup_max", "shoreline_mean")}
            n = int(ds["sea_runup_events"].sel(model=m, window=w))
            head = f"{m!s:<11}{w!s:<8}"
            if not math.isfinite(r["runup_max"]):
                why = ("not resolved (comparison: swash film)" if m == "sph"
                       else "no shoreline in the window")
                lines.append(f"{head}{why:>26}")
                continue
            lines.append(f"{head}{runup_cell(r['runup_2pc'], n, need):>26}{n:>8}"
                         f"{1e3 * r['runup_max']:>10.3g}{1e3 * r['shoreline_mean']:>10.3g}")
    return lines


def sea_table(ds: xr.Dataset, window: str = "common") -> str:
    """The statistics table of sea_comparison (or of gauge statistics of one or both
    models) at every gauge over window, one row per model and gauge; below it the run-up of
    every window, R2 % with the number of events it rests on."""
    end = (f" to {ds.attrs['sea_t_end_common']:.4g} s" if window == "common"
           and "sea_t_end_common" in ds.attrs else "")
    lines = [f"irregular sea, window '{window}' from {ds.attrs.get('sea_t_start', 0):.4g} s"
             f"{end} (peak period {ds.attrs.get('sea_peak_period', float('nan')):g} s)"]
    head = f"{'model':<11}{'x m':>6}" + "".join(f"{h:>10}" for _, h, _ in TABLE)
    lines.append(head)
    for m in ds["model"].values:
        for s in ds["station_sea"].values:
            x = float(ds["x_sea"].sel(station_sea=s))
            cells = []
            for name, _, scale in TABLE:
                v = float(ds[f"sea_{name}"].sel(model=m, window=window, station_sea=s))
                cells.append(f"{v * scale:>10.0f}" if name == "n_waves" else
                             f"{v * scale:>10.3g}")
            lines.append(f"{m!s:<11}{x:>6.2f}" + "".join(cells))
    if "sea_runup_2pc" in ds:
        lines += _runup_table(ds)
    return "\n".join(lines)


def run_statistics(runs: Mapping[str, xr.Dataset], t_start: float | None = None,
                   t_end: float | None = None) -> xr.Dataset:
    """The gauge statistics of each run of a folder (any sea), window [t_start, t_end]
    (default: from the spin-up of an irregular run, else from the start), as sea_table
    reads them (window 'own')."""
    t0 = t_start
    if t0 is None:
        depth = 0.18
        first = next(iter(runs.values()))
        nml = namelist_of(first)
        if "bathymetry" in nml:
            depth = float(nml["bathymetry"].get("depth", depth))
        t0 = (spin_up(runs, depth) if all(is_irregular(d) for d in runs.values()) else 0.0)
    blocks = []
    for ds in runs.values():
        fp = 1.0 / peak_period(ds) if is_irregular(ds) else None
        w = namelist_of(ds).get("wavemaker", {})
        if fp is None and "period" in w:
            fp = 1.0 / float(w["period"])
        blocks.append(statistics.gauge_statistics(ds, t0, t_end, fp=fp))
    xg = [b["x_gauge"].values for b in blocks]
    out = xr.Dataset(coords={"model": list(runs), "window": ["own"]})
    n = max(x.size for x in xg)
    out = out.assign_coords(station_sea=np.arange(n))
    x_all = np.full((len(blocks), n), np.nan)
    for i, x in enumerate(xg):
        x_all[i, : x.size] = x
    if len(blocks) > 1 and not np.allclose(x_all[0], x_all[1:], equal_nan=True):
        raise CaseError("the runs' gauges differ (output.gauges_x): print each model with "
                        "--model")
    out["x_sea"] = ("station_sea", x_all[0], {"units": "m"})
    for name, (long_name, units) in statistics.FIELDS.items():
        vals = np.full((len(blocks), 1, n), np.nan)
        for i, b in enumerate(blocks):
            vals[i, 0, : b[name].size] = b[name].values
        out[f"sea_{name}"] = (("model", "window", "station_sea"), vals,
                              {"long_name": long_name, "units": units})
    out.attrs.update(sea_t_start=float(t0), sea_peak_period=1.0 / fp if fp else float("nan"))
    return out
