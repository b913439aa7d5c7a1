"""Wetting and drying of the Boussinesq model on a plane beach against the friction-limited
drainage of a thin film (kinematic-wave theory) and the lake at rest."""

import math

import numpy as np
import pytest
from bous_helpers import trapezoid_volume

from pywrap import boussinesq as pb
from pywrap.config import validate
from pywrap.models.boussinesq import config as bc

G, SLOPE, DEPTH, TOE, TOP = 9.81, 1.0 / 13.5, 0.18, 1.0, 3.75  # the paper's beach, its top wall
X_SHORE = TOE + DEPTH / SLOPE  # still shoreline, 3.43 m
CF, H_DRY = 0.013, 1.0e-3


def _beach():
    """The plane beach from x = 0.5 m (wall) to its top wall at 3.75 m, still water,
    bottom friction cf, the case's shoreline settings."""
    dx = 0.0125
    nml = validate({
        "grid": {"nx": int(round((TOP - 0.5) / dx)) + 1, "dx": dx, "x0": 0.5},
        "bathymetry": {"kind": "plane_beach", "depth": DEPTH, "slope": SLOPE,
                       "slope_x0": TOE},
        "physics": {"cf": CF},
        "time": {"dt": 2.5e-4},
        "wavemaker": {"kind": "none"},
        "sponge": {"width_left": 0.0, "width_right": 0.0},
        "boundaries": {"left": "wall", "right": "wall"},
        "shoreline": {"enabled": True, "h_dry": H_DRY},
        "output": {"dt_gauge": 1.0, "dt_snapshot": 1.0},
    }, bc.SCHEMA, "boussinesq")
    setup = pb.prepare(nml)
    return setup, pb.initial_state(setup)


def _volume_above_shore(setup, state) -> float:
    up = (setup.x > X_SHORE) & (state.wet == 1)
    return float(np.sum((setup.depth + state.eta)[up]) * setup.dx)


def test_a_film_on_the_dry_upper_beach_drains_in_the_friction_limited_time() -> None:
    """A 2.7 mm film laid on the dry beach above x = 3.51 m (below the top wall) runs down.
    Kinematic-wave theory with the model's friction law (g S = cf u |u| / D): the film
    flows at u = sqrt(g S D / cf), its depth signals travel at 1.5 u, so the water above the
    still shoreline (L = 0.32 m of beach) has drained to the drying depth h_dry once
    t_kin = L / (1.5 sqrt(g S h_dry / cf)) = 0.90 s have passed (the film starts at rest,
    which the theory neglects: the spin-up u / (g S) is 0.5 s). By 2 t_kin less than 5 %
    of the film is left above the shoreline. A film fed by the swash filter's mirror at the
    wall stayed at 2.4 mm and 97 % of its volume for ever, flowing at the Froude cap."""
    setup, state = _beach()
    v_still = trapezoid_volume(setup, state)
    film = setup.x > 3.51
    state.eta[film] = -setup.depth[film] + 2.7e-3
    state.wet[film] = 1
    v_film = _volume_above_shore(setup, state)
    t_kin = (TOP - X_SHORE) / (1.5 * math.sqrt(G * SLOPE * H_DRY / CF))
    assert t_kin == pytest.approx(0.90, abs=0.01)
    pb.advance(setup, state, round(2 * t_kin / setup.dt) * setup.dt)
    assert _volume_above_shore(setup, state) < 0.05 * v_film
    # the water went into the sea: the volume gained there is the film's, up to the water
    # the wetting of a cell creates (h_dry per cell, shoreline.f90): 26 cells of film
    gained = trapezoid_volume(setup, state) - v_still
    assert gained == pytest.approx(v_film, abs=26 * H_DRY * setup.dx)


def test_the_still_beach_stays_at_rest() -> None:
    """Still water on the beach with the shoreline's masks and the swash filter: lake at rest
    to round-off (the flux-form filter and the dry faces carry nothing)."""
    setup, state = _beach()
    pb.advance(setup, state, 2.0)
    wet = state.wet == 1
    assert np.abs(state.eta[wet]).max() < 1e-12
    assert np.abs(state.u).max() < 1e-12
    assert state.wet.sum() == int(np.sum(setup.depth > H_DRY))
