"""Running a sweep's members on Dask distributed.

Each member runs as a subprocess of the pywrap command line inside a Dask task
(``run_member``): a crash, a blow-up or a kill of one member is that process's and never
the worker's. The task looks at the member's folder first: a finished member is skipped, an
interrupted one (stopped, or its process killed with its worker) is resumed from its
checkpoint, a failed one is rerun only when asked. A worker lost mid-member therefore costs
the member its time since the last checkpoint: the scheduler hands the task to another
worker, which resumes it. The member process gets SIGTERM when its worker dies
(``PR_SET_PDEATHSIG``), so it writes a checkpoint and stops rather than running on alone.

The client (``execute``) submits the members, draws the progress line and, on SIGINT
(Ctrl-C) or SIGTERM (pywrap.runtime.session.stop_on_signals, as a run), asks the running
members to stop with a checkpoint (the file ``DIR/.sweep-stop``, which the tasks watch)
and waits for them; the sweep then exits 130 or 143, and rerunning it resumes them.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import re
import signal
import socket
import subprocess
import sys
import time
import uuid
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from ..errors import CaseError, require
from ..runtime.progress import CountBar
from ..runtime.runfolder import hold, read_status
from ..runtime.session import stop_on_signals
from . import members as mb
from .design import NAME as DESIGN_NAME
from .design import Design, Member

LOG_NAME = "sweep-member.log"
STOP_NAME = ".sweep-stop"
POLL = 0.25  # s between a task's looks at its member process and at the stop file
CLIENT_POLL = 0.5  # s between the client's looks at the futures (and the progress line)
STOP_WAIT = 120.0  # s the client waits for stopped members to write their checkpoints

# Started in place of the member's command: asks the kernel for SIGTERM when the parent
# (the worker thread that started it) dies, then becomes the command. argv[1] is the pid of
# the parent, so that a parent already gone by then is seen.
_LAUNCH = ("import ctypes, os, signal, sys\n"
           "libc = ctypes.CDLL(None)\n"
           "libc.prctl(1, int(signal.SIGTERM), 0, 0, 0)  # PR_SET_PDEATHSIG\n"
           "if os.getppid() != int(sys.argv[1]): sys.exit(143)\n"
           "os.execv(sys.argv[2], sys.argv[2:])\n")


def _launcher(argv: list[str]) -> list[str]:
    if not sys.platform.startswith("linux"):
        return argv
    return [sys.executable, "-c", _LAUNCH, str(os.getpid()), *argv]


def _stop_asked(out: Path, token: str) -> bool:
    try:
        return (out / STOP_NAME).read_text().strip() == token
    except OSError:
        return False


def _message(run_dir: Path) -> str:
    """The status message of a member's run, or the end of its log."""
    try:
        text = str(read_status(run_dir).get("message", ""))
    except CaseError:
        text = ""
    if not text:
        with contextlib.suppress(OSError):
            lines = [ln for ln in (run_dir / LOG_NAME).read_text().splitlines()
                     if ln.strip() and not ln.startswith("--- ")]
            text = lines[-1] if lines else ""
    return " ".join(text.split())[:300]


