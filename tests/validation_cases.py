"""The validation cases, each one function: its run, the measured quantities, their
reference and the tests' tolerances. The validation tests assert on them and
tools/validation_gallery.py draws and tabulates them, so the two cannot drift apart.

Each function returns a Case: its checks (a number against its bound, or a number shown but
not tested: bound None) and the arrays its figure draws. The references are those of the
tests' docstrings: closed forms, or laboratory data in tests/data (each file with its source
header).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from bous_helpers import crest, flat_setup
from conftest import DATA, STILL_TANK_PROBES, read_csv, surge_front

from pywrap import boussinesq as pb
from pywrap import linear_theory, sph
from pywrap.analysis.harmonics import fit_wave, harmonic_heights

G, BETA, RHO0 = 9.81, -0.531, 1000.0


@dataclass
class Check:
    """One measured quantity: its value and the tests' bound on it (None: shown, not
    tested), in the same units; `text` is the result as the gallery prints it."""

    quantity: str
    value: float
    bound: float | None
    text: str
    unit: str = "%"  # of the bound, for the criterion column

    def criterion(self) -> str:
        if self.bound is None:
            return "-"
        return f"{100 * self.bound:g} %" if self.unit == "%" else f"{self.bound:.2f} {self.unit}"


@dataclass
class Case:
    name: str
    reference: str
    checks: list[Check]
    data: dict[str, Any] = field(default_factory=dict)

    def check(self, quantity: str) -> Check:
        return next(c for c in self.checks if c.quantity == quantity)


# ------------------------------------------------------------------------- Boussinesq


def bous_dispersion() -> Case:
    """The model's dispersion relation (Nwogu 1993, beta = -0.531) against Airy's,
    omega^2 = g k tanh kd, for kd up to 3: within 2 %."""
    api = pb.fortran_api()
    kd = np.linspace(0.05, 3.0, 60)
    model = np.array([api.dispersion_frequency(k, 1.0, G, BETA) for k in kd])
    airy = np.sqrt(G * kd * np.tanh(kd))
    err = float(np.max(np.abs(model / airy - 1.0)))
    return Case("Boussinesq dispersion", "Airy (closed form)",
                [Check("max phase-speed error, kd <= 3", err, 0.02, f"{100 * err:.2f} %")],
                {"kd": kd, "model": model, "airy": airy})


def bous_solitary(nonlinear: bool = True) -> Case:
    """A solitary wave a0/h = 0.1 (Wei & Kirby 1995, exact for the weakly nonlinear model)
    travels about 30 depths in 9 s: its crest speed within 1 % and height within 2 %."""
    h, a0 = 1.0, 0.1
    setup, state = flat_setup(60.0, 0.1, h, time={"dt": 0.01, "t_end": 9.0},
                              physics={"nonlinear": nonlinear})
    eta, u, c, ierr, _ = pb.fortran_api().solitary_setup(setup.x, h, G, BETA, a0, 10.0)
    assert ierr == 0
    state.eta[:], state.u[:] = eta, u
    x0, _ = crest(setup.x, state.eta)
    pb.advance(setup, state, 1.0)
    xa, _ = crest(setup.x, state.eta)
    pb.advance(setup, state, 9.0)
    xb, hb = crest(setup.x, state.eta)
    exact = pb.fortran_api().solitary_setup(setup.x, h, G, BETA, a0, 10.0 + 9.0 * c)[0]
    speed = (xb - xa) / 8.0 / c - 1.0
    height = hb / a0 - 1.0
    lag = xb - crest(setup.x, exact)[0]
    return Case("Boussinesq solitary wave", "Wei & Kirby (1995) (closed form)",
                [Check("travel in depths", (xb - x0) / h, None, f"{(xb - x0) / h:.0f}"),
                 Check("crest speed", speed, 0.01, f"{100 * speed:+.2f} %"),
                 Check("crest height", height, 0.02, f"{100 * height:+.2f} %"),
                 Check("crest lag", lag, None, f"{lag:+.2f} m")],
                {"x": setup.x, "start": eta, "exact": exact, "eta": state.eta.copy(),
                 "h": h, "a0": a0, "travel": 9.0 * c})


def bous_hansen_svendsen() -> Case:
    """Hansen & Svendsen (1979) case 031041: wave height over t >= 40 s against the
    laboratory's, RMS within 10 % of the toe's H0; the breaking point (largest H on the
    slope) within one offshore wavelength of the measured one."""
    ds = pb.run("hansen_svendsen_031041")
    lab = read_csv(DATA / "hansen_svendsen_1979_case031041_H_setup.csv")
    eta = ds.eta.sel(time=slice(40.0, None))
    x = ds.x.values
    h = harmonic_heights(eta.time.values, eta.values, 3.33)
    mwl = eta.mean("time").values
    h0 = lab["H_m"][0]
    rms = float(np.sqrt(np.mean((np.interp(lab["x_m"], x, h) - lab["H_m"]) ** 2)) / h0)
    k = pb.fortran_api().wavenumber(2 * np.pi / 3.33, 0.36, G, BETA)[0]
    wavelength = 2 * np.pi / k  # offshore wavelength, about 5.9 m
    on_slope = (x > 0.0) & (x < lab["x_m"].max())
    x_model = float(x[on_slope][np.argmax(h[on_slope])])
    x_lab = float(lab["x_m"][np.argmax(lab["H_m"])])
    return Case("Boussinesq Hansen & Svendsen 031041", "lab (Hansen & Svendsen 1979)",
                [Check("RMS H error over H0", rms, 0.10, f"{100 * rms:.1f} % of H0"),
                 Check("breaking point", x_model - x_lab, wavelength,
                       f"{x_model:.2f} m (lab {x_lab:.2f} m)", unit="m (one wavelength)")],
                {"x": x, "h": h, "mwl": mwl, "lab": lab})


def bous_synolakis() -> Case:
    """Synolakis (1987): a solitary wave H/d = 0.019 on a 1:19.85 beach runs up to the
    analytic R/d (the largest shoreline elevation of the tabulated profiles), within 10 %."""
    ref = read_csv(DATA / "synolakis_bp1_analytical_profiles_Hd0.019.csv")
    land = ref["x_over_d"] < 0
    r_ref = float(np.nanmax(np.column_stack([v[land] for k, v in ref.items()
                                             if k != "x_over_d"])))
    ds = pb.run("synolakis_runup")
    r = float(ds.shoreline_elevation.max()) / 1.0  # d = 1 m in the case
    return Case("Boussinesq Synolakis run-up", "Synolakis (1987) (closed form)",
                [Check("maximum run-up R/d", r / r_ref - 1.0, 0.10,
                       f"{r:.4f} ({100 * (r / r_ref - 1):+.1f} %)")],
                {"t_star": ds.time_gauge.values * np.sqrt(G / 1.0),
                 "shoreline": ds.shoreline_elevation.values, "r_ref": r_ref})


# -------------------------------------------------------------------------------- SPH

D_TANK = 0.3  # still_tank: water 0.3 m deep (top of the particle lattice)
# the tests' probes (four in the middle, one on the side wall, one in the air), then a
# column through the middle of the tank for the figure
TANK_PROBES = [*STILL_TANK_PROBES,
               *((0.3, round(float(z), 2)) for z in np.arange(0.02, 0.29, 0.02))]


def still_tank() -> Any:
    """cases/still_tank as shipped (dx = 0.02 m, 2 s) with TANK_PROBES."""
    probes = [c for p in TANK_PROBES for c in p]
    return sph.run("still_tank", {"output.probes": probes}, t_end=2.0, progress=False)


def sph_hydrostatic(ds: Any) -> Case:
    """The probes of the still tank `ds` (still_tank()), averaged over the second second (the
    acoustic ringing of the start): rho0 g (d - z) within 1 % from 0.1 m (4h) below the
    surface down; within 2h of the surface the kernel reaches into the air."""
    z = np.array([p[1] for p in TANK_PROBES])
    late = ds.time_probe.values >= 1.0
    p = ds.p_probe.values[:, late].mean(axis=1)
    exact = RHO0 * G * (D_TANK - z)
    deep = D_TANK - z >= 0.1 - 1e-9
    below = D_TANK - z >= 2 * 0.026
    err = float(np.max(np.abs(p[deep] / exact[deep] - 1)))
    err_abs = float(np.max(np.abs(p[below] - exact[below])) / (RHO0 * G * D_TANK))
    return Case("SPH hydrostatic probes", "p = rho0 g (d - z) (closed form)",
                [Check("largest error for d - z >= 0.1 m (4h)", err, 0.01, f"{100 * err:.2f} %"),
                 Check("abs. error over rho0 g d below 2h", err_abs, None,
                       f"{100 * err_abs:.2f} %")],
                {"z": z, "p": p, "exact": exact,
                 "column": np.arange(len(TANK_PROBES)) >= len(STILL_TANK_PROBES)})


DAM_BREAK_L = 0.25  # column width of cases/dam_break
DAM_BREAK_LAB = {"koshizuka_oka_1996_surge_front.csv": "Koshizuka & Oka (1996)",
                 "martin_moyce_1952_surge_front_a2.25in.csv": "Martin & Moyce (1952) 2.25 in",
                 "martin_moyce_1952_surge_front_a1.125in.csv": "Martin & Moyce (1952) 1.125 in"}
DAM_BREAK_FILES = list(DAM_BREAK_LAB)


def sph_dam_break_front() -> Case:
    """The dam_break case (column L x 2L, dx = 0.01 m): the surge front Z/L against
    t sqrt(2g/L) within 10 % of each experiment up to t sqrt(2g/L) = 2.5."""
    ds = sph.run("dam_break", t_end=0.3, progress=False)
    T = ds.time.values * np.sqrt(2 * G / DAM_BREAK_L)
    Z = surge_front(ds, 0.01) / DAM_BREAK_L
    checks, lab = [], {}
    for name in DAM_BREAK_FILES:
        t_data, z_data = read_csv(DATA / name).values()
        sel = (t_data > 0.0) & (t_data <= 2.5)
        err = (np.interp(t_data[sel], T, Z) - z_data[sel]) / z_data[sel]
        worst = float(np.max(np.abs(err)))
        checks.append(Check(f"largest front error against {DAM_BREAK_LAB[name]}, "
                            "t sqrt(2g/L) <= 2.5", worst, 0.10, f"{100 * worst:.1f} %"))
        lab[name] = (t_data, z_data, err)
    return Case("SPH dam break surge front", "lab (Koshizuka & Oka 1996; Martin & Moyce 1952)",
                checks, {"ds": ds, "T": T, "Z": Z, "lab": lab})


def first_crossing(t: np.ndarray, p: np.ndarray, level: float) -> float:
    """Time at which p first rises through level (linear between samples)."""
    p = np.nan_to_num(p)  # NaN: no fluid at the probe yet
    i = int(np.argmax(p >= level))
    assert p[i] >= level, "the level is never reached"
    if i == 0:
        return float(t[0])
    return float(t[i - 1] + (level - p[i - 1]) * (t[i] - t[i - 1]) / (p[i] - p[i - 1]))


def sph_wall_impact(t_end: float = 0.75) -> Case:
    """The dam_break case in Buchner's (2002) set-up (H = 0.6 m, column 2H, tank 5.366H),
    dx = H/48, alpha = 0.1, a probe on the downstream wall at sensor P1 (z = 0.1555 m): the
    impact time, when p first exceeds 0.1 rho g H, within 15 % of the laboratory record's.
    The mean p over t sqrt(g/H) = 3.2-4.2 (shown, not tested) needs t_end >= 1.04 s."""
    H, dx = 0.6, 0.0125
    over = {"domain": {"xmax": 3.22, "zmax": 1.0, "dx": dx, "h": 1.3 * dx},
            "geometry": {"fluid_x1": [2 * H], "fluid_z1": [H]},
            "physics": {"alpha_visc": 0.1},
            "output": {"t_end": t_end, "dt_out": 0.05, "probes": [3.22, 0.1555],
                       "dt_probe": 0.0025}}
    ds = sph.run("dam_break", over, progress=False)
    lab = read_csv(DATA / "buchner_2002_dam_break_wall_pressure_P1.csv")
    t_lab, p_lab = lab["T"], lab["p_rho_g_H"]
    T = ds.time_probe.values * np.sqrt(G / H)
    P = np.nan_to_num(ds.p_probe.values[0]) / (RHO0 * G * H)  # NaN: no fluid there yet
    tm, tl = first_crossing(T, P, 0.1), first_crossing(t_lab, p_lab, 0.1)
    checks = [Check("impact time (p > 0.1 rho g H)", tm / tl - 1.0, 0.15,
                    f"{tm:.3f} vs {tl:.3f} ({100 * (tm / tl - 1):+.1f} %)")]
    if T[-1] >= 4.2:
        late_m = float(P[(T > 3.2) & (T < 4.2)].mean())
        late_l = float(p_lab[(t_lab > 3.2) & (t_lab < 4.2)].mean())
        checks.append(Check("mean p at t sqrt(g/H) = 3.2-4.2", late_m - late_l, None,
                            f"{late_m:.2f} vs {late_l:.2f}"))
    return Case("SPH dam break wall impact", "lab (Buchner 2002, sensor P1)", checks,
                {"ds": ds, "T": T, "P": P, "t_lab": t_lab, "p_lab": p_lab, "H": H, "dx": dx})


WAVEMAKER_T, WAVEMAKER_D, WAVEMAKER_H = 1.4, 0.18, 0.02
WAVEMAKER_GAUGE, WAVEMAKER_WINDOW = 0.35, (2.1, 3.5)


def transfer_from_table(kind: str, kd: float) -> float:
    """H/S of linear wavemaker theory from tests/data/wavemaker_transfer_functions.csv."""
    tab = read_csv(DATA / "wavemaker_transfer_functions.csv")
    cols = list(tab)
    return float(np.interp(kd, tab[cols[0]], tab[cols[1 if kind == "piston" else 2]]))


def sph_wavemaker(kind: str) -> Case:
    """The flat part of plane_beach_flap (d = 0.18 m, T = 1.4 s, dx = 0.01 m) continued as a
    flat 2.5 m flume, the paddle `kind` with the stroke for H = 20 mm of linear wavemaker
    theory (Biesel 1951; the table's flap column for piston_flap, its pivot at the bed):
    the height fitted at x = 0.35 m over t = 2.1-3.5 s within 10 % of 20 mm. Symplectic
    integration instead of the case's predictor-corrector, for speed."""
    T, D = WAVEMAKER_T, WAVEMAKER_D
    kd = linear_theory.wavenumber(T, D) * D
    hs = transfer_from_table("flap" if kind == "piston_flap" else kind, kd)
    stroke = WAVEMAKER_H / hs
    extra = ({"wavemaker.flap_length": 0.0, "wavemaker.paddle_swl": D,
              "wavemaker.ramp_time": 0.0} if kind == "piston_flap" else {})
    ov = {"geometry.beach_x0": 1e9, "geometry.beach_slope": 0.0, "domain.xmax": 2.5,
          "geometry.fluid_x1": 2.5, "wavemaker.kind": kind, "wavemaker.stroke": stroke,
          "wavemaker.ramp_time": 0.7, "numerics.integrator": "symplectic",
          "output.dt_out": 0.035, "output.gauges_x": [WAVEMAKER_GAUGE], **extra}
    ds = sph.run("plane_beach_flap", ov, t_end=WAVEMAKER_WINDOW[1], progress=False)
    t, e = ds.time_gauge.values, ds.eta_gauge[0].values
    sel = (t >= WAVEMAKER_WINDOW[0]) & (t <= WAVEMAKER_WINDOW[1])
    h = fit_wave(t[sel], e[sel], T)[0]  # the least-squares sinusoid at T, with a mean
    err = h / WAVEMAKER_H - 1.0
    return Case(f"SPH {kind} wavemaker", "linear wavemaker theory (Biesel 1951)",
                [Check("wave height for H = 20 mm", err, 0.10,
                       f"{1000 * h:.1f} mm ({100 * err:+.1f} %)")],
                {"ds": ds, "t": t, "eta": e, "h": h, "kd": kd, "hs": hs, "stroke": stroke})
