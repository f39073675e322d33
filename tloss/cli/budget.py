"""`tloss budget`: where each 2-s guidance cycle's processor time goes."""
from __future__ import annotations

from ..errors import InputError
from .common import Formatter, _build_config, _dump, _int, _meta, _note_tloss_replaced, _out, _runner, _scenario_args, add_phase_option, add_set_option

__all__ = ['cmd_budget']


def cmd_budget(args) -> int:
    """`tloss budget`: run the scenario at each TLOSS level and print the CPU budget per 2-s cycle."""
    from executive.trace import Trace

    from .. import budget
    from ..grid import fmt, parse_grid

    if args.input:
        if (any(getattr(args, k) is not None for k in ("scenario", "program", "tloss", "seed", "job_cost_scale", "phase"))
                or getattr(args, "sets", None)):
            raise InputError("--input budgets a recorded trace: drop --scenario/--program/--tloss/--seed/--set/--phase")
    if args.plot:
        budget.check_plot_target(args.plot)      # refuse a bad --plot before running anything
    budgets = []
    if args.input:
        from executive.tracefile import TraceFileError, load_trace_with_header

        try:
            header, records = load_trace_with_header(args.input)
        except TraceFileError as e:
            raise InputError(str(e)) from None
        budgets.append(budget.budget(records, header))
    else:
        from ..progress import RichProgress

        levels = [None] if args.tloss is None else [float(fmt(v)) for v in parse_grid(args.tloss)]
        r = _runner()
        cfgs = [_build_config(args, level, args.seed) for level in levels]   # every level checked first
        _note_tloss_replaced(args)
        progress = RichProgress("budget", enabled=None if len(cfgs) > 1 else False)
        progress.start(len(cfgs), 0)
        try:
            for cfg in cfgs:
                trace = Trace(detail=False)
                summary = r.run(cfg, trace=trace)
                budgets.append(budget.budget(trace.records, _meta(summary)))
                progress.advance(1)
        finally:
            progress.stop()
    if args.plot:
        b0 = budgets[0]
        title = " / ".join(str(b0[k]) for k in ("scenario", "program") if b0.get(k))
        budget.plot(budgets, args.plot, title=f"CPU budget per guidance cycle: {title}" if title else "")
    if args.json:
        _out(_dump({"budgets": budgets}) + "\n")
    else:
        _out(budget.table(budgets))
    return 0


def _add_budget(sub) -> None:
    b = sub.add_parser("budget", help="where each 2-s guidance cycle's processor time goes",
                       formatter_class=Formatter,
                       description="Run a scenario (at each level of a TLOSS list) and print its CPU budget:\n"
                                   "per 2-s guidance cycle (READACCS to READACCS), the mean and the largest\n"
                                   "share of each job, task, interrupt and of stolen time, and the margin\n"
                                   "left (the idle loop's share: mean and smallest).  Shares are in percent\n"
                                   "of a cycle; EXEC is the Executive's overhead (job level).",
                       epilog="examples:\n  tloss budget\n"
                              "  tloss budget --scenario hover-lr-bypassed --tloss 0,25\n"
                              "  tloss budget --scenario apollo13-p66 --json\n"
                              "  tloss budget --scenario hover-lr-bypassed --tloss 0:30:10 --plot budget.png\n"
                              "  tloss run --tloss 20 --trace t.jsonl && tloss budget --input t.jsonl")
    _scenario_args(b, tloss_help=None)
    add_set_option(b)
    add_phase_option(b)
    b.add_argument("--tloss", metavar="LIST",
                   help="TLOSS levels in percent, as for sweep: start:stop:step (stop included) or a comma "
                        "list (default: the scenario's own TLOSS)")
    b.add_argument("--seed", metavar="N", type=_int, help="random seed (default: the scenario's)")
    b.add_argument("--json", action="store_true", help="print one JSON object {\"budgets\": [...]} instead")
    b.add_argument("--plot", metavar="FILE",
                   help="also write the stacked plot of the shares against TLOSS to FILE "
                        "(.png, .svg, .pdf; no suffix: both .png and .svg)")
    b.add_argument("--input", metavar="TRACE",
                   help="budget a recorded trace file (tloss run --trace FILE) instead of running")
    b.set_defaults(func=cmd_budget)
