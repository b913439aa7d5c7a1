"""Mass transport in a wave flume: the particles' drift over whole wave periods and two
theories of a closed flume of uniform depth (a = H / 2, k of the linear dispersion relation):

- inviscid: Stokes' drift u_s = a^2 omega k cosh 2k(z + d) / (2 sinh^2 kd) less the
  uniform return current Q / d that closes the mass balance, Q = a^2 omega / (2 tanh kd)
  (Stokes 1847; Dean & Dalrymple 1991, ch. 11);
- viscous, steady: Longuet-Higgins' (1953, part III) conduction solution for a closed
  channel, U = a^2 omega k / (4 sinh^2 kd) [2 cosh 2kd(mu - 1) + 3 + kd sinh 2kd
  (3 mu^2 - 4 mu + 1) + 3 (sinh 2kd / 2kd + 3/2)(mu^2 - 1)], mu the depth below the still
  surface over d, 5/4 a^2 omega k / sinh^2 kd forward at the bed.

Both carry no net transport. tools/sph_drift.py prints them beside an SPH run's drift.
"""

from __future__ import annotations

import math

import numpy as np

BINS = (0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.3)  # starting height above the bed over d


def stokes_transport(k: float, d: float, a: float, omega: float) -> float:
    """Q (m2/s): the depth integral of Stokes' drift, a^2 omega / (2 tanh kd)."""
    return 0.5 * a * a * omega / math.tanh(k * d)


def stokes_closed(mu: np.ndarray, k: float, d: float, a: float, omega: float) -> np.ndarray:
    """Inviscid Lagrangian drift (m/s) at mu * d below the still surface in a closed flume:
    Stokes' drift less the uniform return current Q / d."""
    us = a * a * omega * k * np.cosh(2.0 * k * d * (1.0 - np.asarray(mu))) \
        / (2.0 * math.sinh(k * d) ** 2)
    return us - stokes_transport(k, d, a, omega) / d


def longuet_higgins(mu: np.ndarray, k: float, d: float, a: float, omega: float) -> np.ndarray:
    """Longuet-Higgins' (1953) steady viscous mass-transport velocity (m/s) of a progressive
    wave in a closed channel, at mu * d below the still surface."""
    mu = np.asarray(mu, dtype=float)
    kd = k * d
    s2 = math.sinh(2.0 * kd)
    f = (2.0 * np.cosh(2.0 * kd * (mu - 1.0)) + 3.0 + kd * s2 * (3.0 * mu**2 - 4.0 * mu + 1.0)
         + 3.0 * (s2 / (2.0 * kd) + 1.5) * (mu**2 - 1.0))
    return a * a * omega * k / (4.0 * math.sinh(kd) ** 2) * f


def drift(x0: np.ndarray, z0: np.ndarray, x1: np.ndarray, area: np.ndarray, elapsed: float,
          bed: np.ndarray, depth: float, station: float, half: float
          ) -> tuple[np.ndarray, float]:
    """Mean drift (m/s) per bin of BINS of the particles starting within station +- half
    (start x0, z0 above a bed at `bed`, end x1) and their net transport per unit width
    (m2/s)."""
    sel = np.abs(x0 - station) <= half
    rel = (z0[sel] - bed[sel]) / depth
    vel = (x1[sel] - x0[sel]) / elapsed
    out = np.full(len(BINS) - 1, np.nan)
    for j, (lo, hi) in enumerate(zip(BINS[:-1], BINS[1:], strict=True)):
        b = (rel >= lo) & (rel < hi)
        if b.sum() >= 3:
            out[j] = vel[b].mean()
    return out, float(np.sum(vel * area[sel]) / (2.0 * half))
