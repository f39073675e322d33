"""`tloss study atlas`: the TLOSS atlas, every revision x scenario x TLOSS level x onset phase, as one
resumable study on Dask (issue 14).

The atlas is many sweeps run as one: one *cell* per (revision, scenario), each an ordinary sweep
(``tloss.sweep``: plan, manifest, journal, results, regime table and plot) in its own directory,
all of whose runs go through one ``tloss.sweep.Engine`` (a Dask LocalCluster by default, a running
scheduler with ``scheduler``, or the process pool / serial executor), so the workers stay busy
across cells.  Default coverage: every revision, the scenarios of ``DEFAULT_SCENARIOS`` that exist
(a missing one is skipped with a note; one named explicitly must exist), TLOSS 0 to 60 % in steps
of 0.25 %, 8 onset phases over the first whole 2-s guidance cycle, 2 s to 4 s (``tloss.sweep``
Phases): 6 x 4 x 241 x 8 =
46,272 runs with the six revisions and four scenarios of this tree.

Files in the output directory:

- ``atlas.json``: ``format``, ``config_hash`` (sha256 of the atlas parameters and every cell's sweep
  config hash), ``atlas`` (the parameters), ``cells`` [{revision, scenario, dir, runs, config_hash}],
  ``skipped`` (default scenarios not in the tree), ``status`` and, once finished, ``counts``,
  ``timing`` and the ``summary``;
- ``<REVISION>/<scenario>/``: the cell's sweep directory (``manifest.json``, ``journal.jsonl``,
  ``results.parquet``, ``results.csv``, ``regime.json``, ``regime.txt``, ``regime.png``/``.svg``);
- ``atlas.parquet``: every run of every cell, one row each (tloss.results schema, with ``onset_s``);
- ``summary.txt`` / ``summary.json``: per cell the pooled thresholds (``tloss.regime``: the lowest
  level at which some phase / every phase shows an omission, a 01466, a restart, lock-out) and the first
  level of every alarm code raised (``tloss.regime.first_alarms``); ``summary.json`` keeps full precision;
- ``atlas.png`` / ``atlas.svg``: those thresholds, one row per cell.

A resumed atlas submits its cells' remaining runs shortest expected time first (``cell_order``: from the
wall time of the runs already journalled), so that a stop leaves as many whole cells as it can.  A cell's
own files are written as soon as its last run is in (not only when the whole atlas ends), and
until the atlas is finished ``summary.txt`` holds the cells complete so far under a first line that says
``PARTIAL`` (``summary.json``, ``atlas.parquet`` and the plot come with the whole atlas).  A resume
first (re)writes the files of the cells already complete.

Resuming (``resume=True``, `--resume`): the same parameters give the same configuration hash (a
different one is refused, naming what changed); every cell's journal says which runs are done, and
only the others run.  Runs are journalled by the process that submitted them, as their batch comes
back, so a worker that dies in the middle of a batch loses nothing: Dask runs the batch again on
another worker, and its entries are written once, when it completes.  Batches that still fail for
the worker's sake (``worker failure``) are submitted again, up to ``WORKER_RETRIES`` rounds.
"""
from __future__ import annotations

import hashlib
import importlib
import json
import os
import time
from dataclasses import dataclass, field
from decimal import Decimal

from . import regime as regime_mod
from . import results, sweep
from .atomic import write_text
from .errors import InputError
from .grid import fmt, parse_grid

__all__ = ["DEFAULT_SCENARIOS", "AtlasSpec", "plan_atlas", "run_atlas", "summary_table", "cell_order"]

FORMAT = "lgc-tloss-atlas/1"
ATLAS = "atlas.json"
DEFAULT_SCENARIOS = ("hover-lr-bypassed", "hover-lr-on", "hover-disturbed", "apollo13-p66")
"""The atlas's scenarios (issue 14); those not in the tree yet are skipped with a note."""
WORKER_RETRIES = 2
"""Rounds of resubmission of batches lost to a worker failure (not of runs that fail by themselves)."""


