"""No magic slots across the Boussinesq Fortran API: the stepper's option slots have one table
(pywrap.models.boussinesq.options) that the generated Fortran module, api.f90's unpacking
into make_model (fortran/boussinesq/model.f90), api.f90's array sizes and the Python packing
agree with; and every slot reaches the solver (changing it changes the computed state)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from pywrap import boussinesq
from pywrap.models.boussinesq import options

FORTRAN = Path(__file__).resolve().parent.parent / "fortran" / "boussinesq"


def _api_advance() -> str:
    text = (FORTRAN / "api.f90").read_text()
    return text[text.index("subroutine advance("):text.index("end subroutine advance")]


def test_the_fortran_module_is_the_one_generated_from_the_table() -> None:
    assert (FORTRAN / "options.f90").read_text() == options.fortran_module(), \
        "regenerate it: python tools/fortran_options.py"


def test_make_model_gets_each_argument_from_its_named_slot() -> None:
    body = _api_advance()
    call = body[body.index("make_model("):body.index("call advance_model")]
    assert not re.search(r"\b[ir]opt\(\d+\)", call), "a numbered slot is left"
    found = re.findall(r"(\w+)=([ir])opt\((IOPT|ROPT)_(\w+)\)", call)
    for prefix, table in (("IOPT", options.IOPT), ("ROPT", options.ROPT)):
        used = [(arg, a, name) for arg, a, p, name in found if p == prefix]
        assert sorted(n for _, _, n in used) == sorted(n.upper() for n in table)  # each once
        assert all(arg.upper() == name and a == prefix[0].lower() for arg, a, name in used)
    # and the table is every setting make_model takes (besides the grid size n)
    model = (FORTRAN / "model.f90").read_text()
    head = re.search(r"function make_model\((.*?)\)\s*result", model, re.S)
    assert head is not None
    dummies = {a.strip() for a in head[1].replace("&", "").split(",")}
    assert dummies - {"n"} == set(options.IOPT) | set(options.ROPT)


def test_api_array_sizes_are_the_table_sizes() -> None:
    body = _api_advance()
    assert re.findall(r"intent\(in\) :: iopt\((\d+)\)", body) == [str(len(options.IOPT))]
    assert re.findall(r"intent\(in\) :: ropt\((\d+)\)", body) == [str(len(options.ROPT))]


def test_python_packs_each_setting_into_its_slot() -> None:
    c, nml = boussinesq.load_case("synolakis_breaking", t_end=0.1)
    setup = boussinesq.prepare(nml, c.folder)
    iopt, ropt = boussinesq.pack_options(setup)
    assert iopt.size == len(options.IOPT) and ropt.size == len(options.ROPT)
    i = {n: iopt[k] for k, n in enumerate(options.IOPT)}
    r = {n: ropt[k] for k, n in enumerate(options.ROPT)}
    br, sh = nml["breaking"], nml["shoreline"]
    assert (i["breaking"], i["wetdry"], i["bc_left"], i["filter_every"]) == (1, 1, 1, 20)
    assert (r["delta_b"], r["eta_t_i"], r["eta_t_f"], r["tstar"]) == (
        br["delta_b"], br["eta_t_initial"], br["eta_t_final"], br["t_star"])
    assert (r["cf"], r["h_dry"], r["swash_visc"]) == (
        nml["physics"]["cf"], sh["h_dry"], sh["swash_viscosity"])
    assert (r["dx"], r["dt"], r["tol"], i["max_iter"]) == (0.05, 0.005, 1e-5, 20)
    with pytest.raises(ValueError, match="missing"):
        options.pack({}, {})


def _changed(case: str, t_end: float, overrides: dict | None = None) -> dict[str, bool]:
    """For each slot: does the state at t_end (or the error code) differ when only that
    slot's value is changed?"""
    c, nml = boussinesq.load_case(case, overrides, t_end=t_end)
    setup = boussinesq.prepare(nml, c.folder)

    def run(slot: tuple[str, int] | None) -> tuple[int, np.ndarray]:
        state = boussinesq.initial_state(setup)
        args = boussinesq.advance_arguments(setup, state, t_end)
        if slot is not None:
            name, k = slot
            arr = args[name] = args[name].copy()
            if name == "iopt":  # switch a flag, one more step between filters, 3 iterations
                arr[k] = {"filter_every": arr[k] + 1, "max_iter": 3}.get(
                    options.IOPT[k], 1 - arr[k])
            else:
                arr[k] *= 1.25
        ierr, _ = boussinesq.fortran_api().advance(**args)
        return ierr, np.concatenate([state.eta, state.u])

    ierr0, base = run(None)
    assert ierr0 == 0
    out = {}
    for name, table in (("iopt", options.IOPT), ("ropt", options.ROPT)):
        for k, opt in enumerate(table):
            ierr, res = run((name, k))
            out[opt] = ierr != ierr0 or not np.array_equal(res, base)
    return out


@pytest.mark.slow
def test_every_slot_reaches_the_solver() -> None:
    # a solitary wave breaking and running up a plane beach (breaking at 5 s), with bottom
    # friction and a sponge so that cf and the damping matter too
    changed = _changed("synolakis_breaking", 7.0, {"physics.cf": 0.01,
                                                    "sponge.width_left": 5.0})
    # the source wavemaker's frequency and ramp act only with a source (plane_beach), the
    # right-hand wall only where there is water at the right end (solitary_flat)
    source = _changed("plane_beach", 2.0)
    flat = _changed("solitary_flat", 2.0)
    assert source["src_omega"] and source["src_ramp"] and flat["bc_right"]
    missed = sorted(k for k, v in changed.items()
                    if not v and k not in ("src_omega", "src_ramp", "bc_right"))
    assert not missed, f"changing these slots changes nothing: {missed}"
