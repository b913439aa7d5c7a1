"""The headline metrics of two run-both folders side by side, with their difference in units
of the combined standard error (each metric's ``_uncertainty``, added in quadrature).

    python tools/metric_difference.py RUN_A RUN_B

Use it to read two runs of one case (one thread and two, two settings, two resolutions): a
difference of a few standard errors or less is within what the window's periods spread by;
breaking flows are chaotic, so round-off alone moves their metrics that much. Each folder's
comparison.nc is read as written (``python -m pywrap compare DIR`` remakes it).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from pywrap.io import read_netcdf

HEADLINE = ("phase_lag", "incident_height_separated", "reflection_coefficient",
            "incident_phase_lag_separated", "eta_rmse", "eta_bias", "eta_correlation",
            "mean_level_region", "height_bias", "x_breaking", "runup", "swash_range")
SHORELINE = ("runup", "swash_range")  # SPH values left out where its swash film is unresolved


def rows(a: xr.Dataset, b: xr.Dataset) -> list[tuple[str, float, float, float, float]]:
    """(label, value a, value b, combined standard error, |a - b| / that error) of every
    element of the headline metrics both hold."""
    out = []
    for name in HEADLINE:
        if name not in a or name not in b:
            continue
        va, vb = a[name], b[name]
        ua = a.get(name + "_uncertainty", xr.zeros_like(va) * np.nan)
        ub = b.get(name + "_uncertainty", xr.zeros_like(vb) * np.nan)
        for idx in np.ndindex(va.shape):
            label = name + "".join(f"[{va[d].values[i]}]" for d, i in zip(va.dims, idx,
                                                                        strict=True))
            unresolved = name in SHORELINE and "model" in va.dims and str(
                va.model.values[idx[va.dims.index("model")]]) == "sph" and not (
                int(a.get("sph_film_resolved", 1)) and int(b.get("sph_film_resolved", 1)))
            if unresolved:  # the table prints "not resolved": no physics to compare
                continue
            x, y = float(va.values[idx]), float(vb.values[idx])
            se = math.hypot(float(ua.values[idx]), float(ub.values[idx]))
            z = abs(x - y) / se if se > 0 else math.nan
            out.append((label, x, y, se, z))
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("run_a", type=Path)
    p.add_argument("run_b", type=Path)
    args = p.parse_args(argv)
    a = read_netcdf(args.run_a / "comparison.nc")
    b = read_netcdf(args.run_b / "comparison.nc")
    table = rows(a, b)
    print(f"{'metric':48}{'A':>11}{'B':>11}{'s.e.':>10}{'|A-B|/s.e.':>12}")
    for label, x, y, se, z in table:
        print(f"{label:48}{x:11.4g}{y:11.4g}{se:10.3g}{z:12.2f}")
    zs = np.array([r[4] for r in table if math.isfinite(r[4])])
    if zs.size:
        print(f"{zs.size} metrics: median |A-B|/s.e. {np.median(zs):.2f}, "
              f"{np.mean(zs <= 2):.0%} within 2 s.e., {np.mean(zs <= 3):.0%} within 3")
    return 0


if __name__ == "__main__":
    sys.exit(main())