@dataclass
class AtlasSpec:
    """What the atlas covers.  ``revisions`` / ``scenarios`` None: every revision / the default
    scenarios that exist."""
    revisions: list[str] | None = None
    scenarios: list[str] | None = None
    max_tloss: Decimal = Decimal("60")
    step: Decimal = Decimal("0.25")
    phases: int = 8
    seeds: int = 1
    sweep_seed: int = 0
    sets: list | None = None

    def grid(self) -> list[Decimal]:
        return parse_grid(f"0:{fmt(self.max_tloss)}:{fmt(self.step)}")

    def params(self, revisions: list[str], scenarios: list[str]) -> dict:
        p = {"revisions": revisions, "scenarios": scenarios, "max_tloss": fmt(self.max_tloss),
             "step": fmt(self.step), "phases": self.phases, "seeds": self.seeds,
             "sweep_seed": self.sweep_seed}
        if self.sets:
            p["sets"] = [[k, v] for k, v in self.sets]
        return p


@dataclass
class Cell:
    revision: str
    scenario: str
    dir: str                   # relative to the atlas directory
    plan: sweep.Plan


@dataclass
class AtlasPlan:
    spec: AtlasSpec
    params: dict
    cells: list[Cell]
    skipped: list[str]
    config_hash: str
    runner: str = sweep.DEFAULT_RUNNER

    @property
    def runs(self) -> int:
        return sum(len(c.plan.runs) for c in self.cells)


def _catalogue(runner: str):
    """The module of `runner` ('module:function'): its build_config, scenarios() and programs()."""
    mod = importlib.import_module(runner.partition(":")[0])
    for name in ("build_config", "scenarios", "programs"):
        if not hasattr(mod, name):
            raise InputError(f"runner module {mod.__name__} has no {name}()")
    return mod


def _cell_dir(name: str) -> str:
    base = os.path.basename(name)
    base = base[:-5] if base.endswith(".toml") else base
    return "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in base) or "scenario"


def plan_atlas(spec: AtlasSpec, runner: str = sweep.DEFAULT_RUNNER, note=None) -> AtlasPlan:
    """Resolve the atlas: its revisions and scenarios (InputError for an unknown one named
    explicitly; `note(text)` for a default scenario skipped), and every cell's sweep plan."""
    cat = _catalogue(runner)
    programs = [n for n, _ in cat.programs()]
    known = [n for n, _ in cat.scenarios()]
    if spec.revisions is None:
        revs = programs
    else:
        revs = list(dict.fromkeys(spec.revisions))
        for r in revs:
            if r not in programs:
                raise InputError(f"--revisions: unknown revision {r!r} (known: {', '.join(programs)})")
    if not revs:
        raise InputError("--revisions: no revision given")
    skipped = []
    if spec.scenarios is None:
        scens = [s for s in DEFAULT_SCENARIOS if s in known]
        skipped = [s for s in DEFAULT_SCENARIOS if s not in known]
        if skipped and note:
            note(f"skipping the default scenario(s) not in this tree: {', '.join(skipped)} "
                 f"(atlas of {', '.join(scens) or 'none'})")
        if not scens:
            raise InputError(f"none of the default scenarios exists ({', '.join(DEFAULT_SCENARIOS)}); "
                             "name some with --scenarios")
    else:
        scens = list(dict.fromkeys(spec.scenarios))
        if not scens:
            raise InputError("--scenarios: no scenario given")
        for s in scens:
            if s not in known and not os.path.isfile(s):
                raise InputError(f"--scenarios: no scenario {s!r} in this tree (built in: {', '.join(known)})")
    if spec.phases < 1:
        raise InputError("--phases must be at least 1")
    grid = spec.grid()
    cells, dirs = [], set()
    for rev in revs:
        for sc in scens:
            sp = sweep.Spec(scenario=sc, program=rev, grid=grid, seeds=spec.seeds, sweep_seed=spec.sweep_seed,
                            sets=spec.sets, phases=spec.phases)
            try:
                plan = sweep.make_plan(sp, build_config=cat.build_config)
            except InputError as e:
                raise InputError(f"{rev} / {sc}: {e}") from None
            d = os.path.join(rev, _cell_dir(sc))
            if d in dirs:
                raise InputError(f"--scenarios: two scenarios share the directory name {_cell_dir(sc)!r}")
            dirs.add(d)
            cells.append(Cell(rev, sc, d, plan))
    params = spec.params(revs, scens)
    h = hashlib.sha256(sweep.canonical({"format": FORMAT, "atlas": params}).encode())
    for c in cells:
        h.update(f"\n{c.dir}={c.plan.config_hash}".encode())
    return AtlasPlan(spec, params, cells, skipped, "sha256:" + h.hexdigest(), runner)


