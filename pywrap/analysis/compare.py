"""Intercomparison of the SPH and Boussinesq runs of one case (the paper's Figs. 8-9 and more).

Both models share x (positive shoreward, x = 0 the same point); the SPH model measures
z from the flume floor and gives eta above still water, the Boussinesq model uses the
still-water level as datum. ``compare`` puts both on the Boussinesq grid points inside
the SPH domain and on the SPH output times, and returns one dataset with:

- eta of both models at the requested times (paper: 28.0, 28.7, 29.4 s);
- wave height H(x) (mean over whole periods of max - min) and mean water level over
  the last ``n_periods`` periods;
- the breaking point (x of the largest H; for the Boussinesq model also the onset, the
  most seaward point its breaking flag marks), the run-up (highest shoreline elevation)
  and the shoreline series of each model;
- the phase lag of SPH behind the Boussinesq model at a few stations, from the peak of
  the cross-correlation of the two eta series;
- RMSE, bias (SPH - Boussinesq) and correlation of eta and H on the flat bed, on the
  slope seaward of breaking and in the surf/swash zone;
- velocity profiles on the Boussinesq sigma levels: u_sigma of the Boussinesq model and
  the SPH particle velocities binned on the same levels, at a few stations.
"""

from __future__ import annotations

import datetime as _dt
import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import f90nml
import numpy as np
import xarray as xr

from .. import __version__
from ..errors import CaseError
from ..models.sph.config import SPH_SCHEMA, kernel_support
from ..models.sph.geometry import MOVING
from . import matching, reflection

PAPER_TIMES = (28.0, 28.7, 29.4)
FLAT_GAUGES = (0.25, 0.5, 0.75)  # m: flat-bed gauges of the incident-wave check
REGIONS = ("flat", "slope", "surf")
MODELS = ("boussinesq", "sph")


