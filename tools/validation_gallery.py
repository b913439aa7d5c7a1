"""Redraw the validation gallery of docs/validation.md: one small PNG per validation case
against its reference (laboratory data or closed form), and the table of errors.

    python tools/validation_gallery.py [--out docs/figures/validation] [--only NAME ...]

Each case is computed by the same function of tests/validation_cases.py that its validation
test asserts on (the run, the measured quantities, the reference data of tests/data and the
tolerances), so the figures and the table are those of the tests. Writes <out>/<name>.png
and prints the Markdown table of docs/validation.md. About 4-8 minutes on 2 cores (the SPH
cases dominate).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

import validation_cases as vc  # noqa: E402

G = vc.G
Row = tuple[str, str, str, str, str]  # case, reference, quantity, result, criterion


def _figure(title: str):
    fig, ax = plt.subplots(figsize=(6.0, 3.2))
    ax.set_title(title, fontsize=9)
    ax.tick_params(labelsize=8)
    return fig, ax


def _save(fig, out: Path, name: str) -> Path:
    path = out / f"{name}.png"
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def _rows(case: vc.Case) -> list[Row]:
    return [(case.name, case.reference, c.quantity, c.text, c.criterion()) for c in case.checks]


# ------------------------------------------------------------------------- Boussinesq


def bous_dispersion(out: Path) -> list[Row]:
    case = vc.bous_dispersion()
    kd, model, airy = (case.data[k] for k in ("kd", "model", "airy"))
    fig, ax = _figure("Boussinesq dispersion (Nwogu 1993, beta = -0.531) vs Airy")
    ax.plot(kd, airy / kd / np.sqrt(G), "k-", lw=2, label="Airy: omega^2 = g k tanh kd")
    ax.plot(kd, model / kd / np.sqrt(G), "C0--", label="model dispersion relation")
    ax.set_xlabel("kd", fontsize=8)
    ax.set_ylabel("c / sqrt(g d)", fontsize=8)
    ax.legend(fontsize=8)
    _save(fig, out, "bous_dispersion")
    return _rows(case)


def bous_solitary(out: Path) -> list[Row]:
    case = vc.bous_solitary()
    x, h, a0 = case.data["x"], case.data["h"], case.data["a0"]
    fig, ax = _figure(f"Solitary wave a0/h = {a0} after {case.data['travel']:.0f} depths "
                      "(fully nonlinear)")
    ax.plot(x, case.data["start"] / h, color="0.6", lw=1, label="t = 0")
    ax.plot(x, case.data["exact"] / h, "k-", lw=2, label="Wei & Kirby (1995), translated at c")
    ax.plot(x, case.data["eta"] / h, "C0--", label="model, t = 9 s")
    ax.set_xlim(0, 60)
    ax.set_xlabel("x / h", fontsize=8)
    ax.set_ylabel("eta / h", fontsize=8)
    ax.legend(fontsize=8)
    _save(fig, out, "bous_solitary")
    return _rows(case)


def bous_hansen_svendsen(out: Path) -> list[Row]:
    case = vc.bous_hansen_svendsen()
    x, h, mwl, lab = (case.data[k] for k in ("x", "h", "mwl", "lab"))
    fig, ax = _figure("Hansen & Svendsen (1979) 031041: wave height and mean level")
    on = (x > -2) & (x < lab["x_m"].max() + 0.5)
    ax.plot(lab["x_m"], 100 * lab["H_m"], "ko", ms=3, label="lab H")
    ax.plot(x[on], 100 * h[on], "C0-", label="model H")
    ax.plot(lab["x_m"], 1000 * lab["setup_m"], "ks", ms=3, mfc="none", label="lab MWL (mm)")
    ax.plot(x[on], 1000 * mwl[on], "C1-", label="model MWL (mm)")
    ax.set_xlabel("x from the slope toe (m)", fontsize=8)
    ax.set_ylabel("H (cm); mean level (mm)", fontsize=8)
    ax.legend(fontsize=7, ncol=2)
    _save(fig, out, "bous_hansen_svendsen")
    return _rows(case)


def bous_synolakis(out: Path) -> list[Row]:
    case = vc.bous_synolakis()
    r_ref = case.data["r_ref"]
    fig, ax = _figure("Synolakis (1987): solitary wave H/d = 0.019 on a 1:19.85 beach")
    ax.plot(case.data["t_star"], case.data["shoreline"], "C0-", label="model shoreline elevation")
    ax.axhline(r_ref, color="k", lw=2, label=f"analytic maximum run-up R/d = {r_ref:.4f}")
    ax.set_xlim(20, 78)
    ax.set_xlabel("t sqrt(g/d)", fontsize=8)
    ax.set_ylabel("z / d", fontsize=8)
    ax.legend(fontsize=8)
    _save(fig, out, "bous_synolakis")
    return _rows(case)


# -------------------------------------------------------------------------------- SPH


def sph_dam_break_front(out: Path) -> list[Row]:
    case = vc.sph_dam_break_front()
    fig, ax = _figure("SPH dam break (column L x 2L): surge front")
    for (name, label), m in zip(vc.DAM_BREAK_LAB.items(), ("ko", "ks", "k^"), strict=True):
        t_data, z_data, _ = case.data["lab"][name]
        ax.plot(t_data, z_data, m, ms=3, mfc="none", label=label)
    ax.plot(case.data["T"], case.data["Z"], "C0-", label="SPH (dx = 0.01 m)")
    ax.set_xlim(0, 3.0)
    ax.set_ylim(0.8, 4.2)  # the tank is 4L long
    ax.set_xlabel("t sqrt(2g/L)", fontsize=8)
    ax.set_ylabel("Z / L", fontsize=8)
    ax.legend(fontsize=7)
    _save(fig, out, "sph_dam_break_front")
    return _rows(case)


def sph_hydrostatic(out: Path) -> list[Row]:
    case = vc.sph_hydrostatic(vc.still_tank())
    col = case.data["column"]
    z, p, exact = (case.data[k][col] for k in ("z", "p", "exact"))
    fig, ax = _figure("SPH still tank (dx = 0.02 m): probe pressure against rho0 g (d - z)")
    ax.axvspan(-1, 1, color="0.9", label="1 %")
    ax.axvline(0, color="k", lw=2, label="rho0 g (d - z)")
    ax.axhline(vc.D_TANK - 2 * 0.026, color="0.5", ls=":", lw=1, label="2h below the surface")
    ax.plot(100 * (p / exact - 1), z, "C0o-", ms=4, label="SPH probes, x = 0.3 m, t = 1-2 s")
    ax.set_xlim(-2.5, 2.5)
    for zz, e in zip(z, 100 * (p / exact - 1), strict=True):
        if abs(e) > 2.5:  # off the scale: within h of the surface
            ax.annotate(f"{e:+.0f} %", (2.4 * np.sign(e), zz), fontsize=7, ha="right",
                        va="center")
    ax.set_xlabel("p / (rho0 g (d - z)) - 1 (%)", fontsize=8)
    ax.set_ylabel("z (m)", fontsize=8)
    ax.legend(fontsize=8)
    _save(fig, out, "sph_hydrostatic")
    return _rows(case)


def sph_wall_impact(out: Path) -> list[Row]:
    case = vc.sph_wall_impact(t_end=1.2)  # past t sqrt(g/H) = 4.2, for the pressure after
    H, dx = case.data["H"], case.data["dx"]
    fig, ax = _figure("SPH dam break on a wall (Buchner 2002 set-up): pressure at P1")
    ax.plot(case.data["t_lab"], case.data["p_lab"], "k-", lw=2, label="Buchner (2002), lab")
    ax.plot(case.data["T"], case.data["P"], "C0-", lw=0.8, label=f"SPH probe (dx = H/{H / dx:.0f})")
    ax.set_xlim(1.8, 4.3)
    ax.set_ylim(-0.5, 2.5)
    ax.set_xlabel("t sqrt(g/H)", fontsize=8)
    ax.set_ylabel("p / (rho g H)", fontsize=8)
    ax.legend(fontsize=8)
    _save(fig, out, "sph_wall_impact")
    return _rows(case)


def sph_wavemaker(out: Path) -> list[Row]:
    rows: list[Row] = []
    fig, ax = _figure("SPH wavemakers (d = 0.18 m, T = 1.4 s): eta at x = 0.35 m")
    for j, kind in enumerate(("piston", "flap")):
        case = vc.sph_wavemaker(kind)
        ax.plot(case.data["t"], 100 * case.data["eta"], f"C{j}-",
                label=f"{kind}: H = {1000 * case.data['h']:.1f} mm")
        rows += _rows(case)
    ax.axhspan(-100 * vc.WAVEMAKER_H / 2, 100 * vc.WAVEMAKER_H / 2, color="0.9",
               label="target H = 20 mm")
    ax.axvspan(*vc.WAVEMAKER_WINDOW, color="C2", alpha=0.08)
    ax.set_xlabel("t (s)", fontsize=8)
    ax.set_ylabel("eta (cm)", fontsize=8)
    ax.legend(fontsize=7)
    _save(fig, out, "sph_wavemaker")
    return rows


CASES: dict[str, Callable[[Path], list[Row]]] = {
    "bous_dispersion": bous_dispersion, "bous_solitary": bous_solitary,
    "bous_hansen_svendsen": bous_hansen_svendsen, "bous_synolakis": bous_synolakis,
    "sph_hydrostatic": sph_hydrostatic, "sph_dam_break_front": sph_dam_break_front,
    "sph_wall_impact": sph_wall_impact, "sph_wavemaker": sph_wavemaker,
}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "figures" / "validation"))
    ap.add_argument("--only", nargs="+", choices=sorted(CASES), default=None)
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows: list[Row] = []
    for name in args.only or CASES:
        t0 = time.perf_counter()
        rows += CASES[name](out)
        print(f"{name}: {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    print("| case | reference | quantity | result | criterion |")
    print("|---|---|---|---|---|")
    for r in rows:
        print("| " + " | ".join(r) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
