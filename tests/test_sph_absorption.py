"""Active wave absorption at the paddle (Schaffer & Klopman 2000; AWAS, Altomare et al. 2017):
the reflection at the paddle of a flume closed by a vertical wall, for the piston and for
SPHysics' piston-flap (pivot 0.1344 m below the bed, Case 3's).

Set-up: a tank of length L = 1.5 m, depth d = 0.15 m, a paddle at x = 0.1 m and a vertical
wall at x = 1.6 m, dx = 0.01 m, h = 1.3 dx, alpha = 0.02, symplectic, Shepard filter every 30
steps. At t = 0 the surface holds the first standing mode, eta = a cos(k (x - x_p)),
k = pi/L, a = 0.02 m (column tops on the lattice, two particle rows), at rest. A standing
wave is two progressive waves of amplitude a/2 running each way; by t = T1 (the mode's linear
period, 2.51 s) every part of both has met the paddle once (the one running away from it
after its reflection at the wall). So, in the second period, the mode-1 amplitude of the tank
with the absorbing paddle over that of the tank with the paddle at rest is the paddle's
reflection coefficient R (the model's own damping of the standing wave, the same in both,
cancels). The mode-1 amplitude is the projection of eta(x, t) on cos(k (x - x_p)), fitted by
a sinusoid at the mode's frequency over the window. The absorber's gain is omega/(H/S) at T1
(wavemaker.period; H/S of a flap hinged flap_length below the bed for the piston-flap); d_0
is the absorber's depth reading of the same fill at still water (the run starts with the
antinode at the paddle, not at rest).

Measured (default window: a hat from 2 dx to 8 dx in front of the paddle line; drift time
5 T1), mode-1 amplitude in the second period at rest / absorbing: piston 10.08 / 0.173 mm,
R = 0.017; piston-flap 10.13 / 0.047 mm, R = 0.005 (with the earlier triangular weight from
the paddle line over 8 dx: 0.036 and 0.010). Delaying the measured wave by x_m/c to the
paddle (a first-order all-pass at the design frequency) made them worse, 0.032 and 0.044.
Without the absorber's restoring term -X_c/tau (wave_absorption.f90) the paddle drifts
(triangular window: R 0.022 for the piston, 0.073 for the piston-flap). With a = 0.01 m
(one particle row) the paddle at rest keeps only 1.17 mm by the second period (2.85 mm
without SPHysics' tensile correction, docs/numerics_sph.md) and the absorbing residual,
0.11-0.16 mm, is at the noise of the estimate: R 0.10-0.13, not a measure of the absorber.
Criterion: R below 0.10.
"""

from __future__ import annotations

import numpy as np
import pytest

from pywrap import linear_theory, sph
from pywrap.analysis import matching

D, A, LT, X0, DX = 0.15, 0.02, 1.5, 0.1, 0.01
K = np.pi / LT
OMEGA = np.sqrt(9.81 * K * np.tanh(K * D))
T1 = 2.0 * np.pi / OMEGA
FLAP_LENGTH = 0.1344  # SPHysics Case 3's pivot depth below the bed (cases/plane_beach)


def case(absorption: str, kind: str = "piston", amplitude: float = A) -> dict:
    xc = X0 + DX * (np.arange(round(LT / DX)) + 0.5)
    top = D + np.round(amplitude * np.cos(K * (xc - X0)) / DX) * DX
    return {
        "domain": {"xmin": 0.0, "xmax": X0 + LT, "zmin": -0.05, "zmax": 0.4, "dx": DX,
                   "h": 1.3 * DX},
        "geometry": {"bed_z": 0.0, "fluid_x0": list(xc - 0.5 * DX),
                     "fluid_x1": list(xc + 0.5 * DX), "fluid_z0": [0.0] * xc.size,
                     "fluid_z1": list(top), "still_water_level": D},
        "physics": {"alpha_visc": 0.02, "coef": 10.0},
        "numerics": {"integrator": "symplectic", "filter_every": 30},
        # the paddle at rest needs a stroke > 0 in the namelist: 1 nm
        "wavemaker": {"kind": kind, "x": X0, "z_top": 0.3, "period": T1,
                      "absorption": absorption,
                      "stroke": 0.0 if absorption != "none" else 1e-9,
                      **({"flap_length": FLAP_LENGTH} if kind == "piston_flap" else {})},
        "output": {"t_end": 2.0 * T1, "dt_out": 0.02},
    }


