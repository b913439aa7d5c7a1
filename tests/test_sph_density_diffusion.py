"""Density diffusion (delta-SPH) in the continuity equation (fortran/sph/density_diffusion.f90).

1. One pair term by hand: a lattice at rest of uniform density rho0 (no gravity) with one
   particle at rho0 + eps. Molteni & Colagrossi (2009): D_a = 2 delta h c0 sum_b
   (rho_b - rho_a) |F_ab| V_b = 2 delta h c0 eps sum_b F_ab m_b / rho0 (F = W'/r < 0), and each
   neighbour gains -2 delta h c0 eps F_ab m_a / rho_a; the pair loop's tabulated kernel agrees
   with the closed-form one to 1e-3.
2. The hydrostatic lattice at rest: Fourtakas et al. (2019) remove the hydrostatic density
   difference, so D_a = 0 to the Tait law's second-order term (< 1 % of Molteni's term at the
   free surface, where the truncated support makes Molteni's D_a pull the surface particles
   towards the deeper ones' density) and below the Tait law's curvature over the depth
   anywhere (6 %: only the linear part of the hydrostatic difference is removed exactly).
3. cases/still_tank for 4 s without the density filter: at rest with the diffusion on, no
   diffusion-driven drift. Measured (this commit): surface level change -0.12 mm without
   diffusion, +4.1 mm with Molteni's term, +0.35 mm with 'fourtakas', -0.08 mm with
   'fourtakas_full'; max speed at 4 s 3.7, 5.8, 5.3, 3.9 mm/s. Criteria: |level change| below
   1 mm (dx/20) and max speed below 1 % of sqrt(g d) (issue 3's still-tank bound) with the
   Fourtakas forms; Molteni's drift above 2 mm shows the test sees the defect it guards.
"""

from __future__ import annotations

import numpy as np
import pytest

from pywrap import sph

G, D = 9.81, 0.3


def _lattice_rates(dd: str, uniform: bool, eps: float = 0.0):
    """Rates of the still tank's lattice at rest: hydrostatic or uniform density, one
    interior particle eps denser."""
    nml = sph.load_namelist("still_tank", {"physics.density_diffusion": dd})
    st = sph.initial_state(nml)
    if uniform:
        st.rho[:] = nml["physics"]["rho0"]
    f = st.kind == 0
    # the interior particle nearest the tank centre
    a = int(np.argmin(np.where(f, np.hypot(st.x - 0.3, st.z - 0.15), np.inf)))
    st.rho[a] += eps
    iopt, ropt = sph._pack_options(nml)
    ax, az, drho, *_ = sph._api().evaluate_rates(st.x, st.z, st.u, st.w, st.rho, st.mass,
                                                 st.kind, st.nx, st.nz, st.depth, iopt,
                                                 ropt)
    return nml, st, a, drho


def test_molteni_pair_term_by_hand() -> None:
    eps = 1.0
    nml, st, a, drho = _lattice_rates("molteni", True, eps)
    ph, d = nml["physics"], nml["domain"]
    coef = 2.0 * ph["delta"] * d["h"] * sph.sound_speed(nml)
    r = np.hypot(st.x - st.x[a], st.z - st.z[a])
    near = (r > 0) & (r < 2.0 * d["h"])
    _, fk = sph._api().kernel_values(1, np.ascontiguousarray(r[near]), d["h"])
    expected_a = coef * eps * np.sum(fk * st.mass[near] / st.rho[near])
    expected_b = -coef * eps * fk * st.mass[a] / st.rho[a]
    assert expected_a < 0.0  # the denser particle loses density
    assert drho[a] == pytest.approx(expected_a, rel=1e-3)
    assert drho[near] == pytest.approx(expected_b, rel=1e-3)
    far = ~near & (np.arange(st.n) != a)
    assert np.max(np.abs(drho[far])) < 1e-9 * abs(expected_a)


def test_fourtakas_keeps_hydrostatic_state() -> None:
    nml, st, _, d_molteni = _lattice_rates("molteni", False)
    # fluid away from the side walls, whose particles above the water stay at rho0 (not the
    # hydrostatic law) and so feed the 'fourtakas_full' term (measured: 12 % of Molteni's)
    span = 2.0 * nml["domain"]["h"]
    f = (st.kind == 0) & (st.x > span) & (st.x < 0.6 - span)
    surface = f & (st.z > st.z[f].max() - 0.01)
    scale = np.max(np.abs(d_molteni[surface]))
    assert scale > 0.0
    # the Tait law's curvature over the depth, (1 - 1/gamma) rho0 g d / B = 6 %: the linear
    # hydrostatic difference is removed exactly, its second-order part only where x ~ 0
    ph = nml["physics"]
    curvature = (1.0 - 1.0 / ph["gamma"]) * ph["gamma"] * G * D / sph.sound_speed(nml) ** 2
    for dd in ("fourtakas", "fourtakas_full"):
        _, _, _, d_f = _lattice_rates(dd, False)
        top = np.max(np.abs(d_f[surface])) / scale
        worst = np.max(np.abs(d_f[f])) / np.max(np.abs(d_molteni[f]))
        print(f"{dd}: max |D| / Molteni's at the surface {top:.2e}, anywhere {worst:.3f} "
              f"(curvature bound {curvature:.3f})")
        assert top < 0.01
        assert worst < curvature


@pytest.fixture(scope="module")
def still_runs():  # four 4 s runs: about a minute
    out = {}
    for dd in ("none", "molteni", "fourtakas", "fourtakas_full"):
        out[dd] = sph.run("still_tank", overrides={"physics.density_diffusion": dd,
                                                   "numerics.filter_every": 0},
                          t_end=4.0, progress=False)
    return out


def _level_change(ds) -> float:
    eta = ds.eta.values
    return float(np.nanmean(eta[-1]) - np.nanmean(eta[0]))


@pytest.mark.slow
def test_still_tank_no_diffusion_drift(still_runs) -> None:
    for dd, ds in still_runs.items():
        last = ds.isel(time=-1)
        f = (last.kind == 0).values
        speed = np.hypot(last.u.values[f], last.w.values[f]).max()
        print(f"{dd}: level change {1e3 * _level_change(ds):+.2f} mm, max speed "
              f"{1e3 * speed:.1f} mm/s, removed {int(last.removed)}")
        assert int(last.removed) == 0
        if dd.startswith("fourtakas"):
            assert abs(_level_change(ds)) < 1e-3
            assert speed < 0.01 * np.sqrt(G * D)
    assert _level_change(still_runs["molteni"]) > 2e-3
