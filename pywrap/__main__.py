"""Command line: ``python -m pywrap {cases,run-boussinesq,run-sph,run-both,resume,status,
compare,plot,export-vtk,animate} ...``."""

from __future__ import annotations

import argparse
import contextlib
import errno
import importlib
import signal
import sys
import time
from collections.abc import Sequence
from datetime import datetime
from pathlib import Path
from typing import Any

from . import __version__, boussinesq, cases, checkpoint, limits, matching
from . import io as pio
from .errors import CaseError, PywrapError, RunInterruptedError, SolverError
from .progress import JobProgress, Progress
from .runfolder import RunFolder, describe, hold, process_state, start_fresh
from .session import stop_on_signals

DEFAULT_CASE = "plane_beach"
DEFAULT_CHECKPOINT_EVERY = 60.0  # s of wall time
T_END_MAX = 1.0e6  # s: the longest --t-end (the schemas' bound of t_end)


class ProgressLine:
    """The boussinesq.run progress callback drawing pywrap.progress.Progress (stderr)."""

    def __init__(self, label: str, enabled: bool | None = None) -> None:
        self.label = label
        self.enabled = enabled
        self.bar: Progress | None = None

    def __call__(self, t: float, t_end: float, nstep: int) -> None:
        if self.bar is None:
            self.bar = Progress(t_end, self.label, self.enabled)
        done = t >= t_end * (1 - 1e-6)  # t is a sum of steps
        self.bar.update(t, nstep, force=done)
        if done:
            self.bar.close()


def _progress(label: str) -> ProgressLine | None:
    """A progress line when stdout is a terminal, else None (no progress at all)."""
    return ProgressLine(label) if sys.stdout.isatty() else None


def _seconds(text: str) -> float:
    """argparse type of --checkpoint-every: a number of seconds >= 0."""
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value >= 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"{text.strip()[:40]!r} is outside the allowed "
                                         "range [0, inf) s (0: no checkpoints)")
    return value


def _t_end(text: str) -> float:
    """argparse type of --t-end: a finite number of seconds in (0, T_END_MAX]."""
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not 0 < value <= T_END_MAX:
        raise argparse.ArgumentTypeError(f"{text.strip()[:40]!r} is outside the allowed range "
                                         f"(0, {T_END_MAX:g}] s")
    return value


def _time(text: str) -> float:
    """argparse type of --times: a finite time in s, >= 0."""
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not 0 <= value <= T_END_MAX:
        raise argparse.ArgumentTypeError(f"{text.strip()[:40]!r} is outside the allowed range "
                                         f"[0, {T_END_MAX:g}] s")
    return value


class Parser(argparse.ArgumentParser):
    """argparse with its errors on one line (usage is what --help prints)."""

    def error(self, message: str) -> Any:  # type: ignore[override]
        text = " ".join(message.split())
        self.exit(2, f"error: {text} (see: {self.prog} --help)\n")


def _join_negative_values(argv: Sequence[str]) -> list[str]:
    """'-inf', '-1e3', '-nan' as values: argparse takes them for options (and then says
    "expected one argument" instead of naming the allowed range); a leading blank makes
    them values, which float() still reads."""
    out = []
    for arg in argv:
        if arg.startswith("-") and not arg.startswith("--"):
            try:
                float(arg)
            except ValueError:
                pass
            else:
                arg = " " + arg
        out.append(arg)
    return out


def _default_out(case: str) -> Path:
    name = Path(case).name or "case"
    return Path("runs") / f"{name}-{datetime.now():%Y%m%d-%H%M%S}"


def cmd_cases(args: argparse.Namespace) -> int:
    found = cases.list_cases()
    width = max((len(c.name) for c in found), default=0)
    for c in found:
        models = ", ".join(m for m in ("boussinesq", "sph") if c.has_model(m))
        variants = "".join(f", {c.name}@{v}" for v in c.variants)  # cases.py: <case>@<variant>
        print(f"{c.name:<{width}}  {c.description}  [{models}{variants}]")
    return 0


def _bous_done(ds: Any, out: Path) -> str:
    return (f"boussinesq: {ds.attrs['steps']} steps in {ds.attrs['wall_time_s']:.2f} s; "
            f"wrote {out / 'boussinesq.nc'}")


