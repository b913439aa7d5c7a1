"""Free surface: eta(x) from the particles is exact on the initial lattice, ignores isolated
spray, and the surface particles are those with div r < 1.5 (Lee et al. 2008: div r = 2 in
the interior of a 2D fluid).
"""

from __future__ import annotations

import numpy as np
import pytest

from pywrap import sph
from pywrap.models.sph.geometry import FLUID


def _state():
    nml = sph.load_namelist("still_tank")
    return nml, sph.initial_state(nml)


def test_eta_of_lattice_and_spray() -> None:
    nml, st = _state()
    xg = sph.eta_grid(nml)
    eta, divr = sph.surface(st, nml, xg)
    assert np.max(np.abs(eta)) < 1e-5  # lattice: half-space level at d (kernel method)
    # isolated spray: two fluid particles 0.1 m above the surface
    for name in ("x", "z", "u", "w", "rho", "mass", "nx", "nz", "xr", "zr", "nxr", "nzr"):
        arr = getattr(st, name)
        extra = {"x": [0.30, 0.31], "z": [0.40, 0.40], "rho": [1000.0, 1000.0],
                 "mass": [arr[0]] * 2}.get(name, [0.0, 0.0])
        setattr(st, name, np.concatenate([arr, extra]))
    st.kind = np.concatenate([st.kind, np.array([FLUID, FLUID], np.int32)])
    eta2, _ = sph.surface(st, nml, xg)
    assert np.max(np.abs(eta2 - eta)) < 1e-12


def test_surface_particles() -> None:
    nml, st = _state()
    _, divr = sph.surface(st, nml, sph.eta_grid(nml))
    f = st.kind == FLUID
    top = f & (st.z > 0.28) & (st.x > 0.05) & (st.x < 0.55)  # the wall adds neighbours
    interior = f & (st.z < 0.2) & (st.z > 0.05) & (st.x > 0.1) & (st.x < 0.5)
    assert np.all(divr[top] < sph.SURFACE_DIVR)
    assert np.all(np.abs(divr[interior] - 2.0) < 0.05)


def test_eta_volume_lattice_and_mass() -> None:
    """eta_method 'volume': exact (1e-9 m) on the flat part of the initial lattices (the cubic
    B-spline of knot spacing dx is a partition of unity there) and on the slope (the floor
    keeps each column's own gap to the staircase of the lattice), within dx/2 rms in the
    last 3 cm of depth at the shoreline (the median gap there), and its integral over the
    tank is the fluid volume N m / rho0 (mass conservation) whatever the particles'
    arrangement."""
    for case, width in (("still_tank", 1), ("plane_beach", 1), ("sphysics_case3", 1),
                        ("plane_beach", 3)):  # a B-spline 3 dx wide is exact on it too
        nml = sph.load_namelist(case, {"output.eta_method": "volume",
                                       "output.eta_volume_width": width})
        st = sph.initial_state(nml)
        xg = sph.eta_grid(nml)
        eta, _ = sph.surface(st, nml, xg)
        geo = nml["geometry"]
        dx = nml["domain"]["dx"]
        f = st.kind == FLUID
        # the water starts at the paddle, or ahead of a piston-flap's extended one
        x_first = max(nml["wavemaker"]["x"], st.x[f & (st.z > st.z[f].max() - 1e-9)].min())
        inner = (xg > x_first + 0.03) & (xg < max(geo["fluid_x1"]) - 0.03)
        flat = inner & (xg < min(geo["beach_x0"] - 0.03, 0.97))
        slope = inner & (xg > geo["beach_x0"] + 0.03) & (
            sph.bed_height(xg, geo) < geo["still_water_level"] - 0.03)
        shore = inner & (sph.bed_height(xg, geo) >= geo["still_water_level"] - 0.03)
        assert np.max(np.abs(eta[flat])) < 1e-9, case
        if slope.any():
            assert np.max(np.abs(eta[slope])) < 1e-9, case
            assert np.sqrt(np.nanmean(eta[shore] ** 2)) < 0.5 * dx, case
        # scramble the particles by dx/3: the mass per length, not the arrangement, counts
        rng = np.random.default_rng(1)
        f = st.kind == FLUID
        st.x[f] += rng.uniform(-1, 1, f.sum()) * dx / 3
        st.z[f] += rng.uniform(-1, 1, f.sum()) * dx / 3
        floor = sph.fluid_floor(nml, xg)
        eta2, _ = sph.surface(st, nml, xg, floor=floor)
        depth = np.nan_to_num(eta2 + geo["still_water_level"] - floor)
        volume = np.sum(st.mass[f]) / nml["physics"]["rho0"]
        assert np.sum(depth) * (xg[1] - xg[0]) == pytest.approx(volume, rel=2e-4), case


def test_eta_volume_ignores_surface_disorder() -> None:
    """The still-tank surface layer lifted by dx/2 in every other column (a disordered surface
    with no change of mass): 'top' rises by dx/2, 'volume' does not move."""
    nml = sph.load_namelist("still_tank", {"output.eta_method": "volume"})
    st = sph.initial_state(nml)
    xg = sph.eta_grid(nml)
    dx = nml["domain"]["dx"]
    f = st.kind == FLUID
    top = f & (st.z > st.z[f].max() - 0.1 * dx) & (np.round((st.x - 0.5 * dx) / dx) % 2 == 0)
    st.z[top] += 0.5 * dx
    eta_v, _ = sph.surface(st, nml, xg)
    eta_t, _ = sph.surface(st, sph.load_namelist("still_tank", {"output.eta_method": "top"}), xg)
    inner = (xg > 0.1) & (xg < 0.5)
    assert np.max(np.abs(eta_v[inner])) < 1e-9
    assert np.min(eta_t[inner]) == pytest.approx(0.5 * dx)
