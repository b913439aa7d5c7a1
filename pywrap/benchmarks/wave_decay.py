"""The progressive-wave decay benchmark of the SPH model (tools/bench_wave_decay.py prints
its table; docs/benchmarks.md).

Regular waves of the paper's flat part (d = 0.18 m, T = 1.4 s, H = 0.02 m, piston paddle
at x = 0.1 m) run down a flat flume long enough that nothing comes back from its end during
the measurement window (the end is a dissipative 1:10 beach starting 1 m before it). H(x) is
the least-squares sinusoid at the paddle frequency fitted to eta(t) at gauges every lambda/8
over the first two wavelengths from x = 0.5 m, in a window where the wave train is
established at the last gauge and no reflection has reached it; the decay is the fit
H = H0 exp(-kappa x). Settings: 'shipped' = plane_beach's SPH physics; 'delta' = Fourtakas
et al. (2019) density diffusion with wall neighbours (fourtakas_walls, delta = 0.1),
alpha = 0.01, no density filter, no SPS; 'mdbc' = 'shipped' with the wall densities of mDBC
(English et al. 2022, physics.wall_density); 'wendland_sps' = SPHysics' Wendland kernel at
h = 2.0 dx with its laminar + SPS viscosity (i_visc 3, nu = 1e-6 m2/s: no artificial
viscosity), the Shepard filter of 'shipped'; 'comparison' = plane_beach@comparison's physics
and numerics groups and its h / dx, read from the case.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .. import linear_theory, sph
from ..analysis.harmonics import fit_harmonics

T, D, H = 1.4, 0.18, 0.02
X_PADDLE = 0.1
X_FIRST = 0.5
WAVELENGTH = 2.0 * math.pi / linear_theory.wavenumber(T, D)
CG = linear_theory.group_velocity(T, D)
X_GAUGES = X_FIRST + WAVELENGTH / 8.0 * np.arange(17)  # two wavelengths every lambda/8

SETTINGS: dict[str, dict[str, dict[str, Any]]] = {
    "shipped": {
        "physics": {"alpha_visc": 0.02, "sps": True, "eps_xsph": 0.5,
                    "density_diffusion": "none"},
        "numerics": {"integrator": "predictor_corrector", "density_filter": "shepard",
                     "filter_every": 30},
    },
    "delta": {
        "physics": {"alpha_visc": 0.01, "sps": False, "eps_xsph": 0.5,
                    "density_diffusion": "fourtakas_walls", "delta": 0.1},
        "numerics": {"integrator": "predictor_corrector", "filter_every": 0},
    },
}
SETTINGS["mdbc"] = {**SETTINGS["shipped"],
                    "physics": {**SETTINGS["shipped"]["physics"], "wall_density": "mdbc"}}
SETTINGS["wendland_sps"] = {
    "physics": {"kernel": "wendland", "viscosity": "laminar_sps", "nu": 1e-6, "eps_xsph": 0.5,
                "density_diffusion": "none"},
    "numerics": SETTINGS["shipped"]["numerics"],
}
SETTING_NAMES = (*SETTINGS, "comparison")


def setting(name: str) -> dict[str, dict[str, Any]]:
    """The physics and numerics groups of setting `name` (SETTING_NAMES); 'comparison' is
    read from plane_beach@comparison as the case is now."""
    if name == "comparison":
        case = sph.load_namelist("plane_beach@comparison")
        return {g: dict(case[g]) for g in ("physics", "numerics")}
    return SETTINGS[name]


def h_ratio(name: str) -> float:
    """h / dx of setting `name`: SPHysics Case 3's 1.3 but for the Wendland ones."""
    if name == "comparison":
        domain = sph.load_namelist("plane_beach@comparison")["domain"]
        return domain["h"] / domain["dx"]
    return 2.0 if name == "wendland_sps" else 1.3


def measurement(settle: float = 2.0, window: float = 1.0) -> tuple[float, float, float]:
    """The window (t0, t1) and the flume's end x_end: the window opens `settle` periods after
    the linear group front reaches the last gauge and lasts `window` periods; the end lies
    where its reflection (at c_g) reaches the last gauge after the window."""
    t0 = (X_GAUGES[-1] - X_PADDLE) / CG + settle * T
    t1 = t0 + window * T
    return t0, t1, 0.5 * (t1 * CG + X_PADDLE + X_GAUGES[-1]) + 1.0