def cmd_run_boussinesq(args: argparse.Namespace) -> int:
    out = Path(args.out) if args.out else _default_out(args.case)
    pio.check_name(out)
    _, nml = boussinesq.load_case(args.case, args.set, args.t_end)  # refused before running
    limits.check_size(limits.size_boussinesq(nml), args.force)
    ds = boussinesq.run(args.case, args.set, t_end=args.t_end, out_dir=out,
                        progress=_progress("boussinesq"), overwrite=args.overwrite,
                        checkpoint_every=args.checkpoint_every)
    print(_bous_done(ds, out))
    return 0


def _sph_module() -> Any:
    """pywrap.sph when it can run a case (has a callable run), else None."""
    try:
        sph = importlib.import_module("pywrap.sph")
    except ImportError:
        return None
    return sph if callable(getattr(sph, "run", None)) else None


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
    """Read a run folder, write comparison.nc and print the metric table."""
    from . import compare as cmp_mod

    bous, sph = _read_pair(out)
    if times is not None:
        _check_times(times, float(min(bous.time.values[-1], sph.time.values[-1])))
    cmp = _checked(lambda: cmp_mod.compare(bous, sph, times or cmp_mod.PAPER_TIMES,
                                           match=matching.read(out)), out)
    path = pio.write_netcdf(cmp, out / "comparison.nc", single_snapshots=False)
    say(cmp_mod.metrics_table(cmp))
    say(f"comparison: wrote {path}")
    return bous, sph, cmp


def _read_pair(out: Path) -> tuple[Any, Any]:
    """boussinesq.nc and sph.nc of a run-both folder, each checked to be that model's."""
    return (pio.read_results(out / "boussinesq.nc", "boussinesq"),
            pio.read_results(out / "sph.nc", "sph"))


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
    from . import plots

    say = log.say if log is not None else print
    bous, sph, cmp = _compare(out, times, say)
    for fig in _checked(lambda: plots.all_figures(bous, sph, cmp, out), out):
        say(f"figure: {fig}")


def cmd_run_sph(args: argparse.Namespace) -> int:
    sph = _sph_module()
    if sph is None:
        raise SolverError("sph: the SPH model is not available (pywrap.sph.run is missing)")
    out = Path(args.out) if args.out else _default_out(args.case)
    pio.check_name(out)
    overrides = cases.parse_overrides(args.set, "sph")
    case = cases.find_case(args.case)
    # the case's sph.nml, or sph.<variant>.nml of <case>@<variant> (cases.Case.namelist_path)
    nml = sph.load_namelist(case.namelist_path("sph"), overrides)  # bad input refused first
    if args.t_end is not None:
        nml["output"]["t_end"] = args.t_end
    _size_note(limits.size_sph(nml), args.force)
    pio.prepare_output(out, "sph", args.overwrite)
    with hold(out):  # another run of this folder is refused from here on
        pio.prepare_output(out, "sph", args.overwrite)  # again, now that the folder is ours
        sph.run(case.namelist_path("sph"), overrides, args.t_end, out, None,
                checkpoint_every=args.checkpoint_every)
    print(f"sph: wrote {out / 'sph.nc'}")
    return 0


def _size_note(size: limits.Size, force: bool) -> None:
    """Refuse a run too large (unless --force); say how large a large one is."""
    limits.check_size(size, force)
    if size.count > 100_000 or size.memory > 2**30:
        print(size.text(), flush=True)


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
    from .compare import sph_early_window

    return sph_early_window(sph_nml)


def _bous_from_record(case: cases.Case, overrides: Sequence[str], t_end: float, out: Path,
                      folder: RunFolder, say) -> Any:
    """--match record: fit the SPH wave at x_ref over its early record, aim the source at
    it, run the Boussinesq half on the SPH clock."""
    from .compare import sph_early_record

    m = matching.read(out)
    if m is None:
        raise CaseError(f"{out / matching.MATCH_FILE} is missing: the matched incident wave "
                        "cannot be calibrated")
    t0, t1, height, phase = sph_early_record(pio.read_netcdf(out / "sph.nc"), m.x_ref)
    _, nml = boussinesq.load_case(case, list(overrides))
    m = matching.retarget(m, "record", height, phase, matching.time_step(nml))
    matching.write(m, out)
    say(f"SPH early record at x = {m.x_ref:g} m over {t0:g}-{t1:g} s: " + _match_line(m))
    ds = boussinesq.run(case, [*overrides, *matching.overrides(m)], t_end=t_end + m.clock_lead,
                        out_dir=out, progress=_progress("boussinesq"), overwrite=True,
                        run_folder=folder)
    return _on_sph_clock(ds, out)


