"""``plot-sweep DIR METRIC``: a metric of sweep.nc against the swept keys."""

from __future__ import annotations

import itertools
import os
from pathlib import Path

import numpy as np
import xarray as xr

from ..errors import CaseError
from .results import NAME

MAX_LINES = 12


def _read(out: Path) -> xr.Dataset:
    path = out / NAME
    if not path.is_file():
        raise CaseError(f"{out} is not a sweep folder: no {NAME} (written by sweep)")
    try:
        with xr.open_dataset(path, engine="netcdf4", decode_times=False) as ds:
            return ds.load()
    except (OSError, ValueError, RuntimeError) as exc:
        raise CaseError(f"{path} is not a readable netCDF file: {exc}") from None


def _label(ds: xr.Dataset, da: xr.DataArray, dim: str, i: int) -> str:
    """A line's label: a gauge by its x, another coordinate by its value, else the index."""
    if dim == "station" and "x_gauge" in ds:
        return f"gauge x = {float(ds['x_gauge'].values[i]):g} m"
    if dim in da.coords:
        return f"{dim} = {da[dim].values[i]}"
    return f"{dim} = {i}"


def plot_sweep(out_dir: str | os.PathLike[str], metric: str,
               figure: str | os.PathLike[str] | None = None) -> Path:
    """Draw metric against the first swept key: one line per value of the other swept keys
    and of the metric's own small dimensions (station, model, region); a metric along x or
    time is drawn along that axis, one line per member. Returns the figure's path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    ds = _read(out)
    keys = str(ds.attrs.get("sweep_keys", "")).split()
    numeric = [v for v in ds.data_vars if ds[v].dtype.kind in "fiu"]
    if metric not in numeric:
        raise CaseError(f"sweep metric {metric!r} is not in {out / NAME}; allowed: "
                        + ", ".join(sorted(numeric)))
    da = ds[metric]
    sweep_dims = ["member"] if "member" in da.dims else [k for k in keys if k in da.dims]
    own = [d for d in da.dims if d not in sweep_dims]
    long_dims = [d for d in own if da.sizes[d] > MAX_LINES]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    units = da.attrs.get("units", "")
    label = f"{metric} ({units})" if units else metric
    if long_dims:  # H(x), a gauge record ...: along its axis, one line per member
        axis = long_dims[0]
        rest = [d for d in da.dims if d != axis]
        stacked = da.stack(line=rest) if rest else da.expand_dims(line=[0])
        for i in range(min(stacked.sizes["line"], MAX_LINES)):
            line = stacked.isel(line=i)
            name = ", ".join(f"{d}={line[d].values.item()}" for d in rest
                             if d in line.coords) or metric
            ax.plot(ds[axis].values if axis in ds.coords else np.arange(da.sizes[axis]),
                    line.values, label=name)
        ax.set_xlabel(axis)
    else:
        xdim = sweep_dims[0]
        xname = keys[0] if xdim == "member" else xdim
        x = ds[xname].values
        others = [d for d in da.dims if d != xdim]
        combos = list(itertools.product(*(range(da.sizes[d]) for d in others)))
        for combo in combos[:MAX_LINES]:
            sel = da.isel(dict(zip(others, combo, strict=True)))
            name = ", ".join(_label(ds, da, d, i)
                             for d, i in zip(others, combo, strict=True)) or metric
            order = np.argsort(x) if x.dtype.kind in "fiu" else np.arange(x.size)
            ax.plot(x[order], sel.values[order], "o-", label=name)
        ax.set_xlabel(ds[xname].attrs.get("override_key", xname))
    ax.set_ylabel(label)
    ax.set_title(f"{ds.attrs.get('title', 'sweep')}: {metric}")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    path = Path(figure) if figure else out / f"sweep_{metric}.png"
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
