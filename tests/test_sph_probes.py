"""SPH probes (output.probes, output.dt_probe): Shepard-normalised kernel interpolation of
the fluid particles' pressure, velocity and density at fixed points.

References: hydrostatics p = rho0 g (d - z) in the tank at rest (criterion:
within 1 %); the wall-pressure record of the dam break of Buchner (2002) (tests/data, source
in its header) for the impact time on the downstream wall.
"""

from __future__ import annotations

import numpy as np
import pytest
import validation_cases
from conftest import STILL_TANK_PROBES

from pywrap import sph
from pywrap.__main__ import main
from pywrap.errors import CaseError

RHO0 = 1000.0


def test_hydrostatic_pressure_at_probes(still_tank_run) -> None:
    """still_tank (dx = 0.02 m, 2 s): the probe pressure, averaged over the second second
    (the acoustic ringing of the start), is rho0 g (d - z) within 1 %, in the middle of the
    tank and on its side wall (where only half the kernel holds fluid: Shepard-normalised),
    from 0.1 m (about 4h) below the surface down, at these probes and at the column of
    validation_cases.TANK_PROBES (measured -0.76 to +0.29 %, the lowest 2 cm above the bed).
    Nearer the surface the absolute error stays as small (6 Pa at z = 0.24 m, 0.2 % of
    rho0 g d) but is -1.09 % of the small local pressure; within 2h of it the kernel reaches
    into the air."""
    pts = STILL_TANK_PROBES  # four in the middle, one on the side wall, one in the air
    ds = still_tank_run
    check = validation_cases.sph_hydrostatic(ds).checks[0]  # every probe 4h or more deep
    print(f"hydrostatic probes: {check.quantity} {check.text}")
    assert check.value < check.bound
    late = ds.time_probe.values >= 1.0
    for i in range(len(pts) - 1):
        assert abs(float(np.mean(ds.u_probe.values[i, late]))) < 0.01  # at rest, m/s
        rho = float(np.mean(ds.rho_probe.values[i, late]))
        assert abs(rho - RHO0) < 0.02 * RHO0  # Tait: 1 % compression per 0.45 m at coef 10
    # a probe in the air above the water: no fluid within the kernel support
    assert np.all(ds.kernel_sum_probe.values[len(pts) - 1] == 0.0)
    assert np.all(np.isnan(ds.p_probe.values[len(pts) - 1]))
    # a probe in the fluid has the kernel sum of a full support, a wall probe about half
    assert abs(float(ds.kernel_sum_probe.values[2, -1]) - 1.0) < 0.03
    assert 0.4 < float(ds.kernel_sum_probe.values[4, -1]) < 0.6
    # every output by default
    np.testing.assert_array_equal(ds.time_probe.values, ds.time.values)


def test_dt_probe_samples_between_outputs_and_survives_resume(tmp_path) -> None:
    """dt_probe = dt_out / 4 gives four samples per output; a run stopped and resumed from
    its checkpoint has the same probe series as one run straight through."""
    over = {"output.probes": [0.3, 0.1], "output.dt_probe": 0.025, "output.t_end": 0.4}
    whole = sph.run("still_tank", over, progress=False)
    np.testing.assert_allclose(whole.time_probe.values, np.arange(17) * 0.025, atol=1e-12)
    assert whole.p_probe.dims == ("probe", "time_probe")
    first = tmp_path / "run"
    sph.run("still_tank", {**over, "output.t_end": 0.2}, out_dir=first, progress=False,
            checkpoint_every=1e9)
    resumed = sph.resume(first, t_end=0.4, progress=False)
    np.testing.assert_allclose(resumed.time_probe.values, whole.time_probe.values)
    np.testing.assert_allclose(resumed.p_probe.values, whole.p_probe.values, rtol=1e-9)


@pytest.mark.parametrize("override, word", [
    ({"output.probes": [0.3, 0.1, 0.2]}, "pairs"),
    ({"output.probes": [0.3, 0.9]}, "outside the domain"),
    ({"output.probes": [0.3, 0.1], "output.dt_probe": 0.5}, "dt_probe"),
])
def test_bad_probes_are_refused(override, word, tmp_path, capsys) -> None:
    with pytest.raises(CaseError, match=word):
        sph.load_namelist("still_tank", override)
    # on the command line: one line naming the parameter, before the folder is touched
    sets = [a for k, v in override.items()
            for a in ("--set", f"{k}={','.join(map(str, v)) if isinstance(v, list) else v}")]
    out = tmp_path / "run"
    assert main(["run-sph", "still_tank", *sets, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "output." in err and word in err, err
    assert not out.exists()


@pytest.mark.slow
def test_dam_break_impact_on_the_downstream_wall() -> None:
    """The dam_break case in Buchner's (2002) set-up (H = 0.6 m, column 2H, tank 5.366H),
    dx = H/48, the model's default artificial viscosity (alpha = 0.1; the case's 0.5 is for
    the narrower column of Koshizuka & Oka); a probe on the downstream wall at P1. The impact
    time, when p first exceeds 0.1 rho g H, is that of the laboratory record within 15 %:
    the arrival time is the front's travel of 3.37 H, and at this resolution the SPH front of
    dynamic boundaries runs late. Measured with SPHysics' defaults 2.766 against 2.478
    (+11.6 %); with only the tensile correction off +6.6 %, XSPH without wall particles
    +8.5 %, the single-evaluation symplectic step +7.8 %; at dx = H/30 later still. A probe
    off the wall, or alpha = 0.3 at H/60 (a run-up without impact), never crosses 0.1."""
    case = validation_cases.sph_wall_impact()
    check = case.checks[0]
    print(f"impact t (g/H)^0.5: model vs Buchner (2002) {check.text}")
    assert abs(check.value) < check.bound
    ds = case.data["ds"]
    assert int(ds.removed[-1]) == 0


@pytest.mark.parametrize("kernel", ["cubic", "gaussian", "quadratic"])
def test_probe_reaches_the_whole_kernel_support(kernel: str) -> None:
    """The probe's kernel sum over a lattice equals the direct sum of W V over every
    particle (kernel_values, no cut-off of ours): the reach is the kernel's own support."""
    from pywrap.models.sph import probes
    from pywrap.models.sph.config import KERNELS

    dx, h = 0.01, 0.013
    i = np.arange(-6, 7)
    X, Z = (a.ravel() for a in np.meshgrid(i * dx + 0.5, i * dx + 0.5))
    rho = np.full(X.size, 1000.0)
    mass = rho * dx * dx
    code = KERNELS.index(kernel) + 1
    out = probes.interpolate(X, Z, mass, rho, {"rho": rho}, np.zeros(X.size, dtype=np.int32),
                             np.array([[0.503, 0.498]]), code, h)
    w, _ = sph.fortran_api().kernel_values(code, np.hypot(X - 0.503, Z - 0.498), h)
    assert out["kernel_sum"][0] == pytest.approx(np.sum(w) * dx * dx, rel=1e-12)