def _on_sph_clock(ds: Any, out: Path) -> Any:
    """A run-both Boussinesq result on the SPH clock (times minus the matched clock lead),
    rewritten in place so that every reader of the folder sees the common time."""
    m = matching.read(out)
    if m is None or float(ds.attrs.get(matching.CLOCK_ATTR, 0.0)) == m.clock_lead:
        return ds
    ds = matching.shift_clock(ds, m.clock_lead)
    pio.write_netcdf(ds, out / "boussinesq.nc")
    return ds


def cmd_run_both(args: argparse.Namespace) -> int:
    out = Path(args.out) if args.out else _default_out(args.case)
    pio.check_name(out)
    per_model = cases.split_overrides(args.set, ("boussinesq", "sph"))
    sph_overrides = cases.parse_overrides(per_model["sph"], "sph")
    sph = _sph_module()
    case = cases.find_case(args.case)
    if sph is not None and not case.has_model("sph"):
        print(f"note: case {case.name!r} has no sph.nml; running the Boussinesq model only")
        sph = None
    bous_overrides = list(per_model["boussinesq"])
    nml = None
    t_end = args.t_end
    if sph is not None:
        # refuse a bad SPH half (namelist, times) before running either model
        nml = sph.load_namelist(case.namelist_path("sph"), sph_overrides)
        t_end = float(args.t_end if args.t_end is not None else nml["output"]["t_end"])
        if args.t_end is not None:
            nml["output"]["t_end"] = t_end
        _check_times(args.times, t_end)
        # snapshots of both models at the same times, unless told otherwise
        if not any(o.split("=", 1)[0].strip().lower() == "output.dt_snapshot"
                   for o in bous_overrides):
            bous_overrides.append(f"output.dt_snapshot={nml['output']['dt_out']!r}")
    # and the Boussinesq half, all before the folder is made
    _, bous_nml = boussinesq.load_case(case, bous_overrides, args.t_end)
    limits.check_size(limits.size_boussinesq(bous_nml), args.force)
    match = None if nml is None else _match(nml, bous_nml, bous_overrides, args.no_match)
    base_overrides = list(bous_overrides)
    bous_t_end = args.t_end
    if match is not None:
        bous_overrides += matching.overrides(match)
        bous_t_end = t_end + match.clock_lead
        _, bous_nml = boussinesq.load_case(case, bous_overrides, bous_t_end)
    record = match is not None and match.method != "none" and args.match == "record"
    if nml is not None:
        t_both = min(t_end, bous_nml["time"]["t_end"])
        period = (bous_nml["wavemaker"]["period"] if bous_nml["wavemaker"]["kind"] == "source"
                  else nml["wavemaker"]["period"] if nml["wavemaker"]["kind"] != "none"
                  else None)
        _check_period(t_both, period)
        _size_note(limits.size_sph(nml), args.force)
    if record:
        t_need = _sph_early_window(nml)[0] + float(nml["wavemaker"]["period"])
        if t_end < t_need - 1e-9:
            raise CaseError(f"--match record calibrates on the SPH record before the beach's "
                            f"reflection returns: allowed --t-end >= {t_need:.3g} s "
                            "(or --match theory)")
    models = ["boussinesq"] + (["sph"] if sph is not None else [])
    if record:
        models = ["sph", "boussinesq"]  # the Boussinesq source is set from the SPH record
    for m in models:
        pio.prepare_output(out, m, args.overwrite)
    with hold(out):  # another run of this folder is refused from here on
        for m in models:
            pio.prepare_output(out, m, args.overwrite)  # again, now that the folder is ours
        log = RunLog(out / "run.log")
        job = JobProgress("run-both", models, enabled=sys.stdout.isatty())
        log.job = job
        try:
            start_fresh(out, models, log.say)  # an earlier run's state is moved aside
            folder = RunFolder.create(out, "run-both", case.name, models,
                                      args.checkpoint_every, args.times)
            if nml is not None:
                sph.write_namelist(nml, out)  # so that resume can start the SPH half from it
            if match is not None:
                matching.write(match, out)
                log.say(_match_line(match))
                if record:  # the theory's namelist, for a resume that starts the Boussinesq half
                    cases.write_namelist(bous_nml, out / "boussinesq.nml")
                    log.say("--match record: the SPH model runs first; the Boussinesq source "
                            "is then set from its early record")

            def bous_step() -> Any:
                if record:
                    return _bous_from_record(case, base_overrides, t_end, out, folder, log.say)
                return _on_sph_clock(boussinesq.run(
                    case, bous_overrides, t_end=bous_t_end, out_dir=out,
                    progress=job.callback("boussinesq"), overwrite=True, run_folder=folder),
                    out)

            steps = {
                "boussinesq": bous_step,
                "sph": lambda: sph.run(case.namelist_path("sph"), sph_overrides, args.t_end,
                                       out, job.callback("sph"), run_folder=folder),
            }
            steps = {m: steps[m] for m in models}
            if sph is None:
                log.say("sph: the SPH model is not available (pywrap.sph.run is missing); "
                        "only the Boussinesq half will be run")
            return _run_both_models(out, folder, log, steps, args.times, job)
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
            finally:
                if job is not None:
                    job.clear()
            if model == "boussinesq":
                log.say(_bous_done(ds, out))
            else:
                log.say(f"sph: {time.perf_counter() - t0:.1f} s; wrote {out / 'sph.nc'}")
        if stop.signum is not None:  # asked to stop while the last model finished
            folder.set_state("interrupted", "both models finished; the comparison is left "
                             "to: python -m pywrap resume " + str(out))
            raise RunInterruptedError(folder.status["message"], stop.signum)
    if "sph" not in folder.status["models"]:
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
    except PywrapError as exc:
        folder.set_state("failed", f"comparison: {exc} (both models finished)")
        raise
    folder.set_state("finished")
    log.say(f"run-both: {time.perf_counter() - start:.1f} s in all; results in {out}")
    return 0


