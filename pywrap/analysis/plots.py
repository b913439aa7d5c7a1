"""Figures of a run folder: the paper's Figs. 8 and 9 and the comparison plots.

Each function takes datasets (as written by the runs and by ``compare``) and a
path, draws with matplotlib's non-interactive backend and returns the path.
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from .compare import SphGeometry  # noqa: E402

FIGURES = ("fig8_snapshots.png", "fig9_overlay.png", "wave_height_setup.png",
           "gauges.png", "velocity_profiles.png")


def _bed_line(ax, x: np.ndarray, bed: np.ndarray) -> None:
    ax.fill_between(x, bed, bed.min() - 0.02, color="0.75", lw=0)
    ax.plot(x, bed, color="0.35", lw=1)


def _nearest(ds: xr.Dataset, t: float) -> int:
    return int(np.argmin(np.abs(ds.time.values - t)))


def fig8_snapshots(bous: xr.Dataset, sph: xr.Dataset, cmp: xr.Dataset, path: Path) -> Path:
    """Paper Fig. 8: SPH particles coloured by speed with their eta line (left) and the
    Boussinesq eta (right) at the compared times."""
    geo = SphGeometry.of(sph)
    times = cmp.time_compare.values
    fig, axes = plt.subplots(len(times), 2, figsize=(12, 2.6 * len(times)), squeeze=False,
                             sharex=True, sharey=True)
    x = cmp.x.values
    bed = cmp.bed_elevation.values
    speed_max = 0.0
    for t in times:
        k = _nearest(sph, t)
        fluid = sph.kind.values[k] == 0
        speed = np.hypot(sph.u.values[k], sph.w.values[k])[fluid]
        speed_max = max(speed_max, float(np.nanpercentile(speed, 99)) if speed.size else 0.0)
    for i, t in enumerate(times):
        ax_s, ax_b = axes[i]
        k = _nearest(sph, t)
        fluid = sph.kind.values[k] == 0
        wall = sph.kind.values[k] > 0
        speed = np.hypot(sph.u.values[k], sph.w.values[k])
        sc = ax_s.scatter(sph.x.values[k][fluid], sph.z.values[k][fluid] - geo.still_water_level,
                          c=speed[fluid], s=1.0, cmap="viridis", vmin=0, vmax=speed_max or 1)
        ax_s.scatter(sph.x.values[k][wall], sph.z.values[k][wall] - geo.still_water_level,
                     s=1.0, color="k")
        ax_s.plot(sph.x_eta.values, sph.eta.values[k], color="C3", lw=1, label="SPH eta")
        ax_s.set_title(f"SPH, t = {sph.time.values[k]:.2f} s")
        _bed_line(ax_b, x, bed)
        ax_b.plot(x, cmp.eta.sel(model="boussinesq").values[i], color="C0", lw=1.5)
        ax_b.set_title(f"Boussinesq, t = {t:.2f} s")
        for ax in (ax_s, ax_b):
            ax.set_ylabel("z above still water (m)")
            ax.axhline(0.0, color="0.6", lw=0.5, ls=":")
    for ax in axes[-1]:
        ax.set_xlabel("x (m)")
    # the water column and a margin above the highest crest; the walls rise further
    top = float(np.nanmax(np.abs(cmp.eta.values))) if np.isfinite(cmp.eta.values).any() else 0.02
    axes[0, 0].set_ylim(float(bed.min()) - 0.03, 3.0 * top + 0.02)
    fig.colorbar(sc, ax=axes[:, 0].tolist(), label="SPH particle speed (m/s)", shrink=0.8)
    tp = cmp.attrs.get("sea_peak_period")
    fig.suptitle("Regular waves on a plane beach (paper Fig. 8)" if tp is None else
                 f"An irregular sea on a plane beach (peak period {tp:g} s): snapshots")
    return _save(fig, path)


def fig9_overlay(cmp: xr.Dataset, path: Path) -> Path:
    """Paper Fig. 9: both eta at the first compared time on one axis, with the bed."""
    fig, ax = plt.subplots(figsize=(10, 3.5))
    x = cmp.x.values
    _bed_line(ax, x, cmp.bed_elevation.values)
    t = float(cmp.time_compare.values[0])
    ax.plot(x, cmp.eta.sel(model="sph").values[0], color="C3", label="SPH")
    ax.plot(x, cmp.eta.sel(model="boussinesq").values[0], color="C0", label="Boussinesq")
    ax.axhline(0.0, color="0.6", lw=0.5, ls=":")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("eta above still water (m)")
    ax.set_ylim(max(-0.05, float(cmp.bed_elevation.min()) - 0.005), None)
    method = cmp.attrs.get("match_method", "none")
    matched = "not matched" if method == "none" else f"matched ({method})"
    ax.set_title(f"SPH and Boussinesq free surface at t = {t:.2f} s (paper Fig. 9); "
                 f"incident wave {matched}", fontsize=10)
    ax.legend()
    return _save(fig, path)


def wave_height_setup(cmp: xr.Dataset, path: Path) -> Path:
    """H(x) and the mean water level of both models, breaking points marked."""
    fig, (ax_h, ax_m) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    x = cmp.x.values
    for m, color in (("boussinesq", "C0"), ("sph", "C3")):
        ax_h.plot(x, cmp.wave_height.sel(model=m) * 1e3, color=color, label=m)
        ax_m.plot(x, cmp.mean_water_level.sel(model=m) * 1e3, color=color, label=m)
        xb = float(cmp.x_breaking.sel(model=m))
        for ax in (ax_h, ax_m):
            ax.axvline(xb, color=color, ls="--", lw=0.8)
    ax_h.set_ylabel("wave height H (mm)")
    ax_m.set_ylabel("mean water level (mm)")
    ax_m.axhline(0.0, color="0.6", lw=0.5)
    ax_m.set_xlabel("x (m)")
    ax_h.legend()
    ax_h.set_title(f"Wave height and set-up over {cmp.attrs['window']} (dashed: breaking point)")
    return _save(fig, path)


def gauges(bous: xr.Dataset, sph: xr.Dataset, cmp: xr.Dataset, path: Path) -> Path:
    """eta time series of both models at the comparison stations."""
    st = cmp.station.values
    fig, axes = plt.subplots(st.size, 1, figsize=(10, 2.0 * st.size), sharex=True,
                             squeeze=False)
    keep = bous.wet.astype(bool)
    for ax, xs in zip(axes[:, 0], st, strict=True):
        eb = bous.eta.where(keep).sel(x=xs, method="nearest")
        es = sph.eta.sel(x_eta=xs, method="nearest")
        ax.plot(bous.time, eb * 1e3, color="C0", label="Boussinesq")
        ax.plot(sph.time, es * 1e3, color="C3", label="SPH")
        ax.set_ylabel("eta (mm)")
        ax.set_title(f"x = {xs:g} m", fontsize=9)
    axes[0, 0].legend(loc="upper left")
    axes[-1, 0].set_xlabel("t (s)")
    return _save(fig, path)


def velocity_profiles(cmp: xr.Dataset, path: Path) -> Path:
    """u on sigma levels at the stations and compared times: Boussinesq vertical structure
    against SPH particles binned on the same levels."""
    st = cmp.station.values
    nt = cmp.sizes["time_compare"]
    fig, axes = plt.subplots(1, st.size, figsize=(3.5 * st.size, 4), sharey=True,
                             squeeze=False)
    sigma = cmp.sigma.values
    for j, ax in enumerate(axes[0]):
        for i in range(nt):
            ax.plot(cmp.u_sigma.sel(model="boussinesq").values[i, j], sigma, color=f"C{i}",
                    label=f"Boussinesq {cmp.time_compare.values[i]:.2f} s")
            ax.plot(cmp.u_sigma.sel(model="sph").values[i, j], sigma, "o", ms=3,
                    color=f"C{i}", label=f"SPH {cmp.time_compare.values[i]:.2f} s")
        ax.set_title(f"x = {st[j]:g} m")
        ax.set_xlabel("u (m/s)")
    axes[0, 0].set_ylabel("sigma (-1 bed, 0 surface)")
    axes[0, -1].legend(fontsize=7)
    return _save(fig, path)


def all_figures(bous: xr.Dataset, sph: xr.Dataset, cmp: xr.Dataset,
                folder: str | os.PathLike[str]) -> list[Path]:
    """Every figure of a run folder; returns their paths."""
    out = Path(folder)
    return [
        fig8_snapshots(bous, sph, cmp, out / FIGURES[0]),
        fig9_overlay(cmp, out / FIGURES[1]),
        wave_height_setup(cmp, out / FIGURES[2]),
        gauges(bous, sph, cmp, out / FIGURES[3]),
        velocity_profiles(cmp, out / FIGURES[4]),
    ]


def _save(fig, path: Path) -> Path:
    path = Path(path)
    tmp = path.with_name(path.stem + ".tmp.png")
    fig.savefig(tmp, dpi=110, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)
    return path
