"""The like-for-like variant plane_beach@comparison (docs/numerics_comparison.md): which
namelist each model reads, and that the SPH half keeps the paper's flume, beach and paddle.

A variant is <model>.<variant>.nml beside the case's <model>.nml (pywrap/cases.py); a model
without that file keeps its own <model>.nml. plane_beach@resolved has only a Boussinesq file
(the SPH keeps sph.nml); plane_beach@comparison has both.
"""

from __future__ import annotations

import math
from pathlib import Path

import f90nml
import pytest

from pywrap import cases, sph
from pywrap.__main__ import main


def test_each_model_reads_its_variant_file_or_its_own() -> None:
    comp = cases.find_case("plane_beach@comparison")
    assert comp.namelist_path("sph").name == "sph.comparison.nml"
    assert comp.namelist_path("boussinesq").name == "boussinesq.comparison.nml"
    res = cases.find_case("plane_beach@resolved")
    assert res.namelist_path("sph").name == "sph.nml"  # no sph.resolved.nml
    assert res.namelist_path("boussinesq").name == "boussinesq.resolved.nml"
    assert {"comparison", "resolved"} <= set(comp.variants)


def test_comparison_boussinesq_half_is_the_resolved_one() -> None:
    folder = cases.find_case("plane_beach").folder
    assert cases.read_namelist(folder / "boussinesq.comparison.nml") == \
        cases.read_namelist(folder / "boussinesq.resolved.nml")


def test_comparison_sph_half_keeps_the_paper_flume_and_paddle() -> None:
    folder = cases.find_case("plane_beach").folder
    paper = sph.load_namelist(folder / "sph.nml")
    comp = sph.load_namelist(folder / "sph.comparison.nml")
    for key in ("kind", "x", "paddle_swl", "flap_length", "stroke", "period", "phase",
                "ramp_time"):
        assert comp["wavemaker"][key] == paper["wavemaker"][key], key
    for key in ("dx", "xmin", "xmax"):
        assert comp["domain"][key] == paper["domain"][key], key
    assert comp["geometry"]["beach_x0"] == paper["geometry"]["beach_x0"]
    assert math.isclose(comp["geometry"]["beach_slope"], paper["geometry"]["beach_slope"],
                        rel_tol=1e-6)
    # the same water: 0.18 m deep (the paper's fill carries it to the eta datum 0.185 m, its
    # top particles at 0.18 m; the lattice's top cells end at 0.18 m)
    assert max(comp["geometry"]["fluid_z1"]) == max(paper["geometry"]["fluid_z1"]) == 0.18
    assert paper["wavemaker"]["absorption"] == "none"  # SPHysics has no absorber
    assert comp["wavemaker"]["absorption"] == "awas"
    assert comp["physics"]["boundary"] == "dynamic" and comp["geometry"]["fill"] == "lattice"
    assert comp["geometry"]["bed_fill"] == "graded"  # the beach's columns hold their water
    assert comp["domain"]["h"] == pytest.approx(2.0 * comp["domain"]["dx"])
    # no viscous fluid-wall terms: on the flat decay flume at H/dx = 4 the loss over two
    # wavelengths falls from 6.2 % to 2.3 % without them (docs/benchmarks.md)
    assert comp["physics"]["visco_bound_factor"] == 0.0


def test_run_sph_takes_the_variant_file(tmp_path: Path) -> None:
    """run-sph on <case>@<variant> runs the variant's namelist (it ran sph.nml before)."""
    coarse = ["--set", "domain.dx=0.02", "--set", "domain.h=0.026", "--t-end", "0.002"]
    for name, absorption in (("plane_beach@comparison", "awas"),
                             ("plane_beach@resolved", "none")):
        out = tmp_path / name.replace("@", "_")
        assert main(["run-sph", name, *coarse, "--out", str(out)]) == 0
        used = f90nml.read(out / "sph.nml")
        assert used["wavemaker"]["absorption"] == absorption, name
