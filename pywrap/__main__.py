"""Command line: ``python -m pywrap {cases,run-<model>,run-both,resume,status,compare,plot,
stats,export-vtk,animate,import,sweep,plot-sweep} ...``.

Argument parsing only: each command is one ``_add_<command>`` function below, listed in
``COMMANDS``, that declares its arguments and maps them onto a typed function of
pywrap.pipeline (the sweep's: pywrap.sweep.cli); the models (one ``run-<model>`` command
each) are pywrap.registry's. A new command is one more function in that list.
"""

from __future__ import annotations

import argparse
import errno
import sys
from collections.abc import Callable, Sequence
from typing import Any

from . import arguments, importers, limits, pipeline, registry
from .analysis import matching
from .errors import PywrapError, RunInterruptedError
from .runtime.progress import ProgressLine  # noqa: F401  (the progress callback, for its users)

DEFAULT_CASE = "plane_beach"
DEFAULT_CHECKPOINT_EVERY = pipeline.DEFAULT_CHECKPOINT_EVERY
T_END_MAX = arguments.T_END_MAX
EXPORT_MODELS = pipeline.EXPORT_MODELS  # export-vtk, animate: the particles first
PADDLE = registry.get(registry.PADDLE).label
SOURCE = registry.get(registry.SOURCE).label
Parser = arguments.Parser
Sub = Any  # argparse's subparsers action


def _progress(label: str) -> ProgressLine | None:
    """A progress line when stdout is a terminal, else None (no progress at all)."""
    return pipeline._progress(label)


def _handler(p: argparse.ArgumentParser, func: Callable[[argparse.Namespace], Any]) -> None:
    """The command's work: func(args); an int it returns is the exit status, anything
    else (results, paths) means 0."""
    def run(args: argparse.Namespace) -> int:
        result = func(args)
        return result if isinstance(result, int) and not isinstance(result, bool) else 0

    p.set_defaults(func=run)


def _print(lines: Any) -> None:
    print(lines if isinstance(lines, str) else "\n".join(lines))


def _add_cases(sub: Sub) -> None:
    p = sub.add_parser("cases", help="list the cases with a one-line description")
    _handler(p, lambda a: _print(pipeline.case_lines()))


def _add_run_args(p: argparse.ArgumentParser, set_help: str) -> None:
    p.add_argument("case", nargs="?", default=DEFAULT_CASE,
                   help=f"case name or path to a case folder (default {DEFAULT_CASE})")
    p.add_argument("--set", action="append", default=[], metavar="OVERRIDE", help=set_help)
    p.add_argument("--t-end", type=arguments.t_end, default=None, metavar="S",
                   help="simulated time in s (replaces time.t_end; a --set of t_end must "
                   "agree with it)")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="output folder (default runs/<case>-<YYYYmmdd-HHMMSS>)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace results of the same model already in DIR")
    p.add_argument("--checkpoint-every", type=arguments.seconds,
                   default=DEFAULT_CHECKPOINT_EVERY, metavar="S",
                   help="wall-clock seconds between checkpoints (default "
                   f"{DEFAULT_CHECKPOINT_EVERY:g}; 0: none, the run cannot be resumed)")
    p.add_argument("--force", action="store_true",
                   help=f"run even with more than {limits.MAX_PARTICLES:,} {PADDLE} particles, "
                   "more memory than is available or a longer wait than the size line allows")


def _add_run_models(sub: Sub) -> None:
    for entry in registry.MODELS.values():
        p = sub.add_parser(entry.command, help=f"run the {entry.label} model; writes "
                           f"DIR/{entry.results}")
        _add_run_args(p, "namelist override group.key=value (repeatable)")
        p.set_defaults(model=entry.name)
        _handler(p, lambda a: pipeline.run_model(
            a.model, a.case, a.set, a.t_end, a.out, overwrite=a.overwrite,
            checkpoint_every=a.checkpoint_every, force=a.force))


