"""Mass transport in an SPH flume: the particles' drift over whole wave periods.

For an SPH result (sph.nc) the script follows every fluid particle over a whole number of
wave periods from each start time t0 and prints, at each station x (particles starting
within x +- half-width), the mean drift velocity (displacement over the elapsed time) in
bins of the particle's starting height above the bed over the local still-water depth d,
beside two theories of a closed flume of uniform depth for the local wave (its height H
fitted at the paddle period to the model's eta at x over the same time, its wavenumber k
from the linear dispersion relation at d): Stokes' inviscid drift less its return current
and Longuet-Higgins' (1953) viscous solution (pywrap.analysis.drift).

Both carry no net transport. The row's last column gives the particles' own net transport
per unit width (displacements times area m / rho, over the elapsed time and the station's
width) beside Q. Not a test: run it on a finished run, e.g.

    .venv/bin/python tools/sph_drift.py runs/plane_beach/sph.nc --x 0.6 1.5 2.0 2.5 \
        --t0 6 12 20
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from pywrap import io, linear_theory
from pywrap.analysis import matching
from pywrap.analysis.compare import SphGeometry, namelist_of
from pywrap.analysis.drift import BINS, drift, longuet_higgins, stokes_closed, stokes_transport


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("result", help="sph.nc of a run")
    ap.add_argument("--x", type=float, nargs="+", default=[0.6, 1.5, 2.0, 2.5],
                    help="stations (m)")
    ap.add_argument("--half-width", type=float, default=0.15, help="station half-width (m)")
    ap.add_argument("--t0", type=float, nargs="+", default=[6.0, 12.0, 20.0],
                    help="start times (s)")
    ap.add_argument("--periods", type=int, default=4, help="whole periods followed")
    args = ap.parse_args()
    ds = io.read_netcdf(args.result)
    nml = namelist_of(ds)
    geo = SphGeometry.of_namelist(nml)
    period, rho0, dx = float(nml["wavemaker"]["period"]), float(nml["physics"]["rho0"]), geo.dx
    t = np.asarray(ds.time.values, dtype=float)
    kind = ds.kind.values[0] if ds.kind.ndim == 2 else ds.kind.values
    fluid = kind == 0
    omega = 2.0 * math.pi / period
    edges = ", ".join(f"{a:g}-{b:g}" for a, b in zip(BINS[:-1], BINS[1:], strict=True))
    print(f"drift (mm/s) by starting height above the bed over d ({edges}): SPH, "
          "then inviscid (Stokes less return current), then Longuet-Higgins 1953; "
          "net transport SPH / Stokes Q (mm2/s)")
    mid = 1.0 - 0.5 * (np.array(BINS[:-1]) + np.array(BINS[1:]))  # mu at the bins' middles
    for t0 in args.t0:
        i0 = int(np.argmin(np.abs(t - t0)))
        i1 = int(np.argmin(np.abs(t - (t[i0] + args.periods * period))))
        if i1 <= i0 or abs(t[i1] - t[i0] - args.periods * period) > 0.51 * (t[1] - t[0]):
            print(f"t0 = {t0:g} s: the result ends before {args.periods} periods")
            continue
        elapsed = float(t[i1] - t[i0])
        x0, z0 = ds.x.values[i0][fluid], ds.z.values[i0][fluid]
        x1 = ds.x.values[i1][fluid]
        area = rho0 * dx * dx / ds.rho.values[i0][fluid]
        bed = geo.bed(x0)
        for xs in args.x:
            depth = geo.depth_at(xs)
            sel = np.abs(ds.x_eta.values - xs) <= 0.5 * dx
            eta = np.nanmean(ds.eta.values[i0:i1 + 1][:, sel], axis=1)
            height, _ = matching.fit_wave(t[i0:i1 + 1], eta, period)
            k = linear_theory.wavenumber(period, depth)
            a = 0.5 * height
            sph, net = drift(x0, z0, x1, area, elapsed, bed, depth, xs, args.half_width)
            inv = stokes_closed(mid, k, depth, a, omega)
            lh = longuet_higgins(mid, k, depth, a, omega)
            cells = " | ".join(" ".join(f"{1e3 * v:+6.2f}" for v in row)
                               for row in (sph, inv, lh))
            q = stokes_transport(k, depth, a, omega)
            print(f"t0 {t[i0]:5.1f} s, x {xs:4.2f} m, d {depth:.3f} m, H {1e3 * height:5.2f} mm:"
                  f" {cells} | {1e6 * net:+7.1f} / {1e6 * q:6.1f}")


if __name__ == "__main__":
    main()
