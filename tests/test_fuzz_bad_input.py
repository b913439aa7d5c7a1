"""Seeded fuzz of bad input: every command, both schemas (docs/run_folders.md).

At least 200 bad inputs, generated from a fixed seed: a bad value for keys of both schemas
(through run-boussinesq, run-sph and run-both), damaged namelist files of both models, bad
option values, over-long and impossible --out folders, damaged run folders for resume and
status, damaged netCDF files for compare and plot, unknown commands. For each the command
must exit with status 2 and print one line starting 'error:' (no traceback), leave the
files of an earlier run (the --out folder, the case folders) unchanged, byte for byte and
in mtime, and never print an inverted range ('[3.23, 2]').

A value counts as bad for a key when the schema refuses it on its own (Param.coerce), so
an input that is accepted and would start a run is a failure here: the models' run loops
are replaced by a tripwire that fails the test.
"""

from __future__ import annotations

import functools
import json
import os
import random
import re
import shutil
import subprocess
import sys
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from matplotlib import animation

from pywrap import boussinesq, cases, importers, sph
from pywrap.__main__ import main
from pywrap.analysis import plots, vtk
from pywrap.config import Param
from pywrap.errors import CaseError
from pywrap.models.boussinesq import config as bc
from pywrap.models.sph import config as sc
from pywrap.runtime import checkpoint
from pywrap.runtime import model as runtime
from pywrap.sweep import engine

SEED = 14
PER_KEY = 2  # bad values drawn per key and command
RANGE = re.compile(r"[\[(](-?[\d.]+(?:e[+-]?\d+)?), (-?[\d.]+(?:e[+-]?\d+)?)[\])]")

NUMBER_TRIES = ["nan", "inf", "-inf", "1e308", "-1e308", "1e400", "abc", "", "1,2", "0x10",
                "1.5.2", "\u0661\u0662", "9" * 400, "-" + "9" * 400, "1e-400x", ".true."]
BOOL_TRIES = ["maybe", "2", "1.5", "yes please", "", ".maybe."]
STR_TRIES = ["nonsense", "CUBIC!", "", "'", "none;rm", "\u00e9"]


def _refused(p: Param, value: str) -> bool:
    try:
        p.coerce("fuzz", value)
    except CaseError:
        return True
    return False


def _candidates(p: Param) -> list[str]:
    if p.kind == "bool":
        tries = BOOL_TRIES
    elif p.kind == "str":
        tries = STR_TRIES if p.choices else []
    else:
        tries = list(NUMBER_TRIES)
        if p.lo is not None:
            tries += [repr(p.lo - 1.0 - abs(p.lo)), repr(p.lo - 1e-3 * (1 + abs(p.lo)))]
        if p.hi is not None:
            tries += [repr(p.hi * 10 + 1), repr(p.hi + 1e-3 * (1 + abs(p.hi)))]
        if p.kind == "int":
            tries += ["1.5", "3e2"]
    return [v for v in tries if _refused(p, v)]


# --------------------------------------------------------------------------- the inputs

Build = Callable[["World"], list[str]]