def absorber_depth(kind: str, gap: float = 0.0, offset: float | None = None) -> float:
    """d_0 the absorber measures (fortran/sph/wave_absorption.f90, at its first call) on the
    still fill of `case` with every fluid particle moved `gap` further from the paddle; with
    gap 0 the d_0 of the same fill at still water."""
    c = case("awas", kind, amplitude=0.0)
    if offset is not None:
        c["wavemaker"]["absorption_window_offset"] = offset
    nml = sph.load_namelist(c)
    state = sph.initial_state(nml)
    state.x[state.kind == 0] += gap
    sph.advance(state, nml, float(state.t))  # no step: the first call measures d_0
    return float(state.absorb[4])


def mode1_amplitude(ds, window: tuple[float, float]) -> float:
    x = ds.x_eta.values
    sel = (x > X0) & (x < X0 + LT)
    shape = np.cos(K * (x[sel] - X0))
    a1 = np.nan_to_num(ds.eta.values[:, sel]) @ shape / (shape @ shape)
    t = ds.time.values
    w = (t >= window[0]) & (t <= window[1])
    return 0.5 * matching.fit_wave(t[w], a1[w], T1)[0]  # |A| of the sinusoid at OMEGA, with a mean


def _mode1_in_the_second_period(absorption: str, kind: str) -> float:
    nml = sph.load_namelist(case(absorption, kind))
    state = sph.initial_state(nml)
    state.absorb[4] = absorber_depth(kind)  # d_0 (the run starts away from rest)
    ds = sph.simulate(nml, state, progress=False)
    assert ds.attrs["run_status"] == "completed"
    assert int(ds.removed[-1]) == 0
    return mode1_amplitude(ds, (T1, 2 * T1))


@pytest.fixture(scope="module")
def at_rest() -> float:
    """The mode-1 amplitude in the second period with the paddle at rest: one tank for both
    paddles (a paddle at rest is a wall; measured 10.08 mm with the piston's particles,
    10.13 mm with the piston-flap's)."""
    return _mode1_in_the_second_period("none", "piston")


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["piston", "piston_flap"])
def test_reflection_at_the_paddle(at_rest: float, kind: str) -> None:
    absorbing = _mode1_in_the_second_period("awas", kind)
    r = absorbing / at_rest
    print(f"{kind}: mode-1 amplitude in the second period: paddle at rest {1e3 * at_rest:.2f} "
          f"mm, absorbing {1e3 * absorbing:.2f} mm: R = {r:.3f}")
    assert r < 0.1


def paddle_shift(ds, depth: float = D, half_band: float = 0.011) -> np.ndarray:
    """Mean displacement (m) of the paddle's particles within half_band of the still-water
    level."""
    z0 = ds.z.values[0]
    band = (ds.kind.values[0] == 2) & (np.abs(z0 - depth) < half_band)
    return ds.x.values[:, band].mean(axis=1) - ds.x.values[0, band].mean()


@pytest.mark.slow
def test_absorption_start_holds_the_paddle_until_then() -> None:
    """`absorption_start` (DualSPHysics' startawas): a pure absorber (stroke 0) in the still
    tank of the piston-flap. The water beside the paddle sinks as the fill settles in the
    first second (the window reads -1.6 mm by 1.0 s with the paddle at rest); an absorber
    started at once reads that as an arriving wave and moves the paddle forward (measured:
    +3.4 mm by 1.0 s, +6.6 mm by 1.5 s). Started at 1.0 s it stays
    exactly where it is until then, and its correction starts from zero with no step: 0.4 mm
    by 1.5 s (bound 1.5 mm, a quarter of the immediate start's)."""
    shift = {}
    for start in (0.0, 1.0):
        c = case("awas", "piston_flap", amplitude=0.0)
        c["wavemaker"]["absorption_start"] = start
        c["output"].update({"t_end": 1.5, "dt_out": 0.1})
        ds = sph.run(c, progress=False)
        assert ds.attrs["run_status"] == "completed"
        shift[start] = paddle_shift(ds)
        t = ds.time.values
    before = t < 1.0 - 1e-9
    assert np.all(shift[1.0][before] == 0.0)
    assert shift[0.0][np.argmin(np.abs(t - 1.5))] > 3e-3
    assert abs(shift[1.0][np.argmin(np.abs(t - 1.5))]) < 1.5e-3




