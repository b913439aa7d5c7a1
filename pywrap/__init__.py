"""pywrap: SPH and Boussinesq wave models in Fortran 90, driven from Python."""

__version__ = "0.1.0"

import importlib as _importlib
import importlib.abc as _abc
import importlib.util as _util
import sys as _sys
from typing import Any as _Any

from .threads import set_wait_policy

# Module names kept for code written against them: the user-facing pywrap.sph and
# pywrap.boussinesq (the models' drivers, in pywrap.models), and the old top-level
# names of the modules moved into pywrap.runtime, pywrap.analysis and pywrap.models.
# Each is the moved module itself (monkeypatching one patches the other).
MOVED = {
    "sph": "models.sph.model", "boussinesq": "models.boussinesq.model",
    "sph_config": "models.sph.config", "sph_geometry": "models.sph.geometry",
    "probes": "models.sph.probes", "boussinesq_config": "models.boussinesq.config",
    "session": "runtime.session", "checkpoint": "runtime.checkpoint",
    "runfolder": "runtime.runfolder", "progress": "runtime.progress",
    "compare": "analysis.compare", "plots": "analysis.plots", "matching": "analysis.matching",
    "animate": "analysis.animate", "vtk": "analysis.vtk",
}


class _MovedFinder(_abc.MetaPathFinder, _abc.Loader):
    """import pywrap.<old name> gives the module at its new place."""

    def find_spec(self, fullname: str, path: _Any = None, target: _Any = None) -> _Any:
        if fullname.startswith(__name__ + ".") and fullname[len(__name__) + 1:] in MOVED:
            return _util.spec_from_loader(fullname, self)
        return None

    def create_module(self, spec: _Any) -> _Any:
        return _importlib.import_module(f"{__name__}.{MOVED[spec.name[len(__name__) + 1:]]}")

    def exec_module(self, module: _Any) -> None:
        pass  # already executed at its new place


if not any(isinstance(f, _MovedFinder) for f in _sys.meta_path):
    _sys.meta_path.insert(0, _MovedFinder())


def __getattr__(name: str) -> _Any:
    """from pywrap import sph (and the other moved names) without importing them first."""
    if name in MOVED:
        return _importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


set_wait_policy()