def run_member(design: Design, member: Member, out: str, threads: int, retry_failed: bool,
               checkpoint_every: float | None, token: str) -> dict[str, Any]:
    """The Dask task of one member: run, resume or skip it; what happened, as a dict
    (id, state, action, message, wall, host)."""
    sweep_dir = Path(out)
    run_dir = mb.folder(out, member)
    t0 = time.time()
    result = {"id": member.id, "host": socket.gethostname(), "action": "skip"}
    with contextlib.suppress(ImportError, ValueError):  # ValueError: not on a worker
        from distributed import get_worker

        result["worker"] = get_worker().address
    if not (sweep_dir / DESIGN_NAME).is_file():
        return {**result, "state": "failed", "wall": 0.0, "message": (
            f"the sweep folder {out} is not visible on this worker (host {result['host']}): "
            "it must be on a file system every worker shares, at the same path")}
    while (state := mb.folder_state(run_dir)) == "running":  # e.g. the member process of
        if _stop_asked(sweep_dir, token):                  # a lost worker still stopping
            return {**result, "state": "interrupted", "message": "stopped before it started",
                    "wall": time.time() - t0}
        time.sleep(POLL)
    action = mb.action_for(state, retry_failed)
    if action is not None and _stop_asked(sweep_dir, token):
        return {**result, "state": "interrupted", "wall": 0.0,
                "message": "not started: the sweep was stopped"}
    if action is None:
        msg = _message(run_dir) if state == "failed" else ""
        return {**result, "state": state, "message": msg, "wall": 0.0}
    argv = mb.command(design, member, out, action, checkpoint_every)
    run_dir.mkdir(parents=True, exist_ok=True)
    env = {**os.environ, "OMP_NUM_THREADS": str(threads), "PYTHONUNBUFFERED": "1"}
    with (run_dir / LOG_NAME).open("a", encoding="utf-8") as log:
        stamp = datetime.now(timezone.utc).isoformat(timespec="seconds")
        log.write(f"--- {stamp} {result['host']} ({action}): {' '.join(argv)}\n")
        log.flush()
        # its own session: a Ctrl-C at the terminal reaches the sweep, which stops each
        # member once (a second signal would stop it without a checkpoint)
        proc = subprocess.Popen(_launcher(argv), stdout=log, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, env=env, start_new_session=True)
        stopping = False
        while True:
            try:
                rc = proc.wait(timeout=POLL)
                break
            except subprocess.TimeoutExpired:
                if not stopping and _stop_asked(sweep_dir, token):
                    proc.send_signal(signal.SIGTERM)  # a checkpoint, then it stops
                    stopping = True
    state = mb.folder_state(run_dir)
    if state in ("new", "lost", "running"):  # died before or without its status
        state = "interrupted" if stopping else "failed"
    if state == "finished" and rc != 0:
        state = "failed"
    return {**result, "action": action, "state": state, "returncode": rc,
            "message": "" if state == "finished" else _message(run_dir),
            "wall": time.time() - t0}


# ---------------------------------------------------------------------------- the client