@dataclass
class AtlasOutcome:
    out_dir: str
    plan: AtlasPlan
    summary: list[dict]
    ran: int
    skipped: int
    failed: int
    wall_s: float
    interrupted: bool = False
    regimes: dict = field(default_factory=dict)


def _load_atlas(path: str) -> dict:
    try:
        with open(path, encoding="utf-8") as f:
            m = json.load(f)
        if not isinstance(m, dict) or m.get("format") != FORMAT:
            raise ValueError("not an atlas manifest")
        return m
    except (OSError, ValueError) as e:
        raise InputError(f"{path}: unreadable atlas manifest ({e})") from None


def _changes(old: dict, plan: AtlasPlan) -> str:
    was = old.get("atlas") if isinstance(old.get("atlas"), dict) else {}
    now = plan.params
    diff = [f"{k} {sweep._short(was.get(k))} -> {sweep._short(now.get(k))}"
            for k in sorted(set(was) | set(now)) if was.get(k) != now.get(k)]
    return "changed: " + ", ".join(diff) if diff else "changed: the runs' configurations or the model's data"


def run_atlas(plan: AtlasPlan, out_dir: str, *, executor: str = "dask", jobs: int = 1,
              scheduler: str | None = None, resume: bool = False, batch: int | None = None,
              progress=None, announce=None, warn=None) -> AtlasOutcome:
    """Run (or finish, with `resume`) the atlas into `out_dir`; see the module's docstring."""
    t0 = time.perf_counter()
    return sweep.in_locked_dir(out_dir, lambda: _run_locked(
        plan, out_dir, executor=executor, jobs=jobs, scheduler=scheduler, resume=resume, batch=batch,
        progress=progress, announce=announce, warn=warn, t0=t0))


