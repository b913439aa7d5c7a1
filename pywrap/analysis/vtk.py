"""ParaView files of a run folder: ``python -m pywrap export-vtk DIR``.

Writes, with meshio, into ``DIR/vtk/`` (or ``--out``):

- ``sph_NNNNN.vtu``, one per SPH output: every particle as a vertex, with every particle
  field of sph.nc (``u``, ``w``, ``rho``, ``p``, ``kind``, ``surface``, ``z`` from the floor)
  and the ``velocity`` vector (u, 0, w); ``sph.pvd`` lists them with their times;
- ``boussinesq_NNNNN.vtu``, one per Boussinesq snapshot: the model's grid x times its sigma
  levels as quadrilaterals, each node at z = bed + (1 + sigma) (depth + eta) (total depth
  clipped at 0 on dry land), with ``u_sigma`` at every node and the column fields ``eta``,
  ``u``, ``depth``, ``breaking``, ``wet``, ``nu_breaking``; ``boussinesq.pvd`` lists them.

The .vtu files are meshio's (binary, zlib); meshio has no writer of ParaView's .pvd
collections, so write_pvd writes that small XML file.

Both models share one frame, as in the paper's figures: x as in both models (the same point
0), y = 0, z above the still-water level (SPH: particle z - still_water_level). Open the
``.pvd`` files in ParaView (File > Open), which then steps through time.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path
from types import ModuleType
from xml.sax.saxutils import quoteattr

import numpy as np
import xarray as xr

from .. import io as pio
from ..errors import CaseError, require

SPH_FIELDS = ("u", "w", "rho", "p", "kind", "surface")
BOUS_COLUMN_FIELDS = ("eta", "u", "breaking", "wet", "nu_breaking")


def _meshio() -> ModuleType:
    return require("meshio", "vtk", "export-vtk")


def write_pvd(path: Path, files: Sequence[str], times: Sequence[float]) -> Path:
    """A ParaView collection (time series) of files (names relative to path's folder)."""
    rows = "\n".join(f'    <DataSet timestep="{float(t)!r}" group="" part="0" file={quoteattr(f)}/>'
                     for f, t in zip(files, times, strict=True))
    text = ('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" '
            f'byte_order="LittleEndian">\n  <Collection>\n{rows}\n  </Collection>\n'
            '</VTKFile>\n')
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)
    return path


def read_pvd(path: Path) -> list[tuple[float, str]]:
    """(time, file) of every entry of a .pvd collection."""
    import xml.etree.ElementTree as ET

    root = ET.parse(path).getroot()
    return [(float(d.get("timestep", "nan")), str(d.get("file"))) for d in root.iter("DataSet")]


def export_sph(sph: xr.Dataset, out: Path, progress: Callable[[int, int], None] | None = None
               ) -> Path:
    """One .vtu per SPH output and sph.pvd; returns the .pvd path."""
    meshio = _meshio()
    swl = float(sph.attrs.get("still_water_level", 0.0))
    n = sph.sizes["particle"]
    cells = [("vertex", np.arange(n, dtype=np.int64).reshape(-1, 1))]
    files = []
    times = sph.time.values
    for k in range(times.size):
        x = sph.x.values[k].astype(np.float64)
        z = sph.z.values[k].astype(np.float64)
        pts = np.column_stack([x, np.zeros(n), z - swl])
        data = {f: np.asarray(sph[f].values[k]) for f in SPH_FIELDS if f in sph}
        for f in ("kind", "surface"):
            if f in data:
                data[f] = data[f].astype(np.int32)
        data["z"] = z
        data["velocity"] = np.column_stack([sph.u.values[k], np.zeros(n), sph.w.values[k]])
        name = f"sph_{k:05d}.vtu"
        meshio.write_points_cells(out / name, pts, cells, point_data=data)
        files.append(name)
        if progress is not None:
            progress(k + 1, times.size)
    return write_pvd(out / "sph.pvd", files, times)


