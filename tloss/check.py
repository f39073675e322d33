"""`tloss check TRACE` and `tloss run --check`: the scheduling invariants (executive.invariants) as a
command.  It reads the trace and its header and nothing else: the header's ``checker`` section,
written when the trace was recorded (``tloss.recording``), says which invariants the program promised,
its TOOFEW, the machine constants and the TLOSS model, so an old trace is checked against what it was
recorded with, whatever the data files say today.

- ``options_from_header(header) -> dict``: the ``executive.invariants.check`` options the header's
  ``checker`` section gives: ``rodcomp_exclusive`` (the revision promises it), ``too_few`` (only for a
  revision with the 2LATE466 lateness test, i.e. the 01466 rule), ``tloss`` (the TLOSS model rebuilt
  from its description), ``pools``, ``readaccs_period`` (ticks), ``ticks_per_cs``, ``prio_shift`` and
  ``novac_low9``.  A header without that section (a trace recorded by an older version) is bad input.
- ``tloss_from_description(desc)``: the ``executive.stealing`` model a header describes;
- ``check_file(path) -> (header, violations)``: load a trace file and check it; bad input (missing,
  truncated or malformed file, a trace without detail records, an old or malformed header) raises
  ``tloss.errors.InputError`` with one line.
- ``check_records(records, header) -> violations``.
- CLI glue: ``add_check_parser(subparsers)``, ``check_main(args)``, ``add_run_check_option(run_parser)``,
  ``check_run(records, header)`` and ``report(violations, stream)``.  ``tloss.recording.run_checked``
  runs a descent and checks it.

Exit status of ``tloss check``: 0 every invariant holds, 1 violations (listed on stdout, one a line:
``<invariant> at tick <tick>: <message>``), 2 bad input (one line on stderr).
"""
from __future__ import annotations

import sys

from .errors import InputError

__all__ = ["EXIT_OK", "EXIT_VIOLATIONS", "EXIT_BAD_INPUT", "options_from_header", "tloss_from_description",
           "check_records", "check_file", "report", "check_main", "add_check_parser", "add_run_check_option",
           "check_run"]

EXIT_OK, EXIT_VIOLATIONS, EXIT_BAD_INPUT = 0, 1, 2
CHECKER_VERSION = 1            # the header layout tloss.recording writes (its CHECKER_VERSION)


def tloss_from_description(desc: dict):
    """The stolen-time model of a header's ``checker.tloss`` description (ticks, exact fractions)."""
    from fractions import Fraction

    from executive.stealing import Bursts, Constant, Profile

    kind = desc["model"]
    if kind == "constant":
        return Constant(Fraction(desc["fraction"]))
    if kind == "profile":
        return Profile([(int(t), Fraction(f)) for t, f in desc["points"]])
    if kind == "bursts":
        return Bursts(desc["mct"], desc["period"], desc["phase"])
    raise ValueError(f"unknown model {kind!r}")


def options_from_header(header: dict | None) -> dict:
    """``executive.invariants.check`` keyword options for a trace recorded with ``header``."""
    section = (header or {}).get("checker")
    if not isinstance(section, dict) or section.get("version") != CHECKER_VERSION:
        raise InputError("the trace header has no checker section: the trace was recorded by an older "
                         "version of tloss (record it again with `tloss run --trace FILE`)")
    try:
        promises, machine, pools = section["promises"], section["machine"], section["machine"]["pools"]
        opts = {"rodcomp_exclusive": bool(promises["rodcomp_exclusive"]),
                "pools": (int(pools["core_sets"]), int(pools["vac_areas"]), int(pools["waitlist_tasks"])),
                "readaccs_period": int(machine["readaccs_period_ticks"]),
                "ticks_per_cs": int(machine["ticks_per_cs"]),
                "prio_shift": int(machine["prio_shift"]),
                "novac_low9": int(machine["novac_low9"])}
        if promises["lateness_test"] and section["too_few"] is not None:
            opts["too_few"] = int(section["too_few"])
        if section["tloss"] is not None:
            opts["tloss"] = tloss_from_description(section["tloss"])
    except (KeyError, TypeError, ValueError, ZeroDivisionError) as e:
        raise InputError(f"trace header: malformed checker section ({type(e).__name__}: {e})") from None
    return opts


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
    """`tloss check TRACE`: 0 clean, 1 violations listed on stdout, InputError (exit 2) on bad input.
    TRACE `-` reads the trace from stdin."""
    name = "stdin" if args.trace == "-" else args.trace
    if args.trace == "-":
        import os
        import tempfile

        with tempfile.TemporaryDirectory(prefix="tloss-check-") as d:
            path = os.path.join(d, "stdin.jsonl")
            with open(path, "w", encoding="utf-8") as f:
                f.write(sys.stdin.read())
            try:
                header, violations = check_file(path)
            except InputError as e:
                raise InputError(str(e).replace(path, "stdin")) from None
    else:
        header, violations = check_file(args.trace)
    status = report(violations, sys.stdout, what=f"trace {name}")
    if status == EXIT_OK and not args.quiet:
        sys.stdout.write(f"{name}: all invariants hold\n")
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
               "  tloss run --tloss 30 --trace - 2>/dev/null | tloss check -\n"
               "  tloss run --check --tloss 40          (check while running)\n\n"
               "Exit status: 0 all invariants hold, 1 violations (listed on stdout), 2 bad input.")
    c.add_argument("trace", metavar="TRACE", help="a trace file (tloss run --trace FILE, JSON lines); - reads stdin")
    c.add_argument("-q", "--quiet", action="store_true", help="print nothing when every invariant holds")
    c.set_defaults(func=check_main)
    return c


def add_run_check_option(run_parser) -> None:
    """Add `--check` to `tloss run`."""
    run_parser.add_argument("--check", action="store_true",
                            help="record the detailed trace and check the scheduling invariants; exit "
                                 "status 1 with the violations on stderr when any fails")


def check_run(records, header: dict) -> int:
    """`tloss run --check` after the run: violations to stderr (stdout keeps the summary); 0 or 1."""
    return report(check_records(records, header), sys.stderr, what="run")