def _run_locked(plan, out_dir, *, executor, jobs, scheduler, resume, batch, progress, announce, warn, t0):
    apath = os.path.join(out_dir, ATLAS)
    if os.path.exists(apath):
        if not resume:
            raise InputError(f"{out_dir} already holds an atlas: pass --resume to finish it, or choose another --out")
        old = _load_atlas(apath)
        if old.get("config_hash") != plan.config_hash:
            raise InputError(f"the atlas configuration changed since {out_dir} was started ({_changes(old, plan)}); "
                             "refusing to resume")
    elif resume:
        raise InputError(f"--resume: {out_dir} holds no atlas to finish (no {ATLAS}); drop --resume to start one")
    preps = []
    for c in plan.cells:
        d = os.path.join(out_dir, c.dir)
        if os.path.exists(os.path.join(d, sweep.MANIFEST)) and not resume:
            raise InputError(f"{d} already holds a sweep: pass --resume")
        preps.append(sweep.prepare(c.plan, d, resume=True, warn=warn))
    owner = {}
    for i, p in enumerate(preps):
        for r in p.todo:
            owner[r["run_id"]] = i
    todo = sum(len(p.todo) for p in preps)
    done = sum(len(p.done) for p in preps)
    manifest = {"format": FORMAT, "config_hash": plan.config_hash, "atlas": plan.params,
                "cells": [{"revision": c.revision, "scenario": c.scenario, "dir": c.dir, "runs": len(c.plan.runs),
                           "config_hash": c.plan.config_hash} for c in plan.cells],
                "skipped": plan.skipped, "status": "running", "versions": sweep._versions()}
    ran = failed = 0
    interrupted = False
    engine = sweep.Engine(executor if todo else "serial", jobs, scheduler, plan.runner)
    with engine:
        write_text(apath, json.dumps(manifest, indent=1, sort_keys=True) + "\n")     # first: resumable from here
        for c, p in zip(plan.cells, preps):
            os.makedirs(os.path.join(out_dir, c.dir), exist_ok=True)
            sweep.write_manifest(p)
        workers = engine.workers
        bs = batch or sweep.batch_size(todo, workers, executor)
        if announce:
            announce(todo, done, workers)
        ok_ids = [set(p.done) for p in preps]
        finished: dict[int, tuple] = {}        # cell index -> (sweep outcome, summary entry), this process

        def cell_done(i: int) -> None:
            # every run of cell i is in: its tables now (not only when the whole atlas ends), and the
            # summary of the cells finished so far
            finished[i] = _finish_cell(plan.cells[i], out_dir, preps[i], wall=time.perf_counter() - t0,
                                       executor=executor, workers=workers)
            if len(finished) < len(plan.cells):
                _write_partial_summary(out_dir, plan, finished)

        for i, c in enumerate(plan.cells):      # complete before this process (a resume): tabulated first
            if len(ok_ids[i]) == len(c.plan.runs):
                cell_done(i)
        if progress:
            progress.start(plan.runs, done)
        files = []
        try:
            files = [open(p.journal_path, "a", encoding="utf-8") for p in preps]
            pending = [(r["run_id"], i) for i in cell_order(plan, preps) for r in preps[i].todo]
            for _ in range(1 + WORKER_RETRIES):
                if not pending:
                    break
                batches = []
                for i in range(0, len(pending), bs):       # a batch holds runs of one cell only
                    chunk = pending[i:i + bs]
                    by = {}
                    for rid, cell in chunk:
                        by.setdefault(cell, []).append((rid, plan.cells[cell].plan.configs[rid]))
                    batches += list(by.values())
                lost = []
                for got in engine.map(batches):
                    cell = owner[got[0]["run_id"]]
                    sweep.append_journal(files[cell], got)
                    preps[cell].entries.extend(got)
                    ran += len(got)
                    for e in got:
                        if e["status"] != "ok" and str(e.get("error", "")).startswith("worker failure"):
                            lost.append((e["run_id"], cell))
                    failed += sum(1 for e in got if e["status"] != "ok")
                    ok_ids[cell].update(e["run_id"] for e in got if e["status"] == "ok")
                    if cell not in finished and len(ok_ids[cell]) == len(plan.cells[cell].plan.runs):
                        cell_done(cell)
                    if progress:
                        progress.advance(sum(1 for e in got if e["status"] == "ok"))
                pending = lost
        except KeyboardInterrupt:
            interrupted = True
        finally:
            for f in files:
                f.close()
            if progress:
                progress.stop()
    wall = time.perf_counter() - t0
    if interrupted:
        return AtlasOutcome(out_dir, plan, [], ran, done, failed, wall, interrupted=True)
    return _finish(plan, out_dir, preps, manifest, ran=ran, skipped=done, wall=wall, executor=executor,
                   workers=workers, finished=finished)


def cell_order(plan: AtlasPlan, preps: list) -> list[int]:
    """The order in which the cells' remaining runs are submitted: shortest expected remaining time first,
    so that an atlas stopped part-way has as many whole cells (and tables) as it can.  A cell's expected
    time is its remaining runs times the mean ``wall_s`` of the runs in its journal, or, with none yet, of
    the runs of the same scenario in the other cells' journals; cells with no estimate at all keep the
    plan's order, after the others (a new atlas: the plan's order throughout)."""
    own: dict[int, float] = {}
    by_scenario: dict[str, list[float]] = {}
    for i, (c, p) in enumerate(zip(plan.cells, preps)):
        walls = [float(e["wall_s"]) for e in p.entries if e.get("status") == "ok" and e.get("wall_s") is not None]
        if walls:
            own[i] = sum(walls) / len(walls)
            by_scenario.setdefault(c.scenario, []).extend(walls)
    known, unknown = [], []
    for i, (c, p) in enumerate(zip(plan.cells, preps)):
        if not p.todo:
            continue
        mean = own.get(i)
        if mean is None and by_scenario.get(c.scenario):
            ws = by_scenario[c.scenario]
            mean = sum(ws) / len(ws)
        if mean is None:
            unknown.append(i)
        else:
            known.append((len(p.todo) * mean, i))
    return [i for _, i in sorted(known)] + unknown


