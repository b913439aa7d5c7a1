"""Small set-ups of the Boussinesq model for the physics tests (no case folder)."""

from __future__ import annotations

from typing import Any

import numpy as np
from conftest import read_csv  # noqa: F401  (the shared reader, for older imports)

from pywrap import boussinesq as pb
from pywrap.config import validate
from pywrap.models.boussinesq import config as bc


def flat_setup(length: float, dx: float, depth: float, **groups: dict[str, Any]):
    """A flat-bed flume x in [0, length] with walls, no forcing unless given."""
    nml: dict[str, dict[str, Any]] = {
        "grid": {"nx": int(round(length / dx)) + 1, "dx": dx, "x0": 0.0},
        "bathymetry": {"kind": "flat", "depth": depth},
        "wavemaker": {"kind": "none"},
        "sponge": {"width_left": 0.0, "width_right": 0.0},
        "breaking": {"enabled": False},
        "shoreline": {"enabled": False},
        "filter": {"every": 0},
        "output": {"dt_gauge": 1.0, "dt_snapshot": 1.0},  # the tests sample the state
    }
    for g, entries in groups.items():
        nml.setdefault(g, {}).update(entries)
    nml = validate(nml, bc.SCHEMA, "boussinesq")
    setup = pb.prepare(nml)
    return setup, pb.initial_state(setup)


def trapezoid_volume(setup, state) -> float:
    """Water volume per unit width with the trapezoid weights the scheme conserves."""
    w = np.ones_like(setup.x)
    w[0] = w[-1] = 0.5
    return float(np.sum(w * (setup.depth + state.eta)) * setup.dx)


def crest(x: np.ndarray, eta: np.ndarray) -> tuple[float, float]:
    """Crest position and height by a parabola through the highest three points."""
    i = int(np.argmax(eta))
    y0, y1, y2 = eta[i - 1 : i + 2]
    d = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)
    dx = x[1] - x[0]
    return float(x[i] + d * dx), float(y1 - 0.25 * (y0 - y2) * d)
