"""Format 2 of the models' results: the same names for the same things in sph.nc and
boussinesq.nc (time_gauge, x_gauge, run_status, format_version = 2), and the commands that
read results (status, compare, plot, export-vtk, animate, resume) still read format-1 files.
The namelists share t_end (time.t_end) and the output interval (output.dt_out)."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from pywrap import boussinesq, io, sph
from pywrap.__main__ import main
from pywrap.errors import CaseError


@pytest.fixture(scope="module")
def run_dir(gauged_run_both: Path) -> Path:
    """run-both on plane_beach for 1.5 s with gauges in both models, checkpointed
    (conftest); copied before it is changed."""
    return gauged_run_both


def as_format_1(ds, model: str):
    """A format-2 dataset with the names and status values pywrap wrote before format 2."""
    ds = ds.copy()
    ds.attrs = {k: v for k, v in ds.attrs.items() if k != "format_version"}
    if model == "sph":
        ds = ds.rename({"time_gauge": "time_g"})
        status = ds.attrs.pop("run_status")
        ds.attrs["status"] = "complete" if status == "completed" else status
    else:
        ds = ds.rename({"x_gauge": "x_station"})  # the coordinates attribute follows
    return ds


def test_both_models_name_the_same_things_alike(run_dir: Path) -> None:
    for model in ("sph", "boussinesq"):
        ds = io.read_netcdf(run_dir / f"{model}.nc")
        assert ds.attrs["format_version"] == 2
        assert ds.attrs["run_status"] == "completed"
        assert ds["eta_gauge"].dims == ("station", "time_gauge")
        np.testing.assert_allclose(ds["x_gauge"].values, [0.5, 1.5])
        with xr.open_dataset(run_dir / f"{model}.nc", decode_coords=False) as raw:
            assert raw["eta_gauge"].attrs["coordinates"] == "x_gauge station_name"
        assert "status" not in ds.attrs and "time_g" not in ds and "x_station" not in ds


def test_format_1_files_are_read_with_the_names_of_format_2(tmp_path: Path) -> None:
    ds = sph.run("still_tank", {"output.gauges_x": 0.3}, t_end=0.2, progress=False)
    old = as_format_1(ds, "sph")
    old.attrs["status"] = "stopped: sph: the time step fell below dt_min"
    io.write_netcdf(old, tmp_path / "sph.nc")
    back = io.read_netcdf(tmp_path / "sph.nc")
    assert back.attrs["format_version"] == 1  # the file's own version
    assert back.attrs["run_status"] == "failed: sph: the time step fell below dt_min"
    np.testing.assert_array_equal(back.time_gauge.values, ds.time_gauge.values)
    np.testing.assert_allclose(back.eta_gauge.values, ds.eta_gauge.values, rtol=1e-6)
    assert io.upgrade(back) is back  # no-op on what it has upgraded (and on format 2)


def test_every_command_reads_a_format_1_run_folder(run_dir: Path, tmp_path: Path,
                                                   capsys) -> None:
    old = tmp_path / "old"
    shutil.copytree(run_dir, old)
    for model in ("sph", "boussinesq"):
        ds = as_format_1(io.read_netcdf(run_dir / f"{model}.nc"), model)
        io.write_netcdf(ds, old / f"{model}.nc")
        with xr.open_dataset(old / f"{model}.nc", decode_coords=False) as raw:
            assert "format_version" not in raw.attrs
    (old / "comparison.nc").unlink()
    assert main(["status", str(old)]) == 0
    assert main(["compare", str(old)]) == 0
    a = io.read_netcdf(old / "comparison.nc")
    b = io.read_netcdf(run_dir / "comparison.nc")
    np.testing.assert_allclose(a.wave_height.values, b.wave_height.values, equal_nan=True)
    np.testing.assert_allclose(a.runup.values, b.runup.values)
    assert main(["plot", str(old)]) == 0
    assert main(["export-vtk", str(old)]) == 0
    assert main(["animate", str(old), "--format", "gif", "--every", "10"]) == 0
    assert (old / "animation_both.gif").is_file()
    capsys.readouterr()
    # resume continues the SPH half from its checkpoint (format 2 again); the Boussinesq
    # half, which already ran past 1.6 s on its own clock (the matched clock lead), is kept
    # in format 1 and compared with it
    (old / "comparison.nc").unlink()
    assert main(["resume", str(old), "--t-end", "1.6"]) == 0
    new = io.read_netcdf(old / "sph.nc")
    assert new.attrs["format_version"] == 2 and new.attrs["run_status"] == "completed"
    assert float(new.time[-1]) == pytest.approx(1.6)
    assert io.read_netcdf(old / "boussinesq.nc").attrs["format_version"] == 1
    assert io.read_netcdf(old / "comparison.nc").sizes["x"] == b.sizes["x"]


def test_t_end_and_output_interval_have_the_same_keys_in_both_namelists() -> None:
    nml = sph.load_namelist("still_tank", ["time.t_end=0.5", "output.dt_out=0.05"])
    assert (nml["output"]["t_end"], nml["output"]["dt_out"]) == (0.5, 0.05)
    _, nml = boussinesq.load_case("plane_beach", ["time.t_end=3", "output.dt_out=0.2"])
    assert (nml["time"]["t_end"], nml["output"]["dt_snapshot"]) == (3.0, 0.2)
    with pytest.raises(CaseError, match="time.t_end and output.t_end are the same setting"):
        sph.load_namelist("still_tank", {"time.t_end": 1.0, "output.t_end": 2.0})
