"""One shoreline for both models: the most shoreward point of the water body where the water
depth normal to the bed still exceeds a threshold delta, and the run-up statistics of its
elevation.

- The water body is followed shoreward from a point that is always wet (the beach toe): the
  shoreline is the first crossing of depth = delta past it, linear between grid points, so
  water left on the beach further up (a lone droplet, a puddle) does not count.
- Boussinesq: the depth is h + eta at wet points (0 at dry ones) on its grid. Between the
  last point deep enough and the next, where the film ends inside a cell, the water surface
  of the last point is carried shoreward level until it stands delta above the bed (a thin
  swash film is level to first order): the shoreline of still water is then exact on any
  grid, where interpolating the depth would be wrong by up to a cell.
- SPH: the depth is the water the fluid particles carry, each particle dx^2 of area (the
  fills give every particle the mass rho0 dx^2), spread along x by a tent of half-width dx:
  a row of particles at spacing dx reads dx, the row's last particle dx, and the reading falls
  to 0 one spacing past it; the crossing is read on a grid of dx / 4 (within dx / 4 of
  the tents' own). A film thinner than one particle is either a particle or none: the SPH
  shoreline moves in steps of about dx along the bed.
- Normal depth = vertical depth times cos(beta) on a bed of slope tan(beta).
- The shoreline's elevation is the bed's elevation there, above still water, sampled at the
  same output times in both models. Run-up R is its maximum, R2% the level exceeded by 2 %
  of the swash maxima (one per swash event: the highest value between two successive
  up-crossings of the series' mean, as Stockdon et al. 2006 and Mase 1989 count them; the
  part before the first and after the last up-crossing is no whole event), the swash range
  its max - min and the shoreline mean its mean, each over the window.
- R2 % of an irregular swash is a statistic of its maxima only when 2 % of them is at least
  one event: R2_MIN_EVENTS = 50. With fewer, np.quantile(maxima, 0.98) lies between the two
  highest maxima and only the highest exceeds it (more than 2 % of them): a figure about
  the highest event, not the 2 % exceedance.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

DELTA = 1.0e-3  # m: default threshold depth, the Boussinesq model's default h_dry
R2_MIN_EVENTS = 50  # swash maxima an R2 % needs: 2 % of them at least one event


def crossing(x: np.ndarray, depth: np.ndarray, delta: float, x_start: float) -> float:
    """x where depth (on ascending x) first falls below delta shoreward of x_start; x_start
    itself when the water there is already thinner; the last x when it never falls."""
    x = np.asarray(x, dtype=float)
    depth = np.nan_to_num(np.asarray(depth, dtype=float), nan=0.0)
    j0 = int(np.searchsorted(x, x_start))
    if j0 >= x.size:
        return math.nan
    dry = np.flatnonzero(depth[j0:] < delta)
    if dry.size == 0:
        return float(x[-1])
    j = j0 + int(dry[0])
    if j == j0:
        return float(x[j0])
    d0, d1 = depth[j - 1], depth[j]
    return float(x[j - 1] + (x[j] - x[j - 1]) * (d0 - delta) / (d0 - d1))


def surface_crossing(x: np.ndarray, eta: np.ndarray, bed: np.ndarray, depth: np.ndarray,
                     delta: float, x_start: float, cos_b: np.ndarray) -> float:
    """Shoreline of a grid model: the first point shoreward of x_start whose normal depth is
    below delta; inside the cell before it, where the level water surface of the cell's
    seaward point stands delta / cos(beta) above the (linear) bed."""
    x = np.asarray(x, dtype=float)
    j0 = int(np.searchsorted(x, x_start))
    if j0 >= x.size:
        return math.nan
    dry = np.flatnonzero(np.nan_to_num(depth[j0:], nan=0.0) < delta)
    if dry.size == 0:
        return float(x[-1])
    j = j0 + int(dry[0])
    if j == j0:
        return float(x[j0])
    level = eta[j - 1] - delta / cos_b[j - 1]
    b0, b1 = bed[j - 1], bed[j]
    f = (level - b0) / (b1 - b0) if b1 > b0 else 1.0
    return float(x[j - 1] + (x[j] - x[j - 1]) * min(max(f, 0.0), 1.0))


def particle_depth(xp: np.ndarray, dx: float, xg: np.ndarray) -> np.ndarray:
    """Vertical water depth on xg carried by particles at xp (dx^2 of area each), spread by
    a tent of half-width dx: the depth of n particles per dx of x is n dx. Sums over the
    particles on either side of each point by prefix sums of the sorted positions."""
    xg = np.asarray(xg, dtype=float)
    xp = np.sort(np.asarray(xp, dtype=float))
    csum = np.concatenate([[0.0], np.cumsum(xp)])
    lo, mid, hi = (np.searchsorted(xp, xg - dx), np.searchsorted(xp, xg),
                   np.searchsorted(xp, xg + dx))
    n_left, n_right = mid - lo, hi - mid
    left = n_left * xg - (csum[mid] - csum[lo])  # sum of (g - x_j) over g - dx < x_j < g
    right = (csum[hi] - csum[mid]) - n_right * xg  # sum of (x_j - g) over g <= x_j < g + dx
    return np.maximum(dx * (n_left + n_right) - (left + right), 0.0)


@dataclass(frozen=True)
class Shoreline:
    """A shoreline series: x and bed elevation above still water at times t."""

    t: np.ndarray
    x: np.ndarray
    elevation: np.ndarray


def boussinesq_shoreline(t: np.ndarray, x: np.ndarray, h: np.ndarray, eta: np.ndarray,
                         wet: np.ndarray, x_start: float, delta: float = DELTA) -> Shoreline:
    """The shoreline of Boussinesq snapshots eta (time, x) over still-water depth h(x) (bed
    elevation -h), wet (time, x) the model's wet mask."""
    bed = -np.asarray(h, dtype=float)
    cos_b = 1.0 / np.sqrt(1.0 + np.gradient(bed, x) ** 2)
    xs = np.array([surface_crossing(x, e, bed, np.where(w > 0, (e - bed) * cos_b, 0.0), delta,
                                    x_start, cos_b) for e, w in zip(eta, wet, strict=True)])
    return Shoreline(np.asarray(t), xs, np.interp(xs, x, bed))