def cmd_resume(args: argparse.Namespace) -> int:
    out = Path(args.dir)
    _resume(args, out, check_only=True)  # what is refused, before the folder is touched
    with hold(out):  # refused while another process runs the folder
        return _resume(args, out)


def _resume(args: argparse.Namespace, out: Path, check_only: bool = False) -> int:
    folder = RunFolder.open(out)
    st = folder.status
    models = list(st["models"])
    if st["state"] == "running" and process_state(st) == "alive":
        raise CaseError(f"{out} is in use by another run (process {st['pid']}, "
                        f"{st['command']} running); wait for it to end, or stop it (Ctrl-C, "
                        "kill -TERM), then try again")
    t_end = args.t_end

    def done(model: str) -> bool:
        p = folder.model(model)
        return p.get("state") == "finished" and (t_end is None or t_end <= p["t_end"] + 1e-9)

    if all(done(m) for m in models) and st["state"] == "finished":
        t_ends = ", ".join(f"{m} t_end = {folder.model(m)['t_end']:g} s" for m in models)
        raise CaseError(f"{out}: the run has finished ({t_ends}); give a later --t-end to "
                        "continue it")
    if t_end is not None and not t_end > 0:
        raise CaseError(f"--t-end = {t_end:g} s is outside the allowed range (0, inf) s")
    if args.checkpoint_every is not None:
        st["checkpoint_every"] = args.checkpoint_every
    sph = _sph_module() if "sph" in models else None
    if "sph" in models and sph is None:
        raise SolverError("sph: the SPH model is not available (pywrap.sph.run is missing)")
    modules = {"boussinesq": boussinesq, "sph": sph}
    for m in models:  # a model to resume needs a checkpoint: refused before the claim
        if folder.model(m).get("state") != "pending" and not done(m) \
                and not checkpoint.paths(out, m):
            raise CaseError(f"{out}: no {m} checkpoint to resume from in "
                            f"{checkpoint.folder(out)} (runs made with --checkpoint-every 0 "
                            "write none)")
    pio.check_writable(out)  # a full disk: refused before anything is written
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
            if model == "sph":
                return mod.run(out / "sph.nml", None, t_end, out, progress,
                               run_folder=folder)
            return mod.run(cases.Case(st["case"], out), None, t_end, out, progress,
                           overwrite=True, run_folder=folder)
        return mod.resume(out, t_end, progress, run_folder=folder, say=say)

    def step_on_clock(model: str) -> Any:
        m = matching.read(out)
        if (model == "boussinesq" and folder.model(model).get("state") == "pending"
                and m is not None and m.method == "record"):
            sph_t_end = float(folder.model("sph").get("t_end", t_end or 0.0))
            return _bous_from_record(cases.Case(st["case"], out), [], sph_t_end, out, folder,
                                     say)
        ds = step(model)
        return _on_sph_clock(ds, out) if model == "boussinesq" else ds

    try:
        if st["command"] == "run-both":
            steps = {m: (None if done(m) else (lambda m=m: step_on_clock(m))) for m in models}
            return _run_both_models(out, folder, log, steps, st.get("times"), job)
        with stop_on_signals():
            for m in models:
                if not done(m):
                    ds = step(m)
                    job.clear()
                    say(_bous_done(ds, out) if m == "boussinesq"
                        else f"sph: wrote {out / 'sph.nc'}")
        folder.set_state("finished")
        return 0
    finally:
        if log is not None:
            log.close()


