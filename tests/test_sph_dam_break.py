"""Dam break: surge-front position against the experiments.

References (tests/data, each file with its source header):
Koshizuka & Oka (1996) column L x 2L, Z/L against t sqrt(2g/L); Martin & Moyce (1952)
n^2 = 2 columns of width a = 1.125 in and 2.25 in, Z/a against t sqrt(2g/a) (digitised).
Criterion: within 10 % up to t sqrt(2g/L) = 2.5.
"""

from __future__ import annotations

import numpy as np
import pytest
import validation_cases


@pytest.fixture(scope="module")
def dam_break():
    return validation_cases.sph_dam_break_front()


@pytest.mark.parametrize("name", validation_cases.DAM_BREAK_FILES)
def test_surge_front(dam_break, name: str) -> None:
    _, _, err = dam_break.data["lab"][name]
    assert err.size >= 3
    print(name, "front errors (%):", np.round(100 * err, 1))
    check = dam_break.checks[validation_cases.DAM_BREAK_FILES.index(name)]
    assert check.value < check.bound
    assert int(dam_break.data["ds"].removed[-1]) == 0
