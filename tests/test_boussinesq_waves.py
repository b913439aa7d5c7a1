"""Linear and solitary waves on constant depth, and volume conservation.

References:
- Airy: omega^2 = g k tanh(kd); the model's own relation (Nwogu 1993,
  alpha = beta^2/2 + beta, beta = -0.531) is what the scheme must reproduce.
- Wei & Kirby (1995) closed-form solitary wave of Nwogu's equations; values for
  a0/h = 0.01 in tests/data/solitary_wave_analytic.csv.
"""

from pathlib import Path

import numpy as np
import pytest
import validation_cases
from bous_helpers import flat_setup, trapezoid_volume

from pywrap import boussinesq as pb

G = 9.81
BETA = -0.531
DATA = Path(__file__).parent / "data"


def test_model_dispersion_within_2_percent_of_airy_for_kd_up_to_3() -> None:
    check = validation_cases.bous_dispersion().checks[0]  # the largest over 60 kd up to 3
    assert check.value <= check.bound


@pytest.mark.parametrize("kd", [0.3, 1.0, 3.0])
def test_standing_wave_celerity_matches_model_dispersion(kd: float) -> None:
    # A small standing wave cos(kx) in a closed basin two wavelengths long:
    # its period at the wall gives the phase speed omega / k of the scheme.
    h = 1.0
    k = kd / h
    wavelength = 2 * np.pi / k
    omega = pb.fortran_api().dispersion_frequency(k, h, G, BETA)
    period = 2 * np.pi / omega
    dx = wavelength / 40
    dt = min(0.25 * dx / np.sqrt(G * h), period / 200)
    setup, state = flat_setup(2 * wavelength, dx, h, time={"dt": dt, "t_end": 2.2 * period})
    state.eta[:] = 1e-4 * h * np.cos(k * setup.x)
    times, wall = [], []
    while state.time < 2.2 * period:
        pb.advance(setup, state, state.time + dt)
        times.append(state.time)
        wall.append(state.eta[0])
    t = np.array(times)
    e = np.array(wall)
    i = np.flatnonzero(e[:-1] * e[1:] < 0)
    zeros = t[i] - e[i] * (t[i + 1] - t[i]) / (e[i + 1] - e[i])
    measured = (zeros[-1] - zeros[0]) / ((len(zeros) - 1) / 2)
    assert period / measured == pytest.approx(1.0, abs=0.01)


def _wei_kirby_row() -> dict[str, float]:
    names = None
    for line in (DATA / "solitary_wave_analytic.csv").read_text().splitlines():
        if line.startswith("#"):
            continue
        if names is None:
            names = line.split(",")
            continue
        row = dict(zip(names, line.split(","), strict=True))
        if row["model"] == "WK95_nwogu":
            return {k: float(v) for k, v in row.items() if k != "model"}
    raise AssertionError("no WK95_nwogu row")


def test_solitary_initial_condition_matches_tabulated_wei_kirby() -> None:
    r = _wei_kirby_row()
    x = np.linspace(-20, 20, 401)
    eta, u, c, ierr, _ = pb.fortran_api().solitary_setup(x, r["h_m"], G, BETA, r["a0_m"], 0.0)
    assert ierr == 0
    assert c == pytest.approx(r["C_m_s"], rel=1e-5)
    assert eta.max() == pytest.approx(r["crest_m"], rel=1e-3)
    assert u.max() == pytest.approx(r["Au_m_s"], rel=1e-3)


@pytest.mark.parametrize("nonlinear", [False, True])
def test_solitary_wave_keeps_speed_and_height(nonlinear: bool) -> None:
    # a0/h = 0.1 travels about 30 depths: speed within 1 %, height within 2 %
    # of the Wei & Kirby (1995) solution (exact for the weakly nonlinear model).
    case = validation_cases.bous_solitary(nonlinear)
    assert case.check("travel in depths").value > 20
    for name in ("crest speed", "crest height"):
        check = case.check(name)
        assert abs(check.value) <= check.bound, (name, check.text)


def test_closed_basin_conserves_volume() -> None:
    # A Gaussian hump sloshing for 20 s between walls, fully nonlinear, with the
    # numerical filter on: the trapezoid volume must not change (< 1e-8 relative).
    setup, state = flat_setup(10.0, 0.05, 0.5, time={"dt": 0.005, "t_end": 20.0},
                              filter={"every": 5})
    state.eta[:] = 0.05 * np.exp(-(((setup.x - 3.0) / 0.5) ** 2))
    v0 = trapezoid_volume(setup, state)
    pb.advance(setup, state, 20.0)
    assert np.abs(state.eta).max() > 0.005  # the wave is still there
    assert abs(trapezoid_volume(setup, state) - v0) / v0 < 1e-8


@pytest.mark.parametrize("cap", [3.0, 0.0])
def test_froude_cap_holds_u_below_cap_sqrt_g_d(cap: float) -> None:
    # FUNWAVE-TVD's FroudeCap: after every solve for u, |u| <= cap sqrt(g max(D, h_dry)).
    # A 1 cm layer moving at 2 m/s (Froude number 6.4) is held at 3 sqrt(g D) = 0.94 m/s;
    # with the cap off (0) it keeps its speed.
    setup, state = flat_setup(2.0, 0.05, 0.01, shoreline={"enabled": True},
                              time={"dt": 0.001})
    state.u[:] = 2.0
    state.u[0] = state.u[-1] = 0.0
    setup.nml["shoreline"]["froude_cap"] = cap
    pb.advance(setup, state, 0.001)
    inner = slice(5, -5)
    limit = 3.0 * np.sqrt(9.81 * (setup.depth + state.eta))[inner]
    if cap > 0:
        assert np.all(np.abs(state.u[inner]) <= limit * (1 + 1e-12))
        assert np.abs(state.u[inner]).max() == pytest.approx(limit.max(), rel=0.01)
    else:
        assert np.abs(state.u[inner]).min() > 1.9
