"""`tloss study`: the named studies (atlas, memo143)."""
from __future__ import annotations

import argparse
import os
import sys

from ..errors import InputError
from .common import Formatter, Parser, _dump, _int, _out, _pos_int, _sets, add_set_option, previous_parameters

__all__ = ['ATLAS_DEFAULTS', 'cmd_study_atlas', 'cmd_study', 'cmd_study_apollo11']


def _names(s: str) -> list[str]:
    names = [x.strip() for x in s.split(",") if x.strip()]
    if not names:
        raise argparse.ArgumentTypeError(f"{s!r} names nothing (a comma list)")
    return names


def _decimal(s: str):
    from decimal import Decimal, InvalidOperation

    try:
        d = Decimal(s.strip())
    except InvalidOperation:
        raise argparse.ArgumentTypeError(f"{s!r} is not a number") from None
    if not d.is_finite() or d <= 0:
        raise argparse.ArgumentTypeError(f"{s!r} must be a number > 0")
    return d


ATLAS_DEFAULTS = {"max_tloss": "60", "step": "0.25", "phases": 8, "seeds": 1, "seed": 0}


def _atlas_defaults(args) -> None:
    """The atlas parameters not given: from the atlas in --out with --resume, else ATLAS_DEFAULTS."""
    from decimal import Decimal

    from ..atlas import ATLAS

    prev = previous_parameters(args, ATLAS, "atlas")
    if prev is not None:
        for key, name in (("revisions", "revisions"), ("scenarios", "scenarios")):
            if getattr(args, name) is None and isinstance(prev.get(key), list):
                setattr(args, name, prev[key])
        for key in ("max_tloss", "step"):
            if getattr(args, key) is None and isinstance(prev.get(key), str):
                setattr(args, key, Decimal(prev[key]))
        for key, name in (("phases", "phases"), ("seeds", "seeds"), ("sweep_seed", "seed")):
            if getattr(args, name) is None and isinstance(prev.get(key), int):
                setattr(args, name, prev[key])
        if not args.sets and isinstance(prev.get("sets"), list):
            args.sets = [tuple(kv) for kv in prev["sets"]]
    for k, v in ATLAS_DEFAULTS.items():
        if getattr(args, k) is None:
            setattr(args, k, Decimal(v) if isinstance(v, str) else v)


def cmd_study_atlas(args) -> int:
    """`tloss study atlas`: every revision x scenario x TLOSS level x onset phase (tloss.atlas)."""
    from .. import atlas
    from ..progress import RichProgress

    if args.out == "-":
        raise InputError("--out -: an atlas writes a directory, not stdout (the summary goes to stdout)")
    if args.resume and not args.out:
        raise InputError("--resume needs --out DIR, the directory of the atlas to finish")
    if args.scheduler and args.executor != "dask":
        raise InputError("--scheduler needs --executor dask")
    _atlas_defaults(args)
    if args.max_tloss >= 100:
        raise InputError(f"--max-tloss {args.max_tloss} must be below 100")
    spec = atlas.AtlasSpec(revisions=args.revisions, scenarios=args.scenarios, max_tloss=args.max_tloss,
                           step=args.step, phases=args.phases, seeds=args.seeds, sweep_seed=args.seed,
                           sets=_sets(args))
    plan = atlas.plan_atlas(spec, runner=args.runner,
                            note=lambda m: print(f"tloss study atlas: note: {m}", file=sys.stderr))
    out = args.out or f"tloss-atlas-{plan.config_hash.split(':')[1][:10]}"
    jobs = 1 if args.executor == "serial" else (args.jobs or os.cpu_count() or 1)

    def announce(todo, done, workers):
        print(f"tloss study atlas: {plan.runs} runs in {len(plan.cells)} cells (revision x scenario), "
              f"{done} already done, {todo} to run on {args.executor} x {workers}, into {out}", file=sys.stderr)

    res = atlas.run_atlas(plan, out, executor=args.executor, jobs=jobs, scheduler=args.scheduler,
                          resume=args.resume, batch=args.batch, progress=RichProgress("atlas"),
                          announce=announce,
                          warn=lambda m: print(f"tloss study atlas: warning: {m}", file=sys.stderr))
    if res.interrupted:
        partial = os.path.join(out, "summary.txt")
        where = f" (the complete cells' thresholds: {partial})" if os.path.exists(partial) else ""
        print(f"tloss study atlas: interrupted after {res.skipped + res.ran} of {plan.runs} runs; "
              f"finish it with --resume --out {out}{where}", file=sys.stderr)
        return 130
    if args.json:
        _out(_dump({"config_hash": plan.config_hash, "cells": res.summary}) + "\n")
    else:
        _out(atlas.summary_table(res.summary, plan))
    rate = f", {res.ran / res.wall_s:.2f} runs/s" if res.ran and res.wall_s > 0 else ""
    print(f"tloss study atlas: {res.ran} runs done, {res.skipped} already done, {res.failed} failed, "
          f"{res.wall_s:.1f} s{rate}; results in {out}/atlas.parquet, per cell in {out}/<revision>/<scenario>/",
          file=sys.stderr)
    if res.failed:
        print(f"tloss study atlas: {res.failed} runs failed (see the cells' journal.jsonl); --resume retries them",
              file=sys.stderr)
        return 1
    return 0


