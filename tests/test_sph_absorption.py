"""Active wave absorption at the paddle (Schaffer & Klopman 2000; AWAS, Altomare et al. 2017):
the reflection at the paddle of a flume closed by a vertical wall.

Set-up: a tank of length L = 1.5 m, depth d = 0.15 m, a piston paddle at x = 0.1 m and a
vertical wall at x = 1.6 m, dx = 0.01 m, h = 1.3 dx, alpha = 0.02, symplectic, Shepard filter
every 30 steps. At t = 0 the surface holds the first standing mode, eta = a cos(k (x - x_p)),
k = pi/L, a = 0.01 m (column tops on the lattice), at rest. A standing wave is two
progressive waves of amplitude a/2 running each way; by t = T1 (the mode's linear period,
2.51 s) every part of both has met the paddle once (the one running away from it after its
reflection at the wall). So, in the second period, the mode-1 amplitude of the tank with the
absorbing paddle over that of the tank with the paddle at rest is the paddle's reflection
coefficient R (the model's own damping of the standing wave, 66 % per period at this
resolution, is the same in both and cancels). The mode-1 amplitude is the projection of
eta(x, t) on cos(k (x - x_p)), fitted by a sinusoid at the mode's frequency over the window.
The absorber's gain is omega/(H/S) at T1 (wavemaker.period); d_0 is the still-water depth of
the lattice (the run starts with the antinode at the paddle, not at rest).

Measured (this commit, default window 8 dx): mode-1 amplitude in the second period 2.32 mm
with the paddle at rest, 0.12 mm with absorption: R = 0.05; the paddle moves back by up to
22 mm while it absorbs. With a window of 4 dx R = 0.15, with 2 dx 0.24: the weight 2/L at
the face reads changes of the gap between the paddle and the first fluid column as surface
elevation. Criterion: R below 0.10 (issue 11).
"""

from __future__ import annotations

import numpy as np
import pytest

from pywrap import sph

D, A, LT, X0, DX = 0.15, 0.01, 1.5, 0.1, 0.01
K = np.pi / LT
OMEGA = np.sqrt(9.81 * K * np.tanh(K * D))
T1 = 2.0 * np.pi / OMEGA


def case(absorption: str) -> dict:
    xc = X0 + DX * (np.arange(round(LT / DX)) + 0.5)
    top = D + np.round(A * np.cos(K * (xc - X0)) / DX) * DX
    return {
        "domain": {"xmin": 0.0, "xmax": X0 + LT, "zmin": -0.05, "zmax": 0.4, "dx": DX,
                   "h": 1.3 * DX},
        "geometry": {"bed_z": 0.0, "fluid_x0": list(xc - 0.5 * DX),
                     "fluid_x1": list(xc + 0.5 * DX), "fluid_z0": [0.0] * xc.size,
                     "fluid_z1": list(top), "still_water_level": D},
        "physics": {"alpha_visc": 0.02, "coef": 10.0},
        "numerics": {"integrator": "symplectic", "filter_every": 30},
        # the paddle at rest needs a stroke > 0 in the namelist: 1 nm
        "wavemaker": {"kind": "piston", "x": X0, "z_top": 0.3, "period": T1,
                      "absorption": absorption,
                      "stroke": 0.0 if absorption != "none" else 1e-9},
        "output": {"t_end": 2.0 * T1, "dt_out": 0.02},
    }


def mode1_amplitude(ds, window: tuple[float, float]) -> float:
    x = ds.x_eta.values
    sel = (x > X0) & (x < X0 + LT)
    shape = np.cos(K * (x[sel] - X0))
    a1 = np.nan_to_num(ds.eta.values[:, sel]) @ shape / (shape @ shape)
    t = ds.time.values
    w = (t >= window[0]) & (t <= window[1])
    m = np.stack([np.cos(OMEGA * t[w]), np.sin(OMEGA * t[w]), np.ones(w.sum())], 1)
    c, *_ = np.linalg.lstsq(m, a1[w], rcond=None)
    return float(np.hypot(c[0], c[1]))


@pytest.mark.slow
def test_reflection_at_the_paddle() -> None:
    amp = {}
    for ab in ("none", "awas"):
        nml = sph.load_namelist(case(ab))
        state = sph.initial_state(nml)
        state.absorb[4] = D  # d_0: the lattice's still-water depth in the window (exact)
        ds = sph.simulate(nml, state, progress=False)
        assert ds.attrs["run_status"] == "completed"
        assert int(ds.removed[-1]) == 0
        amp[ab] = mode1_amplitude(ds, (T1, 2 * T1))
    r = amp["awas"] / amp["none"]
    print(f"mode-1 amplitude in the second period: paddle at rest {1e3 * amp['none']:.2f} "
          f"mm, absorbing {1e3 * amp['awas']:.2f} mm: R = {r:.3f}")
    assert r < 0.1