def boussinesq_mesh(bous: xr.Dataset, k: int) -> tuple[np.ndarray, np.ndarray,
                                                       dict[str, np.ndarray]]:
    """Nodes, quadrilaterals and point fields of Boussinesq snapshot k on the x-sigma grid."""
    x = bous.x.values
    sigma = bous.sigma.values if "sigma" in bous.coords else np.array([-1.0, 0.0])
    nx, ns = x.size, sigma.size
    depth = bous.depth.values
    eta = bous.eta.values[k].astype(np.float64)
    total = np.maximum(depth + eta, 0.0)
    z = -depth[:, None] + (1.0 + sigma[None, :]) * total[:, None]  # (nx, ns)
    pts = np.column_stack([np.repeat(x, ns), np.zeros(nx * ns), z.ravel()])
    i, j = np.meshgrid(np.arange(nx - 1), np.arange(ns - 1), indexing="ij")
    a = (i * ns + j).ravel()
    quads = np.column_stack([a, a + ns, a + ns + 1, a + 1]).astype(np.int64)
    data: dict[str, np.ndarray] = {}
    for f in BOUS_COLUMN_FIELDS:
        if f in bous:
            v = np.asarray(bous[f].values[k])
            v = v.astype(np.int32) if v.dtype.kind in "iub" else v.astype(np.float64)
            data[f] = np.repeat(v, ns)
    data["depth"] = np.repeat(depth, ns)
    if "u_sigma" in bous:
        data["u_sigma"] = bous.u_sigma.values[k].astype(np.float64).ravel()
    data["sigma"] = np.tile(sigma, nx)
    return pts, quads, data


def export_boussinesq(bous: xr.Dataset, out: Path,
                      progress: Callable[[int, int], None] | None = None) -> Path:
    """One .vtu per Boussinesq snapshot on its x-sigma grid and boussinesq.pvd."""
    meshio = _meshio()
    files = []
    times = bous.time.values
    for k in range(times.size):
        pts, quads, data = boussinesq_mesh(bous, k)
        name = f"boussinesq_{k:05d}.vtu"
        meshio.write_points_cells(out / name, pts, [("quad", quads)], point_data=data)
        files.append(name)
        if progress is not None:
            progress(k + 1, times.size)
    return write_pvd(out / "boussinesq.pvd", files, times)


def export(run_dir: str | os.PathLike[str], out: str | os.PathLike[str] | None = None,
           models: Sequence[str] = ("sph", "boussinesq"),
           progress: Callable[[str, int, int], None] | None = None) -> list[Path]:
    """Export the models' results found in run_dir; returns the .pvd files written."""
    _meshio()  # refused before anything is read or written
    run = Path(run_dir)
    found = [m for m in models if os.path.lexists(run / f"{m}.nc")]
    if not found:
        raise CaseError(f"{run}: no {' or '.join(f'{m}.nc' for m in models)} to export")
    results = {m: pio.read_results(run / f"{m}.nc", m) for m in found}  # each that model's
    dest = Path(out) if out is not None else run / "vtk"
    what = "export-vtk --out" if out is not None else "export-vtk's folder"
    if dest.exists() and not dest.is_dir():
        raise CaseError(f"{what} {str(dest)!r} exists and is not a folder; allowed: a folder "
                        "or a new name")
    try:
        dest.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise CaseError(f"{what} {str(dest)!r} cannot be made: {exc.strerror or exc}"
                        ) from None
    for m in found:  # what would be overwritten must be files
        for name in (f"{m}.pvd", f"{m}_{0:05d}.vtu"):
            if (dest / name).exists() and not (dest / name).is_file():
                raise CaseError(f"{str(dest / name)!r} is a folder, not a file; export-vtk "
                                "writes there: remove or rename it")
    written = []
    for m in found:
        ds = results[m]
        step = (lambda i, n, m=m: progress(m, i, n)) if progress is not None else None
        written.append((export_sph if m == "sph" else export_boussinesq)(ds, dest, step))
    return written