@pytest.mark.parametrize("kind", ["piston", "piston_flap"])
def test_window_does_not_read_the_gap_at_the_paddle(kind: str) -> None:
    """A change of the gap between the paddle's particle line and the first fluid column is
    not a change of level (on plane_beach@comparison the lattice fill closes it by several
    mm against the dynamic paddle in the first second). The fill's gap is dx/2 = 5 mm; at
    15 mm the default window (2 dx to 8 dx from the paddle line, hat weight) reads the same
    depth to 0.1 mm, while a window from 1 mm misses the column the gap took out of it:
    d w(5 mm) dx = 0.15 m x (4/30)/(30 mm) x 10 mm = 6.7 mm less."""
    d_at_rest = absorber_depth(kind, 0.0)
    assert d_at_rest == pytest.approx(D, abs=1e-4)
    assert abs(absorber_depth(kind, 0.01) - d_at_rest) < 1e-4
    near = absorber_depth(kind, 0.01, offset=0.001) - absorber_depth(kind, 0.0, offset=0.001)
    assert near == pytest.approx(-0.15 * (4.0 / 30.0) / 0.03 * 0.01, rel=0.05)


@pytest.mark.slow
def test_absorber_leaves_the_generated_wave_alone() -> None:
    """Where nothing comes back the absorber has nothing to absorb: a piston making H = 0.02 m,
    T = 1.4 s waves in water 0.18 m deep (the paper's flat part; dx = 0.02 m, the physics of
    plane_beach@comparison) on a flume whose 1:10 end beach sends nothing back to the paddle
    before 9 s. Over 2.8-5.6 s the paddle's displacement at the still-water level keeps the
    target's first harmonic (S/2 sin omega t, S from linear theory) within 10 % of S/2: the
    absorber compares the level in its window, centred x_m = 5 dx from the paddle, with the
    target wave there, which left the paddle x_m/c earlier (wave_absorption.f90). Measured:
    7.1 %; what is left is the SPH wave's own departure from linear theory, which the
    absorber corrects towards the target. With the viscous fluid-wall terms
    (physics.visco_bound_factor = 1) 5.9 %, and 13.3 % compared with the target wave at the
    paddle itself (no lag)."""
    period, depth, dx = 1.4, 0.18, 0.02
    stroke = 0.02 / linear_theory.wavemaker_transfer("piston", period, depth)
    nml = {
        "domain": {"xmin": 0.0, "xmax": 6.1, "zmin": -0.05, "zmax": 0.4, "dx": dx,
                   "h": 1.7 * dx},
        "geometry": {"bed_z": 0.0, "beach_x0": 5.1, "beach_slope": 0.1, "fluid_x0": [0.1],
                     "fluid_x1": [6.1], "fluid_z0": [0.0], "fluid_z1": [depth],
                     "still_water_level": depth},
        # plane_beach@comparison's physics, where the absorber is used
        "physics": dict(sph.load_namelist("plane_beach@comparison")["physics"]),
        "numerics": {"filter_every": 0},
        "wavemaker": {"kind": "piston", "x": 0.1, "z_top": 0.3, "stroke": stroke,
                      "period": period, "ramp_time": period, "absorption": "awas",
                      "absorption_drift_time": 2.0 * period},
        "output": {"t_end": 5.6, "dt_out": 0.02},
    }
    ds = sph.run(nml, progress=False)
    assert ds.attrs["run_status"] == "completed"
    xs = paddle_shift(ds, depth, half_band=0.6 * dx)
    t = ds.time.values
    w = (t >= 2.8 - 1e-9) & (t <= 5.6 + 1e-9)
    height, phi = matching.fit_wave(t[w], xs[w], period)  # xs ~ (H/2) cos(omega t - phi)
    first = 0.5 * height * complex(np.sin(phi), np.cos(phi))  # (sin, cos) parts
    correction = abs(first - 0.5 * stroke)  # against (S/2) sin omega t
    print(f"first harmonic of the paddle: {1e3 * abs(first):.2f} mm, target "
          f"{500 * stroke:.2f} mm; correction {100 * correction / (0.5 * stroke):.1f} % of S/2")
    assert correction < 0.10 * 0.5 * stroke