def _generate() -> list[tuple[str, Build]]:
    rng = random.Random(SEED)
    out: list[tuple[str, Build]] = []
    for model, schema, command in (("boussinesq", bc.SCHEMA, "run-boussinesq"),
                                   ("sph", sc.SPH_SCHEMA, "run-sph")):
        for group, keys in schema.items():
            for key, p in keys.items():
                values = _candidates(p)
                if not values:
                    continue
                for v in rng.sample(values, min(PER_KEY, len(values))):
                    setting = f"{group}.{key}={v}"
                    both = rng.random() < 0.3
                    overwrite = ["--overwrite"] if rng.random() < 0.7 else []
                    if both:
                        out.append((f"run-both {model}.{setting}",
                                    lambda w, s=f"{model}.{setting}", o=overwrite:
                                    ["run-both", "--set", s, "--out", str(w.earlier), *o]))
                    else:
                        out.append((f"{command} {setting}",
                                    lambda w, c=command, s=setting, o=overwrite:
                                    [c, "--set", s, "--out", str(w.earlier), *o]))
    # values each key allows but the other keys do not (cross-checks)
    for command, case, settings in CROSS:
        out.append((f"{command} {case} {' '.join(settings)}",
                    lambda w, c=command, k=case, ss=settings:
                    [c, k, *[a for x in ss for a in ("--set", x)], "--out", str(w.earlier),
                     "--overwrite"]))
    for damage in DEPTH_DAMAGE:
        out.append((f"run-boussinesq bathymetry file {damage}",
                    lambda w, d=damage: ["run-boussinesq", str(w.depth_case(d)), "--set",
                                         "bathymetry.kind=file", "--set",
                                         "bathymetry.file=depth.txt", "--out",
                                         str(w.earlier), "--overwrite"]))
    # damaged namelist files of both models
    for model in ("boussinesq", "sph"):
        for damage in NAMELIST_DAMAGE:
            out.append((f"run-{model} namelist {damage}",
                        lambda w, m=model, d=damage: [f"run-{m}", str(w.case(m, d)),
                                                      "--out", str(w.earlier), "--overwrite"]))
            out.append((f"run-both namelist {model} {damage}",
                        lambda w, m=model, d=damage: ["run-both", str(w.case(m, d)),
                                                      "--out", str(w.earlier), "--overwrite"]))
    # option values
    for command in ("run-boussinesq", "run-sph", "run-both"):
        for v in ("0", "-1", "nan", "inf", "-inf", "1e308", "abc", "", "1e400", "-0"):
            out.append((f"{command} --t-end {v!r}",
                        lambda w, c=command, v=v: [c, "--t-end", v, "--out", str(w.earlier)]))
        for v in ("-1", "nan", "inf", "x"):
            out.append((f"{command} --checkpoint-every {v!r}",
                        lambda w, c=command, v=v: [c, "--checkpoint-every", v,
                                                   "--out", str(w.earlier)]))
        for name in ("a" * 256, "b" * 300 + "/c", "d/" + "é" * 200):
            out.append((f"{command} --out {name[:12]}...",
                        lambda w, c=command, n=name: [c, "--out", str(w.tmp / n)]))
        out.append((f"{command} --out under a file",
                    lambda w, c=command: [c, "--out", str(w.plain_file / "run")]))
        out.append((f"{command} unknown case",
                    lambda w, c=command: [c, "no_such_case", "--out", str(w.earlier)]))
        out.append((f"{command} --set without =",
                    lambda w, c=command: [c, "--set", "grid.nx", "--out", str(w.earlier)]))
        out.append((f"{command} --bogus",
                    lambda w, c=command: [c, "--bogus"]))
    for v in ("nan", "-1", "1e308", "x"):
        out.append((f"run-both --times {v}",
                    lambda w, v=v: ["run-both", "--times", "28", v, "--out", str(w.earlier)]))
        out.append((f"compare --times {v}", lambda w, v=v: ["compare", str(w.nc("ok")),
                                                             "--times", v]))
    out.append(("run-both --times outside the run",
                lambda w: ["run-both", "--t-end", "2", "--times", "5", "--out",
                           str(w.earlier)]))
    out.append(("run-both --t-end shorter than a period",
                lambda w: ["run-both", "--t-end", "1.0", "--out", str(w.earlier)]))
    out.append(("run-both override without model",
                lambda w: ["run-both", "--set", "grid.dx=0.1", "--out", str(w.earlier)]))
    # resume and status on damaged or missing run folders
    for damage in STATUS_DAMAGE:
        for command in ("resume", "status") if damage != "none" else ("resume",):
            out.append((f"{command} status {damage}",
                        lambda w, c=command, d=damage: [c, str(w.run_folder(d))]))
    for v in ("0", "-1", "nan", "inf", "-inf", "1e308", "abc"):
        out.append((f"resume --t-end {v!r}",
                    lambda w, v=v: ["resume", str(w.run_folder("none")), "--t-end", v]))
    for command in ("resume", "status", "compare", "plot"):
        out.append((f"{command} missing folder",
                    lambda w, c=command: [c, str(w.tmp / "nowhere")]))
        out.append((f"{command} a file", lambda w, c=command: [c, str(w.plain_file)]))
    # compare and plot on damaged results
    for damage in NC_DAMAGE:
        for command in ("compare", "plot"):
            out.append((f"{command} {damage}",
                        lambda w, c=command, d=damage: [c, str(w.nc(d))]))
    out.append(("unknown command", lambda w: ["run-everything"]))
    out.append(("cases with an argument", lambda w: ["cases", "extra"]))
    out.append(("no command", lambda w: []))
    return out


CROSS = [
    ("run-sph", "plane_beach", ["output.gauges_x=0.5,5"]),  # outside the tank
    ("run-sph", "still_tank", ["output.gauges_x=-0.1"]),
    ("run-sph", "still_tank", ["output.eta_dx=0.4"]),  # fewer than two eta bins
    ("run-sph", "still_tank", ["geometry.still_water_level=0"]),  # at the bed
    ("run-sph", "still_tank", ["geometry.still_water_level=0.6"]),  # above the domain
    ("run-sph", "still_tank", ["physics.h_swl=1e-6"]),
    ("run-sph", "still_tank", ["physics.h_swl=5"]),  # deeper than the domain
    ("run-sph", "still_tank", ["domain.xmax=-1"]),
    ("run-sph", "still_tank", ["domain.h=0.1"]),
    ("run-sph", "still_tank", ["domain.dx=0.0001", "domain.h=0.00013"]),  # 18 M particles
    ("run-sph", "plane_beach", ["wavemaker.x=9"]),
    ("run-sph", "plane_beach", ["wavemaker.period=1e-5"]),  # k overflowed the dispersion
    ("run-sph", "plane_beach_flap", ["wavemaker.period=0.001"]),
    ("run-both", "plane_beach", ["sph.wavemaker.period=0.01"]),
    ("run-both", "plane_beach", ["sph.output.gauges_x=9"]),
    ("run-boussinesq", "plane_beach", ["bathymetry.kind=flat", "bathymetry.depth=0.001"]),
    ("run-boussinesq", "plane_beach", ["grid.dx=100", "grid.nx=10"]),
    ("run-boussinesq", "plane_beach", ["wavemaker.period=999"]),
    ("run-boussinesq", "plane_beach", ["output.gauges_x=99"]),
    ("run-boussinesq", "plane_beach", ["grid.nx=10000000"]),  # memory
    ("run-boussinesq", "solitary_flat", ["wavemaker.a0=0.3"]),  # > 0.6 h, < 0.8 h
    ("run-boussinesq", "solitary_flat", ["wavemaker.x_crest=99"]),
    ("run-both", "plane_beach", ["boussinesq.time.dt=0.05"]),  # unstable
]
DEPTH_DAMAGE = ("one column", "nan depth", "text", "latin-1", "decreasing x", "too short",
                "huge")
NAMELIST_DAMAGE = ("random bytes", "latin-1", "missing slash", "unterminated string",
                   "duplicate group", "duplicate key", "key before any group",
                   "non-ascii digits", "huge index", "index not from 1", "nul bytes",
                   "unknown group", "empty value", "truncated")
