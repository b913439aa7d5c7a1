"""Helpers shared by the tests: the reference-data reader, the coarse SPH set-up, the
dam-break surge front, one still-tank run and one gauged run-both folder. The `slow` marker
is registered in pyproject.toml."""

from __future__ import annotations

import fcntl
import os
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

DATA = Path(__file__).resolve().parent / "data"

# Under pytest-xdist (`-n N`) the N workers share the cores: each worker's OpenMP runs (and
# the runs its subprocesses make) get cores / N threads, so that N workers of 2 threads do
# not contend for 2 cores. Set here, before any test imports the Fortran extensions
# (libgomp reads it once, when it loads).
if os.environ.get("PYTEST_XDIST_WORKER"):
    _workers = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
    os.environ["OMP_NUM_THREADS"] = str(max(1, len(os.sched_getaffinity(0)) // _workers))

# Coarse SPH resolution for the end-to-end tests of the plane_beach flume: dx = 0.02 m
# (2x the paper's) with h = 1.3 dx, the paper's ratio (9 fluid particles over the 0.18 m depth).
COARSE_SPH = {"domain.dx": 0.02, "domain.h": 0.026}


def coarse_sph_args(prefix: str = "sph.") -> list[str]:
    """COARSE_SPH as command-line overrides: ['--set', 'sph.domain.dx=0.02', ...]
    (prefix '' for run-sph, which takes keys without the model name)."""
    args: list[str] = []
    for key, value in COARSE_SPH.items():
        args += ["--set", f"{prefix}{key}={value}"]
    return args


def read_csv(path: Path | str) -> dict[str, np.ndarray]:
    """Columns of a reference CSV of tests/data: '#' source-header lines, one line of column
    names, then numbers (NaN allowed). Keys in file order."""
    path = Path(path)
    rows = [ln for ln in path.read_text().splitlines() if ln and not ln.startswith("#")]
    names = [n.strip() for n in rows[0].split(",")]
    data = np.array([[float(v) for v in r.split(",")] for r in rows[1:]])
    if data.ndim != 2 or data.shape[1] != len(names):
        raise ValueError(f"{path}: {len(names)} column names, rows of another width")
    return {name: data[:, j] for j, name in enumerate(names)}


def surge_front(ds, dx: float) -> np.ndarray:
    """Dam-break surge front per output time: the largest x of the fluid particles plus dx/2
    (the edge of the water a particle carries), as measured from the left wall."""
    x = ds.x.where(ds.kind == 0)
    return x.max("particle").values + 0.5 * dx


def paddle_only_state(nml: dict):  # -> pywrap.sph.State (imported late: conftest loads first)
    """The SPH state of nml's paddle particles and one fluid particle (the last, on the
    beach): the paddle's motion without the cost of the flume's fluid."""
    from pywrap import sph
    from pywrap.models.sph.geometry import FLUID, MOVING, Particles, build_particles

    p = build_particles(nml)
    keep = p.kind == MOVING
    keep[np.flatnonzero(p.kind == FLUID)[-1]] = True
    sub = Particles(x=p.x[keep], z=p.z[keep], kind=p.kind[keep], nx=p.nx[keep],
                    nz=p.nz[keep])
    return sph.initial_state(nml, sub)


def shared_folder(tmp_path_factory, name: str, make: Callable[[Path], None]) -> Path:
    """A folder that make(folder) fills once per test session, in the session's base
    temporary folder: with pytest-xdist, once for all the workers (the first to ask makes
    it under a lock; the others wait for it and read it)."""
    base = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        base = base.parent  # the workers' folders sit side by side in the session's
    out = base / name
    with (base / f"{name}.lock").open("w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        done = base / f"{name}.done"
        if not done.exists():
            make(out)
            done.touch()
    return out


@pytest.fixture(scope="session")
def gauged_run_both(tmp_path_factory) -> Path:
    """run-both on plane_beach for 1.5 s (one wave period and a bit; SPH at COARSE_SPH)
    with SPH gauges and a probe and Boussinesq gauges, checkpointed. Shared (by every
    xdist worker too): read it, or copy it before changing anything."""
    from pywrap.__main__ import main

    def make(out: Path) -> None:
        args = ["run-both", "--t-end", "1.5", "--out", str(out), *coarse_sph_args(),
                "--set", "sph.output.gauges_x=0.5,1.5", "--set", "sph.output.probes=0.5,0.1",
                "--set", "boussinesq.output.gauges_x=0.5,1.5"]
        assert main(args) == 0

    return shared_folder(tmp_path_factory, "gauged-run", make)


# probes of the still-tank run (x, z in m): four in the middle of the tank, one on its side
# wall, one in the air above the water
STILL_TANK_PROBES = [(0.3, 0.05), (0.3, 0.1), (0.3, 0.15), (0.3, 0.2), (0.0, 0.1), (0.3, 0.45)]


@pytest.fixture(scope="session")
def still_tank_run():
    """cases/still_tank as shipped (dx = 0.02 m, 2 s) with the validation's probes
    (validation_cases.TANK_PROBES: STILL_TANK_PROBES first). Shared by the hydrostatics
    tests: read it, do not change it."""
    import validation_cases

    return validation_cases.still_tank()