def _finish_cell(c, out_dir, p, *, wall, executor, workers) -> tuple:
    """Write cell `c`'s sweep files (results, regime table and plot, its manifest) from its journal
    entries; (the sweep outcome, the cell's summary entry)."""
    from .regime import render

    d = os.path.join(out_dir, c.dir)
    mine = {r["run_id"] for r in p.todo}
    ran_here = sum(1 for e in p.entries if e["run_id"] in mine)
    res = sweep.finish(c.plan, d, p.entries, p.manifest, ran=ran_here, skipped=len(p.done), wall=wall,
                       executor=executor, jobs=workers)
    title = f"regime table: {c.scenario} / {c.revision}, {len(c.plan.runs)} runs, config {c.plan.config_hash[:19]}"
    write_text(os.path.join(d, "regime.txt"), render(res.regime, title=title))
    n_ok = sum(1 for r in res.rows if r["status"] == "ok")
    entry = {"revision": c.revision, "scenario": c.scenario, "dir": c.dir, "runs": len(res.rows),
             "ok": n_ok, "failed": len(res.rows) - n_ok, "pooled": res.regime["thresholds"]["pooled"],
             "thresholds": {k: v for k, v in res.regime["thresholds"].items() if k != "pooled"},
             "first_alarms": regime_mod.first_alarms(res.rows)}
    return res, entry


def _write_partial_summary(out_dir: str, plan: AtlasPlan, finished: dict) -> None:
    """summary.txt while the atlas is not finished: the cells whose runs are all in, said to be partial
    (summary.json, the plot and atlas.parquet come only with the whole atlas)."""
    done = [finished[i][1] for i in sorted(finished)]
    head = (f"PARTIAL: {len(done)} of {len(plan.cells)} cells complete; the atlas is not finished "
            "(running, or interrupted: finish it with --resume)\n")
    write_text(os.path.join(out_dir, "summary.txt"), head + summary_table(done, plan))


def _finish(plan, out_dir, preps, manifest, *, ran, skipped, wall, executor, workers,
            finished=None) -> AtlasOutcome:
    finished = finished or {}
    all_rows, summary, regimes = [], [], {}
    for i, (c, p) in enumerate(zip(plan.cells, preps)):
        res, entry = finished[i] if i in finished else _finish_cell(c, out_dir, p, wall=wall, executor=executor,
                                                                    workers=workers)
        all_rows += res.rows
        regimes[c.dir] = res.regime
        summary.append(entry)
    results.write_parquet(os.path.join(out_dir, "atlas.parquet"), all_rows)
    write_text(os.path.join(out_dir, "summary.json"), json.dumps(summary, indent=1, sort_keys=True) + "\n")
    write_text(os.path.join(out_dir, "summary.txt"), summary_table(summary, plan))
    plot_summary(summary, [os.path.join(out_dir, "atlas.png"), os.path.join(out_dir, "atlas.svg")],
                 top=float(plan.spec.max_tloss))
    n = sum(s["runs"] for s in summary)
    n_ok = sum(s["ok"] for s in summary)
    manifest = dict(manifest)
    manifest["status"] = "complete" if n_ok == n else "incomplete"
    manifest["counts"] = {"runs": n, "ok": n_ok, "failed": n - n_ok, "ran_this_time": ran, "skipped_as_done": skipped}
    manifest["timing"] = {"executor": executor, "workers": workers, "wall_s": round(wall, 3),
                          "runs_per_s": round(ran / wall, 3) if wall > 0 and ran else None}
    manifest["summary"] = "summary.json"
    write_text(os.path.join(out_dir, ATLAS), json.dumps(manifest, indent=1, sort_keys=True) + "\n")
    return AtlasOutcome(out_dir, plan, summary, ran, skipped, n - n_ok, wall, regimes=regimes)


CONDITION_WORDS = (("omission", "omission"), ("01466", "01466"), ("restart", "restart"), ("lockout", "lock-out"))


def _band(b: dict) -> str:
    def p(x):
        return "-" if x is None else f"{x:.2f}".rstrip("0").rstrip(".")
    return f"{p(b.get('any'))}/{p(b.get('all'))}"


