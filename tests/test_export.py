"""export-vtk (ParaView files read back with meshio) and animate (MP4 or GIF read back with
Pillow / ffprobe) on a short coarse run folder of both models."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import meshio
import numpy as np
import pytest
from conftest import coarse_sph_args
from PIL import Image

from pywrap import io
from pywrap.__main__ import main
from pywrap.analysis import vtk


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    """Both models' first 0.5 s of plane_beach (SPH at dx = 0.02 m) in one folder."""
    out = tmp_path_factory.mktemp("export") / "run"
    common = ["--t-end", "0.5", "--out", str(out), "--checkpoint-every", "0"]
    assert main(["run-boussinesq", *common, "--set", "output.dt_snapshot=0.05"]) == 0
    assert main(["run-sph", *common, *coarse_sph_args("")]) == 0
    return out


def test_export_vtk_writes_every_output_with_every_field(run_dir: Path, capsys) -> None:
    assert main(["export-vtk", str(run_dir)]) == 0
    assert "sph.pvd" in capsys.readouterr().out
    sph = io.read_netcdf(run_dir / "sph.nc")
    entries = vtk.read_pvd(run_dir / "vtk" / "sph.pvd")
    np.testing.assert_allclose([t for t, _ in entries], sph.time.values)
    swl = sph.attrs["still_water_level"]
    for k in (0, len(entries) - 1):
        m = meshio.read(run_dir / "vtk" / entries[k][1])
        assert m.points.shape == (sph.sizes["particle"], 3)
        np.testing.assert_allclose(m.points[:, 0], sph.x.values[k], rtol=1e-6)
        np.testing.assert_allclose(m.points[:, 2], sph.z.values[k] - swl, atol=1e-6)
        for f in ("u", "w", "rho", "p", "kind", "surface"):
            np.testing.assert_allclose(m.point_data[f], sph[f].values[k], rtol=1e-6,
                                       err_msg=f)
        np.testing.assert_allclose(m.point_data["velocity"][:, 2], sph.w.values[k], rtol=1e-6)
    bous = io.read_netcdf(run_dir / "boussinesq.nc")
    entries = vtk.read_pvd(run_dir / "vtk" / "boussinesq.pvd")
    np.testing.assert_allclose([t for t, _ in entries], bous.time.values)
    k = len(entries) - 1
    m = meshio.read(run_dir / "vtk" / entries[k][1])
    nx, ns = bous.sizes["x"], bous.sizes["sigma"]
    assert m.points.shape == (nx * ns, 3)
    assert m.cells_dict["quad"].shape == ((nx - 1) * (ns - 1), 4)
    top = m.points.reshape(nx, ns, 3)[:, -1, 2]  # sigma = 0: the surface where wet
    wet = bous.wet.values[k] == 1
    np.testing.assert_allclose(top[wet], bous.eta.values[k][wet], atol=1e-6)
    np.testing.assert_allclose(m.point_data["u_sigma"], bous.u_sigma.values[k].ravel(),
                               rtol=1e-6)
    np.testing.assert_allclose(m.point_data["eta"].reshape(nx, ns)[:, 0], bous.eta.values[k],
                               rtol=1e-6)


@pytest.mark.slow
def test_animate_gif_has_one_frame_per_output(run_dir: Path) -> None:
    assert main(["animate", str(run_dir), "--format", "gif", "--model", "both"]) == 0
    path = run_dir / "animation_both.gif"
    with Image.open(path) as im:
        assert im.n_frames == io.read_netcdf(run_dir / "sph.nc").sizes["time"]
    assert main(["animate", str(run_dir), "--format", "gif", "--model", "boussinesq",
                 "--every", "2"]) == 0
    with Image.open(run_dir / "animation_boussinesq.gif") as im:
        assert im.n_frames == (io.read_netcdf(run_dir / "boussinesq.nc").sizes["time"] + 1) // 2


@pytest.mark.slow  # the frames as in the GIF test, then ffmpeg
@pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="ffmpeg is not installed")
def test_animate_mp4_with_ffmpeg(run_dir: Path) -> None:
    assert main(["animate", str(run_dir), "--model", "sph", "--format", "mp4"]) == 0
    path = run_dir / "animation_sph.mp4"
    probe = shutil.which("ffprobe")
    if probe:
        frames = subprocess.run([probe, "-v", "error", "-count_frames", "-select_streams",
                                 "v:0", "-show_entries", "stream=nb_read_frames", "-of",
                                 "csv=p=0", str(path)], capture_output=True, text=True,
                                check=True).stdout.strip()
        assert int(frames) == io.read_netcdf(run_dir / "sph.nc").sizes["time"]
    else:
        assert path.stat().st_size > 1000


def test_animate_and_export_refuse_bad_input(tmp_path, run_dir: Path, capsys) -> None:
    assert main(["animate", str(tmp_path), "--model", "sph"]) == 2
    assert "sph.nc missing" in capsys.readouterr().err
    assert main(["animate", str(run_dir), "--t-start", "100"]) == 2
    assert "no output between" in capsys.readouterr().err
    assert main(["export-vtk", str(tmp_path)]) == 2
    assert "to export" in capsys.readouterr().err
