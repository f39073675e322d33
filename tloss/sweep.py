"""TLOSS sweeps: plan, execute (serial, local processes or Dask), journal, resume, results.

Files in the output directory (all but the journal written atomically: temp file + fsync +
``os.replace``):

- ``manifest.json``: ``format``, ``config_hash`` (sha256 of the canonical JSON of the sweep
  parameters, of the model's data files (cost table, machine constants, program revisions,
  padloads) and of every run's resolved config), ``model_data_hash``, ``model_code_hash`` (a
  resume after a code change is allowed, with a warning), ``sweep`` (scenario, program, tloss_grid as
  exact decimal strings, seeds, sweep_seed, seed_rule), ``runs`` [{run_id, tloss_percent,
  replicate, seed}], ``versions``, ``status`` ('running', 'complete' or 'incomplete'),
  ``counts`` and ``timing`` (the last two once the sweep ends);
- ``journal.jsonl``: append-only, one JSON object per finished run
  ({run_id, status: 'ok'|'failed', summary | error (+ traceback), wall_s, cpu_s}), flushed and fsynced after every
  batch.  A torn last line (a crash mid-write) is cut off on resume.  Later entries for the same
  run_id win (a failed run is retried by ``--resume``);
- ``results.parquet``, ``results.csv``: one row per planned run (schema: tloss.results), rebuilt
  from the journal at the end, sorted by TLOSS then replicate;
- ``regime.json`` (tloss.regime), ``regime.png`` and ``regime.svg`` (tloss.plot).

Process workers start with forkserver (no fork of a threaded parent): a script that calls
``run_sweep`` with the process executor needs the usual ``if __name__ == "__main__":`` guard
(the ``tloss`` console script and ``python -m tloss.cli`` have it).

Phases (``--phases N``, issue 14): each TLOSS level runs at N onsets evenly spaced across one 2-s
guidance cycle (READACCS to READACCS; READACCS at every even second from t = 2 s): onset k of N
(k = 0 .. N-1) is the tick ``B + round(k x 2,048,000 / N)``, B the tick of ``--phase``, by default the
first READACCS (2 s): the first whole guidance cycle, [2 s, 4 s).  (Onsets in [0, 2 s) would all give the
same run wherever the work before the first READACCS ends before it: t = 0 is the end of a SERVICER
pass.)  Each onset is written as the exact decimal number of seconds it is (a tick is 1/1,024,000 s, a
finite decimal).  ``phases`` and ``phase_s``
are sweep parameters (in the config hash; a sweep without them hashes as before) and every run's
``onset_s`` is in the manifest and in the results (column ``onset_s``).

Seeds: replicate r of a sweep with sweep seed S runs with seed
``int.from_bytes(sha256(b"lgc-tloss/seed/S/r")[:4], "big")`` at every TLOSS level (common
random numbers across levels, which keeps the TLOSS curves free of seed noise).
"""
from __future__ import annotations

import hashlib
import importlib
import json
import math
import os
import platform
import sys
import time
import traceback
from dataclasses import dataclass, field
from decimal import Decimal
from importlib.metadata import PackageNotFoundError, version

from executive.clock import TICKS_PER_SECOND, seconds_to_ticks
from executive.invariants import READACCS_PERIOD

from . import regime as regime_mod
from . import results
from .atomic import write_text
from .errors import InputError
from .grid import fmt

CYCLE_TICKS = READACCS_PERIOD   # the 2-s guidance cycle, READACCS to READACCS
FIRST_READACCS = READACCS_PERIOD   # the first READACCS, one period after t = 0 (tloss.runner)
MAX_PHASES = 1000


def ticks_seconds(ticks: int) -> Decimal:
    """A tick count as the exact decimal number of seconds it is (1 tick = 1/1,024,000 s)."""
    return Decimal(ticks) / Decimal(TICKS_PER_SECOND)


FORMAT = "lgc-tloss-sweep/1"
DEFAULT_RUNNER = "tloss.runner:run"
MANIFEST, JOURNAL = "manifest.json", "journal.jsonl"


def canonical(obj) -> str:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=True, allow_nan=False)


def derive_seed(sweep_seed: int, replicate: int) -> int:
    h = hashlib.sha256(f"lgc-tloss/seed/{sweep_seed}/{replicate}".encode()).digest()
    return int.from_bytes(h[:4], "big")


