"""Packaging: the version has one source (meson.build's project version, through the
distribution's metadata, in pyproject.toml's dynamic fields), and a feature whose optional
dependency is missing says in one line which extra to install, before anything is written."""

from __future__ import annotations

import re
import sys
from importlib.metadata import version
from pathlib import Path

import pytest

import pywrap
from pywrap.__main__ import main

ROOT = Path(__file__).resolve().parent.parent
source_checkout = pytest.mark.skipif(not (ROOT / "pyproject.toml").is_file(),
                                     reason="not a source checkout")


def _project() -> dict:
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


@source_checkout
def test_the_version_has_one_source() -> None:
    meson = re.search(r"project\('pywrap',.*?version: '([^']+)'",
                      (ROOT / "meson.build").read_text(), re.S)
    assert meson is not None
    project = _project()
    assert "version" not in project and "version" in project["dynamic"]
    assert pywrap.__version__ == version("pywrap-waves") == meson.group(1)


@source_checkout
def test_extras_hold_the_optional_dependencies() -> None:
    project = _project()
    required = " ".join(project["dependencies"])
    extras = project["optional-dependencies"]
    assert "distributed" not in required and "meshio" not in required
    assert extras["sweep"][0].startswith("distributed")
    assert extras["vtk"][0].startswith("meshio")
    assert "pywrap-waves[sweep,vtk]" in extras["test"]


@pytest.mark.parametrize(("module", "extra", "args"), [
    ("distributed", "sweep", ["sweep", "still_tank", "--vary", "output.t_end=0.1,0.2"]),
    ("meshio", "vtk", ["export-vtk"]),
])
def test_a_missing_extra_is_named_in_one_line(module, extra, args, monkeypatch, tmp_path,
                                              capsys) -> None:
    monkeypatch.setitem(sys.modules, module, None)  # import raises ImportError
    out = tmp_path / "out"
    argv = [*args, "--out", str(out)] if extra == "sweep" else [*args, str(tmp_path), "--out",
                                                                 str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1, err
    assert f"pip install 'pywrap-waves[{extra}]'" in err and module in err
    assert not out.exists()
