"""The ``sweep`` and ``plot-sweep`` commands (``add_commands`` puts them on the parser)."""

from __future__ import annotations

import argparse
import sys
from datetime import datetime
from pathlib import Path
from typing import Any

from .. import arguments

DEFAULT_CASE = "plane_beach"


class Log:
    """print() to stdout and to DIR/sweep.log at once."""

    def __init__(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        self.file = path.open("a", encoding="utf-8")
        self.say(f"{datetime.now():%Y-%m-%d %H:%M:%S}: " + " ".join(sys.argv))

    def say(self, text: str) -> None:
        print(text, flush=True)
        try:
            self.file.write(text + "\n")
            self.file.flush()
        except OSError:  # a full disk: the log stops, the sweep goes on
            pass

    def close(self) -> None:
        self.file.close()


def cmd_sweep(args: argparse.Namespace) -> int:
    from .. import sweep

    sweep.engine.require_distributed()  # before anything is validated or written
    out = Path(args.out) if args.out else Path("runs") / (
        f"sweep-{Path(args.case).name}-{datetime.now():%Y%m%d-%H%M%S}")
    if args.scheduler is None:  # refused before anything is validated or written
        sweep.engine.check_workers(args.workers, args.threads_per_run)
    else:
        sweep.engine.check_scheduler(args.scheduler)
    # every member validated, and a folder of another design refused, before it is touched
    design = sweep.plan(args.case, args.vary, args.model, args.zip, args.set, args.t_end)
    sweep.design.check_folder(out, design, args.overwrite)
    log = Log(out / "sweep.log")
    try:
        ds = sweep.run_design(design, out, args.scheduler, args.workers,
                              args.threads_per_run, args.retry_failed, args.checkpoint_every,
                              log.say, overwrite=args.overwrite)
    finally:
        log.close()
    states = [str(s) for s in ds["member_state"].values.ravel()]
    return 0 if all(s == "finished" for s in states) else 1


def cmd_plot_sweep(args: argparse.Namespace) -> int:
    from .plot import plot_sweep

    print(f"figure: {plot_sweep(args.dir, args.metric, args.out)}")
    return 0


def add_commands(sub: Any) -> None:
    """Add ``sweep`` and ``plot-sweep`` to the subparsers of ``python -m pywrap``."""
    p = sub.add_parser("sweep", help="run many members of a case (a product or zip of "
                       "namelist values) on Dask; writes DIR/sweep.nc")
    p.add_argument("case", nargs="?", default=DEFAULT_CASE,
                   help=f"case name or path to a case folder (default {DEFAULT_CASE})")
    p.add_argument("--model", choices=("boussinesq", "sph", "both"), default="boussinesq",
                   help="the model(s) each member runs (default boussinesq; both: run-both, "
                   "keys as model.group.key)")
    p.add_argument("--vary", action="append", required=True, metavar="KEY=VALUES",
                   help="group.key=v1,v2,... or group.key=lo:hi:n (n values from lo to hi); "
                   "repeatable: the values form a product, or with --zip are paired")
    p.add_argument("--zip", action="store_true", help="pair the --vary values (the i-th "
                   "values of every key form member i) instead of their product")
    p.add_argument("--set", action="append", default=[], metavar="OVERRIDE",
                   help="an override every member takes, group.key=value (repeatable)")
    p.add_argument("--t-end", type=arguments.t_end, default=None, metavar="S",
                   help="simulated time of every member in s")
    p.add_argument("--out", default=None, metavar="DIR", help="sweep folder (default "
                   "runs/sweep-<case>-<YYYYmmdd-HHMMSS>); shared by all workers")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="a running Dask scheduler, tcp://host:port (dask scheduler / dask "
                       "worker, dask-jobqueue); default a LocalCluster on this machine")
    where.add_argument("--workers", type=arguments.whole(1), default=None, metavar="N",
                       help="members run at once on the LocalCluster (default cores / "
                       "threads-per-run)")
    p.add_argument("--threads-per-run", type=arguments.whole(1), default=1, metavar="K",
                   help="OpenMP threads of each member (OMP_NUM_THREADS; default 1)")
    p.add_argument("--overwrite", action="store_true",
                   help="move the results of a run found in DIR aside (into DIR/replaced/) "
                   "instead of refusing the folder")
    p.add_argument("--retry-failed", action="store_true",
                   help="rerun the members that failed in an earlier run of this sweep")
    p.add_argument("--checkpoint-every", type=arguments.seconds, default=None, metavar="S",
                   help="wall-clock seconds between a member's checkpoints (default that of "
                   "the run commands)")
    p.set_defaults(func=cmd_sweep)
    p = sub.add_parser("plot-sweep", help="draw a metric of DIR/sweep.nc against the swept "
                       "keys")
    p.add_argument("dir", help="a sweep folder (written by sweep)")
    p.add_argument("metric", help="a variable of DIR/sweep.nc, e.g. runup, wave_height, "
                   "gauge_height")
    p.add_argument("--out", default=None, metavar="FILE",
                   help="the figure (default DIR/sweep_<metric>.png)")
    p.set_defaults(func=cmd_plot_sweep)


if __name__ == "__main__":  # pragma: no cover
    sys.exit("use: python -m pywrap sweep ...")