def _add_run_both(sub: Sub) -> None:
    p = sub.add_parser("run-both", help="run both models on one case, compare, draw the figures")
    _add_run_args(p, "override model.group.key=value, model = "
                  f"{' or '.join(registry.PAIR)} (repeatable)")
    p.add_argument("--times", type=arguments.time, nargs="+", default=None, metavar="T",
                   help="comparison times in s (default the paper's 28.0 28.7 29.4; an "
                   "irregular sea: its last peak period)")
    p.add_argument("--no-match", action="store_true",
                   help=f"run the case's own {SOURCE} source instead of the incident wave "
                   f"matched to the {PADDLE} paddle at x = 0.5 m")
    p.add_argument("--match", choices=matching.METHODS, default="theory",
                   help=f"how the {SOURCE} source's height and phase are matched to the "
                   f"{PADDLE} wave at x = 0.5 m: linear wavemaker theory of the paddle (default), "
                   f"or the {PADDLE} run's own early record (the {PADDLE} model then runs first)")
    _handler(p, lambda a: pipeline.run_both(
        a.case, a.set, a.t_end, a.times, a.match, a.no_match, a.out, overwrite=a.overwrite,
        checkpoint_every=a.checkpoint_every, force=a.force))


def _add_resume(sub: Sub) -> None:
    p = sub.add_parser("resume", help="continue an interrupted, failed or finished run "
                       "from its last checkpoint")
    p.add_argument("dir", help="a run folder (written by "
                   + ", ".join(e.command for e in registry.MODELS.values()) + ", run-both)")
    p.add_argument("--t-end", type=arguments.t_end, default=None, metavar="S",
                   help="simulated time to run to (default the run's own; later than it "
                   "continues a finished run)")
    p.add_argument("--checkpoint-every", type=arguments.seconds, default=None, metavar="S",
                   help="wall-clock seconds between checkpoints (default the run's own)")
    _handler(p, lambda a: pipeline.resume(a.dir, a.t_end, a.checkpoint_every))


def _add_status(sub: Sub) -> None:
    p = sub.add_parser("status", help="print the status of a run folder")
    p.add_argument("dir", help="a run folder")
    _handler(p, lambda a: _print(pipeline.status(a.dir)))


def _add_compare_and_plot(sub: Sub) -> None:
    p = sub.add_parser("compare", help="redo comparison.nc of a run-both folder")
    p.add_argument("dir", help="a folder written by run-both")
    p.add_argument("--times", type=arguments.time, nargs="+", default=None, metavar="T",
                   help="comparison times in s (default the paper's; an irregular sea: its "
                   "last peak period)")
    _handler(p, lambda a: pipeline.compare(a.dir, a.times))
    p = sub.add_parser("plot", help="redraw the figures of a run-both folder")
    p.add_argument("dir", help="a folder written by run-both")
    _handler(p, lambda a: pipeline.plot(a.dir))


def _add_stats(sub: Sub) -> None:
    p = sub.add_parser("stats", help="print the wave statistics (Hm0, Tp, H1/3, skewness, ...) "
                       "at every gauge of a run folder")
    p.add_argument("dir", help="a run folder")
    p.add_argument("--model", choices=(*EXPORT_MODELS, "both"), default="both")
    p.add_argument("--t-start", type=arguments.time, default=None, metavar="S",
                   help="start of the window (default: after the spin-up of an irregular "
                   "sea, else 0)")
    p.add_argument("--t-end", type=arguments.time, default=None, metavar="S",
                   help="end of the window (default: the end of each run)")
    _handler(p, lambda a: _print(pipeline.stats(
        a.dir, None if a.model == "both" else [a.model], a.t_start, a.t_end)))


