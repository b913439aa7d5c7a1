"""Write each model's Fortran module of named option slots (fortran/<model>/options.f90)
from its option table (pywrap/models/<model>/options.py); ``--check``: exit 1 if a file
differs from what would be written."""

from __future__ import annotations

import sys
from pathlib import Path

from pywrap.models.boussinesq import options as bous_options
from pywrap.models.sph import options as sph_options

FORTRAN = Path(__file__).resolve().parent.parent / "fortran"
TABLES = {"sph": sph_options, "boussinesq": bous_options}


def main(argv: list[str]) -> int:
    status = 0
    for model, table in TABLES.items():
        path = FORTRAN / model / "options.f90"
        text = table.fortran_module()
        if "--check" in argv:
            same = path.is_file() and path.read_text() == text
            print(f"{path}: {'up to date' if same else 'differs from the table; regenerate it'}")
            status |= 0 if same else 1
        else:
            path.write_text(text)
            print(f"wrote {path}")
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