def sph_shoreline(t: np.ndarray, particles_x: list[np.ndarray], bed: Callable, dx: float,
                  x_start: float, x_end: float, cos_beta: float,
                  delta: float = DELTA) -> Shoreline:
    """The shoreline of SPH snapshots: the fluid particles' x at each time, the bed
    elevation above still water bed(x), read on a grid of dx / 4 from x_start to x_end."""
    xg = np.arange(x_start, x_end + 0.125 * dx, 0.25 * dx)
    xs = np.array([crossing(xg, particle_depth(xp, dx, xg) * cos_beta, delta, x_start)
                   for xp in particles_x])
    return Shoreline(np.asarray(t), xs, np.asarray(bed(xs), dtype=float))


@dataclass(frozen=True)
class Runup:
    """Run-up statistics of a shoreline elevation series over a window (m)."""

    runup: float  # maximum
    r2: float  # exceeded by 2 % of the swash maxima
    mean: float
    swash_range: float
    n_swash: int  # whole swash events (maxima between successive up-crossings of the mean)


def swash_events(z: np.ndarray) -> np.ndarray:
    """The maximum of each whole swash event: the largest value between two successive
    up-crossings of the series' mean (none when it crosses up fewer than twice)."""
    z = np.asarray(z, dtype=float)
    z = z[np.isfinite(z)]
    if z.size == 0:
        return z
    above = z > z.mean()
    up = np.flatnonzero(~above[:-1] & above[1:]) + 1
    return np.array([z[a:b].max() for a, b in zip(up[:-1], up[1:], strict=True)])


def swash_maxima(z: np.ndarray, events: np.ndarray | None = None) -> np.ndarray:
    """The swash events' maxima (events, when swash_events(z) is already at hand), or the
    series' maximum when it holds no whole event (one period of a regular swash, as the
    regular comparison's one-period values read it)."""
    peaks = swash_events(z) if events is None else events
    if peaks.size:
        return peaks
    z = np.asarray(z, dtype=float)
    z = z[np.isfinite(z)]
    return np.array([z.max()]) if z.size else z


def runup_statistics(z: np.ndarray) -> Runup:
    """R, R2%, mean, swash range and the number of whole swash events of a shoreline
    elevation series (NaN where empty). R2 % is the 0.98 quantile of swash_maxima,
    whatever their number: test n_swash against R2_MIN_EVENTS before taking it for an
    irregular swash's R2 %."""
    z = np.asarray(z, dtype=float)
    z = z[np.isfinite(z)]
    if z.size == 0:
        return Runup(math.nan, math.nan, math.nan, math.nan, 0)
    events = swash_events(z)
    peaks = swash_maxima(z, events)
    return Runup(float(z.max()), float(np.quantile(peaks, 0.98)), float(z.mean()),
                 float(z.max() - z.min()), int(events.size))
