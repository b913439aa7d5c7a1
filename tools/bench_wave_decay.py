"""Progressive-wave decay of the SPH model on a long flat flume (issue 11 item 4).

Regular waves of the paper's flat part (d = 0.18 m, T = 1.4 s, H = 0.02 m, piston paddle
at x = 0.1 m) run down a flat flume long enough that nothing comes back from its end during
the measurement window (the end is a dissipative 1:10 beach starting 1 m before it). H(x) is
the least-squares sinusoid at the paddle frequency fitted to eta(t) at gauges every lambda/8
over the first two wavelengths from x = 0.5 m, in the window where the wave train is
established at the last gauge and no reflection has reached it. The script prints, per
resolution and setting: H/dx, the height loss over two wavelengths (from a fit
H = H0 exp(-kappa x)), the loss per wavelength, the mean level over the window (mean of eta at
the gauges) and the wall time. Settings: 'shipped' = plane_beach's SPH physics; 'delta' =
Fourtakas et al. (2019) density diffusion with wall neighbours (fourtakas_full, delta = 0.1),
alpha = 0.01, no density filter, no SPS. Not a test: run it by hand, e.g.

    OMP_NUM_THREADS=2 .venv/bin/python tools/bench_wave_decay.py --dx 0.01 0.005

(dx = 0.0025 m is 16x the particles of 0.01 m and about 8x its steps per particle: hours.)
"""

from __future__ import annotations

import argparse
import math
import time
from typing import Any

import numpy as np

from pywrap import sph

T, D, H = 1.4, 0.18, 0.02
X_PADDLE = 0.1
X_FIRST = 0.5

SETTINGS: dict[str, dict[str, dict[str, Any]]] = {
    "shipped": {
        "physics": {"alpha_visc": 0.02, "sps": True, "eps_xsph": 0.5,
                    "density_diffusion": "none"},
        "numerics": {"integrator": "predictor_corrector", "density_filter": "shepard",
                     "filter_every": 30},
    },
    "delta": {
        "physics": {"alpha_visc": 0.01, "sps": False, "eps_xsph": 0.5,
                    "density_diffusion": "fourtakas_full", "delta": 0.1},
        "numerics": {"integrator": "predictor_corrector", "filter_every": 0},
    },
}


def flume(dx: float, setting: str, wavelength: float, cg: float) -> tuple[dict, tuple]:
    """Namelist of the flume and the measurement window (t0, t1)."""
    x_last = X_FIRST + 2.0 * wavelength
    # train established at the last gauge: front at cg, plus the one-period ramp and two
    # periods; window of two periods; the end then lies where its reflection (at cg) reaches
    # the last gauge after the window
    t0 = (x_last - X_PADDLE) / cg + 3.0 * T
    t1 = t0 + 2.0 * T
    x_end = 0.5 * (t1 * cg + X_PADDLE + x_last) + 1.0
    nml = {
        "domain": {"xmin": 0.0, "xmax": x_end, "zmin": -0.05, "zmax": 0.4, "dx": dx,
                   "h": 1.3 * dx},
        "geometry": {"bed_z": 0.0, "beach_x0": x_end - 1.0, "beach_slope": 0.1,
                     "fluid_x0": [X_PADDLE], "fluid_x1": [x_end], "fluid_z0": [0.0],
                     "fluid_z1": [D], "still_water_level": D},
        "physics": {"coef": 10.0},
        "numerics": {"cfl": 0.2},
        "wavemaker": {"kind": "piston", "x": X_PADDLE, "z_top": 0.3, "wave_height": H,
                      "period": T, "ramp_time": T},
        "output": {"t_end": t1, "dt_out": 0.02,
                   "gauges_x": list(X_FIRST + wavelength / 8.0 * np.arange(17))},
    }
    for group, keys in SETTINGS[setting].items():
        nml[group].update(keys)
    return nml, (t0, t1)


def heights(t: np.ndarray, eta: np.ndarray, window: tuple[float, float]) -> tuple:
    """Fitted height and mean level of each gauge record in the window."""
    sel = (t >= window[0]) & (t <= window[1])
    om = 2.0 * math.pi / T
    a = np.stack([np.cos(om * t[sel]), np.sin(om * t[sel]), np.ones(sel.sum())], 1)
    hs, means = [], []
    for rec in eta:
        c, *_ = np.linalg.lstsq(a, np.nan_to_num(rec[sel]), rcond=None)
        hs.append(2.0 * math.hypot(c[0], c[1]))
        means.append(c[2])
    return np.array(hs), np.array(means)


def decay(x: np.ndarray, t: np.ndarray, eta: np.ndarray, window: tuple[float, float],
          wavelength: float) -> dict[str, Any]:
    """Heights, mean levels and the exponential decay H = H0 exp(-kappa x) of one run's
    gauge records eta (gauge, time) at x: kappa, the loss over one and two wavelengths."""
    hs, means = heights(t, eta, window)
    kappa = -np.polyfit(x - x[0], np.log(hs), 1)[0]
    return {"h": hs, "mean": means, "kappa": kappa,
            "loss1": 1.0 - math.exp(-kappa * wavelength),
            "loss2": 1.0 - math.exp(-2.0 * kappa * wavelength)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, nargs="+", default=[0.01, 0.005])
    ap.add_argument("--settings", nargs="+", default=list(SETTINGS), choices=list(SETTINGS))
    ap.add_argument("--heights", action="store_true",
                    help="after the table, each run's fitted H (mm) at every gauge")
    args = ap.parse_args()
    runs: list[tuple[str, np.ndarray]] = []
    k = sph.wavenumber(T, D)
    wavelength = 2.0 * math.pi / k
    kd = k * D
    cg = 0.5 * (1.0 + 2.0 * kd / math.sinh(2.0 * kd)) * wavelength / T
    print(f"T = {T} s, d = {D} m, H = {H} m, lambda = {wavelength:.3f} m, c_g = {cg:.3f} m/s; "
          f"gauges x = {X_FIRST} .. {X_FIRST + 2 * wavelength:.2f} m every lambda/8")
    print("| dx (m) | setting | H/dx | H at x = 0.5 m (mm) | loss over 2 lambda | loss per lambda "
          "| mean level (mm) | particles | wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for dx in args.dx:
        for setting in args.settings:
            nml, window = flume(dx, setting, wavelength, cg)
            counts = sph.count_particles(sph.load_namelist(nml))
            t_start = time.perf_counter()
            ds = sph.run(nml, progress=False)
            wall = time.perf_counter() - t_start
            if ds.attrs["run_status"] != "completed":
                print(f"| {dx} | {setting} | - | run stopped: {ds.attrs['run_status']} |")
                continue
            fit = decay(ds.x_gauge.values, ds.time_gauge.values, ds.eta_gauge.values, window,
                        wavelength)
            n = counts["fluid"] + counts["fixed"] + counts["moving"]
            print(f"| {dx} | {setting} | {H / dx:.0f} | {1e3 * fit['h'][0]:.1f} "
                  f"| {100 * fit['loss2']:.1f} % | {100 * fit['loss1']:.1f} % "
                  f"| {1e3 * fit['mean'].mean():+.2f} | {n} | {wall:.0f} |", flush=True)
            runs.append((f"dx = {dx} {setting}", fit["h"]))
    if args.heights:
        for name, hs in runs:
            print(f"{name}: H (mm) = " + " ".join(f"{1e3 * v:.2f}" for v in hs))


if __name__ == "__main__":
    main()
