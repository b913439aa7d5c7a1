"""The slots of the Boussinesq stepper's option arrays, ``iopt`` (integers) and ``ropt``
(reals) of fortran/boussinesq/api.f90 (``advance``), by the name of the ``make_model``
argument each one fills (fortran/boussinesq/model.f90); slot = position + 1.

This is the one table: fortran/boussinesq/options.f90 (named constants ``IOPT_<NAME>``,
``ROPT_<NAME>``, ``NIOPT``, ``NROPT``) is generated from it by
``python tools/fortran_options.py``, pywrap.boussinesq packs the arrays by these names, and
tests/test_boussinesq_options.py checks that the Fortran module, the unpacking and api.f90's
array sizes agree with it.
"""

from __future__ import annotations

from .. import option_table

IOPT = (
    "nonlinear", "bc_left", "bc_right", "breaking", "wetdry", "filter_every", "max_iter",
    "filter_order",
)
ROPT = (
    "dx", "dt", "g", "beta", "src_omega", "src_ramp", "cf", "delta_b", "eta_t_i", "eta_t_f",
    "tstar", "h_dry", "h_disp", "swash_visc", "froude_cap", "tol",
)


HEADER = (
    "Slots of the Boussinesq option arrays iopt and ropt (api.f90), by the make_model",
    "argument each fills. Generated from pywrap/models/boussinesq/options.py by",
    "tools/fortran_options.py: edit the table there, then regenerate",
    "(tests/test_boussinesq_options.py checks they agree).",
)


TABLE = option_table.OptionTable("boussinesq", "bous_options", HEADER, IOPT, ROPT)
pack = TABLE.pack  # iopt and ropt from values by name
fortran_module = TABLE.fortran_module  # the text of fortran/boussinesq/options.f90
