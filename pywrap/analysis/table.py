"""The plain-text table of a comparison dataset (``pywrap.analysis.compare.compare``): what
``run-both`` and ``compare`` print. Each headline metric carries its standard error over the
window's periods (±); where the SPH particles do not resolve the swash film, the table says
so instead of printing the SPH run-up figures."""

from __future__ import annotations

import math

import xarray as xr

FILM_LAYERS = 2.0  # particle layers a swash film needs for the SPH to resolve its run-up


def _pm(cmp: xr.Dataset, name: str, scale: float, fmt: str, sel: dict | None = None) -> str:
    """'value +- uncertainty' of a metric (the uncertainty left out where there is none)."""
    val = cmp[name] if sel is None else cmp[name].sel(sel)
    text = format(float(val) * scale, fmt)
    un = name + "_uncertainty"
    if un in cmp:
        u = float(cmp[un] if sel is None else cmp[un].sel(sel)) * scale
        if math.isfinite(u):
            text += "±" + format(u, fmt.lstrip("+"))
    return text


def still_level_line(cmp: xr.Dataset) -> str:
    """Each model's still level above its datum, the level everything is taken from."""
    sb, ss = cmp.still_level.values * 1e3
    return (f"still level (own water at rest, above the datum): boussinesq {sb:+.2f} mm, "
            f"sph {ss:+.2f} mm (SPH settling); levels and eta below are from these")


def film_line(cmp: xr.Dataset) -> str:
    """Why the SPH run-up is not resolved: the Boussinesq swash film against the SPH dx."""
    film = float(cmp.swash_film_thickness) * 1e3
    need = float(cmp.attrs["sph_film_needed"]) * 1e3
    return (f"  SPH run-up not resolved: the Boussinesq swash film at the still "
            f"shoreline is {film:.1f} mm thick; the SPH particles resolve films of "
            f"{need:.0f} mm ({FILM_LAYERS:g} dx) or more: dx <= "
            f"{film / FILM_LAYERS:.1f} mm would resolve it")