def _versions() -> dict:
    v = {"python": platform.python_version()}
    for p in ("lgc-tloss", "simpy", "numpy"):
        try:
            v[p] = version(p)
        except PackageNotFoundError:  # pragma: no cover
            v[p] = None
    return v


MODEL_PACKAGES = ("executive", "jobs", "tasks", "guidance")
MODEL_MODULES = ("tloss/runner.py", "tloss/scenario.py", "tloss/models.py", "tloss/metrics.py")


def _root() -> str:
    return os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def fingerprint(kind: str) -> str:
    """sha256 over the model's data files (kind 'data': every .toml of the model packages: cost
    table, machine constants, program revisions, padloads) or its code (kind 'code': their .py
    files and the runner's modules), by relative path and content."""
    root = _root()
    files = []
    for pkg in MODEL_PACKAGES:
        for dp, dns, fns in os.walk(os.path.join(root, pkg)):
            dns[:] = sorted(d for d in dns if d != "__pycache__")
            for fn in fns:
                if (kind == "data" and fn.endswith(".toml")) or (kind == "code" and fn.endswith(".py")):
                    files.append(os.path.relpath(os.path.join(dp, fn), root))
    if kind == "code":
        files += [m for m in MODEL_MODULES if os.path.exists(os.path.join(root, m))]
    h = hashlib.sha256()
    for rel in sorted(files):
        with open(os.path.join(root, rel), "rb") as f:
            data = f.read()
        h.update(rel.replace(os.sep, "/").encode() + b"\0" + hashlib.sha256(data).digest())
    return "sha256:" + h.hexdigest()


