"""The one shoreline definition of the comparison (pywrap.analysis.shoreline) on water bodies
whose shoreline is known, in the form each model gives them (a depth on a grid, particles),
and the run-up statistics on series of known maxima."""

import math
from pathlib import Path

import numpy as np
import pytest

from pywrap.analysis import shoreline

SLOPE = 0.1  # 1:10
COS_B = 1.0 / math.sqrt(1.0 + SLOPE**2)
X0 = 1.0  # toe


def _bed(x: np.ndarray) -> np.ndarray:
    """Bed elevation above still water: -0.2 m flat, then the slope."""
    return -0.2 + np.maximum(np.asarray(x, dtype=float) - X0, 0.0) * SLOPE


def test_crossing_is_linear_between_points_and_follows_the_water_body() -> None:
    x = np.linspace(0.0, 3.0, 31)
    depth = np.maximum(0.25 - 0.1 * x, 0.0)  # 0.01 m at x = 2.4 m
    depth[-3] = 0.5  # a puddle up the beach past the first dry point: not the shoreline
    assert shoreline.crossing(x, depth, 0.01, 0.0) == pytest.approx(2.4, abs=1e-12)
    assert shoreline.crossing(x, depth, 0.01, 2.5) == pytest.approx(2.5)  # dry at the start


def test_particle_depth_counts_the_layers() -> None:
    """n rows of particles dx apart read n dx inside, n dx at the last column, and fall
    linearly to 0 one spacing beyond it (tents of half-width dx)."""
    dx = 0.01
    cols = np.arange(0.0, 1.0 + 1e-9, dx)
    xp = np.concatenate([cols, cols, cols])  # three layers
    xg = np.array([0.5, 1.0, 1.004, 1.01, 1.02])
    depth = shoreline.particle_depth(xp, dx, xg)
    assert depth == pytest.approx([3 * dx, 3 * dx, 3 * dx * 0.6, 0.0, 0.0], abs=1e-12)


@pytest.mark.parametrize("layers", [1, 3])
def test_sph_shoreline_of_a_film_on_the_slope(layers: int) -> None:
    """A film of particle layers on the 1:10 slope whose last column sits at x_tip(t): the
    shoreline is where the tents' depth falls to delta, x_tip + dx (1 - delta / (n dx cos)),
    within the reading grid's dx / 4, at every time, and its elevation the bed's."""
    dx, delta = 0.01, 1e-3
    t = np.linspace(0.0, 2.8, 57)
    tips = 2.0 + 0.0137 + 0.3 * np.sin(2 * math.pi * t / 1.4)
    films = []
    for tip in tips:
        cols = np.arange(X0 - 0.5, tip + 1e-9, dx)
        cols = cols + (tip - cols[-1])  # the last column exactly at the tip
        films.append(np.tile(cols, layers))
    line = shoreline.sph_shoreline(t, films, _bed, dx, X0, 3.0, COS_B, delta)
    expected = tips + dx * (1.0 - delta / (layers * dx * COS_B))
    assert line.x == pytest.approx(expected, abs=0.25 * dx)
    assert line.elevation == pytest.approx(_bed(line.x), abs=1e-12)
    assert np.abs(line.x - expected).max() > 1e-5  # the grid's reading, not a copy of it


def test_boussinesq_shoreline_is_where_the_normal_depth_is_delta() -> None:
    """Still water raised to z_s(t) over the slope on a 0.05 m grid: the shoreline lies where
    (z_s - bed) cos(beta) = delta, i.e. at bed = z_s - delta / cos(beta)."""
    x = np.arange(-1.0, 4.0 + 1e-9, 0.05)
    h = -_bed(x)
    t = np.linspace(0.0, 2.8, 41)
    zs = 0.0123 * np.sin(2 * math.pi * t / 1.4) + 0.004
    eta = np.maximum(zs[:, None], -h[None, :])
    wet = (eta + h > 0).astype(np.int8)
    line = shoreline.boussinesq_shoreline(t, x, h, eta, wet, X0, 1e-3)
    assert line.elevation == pytest.approx(zs - 1e-3 / COS_B, abs=1e-12)


