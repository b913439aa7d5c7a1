"""Breaking, setup and run-up against laboratory and analytic data.

References:
- Hansen & Svendsen (1979) case 031041 (T = 3.33 s, H = 0.041 m, d = 0.36 m,
  1:34.26 slope): measured H(x) and mean water level, tests/data/
  hansen_svendsen_1979_case031041_H_setup.csv.
- Synolakis (1987) analytic run-up of a solitary wave H/d = 0.019 on a 1:19.85
  beach (NTHMP benchmark 1): R/d = 0.0909, tests/data/
  synolakis_bp1_analytical_profiles_Hd0.019.csv.
"""

from pathlib import Path

import numpy as np
import pytest
import validation_cases
from conftest import read_csv

from pywrap import boussinesq as pb
from pywrap.analysis.harmonics import harmonic_heights as window_heights

DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="module")
def hansen_svendsen():
    return validation_cases.bous_hansen_svendsen()


def test_hansen_svendsen_wave_height_rms_within_10_percent(hansen_svendsen) -> None:
    check = hansen_svendsen.check("RMS H error over H0")
    assert check.value <= check.bound


def test_hansen_svendsen_breaking_point_within_one_wavelength(hansen_svendsen) -> None:
    check = hansen_svendsen.check("breaking point")  # bound: the offshore wavelength, 5.9 m
    assert abs(check.value) < check.bound


def test_hansen_svendsen_set_down_then_set_up(hansen_svendsen) -> None:
    # Longuet-Higgins & Stewart (1964): the mean level falls seaward of breaking
    # and rises shoreward of it; the lab shows -1.7 mm and then +2.1 mm.
    x, mwl, lab = (hansen_svendsen.data[k] for k in ("x", "mwl", "lab"))
    model = np.interp(lab["x_m"], x, mwl)
    i_break = int(np.argmax(lab["H_m"]))
    assert model[: i_break + 1].min() < -0.5e-3
    assert model[-1] > 0.5e-3
    assert np.sign(model[-1]) == np.sign(lab["setup_m"][-1])
    assert np.argmin(model) < len(model) - 1


def test_synolakis_maximum_runup_within_10_percent() -> None:
    case = validation_cases.bous_synolakis()
    assert case.data["r_ref"] == pytest.approx(0.0909, abs=1e-4)
    check = case.checks[0]
    assert abs(check.value) <= check.bound


def _lab_runup_law() -> tuple[float, float, float]:
    """R/d = a (H/d)^b fitted to Synolakis' breaking runs (H/d > 0.045), and the largest
    relative deviation of a laboratory run from it."""
    lab = read_csv(DATA / "synolakis_1987_lab_runup.csv")
    brk = lab["H_over_d"] > 0.045
    b, log_a = np.polyfit(np.log(lab["H_over_d"][brk]), np.log(lab["R_over_d"][brk]), 1)
    res = np.log(lab["R_over_d"][brk]) - (log_a + b * np.log(lab["H_over_d"][brk]))
    return float(np.exp(log_a)), float(b), float(np.abs(res).max())


@pytest.mark.parametrize("h_over_d", [0.05, 0.1, 0.2, 0.3])
def test_breaking_solitary_runup_against_synolakis_lab(h_over_d: float) -> None:
    # Synolakis (1987) laboratory run-up on the 1:19.85 beach; breaking above H/d = 0.045.
    # The fit of the 45 breaking runs, R/d = 1.08 (H/d)^0.57 (Synolakis: 1.109 (H/d)^0.582),
    # leaves at most 5.7 % between a run and the law. The model (dx = 0.05 d, no bottom
    # friction) runs 3-9 % above it. Without the eddy viscosity, or without the Froude cap,
    # or with dispersion switched off under crests above 0.8 h, these runs stop (t = 4.6-9.7 s).
    a, b, scatter = _lab_runup_law()
    assert a == pytest.approx(1.08, abs=0.01) and scatter < 0.06
    half = np.arccosh(np.sqrt(20.0)) / np.sqrt(0.75 * h_over_d)
    ds = pb.run("synolakis_runup", [f"wavemaker.a0={h_over_d}",
                                    f"wavemaker.x_crest={-19.85 - half}"])
    assert float(ds.time[-1]) == pytest.approx(25.0)
    assert ds.attrs["h_dispersion"] == pytest.approx(0.1)  # the default, 0.1 d
    assert int(ds.breaking.max()) == 1  # Kennedy et al.'s breaking flag rose
    r_model = float(ds.shoreline_elevation.max())  # d = 1 m
    assert r_model == pytest.approx(a * h_over_d**b, rel=0.10)


def test_plane_beach_resolved_variant_is_the_paper_case_on_a_finer_grid() -> None:
    from pywrap import cases

    base, nml = pb.load_case("plane_beach")
    var, fine = pb.load_case("plane_beach@resolved")
    assert var.name == "plane_beach@resolved" and var.folder == base.folder
    assert fine["grid"]["dx"] == pytest.approx(nml["grid"]["dx"] / 4)
    assert fine["time"]["dt"] == pytest.approx(nml["time"]["dt"] / 4)
    # the filter acts at the same time interval; the physics is the paper's
    assert fine["filter"]["every"] * fine["time"]["dt"] == pytest.approx(
        nml["filter"]["every"] * nml["time"]["dt"])
    for group in ("bathymetry", "physics", "wavemaker", "sponge", "breaking", "shoreline"):
        assert fine[group] == nml[group]
    # models without a variant namelist keep their own
    assert cases.find_case("plane_beach@resolved").namelist_path("sph").name == "sph.nml"
    with pytest.raises(Exception, match="no variant 'nope'"):
        cases.find_case("plane_beach@nope")