STATUS_DAMAGE = ("format only", "models a string", "no models", "bad state", "not json",
                 "a list", "negative checkpoint_every", "progress not a dict",
                 "unknown model", "none", "nested arrays", "huge integer",
                 "link to /dev/zero", "a FIFO", "a folder", "too large", "latin-1",
                 "models of lists", "message a dict", "pid a bool")
NC_DAMAGE = ("empty", "garbage", "truncated", "boussinesq over sph", "sph over boussinesq",
             "missing sph.nc")

# ------------------------------------------------------- damaged files and the tool commands
# damaged status files and checkpoints, special files, the tool commands' arguments,
# sweeps, a setting given twice, run sizes, case names

CKPT_DAMAGE = ("shape", "dtype float32", "dtype int64", "nan", "inf", "missing array",
               "extra array", "two-dimensional", "record rows", "namelist invalid",
               "namelist missing", "namelist a text", "clock t", "clock step", "other run",
               "other model", "truncated", "empty", "a FIFO", "link to /dev/zero",
               "a folder", "random bytes")
TARGETS = ("comparison.nc", *plots.FIGURES, "run.log", "matching.nml")
SPECIAL = ("a FIFO", "link to /dev/zero", "a folder", "NUL bytes", "too large")
CASE_NAMES = ("@", "plane_beach@", "@comparison", " ", "a" * 300, "b" * 300 + "@x",
              "plane_beach@nosuch", "/nonexistent/case", "../" * 200 + "x", "cases\x00")
T_END_KEYS = (("run-boussinesq", "time.t_end"), ("run-sph", "time.t_end"),
              ("run-sph", "output.t_end"), ("run-both", "boussinesq.time.t_end"),
              ("run-both", "sph.output.t_end"), ("run-both", "sph.time.t_end"))
NUMBER_WORDS = ("nan", "inf", "-inf", "1e400", "abc", "")
ADDRESSES = ("notaurl", "tcp://host", "tcp://host:0", "host:99999", "tcp://:8786",
             "tcp://host:port", "http//x:1", "tcp://h:1:2")


