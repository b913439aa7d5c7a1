"""Intercomparison of the SPH and Boussinesq runs of one case (the paper's Figs. 8-9 and more).

Both models share x (positive shoreward, x = 0 the same point); the SPH model measures
z from the flume floor and gives eta above its datum (geometry.still_water_level), the
Boussinesq model uses the still-water level as datum. ``compare`` puts both on the
Boussinesq grid points inside the SPH domain and on the SPH output times, and returns one
dataset with:

- eta of both models at the requested times (paper: 28.0, 28.7, 29.4 s);
- each model's still level, the level its own water stands at rest: for the closed SPH
  flume the window mean of eta over the still-water surface (the fill settles, and a closed
  flume keeps its water: set-up and set-down integrate to zero), for the Boussinesq model
  its initial level. Levels, eta norms and run-up are taken from each model's own still
  water; the datum values stay beside them (``*_datum``);
- wave height H(x) of the phase-averaged wave (``pywrap.analysis.harmonics``; the per-period
  max - min beside it) and mean water level over the last ``n_periods`` periods;
- the breaking point (x of the largest H; for the Boussinesq model also the onset, the
  most seaward point its breaking flag marks);
- one shoreline for both models (``pywrap.analysis.shoreline``): run-up, R2 %, shoreline
  mean and swash range, with whether the SPH particles resolve the swash film;
- the phase lag of SPH behind the Boussinesq model at a few stations, by the peak of the
  correlation of the two eta series and by their first-harmonic phases;
- RMSE, bias (SPH - Boussinesq) and correlation of eta and H on the flat bed, on the
  slope seaward of breaking and in the surf/swash zone;
- the incident wave on the flat bed (first harmonics; separated from the reflected one);
- velocity profiles on the Boussinesq sigma levels: u_sigma of the Boussinesq model and
  the SPH particle velocities binned on the same levels, at a few stations;
- an uncertainty of each headline metric: the standard error of the mean of its values over
  each single period of the window (std / sqrt(n)). Breaking flows are chaotic: round-off
  alone (one thread or two) moves the SPH metrics by about that much.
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
from scipy.interpolate import CubicSpline

from .. import __version__
from ..errors import CaseError
from ..models.sph.config import KERNEL_SUPPORT
from ..models.sph.geometry import MOVING
from . import harmonics, matching, reflection
from . import shoreline as shore_mod
from .table import FILM_LAYERS, metrics_table

__all__ = ["FILM_LAYERS", "PAPER_TIMES", "SphGeometry", "compare", "metrics_table",
           "namelist_of", "paddle_reach", "sph_early_record", "sph_early_window",
           "still_water_depth"]

PAPER_TIMES = (28.0, 28.7, 29.4)
FLAT_GAUGES = (0.25, 0.5, 0.75)  # m: flat-bed gauges of the incident-wave check
REGIONS = ("flat", "slope", "surf")
MODELS = ("boussinesq", "sph")


def namelist_of(ds: xr.Dataset) -> dict:
    """The namelist a run saved in its global attributes, as nested dicts."""
    text = ds.attrs.get("namelist", "")
    if not text:
        raise CaseError("the dataset carries no namelist in its global attributes")
    return {g: dict(v) for g, v in f90nml.reads(text).items()}


def still_water_depth(geometry: dict) -> float:
    """The SPH still-water depth on the flat bed: the top of the fluid (geometry.fluid_z1,
    the highest block's) above the bed line, or eta's datum where the fill gives none."""
    top = geometry.get("fluid_z1")
    top = float(np.max(top)) if top is not None else float(geometry["still_water_level"])
    return top - float(geometry.get("bed_z", 0.0))


@dataclass(frozen=True)
class SphGeometry:
    """What the comparison needs of the SPH flume: eta's datum, still water and the bed z(x).

    still_water_level is eta's datum; depth the still-water depth on the flat bed, the water
    the fill's columns carry: the top of the fluid (geometry.fluid_z1: the box top of the
    lattice fills, the top particles' level of SPHysics' fill, where its hydrostatic pressure
    is zero) above the bed line."""

    still_water_level: float
    bed_z: float
    beach_x0: float
    beach_slope: float
    dx: float
    depth: float

    @classmethod
    def of(cls, sph: xr.Dataset) -> SphGeometry:
        return cls.of_namelist(namelist_of(sph))

    @classmethod
    def of_namelist(cls, nml: dict) -> SphGeometry:
        g, d = nml["geometry"], nml["domain"]
        return cls(float(g["still_water_level"]), float(g.get("bed_z", 0.0)),
                   float(g["beach_x0"]), float(g["beach_slope"]), float(d["dx"]),
                   still_water_depth(g))

    def bed(self, x: np.ndarray) -> np.ndarray:
        return self.bed_z + np.maximum(np.asarray(x) - self.beach_x0, 0.0) * self.beach_slope

    def depth_at(self, x: float) -> float:
        """Still-water depth at x (the flat-bed depth less the beach's rise)."""
        return self.depth - float(self.bed(np.asarray(x))) + self.bed_z

    @property
    def x_still_shore(self) -> float:
        """x where the still-water surface meets the beach."""
        if not self.beach_slope > 0:
            return math.inf
        return self.beach_x0 + self.depth / self.beach_slope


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
    if not geo.beach_slope > 0:
        return math.inf
    x_shore = geo.beach_x0 + 0.98 * geo.depth / geo.beach_slope
    return 2.0 * matching.travel_time(x_ref, x_shore, geo.depth_at, T, g)


def _sph_start(nml: dict, geo: SphGeometry, T: float, x_ref: float
               ) -> tuple[float, float, float]:
    """SPH paddle front at x_ref, its start-up ramp, and the return of the reflection."""
    sw = nml.get("wavemaker", {})
    g = float(nml.get("physics", {}).get("g", 9.81))
    arrive = matching.travel_time(float(sw.get("x", 0.0)), x_ref, lambda _x: geo.depth, T, g)
    return arrive, float(sw.get("ramp_time", 0.0)), _return_time(geo, T, x_ref, g)


def _early_window(bous: xr.Dataset, sph: xr.Dataset, geo: SphGeometry, T: float,
                  x_ref: float) -> tuple[float, float]:
    """Times at x_ref between the end of both start-ups (plus one period) and the return of
    the first wave reflected by the beach (linear group travel times; the SPH paddle starts
    at t = 0, the Boussinesq source at -clock_lead_s)."""
    arrive_s, ramp_s, back = _sph_start(namelist_of(sph), geo, T, x_ref)
    bw = namelist_of(bous).get("wavemaker", {})
    lead = float(bous.attrs.get(matching.CLOCK_ATTR, 0.0))
    arrive_b = -lead + matching.travel_time(float(bw.get("x_source", x_ref)), x_ref,
                                            lambda _x: geo.depth, T)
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
    H, phi = harmonics.fit_wave(t[m], sph.eta.interp(x_eta=x_ref).values[m], T)
    return float(t[m][0]), float(t[m][-1]), H, phi


def _fits(t: np.ndarray, series: Sequence[np.ndarray], T: float) -> np.ndarray:
    """(H, phi) of each series over t, shape (len(series), 2)."""
    return np.array([harmonics.fit_wave(t, e, T) for e in series]).reshape(-1, 2)


@dataclass
class _Common:
    """Both models on the common grid: the Boussinesq points inside the SPH tank (x) and
    the SPH output times inside the Boussinesq run (t_all). eta_b, eta_s are above each
    model's datum, NaN where the water is thinner than the shoreline's threshold depth;
    still holds each model's still level above its datum."""

    geo: SphGeometry
    T: float
    x: np.ndarray
    inside: np.ndarray  # bool over bous.x: the points of x
    t_all: np.ndarray
    eta_b: np.ndarray  # (t_all, x)
    eta_s: np.ndarray  # (t_all, x)
    win: np.ndarray  # bool over t_all: the last n_win whole periods
    n_win: int
    still: np.ndarray  # (model,): still level above the datum
    bed_b: np.ndarray  # bed elevation above still water, Boussinesq (x)
    bed_s: np.ndarray  # the same, SPH (x)

    @property
    def tw(self) -> np.ndarray:
        return self.t_all[self.win]

    def eta(self, model: int, relative: bool = True) -> np.ndarray:
        """eta of a model over t_all, from its still level (relative) or from its datum."""
        e = self.eta_b if model == 0 else self.eta_s
        return e - self.still[model] if relative else e

    def periods(self) -> list[np.ndarray]:
        """The window's single periods, as masks over t_all."""
        tw = self.tw
        return [self.win & (self.t_all >= tw[0] + k * self.T - 1e-9)
                & (self.t_all < tw[0] + (k + 1) * self.T - 1e-9) for k in range(self.n_win)]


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
    return float(sph.x.values[below].max()) + KERNEL_SUPPORT * float(nml["domain"]["h"])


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
                   x: np.ndarray, inside: np.ndarray, t_all: np.ndarray, n_periods: int,
                   delta: float) -> _Common:
    """Both eta on the common grid (wet where the water is at least delta deep), the window
    of the last n_periods whole periods and the still levels."""
    j = np.flatnonzero(inside)
    eta_b = bous.eta.isel(x=j)
    wet_b = bous.wet.isel(x=j)
    bed_b = -bous.depth.isel(x=j).values
    eta_b_t = np.where(_in_time(wet_b.astype(float), t_all) > 0.5,
                       _in_time(eta_b, t_all, "cubic"), np.nan)
    bed_s = geo.bed(x) - geo.still_water_level
    eta_s_t = sph.eta.sel(time=t_all).interp(x_eta=x).values
    with np.errstate(invalid="ignore"):
        eta_b_t = np.where(eta_b_t - bed_b >= delta, eta_b_t, np.nan)
        eta_s_t = np.where(eta_s_t - bed_s >= delta, eta_s_t, np.nan)
    n_avail = int((t_all[-1] - t_all[0] + 1e-9) // T)
    if n_avail < 1:
        raise CaseError(f"the runs share {t_all[-1] - t_all[0]:g} s of output; the comparison "
                        f"needs at least one wave period ({T:g} s): allowed --t-end > {T:g} s")
    n_win = min(n_periods, n_avail)
    start = t_all[t_all <= t_all[-1] - n_win * T + 1e-9][-1]  # whole periods in the window
    win = t_all >= start - 1e-9
    still = np.array([_still_level_initial(bous, j, delta),
                      _still_level_closed(eta_s_t[win], x, bed_s, geo)])
    return _Common(geo, T, x, inside, t_all, eta_b_t, eta_s_t, win, n_win, still, bed_b, bed_s)


def _still_level_initial(bous: xr.Dataset, j: np.ndarray, delta: float) -> float:
    """The Boussinesq still level: its initial level over the wet part of the common grid
    (it starts from rest, and its sponge and open source region exchange water with the rest
    of its domain, so its later volume is not its own still water)."""
    eta0 = bous.eta.isel(time=0, x=j).values
    wet = (bous.wet.isel(time=0, x=j).values > 0) & (eta0 + bous.depth.isel(x=j).values >= delta)
    return float(np.mean(eta0[wet])) if wet.any() else math.nan


def _still_level_closed(eta: np.ndarray, x: np.ndarray, bed: np.ndarray, geo: SphGeometry
                        ) -> float:
    """The still level of a closed flume: the mean of eta over the still-water surface (x up
    to the still shoreline; a point dry there counts as water to the bed), over whole
    periods. Its water is conserved, so this is the level it settles to at rest, whatever
    its fill did in the first steps; set-up and set-down integrate to zero over the flume."""
    under = x < geo.x_still_shore
    if not under.any():
        return math.nan
    e = np.where(np.isfinite(eta[:, under]), eta[:, under], bed[under])
    return float(np.mean(e))


def _long_wave_time(x0: float, x1: float, depth_at, g: float, n: int = 400) -> float:
    """Time for the fastest linear wave, sqrt(g h), from x0 to x1 (the front of a wave
    train; h floored at 1 mm)."""
    xs = np.linspace(x0, x1, n + 1)
    xm = 0.5 * (xs[1:] + xs[:-1])
    h = np.maximum([depth_at(float(v)) for v in xm], 1e-3)
    return float(np.sum(np.abs(np.diff(xs)) / np.sqrt(g * h)))


@dataclass
class _Shorelines:
    """Both models' shorelines on the common times, their still elevations (mean before the
    first wave reaches the still shoreline) and the swash film the SPH must resolve."""

    series: list[shore_mod.Shoreline]  # (boussinesq, sph), elevation above each datum
    still: np.ndarray  # (model,)
    film: float  # m: the Boussinesq water depth at the still shoreline, largest over the window
    needed: float  # m: the film the SPH resolves, FILM_LAYERS particle spacings
    delta: float

    @property
    def resolved(self) -> bool:
        return bool(self.film >= self.needed)

    def rise(self, model: int) -> np.ndarray:
        """Shoreline elevation above the model's own still shoreline."""
        return self.series[model].elevation - self.still[model]


def _shorelines(bous: xr.Dataset, sph: xr.Dataset, c: _Common, delta: float) -> _Shorelines:
    """The one shoreline definition in both models, sampled at the common times."""
    geo, x, t = c.geo, c.x, c.t_all
    wet_b = np.isfinite(c.eta_b)
    depth_b = np.where(wet_b, c.eta_b - c.bed_b, 0.0)
    cos_b = 1.0 / np.sqrt(1.0 + np.gradient(c.bed_b, x) ** 2)
    bous_line = shore_mod.boussinesq_shoreline(t, x, -c.bed_b, np.where(wet_b, c.eta_b, c.bed_b),
                                               wet_b, geo.beach_x0, delta)
    it = [int(np.argmin(np.abs(sph.time.values - v))) for v in t]
    fluid = sph.kind.values[it] == 0
    xp = [sph.x.values[k][f] for k, f in zip(it, fluid, strict=True)]
    sph_line = shore_mod.sph_shoreline(
        t, xp, lambda v: geo.bed(v) - geo.still_water_level, geo.dx, geo.beach_x0,
        float(sph.x_eta.max()), 1.0 / math.sqrt(1.0 + geo.beach_slope**2), delta)
    # the still elevations: over the second half of the time before the first wave reaches
    # the still shoreline (the first half lets a fill settle: the SPHysics fill's water
    # rises by a few mm in its first 0.2 s); the first output when there is no such time
    g = float(namelist_of(sph).get("physics", {}).get("g", 9.81))
    x_shore = min(geo.x_still_shore, float(x[-1]))
    x_paddle = float(namelist_of(sph).get("wavemaker", {}).get("x", x[0]))
    bw = namelist_of(bous).get("wavemaker", {})
    lead = float(bous.attrs.get(matching.CLOCK_ATTR, 0.0))
    front = [-lead + _long_wave_time(float(bw.get("x_source", x[0])), x_shore,
                                     geo.depth_at, g),
             _long_wave_time(x_paddle, x_shore, geo.depth_at, g)]
    still = np.array([_still_shoreline(t, line.elevation, f)
                      for line, f in zip((bous_line, sph_line), front, strict=True)])
    film = math.nan
    if x[0] < geo.x_still_shore < x[-1]:  # the depth there, linear between the grid points
        film = float(np.max([np.interp(geo.x_still_shore, x, d * cos_b) for d in depth_b[c.win]]))
    return _Shorelines([bous_line, sph_line], still, film, FILM_LAYERS * geo.dx, delta)


def _still_shoreline(t: np.ndarray, z: np.ndarray, t_front: float) -> float:
    """Mean shoreline elevation over t in [t_front / 2, t_front), else the first output's."""
    before = (t < t_front) & (t >= 0.5 * t_front)
    z_before = z[before][np.isfinite(z[before])]
    return float(np.mean(z_before)) if z_before.size else float(z[0])


def _shifted(t: np.ndarray, e: np.ndarray, t_eval: np.ndarray) -> np.ndarray:
    """Columns of e (t, point) read at t_eval: a cubic spline where a column is complete,
    linear between its finite samples otherwise (NaN outside the record)."""
    out = np.full((t_eval.size, e.shape[1]), np.nan)
    inside = (t_eval >= t[0] - 1e-9) & (t_eval <= t[-1] + 1e-9)
    full = np.all(np.isfinite(e), axis=0)
    if full.any():
        out[np.ix_(inside, full)] = CubicSpline(t, e[:, full], axis=0)(t_eval[inside])
    for j in np.flatnonzero(~full):
        ok = np.isfinite(e[:, j])
        if ok.sum() >= 2:
            out[inside, j] = np.interp(t_eval[inside], t[ok], e[ok, j], left=np.nan,
                                       right=np.nan)
    return out


@dataclass(frozen=True)
class _Setup:
    """What every window's metrics share: stations, flat-bed gauges, regions."""

    stations: np.ndarray
    js: list[int]  # station indices on x
    jf: list[int]  # flat-bed gauge indices on x
    masks: dict[str, np.ndarray]  # region masks over x
    x_break: float
    depth_flat: float  # still-water depth at the flat-bed gauges
    separate: bool  # the flat-bed gauges separate incident and reflected waves


def region_split(onset: float, x_largest: np.ndarray) -> float:
    """x where the slope region ends and the surf region starts: the Boussinesq model's
    breaking onset, or, where its criterion never fires, the x of its largest H (the SPH's
    only when the Boussinesq model has none). The deterministic model sets it, so that two
    runs of one case share their regions: on a beach that reflects, the SPH's largest H is
    the top of one partial-standing-wave antinode among several of nearly equal height
    (plane_beach@comparison: 2.93 m on one thread, 2.28 m on two), and on the paper case
    the SPH wave loses height from the paddle on, so its largest H is at the beach's toe."""
    for v in (onset, *x_largest):
        if math.isfinite(v):
            return float(v)
    return math.inf


def _regions(c: _Common, x_break: float) -> dict[str, np.ndarray]:
    x = c.x
    return {"flat": x < c.geo.beach_x0,
            "slope": (x >= c.geo.beach_x0) & (x < x_break),
            "surf": x >= x_break}


def _heights(c: _Common, mask: np.ndarray) -> np.ndarray:
    """H(x) of the phase-averaged wave of each model over the times of mask: (model, x)."""
    t = c.t_all[mask]
    return np.stack([harmonics.harmonic_heights(t, c.eta(m)[mask], c.T) for m in (0, 1)])


def _x_of_largest(c: _Common, h: np.ndarray) -> np.ndarray:
    """x of the largest H on the beach, per model (NaN where no H there)."""
    beach = c.x >= c.geo.beach_x0
    out = np.full(2, math.nan)
    for m in (0, 1):
        hb = h[m][beach]
        if np.isfinite(hb).any():
            out[m] = float(c.x[beach][int(np.nanargmax(hb))])
    return out


def _window_metrics(c: _Common, mask: np.ndarray, s: _Setup, shores: _Shorelines
                    ) -> dict[str, np.ndarray]:
    """Every metric over the output times of mask (the window, or one period of it)."""
    t = c.t_all[mask]
    T = c.T
    out: dict[str, np.ndarray] = {}
    h = _heights(c, mask)
    out["wave_height"] = h
    out["x_breaking"] = _x_of_largest(c, h)
    with warnings.catch_warnings():  # points never wet in the window stay NaN
        warnings.simplefilter("ignore", RuntimeWarning)
        mwl = np.stack([np.nanmean(c.eta(m)[mask], axis=0) for m in (0, 1)])
        out["mean_water_level"] = mwl
        out["mean_level_region"] = np.array([[np.nanmean(mwl[m][s.masks[r]])
                                              if s.masks[r].any() else math.nan
                                              for r in REGIONS] for m in (0, 1)])
    # lags at the stations, both estimators
    lag_c, lag_h = [], []
    for j in s.js:
        a, b = c.eta_b[:, j], c.eta_s[:, j]
        lag_c.append(harmonics.correlation_lag(c.t_all, a, b, 0.5 * T, (t[0], t[-1]))[0])
        lag_h.append(harmonics.harmonic_lag(t, a[mask], b[mask], T))
    out["phase_lag"] = np.asarray(lag_c)
    out["phase_lag_harmonic"] = np.asarray(lag_h)
    # norms per region: eta from each model's still level, eta from the datum, eta with
    # SPH shifted back by the median station lag, and H
    lag_all = float(np.nanmedian(lag_c)) if np.isfinite(lag_c).any() else 0.0
    aligned = _shifted(c.t_all, c.eta(1), t + lag_all)
    norms = np.full((len(REGIONS), 4, 3), np.nan)
    for r, name in enumerate(REGIONS):
        m = s.masks[name]
        if m.any():
            norms[r, 0] = _norms(c.eta(0)[mask][:, m].ravel(), c.eta(1)[mask][:, m].ravel())
            norms[r, 1] = _norms(c.eta(0, False)[mask][:, m].ravel(),
                                 c.eta(1, False)[mask][:, m].ravel())
            norms[r, 2] = _norms(c.eta(0)[mask][:, m].ravel(), aligned[:, m].ravel())
            norms[r, 3] = _norms(h[0][m], h[1][m])
    out["norms"] = norms
    # the incident wave at the flat-bed gauges
    fits = np.stack([_fits(t, [c.eta(m)[mask][:, j] for j in s.jf], T) for m in (0, 1)])
    out["incident_height"] = fits[:, :, 0]
    out["incident_phase_lag"] = np.asarray(
        [harmonics.wrap_lag((fs - fb) / (2 * math.pi) * T, T)
         for fb, fs in zip(fits[0, :, 1], fits[1, :, 1], strict=True)])
    if s.separate:
        sep = [reflection.separate(c.x[s.jf], t, c.eta(m)[mask][:, s.jf].T, T, s.depth_flat)
               for m in (0, 1)]
        x_ref = float(c.x[s.jf[0]])
        out["incident_height_separated"] = np.array([v.incident_height for v in sep])
        out["reflected_height"] = np.array([v.reflected_height for v in sep])
        out["reflection_coefficient"] = np.array([v.reflection_coefficient for v in sep])
        out["incident_phase_lag_separated"] = np.array(harmonics.wrap_lag(
            (sep[1].incident_phase(x_ref) - sep[0].incident_phase(x_ref)) / (2 * math.pi) * T,
            T))
    # the shoreline
    stats = [shore_mod.runup_statistics(shores.rise(m)[mask]) for m in (0, 1)]
    out["runup"] = np.array([v.runup for v in stats])
    out["runup_2pct"] = np.array([v.r2 for v in stats])
    out["shoreline_mean"] = np.array([v.mean for v in stats])
    out["swash_range"] = np.array([v.swash_range for v in stats])
    return out


UNCERTAIN = ("x_breaking", "mean_level_region", "phase_lag", "phase_lag_harmonic", "norms",
             "incident_height", "incident_phase_lag", "incident_height_separated",
             "reflection_coefficient", "incident_phase_lag_separated", "runup", "runup_2pct",
             "shoreline_mean", "swash_range")


def _uncertainty(c: _Common, s: _Setup, shores: _Shorelines) -> dict[str, np.ndarray]:
    """Standard error of each headline metric: the spread of its one-period values over the
    window's periods, std / sqrt(n) (NaN with fewer than two periods)."""
    per = [_window_metrics(c, m, s, shores) for m in c.periods()]
    out = {}
    for name in UNCERTAIN:
        if name not in per[0]:
            continue
        v = np.stack([p[name] for p in per])
        if v.shape[0] < 2:
            out[name] = np.full(v.shape[1:], math.nan)
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            out[name] = np.nanstd(v, axis=0, ddof=1) / np.sqrt(
                np.maximum(np.sum(np.isfinite(v), axis=0), 1))
    return out


def _setup(c: _Common, stations: Sequence[float], flat_gauges: Sequence[float],
           x_break: float) -> _Setup:
    x = c.x
    st = np.asarray(stations, dtype=float)
    js = [int(np.argmin(np.abs(x - v))) for v in st]
    xf = [v for v in flat_gauges if x[0] <= v < c.geo.beach_x0]
    jf = [int(np.argmin(np.abs(x - v))) for v in xf]
    depth = c.geo.depth_at(float(x[jf[0]])) if jf else c.geo.depth
    separate = len(jf) >= 2  # incident and reflected waves (Mansard & Funke 1980)
    if separate:
        try:
            for m in (0, 1):
                reflection.separate(x[jf], c.tw, c.eta(m)[c.win][:, jf].T, c.T, depth)
        except CaseError as err:  # gauges that cannot separate: the other metrics stand
            warnings.warn(f"no incident/reflected separation: {err}", stacklevel=3)
            separate = False
    return _Setup(st, js, jf, _regions(c, x_break), x_break, depth, separate)


def _early(bous: xr.Dataset, sph: xr.Dataset, c: _Common, match: matching.Match | None
           ) -> tuple[int, float, float, bool, np.ndarray]:
    """The incident wave at x_ref over the early record (before the beach's reflection
    returns): (j_ref, t0, t1, whether it holds a period, (model, (H, phi)))."""
    x_ref = match.x_ref if match is not None else matching.X_REF
    j_ref = int(np.argmin(np.abs(c.x - x_ref)))
    e0, e1 = _early_window(bous, sph, c.geo, c.T, float(c.x[j_ref]))
    early = (c.t_all >= e0) & (c.t_all <= e1)
    dt_out = float(np.median(np.diff(c.t_all)))
    ok = bool(early.sum() * dt_out >= c.T - 1e-9)
    fe = (_fits(c.t_all[early], [c.eta(m)[early, j_ref] for m in (0, 1)], c.T) if ok
          else np.full((2, 2), np.nan))
    return j_ref, e0, e1, ok, fe


def _var(dims, values, units: str, long_name: str, **attrs) -> tuple:
    return (dims, values, {"units": units, "long_name": long_name, **attrs})


def _with_uncertainty(out: dict, name: str, dims, values, unc: dict, key: str | None,
                      units: str, long_name: str, index=None, **attrs) -> None:
    """A metric and, where the one-period values give one, its standard error."""
    out[name] = _var(dims, values, units, long_name, **attrs)
    key = key or name
    if key in unc:
        u = unc[key] if index is None else unc[key][index]
        out[name + "_uncertainty"] = _var(
            dims, u, units, f"standard error of {name}: spread of its values over each "
            "single period of the window, std / sqrt(n)")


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
            match: matching.Match | None = None,
            shoreline_depth: float = shore_mod.DELTA) -> xr.Dataset:
    """The intercomparison dataset of a Boussinesq and an SPH run of the same case.

    match: how run-both matched the incident waves (recorded in the attributes);
    shoreline_depth: the water depth normal to the bed (m) that makes a point wet, for the
    shoreline and for every wet mask of both models.
    """
    if not (shoreline_depth > 0 and math.isfinite(shoreline_depth)):
        raise CaseError(f"shoreline_depth = {shoreline_depth!r} m; allowed range (0, inf) m")
    geo = SphGeometry.of(sph)
    T = _period(bous, sph, period)
    x, inside, t_all = _common_grid(bous, sph)
    t_pick, note = _pick_times(times, t_all)
    c = _common_fields(bous, sph, geo, T, x, inside, t_all, n_periods, shoreline_depth)
    xbreak = _x_of_largest(c, _heights(c, c.win))
    flag = bous.breaking.isel(x=np.flatnonzero(inside)).sel(
        time=slice(c.tw[0] - 1e-9, c.tw[-1] + 1e-9)).max("time").values
    onset_b = float(x[np.flatnonzero(flag > 0)[0]]) if np.any(flag > 0) else math.nan
    x_break = region_split(onset_b, xbreak)
    s = _setup(c, stations, flat_gauges, x_break)
    shores = _shorelines(bous, sph, c, shoreline_depth)
    w = _window_metrics(c, c.win, s, shores)
    unc = _uncertainty(c, s, shores)
    h_range = np.stack([harmonics.range_height(c.tw, c.eta(m)[c.win], T) for m in (0, 1)])
    j_ref, e0, e1, early_ok, fe = _early(bous, sph, c, match)
    sigma, u_b, u_s = _velocity_profiles(bous, sph, c, s.stations, t_pick)
    i_pick = [int(np.argmin(np.abs(t_all - t))) for t in t_pick]
    still_txt = "above the model's own still level (still_level)"
    rel = "relative to each model's own still level"
    v: dict[str, tuple] = {
        "eta": _var(("model", "time_compare", "x"),
                    np.stack([c.eta(m)[i_pick] for m in (0, 1)]), "m",
                    f"free-surface elevation {still_txt} at the compared times"),
        "eta_datum": _var(("model", "time_compare", "x"),
                          np.stack([c.eta(m, False)[i_pick] for m in (0, 1)]), "m",
                          "free-surface elevation above the model's datum at the compared "
                          "times"),
        "still_level": _var("model", c.still, "m", "still level of the model's own water "
                            "above its datum: SPH (closed flume) the window mean of eta over "
                            "the still-water surface, Boussinesq its initial level"),
        "wave_height": _var(("model", "x"), w["wave_height"], "m", "regular-wave height H(x): "
                            "crest to trough of the phase-averaged wave, from the harmonics "
                            "that stand above the record's noise over the window"),
        "wave_height_range": _var(("model", "x"), h_range, "m", "mean over the window's "
                                  "periods of max - min in each period (raised by noise)"),
        "mean_water_level": _var(("model", "x"), w["mean_water_level"], "m",
                                 f"mean water level (set-down < 0, set-up > 0) {still_txt} "
                                 "over the window (wet times only)"),
        "mean_water_level_datum": _var(("model", "x"), w["mean_water_level"]
                                       + c.still[:, None], "m", "mean water level above the "
                                       "model's datum over the window (wet times only)"),
        "bed_elevation": _var("x", geo.bed(x) - geo.bed_z - geo.depth, "m",
                              "bed elevation above still water (minus the SPH still-water "
                              "depth)"),
        "x_breaking_onset": _var((), onset_b, "m", "Boussinesq breaking onset: most seaward "
                                 "point flagged breaking in the window (NaN: never flagged)"),
        "shoreline_elevation": _var(("model", "time_shore"),
                                    np.stack([shores.rise(m) for m in (0, 1)]), "m",
                                    "shoreline elevation above the model's still shoreline: "
                                    "bed elevation where the water depth normal to the bed "
                                    "falls below shoreline_depth"),
        "shoreline_x": _var(("model", "time_shore"), np.stack([ln.x for ln in shores.series]),
                            "m", "x of the shoreline"),
        "shoreline_still": _var("model", shores.still, "m", "shoreline elevation above the "
                                "datum before the first wave reaches the still shoreline"),
        "runup_datum": _var("model", [float(np.nanmax(ln.elevation[c.win]))
                                      for ln in shores.series], "m", "highest shoreline "
                            "elevation above the model's datum over the window"),
        "swash_film_thickness": _var((), shores.film, "m", "largest Boussinesq water depth "
                                     "normal to the bed at the still shoreline over the "
                                     "window: the swash film the SPH particles must hold"),
        "sph_film_resolved": _var((), np.int8(shores.resolved), "1",
                                  f"whether the swash film is at least {FILM_LAYERS:g} SPH "
                                  "particle spacings thick (else the SPH run-up is not "
                                  "resolved)", flag_values=np.array([0, 1], np.int8),
                                  flag_meanings="not_resolved resolved"),
        "eta_rmse_datum": _var("region", w["norms"][:, 1, 0], "m", "RMS difference of eta "
                               "(SPH - Boussinesq) over the window, both from their datum"),
        "eta_bias_datum": _var("region", w["norms"][:, 1, 1], "m", "mean difference of eta "
                               "(SPH - Boussinesq) over the window, both from their datum"),
        "early_height": _var("model", fe[:, 0], "m", "incident height at the reference gauge "
                             "over the early record (first harmonic)"),
        "early_phase": _var("model", fe[:, 1], "rad", "incident phase phi at the reference "
                            "gauge over the early record, eta = H/2 cos(omega t - phi)"),
        "u_sigma": _var(("model", "time_compare", "station", "sigma"), np.stack([u_b, u_s]),
                        "m s-1", "horizontal velocity on sigma levels: Boussinesq vertical "
                        "structure; SPH particles binned on the same levels",
                        standard_name="sea_water_x_velocity"),
    }
    v["eta"][2]["standard_name"] = "sea_surface_height_above_mean_sea_level"
    add = lambda *a, **k: _with_uncertainty(v, *a, **k)  # noqa: E731
    add("x_breaking", "model", w["x_breaking"], unc, None, "m", "breaking point: x of the "
        "largest H on the beach")
    add("mean_level_region", ("model", "region"), w["mean_level_region"], unc, None, "m",
        f"mean of mean_water_level over the region ({rel})")
    for name, long in (("runup", "run-up: highest shoreline elevation"),
                       ("runup_2pct", "run-up exceeded by 2 % of the swash maxima"),
                       ("shoreline_mean", "mean shoreline elevation"),
                       ("swash_range", "range (max - min) of the shoreline elevation")):
        add(name, "model", w[name], unc, None, "m", f"{long} over the window, above the "
            "model's still shoreline")
    add("phase_lag", "station", w["phase_lag"], unc, None, "s", "time by which SPH eta lags "
        "Boussinesq eta: peak of their correlation over the window (within half a period)")
    add("phase_lag_harmonic", "station", w["phase_lag_harmonic"], unc, None, "s", "time by "
        "which SPH eta lags Boussinesq eta: difference of their first-harmonic phases over "
        "the window")
    for q, (qname, qlong) in ((0, ("eta", f"eta ({rel})")), (2, ("eta", "eta after shifting "
                              "SPH back by the median station lag (shape apart from phase)")),
                              (3, ("height", "H(x)"))):
        suffix = "_aligned" if q == 2 else ""
        for k, (norm, unit, what) in enumerate((("rmse", "m", "RMS difference"),
                                                ("bias", "m", "mean difference"),
                                                ("correlation", "1", "correlation"))):
            if q == 2 and norm == "bias":
                continue
            add(f"{qname}_{norm}{suffix}", "region", w["norms"][:, q, k], unc, "norms", unit,
                f"{what} of {qlong} (SPH - Boussinesq) over the window", index=(slice(None),
                                                                              q, k))
    add("incident_height", ("model", "x_flat"), w["incident_height"], unc, None, "m",
        "height of the first harmonic of eta at the flat-bed gauges over the window")
    add("incident_phase_lag", "x_flat", w["incident_phase_lag"], unc, None, "s", "time by "
        "which the SPH first harmonic lags the Boussinesq one at the flat-bed gauges over "
        "the window")
    if s.separate:
        where = "at the flat-bed gauges over the window (Mansard & Funke 1980)"
        add("incident_height_separated", "model", w["incident_height_separated"], unc, None,
            "m", "height of the incident wave separated from the reflected one " + where)
        v["reflected_height"] = _var("model", w["reflected_height"], "m", "height of the "
                                     "reflected wave " + where)
        add("reflection_coefficient", "model", w["reflection_coefficient"], unc, None, "1",
            "reflected over incident height " + where)
        add("incident_phase_lag_separated", (), w["incident_phase_lag_separated"], unc, None,
            "s", "time by which the SPH incident wave lags the Boussinesq one at the first "
            "flat-bed gauge " + where)
    jf = s.jf
    return xr.Dataset(
        {k: xr.Variable(*val) for k, val in v.items()},
        coords={
            "model": ("model", list(MODELS)),
            "x": ("x", x, {"units": "m", "long_name": "x, shoreward; 0 is the same point in "
                           "both models", "axis": "X"}),
            "time_compare": ("time_compare", t_pick, {"units": "s", "long_name":
                             "compared times"}),
            "time_shore": ("time_shore", t_all, {"units": "s", "standard_name": "time",
                                                 "long_name": "output times of both models"}),
            "station": ("station", s.stations, {"units": "m", "long_name": "x of the stations"}),
            "x_flat": ("x_flat", x[jf] if jf else np.zeros(0), {"units": "m", "long_name":
                       "x of the flat-bed gauges of the incident-wave check"}),
            "sigma": ("sigma", sigma, {"units": "1", "long_name": "sigma level, -1 bed, 0 "
                                       "surface", "positive": "up"}),
            "region": ("region", list(REGIONS), {"long_name": "flat bed; slope seaward of "
                                                  "x_break_for_regions; surf and swash zone "
                                                  "shoreward of it"}),
        },
        attrs={
            "title": "pywrap intercomparison: SPH vs Boussinesq",
            "Conventions": "CF-1.8",
            "pywrap_version": __version__,
            "date_created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
            "wave_period": T,
            "window": f"{c.tw[0]:g} to {c.tw[-1]:g} s ({c.n_win} periods)",
            "n_periods": c.n_win,
            "x_break_for_regions": x_break,
            "shoreline_depth": shoreline_depth,
            "sph_film_needed": shores.needed,
            "note": note,
            "reference_gauge_x": float(x[j_ref]),
            "early_window": (f"{max(e0, float(t_all[0])):g} to {min(e1, float(t_all[-1])):g} s"
                             if early_ok else "shorter than a period"),
            "clock_lead_boussinesq_s": float(bous.attrs.get(matching.CLOCK_ATTR, 0.0)),
            **({"match_method": "none"} if match is None else match.to_attrs()),
        },
    )