def summary_table(summary: list[dict], plan: AtlasPlan | None = None) -> str:
    """The atlas summary for people: per cell (revision, scenario) and condition, the lowest TLOSS %
    at which some phase / every phase shows it ('-': not in the grid)."""
    w_r = max([len("revision")] + [len(s["revision"]) for s in summary])
    w_s = max([len("scenario")] + [len(s["scenario"]) for s in summary])
    lines = []
    if plan is not None:
        p = plan.params
        lines.append(f"TLOSS atlas: {len(plan.cells)} cells, {plan.runs} runs (TLOSS 0..{p['max_tloss']} % step "
                     f"{p['step']} %, {p['phases']} onset phases, {p['seeds']} seed(s)), config {plan.config_hash[:19]}")
        if plan.skipped:
            lines.append(f"skipped (not in this tree): {', '.join(plan.skipped)}")
    hdr = f"{'revision':<{w_r}}  {'scenario':<{w_s}}  {'runs':>6} {'failed':>6}  " + "  ".join(
        f"{label:>13}" for _, label in CONDITION_WORDS)
    lines += [hdr, "-" * len(hdr)]
    for s in summary:
        cells = "  ".join(f"{_band(s['pooled'][key]):>13}" for key, _ in CONDITION_WORDS)
        lines.append(f"{s['revision']:<{w_r}}  {s['scenario']:<{w_s}}  {s['runs']:>6} {s['failed']:>6}  {cells}")
    lines.append("")
    lines.append("each cell: the lowest TLOSS % at which some onset phase / every onset phase shows it")
    lines.append("(pooled over the phases and seeds of a level; '-': not reached in the grid);")
    lines.append("lock-out: every lateness test of the run was an omission; restart: a software restart")
    if any(s.get("first_alarms") for s in summary):
        lines.append("")
        lines.append("first alarms: each code raised, from the lowest TLOSS % at which some run raises it")
        lines.append("(some phase / every phase, %)")
        for s in summary:
            fa = s.get("first_alarms") or {}
            text = ", ".join(f"{code} {_band(b)}" for code, b in fa.items()) or "none"
            lines.append(f"  {s['revision']:<{w_r}}  {s['scenario']:<{w_s}}  {text}")
    return "\n".join(lines) + "\n"


def plot_summary(summary: list[dict], paths: list[str], top: float | None = None) -> list[str]:
    """atlas.png: one row per cell; for each condition a bar from the lowest TLOSS at which some
    phase shows it to the lowest at which every phase does (dotted to the grid's top when never all)."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    from .plot import save_figure, targets

    colors = {"omission": "tab:red", "01466": "tab:blue", "restart": "tab:purple", "lockout": "black"}
    if top is None:
        top = max([v for s in summary for b in s["pooled"].values() for v in b.values() if v is not None] or [1.0])
    with matplotlib.rc_context({"svg.hashsalt": "lgc-tloss", "font.size": 8}):
        fig, ax = plt.subplots(figsize=(8, 1.2 + 0.45 * len(summary)), dpi=100)
        for i, s in enumerate(summary):
            for k, (key, label) in enumerate(CONDITION_WORDS):
                b = s["pooled"][key]
                if b.get("any") is None:
                    continue
                y = i + (k - 1.5) * 0.18
                end = b["all"] if b.get("all") is not None else top
                ax.plot([b["any"], end], [y, y], color=colors[key], lw=3 if b.get("all") is not None else 1.5,
                        ls="-" if b.get("all") is not None else ":", label=label)
                ax.plot([b["any"]], [y], "|", color=colors[key], ms=8)
        ax.set_yticks(range(len(summary)), [f"{s['revision']} / {s['scenario']}" for s in summary])
        ax.set_ylim(len(summary) - 0.5, -0.5)
        ax.set_xlim(0, top)
        ax.set_xlabel("TLOSS (% of processor time stolen): from some onset phase to every onset phase")
        handles, labels = ax.get_legend_handles_labels()
        seen = {}
        for h, lab in zip(handles, labels):
            seen.setdefault(lab, h)
        ax.legend(seen.values(), seen.keys(), loc="lower right", fontsize=7, frameon=False)
        ax.grid(alpha=0.3, axis="x")
        ax.set_title("TLOSS atlas: pooled thresholds over onset phases")
        fig.tight_layout()
        try:
            return save_figure(fig, [t for p in paths for t in targets(p)])
        finally:
            plt.close(fig)
