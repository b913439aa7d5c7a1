"""The short, coarse runs behind tests/reference/*.nc and how they are compared.

Used by tests/test_reference.py (rerun and compare) and tools/regenerate_reference.py
(rewrite the files on purpose). Each reference keeps only what is needed to catch a
change of the physics, so the files stay a few tens of kilobytes.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from pywrap import boussinesq, sph
from pywrap.analysis.compare import compare

REFERENCE_DIR = Path(__file__).resolve().parent / "reference"
T_END = 2.8  # two wave periods: the source ramp and the first waves on the flat bed
BOUSSINESQ_OVERRIDES = ["output.dt_snapshot=0.07", "output.dt_gauge=0.01"]
SPH_OVERRIDES = {"domain": {"dx": 0.02, "h": 0.026}}

# Tolerances, and why:
# - integers and grids are compared exactly;
# - Boussinesq fields: the model is deterministic (one thread, fixed operation order), so
#   only compiler or CPU differences can move them: 1e-9 m on eta, 1e-9 m/s on u;
# - SPH fields: two runs on this machine agree to 2e-14 m; the OpenMP force loop may sum
#   in another order on other thread counts and the particles amplify that over 2.8 s, so
#   1e-6 m on eta (5e-5 of the wave height) and 1e-6 relative on the energies;
# - comparison: derived from the above, 1e-6 m on lengths.
TOLERANCES = {
    "boussinesq": {"eta": 1e-9, "u": 1e-9, "eta_gauge": 1e-9, "shoreline_elevation": 1e-9},
    "sph": {"eta": 1e-6, "energy_kinetic": ("rel", 1e-6), "energy_potential": ("rel", 1e-6)},
    "comparison": {"wave_height": 1e-6, "mean_water_level": 1e-6, "x_breaking": 1e-9,
                   "eta": 1e-6},
}
# stored as float32 (precise to about 1e-9 m at these amplitudes, below the tolerances)
SINGLE = {"boussinesq": False, "sph": True, "comparison": True}
EXACT = {
    "boussinesq": ["x", "time", "wet", "breaking"],
    "sph": ["x_eta", "time", "removed"],
    "comparison": ["x", "time_compare"],
}


def run_sph(extra: dict | None = None) -> xr.Dataset:
    ov = {g: dict(v) for g, v in SPH_OVERRIDES.items()}
    for g, v in (extra or {}).items():
        ov.setdefault(g, {}).update(v)
    full = sph.run("plane_beach", ov, t_end=T_END)
    return full[["eta", "energy_kinetic", "energy_potential", "removed"]], full


def make(extra_b: list[str] | None = None, extra_s: dict | None = None) -> dict[str, xr.Dataset]:
    b_full = boussinesq.run("plane_beach", BOUSSINESQ_OVERRIDES + (extra_b or []), t_end=T_END)
    s_small, s_full = run_sph(extra_s)
    cmp = compare(b_full, s_full)
    # every 4th snapshot (0.28 s) and gauge sample (0.04 s) keep the file small
    b_small = b_full[["eta", "u", "wet", "breaking", "eta_gauge", "shoreline_elevation"]].isel(
        time=slice(None, None, 4), time_gauge=slice(None, None, 4))
    return {"boussinesq": b_small, "sph": s_small,
            "comparison": cmp[["eta", "wave_height", "mean_water_level", "x_breaking"]]}


def mismatches(name: str, new: xr.Dataset, ref: xr.Dataset) -> list[str]:
    """What differs between a fresh run and its reference beyond the tolerances."""
    out = []
    for v in EXACT[name]:
        a, b = np.asarray(new[v].values), np.asarray(ref[v].values)
        if a.dtype.kind == "f":  # grids and times: equal to float32 precision
            same = a.shape == b.shape and np.allclose(a, b, rtol=1e-6, atol=0.0)
        else:
            same = a.shape == b.shape and np.array_equal(a, b)
        if not same:
            out.append(f"{name}.{v}: not identical")
    for v, tol in TOLERANCES[name].items():
        a = np.asarray(new[v].values, dtype=float)
        b = np.asarray(ref[v].values, dtype=float)
        if a.shape != b.shape:
            out.append(f"{name}.{v}: shape {a.shape} != {b.shape}")
            continue
        if isinstance(tol, tuple):
            limit = tol[1] * np.maximum(np.abs(b), 1e-30)
        else:
            limit = np.full(b.shape, tol)
        ok = np.isclose(a, b, rtol=0.0, atol=0.0, equal_nan=True) | (np.abs(a - b) <= limit)
        if not ok.all():
            worst = float(np.nanmax(np.abs(a - b)))
            out.append(f"{name}.{v}: differs by up to {worst:.3g} (tolerance {tol})")
    return out
