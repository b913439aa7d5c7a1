"""Sweeps and ensembles: many runs of one case on Dask distributed.

``pywrap.sweep.run(case, vary, ...)`` (and ``python -m pywrap sweep``) validates every
member, records the design in ``DIR/sweep.json``, runs the members on a LocalCluster or an
existing Dask cluster as ordinary run folders ``DIR/members/<id>/`` and gathers their key
results into ``DIR/sweep.nc``, which it returns. See docs/sweeps.md.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path

import xarray as xr

from ..errors import CaseError
from ..runtime.runfolder import hold
from . import design as _design
from . import engine, members, results
from .design import Design, Member, Vary

__all__ = ["Design", "Member", "Vary", "plan", "run", "run_design"]


def _vary_list(vary: Mapping[str, str | Sequence[object]] | Iterable[str], model: str
               ) -> list[Vary]:
    if isinstance(vary, Mapping):
        texts = []
        for k, v in vary.items():
            rhs = v if isinstance(v, str) else ",".join(
                f"{x!r}" if isinstance(x, float) else str(x) for x in v)
            texts.append(f"{k}={rhs}")
    else:
        texts = list(vary)
    return [_design.parse_vary(t, model) for t in texts]


def plan(case: str | os.PathLike[str], vary: Mapping[str, str | Sequence[object]] | Iterable[str],
         model: str = "boussinesq", zip: bool = False, overrides: Iterable[str] = (),
         t_end: float | None = None) -> Design:
    """The design of a sweep, every member validated (CaseError for the first refused)."""
    d = Design(case=os.fspath(case), model=model, vary=_vary_list(vary, model), zip=zip,
               fixed=list(overrides), t_end=t_end)
    members.validate_all(d, d.members())
    return d


def run(case: str | os.PathLike[str], vary: Mapping[str, str | Sequence[object]] | Iterable[str],
        out: str | os.PathLike[str], model: str = "boussinesq", zip: bool = False,
        overrides: Iterable[str] = (), t_end: float | None = None, scheduler: str | None = None,
        workers: int | None = None, threads_per_run: int = 1, retry_failed: bool = False,
        checkpoint_every: float | None = None, say: Callable[[str], None] = print,
        progress: bool | None = None, overwrite: bool = False) -> xr.Dataset:
    """Run a sweep of case into out; the gathered results (DIR/sweep.nc).

    vary: {"wavemaker.height": [0.01, 0.02]} or {"wavemaker.height": "0.01:0.03:3"}, or the
    --vary texts ["wavemaker.height=0.01,0.02"]. zip pairs the values instead of their
    product. overrides: fixed overrides (group.key=value; model.group.key=value for both).
    scheduler: a Dask scheduler address (default a LocalCluster of `workers`). A folder
    holding another design is refused; rerunning one skips its finished members and resumes
    its interrupted ones; a folder holding a run's results is refused unless overwrite
    (they are moved aside). RunInterruptedError when stopped (SIGINT, SIGTERM)."""
    d = plan(case, vary, model, zip, overrides, t_end)
    return run_design(d, out, scheduler, workers, threads_per_run, retry_failed,
                      checkpoint_every, say, progress, overwrite)


def run_design(d: Design, out: str | os.PathLike[str], scheduler: str | None = None,
               workers: int | None = None, threads_per_run: int = 1,
               retry_failed: bool = False, checkpoint_every: float | None = None,
               say: Callable[[str], None] = print, progress: bool | None = None,
               overwrite: bool = False) -> xr.Dataset:
    """run() of a design plan() made."""
    from ..errors import RunInterruptedError

    engine.require_distributed()
    if scheduler is None:
        engine.check_workers(workers, threads_per_run)
    else:
        engine.check_scheduler(scheduler)
    if scheduler is not None and not 1 <= threads_per_run <= 1024:
        raise CaseError(f"--threads-per-run = {threads_per_run} is outside the allowed range "
                        "[1, 1024]")
    out = Path(out)
    _design.check_folder(out, d, overwrite)  # refused before the lock file is made
    with hold(out if out.is_dir() else None, what="sweep"):
        _design.record(out, d, overwrite)
    say(f"sweep: {d.count} members of case {d.case} ({d.model}) in {out}")
    with engine.connect(scheduler, workers, threads_per_run) as client:
        outcome = engine.execute(d, out, client, threads_per_run, retry_failed,
                                 checkpoint_every, say, progress)
    engine.write_outcome(out, outcome)
    ds = results.gather(d, out, outcome.results)
    path = results.write(ds, out)
    say(engine.summary(d, outcome))
    say(f"sweep: wrote {path}")
    if outcome.stopped:
        import signal

        raise RunInterruptedError(f"the sweep was stopped; its interrupted members resume "
                                  f"when the same command runs again (results so far in "
                                  f"{path})", outcome.signum or signal.SIGINT)
    return ds
