"""`tloss check TRACE` and `tloss run --check`: the scheduling invariants (executive.invariants) as a
command.

- ``options_from_header(header) -> dict``: the ``executive.invariants.check`` options a trace header
  implies: ``rodcomp_exclusive`` from the program revision's feature of that name
  (jobs/data/programs/<NAME>.toml), ``too_few`` from the revision's padload TOOFEW (only for revisions
  with the 2LATE466 lateness test, i.e. the 01466 rule; a ``padload`` override in the header wins) and
  ``tloss`` (the TLOSS model) when the header records the run's [tloss] table as ``tloss_model``.
  Without a header (or without a ``program``) only the revision-independent invariants are checked.
- ``trace_header(config, summary) -> dict``: the header `tloss run --trace FILE` writes (scenario,
  program, tloss_percent, seed, tloss_model, padload overrides), so that ``tloss check FILE`` checks
  exactly what ``tloss run --check`` would.
- ``check_file(path) -> (header, violations)``: load a trace file and check it; bad input (missing,
  truncated or malformed file, a trace without detail records, an unknown program in the header) raises
  ``tloss.errors.InputError`` with one line.
- ``run_checked(config, trace=None) -> (summary, violations)``: run one descent with the detail trace
  (``Trace(detail=True)``, or the one given) and check it right after.
- CLI glue: ``add_check_parser(subparsers)``, ``check_main(args)``, ``add_run_check_option(run_parser)``
  and ``report(violations, stream)``.

Exit status of ``tloss check``: 0 every invariant holds, 1 violations (listed on stdout, one a line:
``<invariant> at tick <tick>: <message>``), 2 bad input (one line on stderr).
"""
from __future__ import annotations

import sys

from .errors import InputError

EXIT_OK, EXIT_VIOLATIONS, EXIT_BAD_INPUT = 0, 1, 2


def options_from_header(header: dict | None) -> dict:
    """``executive.invariants.check`` keyword options for a trace recorded with ``header``."""
    from guidance.padload import load_pad
    from jobs.program import load_program, program_names

    from . import runner

    header = header or {}
    opts: dict = {}
    prog = header.get("program")
    if prog is not None:
        if prog not in program_names():
            raise InputError(f"trace header names an unknown program {prog!r} "
                             f"(known: {', '.join(program_names())})")
        p = load_program(prog)
        opts["rodcomp_exclusive"] = bool(p["features"].get("rodcomp_exclusive", False))
        pad = load_pad(p["meta"]["padload"])
        over = header.get("padload") or {}
        if isinstance(over, dict) and over:
            try:
                pad = pad.replace(**{k.replace("/", "_") if not k[0].isdigit() else k[1:] + "_" + k[0]: v
                                     for k, v in over.items()})
            except Exception as e:
                raise InputError(f"trace header: bad padload overrides ({e})") from None
        if getattr(pad, "HAS_LATENESS_TEST", False) and "TOOFEW" in pad.names():
            opts["too_few"] = int(pad.TOOFEW)
    tm = header.get("tloss_model")
    if tm is not None:
        try:
            from .scenario import _tloss

            opts["tloss"] = runner.tloss_model(_tloss(tm, float("inf")))
        except InputError as e:
            raise InputError(f"trace header: bad tloss_model ({e})") from None
        except Exception as e:
            raise InputError(f"trace header: bad tloss_model ({type(e).__name__}: {e})") from None
    return opts


def trace_header(config: dict, summary: dict) -> dict:
    """The trace-file header of a run: what ``tloss check`` needs to check it like ``run --check``."""
    h = {k: summary.get(k) for k in ("scenario", "program", "tloss_percent", "seed")}
    h["tloss_model"] = config.get("tloss")
    if config.get("padload"):
        h["padload"] = config["padload"]
    return h


