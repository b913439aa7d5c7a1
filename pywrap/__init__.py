"""pywrap: SPH and Boussinesq wave models in Fortran 90, driven from Python."""

from importlib.metadata import version

__version__ = version("pywrap-waves")  # meson.build's project version, through the metadata

from .threads import set_wait_policy

set_wait_policy()