def flume(dx: float, name: str, settle: float = 2.0, window: float = 1.0
          ) -> tuple[dict, tuple]:
    """Namelist of the flume with setting `name` and the measurement window (t0, t1)
    (``measurement``)."""
    t0, t1, x_end = measurement(settle, window)
    nml = {
        "domain": {"xmin": 0.0, "xmax": x_end, "zmin": -0.05, "zmax": 0.4, "dx": dx,
                   "h": h_ratio(name) * dx},
        "geometry": {"bed_z": 0.0, "beach_x0": x_end - 1.0, "beach_slope": 0.1,
                     "fluid_x0": [X_PADDLE], "fluid_x1": [x_end], "fluid_z0": [0.0],
                     "fluid_z1": [D], "still_water_level": D},
        "physics": {"coef": 10.0},
        "numerics": {"cfl": 0.2},
        "wavemaker": {"kind": "piston", "x": X_PADDLE, "z_top": 0.3, "wave_height": H,
                      "period": T, "ramp_time": T},
        "output": {"t_end": t1, "dt_out": 0.02,
                   "gauges_x": list(X_GAUGES)},
    }
    for group, keys in setting(name).items():
        nml[group].update(keys)
    return nml, (t0, t1)


def heights(t: np.ndarray, eta: np.ndarray, window: tuple[float, float]) -> tuple:
    """Height and mean level of the least-squares sinusoid at the paddle period (with a
    mean, harmonics.fit_harmonics) of each gauge record in the window."""
    sel = (t >= window[0]) & (t <= window[1])
    fits = [fit_harmonics(t[sel], rec[sel], T) for rec in eta]
    return (np.array([math.nan if f is None else f.height for f in fits]),
            np.array([math.nan if f is None else f.mean for f in fits]))


def decay(x: np.ndarray, t: np.ndarray, eta: np.ndarray, window: tuple[float, float],
          wavelength: float) -> dict[str, Any]:
    """Heights, mean levels and the exponential decay H = H0 exp(-kappa x) of one run's
    gauge records eta (gauge, time) at x: kappa, the loss over one and two wavelengths."""
    hs, means = heights(t, eta, window)
    kappa = -np.polyfit(x - x[0], np.log(hs), 1)[0]
    return {"h": hs, "mean": means, "kappa": kappa,
            "loss1": 1.0 - math.exp(-kappa * wavelength),
            "loss2": 1.0 - math.exp(-2.0 * kappa * wavelength)}


def linear_records(x: np.ndarray, t_end: float, stroke: float, dt: float = 0.01) -> tuple:
    """Inviscid linear theory of the piston's own signal X(t) = (S/2) r(t) sin(omega t) (the
    ramp r of fortran/sph/wavemaker.f90 over one period): each Fourier component of X gives
    the progressive wave of Biesel's transfer function H/S(omega) = 4 sinh^2 kd/(sinh 2kd +
    2kd) (Dean & Dalrymple 1991 sec. 6.2), travelling with omega^2 = g k tanh kd; evanescent
    modes are left out (the gauges lie more than 2 d from the paddle). Returns (t, eta)."""
    pad = 20.0 * t_end  # zeros before the start and a slow taper after: no wrap-around
    t = np.arange(-pad, t_end + pad, dt)
    om = 2.0 * math.pi / T
    r = np.clip(t, 0.0, T) / T
    r = 0.5 * (1.0 - np.cos(math.pi * r))
    taper = np.cos(0.5 * math.pi * np.clip((t - t_end - 0.2 * pad) / (0.6 * pad), 0.0, 1.0))
    xh = np.fft.rfft(0.5 * stroke * r * np.sin(om * t) * taper**2)
    w = 2.0 * math.pi * np.fft.rfftfreq(t.size, dt)
    k = np.array([linear_theory.wavenumber(2.0 * math.pi / wi, D)
                  for wi in np.maximum(w, 1e-9)])
    gain = np.array([linear_theory.paddle_transfer(kd, 1.0, 0.0)
                     for kd in np.minimum(k * D, 300.0)])
    eta = np.array([np.fft.irfft(1j * gain * xh * np.exp(-1j * k * (xi - X_PADDLE)), t.size)
                    for xi in x])
    keep = (t >= 0.0) & (t <= t_end)
    return t[keep], eta[:, keep]


def period_losses(x: np.ndarray, t: np.ndarray, eta: np.ndarray, wavelength: float
                  ) -> list[tuple[float, float]]:
    """(start, loss over two wavelengths) of the decay fit in each whole period of the
    records: while the train is still establishing at the far gauges the loss falls from one
    period to the next; in the steady state it stays put."""
    out = []
    for k in range(int((t[-1] - t[0] + 1e-9) // T)):
        t0 = t[0] + k * T
        out.append((t0, decay(x, t, eta, (t0, t0 + T), wavelength)["loss2"]))
    return out
