"""The commands behind the command line, as typed functions: run one model, run both and
compare them, resume, status, compare, plot, export-vtk, animate, import. pywrap.__main__
parses the arguments and calls these; the sweep (pywrap.sweep) validates its members
through ``check_run`` and ``plan_run_both``, the checks the run commands make.

Models are looked up in pywrap.registry; each runs through its module's ``run`` /
``resume`` (the one loop of pywrap.runtime.model). run-both is written for the pair of
pywrap.registry.PAIR: the paddle model, whose incident wave the source model is matched
to (pywrap.analysis.matching), and the source model.

A setting given both as a command-line option and as a namelist override (``--t-end``
and ``--set time.t_end=...``) is one setting: ``_one_t_end`` validates both and refuses
them when they disagree.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

from . import __version__, cases, limits, registry
from . import io as pio
from .analysis import matching
from .errors import CaseError, DiskFullError, PywrapError, RunInterruptedError, SolverError
from .runtime import model as runtime_model
from .runtime.progress import FrameBars, JobProgress, ProgressLine, on_terminal
from .runtime.runfolder import (
    RunFolder,
    check_free,
    describe,
    hold,
    process_state,
    start_fresh,
)
from .runtime.session import stop_on_signals

if TYPE_CHECKING:
    import xarray as xr

Say = Callable[[str], None]
Overrides = Sequence[str]
DEFAULT_CHECKPOINT_EVERY = 60.0  # s of wall time
EXPORT_MODELS = tuple(reversed(registry.names()))  # export-vtk, animate: the particles first

PADDLE, SOURCE = registry.PADDLE, registry.SOURCE
PAIR = registry.PAIR

def _progress(label: str) -> ProgressLine | None:
    """A progress line when stdout is a terminal, else None (no progress at all)."""
    return ProgressLine(label) if on_terminal() else None


def default_out(case: str | os.PathLike[str] | cases.Case) -> Path:
    """runs/<case>-<YYYYmmdd-HHMMSS>, the output folder of a run not told one."""
    name = (case.name if isinstance(case, cases.Case) else Path(os.fspath(case)).name) or "case"
    return Path("runs") / f"{name}-{datetime.now():%Y%m%d-%H%M%S}"


def case_lines() -> list[str]:
    """What ``cases`` prints: each case, its description, its models and variants."""
    found = cases.list_cases()
    width = max((len(c.name) for c in found), default=0)
    lines = []
    for c in found:
        models = ", ".join(m for m in registry.names() if c.has_model(m))
        variants = "".join(f", {c.name}@{v}" for v in c.variants)  # cases.py: <case>@<variant>
        lines.append(f"{c.name:<{width}}  {c.description}  [{models}{variants}]")
    return lines


def _one_t_end(model: str, overrides: cases.Overrides, t_end: float | None) -> None:
    """--t-end and an override of the model's t_end key (or an alias of it) set one
    setting: the override is validated on its own (a bad value is never dropped for the
    option's), and when both are given with different values they are refused, naming
    both (CaseError)."""
    entry = registry.get(model)
    parsed = cases.parse_overrides(overrides, model)
    schema = entry.require().MODEL_SPEC.schema
    group, key = entry.t_end_keys[0].split(".")
    for name in entry.t_end_keys:
        g, k = name.split(".")
        if k not in parsed.get(g, {}):
            continue
        value = schema[group][key].coerce(f"{model} {name} (--set)", parsed[g][k])
        if t_end is not None and value != t_end:
            raise CaseError(f"--t-end = {t_end:g} s and {model} {name} = {value:g} s (--set) "
                            "are one setting given two values; give one of them")


def check_run(model: str, case: str | os.PathLike[str] | cases.Case,
              overrides: Overrides = (), t_end: float | None = None, force: bool = False,
              say: Say = print, checkpoint_every: float | None = None
              ) -> tuple[cases.Case, dict[str, dict[str, Any]]]:
    """Everything run-<model> refuses before it makes its folder: the case, the namelist
    with the overrides and t_end (one setting with a t_end override), the run's size and
    time (refused beyond pywrap.limits unless force; the size line said). The case and the
    validated namelist."""
    entry = registry.get(model)
    mod = entry.require()
    c = cases.find_case(case)
    _one_t_end(model, overrides, t_end)
    _, nml = mod.MODEL_SPEC.load(c, overrides, t_end)
    _size_note(entry, nml, force, say, checkpoint_every)
    return c, nml


def run_model(model: str, case: str | os.PathLike[str] | cases.Case = "plane_beach",
              overrides: Overrides = (), t_end: float | None = None,
              out: str | os.PathLike[str] | None = None, overwrite: bool = False,
              checkpoint_every: float = DEFAULT_CHECKPOINT_EVERY, force: bool = False,
              progress: bool | None = None, say: Say = print) -> xr.Dataset:
    """run-<model>: one model of the registry on one case, into out (default
    runs/<case>-<time>); everything refused before the folder is made (check_run).
    progress: a progress line (None: when stdout is a terminal). The results."""
    entry = registry.get(model)
    folder = pio.check_name(out if out is not None else default_out(case))
    c, _ = check_run(model, case, overrides, t_end, force, say, checkpoint_every)
    line = _progress(entry.name) if progress is None else (ProgressLine(entry.name)
                                                           if progress else False)
    ds = entry.require().run(c, list(overrides), t_end, folder, line, overwrite=overwrite,
                             checkpoint_every=checkpoint_every)
    say(entry.done(ds, folder, None))
    return ds


def _model(name: str) -> Any:
    """The module of a registered model when it can run a case, else None."""
    return registry.get(name).load()


def _require(name: str) -> Any:
    """The module of a registered model; SolverError when it cannot run here."""
    mod = _model(name)
    if mod is None:
        raise SolverError(registry.get(name).missing)
    return mod


class RunLog:
    """print() to stdout and to a run folder's log file at once."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.job: JobProgress | None = None  # its line is cleared before each log line
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            self.file: Any = path.open("a", encoding="utf-8")
        except OSError:
            self.file = None
        self.say(f"pywrap {__version__}, {datetime.now():%Y-%m-%d %H:%M:%S}: "
                 + " ".join(sys.argv))

    def say(self, text: str) -> None:
        if self.job is not None:
            self.job.clear()
        print(text, flush=True)
        if self.file is None:
            return
        try:
            self.file.write(text + "\n")
            self.file.flush()
        except OSError:  # a full disk: the log stops, the run (and stdout) go on
            self.file = None

    def close(self) -> None:
        if self.file is not None:
            with contextlib.suppress(OSError):
                self.file.close()


def _check_times(times: Sequence[float] | None, t_end: float) -> None:
    """Explicit comparison times must lie inside the run, checked before any run."""
    for t in times or ():
        if not 0.0 <= t <= t_end + 1e-9:
            raise CaseError(f"comparison time {t:g} s is outside the run; allowed range "
                            f"[0, {t_end:g}] s (the run's t_end)")


def _compare(out: Path, times: Sequence[float] | None, say) -> tuple:
    """Read a run folder, write comparison.nc and print its table: the metric table of a
    regular wave, the windows and statistics of an irregular sea."""
    from .analysis import compare as cmp_mod
    from .analysis import sea

    bous, sph = _read_pair(out)
    if times is not None:
        _check_times(times, float(min(bous.time.values[-1], sph.time.values[-1])))
    irregular = _is_irregular(bous, sph, out)
    times = times or _default_times(bous, sph, irregular, out)
    cmp = _checked(lambda: cmp_mod.compare(bous, sph, times, match=matching.read(out)), out)
    sea_stats = (_checked(lambda: sea.sea_comparison(bous, sph, cmp), out) if irregular
                 else None)
    if sea_stats is not None:
        cmp = cmp.merge(sea_stats)
        cmp.attrs.update(sea_stats.attrs)
    path = pio.write_netcdf(cmp, out / "comparison.nc", single_snapshots=False)
    if sea_stats is None:
        say(cmp_mod.metrics_table(cmp))
    else:
        say(sea.sea_summary(cmp))
        say(sea.sea_table(sea_stats))
    say(f"comparison: wrote {path}")
    return bous, sph, cmp


def _default_times(bous: Any, sph: Any, irregular: bool, out: Path) -> Sequence[float]:
    """The compared snapshot times when none are asked for: the paper's for its regular
    wave; for an irregular sea, where those times mean nothing, its last peak period
    (pywrap.analysis.sea.snapshot_times, inside both runs)."""
    from .analysis import compare as cmp_mod
    from .analysis import sea

    if not irregular:
        return cmp_mod.PAPER_TIMES
    return _checked(lambda: sea.snapshot_times(bous, sph), out)


def _is_irregular(bous: Any, sph: Any, out: Path) -> bool:
    """Whether both models of a run folder ran an irregular sea (pywrap.analysis.sea)."""
    from .analysis import sea

    return _checked(lambda: sea.is_irregular(bous) and sea.is_irregular(sph), out)


def _figures(bous: Any, sph: Any, cmp: Any, out: Path) -> list[Path]:
    """The figures of a run-both folder: the comparison's and, for an irregular sea, the
    spectra and the statistics along the flume (pywrap.analysis.sea_plots)."""
    from .analysis import plots, sea_plots

    figs = list(_checked(lambda: plots.all_figures(bous, sph, cmp, out), out))
    return figs + _checked(lambda: sea_plots.sea_figures(cmp, out), out)


def _read_pair(out: Path) -> tuple[Any, Any]:
    """boussinesq.nc and sph.nc of a run-both folder, each checked to be that model's."""
    source, paddle = (pio.read_results(out / registry.get(m).results, m) for m in PAIR)
    return source, paddle


def _checked(work: Any, out: Path) -> Any:
    """work() on results that read but do not hold what it needs: CaseError, one line."""
    try:
        return work()
    except (KeyError, IndexError, ValueError, TypeError) as exc:
        if isinstance(exc, PywrapError):
            raise
        raise CaseError(f"{out}: the results cannot be compared ({type(exc).__name__} "
                        f"{' '.join(str(exc).split())[:120]}); are boussinesq.nc and sph.nc "
                        "of one run-both run?") from None


def _compare_and_plot(out: Path, times: Sequence[float] | None, log: RunLog | None) -> None:
    say = log.say if log is not None else print
    # the source's results on the paddle's clock (a run stopped before it rewrote them)
    _on_sph_clock(pio.read_results(out / registry.get(SOURCE).results, SOURCE), out)
    bous, sph, cmp = _compare(out, times, say)
    for fig in _figures(bous, sph, cmp, out):
        say(f"figure: {fig}")


def _check_comparison_targets(out: Path, what: str) -> None:
    """The files the comparison writes must be files (or new): refused before any run."""
    from .analysis.plots import FIGURES
    from .analysis.sea_plots import SEA_FIGURES

    pio.check_targets(out, ["comparison.nc", *FIGURES, *SEA_FIGURES, "run.log",
                            matching.MATCH_FILE, matching.SEA_FILE], what)


def _size_note(entry: registry.ModelEntry, nml: dict, force: bool, say: Say,
               checkpoint_every: float | None = None) -> limits.Size:
    """Say the run's size and time (pywrap.limits) before it starts; refuse one beyond the
    limits unless force; say when checkpoints would follow every output."""
    size = entry.size(nml)
    limits.check_size(size, force)
    say(size.text())
    per_output = size.seconds / max(size.outputs - 1, 1)
    if checkpoint_every and checkpoint_every < per_output:
        say(f"note: --checkpoint-every {checkpoint_every:g} s is shorter than the time between "
            f"two outputs (about {per_output:.2g} s): a checkpoint after every output, each "
            f"holding the whole record so far ({size.outputs:,} writes); a longer interval "
            "saves that time")
    return size


def _check_period(t_end: float, period: float | None) -> None:
    """run-both compares whole wave periods: refuse, before running, a shorter run."""
    if period is not None and t_end < period - 1e-9:
        raise CaseError(f"--t-end = {t_end:g} s is shorter than one wave period ({period:g} "
                        f"s), which the comparison needs: allowed --t-end >= {period:g} s")


def _match(sph_nml: dict, bous_nml: dict, bous_overrides: Sequence[str],
           no_match: bool) -> matching.Match | None:
    """The incident-wave match of run-both (or, with --no-match, the case's own source
    with the theory's target recorded beside it); None when there is no wave to match."""
    if not matching.applicable(sph_nml, bous_nml):
        return None
    if no_match:
        return matching.unmatched(sph_nml, bous_nml)
    own = [o for o in bous_overrides
           if o.split("=", 1)[0].strip().lower() in ("wavemaker.height", "wavemaker.amplitude")]
    if own:
        raise CaseError(f"boussinesq {own[0].split('=', 1)[0].strip()} is set by the matched "
                        "incident wave; pass --no-match to set it yourself")
    return matching.match(sph_nml, bous_nml)


def _match_line(m: matching.Match) -> str:
    if m.method == "none":
        return (f"incident wave not matched (--no-match): the SPH {m.paddle_kind} makes "
                f"H = {m.target_height * 1e3:.2f} mm by linear theory; the Boussinesq source "
                f"keeps H = {m.source_height * 1e3:.2f} mm")
    return (f"matched incident wave at x = {m.x_ref:g} m ({m.method}): SPH {m.paddle_kind}, "
            f"stroke {m.paddle_stroke * 1e3:.2f} mm, H/S = {m.paddle_height_over_stroke:.4f}: "
            f"H = {m.target_height * 1e3:.2f} mm, phase {m.target_phase:.3f} rad; Boussinesq "
            f"source H = {m.source_height * 1e3:.2f} mm, started {m.clock_lead:.3f} s earlier")


def _sph_early_window(sph_nml: dict) -> tuple[float, float]:
    from .analysis.compare import sph_early_window

    return sph_early_window(sph_nml)


def _bous_from_record(case: cases.Case, overrides: Sequence[str], t_end: float, out: Path,
                      folder: RunFolder, say) -> Any:
    """--match record: fit the SPH wave at x_ref over its early record, aim the source at
    it, run the Boussinesq half on the SPH clock."""
    from .analysis.compare import sph_early_record

    m = matching.read(out)
    if m is None:
        raise CaseError(f"{out / matching.MATCH_FILE} is missing: the matched incident wave "
                        "cannot be calibrated")
    t0, t1, height, phase = sph_early_record(pio.read_netcdf(out / registry.get(PADDLE).results),
                                             m.x_ref)
    source = _require(SOURCE)
    _, nml = source.MODEL_SPEC.load(case, list(overrides))
    m = matching.retarget(m, "record", height, phase, matching.time_step(nml))
    matching.write(m, out)
    say(f"SPH early record at x = {m.x_ref:g} m over {t0:g}-{t1:g} s: " + _match_line(m))
    ds = source.run(case, [*overrides, *matching.overrides(m)], t_end=t_end + m.clock_lead,
                    out_dir=out, progress=_progress(SOURCE), overwrite=True, run_folder=folder)
    return _on_sph_clock(ds, out)


def _on_sph_clock(ds: Any, out: Path) -> Any:
    """A run-both Boussinesq result on the SPH clock (times minus the matched clock lead),
    rewritten in place so that every reader of the folder sees the common time."""
    m = matching.read(out)
    if m is None or float(ds.attrs.get(matching.CLOCK_ATTR, 0.0)) == m.clock_lead:
        return ds
    ds = matching.shift_clock(ds, m.clock_lead)
    pio.write_netcdf(ds, out / registry.get(SOURCE).results)
    return ds


@dataclass(frozen=True)
class RunBothPlan:
    """What run-both runs, once plan_run_both has checked it."""

    out: Path
    case: cases.Case
    sph: Any  # the paddle model's module, None when the case or this install has none
    bous: Any  # the source model's module
    sph_overrides: dict[str, dict[str, Any]]
    bous_overrides: list[str]  # with the matched source's
    base_overrides: list[str]  # without them (--match record sets the source afterwards)
    nml: dict[str, dict[str, Any]] | None  # the SPH namelist
    bous_nml: dict[str, dict[str, Any]]
    t_end: float | None  # the SPH run's
    sph_t_end_option: float | None  # --t-end as given (the SPH run's when given)
    bous_t_end: float | None
    match: matching.Match | None
    record: bool  # --match record
    times: list[float] | None  # the comparison times (None: the paper's)
    sea: matching.SeaMatch | None = None  # an irregular sea: both models' components at x_ref


def plan_run_both(case: str | os.PathLike[str] | cases.Case = "plane_beach",
                  overrides: Overrides = (), t_end: float | None = None,
                  times: Sequence[float] | None = None, match: str = "theory",
                  no_match: bool = False, out: str | os.PathLike[str] | None = None,
                  force: bool = False, say: Say = print,
                  checkpoint_every: float | None = None) -> RunBothPlan:
    """Everything run-both checks before it runs: both namelists loaded and validated
    (overrides as model.group.key=value; t_end one setting with their t_end keys), the
    comparison times, the sizes and the matched source (match: matching.METHODS, or
    no_match for the case's own source); CaseError naming the parameter. The sweep
    validates its run-both members through this function."""
    folder = pio.check_name(out if out is not None else default_out(case))
    if match not in matching.METHODS:
        raise CaseError(f"--match {match!r} is not allowed; expected one of "
                        + ", ".join(matching.METHODS))
    per_model = cases.split_overrides(overrides, PAIR)
    sph_overrides = cases.parse_overrides(per_model[PADDLE], PADDLE)
    sph = _model(PADDLE)
    bous = _require(SOURCE)
    c = cases.find_case(case)
    for m in PAIR:
        if not c.has_model(m):
            other = registry.get(SOURCE if m == PADDLE else PADDLE).command
            raise CaseError(f"case {c.name!r} has no {m} namelist "
                            f"({c.namelist_path(m)}): run-both runs and compares both "
                            "models; allowed a case with "
                            f"{' and '.join(f'{n}.nml' for n in PAIR)} ({other} runs the "
                            "other model alone)")
    for m in PAIR:
        if m == SOURCE or sph is not None:
            _one_t_end(m, per_model[m], t_end)
    bous_overrides = list(per_model[SOURCE])
    nml = None
    sph_t_end = t_end
    if sph is not None:
        # refuse a bad SPH half (namelist, times) before running either model
        _, nml = sph.MODEL_SPEC.load(c, sph_overrides, t_end)
        sph_t_end = float(nml["output"]["t_end"])
        _check_times(times, sph_t_end)
        # snapshots of both models at the same times, unless told otherwise
        if not any(o.split("=", 1)[0].strip().lower() in ("output.dt_snapshot", "output.dt_out")
                   for o in bous_overrides):
            bous_overrides.append(f"output.dt_snapshot={nml['output']['dt_out']!r}")
    # and the Boussinesq half, all before the folder is made
    _, bous_nml = bous.MODEL_SPEC.load(c, bous_overrides, t_end)
    _check_comparison_targets(folder, "run-both")
    matched = None if nml is None else _match(nml, bous_nml, bous_overrides, no_match)
    base_overrides = list(bous_overrides)
    bous_t_end = t_end
    if matched is not None:
        bous_overrides += matching.overrides(matched)
        bous_t_end = sph_t_end + matched.clock_lead
        _, bous_nml = bous.MODEL_SPEC.load(c, bous_overrides, bous_t_end)
    record = matched is not None and matched.method != "none" and match == "record"
    sea = None
    if nml is not None and not no_match and matching.sea_applicable(nml, bous_nml):
        sea = matching.match_sea(nml, bous_nml)  # the same sea at x_ref, or CaseError
    if nml is not None:
        t_both = min(sph_t_end, bous_nml["time"]["t_end"])
        period = (bous_nml["wavemaker"]["period"] if bous_nml["wavemaker"]["kind"] == "source"
                  else nml["wavemaker"]["period"] if nml["wavemaker"]["kind"] != "none"
                  else None)
        _check_period(t_both, period)
    _size_note(registry.get(SOURCE), bous_nml, force, say, checkpoint_every)
    if nml is not None:
        _size_note(registry.get(PADDLE), nml, force, say, checkpoint_every)
    if record:
        t_need = _sph_early_window(nml)[0] + float(nml["wavemaker"]["period"])
        if sph_t_end < t_need - 1e-9:
            raise CaseError(f"--match record calibrates on the SPH record before the beach's "
                            f"reflection returns: allowed --t-end >= {t_need:.3g} s "
                            "(or --match theory)")
    return RunBothPlan(out=folder, case=c, sph=sph, bous=bous, sph_overrides=sph_overrides,
                       bous_overrides=bous_overrides, base_overrides=base_overrides, nml=nml,
                       bous_nml=bous_nml, t_end=sph_t_end, sph_t_end_option=t_end,
                       bous_t_end=bous_t_end, match=matched, record=record,
                       times=None if times is None else list(times), sea=sea)


def run_both(case: str | os.PathLike[str] | cases.Case = "plane_beach",
             overrides: Overrides = (), t_end: float | None = None,
             times: Sequence[float] | None = None, match: str = "theory",
             no_match: bool = False, out: str | os.PathLike[str] | None = None,
             overwrite: bool = False, checkpoint_every: float = DEFAULT_CHECKPOINT_EVERY,
             force: bool = False) -> int:
    """run-both: plan_run_both's checks, then both models in turn into one folder, the
    comparison (comparison.nc) and the figures; 0 when all is done."""
    p = plan_run_both(case, overrides, t_end, times, match, no_match, out, force,
                      checkpoint_every=checkpoint_every)
    out, c, sph, nml, matched, record = p.out, p.case, p.sph, p.nml, p.match, p.record
    models = [SOURCE] + ([PADDLE] if sph is not None else [])
    if record:
        models = [PADDLE, SOURCE]  # the source is set from the paddle model's record
    check_free(out)  # a live run's folder: say whose it is
    for m in models:
        pio.prepare_output(out, m, overwrite)
    with hold(out):  # another run of this folder is refused from here on
        for m in models:
            pio.prepare_output(out, m, overwrite)  # again, now that the folder is ours
        log = RunLog(out / "run.log")
        job = JobProgress("run-both", models, enabled=sys.stdout.isatty())
        log.job = job
        try:
            start_fresh(out, models, log.say)  # an earlier run's state is moved aside
            folder = RunFolder.create(out, "run-both", c.name, models, checkpoint_every,
                                      p.times)
            if nml is not None:
                # so that resume can start the SPH half from it
                cases.write_namelist(nml, out / f"{PADDLE}.nml")
            if p.sea is not None:
                log.say(p.sea.text() + f" (components: {matching.write_sea(p.sea, out)})")
            if matched is not None:
                matching.write(matched, out)
                log.say(_match_line(matched))
                if record:  # the theory's namelist, for a resume that starts the Boussinesq half
                    cases.write_namelist(p.bous_nml, out / f"{SOURCE}.nml")
                    log.say("--match record: the SPH model runs first; the Boussinesq source "
                            "is then set from its early record")

            def bous_step() -> Any:
                if record:
                    return _bous_from_record(c, p.base_overrides, p.t_end, out, folder,
                                             log.say)
                return _on_sph_clock(p.bous.run(
                    c, p.bous_overrides, t_end=p.bous_t_end, out_dir=out,
                    progress=job.callback(SOURCE), overwrite=True, run_folder=folder),
                    out)

            steps = {
                SOURCE: bous_step,
                PADDLE: lambda: sph.run(c, p.sph_overrides, p.sph_t_end_option, out,
                                        job.callback(PADDLE), run_folder=folder),
            }
            steps = {m: steps[m] for m in models}
            if sph is None:
                log.say(registry.get(PADDLE).missing + "; only the Boussinesq half will be "
                        "run")
            return _run_both_models(out, folder, log, steps, p.times, job)
        finally:
            log.close()


def _run_both_models(out: Path, folder: RunFolder, log: RunLog,
                     steps: dict[str, Any], times: Sequence[float] | None,
                     job: JobProgress | None = None) -> int:
    """Run (or resume) the models of a run-both folder in turn, then compare them."""
    start = time.perf_counter()
    with stop_on_signals() as stop:
        for model, step in steps.items():
            if step is None:
                continue
            t0 = time.perf_counter()
            try:
                ds = step()
            except ImportError as exc:  # pywrap.sph is there but its Fortran extension is not
                folder.set_state("failed", f"{model}: the model cannot run here: {exc}")
                raise SolverError(folder.status["message"]) from exc
            except DiskFullError as exc:
                raise _disk_full(exc, out, folder, model) from None
            finally:
                if job is not None:
                    job.clear()
            log.say(registry.get(model).done(ds, out, time.perf_counter() - t0))
        if stop.signum is not None:  # asked to stop while the last model finished
            folder.set_state("interrupted", "both models finished; the comparison is left "
                             "to: python -m pywrap resume " + str(out))
            raise RunInterruptedError(folder.status["message"], stop.signum)
    if PADDLE not in folder.status["models"]:
        folder.set_state("finished")
        return 0
    try:
        if job is not None:
            job.phase("comparison and figures ...")
        _compare_and_plot(out, times, log)
    except KeyboardInterrupt:
        folder.set_state("interrupted", "interrupted during the comparison (both models "
                         "finished); python -m pywrap resume " + str(out) + " redoes it")
        raise RunInterruptedError(folder.status["message"], signal.SIGINT) from None
    except DiskFullError as exc:
        text = (f"comparison: {exc} (both models finished; free some space, then python -m "
                f"pywrap resume {out} redoes it)")
        folder.set_state("failed", text)
        raise DiskFullError(exc.errno, text) from None
    except PywrapError as exc:
        folder.set_state("failed", f"comparison: {exc} (both models finished)")
        raise
    folder.set_state("finished")
    log.say(f"run-both: {time.perf_counter() - start:.1f} s in all; results in {out}")
    return 0


def _disk_full(exc: DiskFullError, out: Path, folder: RunFolder, model: str
               ) -> DiskFullError:
    """A full disk during run-both (or its resume): the run's state is 'failed' and the
    line says what is kept and how to go on once there is space."""
    text = " ".join(str(exc).split())
    kept = [m for m in folder.status["models"] if folder.model(m).get("state") == "finished"]
    if kept and "resume" not in text:
        text += (f"; kept: the finished {' and '.join(kept)} run (results and checkpoint in "
                 f"{out})")
    if "resume" not in text:
        text += f"; free some space, then python -m pywrap resume {out}"
    try:
        folder.set_state("failed", text)
    except OSError:
        text += " (status.json could not be updated)"
    return DiskFullError(exc.errno, text)


def resume(out: str | os.PathLike[str], t_end: float | None = None,
           checkpoint_every: float | None = None) -> int:
    """resume DIR: continue an interrupted, failed or finished run from its newest usable
    checkpoint (to t_end; default the run's own), then, for run-both, the comparison.
    Everything it refuses (the folder, the checkpoints, the disk) is checked before the
    folder is touched. 0 when all is done."""
    out = Path(out)
    _resume(out, t_end, checkpoint_every, check_only=True)  # refused before any change
    with hold(out):  # refused while another process runs the folder
        return _resume(out, t_end, checkpoint_every)


def _resume(out: Path, t_end: float | None, checkpoint_every: float | None,
            check_only: bool = False) -> int:
    folder = RunFolder.open(out)
    st = folder.status
    models = list(st["models"])
    if st["state"] == "running" and process_state(st) == "alive":
        raise CaseError(f"{out} is in use by another run (process {st['pid']}, "
                        f"{st['command']} running); wait for it to end, or stop it (Ctrl-C, "
                        "kill -TERM), then try again")

    def done(model: str) -> bool:
        p = folder.model(model)
        return p.get("state") == "finished" and (t_end is None or t_end <= p["t_end"] + 1e-9)

    if all(done(m) for m in models) and st["state"] == "finished":
        t_ends = ", ".join(f"{m} t_end = {folder.model(m)['t_end']:g} s" for m in models)
        raise CaseError(f"{out}: the run has finished ({t_ends}); give a later --t-end to "
                        "continue it")
    if t_end is not None and not t_end > 0:
        raise CaseError(f"--t-end = {t_end:g} s is outside the allowed range (0, inf) s")
    if checkpoint_every is not None:
        st["checkpoint_every"] = checkpoint_every
    modules = {m: _require(m) for m in models}
    if check_only:
        for m in models:  # a model to resume needs a checkpoint it can use, checked whole
            if folder.model(m).get("state") != "pending" and not done(m):  # before the claim
                runtime_model.check_resume(modules[m].MODEL_SPEC, out, t_end)
    pio.check_writable(out)  # a full disk: refused before anything is written
    if st["command"] == "run-both":
        _check_comparison_targets(out, "resume")
    if check_only:
        return 0
    folder.claim()
    log = RunLog(out / "run.log") if st["command"] == "run-both" else None
    say = log.say if log is not None else print
    job = JobProgress(st["command"], [m for m in models if not done(m)],
                      enabled=sys.stdout.isatty())
    if log is not None:
        log.job = job


    def step(model: str) -> Any:
        mod = modules[model]
        progress = job.callback(model)
        if folder.model(model).get("state") == "pending":  # run-both: not started yet
            say(f"{model}: starting from {out / (model + '.nml')}")
            return mod.run(cases.Case(st["case"], out), None, t_end, out, progress,
                           overwrite=True, run_folder=folder)
        return mod.resume(out, t_end, progress, run_folder=folder, say=say)

    def step_on_clock(model: str) -> Any:
        m = matching.read(out)
        if (model == SOURCE and folder.model(model).get("state") == "pending"
                and m is not None and m.method == "record"):
            sph_t_end = float(folder.model(PADDLE).get("t_end", t_end or 0.0))
            return _bous_from_record(cases.Case(st["case"], out), [], sph_t_end, out, folder,
                                     say)
        ds = step(model)
        return _on_sph_clock(ds, out) if model == SOURCE else ds

    try:
        if st["command"] == "run-both":
            steps = {m: (None if done(m) else (lambda m=m: step_on_clock(m))) for m in models}
            return _run_both_models(out, folder, log, steps, st.get("times"), job)
        with stop_on_signals():
            for m in models:
                if not done(m):
                    ds = step(m)
                    job.clear()
                    say(registry.get(m).done(ds, out, None))
        folder.set_state("finished")
        return 0
    finally:
        if log is not None:
            log.close()


def status(out: str | os.PathLike[str]) -> str:
    """status DIR: what the run folder's status file says, as printed."""
    return describe(out, RunFolder.open(out).status)


def stats(out: str | os.PathLike[str], models: Sequence[str] | None = None,
          t_start: float | None = None, t_end: float | None = None) -> str:
    """stats DIR: the wave statistics at every gauge of the runs in a folder (each model's
    results file there, or those named), as printed."""
    from .analysis import sea

    folder = Path(out)
    names = [m for m in (models or registry.names())
             if (folder / registry.get(m).results).is_file()]
    if not names:
        raise CaseError(f"{folder} holds no results ("
                        + ", ".join(registry.get(m).results for m in registry.names()) + ")")
    runs = {m: pio.read_results(folder / registry.get(m).results, m) for m in names}
    table = _checked(lambda: sea.run_statistics(runs, t_start, t_end), folder)
    return sea.sea_table(table, window="own")


def _run_folder(path: str | os.PathLike[str]) -> Path:
    out = Path(path)
    missing = [f for f in (registry.get(m).results for m in PAIR) if not (out / f).is_file()]
    if missing:
        raise CaseError(f"{out} is not a run-both folder: {', '.join(missing)} missing")
    return out


def compare(out: str | os.PathLike[str], times: Sequence[float] | None = None,
            say: Say = print) -> xr.Dataset:
    """compare DIR: redo comparison.nc of a run-both folder (at times; default the
    paper's) and say its metric table."""
    folder = _run_folder(out)
    _read_pair(folder)  # damaged results refused before the folder is touched
    _check_comparison_targets(folder, "compare")
    with hold(folder):  # not while a run writes the folder
        return _compare(folder, times, say)[2]


def plot(out: str | os.PathLike[str], say: Say = print) -> list[Path]:
    """plot DIR: redraw the figures of a run-both folder (from its comparison.nc, or a
    comparison made for them); their paths."""
    folder = _run_folder(out)
    bous, sph = _read_pair(folder)  # damaged results refused before the folder is touched
    _check_comparison_targets(folder, "plot")
    if (folder / "comparison.nc").is_file():
        cmp = pio.read_netcdf(folder / "comparison.nc")
    else:
        from .analysis import compare as cmp_mod
        times = _default_times(bous, sph, _is_irregular(bous, sph, folder), folder)
        cmp = _checked(lambda: cmp_mod.compare(bous, sph, times, match=matching.read(folder)),
                       folder)
    with hold(folder):  # not while a run writes the folder
        figures = _figures(bous, sph, cmp, folder)
    for fig in figures:
        say(f"figure: {fig}")
    return figures


def export_vtk(out: str | os.PathLike[str], vtk_out: str | os.PathLike[str] | None = None,
               model: str = "both", say: Say = print) -> list[Path]:
    """export-vtk DIR: ParaView files of a run folder's results (model: a registered model
    or both) into vtk_out (default DIR/vtk); the .pvd files written."""
    from .analysis import vtk

    models = EXPORT_MODELS if model == "both" else (model,)
    if not set(models) <= set(EXPORT_MODELS):
        raise CaseError(f"export-vtk --model {model!r} is not allowed; expected one of "
                        + ", ".join((*EXPORT_MODELS, "both")))
    bars = FrameBars("export-vtk")
    try:
        written = vtk.export(out, vtk_out, models, bars.update)
    finally:
        bars.close()
    for pvd in written:
        say(f"export-vtk: wrote {pvd} (open it in ParaView)")
    return written


def import_run(code: str, run_dir: str | os.PathLike[str],
               out: str | os.PathLike[str] | None = None, overwrite: bool = False,
               x0: float = 0.0, overrides: Overrides = (), say: Say = print) -> Path:
    """import CODE DIR: an original code's run as pywrap's results file (pywrap.importers)
    in out (default DIR); x0: funwave, pywrap's x of FUNWAVE-TVD's first grid point;
    overrides: importers.SET_CODE, namelist entries the original input has no line for."""
    from . import importers

    if overrides and code != importers.SET_CODE:
        raise CaseError(f"import {code}: --set is for sphysics (namelist entries SPHysics' "
                        "input has no line for)")
    options = ({"x0": x0} if code == "funwave" else
               {"overrides": list(overrides)} if code == importers.SET_CODE else {})
    path = importers.import_run(code, run_dir, out, overwrite=overwrite, **options)
    say(f"import {code}: wrote {path}")
    return path


def animate(out: str | os.PathLike[str], model: str = "both",
            file: str | os.PathLike[str] | None = None, fmt: str | None = None,
            fps: float = 10.0, every: int = 1, t_start: float | None = None,
            t_end: float | None = None, say: Say = print) -> Path:
    """animate DIR: MP4 (ffmpeg) or GIF of paper Fig. 8 over time; its path."""
    from .analysis import animate as anim

    path = anim.animate(out, model, file, fps=fps, every=every, t_start=t_start,
                        t_end=t_end, fmt=fmt)
    say(f"animate: wrote {path}")
    return path