@dataclass
class Spec:
    scenario: str | None = None
    program: str | None = None
    grid: list[Decimal] = field(default_factory=list)
    seeds: int = 1
    sweep_seed: int = 0
    job_cost_scale: float | None = None      # None: the scenario's own
    sets: list | None = None                 # [[KEY, value], ...] of --set (tloss.scenario.apply_sets)
    phases: int | None = None                # onsets per level, evenly spaced over the 2-s cycle
    phase_s: Decimal | None = None           # the (first) onset, s (--phase); None: the scenario's
                                             # (with phases: the first READACCS, 2 s)

    def onsets(self) -> list[str | None]:
        """The onsets of every level, as exact decimal seconds ([None]: the scenario's own)."""
        if self.phases is None:
            return [None] if self.phase_s is None else [fmt(ticks_seconds(seconds_to_ticks(float(self.phase_s))))]
        base = FIRST_READACCS if self.phase_s is None else seconds_to_ticks(float(self.phase_s))
        n = self.phases
        return [fmt(ticks_seconds(base + (2 * k * CYCLE_TICKS + n) // (2 * n))) for k in range(n)]

    def params(self) -> dict:
        p = {"scenario": self.scenario, "program": self.program,
             "tloss_grid": [fmt(g) for g in self.grid], "seeds": self.seeds,
             "sweep_seed": self.sweep_seed}
        if self.job_cost_scale is not None:
            p["job_cost_scale"] = self.job_cost_scale
        if self.sets:
            p["sets"] = [[k, v] for k, v in self.sets]
        if self.phases is not None:
            p["phases"] = self.phases
        if self.phase_s is not None:
            p["phase_s"] = fmt(self.phase_s)
        return p


@dataclass
class Plan:
    spec: Spec
    runs: list[dict]          # {run_id, tloss_percent (str), replicate, seed, program, scenario}
    configs: dict[str, dict]  # run_id -> config
    config_hash: str


def make_plan(spec: Spec, build_config=None) -> Plan:
    """Resolve every run's config with the runner's build_config (InputError on bad input)."""
    if spec.seeds < 1:
        raise InputError("--seeds must be at least 1")
    if not spec.grid:
        raise InputError("--tloss: empty TLOSS grid")
    if spec.phases is not None and not 1 <= spec.phases <= MAX_PHASES:
        raise InputError(f"--phases must be 1..{MAX_PHASES}, not {spec.phases}")
    if build_config is None:
        from .runner import build_config
    runs, configs, parts = [], {}, []
    onsets = spec.onsets()
    for t, onset, r in ((t, o, r) for t in spec.grid for o in onsets for r in range(spec.seeds)):
        seed = derive_seed(spec.sweep_seed, r)
        extra = {} if spec.job_cost_scale is None else {"job_cost_scale": spec.job_cost_scale}
        if spec.sets:
            extra["sets"] = [[k, v] for k, v in spec.sets]
        if onset is not None:
            extra["onset_s"] = float(onset)
        cfg = build_config(scenario=spec.scenario, program=spec.program, tloss=float(t), seed=seed, **extra)
        try:
            c = canonical(cfg)
        except (TypeError, ValueError) as e:
            raise InputError(f"run configuration is not JSON-serialisable: {e}") from None
        rid = hashlib.sha256(c.encode()).hexdigest()[:16]
        if rid in configs:
            at = "" if onset is None else f", onset {onset} s"
            raise InputError(f"two grid points give the same run configuration (TLOSS {fmt(t)} %{at})")
        configs[rid] = cfg
        parts.append(c)
        def name(key):
            v = cfg.get(key) if isinstance(cfg, dict) else None
            return v if isinstance(v, str) else None

        run = {"run_id": rid, "tloss_percent": fmt(t), "replicate": r, "seed": seed,
               "program": name("program"), "scenario": name("scenario")}
        if onset is not None:
            run["onset_s"] = onset
        runs.append(run)
    h = hashlib.sha256()
    h.update(canonical({"format": FORMAT, "sweep": spec.params(), "model_data": fingerprint("data")}).encode())
    for c in parts:
        h.update(b"\n" + c.encode())
    return Plan(spec, runs, configs, "sha256:" + h.hexdigest())


# --- worker side ---------------------------------------------------------------------------------

def _resolve(runner: str):
    mod, _, attr = runner.partition(":")
    return getattr(importlib.import_module(mod), attr)


def run_batch(items: list, runner: str = DEFAULT_RUNNER) -> list[dict]:
    """Run a batch of (run_id, config) pairs; return one journal entry per run.  Module-level so
    that process pools and Dask workers can import it; never raises for a failing run."""
    fn = _resolve(runner)
    out = []
    for rid, cfg in items:
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            s = results.finite(fn(cfg))
            json.dumps(s, allow_nan=False)  # a summary must be plain JSON
            out.append({"run_id": rid, "status": "ok", "summary": s,
                        "wall_s": round(time.perf_counter() - t0, 6),
                        "cpu_s": round(time.process_time() - c0, 6)})
        except Exception as e:  # a failing run becomes a 'failed' entry, not a dead sweep
            out.append({"run_id": rid, "status": "failed",
                        "error": f"{type(e).__name__}: {e}".splitlines()[0][:500],
                        "traceback": traceback.format_exc()[-4000:],
                        "wall_s": round(time.perf_counter() - t0, 6)})
    return out


# --- executors -----------------------------------------------------------------------------------

def _watch_parent(pid: int) -> None:
    """Wait for process `pid` to end, then end this process at once (a worker whose sweep died,
    even by kill -9, must not run on).  Linux: a pidfd becomes readable when the process ends;
    elsewhere: poll every 0.5 s."""
    import select

    try:
        fd = os.pidfd_open(pid)
    except ProcessLookupError:
        os._exit(70)
    except (AttributeError, OSError):
        fd = None
    if fd is not None:
        while True:
            r, _, _ = select.select([fd], [], [])
            if r:
                os._exit(70)
    while True:
        time.sleep(0.5)
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            os._exit(70)
        except PermissionError:  # pragma: no cover - someone else's process took the pid: it is gone
            os._exit(70)


def worker_init(parent_pid: int) -> None:
    """The process pool's worker initializer: a daemon thread ends the worker when the sweep process
    `parent_pid` ends (forkserver workers are children of the fork server, not of the sweep, so
    PR_SET_PDEATHSIG on the parent would not do)."""
    import threading

    threading.Thread(target=_watch_parent, args=(parent_pid,), name="tloss-parent-watch", daemon=True).start()


def _failed_batch(batch, exc) -> list[dict]:
    msg = f"{type(exc).__name__}: {exc}".splitlines()[0][:500]
    return [{"run_id": rid, "status": "failed", "error": f"worker failure: {msg}", "wall_s": 0.0}
            for rid, _ in batch]


class Engine:
    """Where batches run: 'serial' (in this process), 'process' (a local ProcessPoolExecutor of
    `jobs` forkserver processes) or 'dask' (a Dask distributed Client on `scheduler`, or on a
    LocalCluster of `jobs` single-threaded worker processes).  One code path for all three:
    ``with Engine(...) as e: for entries in e.map(batches): ...``.  Opening it first means an
    unreachable scheduler is reported before any file is written."""

    def __init__(self, executor: str, jobs: int = 1, scheduler: str | None = None,
                 runner: str = DEFAULT_RUNNER):
        if executor not in ("serial", "process", "dask"):
            raise InputError(f"unknown executor {executor!r} (serial, process or dask)")
        self.executor, self.jobs, self.scheduler, self.runner = executor, max(1, jobs), scheduler, runner
        self._pool = self._client = self._cluster = None

    @property
    def workers(self) -> int:
        if self._client is not None:
            try:
                return max(1, sum(self._client.nthreads().values()))
            except Exception:  # pragma: no cover
                return self.jobs
        return 1 if self.executor == "serial" else self.jobs

    def __enter__(self):
        if self.executor == "process":
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            ctx = multiprocessing.get_context("forkserver" if sys.platform != "win32" else "spawn")
            self._pool = ProcessPoolExecutor(max_workers=self.jobs, mp_context=ctx,
                                             initializer=worker_init, initargs=(os.getpid(),))
        elif self.executor == "dask":
            import logging

            try:
                from distributed import Client, LocalCluster
            except ImportError:  # pragma: no cover
                raise InputError("--executor dask needs dask[distributed] installed") from None
            if self.scheduler:
                try:
                    self._client = Client(self.scheduler, timeout="5s")
                except (OSError, TimeoutError, ValueError) as e:
                    msg = str(e).splitlines()[0] if str(e) else type(e).__name__
                    raise InputError(f"cannot reach the Dask scheduler at {self.scheduler}: {msg}") from None
            else:
                # the local cluster's own logs stay quiet below CRITICAL: at shutdown a worker's last
                # heartbeat can race the scheduler's close and log an ERROR with a traceback although
                # every run is in (a failed run reaches the engine as a failed future, and the journal)
                import dask

                # dashboard_address ":0": the scheduler's HTTP server on a free port (given None, Dask
                # still binds 8787 and warns "Port 8787 is already in use" when another study holds it)
                with dask.config.set(LOCAL_CLUSTER_CONFIG):
                    self._cluster = LocalCluster(n_workers=self.jobs, threads_per_worker=1, processes=True,
                                                 dashboard_address=":0", silence_logs=logging.CRITICAL)
                self._client = Client(self._cluster)
            self._pool = self._client.get_executor(pure=False)
        return self

    def __exit__(self, *exc):
        if self._client is not None:
            self._pool.shutdown(wait=False)           # Dask's executor: cancels what is still queued
            self._client.close()
        elif self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
        if self._cluster is not None:
            self._cluster.close()
        self._pool = self._client = self._cluster = None
        return False

    def map(self, batches: list[list]):
        """Yield the journal entries of each batch as it completes (completion order).

        The process pool and Dask take the same path: both are concurrent.futures executors (Dask's
        through ``Client.get_executor``); a batch whose worker fails becomes failed entries.
        """
        if not batches:
            return
        if self.executor == "serial":
            for b in batches:
                yield run_batch(b, self.runner)
            return
        from concurrent.futures import as_completed

        futs = {self._pool.submit(run_batch, b, self.runner): b for b in batches}
        try:
            for f in as_completed(futs):
                try:
                    yield f.result()
                except Exception as e:
                    yield _failed_batch(futs[f], e)
        finally:
            for f in futs:
                f.cancel()


LOCAL_CLUSTER_CONFIG = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.scheduler.worker-ttl": "60s",
}
"""The Dask settings of the local cluster (a ``--scheduler`` cluster keeps its own).  Its workers: no
statistical profiler (it samples the running batch's stack every 10 ms) and the event loop's tick,
system and memory monitors woken less often (each wake takes the GIL from the run).  A batch of 16
hover-disturbed runs in one worker, measured beside the same runs in the plain process: 12 % more CPU a
run with Dask's defaults, none with these (benchmarks/RESULTS.md, the atlas part).  Its scheduler: a
worker that sends no heartbeat for 60 s (frozen: stopped, swapped out) is removed and its batch given to
another, instead of after Dask's 5 minutes (a worker's heartbeats go on from its event-loop thread while
a batch runs; the journal takes each run once whichever worker finishes it)."""


def batch_size(n_todo: int, workers: int, executor: str) -> int:
    """Few enough batches to keep per-task overhead small (Dask: ~1.6 ms a task), enough of them
    (about 8 per worker) to balance the load and to make the journal fine-grained."""
    if executor == "serial":
        return 1
    return max(1, min(64, math.ceil(n_todo / max(1, workers * 8))))


# --- journal -------------------------------------------------------------------------------------

def read_journal(path: str, repair: bool = False) -> list[dict]:
    """The complete entries of a journal.  A torn last line is ignored (and cut off if `repair`).
    A malformed line elsewhere means the journal is not ours: InputError."""
    if not os.path.exists(path):
        return []
    with open(path, "rb") as f:
        data = f.read()
    entries, pos, good_end = [], 0, 0
    lines = data.split(b"\n")  # the last piece follows the final newline: b"" when terminated
    for i, line in enumerate(lines):
        terminated = i < len(lines) - 1
        end = pos + len(line) + (1 if terminated else 0)
        if line.strip():
            e = None
            if terminated:
                try:
                    e = json.loads(line)
                except ValueError:
                    e = None
            if not (isinstance(e, dict) and "run_id" in e):
                if any(x.strip() for x in lines[i + 1:]):
                    raise InputError(f"{path}: line {i + 1} is not a journal entry")
                break  # a torn last line: a crash in the middle of an append
            entries.append(e)
        if terminated:
            good_end = end
        pos = end
    if repair and good_end < len(data):
        with open(path, "rb+") as f:
            f.truncate(good_end)
            f.flush()
            os.fsync(f.fileno())
    return entries


def append_journal(f, entries: list[dict]) -> None:
    f.write("".join(canonical(e) + "\n" for e in entries))
    f.flush()
    os.fsync(f.fileno())


# --- the sweep -----------------------------------------------------------------------------------

@dataclass
class Outcome:
    out_dir: str
    plan: Plan
    rows: list[dict]
    regime: dict
    ran: int
    skipped: int
    failed: int
    wall_s: float
    interrupted: bool = False


def _load_manifest(path: str) -> dict:
    try:
        with open(path, encoding="utf-8") as f:
            m = json.load(f)
        if not isinstance(m, dict) or m.get("format") != FORMAT:
            raise ValueError("not a sweep manifest")
        return m
    except (OSError, ValueError) as e:
        raise InputError(f"{path}: unreadable sweep manifest ({e})") from None


def run_sweep(plan: Plan, out_dir: str, *, executor: str = "process", jobs: int = 1,
              scheduler: str | None = None, resume: bool = False, batch: int | None = None,
              runner: str = DEFAULT_RUNNER, progress=None, plot_files=(), announce=None,
              warn=None) -> Outcome:
    """Run (or finish, with `resume`) the planned sweep into `out_dir`.

    `progress`: None or an object with start(total, done) / advance(n) / stop();
    `announce(todo, done, workers)`: called once the inputs are accepted and the runs start.
    """
    t0 = time.perf_counter()
    return in_locked_dir(out_dir, lambda: _run_locked(
        plan, out_dir, executor=executor, jobs=jobs, scheduler=scheduler, resume=resume, batch=batch,
        runner=runner, progress=progress, plot_files=plot_files, announce=announce, warn=warn, t0=t0))


def in_locked_dir(out_dir: str, body):
    """Create ``out_dir`` if needed, hold its lock while ``body()`` runs, and return what it returns.
    A body that fails before writing anything (e.g. an unreachable Dask scheduler) leaves nothing
    behind: not a directory holding only the lock.  Sweeps and atlases both run this way."""
    created = not os.path.exists(out_dir)
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as e:
        raise InputError(f"cannot create output directory {out_dir}: {e.strerror or e}") from None
    if not os.access(out_dir, os.W_OK | os.X_OK):
        raise InputError(f"output directory {out_dir} is not writable")
    lock_path = os.path.join(out_dir, ".lock")
    new_lock = not os.path.exists(lock_path)
    lock = _lock(out_dir)
    try:
        return body()
    except BaseException:
        if new_lock and os.listdir(out_dir) == [".lock"]:
            try:
                os.unlink(lock_path)
                if created:
                    os.rmdir(out_dir)
            except OSError:
                pass
        raise
    finally:
        os.close(lock)


def _lock(out_dir: str) -> int:
    """An exclusive lock on DIR/.lock for the sweep's lifetime: two sweeps never share a journal."""
    import fcntl

    path = os.path.join(out_dir, ".lock")
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as e:
        raise InputError(f"cannot write in {out_dir}: {e.strerror or e}") from None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        raise InputError(f"another tloss sweep is running in {out_dir}") from None
    return fd


def _short(v, n: int = 40) -> str:
    if v is None:
        return "(the scenario's)"
    if isinstance(v, list) and v and all(isinstance(x, str) for x in v):
        text = ",".join(v)
    else:
        text = json.dumps(v, sort_keys=True) if not isinstance(v, str) else v
    return text if len(text) <= n else text[:n - 3] + "..."


def config_changes(old_manifest: dict, plan: Plan) -> str:
    """What differs between a sweep's manifest and a new plan, in words: the sweep parameters that
    changed ('seeds 1 -> 2, tloss_grid 0,10 -> 0,20'), else the model's data files, else the runs'
    resolved configurations (a scenario file or the program data behind it changed)."""
    was = old_manifest.get("sweep") if isinstance(old_manifest.get("sweep"), dict) else {}
    now = plan.spec.params()
    changed = [f"{k} {_short(was.get(k))} -> {_short(now.get(k))}" for k in sorted(set(was) | set(now))
               if was.get(k) != now.get(k)]
    if changed:
        return "changed: " + ", ".join(changed)
    if old_manifest.get("model_data_hash") not in (None, fingerprint("data")):
        return "changed: the model's data files (cost table, machine constants, revisions or padloads)"
    return "changed: the runs' configurations (the scenario file, or data it names)"


@dataclass
class Prepared:
    """A sweep directory made ready to run: its manifest (not yet written), the journal's entries so
    far, the runs still to do."""
    plan: Plan
    out_dir: str
    manifest: dict
    entries: list
    done: set
    todo: list

    @property
    def manifest_path(self) -> str:
        return os.path.join(self.out_dir, MANIFEST)

    @property
    def journal_path(self) -> str:
        return os.path.join(self.out_dir, JOURNAL)


def prepare(plan: Plan, out_dir: str, *, resume: bool, warn=None) -> Prepared:
    """Check `out_dir` for `plan` (a sweep there needs `resume` and the same configuration hash),
    repair a torn journal line and list the runs still to do.  Writes nothing but the repair."""
    mpath, jpath = os.path.join(out_dir, MANIFEST), os.path.join(out_dir, JOURNAL)
    existing = os.path.exists(mpath) or os.path.exists(jpath)
    if existing and not resume:
        raise InputError(f"{out_dir} already holds a sweep: pass --resume to finish it, "
                         "or choose another --out")
    if existing:
        if not os.path.exists(mpath):
            raise InputError(f"{out_dir} has a journal but no manifest: not resumable")
        old = _load_manifest(mpath)
        if old.get("config_hash") != plan.config_hash:
            raise InputError(f"the sweep configuration changed since {out_dir} was started "
                             f"({config_changes(old, plan)}; config {str(old.get('config_hash', '?'))[:19]} "
                             f"!= {plan.config_hash[:19]}); refusing to resume")
    entries = read_journal(jpath, repair=True)
    known = {r["run_id"] for r in plan.runs}
    done = {e["run_id"] for e in entries if e.get("status") == "ok" and e["run_id"] in known}
    if existing and done and warn and old.get("model_code_hash") not in (None, fingerprint("code")):
        # (a directory with no run done yet has nothing that could differ: no warning)
        warn(f"the emulator's code changed since {out_dir} was started: runs done before and "
             "after this resume may differ")
    todo = [r for r in plan.runs if r["run_id"] not in done]
    manifest = {
        "format": FORMAT, "config_hash": plan.config_hash, "sweep": plan.spec.params(),
        "seed_rule": "int.from_bytes(sha256(b'lgc-tloss/seed/<sweep_seed>/<replicate>')[:4], 'big')",
        "runs": [{k: r[k] for k in ("run_id", "tloss_percent", "onset_s", "replicate", "seed") if k in r}
                 for r in plan.runs],
        "versions": _versions(), "status": "running",
        "model_data_hash": fingerprint("data"), "model_code_hash": fingerprint("code"),
        "files": {"journal": JOURNAL, "parquet": "results.parquet", "csv": "results.csv",
                  "regime": "regime.json", "plot": ["regime.png", "regime.svg"]},
    }
    return Prepared(plan, out_dir, manifest, entries, done, todo)


def write_manifest(prep: Prepared) -> None:
    try:
        write_text(prep.manifest_path, json.dumps(prep.manifest, indent=1, sort_keys=True) + "\n")
    except OSError as e:
        raise InputError(f"cannot write {prep.manifest_path}: {e.strerror or e}") from None


def _run_locked(plan, out_dir, *, executor, jobs, scheduler, resume, batch, runner, progress,
                plot_files, announce, warn, t0):
    prep = prepare(plan, out_dir, resume=resume, warn=warn)
    jpath, manifest, entries, done, todo = prep.journal_path, prep.manifest, prep.entries, prep.done, prep.todo
    ran = failed = 0
    interrupted = False
    engine = Engine(executor if todo else "serial", jobs, scheduler, runner)
    with engine:
        write_manifest(prep)
        workers = engine.workers
        bs = batch or batch_size(len(todo), workers, executor)
        batches = [[(r["run_id"], plan.configs[r["run_id"]]) for r in todo[i:i + bs]]
                   for i in range(0, len(todo), bs)]
        if announce:
            announce(len(todo), len(done), workers)
        if progress:
            progress.start(len(plan.runs), len(done))
        try:
            with open(jpath, "a", encoding="utf-8") as jf:
                for got in engine.map(batches):
                    append_journal(jf, got)
                    entries.extend(got)
                    ran += len(got)
                    failed += sum(1 for e in got if e["status"] != "ok")
                    if progress:
                        progress.advance(len(got))
        except KeyboardInterrupt:
            interrupted = True
        finally:
            if progress:
                progress.stop()
    wall = time.perf_counter() - t0
    if interrupted:
        return Outcome(out_dir, plan, [], {}, ran, len(done), failed, wall, interrupted=True)
    return finish(plan, out_dir, entries, manifest, ran=ran, skipped=len(done), wall=wall,
                  executor=executor, jobs=workers, plot_files=plot_files)


def finish(plan, out_dir, entries, manifest, *, ran, skipped, wall, executor, jobs, plot_files=()):
    last = {}
    for e in entries:
        last[e["run_id"]] = e
    rows = [results.make_row(r, last.get(r["run_id"])) for r in plan.runs]
    for row, r in zip(rows, plan.runs):
        if "onset_s" in r:
            row["onset_s"] = float(r["onset_s"])
    order = sorted(range(len(rows)), key=lambda i: (Decimal(plan.runs[i]["tloss_percent"]),
                                                    Decimal(plan.runs[i].get("onset_s") or 0),
                                                    plan.runs[i]["replicate"]))
    rows = [rows[i] for i in order]
    results.write_parquet(os.path.join(out_dir, "results.parquet"), rows)
    results.write_csv(os.path.join(out_dir, "results.csv"), rows)
    reg = regime_mod.regime(rows)
    write_text(os.path.join(out_dir, "regime.json"), json.dumps(reg, indent=1, sort_keys=True) + "\n")
    from . import plot
    title = f"{plan.runs[0].get('scenario') or plan.spec.scenario} / {plan.runs[0].get('program') or plan.spec.program}"
    plot.plot_regime(reg, [os.path.join(out_dir, "regime.png"), os.path.join(out_dir, "regime.svg"),
                           *plot_files], title=title, rows=rows)
    n_ok = sum(1 for r in rows if r["status"] == "ok")
    ran_wall = sum(float(e.get("wall_s") or 0) for e in entries)
    ran_cpu = sum(float(e.get("cpu_s") or 0) for e in entries)
    manifest = dict(manifest)
    manifest["status"] = "complete" if n_ok == len(rows) else "incomplete"
    manifest["counts"] = {"runs": len(rows), "ok": n_ok, "failed": len(rows) - n_ok,
                          "ran_this_time": ran, "skipped_as_done": skipped}
    manifest["timing"] = {"executor": executor, "workers": jobs, "wall_s": round(wall, 3),
                          "runs_per_s": round(ran / wall, 3) if wall > 0 and ran else None,
                          "run_wall_s_total": round(ran_wall, 3), "run_cpu_s_total": round(ran_cpu, 3)}
    write_text(os.path.join(out_dir, MANIFEST), json.dumps(manifest, indent=1, sort_keys=True) + "\n")
    return Outcome(out_dir, plan, rows, reg, ran, skipped, len(rows) - n_ok, wall)