def test_runup_statistics_of_a_regular_swash() -> None:
    """z = 4 mm + R0 sin: run-up 4 mm + R0 (sampled at 28 points a cycle: within 0.7 %),
    R2 % the same (every cycle is alike), range 2 R0, mean 4 mm over whole cycles."""
    r0 = 0.009
    t = np.arange(0.0, 10 * 1.4, 0.05)
    z = 0.004 + r0 * np.sin(2 * math.pi * t / 1.4 + 0.3)
    st = shoreline.runup_statistics(z)
    assert st.runup == pytest.approx(0.004 + r0, rel=0.007)
    assert st.r2 == pytest.approx(st.runup, rel=0.007)
    assert st.swash_range == pytest.approx(2 * r0, rel=0.007)
    assert st.mean == pytest.approx(0.004, abs=1e-4)
    assert st.n_swash == 9  # up-crossings of the mean bound 9 whole cycles


def test_r2_is_the_two_percent_exceedance_of_the_swash_maxima() -> None:
    """Swash cycles of random heights (Rayleigh, as run-up maxima of a random sea are): R2 %
    is the 98 % quantile of the cycle maxima, not of the samples."""
    rng = np.random.default_rng(7)
    peaks = rng.rayleigh(0.01, 400)
    cycle = np.sin(np.linspace(0.0, 2 * math.pi, 20, endpoint=False))  # one swash, max 1
    z = np.concatenate([p * np.clip(cycle, 0, None) - 0.002 for p in peaks])
    st = shoreline.runup_statistics(z)
    found = shoreline.swash_maxima(z)
    # a cycle whose maximum stays under the series' mean (2 mm) merges with its neighbour:
    # 400 cycles read as 367 here, the 2 % exceedance barely moves
    assert 350 <= found.size <= 400
    assert st.r2 == pytest.approx(np.quantile(peaks - 0.002, 0.98), rel=0.03)
    assert st.runup == pytest.approx(peaks.max() - 0.002, rel=1e-9)
    assert st.r2 > np.quantile(z, 0.98) * 1.3  # the samples' quantile is far lower


def _random_swash(rng: np.random.Generator, n_cycles: int, r_rms: float, offset: float,
                  dt: float, noise: float) -> tuple[np.ndarray, np.ndarray]:
    """A shoreline series of n_cycles swash cycles, each a half-cosine rise from a trough
    of -U(5, 15) mm to a crest offset + Rayleigh (rms r_rms) and a half-cosine fall, rise
    and fall times U(0.4, 0.9) s, sampled every dt from a random origin with white noise:
    (z, the crests). Every crest is above the series' mean and every trough below, so each
    cycle crosses the mean upward once."""
    crest = offset + rng.rayleigh(r_rms / math.sqrt(2.0), n_cycles)  # rms of rayleigh(s): s sqrt 2
    trough = -rng.uniform(0.005, 0.015, n_cycles + 1)
    values = np.empty(2 * n_cycles + 1)
    values[0::2], values[1::2] = trough, crest
    times = np.concatenate([[0.0], np.cumsum(rng.uniform(0.4, 0.9, 2 * n_cycles))])
    t = np.arange(rng.uniform(0.0, dt), times[-1], dt)
    k = np.clip(np.searchsorted(times, t, side="right") - 1, 0, times.size - 2)
    s = (t - times[k]) / (times[k + 1] - times[k])
    z = values[k] + (values[k + 1] - values[k]) * 0.5 * (1.0 - np.cos(math.pi * s))
    return z + rng.normal(0.0, noise, t.size), crest


