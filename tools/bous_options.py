"""Write fortran/boussinesq/options.f90 from the option table pywrap/models/boussinesq/options.py
(``--check``: exit 1 if the file differs from what would be written)."""

from __future__ import annotations

import sys
from pathlib import Path

from pywrap.models.boussinesq import options

PATH = Path(__file__).resolve().parent.parent / "fortran" / "boussinesq" / "options.f90"


def main(argv: list[str]) -> int:
    text = options.fortran_module()
    if "--check" in argv:
        same = PATH.is_file() and PATH.read_text() == text
        print(f"{PATH}: {'up to date' if same else 'differs from the table; regenerate it'}")
        return 0 if same else 1
    PATH.write_text(text)
    print(f"wrote {PATH}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