def metrics_table(cmp: xr.Dataset) -> str:
    """A plain-text table of the comparison metrics, each headline metric with its standard
    error over the window's periods (±)."""
    T = float(cmp.attrs["wave_period"])

    def pm(name: str, scale: float, fmt: str, **sel: object) -> str:
        return _pm(cmp, name, scale, fmt, sel or None)

    lines = [f"window {cmp.attrs['window']}; compared at t = "
             + ", ".join(f"{t:g}" for t in cmp.time_compare.values) + " s; ± standard error "
             "over the window's periods"]
    if cmp.attrs.get("note"):
        lines.append(cmp.attrs["note"])
    lines.append(still_level_line(cmp))
    lines.append(f"{'':26}{'boussinesq':>16}{'sph':>16}")
    resolved = bool(cmp.sph_film_resolved)
    for label, var, scale, unit, fmt in (
            ("breaking point (max H)", "x_breaking", 1.0, "m", ".3f"),
            ("run-up", "runup", 1e3, "mm", ".2f"),
            ("run-up R2%", "runup_2pct", 1e3, "mm", ".2f"),
            ("shoreline mean", "shoreline_mean", 1e3, "mm", "+.2f"),
            ("swash range", "swash_range", 1e3, "mm", ".2f")):
        b = pm(var, scale, fmt, model="boussinesq")
        s = pm(var, scale, fmt, model="sph")
        if var != "x_breaking" and not resolved:
            s = "not resolved"
        lines.append(f"{label:26}{b:>16}{s:>16}  {unit}")
    if not resolved:
        lines.append(film_line(cmp))
    onset = float(cmp.x_breaking_onset)
    lines.append(f"{'Boussinesq onset':26}{onset:16.3f}  m" if math.isfinite(onset) else
                 f"{'Boussinesq onset':26}{'never':>16}  (its breaking criterion did not fire "
                 "in the window: its largest H is not a break point)")
    lines.append("phase lag SPH - Boussinesq (correlation / first harmonic): " + "; ".join(
        f"x = {x:g} m: {pm('phase_lag', 1.0, '+.3f', station=x)} / "
        f"{float(cmp.phase_lag_harmonic.sel(station=x)):+.3f} s" for x in cmp.station.values))
    if "match_target_height" in cmp.attrs:
        method = cmp.attrs.get("match_method", "none")
        lines.append(
            f"incident wave: match {method}; target (SPH "
            f"{'record' if method == 'record' else 'paddle theory'}) H = "
            f"{cmp.attrs['match_target_height'] * 1e3:.2f} mm, phase "
            f"{cmp.attrs['match_target_phase']:.3f} rad at x = {cmp.attrs['match_x_ref']:g} m"
            + (f" (depth {cmp.attrs['match_depth']:g} m)"
               if math.isfinite(float(cmp.attrs.get("match_depth", math.nan))) else "")
            + f"; Boussinesq source H = {cmp.attrs['match_source_height'] * 1e3:.2f} mm, clock "
            f"lead {cmp.attrs['match_clock_lead']:.3f} s")
    hb, hs = cmp.early_height.values * 1e3
    pb, ps = cmp.early_phase.values
    dphi = ((ps - pb) / (2 * math.pi) + 0.5) % 1.0 - 0.5
    lines.append(f"early record at x = {cmp.attrs['reference_gauge_x']:g} m "
                 f"({cmp.attrs['early_window']}): H boussinesq {hb:.2f} mm, sph {hs:.2f} mm;"
                 f" SPH lag {dphi:+.3f} T")
    for xf in cmp.x_flat.values:
        hb = float(cmp.incident_height.sel(model="boussinesq", x_flat=xf))
        hs = float(cmp.incident_height.sel(model="sph", x_flat=xf))
        lines.append(f"flat bed x = {xf:g} m (window): H boussinesq "
                     f"{pm('incident_height', 1e3, '.2f', model='boussinesq', x_flat=xf)}"
                     f" mm, sph {pm('incident_height', 1e3, '.2f', model='sph', x_flat=xf)}"
                     f" mm (ratio {hs / hb:.3f}); SPH lag "
                     f"{pm('incident_phase_lag', 1.0 / T, '+.3f', x_flat=xf)} T")
    if "reflection_coefficient" in cmp:
        hb, hs = cmp.incident_height_separated.values
        un = cmp.incident_height_separated_uncertainty.values
        ratio_u = (hs / hb) * math.hypot(un[0] / hb, un[1] / hs)
        lines.append(
            "incident wave separated from the reflected one (flat-bed gauges, window): H "
            f"boussinesq {pm('incident_height_separated', 1e3, '.2f', model='boussinesq')}"
            f" mm, sph {pm('incident_height_separated', 1e3, '.2f', model='sph')} mm "
            f"(ratio {hs / hb:.3f}±{ratio_u:.3f}); SPH lag "
            f"{pm('incident_phase_lag_separated', 1.0 / T, '+.3f')} T; reflection "
            f"coefficient boussinesq "
            f"{pm('reflection_coefficient', 1.0, '.3f', model='boussinesq')}, sph "
            f"{pm('reflection_coefficient', 1.0, '.3f', model='sph')}")
    lines.append("mean level from still water (mm): " + "; ".join(
        f"{r} boussinesq {pm('mean_level_region', 1e3, '+.2f', model='boussinesq', region=r)}"
        f", sph {pm('mean_level_region', 1e3, '+.2f', model='sph', region=r)}"
        for r in cmp.region.values))
    lines.append(f"{'region':8}{'eta rmse':>13}{'bias':>13}{'corr':>11}{'aligned':>13}"
                 f"{'H rmse':>13}{'H bias':>13}  (mm; eta from each still level)")
    for r in cmp.region.values:

        lines.append(
            f"{str(r):8}{pm('eta_rmse', 1e3, '.2f', region=r):>13}"
            f"{pm('eta_bias', 1e3, '+.2f', region=r):>13}"
            f"{pm('eta_correlation', 1.0, '.2f', region=r):>11}"
            f"{pm('eta_rmse_aligned', 1e3, '.2f', region=r):>13}"
            f"{pm('height_rmse', 1e3, '.2f', region=r):>13}"
            f"{pm('height_bias', 1e3, '+.2f', region=r):>13}")
    lines.append("from the datum instead: eta rmse / bias " + "; ".join(
        f"{r} {float(cmp.eta_rmse_datum.sel(region=r)) * 1e3:.2f} / "
        f"{float(cmp.eta_bias_datum.sel(region=r)) * 1e3:+.2f}" for r in cmp.region.values)
        + " mm")
    return "\n".join(lines)