def _add_study(sub) -> None:
    """`tloss study STUDY`: named studies, one sub-command each (``_add_study_atlas``,
    ``_add_study_memo143``)."""
    st = sub.add_parser("study", help="named studies: atlas (TLOSS at scale, on Dask), memo143, apollo11",
                        formatter_class=Formatter,
                        description="Named studies, one sub-command each: atlas (every revision x scenario x TLOSS\n"
                                    "level x onset phase, many sweeps run as one resumable command on Dask) and\n"
                                    "memo143 (Luminary Memo 143's automatic-P66 oscillation on the machine).",
                        epilog="examples:\n"
                               "  tloss study memo143 --json\n"
                               "  tloss study apollo11 --scenario apollo11-hover-v16n68 --max-tloss 20 --step 10 "
                               "--variants flight,radar-bypassed --set scenario.duration_s=20\n"
                               "  tloss study atlas --revisions LM131R1 --scenarios hover-lr-bypassed --max-tloss 40 "
                               "--step 20 --phases 2 --set scenario.duration_s=10 --jobs 2 --out atlas1\n\n"
                               "`tloss study atlas --help` and `tloss study memo143 --help` say more.")
    studies = st.add_subparsers(dest="study", metavar="STUDY", parser_class=Parser)
    studies.required = True
    _add_study_atlas(studies)
    _add_study_memo143(studies)
    _add_study_apollo11(studies)