def cmd_status(args: argparse.Namespace) -> int:
    folder = RunFolder.open(args.dir)
    print(describe(args.dir, folder.status))
    return 0


def _run_folder(path: str) -> Path:
    out = Path(path)
    missing = [f for f in ("boussinesq.nc", "sph.nc") if not (out / f).is_file()]
    if missing:
        raise CaseError(f"{out} is not a run-both folder: {', '.join(missing)} missing")
    return out


def cmd_compare(args: argparse.Namespace) -> int:
    out = _run_folder(args.dir)
    _read_pair(out)  # damaged results refused before the folder is touched
    with hold(out):  # not while a run writes the folder
        _compare(out, args.times, print)
    return 0


def cmd_plot(args: argparse.Namespace) -> int:
    from . import plots

    out = _run_folder(args.dir)
    bous, sph = _read_pair(out)  # damaged results refused before the folder is touched
    if (out / "comparison.nc").is_file():
        cmp = pio.read_netcdf(out / "comparison.nc")
    else:
        from . import compare as cmp_mod

        cmp = _checked(lambda: cmp_mod.compare(bous, sph, match=matching.read(out)), out)
    with hold(out):  # not while a run writes the folder
        for fig in _checked(lambda: plots.all_figures(bous, sph, cmp, out), out):
            print(f"figure: {fig}")
    return 0


def cmd_export_vtk(args: argparse.Namespace) -> int:
    from . import vtk
    from .animate import FrameBar

    bars: dict[str, FrameBar] = {}

    def step(model: str, i: int, n: int) -> None:
        bars.setdefault(model, FrameBar(f"export-vtk {model}"))(i - 1, n)

    models = ("sph", "boussinesq") if args.model == "both" else (args.model,)
    for pvd in vtk.export(args.dir, args.out, models, step):
        print(f"export-vtk: wrote {pvd} (open it in ParaView)")
    return 0


