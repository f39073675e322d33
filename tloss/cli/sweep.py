"""`tloss sweep`: a TLOSS sweep and its regime table."""
from __future__ import annotations

import os
import sys

from ..errors import InputError
from .common import Formatter, _check_dir, _dump, _int, _out, _pos_int, _scenario_args, _scenario_tloss, _sets, add_phase_option, add_set_option, tloss_words, previous_parameters

__all__ = ['SWEEP_DEFAULTS', 'cmd_sweep']


SWEEP_DEFAULTS = {"tloss": "0:60:1", "seeds": 1, "seed": 0}


def _sweep_defaults(args) -> None:
    """Fill the sweep parameters not given.  With --resume and an existing manifest in --out they
    come from the manifest (so `tloss sweep --out DIR --resume` finishes DIR's sweep); otherwise
    from SWEEP_DEFAULTS.  Parameters given explicitly are kept: if they differ from the sweep in
    DIR, the configuration hash differs and the resume is refused."""
    from ..sweep import MANIFEST

    prev = previous_parameters(args, MANIFEST, "sweep")      # (run_sweep reports an unreadable manifest)
    if prev is not None:
        if args.scenario is None:
            args.scenario = prev.get("scenario")
        if args.program is None:
            args.program = prev.get("program")
        if args.tloss is None and prev.get("tloss_grid"):
            args.tloss = ",".join(str(x) for x in prev["tloss_grid"])
        if args.seeds is None and isinstance(prev.get("seeds"), int):
            args.seeds = prev["seeds"]
        if args.seed is None and isinstance(prev.get("sweep_seed"), int):
            args.seed = prev["sweep_seed"]
        if args.job_cost_scale is None and isinstance(prev.get("job_cost_scale"), (int, float)):
            args.job_cost_scale = prev["job_cost_scale"]
        if not args.sets and isinstance(prev.get("sets"), list):
            args.sets = [tuple(kv) for kv in prev["sets"]]
        if args.phases is None and isinstance(prev.get("phases"), int):
            args.phases = prev["phases"]
        if args.phase is None and isinstance(prev.get("phase_s"), str):
            args.phase = float(prev["phase_s"])
    for k, v in SWEEP_DEFAULTS.items():
        if getattr(args, k) is None:
            setattr(args, k, v)


def cmd_sweep(args) -> int:
    from decimal import Decimal

    from .. import plot, sweep
    from ..grid import parse_grid
    from ..progress import RichProgress
    from ..regime import render

    if args.out == "-":
        raise InputError("--out -: a sweep writes a directory, not stdout (the regime table goes to stdout)")
    if args.resume and not args.out:
        raise InputError("--resume needs --out DIR, the directory of the sweep to finish")
    if args.resume and not os.path.exists(os.path.join(args.out, sweep.MANIFEST)):
        raise InputError(f"--resume: {args.out} holds no sweep to finish (no {sweep.MANIFEST}); "
                         "drop --resume to start one")
    _sweep_defaults(args)
    grid = parse_grid(args.tloss)
    plot_files = []
    for p in args.plot or []:
        if p == "-":
            raise InputError("--plot -: a plot is written to a file (.png, .svg, .pdf), not stdout")
        plot_files += [t for t, _ in plot.targets(p)]
    for t in plot_files:          # before any run: a sweep must not run for an hour, then refuse its plot
        if os.path.isdir(t):
            raise InputError(f"cannot write {t}: Is a directory")
        _check_dir(t)
    spec = sweep.Spec(scenario=args.scenario, program=args.program, grid=grid, seeds=args.seeds,
                      job_cost_scale=args.job_cost_scale,
                      sweep_seed=args.seed, sets=_sets(args), phases=args.phases,
                      phase_s=None if args.phase is None else Decimal(repr(args.phase)))
    plan = sweep.make_plan(spec)
    own = _scenario_tloss(args.scenario, spec.sets)
    if own is not None:
        print(f"tloss sweep: note: every run of the sweep has a constant TLOSS from --tloss, in place of the "
              f"scenario's own TLOSS model ({tloss_words(own)})", file=sys.stderr)
    out = args.out or f"tloss-sweep-{plan.config_hash.split(':')[1][:10]}"
    jobs = args.jobs or os.cpu_count() or 1
    if args.executor == "serial":
        jobs = 1
    if args.scheduler and args.executor != "dask":
        raise InputError("--scheduler needs --executor dask")
    def announce(todo, done, workers):
        per = f" x {args.phases} phases" if args.phases else ""
        print(f"tloss sweep: {len(plan.runs)} runs ({len(grid)} TLOSS levels{per} x {args.seeds} seeds), "
              f"{done} already done, {todo} to run on {args.executor} x {workers}, into {out}",
              file=sys.stderr)

    res = sweep.run_sweep(plan, out, executor=args.executor, jobs=jobs, scheduler=args.scheduler,
                          resume=args.resume, batch=args.batch, progress=RichProgress(),
                          plot_files=plot_files, announce=announce,
                          warn=lambda m: print(f"tloss sweep: warning: {m}", file=sys.stderr))
    if res.interrupted:
        print(f"tloss sweep: interrupted after {res.skipped + res.ran} of {len(plan.runs)} runs; "
              f"finish it with the same command and --resume --out {out}", file=sys.stderr)
        return 130
    first = plan.runs[0]
    title = (f"regime table: {first.get('scenario') or args.scenario} / {first.get('program') or args.program}, "
             f"{len(plan.runs)} runs ({len(plan.runs) // len(grid)} per level), config {plan.config_hash[:19]}")
    if args.json:
        _out(_dump(res.regime) + "\n")
    else:
        _out(render(res.regime, title=title))
    rate = f", {res.ran / res.wall_s:.2f} runs/s" if res.ran and res.wall_s > 0 else ""
    print(f"tloss sweep: {res.ran} runs done, {res.skipped} already done, {res.failed} failed, "
          f"{res.wall_s:.1f} s{rate}; results in {out}/results.parquet and results.csv", file=sys.stderr)
    if res.failed:
        print(f"tloss sweep: {res.failed} runs failed (see {out}/journal.jsonl); "
              "--resume retries them", file=sys.stderr)
        return 1
    return 0


