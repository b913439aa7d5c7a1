"""The mass-transport theories and the particle drift of pywrap.analysis.drift.

- Longuet-Higgins' (1953) closed-channel mass transport carries no net transport and is
  5/4 a^2 omega k / sinh^2 kd forward at the bed (his eq. for the bottom's edge value); the
  inviscid closed-flume drift (Stokes' drift less its return current) carries none either
  and its Stokes part integrates to Q = a^2 omega / (2 tanh kd).
- Particles moved along linear-theory orbits plus a known drift profile give that profile
  back, bin by bin, and its net transport: the orbital part cancels over whole periods.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from pywrap.analysis import drift

T, OMEGA = 1.4, 2.0 * math.pi / 1.4


@pytest.mark.parametrize("kd", [0.3, 0.65, 1.5])
def test_theories_carry_no_net_transport(kd: float) -> None:
    d, a = 0.18, 0.005
    k = kd / d
    lh = quad(lambda mu: float(drift.longuet_higgins(mu, k, d, a, OMEGA)), 0.0, 1.0)[0]
    inv = quad(lambda mu: float(drift.stokes_closed(mu, k, d, a, OMEGA)), 0.0, 1.0)[0]
    scale = a * a * OMEGA * k / math.sinh(kd) ** 2  # m/s
    assert abs(lh) < 1e-9 * scale
    assert abs(inv) < 1e-9 * scale
    # bed value of Longuet-Higgins' solution: 5/4 a^2 omega k / sinh^2 kd
    assert float(drift.longuet_higgins(1.0, k, d, a, OMEGA)) == pytest.approx(1.25 * scale,
                                                                                rel=1e-12)
    # the Stokes part is the closed flume's profile plus Q / d
    stokes = quad(lambda mu: float(drift.stokes_closed(mu, k, d, a, OMEGA)) * d
                  + drift.stokes_transport(k, d, a, OMEGA), 0.0, 1.0)[0]
    assert stokes == pytest.approx(drift.stokes_transport(k, d, a, OMEGA), rel=1e-9)


def test_drift_recovers_a_known_profile_through_the_orbits() -> None:
    d, a, k = 0.18, 0.005, 3.5
    rng = np.random.default_rng(7)
    x0 = rng.uniform(0.4, 0.8, 4000)
    z0 = rng.uniform(0.0, d, 4000)
    u_mean = 0.004 * (2.0 * z0 / d - 1.0)  # m/s: -4 at the bed to +4 mm/s at the surface
    elapsed = 4.0 * T

    def position(t: float) -> np.ndarray:
        # horizontal excursion of linear theory (a cosh k(z + d) / sinh kd) plus the drift
        orbit = a * np.cosh(k * z0) / math.sinh(k * d) * np.sin(k * x0 - OMEGA * t + 0.3)
        return x0 + orbit + u_mean * t

    start, end = position(0.0), position(elapsed)
    area = np.full(x0.size, 1e-4)
    prof, net = drift.drift(start, z0, end, area, elapsed, np.zeros(x0.size), d, 0.6, 0.15)
    mids = 0.5 * (np.array(drift.BINS[:-1]) + np.array(drift.BINS[1:]))
    expect = 0.004 * (2.0 * mids - 1.0)
    inside = mids < 1.0  # the last bin (above the still level) has no particles here
    assert np.all(np.isnan(prof[~inside]))
    # within 0.15 mm/s: the orbits' start phase varies inside a station, and a bin's mean
    # of a linear profile is its middle's value
    np.testing.assert_allclose(prof[inside], expect[inside], atol=1.5e-4)
    sel = np.abs(start - 0.6) <= 0.15
    assert net == pytest.approx(np.sum(u_mean[sel]) * 1e-4 / 0.3, abs=2e-6)
