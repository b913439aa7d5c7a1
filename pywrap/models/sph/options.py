"""The slots of the SPH stepper's option arrays, ``iopt`` (integers) and ``ropt`` (reals) of
fortran/sph/api.f90, by the name of the ``sph_settings`` component each one fills
(fortran/sph/types.f90, ``unpack_settings``); slot = position + 1.

This is the one table: fortran/sph/options.f90 (named constants ``IOPT_<NAME>``,
``ROPT_<NAME>``, ``NIOPT``, ``NROPT``) is generated from it by ``python tools/fortran_options.py``,
pack_options fills the arrays of a namelist by these names, and tests/test_fortran_options.py
checks that the Fortran module, the unpacking and api.f90's array sizes agree with it.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...linear_theory import wavemaker_transfer, wavenumber
from .. import option_table
from .config import (
    BOUNDARIES,
    DENSITY_DIFFUSIONS,
    FILTERS,
    INTEGRATORS,
    KERNELS,
    MDBC_SLIPS,
    RHO_OUTS,
    SEARCHES,
    VISCOSITIES,
    WALL_DENSITIES,
    WAVEMAKERS,
    absorption_window,
)
from .namelist import sound_speed

IOPT = (
    "kernel", "boundary", "integrator", "search", "sps", "filter_every", "verlet_every",
    "wm_kind", "filter_kind", "viscosity", "tensile", "dbc_every", "dbc_floor", "dd_kind",
    "wm_absorb", "wall_density", "mdbc_slip", "mdbc_corrector", "rho_out", "no_penetration",
)
ROPT = (
    "h", "dx", "rho0", "c0", "gamma", "g", "alpha_visc", "beta_visc", "nu", "nu_wall",
    "cs_sps", "ci_sps", "eps_xsph", "cfl", "dt_fixed", "xmin", "xmax", "zmin", "zmax", "h_swl",
    "z_swl", "rho_band", "wm_stroke", "wm_omega", "wm_phase", "wm_ramp", "wm_hinge_x",
    "wm_hinge_z", "dt_initial", "wm_paddle_z", "skin", "dd_delta", "wm_absorb_gain",
    "wm_absorb_tau", "wm_absorb_window", "visco_bound", "wm_absorb_start", "wm_absorb_offset",
    "wm_absorb_lag",
)


HEADER = (
    "Slots of the SPH option arrays iopt and ropt (api.f90), by the sph_settings component",
    "each fills. Generated from pywrap/models/sph/options.py by tools/fortran_options.py: edit",
    "the table there, then regenerate (tests/test_fortran_options.py checks they agree).",
)


TABLE = option_table.OptionTable("sph", "sph_options", HEADER, IOPT, ROPT)
pack = TABLE.pack  # iopt and ropt from values by name
fortran_module = TABLE.fortran_module  # the text of fortran/sph/options.f90


def pack_options(nml: dict[str, dict[str, Any]]) -> tuple[np.ndarray, np.ndarray]:
    """iopt/ropt arrays of fortran/sph/api.f90, packed by slot name (pywrap.models.sph.options)."""
    d, geo, ph, nu, wm = (nml[k] for k in ("domain", "geometry", "physics", "numerics",
                                           "wavemaker"))
    ints = {
        "kernel": KERNELS.index(ph["kernel"]) + 1,
        "boundary": BOUNDARIES.index(ph["boundary"]) + 1,
        "integrator": INTEGRATORS.index(nu["integrator"]) + 1,
        "search": SEARCHES.index(nu["search"]) + 1,
        "sps": int(ph["sps"]),
        "filter_every": nu["filter_every"],
        "verlet_every": nu["verlet_every"],
        "wm_kind": WAVEMAKERS.index(wm["kind"]),
        "filter_kind": FILTERS.index(nu["density_filter"]) + 1,
        "viscosity": VISCOSITIES.index(ph["viscosity"]) + 1,
        "tensile": int(ph["tensile_correction"]),
        "wall_density": WALL_DENSITIES.index(ph["wall_density"]),
        "mdbc_slip": MDBC_SLIPS.index(ph["mdbc_slip"]) + 1,
        "mdbc_corrector": int(ph["mdbc_corrector"]),
        "dbc_every": nu["dbc_every"],
        "dbc_floor": int(ph["dbc_floor"]),
        "dd_kind": DENSITY_DIFFUSIONS.index(ph["density_diffusion"]),
        "wm_absorb": int(wm["absorption"] != "none"),
        "rho_out": RHO_OUTS.index(nu["rho_out"]),
        "no_penetration": int(ph["mdbc_no_penetration"]),
    }
    c0 = sound_speed(nml)
    margin = 2.0 * d["dx"]
    gain, tau, window, offset, lag = _absorption_options(nml)
    reals = {
        "h": d["h"], "dx": d["dx"], "rho0": ph["rho0"], "c0": c0, "gamma": ph["gamma"],
        "g": ph["g"], "alpha_visc": ph["alpha_visc"], "beta_visc": ph["beta_visc"],
        "nu": ph["nu"], "nu_wall": ph["nu_wall"], "cs_sps": ph["cs_sps"],
        "ci_sps": ph["ci_sps"], "eps_xsph": ph["eps_xsph"], "cfl": nu["cfl"],
        "dt_fixed": nu["dt_fixed"],
        "xmin": d["xmin"] - 4 * margin, "xmax": d["xmax"] + 4 * margin,
        "zmin": d["zmin"] - 4 * margin, "zmax": d["zmax"] + margin,
        "h_swl": ph["h_swl"], "z_swl": geo["still_water_level"], "rho_band": nu["rho_band"],
        "wm_stroke": wm["stroke"], "wm_omega": 2.0 * math.pi / wm["period"],
        "wm_phase": wm["phase"], "wm_ramp": wm["ramp_time"], "wm_hinge_x": wm["x"],
        "wm_hinge_z": geo["bed_z"] - (wm["flap_length"] if wm["kind"] == "piston_flap"
                                      else wm["hinge_depth"]),
        "dt_initial": nu["dt_initial"], "wm_paddle_z": geo["bed_z"] + wm["paddle_swl"],
        "skin": nu["neighbour_skin"], "dd_delta": ph["delta"],
        "wm_absorb_gain": gain, "wm_absorb_tau": tau, "wm_absorb_window": window,
        "visco_bound": ph["visco_bound_factor"], "wm_absorb_start": wm["absorption_start"],
        "wm_absorb_offset": offset, "wm_absorb_lag": lag,
    }
    return pack(ints, reals)


def _absorption_options(nml: dict[str, dict[str, Any]]) -> tuple[float, ...]:
    """Gain omega/(H/S), drift time scale, window width and distance from the paddle line
    and the target wave's travel time x_m/c to the window's centre x_m of the active
    absorption (fortran/sph/wave_absorption.f90); H/S of the paddle and the phase speed
    c = omega/k at the design period."""
    wm, ph = nml["wavemaker"], nml["physics"]
    omega = 2.0 * math.pi / wm["period"]
    depth = nml["geometry"]["still_water_level"] - nml["geometry"]["bed_z"]
    gain = 1.0
    if wm["absorption"] != "none":
        # the piston-flap's profile is a flap's with its pivot flap_length below the bed
        # (the correction is applied at the still-water level in that shape)
        flap = wm["kind"] == "piston_flap"
        gain = omega / wavemaker_transfer("flap" if flap else wm["kind"], wm["period"], depth,
                                          wm["flap_length"] if flap else wm["hinge_depth"],
                                          ph["g"])
    tau = wm["absorption_drift_time"] or 5.0 * wm["period"]
    window, offset = absorption_window(wm, nml["domain"]["dx"])
    k = wavenumber(wm["period"], depth, ph["g"])
    x_m = offset + 0.5 * window
    return gain, tau, window, offset, x_m * k / omega