def _add_sweep(sub) -> None:
    s = sub.add_parser("sweep", help="run a TLOSS sweep and print the regime table",
                       formatter_class=Formatter,
                       description="Run a scenario over a TLOSS grid (and seeds), in parallel, into an\n"
                                   "output directory (manifest.json, journal.jsonl, results.parquet,\n"
                                   "results.csv, regime.json, regime.png/svg); print the regime table.",
                       epilog="examples:\n  tloss sweep                       (0:60:1 on the default scenario)\n"
                              "  tloss sweep --tloss 0:40:2 --seeds 4 --jobs 2 --out s1\n"
                              "  tloss sweep --tloss 5,10,20 --executor serial\n"
                              "  tloss sweep --out s1 --resume     (finish an interrupted sweep)\n"
                              "  tloss sweep --tloss 0:20:10 --executor dask --jobs 2   (a local Dask cluster; "
                              "--scheduler tcp://HOST:8786 uses a running one)\n"
                              "  tloss sweep --tloss 0:30:5 --plot regime          (also writes regime.png and "
                              "regime.svg here)\n"
                              "  tloss sweep --scenario hover-lr-bypassed --set scenario.duration_s=60 --tloss 0:40:10\n"
                              "  tloss sweep --scenario hover-lr-bypassed --set scenario.duration_s=30 --tloss 20,40 "
                              "--phases 4   (TLOSS onsets at 2, 2.5, 3, 3.5 s)\n\n"
                              "A sweep replaces the scenario's TLOSS model by each constant of --tloss (a note\n"
                              "says so when the scenario has a profile, sources or bursts).")
    _scenario_args(s, tloss_help=None)
    add_set_option(s)
    s.add_argument("--tloss", metavar="GRID",
                   help="TLOSS grid in percent: start:stop:step (stop included) or a comma list "
                        "(default 0:60:1)")
    s.add_argument("--seeds", metavar="N", type=_pos_int,
                   help="seeds (replicates) per TLOSS level (default 1)")
    add_phase_option(s)
    s.add_argument("--phases", metavar="N", type=_pos_int,
                   help="TLOSS onsets per level, evenly spaced across one 2-s guidance cycle: onset k is "
                        "B + k x 2 s / N to the nearest tick, B = --phase or the first READACCS (2 s) "
                        "(default: one, the scenario's)")
    s.add_argument("--seed", metavar="N", type=_int,
                   help="the sweep seed from which every run's seed is derived (default 0)")
    s.add_argument("--jobs", metavar="N", type=_pos_int, help="worker processes (default: CPU count)")
    s.add_argument("--executor", choices=("serial", "process", "dask"), default="process",
                   help="where runs execute (default process)")
    s.add_argument("--scheduler", metavar="ADDRESS",
                   help="Dask scheduler address (default: a local cluster of --jobs workers)")
    s.add_argument("--batch", metavar="N", type=_pos_int, help="runs per task (default: automatic)")
    s.add_argument("--out", metavar="DIR", help="output directory (default tloss-sweep-<config hash>)")
    s.add_argument("--resume", action="store_true",
                   help="finish the sweep in --out (its parameters are the defaults): skip runs done, "
                        "refuse if the configuration changed")
    s.add_argument("--plot", metavar="FILE", action="append",
                   help="also write the plot to FILE (.png, .svg, .pdf; no suffix: both .png and .svg)")
    s.add_argument("--json", action="store_true", help="print the regime as one JSON object instead")
    s.set_defaults(func=cmd_sweep)