def _second_round() -> list[tuple[str, Build]]:
    out: list[tuple[str, Build]] = []

    def add(name: str, build: Build) -> None:
        out.append((name, build))

    # damaged checkpoints, every file of the folder: resume refuses in one line
    for model in ("boussinesq", "sph"):
        for damage in CKPT_DAMAGE:
            add(f"resume checkpoint {model} {damage}",
                lambda w, m=model, d=damage: ["resume", str(w.checkpointed(m, d)),
                                              "--t-end", "0.2"])
    # more damaged status files
    for damage in STATUS_DAMAGE_2:
        for command in ("status", "resume"):
            add(f"{command} status {damage}",
                lambda w, c=command, d=damage: [c, str(w.run_folder(d))])
    # a file the command writes is a folder
    for target in TARGETS:
        add(f"plot {target} a folder", lambda w, t=target: ["plot", str(w.target(t))])
        add(f"compare {target} a folder", lambda w, t=target: ["compare", str(w.target(t))])
        add(f"run-both --out with {target} a folder",
            lambda w, t=target: ["run-both", "--t-end", "1.5", "--out", str(w.target(t)),
                                 "--overwrite", "--set", "sph.domain.dx=0.02",
                                 "--set", "sph.domain.h=0.026"])
    # export-vtk
    for damage in ("boussinesq over sph", "sph over boussinesq", "empty", "garbage",
                   "truncated"):  # the damaged file: sph.nc, except in "sph over boussinesq"
        damaged = "boussinesq" if damage == "sph over boussinesq" else "sph"
        for model in (damaged, "both"):
            add(f"export-vtk {damage} --model {model}",
                lambda w, d=damage, m=model: ["export-vtk", str(w.nc(d)), "--model", m])
    add("export-vtk --out a file", lambda w: ["export-vtk", str(w.nc("ok")), "--out",
                                              str(w.plain_file)])
    add("export-vtk vtk a file", lambda w: ["export-vtk", str(w.nc("vtk a file"))])
    add("export-vtk --model lbm", lambda w: ["export-vtk", str(w.nc("ok")), "--model", "lbm"])
    add("export-vtk missing folder", lambda w: ["export-vtk", str(w.tmp / "nowhere")])
    # animate: options and files
    for option, values in (("--fps", ("inf", "1e308", "0", "-1", "nan", "abc", "1e-5", "101",
                                      "")),
                           ("--every", ("0", "-1", "1.5", "abc", "", "1e3")),
                           ("--t-start", NUMBER_WORDS), ("--t-end", NUMBER_WORDS)):
        for v in values:
            add(f"animate {option} {v!r}",
                lambda w, o=option, v=v: ["animate", str(w.nc("ok")), "--model", "boussinesq",
                                          "--out", str(w.tmp / "a.gif"), o, v])
    for args in (["--t-start", "5", "--t-end", "1"], ["--t-start", "99"],
                 ["--t-end", "-50"], ["--format", "avi"], ["--out", "x.txt"],
                 ["--model", "lbm"]):
        add(f"animate {' '.join(args)}",
            lambda w, a=args: ["animate", str(w.nc("ok")), "--model", "boussinesq", *a])
    add("animate --out a folder", lambda w: ["animate", str(w.nc("ok")), "--model",
                                             "boussinesq", "--out", str(w.nc("gif folder")
                                                                        / "a.gif")])
    for damage in ("boussinesq over sph", "sph over boussinesq", "no eta", "no time",
                   "missing sph.nc", "empty", "garbage"):
        damaged = "boussinesq" if damage == "sph over boussinesq" else "sph"
        for model in (damaged, "both"):
            add(f"animate {damage} --model {model}",
                lambda w, d=damage, m=model: ["animate", str(w.nc(d)), "--model", m])
    # sweeps
    base = ["sweep", "plane_beach", "--t-end", "0.1"]
    for a in ADDRESSES:
        add(f"sweep --scheduler {a}",
            lambda w, a=a: [*base, "--vary", "wavemaker.height=0.01,0.02", "--scheduler", a,
                            "--out", str(w.tmp / "sw-new")])
    for option, values in (("--workers", ("0", "-1", "abc", "1000000000", "")),
                           ("--threads-per-run", ("0", "abc", "99999")),
                           ("--t-end", ("0", "-1", "nan", "abc")),
                           ("--checkpoint-every", ("-1", "nan", "abc"))):
        for v in values:
            add(f"sweep {option} {v!r}",
                lambda w, o=option, v=v: ["sweep", "plane_beach", "--vary",
                                          "wavemaker.height=0.01,0.02", o, v, "--out",
                                          str(w.tmp / "sw-new")])
    for vary in ("wavemaker.height", "=1,2", "wavemaker.height=", "wavemaker.height=0.01,,0.02",
                 "wavemaker.height=0.01,0.01", "wavemaker.height=0:1:0",
                 "wavemaker.height=0:1:1000000", "wavemaker.height=nan:1:3",
                 "wavemaker.height=1:inf:3", "wavemaker.colour=1,2", "paint.height=1,2",
                 "sph.wavemaker.height=0.01,0.02", "a.b.c.d=1,2", "wavemaker.height=-1,0.02",
                 "wavemaker.period=0,1.4", "grid.nx=1.5,2", "time.t_end=1,2",
                 "wavemaker.height=0.01:0.03:x", "wavemaker.kind=source,wiggle"):
        add(f"sweep --vary {vary}",
            lambda w, v=vary: [*base, "--vary", v, "--out", str(w.tmp / "sw-new")])
    for args in (["--vary", "wavemaker.height=0.01,0.02", "--vary", "wavemaker.period=1,2,3",
                  "--zip"],
                 ["--vary", "wavemaker.height=0.01,0.02", "--set", "wavemaker.height=0.03"],
                 ["--vary", "wavemaker.height=0.01,0.02", "--set", "time.t_end=5"],
                 ["--vary", "wavemaker.height=0.01,0.02", "--model", "both"],
                 ["--vary", "wavemaker.height=0.01,0.02", "--model", "lbm"],
                 ["--vary", "wavemaker.height=0.01,0.02", "--set", "grid.nx=abc"]):
        add(f"sweep {' '.join(args)}",
            lambda w, a=args: [*base, *a, "--out", str(w.tmp / "sw-new")])
    for where in ("a file", "a run folder", "another design", "under a file"):
        add(f"sweep --out {where}",
            lambda w, d=where: [*base, "--vary", "wavemaker.height=0.01,0.02", "--out",
                                str(w.sweep_out(d))])
    for damage in ("missing", "not a sweep folder", "garbage", "a FIFO", "unknown metric",
                   "sweep.json damaged"):
        add(f"plot-sweep {damage}",
            lambda w, d=damage: ["plot-sweep", str(w.sweep_folder(d)), "wave_height"])
    # special files as a namelist or a bathymetry file
    for model in ("boussinesq", "sph"):
        for kind in SPECIAL:
            add(f"run-{model} namelist {kind}",
                lambda w, m=model, k=kind: [f"run-{m}", str(w.special_case(m, k)), "--out",
                                            str(w.earlier), "--overwrite"])
    for kind in SPECIAL:
        add(f"run-boussinesq bathymetry file {kind}",
            lambda w, k=kind: ["run-boussinesq", str(w.special_case("depth", k)), "--set",
                               "bathymetry.kind=file", "--set", "bathymetry.file=depth.txt",
                               "--out", str(w.earlier), "--overwrite"])
    # case names
    for name in CASE_NAMES:
        for command in ("run-boussinesq", "run-sph", "run-both", "sweep"):
            more = ["--vary", "wavemaker.height=0.01,0.02"] if command == "sweep" else []
            add(f"{command} case {name[:12]!r} ({len(name)} characters)",
                lambda w, c=command, n=name, x=more: [c, n, *x, "--out", str(w.tmp / "new")])
    # a setting given twice: --t-end and a t_end override
    for command, key in T_END_KEYS:
        for v in (*NUMBER_WORDS, "-1", "1e300"):
            add(f"{command} --set {key}={v} --t-end 1.5",
                lambda w, c=command, k=key, v=v: [c, "--set", f"{k}={v}", "--t-end", "1.5",
                                                  "--out", str(w.earlier), "--overwrite"])
        add(f"{command} --set {key}=2 --t-end 1.5 (disagree)",
            lambda w, c=command, k=key: [c, "--set", f"{k}=2", "--t-end", "1.5", "--out",
                                         str(w.earlier), "--overwrite"])
    # a separator missing, an override holding two settings
    for model in ("boussinesq", "sph"):
        for damage in ("missing separator", "missing equals", "two strings"):
            add(f"run-{model} namelist {damage}",
                lambda w, m=model, d=damage: [f"run-{m}", str(w.case(m, d)), "--out",
                                              str(w.earlier), "--overwrite"])
    for command, setting in (("run-boussinesq", "grid.nx=156 dx=0.05"),
                             ("run-sph", "domain.dx=0.02 h=0.026"),
                             ("run-both", "boussinesq.grid.nx=156 dx=0.05")):
        add(f"{command} --set {setting}",
            lambda w, c=command, x=setting: [c, "--set", x, "--out", str(w.earlier),
                                             "--overwrite"])
    # runs beyond the size limits
    for command, prefix in (("run-sph", ""), ("run-both", "sph.")):
        for settings in (["output.dt_out=1e-7"],
                         ["domain.dx=0.0005", "domain.h=0.00065"]):
            add(f"{command} size {' '.join(settings)}",
                lambda w, c=command, p=prefix, ss=settings: [
                    c, *[a for x in ss for a in ("--set", p + x)], "--t-end", "1.5", "--out",
                    str(w.earlier), "--overwrite"])
    for command, prefix in (("run-boussinesq", ""), ("run-both", "boussinesq.")):
        for settings in (["time.dt=1e-4", "output.dt_gauge=1e-4"],
                         ["grid.nx=2000000", "time.dt=1e-6", "output.dt_gauge=1",
                          "output.dt_snapshot=10"]):
            add(f"{command} size {' '.join(settings)}",
                lambda w, c=command, p=prefix, ss=settings: [
                    c, *[a for x in ss for a in ("--set", p + x)], "--t-end", "20", "--out",
                    str(w.earlier), "--overwrite"])
    for model in ("sph", "boussinesq"):
        add(f"run-both case without {model}.nml",
            lambda w, m=model: ["run-both", str(w.without(m)), "--out", str(w.tmp / "new")])
    return out