def check_workers(workers: int | None, threads_per_run: int) -> int:
    """Workers of a LocalCluster: workers x threads-per-run at most the core count."""
    cores = os.cpu_count() or 1
    if not 1 <= threads_per_run <= cores:
        raise CaseError(f"--threads-per-run = {threads_per_run} is outside the allowed range "
                        f"[1, {cores}] (the cores of this machine)")
    most = max(1, cores // threads_per_run)
    if workers is None:
        return most
    if not 1 <= workers <= most:
        raise CaseError(f"--workers = {workers} is outside the allowed range [1, {most}] "
                        f"(workers x threads-per-run = {threads_per_run} at most the {cores} "
                        "cores; more workers need a cluster: --scheduler ADDRESS)")
    return workers


class Tally:
    """Members done, failed and interrupted, and the ETA of those left: the wall time per
    member that ended in this session times the members left (so it includes the
    cluster's concurrency); drawn as ``sweep ━━━━━ 9/16 done, 2 running, 1 failed  ETA
    12s`` on a terminal (pywrap.runtime.progress.CountBar)."""

    def __init__(self, total: int, enabled: bool | None = None) -> None:
        self.total = total
        self.done = self.failed = self.interrupted = 0
        self.fresh = 0  # members finished or failed in this session
        self.start = time.perf_counter()
        self.bar = CountBar("sweep", total, enabled)

    def count(self, state: str, fresh: bool = False) -> None:
        if state == "finished":
            self.done += 1
        elif state == "failed":
            self.failed += 1
        else:
            self.interrupted += 1
        self.fresh += fresh

    def eta(self) -> float | None:
        left = self.total - self.done - self.failed - self.interrupted
        if left <= 0:
            return 0.0
        if self.fresh == 0:
            return None
        return (time.perf_counter() - self.start) / self.fresh * left

    def text(self, running: int) -> str:
        return f"{self.done}/{self.total} done, {running} running, {self.failed} failed"

    def draw(self, running: int) -> None:
        self.bar.draw(self.done + self.failed, self.text(running), self.eta())


_HOST = re.compile(r"^(\[[0-9A-Fa-f:.]+\]|[0-9A-Fa-f:]*:[0-9A-Fa-f:.]+|[A-Za-z0-9]"
                   r"([A-Za-z0-9.-]*[A-Za-z0-9])?)$")  # a name, IPv4, IPv6


def require_distributed() -> None:
    """MissingExtraError (its one line names the extra) where Dask distributed is missing."""
    require("distributed", "sweep", "sweep")


def check_scheduler(address: str) -> str:
    """A Dask scheduler address as distributed reads it (scheme://host:port, or host:port
    for tcp); CaseError naming --scheduler for one it cannot connect to at all."""
    require_distributed()
    from distributed.comm.addressing import parse_address, parse_host_port

    allowed = "allowed tcp://host:port (or host:port, tls://host:port)"
    try:
        scheme, location = parse_address(address.strip())
        if scheme in ("tcp", "tls"):
            host, port = parse_host_port(location)
            if not _HOST.match(host):
                raise ValueError(f"{host[:40]!r} is not a host name or IP address")
            if not 1 <= int(port) <= 65535:
                raise ValueError(f"port {port} is outside [1, 65535]")
    except (ValueError, TypeError) as exc:
        why = " ".join(str(exc).split())[:80]
        raise CaseError(f"--scheduler {address.strip()[:80]!r} is not a scheduler address "
                        f"({why}); {allowed}") from None
    return address.strip()


@contextlib.contextmanager
def connect(scheduler: str | None = None, workers: int | None = None,
            threads_per_run: int = 1) -> Iterator[Any]:
    """A dask.distributed Client: of the scheduler at that address, or of a LocalCluster of
    `workers` single-thread workers in this process (each runs one member process at a
    time, so they need no processes of their own)."""
    require_distributed()
    from distributed import Client, LocalCluster

    if scheduler:
        scheduler = check_scheduler(scheduler)
        try:
            client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise CaseError(f"--scheduler {scheduler}: cannot connect ({exc}); is `dask "
                            "scheduler` running there?") from None
        try:
            yield client
        finally:
            client.close()
        return
    n = check_workers(workers, threads_per_run)
    with LocalCluster(n_workers=n, threads_per_worker=1, processes=False,
                      dashboard_address=None, silence_logs=logging.ERROR) as cluster, \
            Client(cluster) as client:
        yield client


@contextlib.contextmanager
def _sweep_lock(out: Path) -> Iterator[None]:
    """One sweep process per DIR at a time: the run folders' lock (pywrap.runtime.runfolder)
    on DIR itself."""
    out.mkdir(parents=True, exist_ok=True)
    with hold(out, what="sweep"):
        yield


@dataclass
class Outcome:
    """How a sweep session ended: each member's result dict, and whether it was stopped."""

    results: dict[str, dict[str, Any]]
    stopped: bool = False
    signum: int | None = None  # the signal that stopped it

    def of_state(self, state: str) -> list[str]:
        return [k for k, r in self.results.items() if r["state"] == state]


def execute(design: Design, out: str | os.PathLike[str], client: Any, threads_per_run: int = 1,
            retry_failed: bool = False, checkpoint_every: float | None = None,
            say: Callable[[str], None] = print, bar: bool | None = None) -> Outcome:
    """Run the members of a validated, recorded design on the client's cluster."""
    out = Path(os.path.abspath(out))  # the workers' working folders are not ours
    mlist = design.members()
    by_id = {m.id: m for m in mlist}
    token = uuid.uuid4().hex
    results: dict[str, dict[str, Any]] = {}
    todo: list[Member] = []
    for m in mlist:
        state = mb.folder_state(mb.folder(out, m))
        if state == "finished" or (state == "failed" and not retry_failed):
            results[m.id] = {"id": m.id, "state": state, "action": "skip", "wall": 0.0,
                             "message": _message(mb.folder(out, m)) if state == "failed"
                             else ""}
        else:
            todo.append(m)
    skipped = len(results)
    if skipped:
        n_failed = sum(r["state"] == "failed" for r in results.values())
        say(f"sweep: {skipped} of {len(mlist)} members already done"
            + (f" ({n_failed} failed; --retry-failed reruns them)" if n_failed else ""))
    progress = Tally(len(mlist), enabled=bar)
    for r in results.values():
        progress.count(r["state"])
    signum: int | None = None
    # SIGINT and SIGTERM set a request the loop looks at, as in the runs (handlers
    # installed even where the shell started the sweep with SIGINT ignored)
    with _sweep_lock(out), stop_on_signals() as stop:
        with contextlib.suppress(OSError):
            (out / STOP_NAME).unlink()
        futures = {client.submit(run_member, design, m, str(out), threads_per_run,
                                 retry_failed, checkpoint_every, token, pure=False,
                                 key=f"pywrap-member-{m.id}-{token[:8]}"): m for m in todo}
        pending = dict(futures)
        try:
            while pending and stop.signum is None:
                for f, m in list(pending.items()):
                    if f.done():
                        del pending[f]
                        r = _result(f, m)
                        results[m.id] = r
                        progress.count(r["state"], fresh=True)
                        say(_line(by_id[m.id], r))
                if progress.bar.enabled:  # the members' status files say which run now
                    progress.draw(sum(mb.folder_state(mb.folder(out, m)) == "running"
                                      for m in pending.values()))
                time.sleep(CLIENT_POLL)
            signum = stop.signum
            if signum is not None and pending:
                progress.bar.clear()
                _stop_members(out, token, pending, results, say)
        finally:
            progress.bar.close()
    for m in mlist:
        results.setdefault(m.id, {"id": m.id, "state": "interrupted", "action": "stopped",
                                  "wall": 0.0, "message": "not run: the sweep was stopped"})
    return Outcome({m.id: results[m.id] for m in mlist}, signum is not None, signum)


def _stop_members(out: Path, token: str, pending: dict[Any, Member],
                  results: dict[str, dict[str, Any]], say: Callable[[str], None]) -> None:
    """Ask the running members to stop with a checkpoint (the stop file their tasks
    watch), wait for their tasks to end (up to STOP_WAIT), cancel what is left."""
    (out / STOP_NAME).write_text(token)
    say(f"sweep: stopping; the running members write a checkpoint first (up to "
        f"{STOP_WAIT:g} s; the same signal again leaves at once)")
    deadline = time.time() + STOP_WAIT
    while pending and time.time() < deadline:
        for f, m in list(pending.items()):
            if f.done():
                del pending[f]
                results[m.id] = _result(f, m)
        time.sleep(POLL)
    for f in pending:
        f.cancel()


def _result(future: Any, member: Member) -> dict[str, Any]:
    try:
        return dict(future.result())
    except Exception as exc:  # a worker lost too often (KilledWorker), a task error ...
        text = " ".join(f"{type(exc).__name__}: {exc}".split())[:300]
        return {"id": member.id, "state": "failed", "action": "lost", "wall": 0.0,
                "message": f"the task failed on the cluster: {text}"}


def _line(member: Member, r: dict[str, Any]) -> str:
    what = {"run": "ran", "rerun": "reran", "resume": "resumed", "skip": "skipped"}.get(
        r.get("action", ""), str(r.get("action")))
    text = f"{member.label()}: {r['state']} ({what} in {r.get('wall', 0.0):.1f} s"
    text += f" on {r['host']})" if r.get("host") else ")"
    if r["state"] != "finished" and r.get("message"):
        text += ": " + r["message"]
    return text


def summary(design: Design, outcome: Outcome) -> str:
    """Counts, and each member not finished by id and key values."""
    by_id = {m.id: m for m in design.members()}
    res = outcome.results
    counts = {s: len(outcome.of_state(s)) for s in ("finished", "failed", "interrupted")}
    lines = [f"sweep: {counts['finished']} of {len(res)} members finished, "
             f"{counts['failed']} failed, {counts['interrupted']} interrupted"]
    for k, r in res.items():
        if r["state"] != "finished":
            lines.append(f"  {r['state']}: {by_id[k].label()} [{k}]"
                         + (f": {r['message']}" if r.get("message") else ""))
    return "\n".join(lines)


def write_outcome(out: Path, outcome: Outcome) -> None:
    """DIR/sweep-status.json: each member's last result (for plot-sweep and users)."""
    from .. import io as pio

    pio.write_text(out / "sweep-status.json", json.dumps(outcome.results, indent=1) + "\n")