@pytest.mark.slow
def test_plane_beach_resolved_breaks_on_the_beach_by_its_eddy_viscosity() -> None:
    # At dx = 0.0125 m Kennedy et al.'s criterion fires on the slope near x = 2.8 m (h about
    # 5 cm, H/h about 0.8), seaward of the still shoreline at 3.43 m; on the paper grid
    # (dx = 0.05 m) the flag never rises and the stabilisations set the surf zone
    # (docs/boussinesq_surf_zone.md, tools/bous_sensitivity.py).
    ds = pb.run("plane_beach@resolved", ["output.dt_snapshot=0.05"], t_end=12.0)
    brk = ds.breaking.sel(time=slice(8.0, None))
    x = ds.x.values
    seen = brk.max("time").values == 1
    on_beach = seen & (x > 1.0)
    assert on_beach.any()
    assert 2.6 < x[on_beach].min() < 3.0
    assert not (seen & (x > -1.5) & (x < 1.0)).any()  # nothing breaks on the flat bed
    coarse = pb.run("plane_beach", ["output.dt_snapshot=0.05"], t_end=12.0)
    assert int(coarse.breaking.sel(time=slice(8.0, None)).max()) == 0


def test_regular_waves_of_h_over_h_0p6_at_the_toe_run_to_the_end() -> None:
    # plane_beach with the source 1 m offshore of the toe and H = 0.1 m there: the waves
    # reach the toe (h = 0.18 m) with H/h = 0.58, near the flat-bed breaking limit (0.62
    # with the 4th-order filter, which also damped them before breaking), break on the
    # slope and run up; 20 s.
    ds = pb.run("plane_beach", ["wavemaker.height=0.1", "wavemaker.x_source=0.0",
                                "output.dt_snapshot=0.05"], t_end=20.0)
    assert float(ds.time[-1]) == pytest.approx(20.0)
    eta = ds.eta.sel(time=slice(10.0, None))
    h = window_heights(eta.time.values, eta.values, 1.4)
    x = ds.x.values
    assert h[np.argmin(abs(x - 1.0))] / 0.18 > 0.55
    brk = ds.breaking.sel(time=slice(10.0, None)).max("time").values
    assert (brk[(x > 1.0) & (x < 3.43)] == 1).any()  # Kennedy et al.'s flag on the slope
    assert np.isfinite(ds.eta.values).all()


@pytest.mark.slow
def test_resolved_surf_zone_does_not_depend_on_the_stabilisations() -> None:
    # Where the break point is resolved (plane_beach@resolved), halving or doubling the swash
    # viscosity and halving h_dispersion leave H_max within 5 % and the most offshore breaking
    # point within two cells (tools/bous_sensitivity.py: 39.2-41.6 mm, 2.80-2.81 m over the
    # 30 s runs). On the paper grid h_dispersion = 0.01 m alone moves H_max by 10 %, and
    # h_dispersion = 0.04 m here (dispersion off before the break point) by -29 %.
    def surf(extra: list[str]) -> tuple[float, float]:
        ds = pb.run("plane_beach@resolved", ["output.dt_snapshot=0.05", *extra], t_end=12.0)
        eta = ds.eta.sel(time=slice(7.8, None))
        h = window_heights(eta.time.values, eta.values, 1.4)
        x = ds.x.values
        brk = ds.breaking.sel(time=slice(7.8, None)).max("time").values == 1
        return float(np.nanmax(h)), float(x[brk & (x > 1.0)].min())

    h0, xb0 = surf([])
    for extra in (["shoreline.swash_viscosity=0.5"], ["shoreline.swash_viscosity=2.0"],
                  ["shoreline.h_dispersion=0.01"]):
        h1, xb1 = surf(extra)
        assert h1 == pytest.approx(h0, rel=0.05), extra
        assert abs(xb1 - xb0) <= 2 * 0.0125 + 1e-9, extra


def test_synolakis_breaking_profiles_against_the_laboratory() -> None:
    # Synolakis (1987) H/d = 0.3 on the 1:19.85 beach (NTHMP benchmark 4): measured eta(x)
    # at t sqrt(g/d) = 15, 20 (breaking) and 25, 30 (bore running up the beach). The RMS of
    # the measured eta/d is 0.10-0.14 at these times, the model misses by 0.043 / 0.053 /
    # 0.030 / 0.020 (its crest is ahead and high before breaking: cases/synolakis_breaking).
    # Bounds: half the signal before breaking, a third of it in the run-up.
    from math import sqrt

    lab = read_csv(DATA / "synolakis_1987_lab_profiles_Hd0.3.csv")
    case, nml = pb.load_case("synolakis_breaking")
    setup = pb.prepare(nml, case.folder)
    state = pb.initial_state(setup)
    bound = {15: 0.06, 20: 0.06, 25: 0.035, 30: 0.035}
    breaking = {}
    for t_star, limit in bound.items():
        pb.advance(setup, state, round(t_star / sqrt(9.81) / setup.dt) * setup.dt)
        breaking[t_star] = int(state.brk.max())
        sel = lab["t_star"] == t_star
        eta = np.where(state.wet == 1, state.eta, np.nan)
        model = np.interp(-lab["x_over_d"][sel], setup.x, eta)  # d = 1 m
        ok = np.isfinite(model)
        assert ok.mean() > 0.9, t_star  # wet where the laboratory measured water
        rms = np.sqrt(np.mean((model[ok] - lab["eta_over_d"][sel][ok]) ** 2))
        signal = np.sqrt(np.mean(lab["eta_over_d"][sel] ** 2))
        assert 0.09 < signal < 0.15
        assert rms < limit, (t_star, rms)
    assert breaking[20] == 1  # Kennedy et al.'s flag is up while the wave breaks