def _add_study_atlas(study_subparsers) -> None:
    a = study_subparsers.add_parser(
        "atlas", help="every revision x scenario x TLOSS level x onset phase, on Dask",
        formatter_class=Formatter,
        description="The TLOSS atlas: every program revision, the scenarios hover-lr-bypassed, hover-lr-on,\n"
                    "hover-disturbed and apollo13-p66 (those in this tree; a missing default one is skipped\n"
                    "with a note), TLOSS 0 to 60 % in 0.25 % steps at 8 onset phases over the 2-s cycle:\n"
                    "46,272 runs with the 6 revisions of this tree, on Dask (a local cluster of --jobs workers,\n"
                    "or --scheduler ADDRESS), about 3.4 hours on two cores (docs/atlas.md),\n"
                    "resumable.  Writes atlas.parquet (every run), summary.txt/.json and atlas.png, and per\n"
                    "revision and scenario a sweep directory REVISION/SCENARIO/ with results.parquet,\n"
                    "regime.txt, regime.json and regime.png; prints the summary table.",
        epilog="examples:\n"
               "  tloss study atlas --revisions LM131R1 --scenarios hover-lr-bypassed --max-tloss 40 --step 10 "
               "--phases 2 --set scenario.duration_s=20 --out a1\n"
               "  tloss study atlas --out a1 --resume            (finish an interrupted atlas)\n\n"
               "The whole atlas on a running Dask cluster: tloss study atlas --scheduler tcp://HOST:8786 --out atlas\n"
               "(HOST the scheduler's address).  Ctrl-C or SIGTERM stops it cleanly; --resume goes on.")
    a.add_argument("--revisions", metavar="LIST", type=_names,
                   help="comma list of program revisions (default: every one, see `tloss programs`)")
    a.add_argument("--scenarios", metavar="LIST", type=_names,
                   help="comma list of scenarios, each of which must exist (default: hover-lr-bypassed, "
                        "hover-lr-on, hover-disturbed, apollo13-p66, those in this tree)")
    a.add_argument("--max-tloss", metavar="PERCENT", type=_decimal, dest="max_tloss",
                   help="highest TLOSS level, %% (default 60)")
    a.add_argument("--step", metavar="PERCENT", type=_decimal, help="TLOSS step, %% (default 0.25)")
    a.add_argument("--phases", metavar="N", type=_pos_int,
                   help="onset phases per level, evenly spaced across the first whole 2-s guidance cycle, "
                        "from the first READACCS at 2 s (default 8)")
    a.add_argument("--seeds", metavar="N", type=_pos_int, help="seeds per level and phase (default 1)")
    a.add_argument("--seed", metavar="N", type=_int, help="the sweep seed (default 0)")
    add_set_option(a)
    a.add_argument("--executor", choices=("dask", "process", "serial"), default="dask",
                   help="where runs execute (default dask)")
    a.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running Dask scheduler (default: a local cluster of --jobs workers)")
    a.add_argument("--jobs", metavar="N", type=_pos_int, help="local workers (default: CPU count)")
    a.add_argument("--batch", metavar="N", type=_pos_int, help="runs per task (default: automatic)")
    a.add_argument("--out", metavar="DIR", help="output directory (default tloss-atlas-<config hash>)")
    a.add_argument("--resume", action="store_true",
                   help="finish the atlas in --out (its parameters are the defaults): skip runs done, "
                        "refuse if the configuration changed")
    a.add_argument("--json", action="store_true", help="print the summary as one JSON object instead")
    a.add_argument("--runner", default="tloss.runner:run", help=argparse.SUPPRESS)   # tests: a stand-in runner
    a.set_defaults(func=cmd_study_atlas)


def _add_study_memo143(study_subparsers) -> None:
    st = study_subparsers.add_parser(
        "memo143", help="Memo 143's automatic-P66 oscillation on the machine", formatter_class=Formatter,
        description="Run a named study on the machine and print its result.\n"
                    "memo143: Luminary Memo 143's automatic-P66 oscillation with the thrust held\n"
                    "at hover, at the soft throttle stop and at maximum thrust (the rigid-body\n"
                    "plant and the LM131R1 DAP; tloss/memo143.py).",
        epilog="examples:\n  tloss study memo143\n  tloss study memo143 --json\n"
               "  tloss study memo143 --plot memo143.png")
    st.add_argument("--json", action="store_true", help="print exactly one JSON object (sorted keys)")
    st.add_argument("--plot", metavar="FILE",
                    help="also plot the attitude (CDUY) against time to FILE (.png, .svg, .pdf; no suffix: both)")
    st.set_defaults(func=cmd_study)


def cmd_study(args) -> int:
    from .. import memo143
    from ..plot import targets

    if args.plot:
        targets(args.plot)                        # a bad name is bad input before the runs
    results = [memo143.run_case(c) for c in memo143.CASES]
    keys = ("case", "thrust_n", "k", "period_s", "growth_pct_per_cycle")
    out = {"cases": [{k: r[k] for k in keys} for r in results]}
    if args.plot:
        memo143.plot(results, args.plot)
    if args.json:
        _out(_dump(out) + "\n")
        return 0

    def r1(x, unit=""):
        return "none" if x is None else f"{x:.1f}{unit}"

    lines = ["Memo 143 on the machine (automatic P66, thrust held, 0.3 m/s downrange error):"]
    for c in out["cases"]:
        lines.append(f"  {c['case']:<10} thrust {c['thrust_n'] / 1000:.1f} kN, k {c['k']:.2f}: period "
                     f"{r1(c['period_s'], ' s')}, growth {r1(c['growth_pct_per_cycle'], ' %')} per cycle")
    _out("\n".join(lines) + "\n")
    return 0