STATUS_DAMAGE_2 = ("empty", "whitespace", "utf-16", "null", "a number", "state a list",
                   "command unknown", "started a list", "times a dict", "run_id a number",
                   "checkpoint_every a text", "progress t a text")
SECOND = _second_round()
INPUTS = _generate() + SECOND


def _made_once(make: Callable[..., Path]) -> Callable[..., Path]:
    """A World method that makes the files of an input once: later calls with the same
    arguments return the path made first, and protected() knows every path made."""
    @functools.wraps(make)
    def once(self: World, *args: str) -> Path:
        key = (make.__name__, *args)
        if key not in self._built:
            self._built[key] = make(self, *args)
        return self._built[key]

    return once


class World:
    """The files the fuzz inputs point at, made once per module under tmp."""

    def __init__(self, tmp: Path) -> None:
        self.tmp = tmp
        self.earlier = tmp / "earlier"
        self.earlier.mkdir()
        for name, data in (("boussinesq.nc", b"earlier boussinesq results"),
                           ("sph.nc", b"earlier sph results"),
                           ("boussinesq.nml", b"&grid nx = 156 /\n"),
                           ("sph.nml", b"&domain dx = 0.01 /\n"), ("notes.txt", b"keep me")):
            (self.earlier / name).write_bytes(data)
        self.plain_file = tmp / "plain.txt"
        self.plain_file.write_text("a file, not a folder")
        self._built: dict[tuple, Path] = {}  # by (method, arguments): _made_once

    def protected(self, args: list[str] | None = None) -> list[Path]:
        """The files an input must leave unchanged: the earlier run, the damaged cases and
        every folder made for the inputs that the input's arguments point into."""
        built = list(self._built.values())
        if args is not None:
            built = [b for b in built if any(a.startswith(str(b)) for a in args)]
        return [self.earlier, self.plain_file.parent / "cases", *built]

    @_made_once
    def case(self, model: str, damage: str) -> Path:
        name = "plane_beach" if model == "boussinesq" else "still_tank"
        folder = self.tmp / "cases" / f"{model}-{damage.replace(' ', '_')}"
        shutil.copytree(cases.find_case(name).folder, folder)
        path = folder / f"{model}.nml"
        text = path.read_text()
        first = re.search(r"&(\w+)", text)
        assert first is not None
        group = first[1]
        edits: dict[str, Callable[[], bytes]] = {
            "random bytes": lambda: random.Random(SEED).randbytes(300),
            "latin-1": lambda: ("! caf\u00e9\n" + text).encode("latin-1"),
            "missing slash": lambda: text.replace("\n/", "\n", 1).encode(),
            "unterminated string": lambda: (text + "\n&output x = 'open\n/\n").encode(),
            "duplicate group": lambda: (text + f"\n&{group}\n/\n").encode(),
            "duplicate key": lambda: re.sub(r"(\n\s*)(\w+\s*=\s*[^\n]*)", r"\1\2\1\2", text,
                                            count=1).encode(),
            "key before any group": lambda: ("dx = 0.01\n" + text).encode(),
            "non-ascii digits": lambda: text.replace(f"&{group}",
                                                     f"&{group}\n    dx = \u0661", 1).encode(),
            "huge index": lambda: (text + "\n&output gauges_x(100000000) = 0.3 /\n").encode(),
            "index not from 1": lambda: text.replace(
                "&output", "&output\n    t_end(2) = 0.3", 1).encode(),
            "nul bytes": lambda: text.encode() + b"\0\0\0",
            "unknown group": lambda: (text + "\n&colours red = 1 /\n").encode(),
            "empty value": lambda: text.replace(f"&{group}", f"&{group}\n    dx = ,", 1).encode(),
            "truncated": lambda: text[: text.index("\n/")].encode(),
            # a second round: 'nx = 156 nx 156', 'nx 156', kind = 'a' 'b'
            "missing separator": lambda: re.sub(r"(\n[ \t]*)(\w+)[ \t]*=[ \t]*([^\s!,/]+)",
                                                r"\1\2 = \3 \2 \3", text, count=1).encode(),
            "missing equals": lambda: re.sub(r"(\n[ \t]*)(\w+)[ \t]*=[ \t]*([^\s!,/]+)",
                                             r"\1\2 \3", text, count=1).encode(),
            "two strings": lambda: re.sub(r"(\w+[ \t]*=[ \t]*'[^']*')", r"\1 'other'", text,
                                          count=1).encode(),
        }
        path.write_bytes(edits[damage]())
        return folder

    @_made_once
    def depth_case(self, damage: str) -> Path:
        folder = self.tmp / "depth" / damage.replace(" ", "_")
        shutil.copytree(cases.find_case("plane_beach").folder, folder)
        text = {"one column": "-4.0\n3.75\n", "nan depth": "-4.0 nan\n3.75 0.1\n",
                "text": "x depth\n-4 0.18\n", "decreasing x": "3.75 0.1\n-4.0 0.18\n",
                "too short": "-4.0 0.18\n", "huge": "-4.0 1e300\n3.75 0.1\n"}
        path = folder / "depth.txt"
        if damage == "latin-1":
            path.write_bytes("# profondeur \u00e9\n-4.0 0.18\n3.75 0.1\n".encode("latin-1"))
        else:
            path.write_text(text[damage])
        return folder

    @_made_once
    def run_folder(self, damage: str) -> Path:
        folder = self.tmp / "runs" / damage.replace(" ", "_")
        folder.mkdir(parents=True)
        good = {"format": "pywrap-status", "version": 1, "run_id": "0" * 32,
                "state": "interrupted", "command": "run-sph", "case": "still_tank",
                "models": ["sph"], "checkpoint_every": 60.0, "times": None,
                "progress": {"sph": {"state": "interrupted", "t": 0.1, "t_end": 1.0,
                                     "step": 10}}}
        status: object = {
            "format only": {"format": "pywrap-status"},
            "models a string": {**good, "models": "sph"},
            "no models": {**good, "models": []},
            "bad state": {**good, "state": "exploded"},
            "not json": None,
            "a list": [good],
            "negative checkpoint_every": {**good, "checkpoint_every": -5},
            "progress not a dict": {**good, "progress": [1, 2]},
            "unknown model": {**good, "models": ["lbm"]},
            "none": good,  # valid, but holds no checkpoint
            "models of lists": {**good, "models": [["sph"]]},
            "message a dict": {**good, "message": {"a": 1}},
            "pid a bool": {**good, "pid": True},
            "null": None, "a number": 42, "state a list": {**good, "state": ["x"]},
            "command unknown": {**good, "command": "run-lbm"},
            "started a list": {**good, "started": [1]},
            "times a dict": {**good, "times": {"a": 1}},
            "run_id a number": {**good, "run_id": 5},
            "checkpoint_every a text": {**good, "checkpoint_every": "60"},
            "progress t a text": {**good, "progress": {"sph": {"state": "interrupted",
                                                               "t": "soon"}}},
        }.get(damage, "not json")
        path = folder / "status.json"
        special = {  # the reader must never block on these, nor stream without end
            "link to /dev/zero": lambda: path.symlink_to("/dev/zero"),
            "a FIFO": lambda: os.mkfifo(path),
            "a folder": lambda: path.mkdir(),
            "nested arrays": lambda: path.write_text(
                json.dumps(good)[:-1] + ', "x": ' + "[" * 100_000 + "]" * 100_000 + "}"),
            "huge integer": lambda: path.write_text(json.dumps(good).replace(
                '"checkpoint_every": 60.0', '"checkpoint_every": 1' + "0" * 400)),
            "too large": lambda: path.write_text(json.dumps({**good, "x": "a" * (2 << 20)})),
            "latin-1": lambda: path.write_bytes(json.dumps({**good, "case": "caf\u00e9"}
                                                           ).replace("\\u00e9", "\u00e9"
                                                                     ).encode("latin-1")),
            "empty": lambda: path.write_bytes(b""),
            "whitespace": lambda: path.write_text("  \n\t\n"),
            "utf-16": lambda: path.write_bytes(json.dumps(good).encode("utf-16")),
        }
        if damage in special:
            special[damage]()
        else:
            path.write_text("{not json" if status == "not json" else json.dumps(status))
        return folder

    @_made_once
    def nc(self, damage: str) -> Path:
        folder = self.tmp / "nc" / damage.replace(" ", "_")
        folder.mkdir(parents=True)
        bous_nc = folder / "boussinesq.nc"
        sph_nc = folder / "sph.nc"
        self._results(bous_nc, sph_nc)
        if damage == "empty":
            sph_nc.write_bytes(b"")
        elif damage == "garbage":
            sph_nc.write_bytes(random.Random(SEED).randbytes(2000))
        elif damage == "truncated":
            sph_nc.write_bytes(sph_nc.read_bytes()[:3000])
        elif damage == "boussinesq over sph":
            shutil.copy(bous_nc, sph_nc)
        elif damage == "sph over boussinesq":
            shutil.copy(sph_nc, bous_nc)
        elif damage == "missing sph.nc":
            sph_nc.unlink()
        elif damage == "vtk a file":
            (folder / "vtk").write_text("a file, not the export folder")
        elif damage == "gif folder":
            (folder / "a.gif").mkdir()
        elif damage in ("no eta", "no time"):
            import xarray as xr

            with xr.open_dataset(sph_nc) as ds:
                ds = ds.load()
            ds = ds.drop_vars(["eta"]) if damage == "no eta" else ds.isel(time=slice(0, 0))
            ds.to_netcdf(sph_nc)
        return folder

    @_made_once
    def target(self, name: str) -> Path:
        """A run-both folder in which a file the comparison writes is a folder."""
        folder = self.tmp / "targets" / name
        shutil.copytree(self.nc("ok"), folder)
        (folder / name).unlink(missing_ok=True)
        (folder / name).mkdir()
        return folder

    @_made_once
    def checkpointed(self, model: str, damage: str) -> Path:
        """A run folder of a short checkpointed run of model whose every checkpoint has
        the damage."""
        base = self.tmp / "ckpt-base" / model
        if not base.is_dir():
            args = (["run-boussinesq"] if model == "boussinesq" else
                    ["run-sph", "still_tank", "--set", "domain.dx=0.05", "--set",
                     "domain.h=0.065"])
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # the coarse resolution
                assert main([*args, "--t-end", "0.1", "--out", str(base)]) == 0
        folder = self.tmp / "ckpt" / f"{model}-{damage.replace(' ', '_').replace('/', '')}"
        shutil.copytree(base, folder)
        for path in checkpoint.paths(folder, model):
            _damage_checkpoint(path, model, damage)
        return folder

    @_made_once
    def special_case(self, what: str, kind: str) -> Path:
        """A case folder whose namelist (what: a model) or bathymetry file (what: depth) is
        a FIFO, a link to /dev/zero, a folder, NUL bytes or too large to be one."""
        folder = self.tmp / "special" / f"{what}-{kind.replace(' ', '_').replace('/', '')}"
        shutil.copytree(cases.find_case("still_tank" if what == "sph" else "plane_beach")
                        .folder, folder)
        path = folder / ("depth.txt" if what == "depth" else f"{what}.nml")
        path.unlink(missing_ok=True)
        if kind == "a FIFO":
            os.mkfifo(path)
        elif kind == "link to /dev/zero":
            path.symlink_to("/dev/zero")
        elif kind == "a folder":
            path.mkdir()
        elif kind == "NUL bytes":
            path.write_bytes(b"\0" * 4096)
        else:  # too large: a sparse file beyond the readers' bound
            with path.open("wb") as f:
                f.truncate(80 << 20)
        return folder

    @_made_once
    def without(self, model: str) -> Path:
        """plane_beach without the namelists of model."""
        folder = self.tmp / "without" / model
        shutil.copytree(cases.find_case("plane_beach").folder, folder)
        for p in folder.glob(f"{model}*.nml"):
            p.unlink()
        return folder

    @_made_once
    def sweep_out(self, where: str) -> Path:
        if where == "a file":
            return self.plain_file
        if where == "under a file":
            return self.plain_file / "sweep"
        folder = self.tmp / "sweeps" / where.replace(" ", "_")
        if where == "a run folder":
            shutil.copytree(self.checkpointed("boussinesq", "none"), folder)
        else:  # another design
            from pywrap.sweep import design

            folder.mkdir(parents=True)
            design.record(folder, design.Design("plane_beach", "boussinesq",
                                                [design.Vary("wavemaker.height",
                                                             ("0.05", "0.06"))]))
        return folder

    @_made_once
    def sweep_folder(self, damage: str) -> Path:
        """A folder given to plot-sweep."""
        if damage == "missing":
            return self.tmp / "no-sweep-here"
        if damage == "not a sweep folder":
            return self.nc("ok")
        folder = self.tmp / "sweep-folders" / damage.replace(" ", "_")
        folder.mkdir(parents=True)
        path = folder / "sweep.nc"
        if damage == "garbage":
            path.write_bytes(random.Random(SEED).randbytes(3000))
        elif damage == "a FIFO":
            os.mkfifo(path)
        elif damage == "unknown metric":
            import xarray as xr

            xr.Dataset({"runup": ("member", [0.01, 0.02])},
                       attrs={"sweep_keys": "wavemaker_height"}).to_netcdf(path)
        else:  # sweep.nc empty
            path.write_bytes(b"")
        return folder

    def _results(self, bous_nc: Path, sph_nc: Path) -> None:
        """Tiny real results of both models (made once, copied)."""
        src = self.tmp / "results"
        if not src.is_dir():
            boussinesq.run("plane_beach", ["output.dt_snapshot=0.05"], t_end=0.1,
                           out_dir=src)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # the coarse resolution
                sph.run("still_tank", {"domain.dx": 0.05, "domain.h": 0.065,
                                       "output.dt_out": 0.05}, t_end=0.1, out_dir=src,
                        progress=False)
        shutil.copy(src / "boussinesq.nc", bous_nc)
        shutil.copy(src / "sph.nc", sph_nc)


