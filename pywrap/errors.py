"""Exceptions raised by pywrap; the Fortran error codes map onto them."""

from __future__ import annotations

import importlib
from types import ModuleType


class PywrapError(Exception):
    """Base class of every error pywrap raises on purpose."""


class CaseError(PywrapError, ValueError):
    """A case, namelist or override is invalid; raised before any computation."""


class SolverError(PywrapError, RuntimeError):
    """A solver stopped: unstable, not converged, non-finite or unphysical state."""


class MissingExtraError(PywrapError, ImportError):
    """A feature's optional dependency (an extra of the distribution) is not installed."""


def require(module: str, extra: str, feature: str) -> ModuleType:
    """Import `module`, an optional dependency of `feature`, or raise MissingExtraError with
    the one line that says how to install it (the distribution's `extra`)."""
    try:
        return importlib.import_module(module)
    except ImportError:
        raise MissingExtraError(f"{feature} needs {module}, which is not installed: "
                                f"pip install 'pywrap-waves[{extra}]'") from None


class DiskFullError(PywrapError, OSError):
    """A file of a run could not be written because its disk (or quota) is full.

    Raised as DiskFullError(errno.ENOSPC, message); str() is the message alone."""

    def __str__(self) -> str:
        return str(self.strerror) if self.strerror else super().__str__()


class RunInterruptedError(PywrapError):
    """A run stopped on SIGINT or SIGTERM after saving a checkpoint and its results."""

    def __init__(self, message: str, signum: int) -> None:
        super().__init__(message)
        self.signum = signum

    @property
    def exit_status(self) -> int:
        """The shell's convention for a process ended by a signal: 128 + its number."""
        return 128 + self.signum


# Fortran error codes (fortran/common/kinds.f90) -> short cause.
FORTRAN_CAUSES = {
    1: "invalid input",
    2: "unstable time step",
    3: "corrector did not converge",
    4: "non-finite value",
    5: "unphysical state",
}


def check_fortran(ierr: int, errmsg: bytes | str, model: str) -> None:
    """Raise SolverError when a Fortran routine returned a non-zero error code."""
    if ierr == 0:
        return
    text = errmsg.decode(errors="replace") if isinstance(errmsg, bytes) else str(errmsg)
    cause = FORTRAN_CAUSES.get(int(ierr), f"error code {ierr}")
    raise SolverError(f"{model}: {cause}: {text.strip()}")