def _add_study_apollo11(study_subparsers) -> None:
    from ..apollo11 import DEFAULT_SCENARIO, VARIANTS

    st = study_subparsers.add_parser(
        "apollo11", help="Apollo 11's descent under TLOSS, with and without V16N68 and the radar's loads",
        formatter_class=Formatter,
        description="The Apollo 11 descent (Luminary 099) at constant TLOSS levels (in place of the scenario's\n"
                    "own model, e.g. the RR-CDU counters), in variants that switch one load off at a time:\n"
                    + "".join(f"  {k}: {v}\n" for k, v in VARIANTS.items()) +
                    "For each run: the first alarm (code, time, program), every alarm, the programs flown, and the\n"
                    "work in P63 before and after the landing radar's velocity reads begin (from the trace's\n"
                    "CPU ledger; tloss/apollo11.py).",
        epilog="examples:\n"
               "  tloss study apollo11 --scenario apollo11-hover-v16n68 --max-tloss 20 --step 10 "
               "--variants flight,radar-bypassed --set scenario.duration_s=20\n"
               "  tloss study apollo11 --scenario apollo11-hover-v16n68 --max-tloss 30 --step 30 --variants flight "
               "--set scenario.duration_s=30 --json\n"
               "  tloss study apollo11 --scenario apollo11-hover-v16n68 --max-tloss 30 --step 15 --variants flight,no-v16n68 "
               "--set scenario.duration_s=30 --plot a11.png\n\n"
               f"The whole study (every variant, 0-25 %% in 1 %% steps on {DEFAULT_SCENARIO}, 130 runs of the\n"
               "full descent, minutes on two cores): tloss study apollo11 --jobs 2")
    st.add_argument("--scenario", default=DEFAULT_SCENARIO, help=f"scenario (default {DEFAULT_SCENARIO})")
    st.add_argument("--max-tloss", metavar="PERCENT", type=_decimal, dest="max_tloss", default=None,
                    help="highest TLOSS level, %% (default 25)")
    st.add_argument("--step", metavar="PERCENT", type=_decimal, default=None, help="TLOSS step, %% (default 1)")
    st.add_argument("--variants", metavar="LIST", type=_names,
                    help="comma list of variants (default: all of them)")
    st.add_argument("--seed", metavar="N", type=_int, help="the seed (default: the scenario's)")
    add_set_option(st)
    st.add_argument("--jobs", metavar="N", type=_pos_int, help="processes (default: CPU count)")
    st.add_argument("--json", action="store_true", help="print exactly one JSON object (sorted keys)")
    st.add_argument("--plot", metavar="FILE",
                    help="also plot the first alarm and the P63 load against TLOSS to FILE (.png, .svg, .pdf; "
                         "no suffix: both)")
    st.set_defaults(func=cmd_study_apollo11)


def cmd_study_apollo11(args) -> int:
    """`tloss study apollo11` (tloss.apollo11)."""
    from decimal import Decimal

    from .. import apollo11

    top = args.max_tloss if args.max_tloss is not None else Decimal(25)
    step = args.step if args.step is not None else Decimal(1)
    if top >= 100:
        raise InputError(f"--max-tloss {top} must be below 100")
    n = int(top / step)
    levels = [str(step * k) for k in range(n + 1)]
    if args.plot:
        from ..plot import targets

        targets(args.plot)                        # a bad name is bad input before the runs
    jobs = args.jobs or apollo11.default_jobs()
    res = apollo11.study(args.scenario, levels=levels, variants=args.variants, sets=_sets(args),
                         seed=args.seed, jobs=jobs)
    if args.plot:
        apollo11.plot(res, args.plot)
    if args.json:
        _out(_dump(res) + "\n")
    else:
        _out(apollo11.table(res))
    return 0