def _damage_checkpoint(path: Path, model: str, damage: str) -> None:
    """Damage one checkpoint file (CKPT_DAMAGE; 'none' leaves it as it is)."""
    if damage == "none":
        return
    raw = {"truncated": lambda b: b[: len(b) // 2], "empty": lambda b: b"",
           "random bytes": lambda b: random.Random(SEED).randbytes(2000)}
    if damage in raw:
        path.write_bytes(raw[damage](path.read_bytes()))
        return
    if damage in ("a FIFO", "link to /dev/zero", "a folder"):
        path.unlink()
        {"a FIFO": lambda: os.mkfifo(path), "link to /dev/zero":
         lambda: path.symlink_to("/dev/zero"), "a folder": lambda: path.mkdir()}[damage]()
        return
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    meta = json.loads(str(arrays.pop("meta")))
    state = [k for k in arrays if k.startswith("state.") and arrays[k].ndim == 1
             and arrays[k].size > 1]
    floats = [k for k in state if arrays[k].dtype == np.float64]
    ints = [k for k in state if arrays[k].dtype == np.int32]
    rows = [k for k in arrays if k.startswith("record.") and arrays[k].ndim == 2]
    first = {"boussinesq": ("grid", "nx"), "sph": ("domain", "dx")}[model]
    edits = {
        "shape": lambda: arrays.update({state[0]: arrays[state[0]][:-1]}),
        "dtype float32": lambda: arrays.update({floats[0]: arrays[floats[0]].astype(np.float32)}),
        "dtype int64": lambda: arrays.update({ints[0]: arrays[ints[0]].astype(np.int64)}),
        "nan": lambda: arrays[floats[0]].__setitem__(0, np.nan),
        "inf": lambda: arrays[floats[-1]].__setitem__(-1, np.inf),
        "missing array": lambda: arrays.pop(state[0]),
        "extra array": lambda: arrays.update({"state.bogus": np.zeros(3)}),
        "two-dimensional": lambda: arrays.update({state[0]: arrays[state[0]][:, None]}),
        "record rows": lambda: arrays.update({rows[0]: arrays[rows[0]][:, :-1]}),
        "namelist invalid": lambda: meta["nml"][first[0]].update({first[1]: -5}),
        "namelist missing": lambda: meta.pop("nml"),
        "namelist a text": lambda: meta.update(nml="&grid nx = 156 /"),
        "clock t": lambda: meta.update(t=meta["t"] + 0.05),
        "clock step": lambda: meta.update(step=meta["step"] + 7),
        "other run": lambda: meta.update(run_id="f" * 32),
        "other model": lambda: meta.update(model="sph" if model == "boussinesq"
                                           else "boussinesq"),
    }
    edits[damage]()
    with path.open("wb") as f:
        np.savez(f, meta=np.array(json.dumps(meta)), **arrays)


def _snapshot(paths: list[Path]) -> dict[str, tuple[bytes, int]]:
    snap = {}
    for root in paths:
        for p in [root, *root.rglob("*")] if root.is_dir() else [root]:
            if p.is_file():
                snap[str(p)] = (p.read_bytes(), p.stat().st_mtime_ns)
    return snap


@pytest.fixture(scope="module")
def world(tmp_path_factory: pytest.TempPathFactory) -> World:
    w = World(tmp_path_factory.mktemp("fuzz"))
    for _name, build in INPUTS:  # every file the inputs need, before any snapshot
        build(w)
    return w


@pytest.fixture()
def tripwire(monkeypatch: pytest.MonkeyPatch) -> None:
    """A refused input never reaches a model's time stepping."""
    def accepted(*args: object, **kwargs: object) -> None:
        raise AssertionError("a bad input was accepted: the run started")

    monkeypatch.setattr(runtime, "execute", accepted)  # the one loop of both models
    monkeypatch.setattr(engine, "connect", accepted)  # a sweep's cluster
    monkeypatch.setattr(plots, "all_figures", accepted)  # plot
    monkeypatch.setattr(animation.Animation, "save", accepted)  # animate
    monkeypatch.setattr(vtk, "export_sph", accepted)  # export-vtk
    monkeypatch.setattr(vtk, "export_boussinesq", accepted)
    monkeypatch.setattr(importers, "import_run", accepted)


def test_there_are_at_least_200_inputs_across_every_command_and_both_schemas() -> None:
    names = [n for n, _ in INPUTS]
    assert len(names) >= 200 and len(set(names)) == len(names)
    for command in ("run-boussinesq", "run-sph", "run-both", "resume", "status", "compare",
                    "plot", "cases"):
        assert sum(n.startswith(command) for n in names) >= 1, command
    groups = {n.split()[-1].split(".")[0] for n in names if n.startswith("run-boussinesq ")}
    assert set(bc.SCHEMA) - {"boundaries"} <= groups | {"boundaries"}
    groups = {n.split()[-1].split(".")[0] for n in names if n.startswith("run-sph ")}
    assert set(sc.SPH_SCHEMA) <= groups


def test_damaged_files_and_tool_commands_have_at_least_300_inputs() -> None:
    """Damaged status files and checkpoints, special files, the tool commands' arguments
    (plot, compare, export-vtk, animate, plot-sweep), sweeps, a setting given twice, run
    sizes and case names."""
    names = [n for n, _ in SECOND]
    assert len(names) >= 300 and len(set(n for n, _ in INPUTS)) == len(INPUTS)
    for part in ("resume checkpoint boussinesq", "resume checkpoint sph", "status status",
                 "plot ", "compare ", "export-vtk ", "animate ", "sweep ", "plot-sweep ",
                 "namelist a FIFO", "bathymetry file link to /dev/zero", "case '@'",
                 "(disagree)", "size ", "missing separator"):
        assert sum(part in n for n in names) >= 1, part


def run_cli(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    capsys.readouterr()
    try:
        code = main(args)
    except SystemExit as exc:  # argparse
        code = exc.code if isinstance(exc.code, int) else 2
    return code, capsys.readouterr().err


@pytest.mark.filterwarnings("ignore:sph. h/dx")
@pytest.mark.parametrize("index", range(len(INPUTS)), ids=[n for n, _ in INPUTS])
def test_bad_input_exits_2_with_one_line(index: int, world: World, tripwire: None,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    name, build = INPUTS[index]
    args = build(world)
    before = _snapshot(world.protected(args))
    code, err = run_cli(args, capsys)
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert code == 2, (name, code, err)
    assert "Traceback" not in err
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    for lo, hi in RANGE.findall(lines[0].partition("allowed")[2]):
        assert float(lo) <= float(hi), f"inverted range in {lines[0]!r}"
    assert _snapshot(world.protected(args)) == before, f"{name}: files changed"
    assert "None" not in lines[0] and not re.search(r"\[\s*'|\['", lines[0]), lines[0]


@pytest.mark.slow
def test_a_sample_in_fresh_interpreters_prints_no_traceback(world: World) -> None:
    """The same checks at the process level for a seeded sample of the inputs."""
    rng = random.Random(SEED)
    for name, build in rng.sample(INPUTS, 12):
        args = build(world)
        before = _snapshot(world.protected(args))
        proc = subprocess.run([sys.executable, "-m", "pywrap", *args], capture_output=True,
                              text=True, timeout=300, stdin=subprocess.DEVNULL)
        lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
        assert proc.returncode == 2, (name, proc.stderr)
        assert "Traceback" not in proc.stderr and len(lines) == 1, (name, proc.stderr)
        assert _snapshot(world.protected(args)) == before, name
