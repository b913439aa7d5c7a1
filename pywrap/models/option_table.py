"""Option tables of the Fortran steppers: a model's settings reach its ``api.f90`` as an
integer array ``iopt`` and a real array ``ropt``, slot = position in the model's table + 1.
Each model's ``options`` module holds its two tables; this module packs the arrays by name
and writes the Fortran module of named slots generated from the tables
(``python tools/fortran_options.py``); an ``OptionTable`` holds one model's."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np


def pack(model: str, iopt: Sequence[str], ropt: Sequence[str], ints: Mapping[str, int],
         reals: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """iopt and ropt from values by name (every slot given once, no other name)."""
    for table, values, kind in ((iopt, ints, "iopt"), (ropt, reals, "ropt")):
        if set(values) != set(table):
            extra, missing = set(values) - set(table), set(table) - set(values)
            raise ValueError(f"{model} {kind}: unknown {sorted(extra)}, "
                             f"missing {sorted(missing)}")
    return (np.array([ints[k] for k in iopt], dtype=np.int32),
            np.array([reals[k] for k in ropt], dtype=np.float64))


def fortran_module(name: str, header: Sequence[str], iopt: Sequence[str],
                   ropt: Sequence[str]) -> str:
    """The text of a Fortran module ``name`` of the named slots NIOPT, NROPT, IOPT_<NAME>,
    ROPT_<NAME>, under the comment lines ``header``."""
    lines = [f"! {line}" for line in header] + [
        f"module {name}",
        "  implicit none",
        "  private",
        f"  integer, parameter, public :: NIOPT = {len(iopt)}, NROPT = {len(ropt)}",
    ]
    for prefix, table in (("IOPT", iopt), ("ROPT", ropt)):
        for i, slot in enumerate(table, start=1):
            lines.append(f"  integer, parameter, public :: {prefix}_{slot.upper()} = {i}")
    lines.append(f"end module {name}")
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class OptionTable:
    """One model's two tables, with the name and header comment of its Fortran module."""

    model: str
    module: str
    header: Sequence[str]
    iopt: Sequence[str]
    ropt: Sequence[str]

    def pack(self, ints: Mapping[str, int],
             reals: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
        """iopt and ropt from values by name (every slot given once, no other name)."""
        return pack(self.model, self.iopt, self.ropt, ints, reals)

    def fortran_module(self) -> str:
        """The text of the model's fortran/<model>/options.f90."""
        return fortran_module(self.module, self.header, self.iopt, self.ropt)