def _add_export_vtk(sub: Sub) -> None:
    p = sub.add_parser("export-vtk", help="write ParaView files (.vtu per output, .pvd time "
                       "series) of a run folder's results")
    p.add_argument("dir", help="a run folder holding "
                   + " and/or ".join(registry.get(m).results for m in EXPORT_MODELS))
    p.add_argument("--out", default=None, metavar="VTKDIR", help="folder of the files "
                   "(default DIR/vtk)")
    p.add_argument("--model", choices=(*EXPORT_MODELS, "both"), default="both")
    _handler(p, lambda a: pipeline.export_vtk(a.dir, a.out, a.model))


def _add_animate(sub: Sub) -> None:
    from .analysis.animate import FPS_MAX, FPS_MIN

    p = sub.add_parser("animate", help="MP4 (ffmpeg) or GIF of paper Fig. 8 over time")
    p.add_argument("dir", help="a run folder")
    p.add_argument("--model", choices=(*EXPORT_MODELS, "both"), default="both")
    p.add_argument("--out", default=None, metavar="FILE", help="output .mp4 or .gif "
                   "(default DIR/animation_<model>.mp4, or .gif without ffmpeg)")
    p.add_argument("--format", choices=("mp4", "gif"), default=None,
                   help="default mp4 when ffmpeg is found, else gif")
    p.add_argument("--fps", type=arguments.number(FPS_MIN, FPS_MAX, "frames per second"),
                   default=10.0, help=f"frames per second in [{FPS_MIN:g}, {FPS_MAX:g}] "
                   "(default 10)")
    p.add_argument("--every", type=arguments.whole(1), default=1, metavar="N",
                   help="every N-th output (default 1)")
    p.add_argument("--t-start", type=arguments.signed_time, default=None, metavar="S",
                   help="first time drawn in s (default the first output)")
    p.add_argument("--t-end", type=arguments.signed_time, default=None, metavar="S",
                   help="last time drawn in s (default the last output)")
    _handler(p, lambda a: pipeline.animate(a.dir, a.model, a.out, a.format, a.fps, a.every,
                                           a.t_start, a.t_end))


def _add_import(sub: Sub) -> None:
    p = sub.add_parser("import", help="read a run of an original code (" + ", ".join(
                       importers.LABELS.values()) + ") into pywrap's results file, for "
                       "compare, plot, export-vtk, animate")
    p.add_argument("code", choices=sorted(importers.CODES), help="the code that made the run")
    p.add_argument("dir", help="the run folder (" + "; ".join(
                   f"{importers.LABELS[c]}: {importers.FOLDERS[c]}" for c in importers.CODES)
                   + ")")
    p.add_argument("--out", default=None, metavar="OUTDIR",
                   help="folder of the results file (default DIR itself)")
    p.add_argument("--x0", type=arguments.coordinate, default=0.0, metavar="M",
                   help="funwave: pywrap's x of FUNWAVE-TVD's first grid point (default 0 m)")
    p.add_argument("--set", action="append", default=[], metavar="OVERRIDE",
                   help=f"{importers.SET_CODE}: a namelist entry the original input has no "
                   "line for, group.key=value (e.g. output.gauges_x=0.5,1.0; repeatable)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace results of the same model already in OUTDIR")
    _handler(p, lambda a: pipeline.import_run(a.code, a.dir, a.out, a.overwrite, a.x0, a.set))


def _add_sweep(sub: Sub) -> None:
    from .sweep.cli import add_commands  # sweep, plot-sweep

    add_commands(sub)


COMMANDS: tuple[Callable[[Sub], None], ...] = (
    _add_cases, _add_run_models, _add_run_both, _add_resume, _add_status,
    _add_compare_and_plot, _add_stats, _add_export_vtk, _add_animate, _add_import, _add_sweep,
)


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(
        prog="python -m pywrap",
        description=f"{PADDLE} and {SOURCE} wave models on a plane beach (Fraga Filho et al. "
                    "2014)",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for add in COMMANDS:
        add(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(arguments.join_negative_values(argv))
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