def test_r2_of_rayleigh_swash_maxima_against_their_distribution() -> None:
    """5000 swash cycles whose maxima are offset A = 5 mm plus a Rayleigh variable of rms
    Rrms = 10 mm, P(R > A + r) = exp(-(r / Rrms)^2): R2 % = A + Rrms sqrt(-ln 0.02) =
    24.78 mm. Sampled at dt = 0.05 s (1/8 to 1/18 of a rise) from a random origin, with
    noise of 0.1 mm. The events are the 4999 whole cycles (the last crest follows the last
    up-crossing); R2 % is within 1.5 % of the 0.98 quantile of their true crests (the
    nearest sample lies up to dt/2 from a crest: at most 1.3 % of R2 % lower; noise raises
    a maximum by about 0.1 mm) and, with it, within three standard errors of the quantile
    of 4999 draws, sqrt(p (1 - p) / N) / f(R2 %), of the distribution's value."""
    rng = np.random.default_rng(2006)
    a, r_rms, n = 0.005, 0.010, 5000
    z, crest = _random_swash(rng, n, r_rms, a, 0.05, 1e-4)
    st = shoreline.runup_statistics(z)
    assert st.n_swash == n - 1
    assert shoreline.swash_events(z).size == n - 1
    assert st.r2 == pytest.approx(np.quantile(crest[:-1], 0.98), rel=0.015)
    r2 = a + r_rms * math.sqrt(-math.log(0.02))
    assert r2 == pytest.approx(0.024779, rel=1e-4)
    pdf = 2.0 * (r2 - a) / r_rms**2 * 0.02  # Rayleigh density at R2 %
    se = math.sqrt(0.02 * 0.98 / (n - 1)) / pdf  # 0.25 mm
    assert st.r2 == pytest.approx(r2, abs=3.0 * se + 0.015 * r2)
    assert st.runup == pytest.approx(crest.max(), abs=5e-4)


def test_a_series_without_two_up_crossings_holds_no_swash_event() -> None:
    """A shoreline that rises once and stays up (water held to the top of the grid) crosses
    its mean upward once: no whole swash event, n_swash 0; its maximum stands as the
    run-up, and as R2 % (swash_maxima falls back on it, as one regular period reads)."""
    t = np.arange(0.0, 60.0, 0.05)
    z = np.where(t < 14.3, 0.004 * np.sin(2 * math.pi * t / 1.4) - 0.01, 0.0238)
    st = shoreline.runup_statistics(z)
    assert st.n_swash == 0
    assert shoreline.swash_events(z).size == 0
    assert st.runup == pytest.approx(0.0238, abs=1e-12)
    assert st.r2 == pytest.approx(0.0238, abs=1e-12)


@pytest.mark.slow
def test_boussinesq_runup_against_synolakis_analytic() -> None:
    """The comparison's shoreline read on the Boussinesq snapshots of synolakis_runup (H/d =
    0.019 on 1:19.85, d = 1 m, snapshots every 0.1 s): its highest rise above the still
    shoreline within 10 % of the analytic run-up R/d = 0.0909 (NTHMP benchmark 1; the model's
    own shoreline output meets the same bound in tests/test_boussinesq_validation.py)."""
    from conftest import read_csv

    from pywrap import boussinesq

    ref = read_csv(Path(__file__).parent / "data" / "synolakis_bp1_analytical_profiles_Hd0.019.csv")
    on_land = ref["x_over_d"] < 0
    r_ref = np.nanmax(np.column_stack([v[on_land] for k, v in ref.items() if k != "x_over_d"]))
    ds = boussinesq.run("synolakis_runup", ["output.dt_snapshot=0.05"])
    line = shoreline.boussinesq_shoreline(ds.time.values, ds.x.values, ds.depth.values,
                                          ds.eta.values, ds.wet.values, -19.85)
    rise = line.elevation - line.elevation[0]
    assert float(rise.max()) == pytest.approx(r_ref, rel=0.10)