def wave_height(t: np.ndarray, eta: np.ndarray, period: float) -> np.ndarray:
    """Regular-wave height: the mean over whole periods of (max - min) in each period.

    Insensitive to slow drifts of the mean level. eta has time as its first axis;
    NaN where a point is never wet in a period propagates to that point.
    """
    n = int((t[-1] - t[0] + 1e-9) // period)
    if n < 1:
        raise CaseError(
            f"wave height needs at least one whole period ({period:g} s) of output; "
            f"got {t[-1] - t[0]:g} s"
        )
    heights = []
    for k in range(n):
        m = (t >= t[0] + k * period - 1e-9) & (t < t[0] + (k + 1) * period - 1e-9)
        heights.append(np.max(eta[m], axis=0) - np.min(eta[m], axis=0))
    return np.mean(heights, axis=0)


def namelist_of(ds: xr.Dataset) -> dict:
    """The namelist a run saved in its global attributes, as nested dicts."""
    text = ds.attrs.get("namelist", "")
    if not text:
        raise CaseError("the dataset carries no namelist in its global attributes")
    return {g: dict(v) for g, v in f90nml.reads(text).items()}


@dataclass(frozen=True)
class SphGeometry:
    """What the comparison needs of the SPH flume: still water and the bed z(x)."""

    still_water_level: float
    bed_z: float
    beach_x0: float
    beach_slope: float
    dx: float

    @classmethod
    def of(cls, sph: xr.Dataset) -> SphGeometry:
        return cls.of_namelist(namelist_of(sph))

    @classmethod
    def of_namelist(cls, nml: dict) -> SphGeometry:
        g, d = nml["geometry"], nml["domain"]
        return cls(float(g["still_water_level"]), float(g.get("bed_z", 0.0)),
                   float(g["beach_x0"]), float(g["beach_slope"]), float(d["dx"]))

    def bed(self, x: np.ndarray) -> np.ndarray:
        return self.bed_z + np.maximum(np.asarray(x) - self.beach_x0, 0.0) * self.beach_slope


def _period(bous: xr.Dataset, sph: xr.Dataset, period: float | None) -> float:
    if period is not None:
        return period
    for ds in (bous, sph):
        w = namelist_of(ds).get("wavemaker", {})
        if w.get("period"):
            return float(w["period"])
    raise CaseError("no wave period in either namelist; pass period=")


def _common_times(bous: xr.Dataset, sph: xr.Dataset) -> np.ndarray:
    tb = bous.time.values
    ts = sph.time.values
    return ts[(ts >= tb[0] - 1e-9) & (ts <= tb[-1] + 1e-9)]


def _in_time(da: xr.DataArray, t: np.ndarray, method: str = "linear") -> np.ndarray:
    """da interpolated to times t (clipped to its own time range: the common times may
    overshoot it by round-off). Cubic for eta: a Boussinesq run whose clock leads the SPH
    one (matched incident wave) has its snapshots between the SPH output times, and linear
    interpolation at T/20 would lose up to 1.2 % of the height."""
    tt = da.time.values
    return da.interp(time=np.clip(t, tt[0], tt[-1]), method=method).values


def _pick_times(times: Sequence[float], available: np.ndarray) -> tuple[np.ndarray, str]:
    """Requested comparison times, or the last available ones when the run is shorter."""
    req = np.asarray(times, dtype=float)
    if req.size == 0:
        raise CaseError("comparison times: give at least one time")
    last = float(available[-1])
    if req.max() <= last + 1e-9:
        if req.min() < float(available[0]) - 1e-9:
            raise CaseError(
                f"comparison time {req.min():g} s is before the first output "
                f"({available[0]:g} s); allowed range [{available[0]:g}, {last:g}] s"
            )
        idx = [int(np.argmin(np.abs(available - t))) for t in req]
        return available[idx], ""
    # shift the set so its last time is the last output (keeps the paper's spacing)
    shifted = req - (req.max() - last)
    idx = sorted({int(np.argmin(np.abs(available - t))) for t in shifted})
    note = (f"requested times {', '.join(f'{t:g}' for t in req)} s are beyond the run "
            f"(last output {last:g} s); compared at the last available snapshots")
    return available[idx], note


def sph_shoreline_tip(x: np.ndarray, z: np.ndarray, geo: SphGeometry, support: float
                      ) -> float:
    """x of the SPH waterline in one snapshot of fluid particles (x, z): the most shoreward
    particle on the beach within the kernel support of the bed line (z - bed < support = 2h:
    in contact with the wall particles) that has another fluid particle within the support
    (not a lone droplet). NaN when none is on the beach."""
    on_bed = np.flatnonzero((z - geo.bed(x) < support) & (x > geo.beach_x0))
    for j in on_bed[np.argsort(x[on_bed])[::-1]]:
        near = (x - x[j]) ** 2 + (z - z[j]) ** 2 < support**2
        if near.sum() >= 2:  # itself and at least one other
            return float(x[j])
    return math.nan


def _shoreline_sph(sph: xr.Dataset, geo: SphGeometry) -> np.ndarray:
    """SPH shoreline elevation per snapshot, above still water: the rise of the bed under the
    waterline particle (``sph_shoreline_tip``) since the first snapshot (still water).

    The bed under the last particle of still water lies below the still-water level by the
    fill's own gap (dx for our lattice: the top row's centre at SWL - dx/2, every centre at
    least dx/2 above the bed line), so the bed elevation itself would read -dx at rest; the
    rise from the first snapshot reads 0 at rest whatever the fill."""
    out = np.full(sph.sizes["time"], np.nan)
    support = 2.0 * float(namelist_of(sph)["domain"]["h"])
    x = sph.x.values
    z = sph.z.values
    fluid = sph.kind.values == 0
    for k in range(x.shape[0]):
        xt = sph_shoreline_tip(x[k][fluid[k]], z[k][fluid[k]], geo, support)
        if math.isfinite(xt):
            out[k] = float(geo.bed(np.asarray(xt)))
    return out - out[0] if math.isfinite(out[0]) else out - geo.still_water_level


def _lag(a: np.ndarray, b: np.ndarray, dt: float, max_lag: float) -> float:
    """Time by which b lags a: the cross-correlation peak within +-max_lag, refined by a
    cosine (else a parabola) through it and its neighbours."""
    a = a - a.mean()
    b = b - b.mean()
    if not (np.any(a) and np.any(b)):
        return math.nan
    shifts = np.arange(2 * a.size - 1) - (a.size - 1)
    # unbiased: divided by the overlap, so a regular wave gives a pure cosine
    c = np.correlate(b, a, mode="full") / (a.size - np.abs(shifts))
    c = np.where(np.abs(shifts) * dt <= max_lag + 1e-9, c, -np.inf)
    i = int(np.argmax(c))
    shift = float(shifts[i])
    if 0 < i < c.size - 1 and np.isfinite(c[i - 1]) and np.isfinite(c[i + 1]):
        y0, y1, y2 = c[i - 1], c[i], c[i + 1]
        ratio = (y0 + y2) / (2.0 * y1) if y1 > 0 else 2.0
        if -1.0 < ratio < 1.0:
            # cosine through the three points: exact for the correlation of a regular wave
            w = math.acos(ratio)
            shift += math.atan((y0 - y2) / (2.0 * y1 * math.sin(w))) / w
        elif y0 - 2.0 * y1 + y2 != 0.0:
            shift += 0.5 * (y0 - y2) / (y0 - 2.0 * y1 + y2)
    return shift * dt


def _norms(a: np.ndarray, b: np.ndarray) -> tuple[float, float, float]:
    """RMSE, bias (b - a) and correlation over the finite pairs."""
    ok = np.isfinite(a) & np.isfinite(b)
    if ok.sum() < 2:
        return math.nan, math.nan, math.nan
    a, b = a[ok], b[ok]
    rmse = float(np.sqrt(np.mean((b - a) ** 2)))
    bias = float(np.mean(b - a))
    corr = float(np.corrcoef(a, b)[0, 1]) if a.std() > 0 and b.std() > 0 else math.nan
    return rmse, bias, corr


def _sph_profiles(sph: xr.Dataset, geo: SphGeometry, it: Sequence[int], stations: np.ndarray,
                  sigma: np.ndarray, eta_sph: xr.DataArray) -> np.ndarray:
    """SPH u binned on sigma levels at stations, per snapshot index: (time, station, sigma)."""
    half = 0.5 * (sigma[1] - sigma[0]) if sigma.size > 1 else 0.5
    out = np.full((len(it), stations.size, sigma.size), np.nan)
    for a, k in enumerate(it):
        x = sph.x.values[k]
        z = sph.z.values[k]
        u = sph.u.values[k]
        fluid = sph.kind.values[k] == 0
        for b, xs in enumerate(stations):
            near = fluid & (np.abs(x - xs) <= geo.dx)
            if not near.any():
                continue
            bed = float(geo.bed(xs))
            surface = geo.still_water_level + float(eta_sph.isel(time=k).interp(x_eta=xs))
            depth = surface - bed
            if not depth > 0:
                continue
            sp = (z[near] - bed) / depth - 1.0
            for c, s in enumerate(sigma):
                m = np.abs(sp - s) <= half
                if m.any():
                    out[a, b, c] = float(u[near][m].mean())
    return out


def _return_time(geo: SphGeometry, T: float, x_ref: float, g: float) -> float:
    """Linear group time from x_ref to the shore (still-water depth 2 % of d) and back."""
    d = geo.still_water_level - geo.bed_z
    if not geo.beach_slope > 0:
        return math.inf
    x_shore = geo.beach_x0 + 0.98 * d / geo.beach_slope
    return 2.0 * matching.travel_time(
        x_ref, x_shore, lambda x: geo.still_water_level - float(geo.bed(np.asarray(x))), T, g)


def _sph_start(nml: dict, geo: SphGeometry, T: float, x_ref: float
               ) -> tuple[float, float, float]:
    """SPH paddle front at x_ref, its start-up ramp, and the return of the reflection."""
    sw = nml.get("wavemaker", {})
    g = float(nml.get("physics", {}).get("g", 9.81))
    d = geo.still_water_level - geo.bed_z
    arrive = matching.travel_time(float(sw.get("x", 0.0)), x_ref, lambda _x: d, T, g)
    return arrive, float(sw.get("ramp_time", 0.0)), _return_time(geo, T, x_ref, g)


def _early_window(bous: xr.Dataset, sph: xr.Dataset, geo: SphGeometry, T: float,
                  x_ref: float) -> tuple[float, float]:
    """Times at x_ref between the end of both start-ups (plus one period) and the return of
    the first wave reflected by the beach (linear group travel times; the SPH paddle starts
    at t = 0, the Boussinesq source at -clock_lead_s)."""
    arrive_s, ramp_s, back = _sph_start(namelist_of(sph), geo, T, x_ref)
    bw = namelist_of(bous).get("wavemaker", {})
    d = geo.still_water_level - geo.bed_z
    lead = float(bous.attrs.get(matching.CLOCK_ATTR, 0.0))
    arrive_b = -lead + matching.travel_time(float(bw.get("x_source", x_ref)), x_ref,
                                            lambda _x: d, T)
    ramp_b = float(bw.get("ramp_periods", 2.0)) * T
    return max(arrive_s + ramp_s, arrive_b + ramp_b) + T, min(arrive_s, arrive_b) + back


def sph_early_window(nml: dict, x_ref: float = matching.X_REF) -> tuple[float, float]:
    """(t0, t1) of the SPH run's early record at x_ref: from one period after the paddle's
    start-up has reached x_ref to the return of the beach's reflection (linear theory)."""
    T = float(nml["wavemaker"]["period"])
    arrive, ramp, back = _sph_start(nml, SphGeometry.of_namelist(nml), T, x_ref)
    return arrive + ramp + T, arrive + back


def sph_early_record(sph: xr.Dataset, x_ref: float = matching.X_REF
                     ) -> tuple[float, float, float, float]:
    """(t0, t1, H, phi) of the SPH wave at x_ref over its early record (first harmonic).
    CaseError when the record is shorter than one period (a run too short to calibrate)."""
    nml = namelist_of(sph)
    T = float(nml["wavemaker"]["period"])
    t0, t1 = sph_early_window(nml, x_ref)
    t = sph.time.values
    t1 = min(t1, float(t[-1]))
    m = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
    if m.sum() < 4 or t1 - t0 < T - 1e-9:
        raise CaseError(f"the SPH record at x = {x_ref:g} m has {max(t1 - t0, 0.0):g} s before "
                        f"the beach's reflection returns; calibrating needs one period "
                        f"({T:g} s): allowed --t-end >= {t0 + T:g} s (or --match theory)")
    H, phi = matching.fit_wave(t[m], sph.eta.interp(x_eta=x_ref).values[m], T)
    return float(t[m][0]), float(t[m][-1]), H, phi


def _fits(t: np.ndarray, series: Sequence[np.ndarray], T: float) -> np.ndarray:
    """(H, phi) of each series over t, shape (len(series), 2)."""
    return np.array([matching.fit_wave(t, e, T) for e in series])


@dataclass
class _Common:
    """Both models on the common grid: the Boussinesq points inside the SPH tank (x) and
    the SPH output times inside the Boussinesq run (t_all); eta_b NaN where dry."""

    geo: SphGeometry
    T: float
    x: np.ndarray
    inside: np.ndarray  # bool over bous.x: the points of x
    t_all: np.ndarray
    eta_b: np.ndarray  # (t_all, x)
    eta_s: np.ndarray  # (t_all, x)
    win: np.ndarray  # bool over t_all: the last n_win whole periods
    n_win: int

    @property
    def tw(self) -> np.ndarray:
        return self.t_all[self.win]


def paddle_reach(sph: xr.Dataset) -> float:
    """x up to which the SPH paddle reaches the water: the most shoreward position of its
    particles below the still-water level plus one kernel support (the free-surface
    estimators see the paddle that far), over every snapshot; -inf without a paddle."""
    moving = sph.kind.values == MOVING
    if not moving.any():
        return -math.inf
    nml = namelist_of(sph)
    below = moving & (sph.z.values <= float(nml["geometry"]["still_water_level"]))
    if not below.any():
        return -math.inf
    kernel = nml.get("physics", {}).get("kernel", SPH_SCHEMA["physics"]["kernel"].default)
    support = kernel_support(str(kernel))
    return float(sph.x.values[below].max()) + support * float(nml["domain"]["h"])


def _common_grid(bous: xr.Dataset, sph: xr.Dataset) -> tuple[np.ndarray, np.ndarray,
                                                              np.ndarray]:
    """x (Boussinesq points inside the SPH domain, shoreward of the paddle's reach), their
    mask and the common times."""
    x_lo, x_hi = float(sph.x_eta.min()), float(sph.x_eta.max())
    x_lo = max(x_lo, paddle_reach(sph))
    xb = bous.x.values
    inside = (xb >= x_lo - 1e-9) & (xb <= x_hi + 1e-9)
    x = xb[inside]
    if x.size < 2:
        raise CaseError(f"the models share no x range (SPH {x_lo:g}..{x_hi:g} m)")
    t_all = _common_times(bous, sph)
    if t_all.size < 2:
        raise CaseError("the two runs share no output times")
    return x, inside, t_all


def _common_fields(bous: xr.Dataset, sph: xr.Dataset, geo: SphGeometry, T: float,
                   x: np.ndarray, inside: np.ndarray, t_all: np.ndarray, n_periods: int
                   ) -> _Common:
    """Both eta on the common grid and the window of the last n_periods whole periods."""
    eta_b = bous.eta.isel(x=np.flatnonzero(inside))
    wet_b = bous.wet.isel(x=np.flatnonzero(inside))
    eta_b_t = np.where(_in_time(wet_b.astype(float), t_all) > 0.5,
                       _in_time(eta_b, t_all, "cubic"), np.nan)
    eta_s_t = sph.eta.sel(time=t_all).interp(x_eta=x).values
    n_avail = int((t_all[-1] - t_all[0] + 1e-9) // T)
    if n_avail < 1:
        raise CaseError(f"the runs share {t_all[-1] - t_all[0]:g} s of output; the comparison "
                        f"needs at least one wave period ({T:g} s): allowed --t-end > {T:g} s")
    n_win = min(n_periods, n_avail)
    start = t_all[t_all <= t_all[-1] - n_win * T + 1e-9][-1]  # whole periods in the window
    win = t_all >= start - 1e-9
    return _Common(geo, T, x, inside, t_all, eta_b_t, eta_s_t, win, n_win)


def _heights_and_levels(c: _Common) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """H(x) and the mean water level of each model over the window."""
    tw = c.tw
    h_b = wave_height(tw, c.eta_b[c.win], c.T)
    h_s = wave_height(tw, c.eta_s[c.win], c.T)
    with warnings.catch_warnings():  # points never wet in the window stay NaN
        warnings.simplefilter("ignore", RuntimeWarning)
        mwl_b = np.nanmean(c.eta_b[c.win], axis=0)
        mwl_s = np.nanmean(c.eta_s[c.win], axis=0)
    return h_b, h_s, mwl_b, mwl_s


def _breaking(bous: xr.Dataset, c: _Common, h_b: np.ndarray, h_s: np.ndarray
              ) -> tuple[dict[str, float], float]:
    """Breaking point: position of the largest H on the beach (seaward of it the SPH
    paddle's near field would win); the Boussinesq onset from its flag."""
    x, tw = c.x, c.tw
    beach = x >= c.geo.beach_x0
    xbreak = {m: float(x[beach][int(np.nanargmax(h[beach]))])
              for m, h in (("boussinesq", h_b), ("sph", h_s))}
    flag = bous.breaking.isel(x=np.flatnonzero(c.inside)).sel(
        time=slice(tw[0] - 1e-9, tw[-1] + 1e-9)).max("time").values
    onset_b = float(x[np.flatnonzero(flag > 0)[0]]) if np.any(flag > 0) else math.nan
    return xbreak, onset_b


@dataclass
class _Shorelines:
    bous: xr.DataArray
    sph: np.ndarray
    runup: dict[str, float]
    mean: list[float]  # over the window: set-up at the shore
    swash: list[float]  # range over the window


def _shorelines(bous: xr.Dataset, sph: xr.Dataset, c: _Common) -> _Shorelines:
    """Run-up and the shoreline series of both models, and their mean and range over the
    window."""
    tw = c.tw
    shore_b = bous.shoreline_elevation
    shore_s = _shoreline_sph(sph, c.geo)
    runup = {"boussinesq": float(np.nanmax(shore_b.values)), "sph": float(np.nanmax(shore_s))}
    tb_shore = bous[shore_b.dims[0]].values
    in_b = (tb_shore >= tw[0] - 1e-9) & (tb_shore <= tw[-1] + 1e-9)
    in_s = (sph.time.values >= tw[0] - 1e-9) & (sph.time.values <= tw[-1] + 1e-9)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        shore_win = [shore_b.values[in_b], shore_s[in_s]]
        shore_mean = [float(np.nanmean(v)) for v in shore_win]
        swash = [float(np.nanmax(v) - np.nanmin(v)) for v in shore_win]
    return _Shorelines(shore_b, shore_s, runup, shore_mean, swash)


def _phase_lags(c: _Common, st: np.ndarray) -> tuple[list[float], float]:
    """Time by which SPH lags the Boussinesq model at the stations (within half a period);
    and the output interval."""
    tw = c.tw
    dt_out = float(np.median(np.diff(tw)))
    lag = []
    for xs in st:
        j = int(np.argmin(np.abs(c.x - xs)))
        lag.append(_lag(c.eta_b[c.win][:, j], c.eta_s[c.win][:, j], dt_out, 0.5 * c.T))
    T = c.T
    lag = [(v + 0.5 * T) % T - 0.5 * T if math.isfinite(v) else v for v in lag]
    return lag, dt_out


def _error_norms(c: _Common, xbreak: dict[str, float], lag: list[float], h_b: np.ndarray,
                 h_s: np.ndarray) -> tuple[np.ndarray, float]:
    """RMSE, bias and correlation by region (flat bed, slope seaward of breaking, surf and
    swash zone) of eta, of H and of eta with SPH shifted back by the median station lag
    (shape apart from phase): (region, quantity, norm); and the breaking x of the regions."""
    x, tw, win = c.x, c.tw, c.win
    x_break = min(xbreak.values())
    masks = {
        "flat": x < c.geo.beach_x0,
        "slope": (x >= c.geo.beach_x0) & (x < x_break),
        "surf": x >= x_break,
    }
    lag_all = float(np.nanmedian(lag)) if np.isfinite(lag).any() else 0.0
    eta_s_aligned = np.stack([np.interp(tw + lag_all, c.t_all, c.eta_s[:, j], left=np.nan,
                                        right=np.nan) for j in range(x.size)], axis=1)
    norms = np.full((len(REGIONS), 3, 3), np.nan)  # region, (eta, H, eta aligned), norms
    for r, name in enumerate(REGIONS):
        m = masks[name]
        if m.any():
            norms[r, 0] = _norms(c.eta_b[win][:, m].ravel(), c.eta_s[win][:, m].ravel())
            norms[r, 1] = _norms(h_b[m], h_s[m])
            norms[r, 2] = _norms(c.eta_b[win][:, m].ravel(), eta_s_aligned[:, m].ravel())
    return norms, x_break


@dataclass
class _Incident:
    xf: np.ndarray  # the flat-bed gauges inside the common grid
    jf: list[int]
    fit_b: np.ndarray  # (gauge, (height, phase))
    fit_s: np.ndarray
    flat_lag: np.ndarray
    j_ref: int
    early: tuple[float, float]  # the early window at x_ref
    early_ok: bool  # it holds a whole period
    fe: np.ndarray  # (model, (height, phase)) over the early window
    sep: tuple[reflection.Separated, reflection.Separated] | None  # (boussinesq, sph)


def _lag_of_phase(dphi: np.ndarray | float, T: float) -> np.ndarray | float:
    """Time lag of a phase difference phi_SPH - phi_B, within half a period (s)."""
    return (dphi / (2 * math.pi) * T + 0.5 * T) % T - 0.5 * T


def _incident_wave(bous: xr.Dataset, sph: xr.Dataset, c: _Common,
                   flat_gauges: Sequence[float], match: matching.Match | None,
                   dt_out: float) -> _Incident:
    """The incident wave on the flat bed: one-harmonic fits over the window, and at x_ref
    over the early record (before the beach's reflection returns)."""
    x, tw, win, T = c.x, c.tw, c.win, c.T
    xf = np.asarray([v for v in flat_gauges if x[0] <= v < c.geo.beach_x0], dtype=float)
    jf = [int(np.argmin(np.abs(x - v))) for v in xf]
    fit_b = _fits(tw, [c.eta_b[win][:, j] for j in jf], T).reshape(-1, 2)
    fit_s = _fits(tw, [c.eta_s[win][:, j] for j in jf], T).reshape(-1, 2)
    flat_lag = _lag_of_phase(fit_s[:, 1] - fit_b[:, 1], T)
    x_ref = match.x_ref if match is not None else matching.X_REF
    j_ref = int(np.argmin(np.abs(x - x_ref)))
    e0, e1 = _early_window(bous, sph, c.geo, T, float(x[j_ref]))
    early = (c.t_all >= e0) & (c.t_all <= e1)
    ok = bool(early.sum() * dt_out >= T - 1e-9)
    if ok:
        fe = _fits(c.t_all[early], [c.eta_b[early, j_ref], c.eta_s[early, j_ref]], T)
    else:
        fe = np.full((2, 2), np.nan)
    sep = None
    if len(jf) >= 2:  # incident and reflected waves over the window (Mansard & Funke 1980)
        depth = c.geo.still_water_level - float(c.geo.bed(x[jf[0]]))
        try:
            sep = tuple(reflection.separate(x[jf], tw, eta[win][:, jf].T, T, depth)
                        for eta in (c.eta_b, c.eta_s))
        except CaseError as err:  # gauges that cannot separate: the other metrics stand
            warnings.warn(f"no incident/reflected separation: {err}", stacklevel=3)
    return _Incident(xf, jf, fit_b, fit_s, flat_lag, j_ref, (e0, e1), ok, fe, sep)


def _separated_vars(inc: _Incident, x_ref: float, T: float) -> dict[str, tuple]:
    """comparison.nc variables of the incident/reflected separation (none without it)."""
    if inc.sep is None:
        return {}
    sb, ss = inc.sep
    lag = _lag_of_phase(ss.incident_phase(x_ref) - sb.incident_phase(x_ref), T)
    where = "at the flat-bed gauges over the window (Mansard & Funke 1980)"
    return {
        "incident_height_separated": ("model", [sb.incident_height, ss.incident_height],
                                      {"units": "m", "long_name": "height of the incident "
                                       "wave separated from the reflected one " + where}),
        "reflected_height": ("model", [sb.reflected_height, ss.reflected_height],
                             {"units": "m", "long_name": "height of the reflected wave " + where}),
        "reflection_coefficient": ("model", [sb.reflection_coefficient,
                                             ss.reflection_coefficient],
                                   {"units": "1", "long_name": "reflected over incident "
                                    "height " + where}),
        "incident_phase_lag_separated": ((), lag, {"units": "s", "long_name": "time by which "
                                         "the SPH incident wave lags the Boussinesq one at the "
                                         "reference gauge " + where}),
    }


def _velocity_profiles(bous: xr.Dataset, sph: xr.Dataset, c: _Common, st: np.ndarray,
                       t_pick: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """sigma levels, and u on them at the stations and compared times: the Boussinesq
    vertical structure, SPH particles binned on the same levels."""
    sigma = bous.sigma.values
    xb = bous.x.values
    jb = [int(np.argmin(np.abs(xb - xs))) for xs in st]
    u_b = _in_time(bous.u_sigma.isel(x=jb), np.asarray(t_pick))
    isph = [int(np.argmin(np.abs(sph.time.values - t))) for t in t_pick]
    u_s = _sph_profiles(sph, c.geo, isph, st, sigma, sph.eta)
    return sigma, u_b, u_s


def compare(bous: xr.Dataset, sph: xr.Dataset, times: Sequence[float] = PAPER_TIMES,
            n_periods: int = 5, period: float | None = None,
            stations: Sequence[float] = (0.5, 1.5, 2.5),
            flat_gauges: Sequence[float] = FLAT_GAUGES,
            match: matching.Match | None = None) -> xr.Dataset:
    """The intercomparison dataset of a Boussinesq and an SPH run of the same case.

    match: how run-both matched the incident waves (recorded in the attributes).
    """
    geo = SphGeometry.of(sph)
    T = _period(bous, sph, period)
    x, inside, t_all = _common_grid(bous, sph)
    t_pick, note = _pick_times(times, t_all)
    c = _common_fields(bous, sph, geo, T, x, inside, t_all, n_periods)
    h_b, h_s, mwl_b, mwl_s = _heights_and_levels(c)
    xbreak, onset_b = _breaking(bous, c, h_b, h_s)
    shore = _shorelines(bous, sph, c)
    st = np.asarray(stations, dtype=float)
    lag, dt_out = _phase_lags(c, st)
    norms, x_break = _error_norms(c, xbreak, lag, h_b, h_s)
    inc = _incident_wave(bous, sph, c, flat_gauges, match, dt_out)
    sigma, u_b, u_s = _velocity_profiles(bous, sph, c, st, t_pick)
    i_pick_b = [int(np.argmin(np.abs(t_all - t))) for t in t_pick]
    e0, e1 = inc.early
    ds = xr.Dataset(
        {
            "eta": (("model", "time_compare", "x"),
                    np.stack([c.eta_b[i_pick_b], c.eta_s[i_pick_b]]),
                    {"units": "m", "standard_name": "sea_surface_height_above_mean_sea_level",
                     "long_name": "free-surface elevation above still water at the "
                     "compared times"}),
            "wave_height": (("model", "x"), np.stack([h_b, h_s]),
                            {"units": "m", "long_name": "regular-wave height H(x), mean over "
                             "whole periods of max - min in each period"}),
            "mean_water_level": (("model", "x"), np.stack([mwl_b, mwl_s]),
                                 {"units": "m", "long_name": "mean water level (set-down < 0, "
                                  "set-up > 0) over the window"}),
            "bed_elevation": ("x", geo.bed(x) - geo.still_water_level,
                              {"units": "m", "long_name": "bed elevation above still water"}),
            "x_breaking": ("model", [xbreak["boussinesq"], xbreak["sph"]],
                           {"units": "m", "long_name": "breaking point: x of the largest H "
                            "on the beach"}),
            "x_breaking_onset": ((), onset_b,
                                 {"units": "m", "long_name": "Boussinesq breaking onset: most "
                                  "seaward point flagged breaking in the window"}),
            "runup": ("model", [shore.runup["boussinesq"], shore.runup["sph"]],
                      {"units": "m", "long_name": "run-up: highest shoreline elevation above "
                       "still water"}),
            "shoreline_mean": ("model", shore.mean, {"units": "m", "long_name": "mean "
                               "shoreline elevation above still water over the window"}),
            "swash_range": ("model", shore.swash, {"units": "m", "long_name": "range (max - min) "
                            "of the shoreline elevation over the window"}),
            "shoreline_sph": ("time_sph", shore.sph,
                              {"units": "m", "long_name": "SPH shoreline elevation above still "
                               "water"}),
            "shoreline_boussinesq": ("time_boussinesq", shore.bous.values,
                                     {"units": "m", "long_name": "Boussinesq shoreline elevation "
                                      "above still water"}),
            "phase_lag": ("station", np.asarray(lag),
                          {"units": "s", "long_name": "time by which SPH eta lags Boussinesq "
                           "eta (cross-correlation peak within half a period, over the "
                           "window)"}),
            "eta_rmse": ("region", norms[:, 0, 0], {"units": "m", "long_name":
                         "RMS difference of eta (SPH - Boussinesq) over the window"}),
            "eta_bias": ("region", norms[:, 0, 1], {"units": "m", "long_name":
                         "mean difference of eta (SPH - Boussinesq) over the window"}),
            "eta_correlation": ("region", norms[:, 0, 2], {"units": "1", "long_name":
                                "correlation of the two eta fields over the window"}),
            "eta_rmse_aligned": ("region", norms[:, 2, 0], {"units": "m", "long_name":
                                 "RMS difference of eta after shifting SPH back by the "
                                 "median phase lag (shape apart from phase)"}),
            "eta_correlation_aligned": ("region", norms[:, 2, 2], {"units": "1", "long_name":
                                        "correlation of eta after the phase shift"}),
            "height_rmse": ("region", norms[:, 1, 0], {"units": "m", "long_name":
                            "RMS difference of H(x) (SPH - Boussinesq)"}),
            "height_bias": ("region", norms[:, 1, 1], {"units": "m", "long_name":
                            "mean difference of H(x) (SPH - Boussinesq)"}),
            "height_correlation": ("region", norms[:, 1, 2], {"units": "1", "long_name":
                                   "correlation of the two H(x) profiles"}),
            "incident_height": (("model", "x_flat"), np.stack([inc.fit_b[:, 0], inc.fit_s[:, 0]]),
                                {"units": "m", "long_name": "height of the first harmonic of "
                                 "eta at the flat-bed gauges over the window"}),
            "incident_phase_lag": ("x_flat", inc.flat_lag, {"units": "s", "long_name": "time by "
                                   "which the SPH first harmonic lags the Boussinesq one at "
                                   "the flat-bed gauges over the window"}),
            **_separated_vars(inc, float(x[inc.j_ref]), T),
            "early_height": ("model", inc.fe[:, 0], {"units": "m", "long_name": "incident height "
                             "at the reference gauge over the early record (first harmonic)"}),
            "early_phase": ("model", inc.fe[:, 1], {"units": "rad", "long_name": "incident phase "
                            "phi at the reference gauge over the early record, "
                            "eta = H/2 cos(omega t - phi)"}),
            "u_sigma": (("model", "time_compare", "station", "sigma"), np.stack([u_b, u_s]),
                        {"units": "m s-1", "standard_name": "sea_water_x_velocity",
                         "long_name": "horizontal velocity on sigma levels: Boussinesq vertical "
                         "structure; SPH particles binned on the same levels"}),
        },
        coords={
            "model": ("model", list(MODELS)),
            "x": ("x", x, {"units": "m", "long_name": "x, shoreward; 0 is the same point in "
                           "both models", "axis": "X"}),
            "time_compare": ("time_compare", t_pick, {"units": "s", "long_name":
                             "compared times"}),
            "time_sph": ("time_sph", sph.time.values, {"units": "s", "standard_name": "time"}),
            "time_boussinesq": ("time_boussinesq", bous[shore.bous.dims[0]].values,
                                {"units": "s", "standard_name": "time"}),
            "station": ("station", st, {"units": "m", "long_name": "x of the stations"}),
            "x_flat": ("x_flat", x[inc.jf] if inc.jf else inc.xf, {"units": "m", "long_name":
                       "x of the flat-bed gauges of the incident-wave check"}),
            "sigma": ("sigma", sigma, {"units": "1", "long_name": "sigma level, -1 bed, 0 "
                                       "surface", "positive": "up"}),
            "region": ("region", list(REGIONS), {"long_name": "flat bed; slope seaward of "
                                                  "breaking; surf and swash zone"}),
        },
        attrs={
            "title": "pywrap intercomparison: SPH vs Boussinesq",
            "Conventions": "CF-1.8",
            "pywrap_version": __version__,
            "date_created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
            "wave_period": T,
            "window": f"{c.tw[0]:g} to {c.tw[-1]:g} s ({c.n_win} periods)",
            "x_break_for_regions": x_break,
            "note": note,
            "reference_gauge_x": float(x[inc.j_ref]),
            "early_window": (f"{max(e0, float(t_all[0])):g} to {min(e1, float(t_all[-1])):g} s"
                             if inc.early_ok else "shorter than a period"),
            "clock_lead_boussinesq_s": float(bous.attrs.get(matching.CLOCK_ATTR, 0.0)),
            **({"match_method": "none"} if match is None else match.to_attrs()),
        },
    )
    return ds


def metrics_table(cmp: xr.Dataset) -> str:
    """A short plain-text table of the comparison metrics."""
    lines = [f"window {cmp.attrs['window']}; compared at t = "
             + ", ".join(f"{t:g}" for t in cmp.time_compare.values) + " s"]
    if cmp.attrs.get("note"):
        lines.append(cmp.attrs["note"])
    lines.append(f"{'':22}{'boussinesq':>12}{'sph':>12}")
    for name, var, scale, unit in (("breaking point (max H)", "x_breaking", 1.0, "m"),
                                   ("run-up", "runup", 1e3, "mm"),
                                   ("shoreline mean", "shoreline_mean", 1e3, "mm"),
                                   ("swash range", "swash_range", 1e3, "mm")):
        b, s = cmp[var].values * scale
        lines.append(f"{name:22}{b:12.3f}{s:12.3f}  {unit}")
    lines.append(f"{'Boussinesq onset':22}{float(cmp.x_breaking_onset):12.3f}  m")
    lines.append("phase lag SPH - Boussinesq: " + ", ".join(
        f"x = {x:g} m: {lag:+.3f} s" for x, lag in zip(cmp.station.values,
                                                       cmp.phase_lag.values, strict=True)))
    if "incident_phase_lag" in cmp:
        T = float(cmp.attrs["wave_period"])
        method = cmp.attrs.get("match_method", "none")
        if "match_target_height" in cmp.attrs:
            lines.append(
                f"incident wave: match {method}; target (SPH "
                f"{'record' if method == 'record' else 'paddle theory'}) H = "
                f"{cmp.attrs['match_target_height'] * 1e3:.2f} mm, phase "
                f"{cmp.attrs['match_target_phase']:.3f} rad at x = {cmp.attrs['match_x_ref']:g} m;"
                f" Boussinesq source H = {cmp.attrs['match_source_height'] * 1e3:.2f} mm, clock "
                f"lead {cmp.attrs['match_clock_lead']:.3f} s")
        hb, hs = cmp.early_height.values * 1e3
        pb, ps = cmp.early_phase.values
        dphi = ((ps - pb) / (2 * math.pi) + 0.5) % 1.0 - 0.5
        lines.append(f"early record at x = {cmp.attrs['reference_gauge_x']:g} m "
                     f"({cmp.attrs['early_window']}): H boussinesq {hb:.2f} mm, sph {hs:.2f} mm;"
                     f" SPH lag {dphi:+.3f} T")
        for j, xf in enumerate(cmp.x_flat.values):
            hb, hs = cmp.incident_height.values[:, j] * 1e3
            lines.append(f"flat bed x = {xf:g} m (window): H boussinesq {hb:.2f} mm, sph "
                         f"{hs:.2f} mm (ratio {hs / hb:.3f}); SPH lag "
                         f"{float(cmp.incident_phase_lag.values[j]) / T:+.3f} T")
    if "reflection_coefficient" in cmp:
        hb, hs = cmp.incident_height_separated.values * 1e3
        rb, rs = cmp.reflection_coefficient.values
        lag = float(cmp.incident_phase_lag_separated) / float(cmp.attrs["wave_period"])
        lines.append(f"incident wave separated from the reflected one (flat-bed gauges, window):"
                     f" H boussinesq {hb:.2f} mm, sph {hs:.2f} mm (ratio {hs / hb:.3f}); SPH lag"
                     f" {lag:+.3f} T; reflection coefficient boussinesq {rb:.3f}, sph {rs:.3f}")
    lines.append(f"{'region':8}{'eta rmse':>10}{'bias':>9}{'corr':>7}{'aligned':>9}{'corr':>7}"
                 f"{'H rmse':>9}{'bias':>9}{'corr':>7}  (mm)")
    for r in range(cmp.sizes["region"]):
        lines.append(
            f"{str(cmp.region.values[r]):8}{cmp.eta_rmse.values[r] * 1e3:10.2f}"
            f"{cmp.eta_bias.values[r] * 1e3:9.2f}{cmp.eta_correlation.values[r]:7.2f}"
            f"{cmp.eta_rmse_aligned.values[r] * 1e3:9.2f}"
            f"{cmp.eta_correlation_aligned.values[r]:7.2f}"
            f"{cmp.height_rmse.values[r] * 1e3:9.2f}{cmp.height_bias.values[r] * 1e3:9.2f}"
            f"{cmp.height_correlation.values[r]:7.2f}")
    return "\n".join(lines)