def check_records(records, header: dict | None = None) -> list:
    """The violations of ``records`` (a detail trace), with the options the header implies."""
    from executive.invariants import NoDetailError, check

    opts = options_from_header(header)
    try:
        return check(records, **opts)
    except NoDetailError:
        raise InputError("the trace has no detail records (record it with `tloss run --trace FILE`)") from None


def check_file(path: str) -> tuple[dict, list]:
    """``(header, violations)`` of a trace file; InputError when it cannot be read or checked."""
    from executive.tracefile import TraceFileError, load_trace_with_header

    try:
        header, records = load_trace_with_header(path)
    except TraceFileError as e:
        raise InputError(str(e)) from None
    if not records:
        raise InputError(f"{path}: the trace holds no records")
    return header, check_records(records, header)


def run_checked(config: dict, trace=None) -> tuple[dict, list]:
    """Run one descent with the detail trace and check it: ``(summary, violations)``.

    ``trace``: an ``executive.trace.Trace(detail=True)`` that keeps its records (default: a new one).
    """
    from executive.trace import Trace

    from . import runner

    if trace is None:
        trace = Trace(detail=True)
    if not trace.detail:
        raise ValueError("run_checked needs a detail trace: Trace(detail=True)")
    summary = runner.run(config, trace=trace)
    return summary, check_records(trace.records, trace_header(config, summary))


def report(violations, stream=None, what="trace") -> int:
    """Print the violations (if any) to ``stream``; return the exit status (0 clean, 1 violations)."""
    from executive.invariants import format_violations

    if not violations:
        return EXIT_OK
    stream = stream if stream is not None else sys.stdout
    stream.write(f"{len(violations)} invariant violation(s) in the {what}:\n")
    stream.write(format_violations(violations) + "\n")
    stream.flush()
    return EXIT_VIOLATIONS


# --- command-line glue ---------------------------------------------------------------------------

def check_main(args) -> int:
    """`tloss check TRACE`: 0 clean, 1 violations listed on stdout, InputError (exit 2) on bad input."""
    header, violations = check_file(args.trace)
    status = report(violations, sys.stdout, what=f"trace {args.trace}")
    if status == EXIT_OK and not args.quiet:
        sys.stdout.write(f"{args.trace}: all invariants hold\n")
        sys.stdout.flush()
    return status


def add_check_parser(subparsers):
    """Add the `check` command to the `tloss` subparsers; returns its parser."""
    import argparse

    c = subparsers.add_parser(
        "check", help="check the scheduling invariants on a recorded trace",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Check the scheduling invariants (one holder at a time, busy+idle+stolen = elapsed,\n"
                    "switch points, most urgent job, pool limits and 1201/1202/1203, READACCS every 2 s,\n"
                    "RODCOMP exclusivity, the 01466 rule, no interrupt nesting, INHINT) on a trace file\n"
                    "written by `tloss run --trace FILE`.  The revision-specific options come from the\n"
                    "trace header.",
        epilog="examples:\n  tloss run --tloss 30 --trace t.jsonl && tloss check t.jsonl\n"
               "  tloss run --check --tloss 40          (check while running)\n\n"
               "Exit status: 0 all invariants hold, 1 violations (listed on stdout), 2 bad input.")
    c.add_argument("trace", metavar="TRACE", help="a trace file (tloss run --trace FILE, JSON lines)")
    c.add_argument("-q", "--quiet", action="store_true", help="print nothing when every invariant holds")
    c.set_defaults(func=check_main)
    return c


def add_run_check_option(run_parser) -> None:
    """Add `--check` to `tloss run`."""
    run_parser.add_argument("--check", action="store_true",
                            help="record the detailed trace and check the scheduling invariants; exit "
                                 "status 1 with the violations on stderr when any fails")


def check_run(config: dict, summary: dict, records) -> int:
    """`tloss run --check` after the run: violations to stderr (stdout keeps the summary); 0 or 1."""
    return report(check_records(records, trace_header(config, summary)), sys.stderr, what="run")
