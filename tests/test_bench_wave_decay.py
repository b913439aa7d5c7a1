"""The fit of pywrap.benchmarks.wave_decay on synthetic gauge records with a known decay: each
run's loss comes from its own records (two runs with different decay rates, heights and mean
levels give their own losses), to the accuracy of the sampled sinusoid fit."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pywrap import linear_theory
from pywrap.benchmarks import wave_decay as bench

WAVELENGTH = bench.WAVELENGTH  # m: the benchmark's (T = 1.4 s, d = 0.18 m), 1.745


def records(loss2: float, h0: float, mean: float, seed: int) -> tuple:
    """Progressive wave of height h0 exp(-kappa x) with 1 - exp(-2 kappa lambda) = loss2, at
    the benchmark's 17 gauges, sampled every 0.02 s, plus 0.2 mm of noise and a mean level."""
    kappa = -math.log(1.0 - loss2) / (2.0 * WAVELENGTH)
    x = bench.X_GAUGES
    t = np.arange(0.0, 10.0, 0.02)
    k, om = 2.0 * math.pi / WAVELENGTH, 2.0 * math.pi / bench.T
    amp = 0.5 * h0 * np.exp(-kappa * (x - x[0]))
    eta = amp[:, None] * np.cos(om * t[None, :] - k * x[:, None]) + mean
    eta += np.random.default_rng(seed).normal(0.0, 2e-4, eta.shape)
    return x, t, eta


@pytest.mark.parametrize(("loss2", "h0", "mean"), [(0.598, 0.0179, -1.17e-3),
                                                    (0.45, 0.0185, -0.81e-3),
                                                    (0.05, 0.02, 0.0)])
def test_decay_fit_recovers_the_loss_of_each_record(loss2: float, h0: float,
                                                    mean: float) -> None:
    x, t, eta = records(loss2, h0, mean, seed=1)
    fit = bench.decay(x, t, eta, (7.0, 9.8), WAVELENGTH)
    # 0.2 mm noise on 140 samples: heights to ~0.05 mm, the loss to a few tenths of a percent
    assert fit["loss2"] == pytest.approx(loss2, abs=0.005)
    assert fit["loss1"] == pytest.approx(1.0 - math.sqrt(1.0 - loss2), abs=0.005)
    assert fit["h"][0] == pytest.approx(h0, abs=1e-4)
    assert fit["mean"].mean() == pytest.approx(mean, abs=5e-5)


def test_two_runs_give_their_own_losses() -> None:
    """Two records a few percent apart in decay are told apart (not normalised away)."""
    a = bench.decay(*records(0.598, 0.0179, -1.17e-3, seed=2), (7.0, 9.8), WAVELENGTH)
    b = bench.decay(*records(0.570, 0.0185, -0.81e-3, seed=3), (7.0, 9.8), WAVELENGTH)
    assert a["loss2"] - b["loss2"] == pytest.approx(0.028, abs=0.006)


def test_window_of_the_benchmark_holds_the_established_train() -> None:
    """Inviscid linear theory of the paddle's own signal (bench.linear_records), fitted like
    a run: over the benchmark's window its 'loss' is the front transient alone, under 0.5 %
    of H over two wavelengths (the 5 % target then measures the SPH, not the window); a window
    opened half a period after the group front loses over 2 %, and the check sees it."""
    stroke = bench.H / linear_theory.wavemaker_transfer("piston", bench.T, bench.D)
    losses = []
    for settle in (2.0, 0.5):
        nml, window = bench.flume(0.01, "shipped", settle=settle)
        x = np.asarray(nml["output"]["gauges_x"])
        fit = bench.decay(x, *bench.linear_records(x, window[1], stroke), window, WAVELENGTH)
        assert fit["h"][0] == pytest.approx(bench.H, rel=0.01)  # Biesel's H at the first gauge
        losses.append(fit["loss2"])
    assert abs(losses[0]) < 0.005
    assert losses[1] > 0.02


def test_period_losses_tell_a_steady_decay_from_an_establishing_train() -> None:
    x, t, eta = records(0.3, 0.02, 0.0, seed=4)
    steady = [v for _, v in bench.period_losses(x, t, eta, WAVELENGTH)]
    assert steady == pytest.approx([0.3] * len(steady), abs=0.01)
    # the far gauges' heights still growing by 10 % per period: the loss falls period by period
    growth = 1.0 + 0.1 * (x[:, None] - x[0]) / (x[-1] - x[0]) * (t[None, :] / bench.T)
    rising = [v for _, v in bench.period_losses(x, t, eta * growth, WAVELENGTH)]
    assert all(b < a - 0.01 for a, b in zip(rising, rising[1:], strict=False))