def cmd_animate(args: argparse.Namespace) -> int:
    from . import animate

    path = animate.animate(args.dir, args.model, args.out, fps=args.fps, every=args.every,
                           t_start=args.t_start, t_end=args.t_end, fmt=args.format)
    print(f"animate: wrote {path}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(
        prog="python -m pywrap",
        description="SPH and Boussinesq wave models on a plane beach (Fraga Filho et al. 2014)",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    p = sub.add_parser("cases", help="list the cases with a one-line description")
    p.set_defaults(func=cmd_cases)

    def add_run_args(p: argparse.ArgumentParser, set_help: str) -> None:
        p.add_argument("case", nargs="?", default=DEFAULT_CASE,
                       help=f"case name or path to a case folder (default {DEFAULT_CASE})")
        p.add_argument("--set", action="append", default=[], metavar="OVERRIDE",
                       help=set_help)
        p.add_argument("--t-end", type=_t_end, default=None, metavar="S",
                       help="simulated time in s (replaces time.t_end)")
        p.add_argument("--out", default=None, metavar="DIR",
                       help="output folder (default runs/<case>-<YYYYmmdd-HHMMSS>)")
        p.add_argument("--overwrite", action="store_true",
                       help="replace results of the same model already in DIR")
        p.add_argument("--checkpoint-every", type=_seconds, default=DEFAULT_CHECKPOINT_EVERY,
                       metavar="S", help="wall-clock seconds between checkpoints (default "
                       f"{DEFAULT_CHECKPOINT_EVERY:g}; 0: none, the run cannot be resumed)")
        p.add_argument("--force", action="store_true",
                       help=f"run even with more than {limits.MAX_PARTICLES:,} SPH particles "
                       "or more memory than is available")

    p = sub.add_parser("run-boussinesq", help="run the Boussinesq model; writes DIR/boussinesq.nc")
    add_run_args(p, "namelist override group.key=value (repeatable)")
    p.set_defaults(func=cmd_run_boussinesq)
    p = sub.add_parser("run-sph", help="run the SPH model; writes DIR/sph.nc")
    add_run_args(p, "namelist override group.key=value (repeatable)")
    p.set_defaults(func=cmd_run_sph)
    p = sub.add_parser("run-both", help="run both models on one case, compare, draw the figures")
    add_run_args(p, "override model.group.key=value, model = boussinesq or sph (repeatable)")
    p.add_argument("--times", type=_time, nargs="+", default=None, metavar="T",
                   help="comparison times in s (default the paper's 28.0 28.7 29.4)")
    p.add_argument("--no-match", action="store_true",
                   help="run the case's own Boussinesq source instead of the incident wave "
                   "matched to the SPH paddle at x = 0.5 m")
    p.add_argument("--match", choices=matching.METHODS, default="theory",
                   help="how the Boussinesq source's height and phase are matched to the SPH "
                   "wave at x = 0.5 m: linear wavemaker theory of the paddle (default), or the "
                   "SPH run's own early record (the SPH model then runs first)")
    p.set_defaults(func=cmd_run_both)
    p = sub.add_parser("resume", help="continue an interrupted, failed or finished run "
                       "from its last checkpoint")
    p.add_argument("dir", help="a run folder (written by run-boussinesq, run-sph, run-both)")
    p.add_argument("--t-end", type=_t_end, default=None, metavar="S",
                   help="simulated time to run to (default the run's own; later than it "
                   "continues a finished run)")
    p.add_argument("--checkpoint-every", type=_seconds, default=None, metavar="S",
                   help="wall-clock seconds between checkpoints (default the run's own)")
    p.set_defaults(func=cmd_resume)
    p = sub.add_parser("status", help="print the status of a run folder")
    p.add_argument("dir", help="a run folder")
    p.set_defaults(func=cmd_status)
    for name, func, text in (("compare", cmd_compare, "redo comparison.nc of a run-both folder"),
                             ("plot", cmd_plot, "redraw the figures of a run-both folder")):
        p = sub.add_parser(name, help=text)
        p.add_argument("dir", help="a folder written by run-both")
        if name == "compare":
            p.add_argument("--times", type=_time, nargs="+", default=None, metavar="T",
                           help="comparison times in s (default the paper's)")
        p.set_defaults(func=func)
    p = sub.add_parser("export-vtk", help="write ParaView files (.vtu per output, .pvd time "
                       "series) of a run folder's results")
    p.add_argument("dir", help="a run folder holding sph.nc and/or boussinesq.nc")
    p.add_argument("--out", default=None, metavar="VTKDIR", help="folder of the files "
                   "(default DIR/vtk)")
    p.add_argument("--model", choices=("sph", "boussinesq", "both"), default="both")
    p.set_defaults(func=cmd_export_vtk)
    p = sub.add_parser("animate", help="MP4 (ffmpeg) or GIF of paper Fig. 8 over time")
    p.add_argument("dir", help="a run folder")
    p.add_argument("--model", choices=("sph", "boussinesq", "both"), default="both")
    p.add_argument("--out", default=None, metavar="FILE", help="output .mp4 or .gif "
                   "(default DIR/animation_<model>.mp4, or .gif without ffmpeg)")
    p.add_argument("--format", choices=("mp4", "gif"), default=None,
                   help="default mp4 when ffmpeg is found, else gif")
    p.add_argument("--fps", type=float, default=10.0, help="frames per second (default 10)")
    p.add_argument("--every", type=int, default=1, metavar="N",
                   help="every N-th output (default 1)")
    p.add_argument("--t-start", type=float, default=None, metavar="S")
    p.add_argument("--t-end", type=float, default=None, metavar="S")
    p.set_defaults(func=cmd_animate)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(_join_negative_values(argv))
    try:
        return int(args.func(args))
    except RunInterruptedError as exc:
        print("stopped: " + " ".join(str(exc).split()), file=sys.stderr)
        return exc.exit_status
    except PywrapError as exc:
        print("error: " + " ".join(str(exc).split()), file=sys.stderr)
        return 2
    except MemoryError:
        print("error: out of memory (the run is larger than this machine can hold; "
              "a coarser resolution or fewer outputs would fit)", file=sys.stderr)
        return 2
    except OSError as exc:
        if exc.errno not in (errno.ENOSPC, errno.EDQUOT, errno.ENAMETOOLONG, errno.EACCES,
                             errno.EROFS):
            raise
        name = f" {exc.filename}" if exc.filename else ""
        print(f"error: {exc.strerror or exc}{name}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
