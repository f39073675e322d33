"""`tloss run`: one descent and its summary."""
from __future__ import annotations

import os
import sys

from ..check import add_run_check_option, check_run
from ..errors import InputError
from ..recording import trace_header
from .common import Formatter, _build_config, _check_dir, _dump, _execute, _note_tloss_replaced, _out, _runner, _scenario_args, add_phase_option, add_set_option
from .summary import _lateness_test, human_summary
from .traces import _trace_file_text, trace_text, write_trace_file

__all__ = ['cmd_run']


def _summary_text(args, summary, cfg) -> str:
    return _dump(summary) + "\n" if args.json else human_summary(summary, _lateness_test(cfg))


def cmd_run(args) -> int:
    r = _runner()
    cfg = _build_config(args, args.tloss, args.seed)
    _note_tloss_replaced(args)
    to_stdout = args.trace == "-"
    trace = None
    if args.trace and not to_stdout:
        _check_dir(args.trace)
    if args.trace and not args.check and (to_stdout or trace_text([], args.trace, {}) is None):
        # the trace-file format: stream it to disk as the run goes (bounded memory on long runs);
        # `--trace -` streams to a temporary file, then copies it to stdout (the summary goes to stderr)
        from executive.trace import Trace
        from executive.tracefile import TraceSink

        if not to_stdout and os.path.isdir(args.trace):
            raise InputError(f"cannot write {args.trace}: Is a directory")
        label = getattr(r, "tloss_percent_label", None)
        tl = cfg.get("tloss")
        meta = trace_header(cfg, {"scenario": cfg.get("scenario"), "program": cfg.get("program"),
                                  "tloss_percent": label(tl) if label and tl else None,
                                  "seed": cfg.get("seed")})
        tmpdir = None
        path = args.trace
        if to_stdout:
            import tempfile

            tmpdir = tempfile.TemporaryDirectory(prefix="tloss-trace-")
            path = os.path.join(tmpdir.name, "trace.jsonl")
        try:
            try:
                sink = TraceSink(path, header=meta)
            except OSError as e:
                raise InputError(f"cannot write {args.trace}: {e.strerror or e}") from None
            try:
                summary = _execute(cfg, trace=Trace(detail=True, keep=False, sink=sink))
                sink.close()
            except OSError as e:
                sink.abort()
                raise InputError(f"cannot write {args.trace}: {e.strerror or e}") from None
            except BaseException:
                sink.abort()
                raise
            if to_stdout:
                import shutil

                with open(path, encoding="utf-8") as f:
                    shutil.copyfileobj(f, sys.stdout)
                sys.stdout.flush()
        finally:
            if tmpdir is not None:
                tmpdir.cleanup()
        text = _summary_text(args, summary, cfg)
        if to_stdout:
            sys.stderr.write(text)
        else:
            _out(text)
        return 0
    if args.trace or args.check:  # --check also needs the detailed trace
        from executive.trace import Trace

        trace = Trace(detail=True)
    summary = _execute(cfg, trace)
    header = trace_header(cfg, summary) if trace is not None else None
    if args.trace:
        if to_stdout:       # --check with --trace -: the trace-file format on stdout, the summary on stderr
            _out(_trace_file_text(trace.records, header))
        else:
            write_trace_file(trace.records, args.trace, header)
    status = check_run(trace.records, header) if args.check else 0  # violations: stderr, 1
    text = _summary_text(args, summary, cfg)
    if to_stdout:
        sys.stderr.write(text)
    else:
        _out(text)
    return status


def _add_run(sub) -> None:
    r = sub.add_parser("run", help="run one descent and print its summary", formatter_class=Formatter,
                       description="Run one scenario and print its summary.",
                       epilog="examples:\n  tloss run\n  tloss run --tloss 25 --json\n"
                              "  tloss run --scenario hover-lr-bypassed --program EARLY-AUTO-P66 --seed 3\n"
                              "  tloss run --tloss 30 --trace run.jsonl  (trace file; .csv .json .vcd .html .txt "
                              "give that timeline format)\n"
                              "  tloss run --tloss 30 --trace - 2>/dev/null | tloss check -  (- is stdout: the "
                              "summary then goes to stderr)\n"
                              "  tloss run --scenario hover-lr-bypassed --set initial.h_m=60 --set scenario.duration_s=60\n\n"
                              "The seed changes only the landing-radar noise.")
    _scenario_args(r)
    add_set_option(r)
    add_phase_option(r)
    r.add_argument("--json", action="store_true", help="print exactly one JSON object (sorted keys)")
    r.add_argument("--trace", metavar="FILE",
                   help="also write the detailed event trace to FILE (- is stdout; the summary then goes "
                        "to stderr)")
    r.set_defaults(func=cmd_run)
    add_run_check_option(r)
