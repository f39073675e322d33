"""`tloss timeline`: one run's timeline (text, perfetto, vcd, csv, html)."""
from __future__ import annotations

import os

from executive.clock import TICKS_PER_SECOND, seconds_to_ticks

from ..errors import InputError
from .common import Formatter, _build_config, _check_dir, _execute, _meta, _note_tloss_replaced, _out, _scenario_args, _seconds, _write_output, add_phase_option, add_set_option, tloss_words
from .traces import _recorded_tloss, read_trace_file

__all__ = ['timeline_format', 'cmd_timeline']


def timeline_format(fmt: str | None, output: str | None) -> str:
    """The timeline format: --format, else the -o file's extension (.txt .json .vcd .csv .html .htm),
    else text for stdout; an unknown extension without --format is bad input."""
    from .. import timeline

    if fmt is not None:
        return fmt
    if not output or output == "-":
        return "text"
    ext = os.path.splitext(output)[1].lower()
    if ext not in timeline.EXTENSIONS:
        known = " ".join(sorted(timeline.EXTENSIONS))
        raise InputError(f"-o {output}: cannot tell the format from {ext or 'no extension'!r} "
                         f"(known: {known}); name one with --format")
    return timeline.EXTENSIONS[ext]


def cmd_timeline(args) -> int:
    from executive.trace import Trace

    from .. import timeline

    fmt = timeline_format(args.format, args.output)
    if args.t_from is not None and args.t_to is not None and args.t_to <= args.t_from:
        raise InputError(f"--to {args.t_to:g} must be after --from {args.t_from:g}")
    if args.output and args.output != "-":
        _check_dir(args.output)
    if args.input:
        if any(getattr(args, k) is not None for k in ("scenario", "program", "tloss", "seed", "phase")) or getattr(args, "sets", None):
            raise InputError("--input renders a recorded trace: drop --scenario/--program/--tloss/--seed/--set/--phase")
        records = read_trace_file(args.input)
        meta = {"trace": "stdin" if args.input == "-" else os.path.basename(args.input)}
        tloss = _recorded_tloss(args.input)
    else:
        from ..recording import checker_section

        cfg = _build_config(args, args.tloss, args.seed)
        _note_tloss_replaced(args)
        trace = Trace(detail=True)
        summary = _execute(cfg, trace)
        records, meta = trace.records, _meta(summary)
        tloss = None
        if isinstance(cfg.get("tloss"), dict):          # (a stand-in runner's config has none)
            meta["tloss_words"] = tloss_words(cfg["tloss"])   # a profile by its points, not only its peak
            tloss = checker_section(cfg)["tloss"]      # the exact model: bursts are drawn as bursts
    t_from = None if args.t_from is None else seconds_to_ticks(args.t_from)
    t_to = None if args.t_to is None else seconds_to_ticks(args.t_to)
    end = max((r[0] for r in records), default=0)
    if t_from is not None and t_from >= end:
        hint = ("" if args.input else "; a run ends 2 s after touchdown or at its duration_s: try a longer "
                "scenario (hover-lr-bypassed) or --set initial.h_m=... --set scenario.duration_s=...")
        raise InputError(f"--from {args.t_from:g} s is not before the end of the trace "
                         f"({end / TICKS_PER_SECOND:.1f} s){hint}")
    text = timeline.render(fmt, records, t_from, t_to, meta=meta, tloss=tloss)
    if args.output and args.output != "-":
        _write_output(args.output, text)
    else:
        _out(text)
    return 0


def _add_timeline(sub) -> None:
    t = sub.add_parser("timeline", help="render one run's timeline (text, perfetto, vcd, csv, html)",
                       formatter_class=Formatter,
                       description="Run one scenario with the detailed trace and render the interval.",
                       epilog="examples:\n  tloss timeline --tloss 20 --from 20 --to 24\n"
                              "  tloss timeline --scenario hover-lr-bypassed --tloss 30 --from 60 --to 64\n"
                              "  tloss timeline --format perfetto -o p66.json   (open in ui.perfetto.dev)\n"
                              "  tloss timeline --format vcd -o p66.vcd          (open in GTKWave)\n"
                              "  tloss timeline --format csv > trace.csv\n"
                              "  tloss timeline --format html -o p66.html --tloss 30\n"
                              "  tloss run --tloss 30 --trace t.jsonl && tloss timeline --input t.jsonl\n"
                              "  tloss run --tloss 30 --trace - 2>/dev/null | tloss timeline --input - --from 10 --to 12\n\n"
                              "The default run ends 2 s after touchdown (about 30 s): a later --from needs a\n"
                              "longer scenario (hover-lr-bypassed) or --set scenario.duration_s=... with a\n"
                              "higher start (--set initial.h_m=...).")
    _scenario_args(t)
    add_set_option(t)
    add_phase_option(t)
    t.add_argument("--from", dest="t_from", metavar="S", type=_seconds, help="start of the interval (s)")
    t.add_argument("--to", dest="t_to", metavar="S", type=_seconds, help="end of the interval (s)")
    t.add_argument("--format", choices=("text", "perfetto", "vcd", "csv", "html"),
                   help="output format (default: from the -o extension, else text)")
    t.add_argument("-o", "--output", metavar="FILE",
                   help="write to FILE (atomically) instead of stdout (- is stdout); without --format the "
                        "extension names the format: .txt .json .vcd .csv .html")
    t.add_argument("--input", metavar="TRACE",
                   help="render a recorded trace (tloss run --trace FILE: .jsonl trace file or .csv; "
                        "- reads stdin) instead of running a scenario")
    t.set_defaults(func=cmd_timeline)
