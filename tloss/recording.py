"""What a trace file says about its run, written when the trace is recorded.

The checker (``tloss.check``) reads a trace and its header and nothing else, so that a trace recorded
today is checked tomorrow against the program it was recorded with, not against whatever the data
files say by then.  This module runs at record time, where the flight-program and padload data are
at hand, and writes into the header everything the invariants need:

- ``trace_header(config, summary) -> dict``: the header ``tloss run --trace FILE`` writes: the run's
  scenario, program, tloss_percent, seed, its [tloss] table (``tloss_model``) and padload overrides,
  and the ``checker`` section below;
- ``checker_section(config) -> dict``: ``{"version": CHECKER_VERSION, "promises": {...},
  "too_few": int | None, "machine": {...}, "tloss": {...}}``:

  - ``promises``: the revision's scheduling features that decide which invariants apply
    (``lateness_test``: the 2LATE466 test and with it the 01466 rule; ``p66hz``, ``prio21``,
    ``prio23``, ``rodcomp_exclusive``, ``vacrleas``), from jobs/data/programs/<NAME>.toml [features]
    and the padload's [flags];
  - ``too_few``: the pad-loaded TOOFEW the run used (after the config's padload overrides), or None
    for a revision without the lateness test;
  - ``machine``: the constants the invariants use: ticks per centisecond, the READACCS period in
    ticks, the pool sizes (core sets, VAC areas, waitlist tasks) and the priority word's layout
    (``prio_shift``, ``novac_low9``);
  - ``tloss``: the stolen-time model the run used, in ticks and exact fractions
    (``describe_tloss``), so the checker rebuilds exactly the same model (None for a config without a
    [tloss] table: the checker then checks the account without the model);

- ``describe_tloss(model) -> dict``: that description of an ``executive.stealing`` model;
- ``run_checked(config, trace=None) -> (summary, violations)``: run one descent with the detail trace
  and check it right after, as ``tloss check`` would check its trace file.
"""
from __future__ import annotations

from executive.clock import TICKS_PER_CS
from executive.data_tables import machine_constants
from executive.invariants import READACCS_PERIOD
from executive.stealing import Bursts, Constant, Profile

__all__ = ["CHECKER_VERSION", "trace_header", "checker_section", "describe_tloss",
           "run_checked"]

CHECKER_VERSION = 1
"""The layout of the header's ``checker`` section; ``tloss.check`` refuses a trace without it."""


def describe_tloss(model) -> dict:
    """A stolen-time model as plain JSON: ticks and exact fractions as ``"p/q"`` strings."""
    if isinstance(model, Constant):
        return {"model": "constant", "fraction": str(model.f)}
    if isinstance(model, Profile):
        return {"model": "profile", "points": [[t, str(f)] for t, f in model.points]}
    if isinstance(model, Bursts):
        return {"model": "bursts", "mct": model.n_mct, "period": model.period, "phase": model.phase}
    raise TypeError(f"cannot describe a TLOSS model of type {type(model).__name__}")


def _pad(program: dict, overrides: dict | None):
    from guidance.padload import load_pad

    pad = load_pad(program["meta"]["padload"])
    return pad.replace(**overrides) if overrides else pad


def checker_section(config: dict) -> dict:
    """What ``tloss check`` needs to check a trace of the run ``config`` describes."""
    from jobs.program import load_program

    from .models import tloss_model

    program = load_program(config["program"])
    features = program["features"]
    pad = _pad(program, config.get("padload"))
    lateness = bool(getattr(pad, "HAS_LATENESS_TEST", False))
    machine = machine_constants()
    pools = machine["pools"]
    return {
        "version": CHECKER_VERSION,
        "promises": {"lateness_test": lateness,
                     "p66hz": bool(getattr(pad, "HAS_P66HZ", False)),
                     "prio21": bool(features.get("prio21", False)),
                     "prio23": bool(features.get("prio23", False)),
                     "rodcomp_exclusive": bool(features.get("rodcomp_exclusive", False)),
                     "vacrleas": bool(features.get("vacrleas", False))},
        "too_few": int(pad.TOOFEW) if lateness and "TOOFEW" in pad else None,
        "machine": {"ticks_per_cs": TICKS_PER_CS,
                    "readaccs_period_ticks": READACCS_PERIOD,
                    "pools": {"core_sets": pools["core_sets"], "vac_areas": pools["vac_areas"],
                              "waitlist_tasks": pools["waitlist_tasks"]},
                    "prio_shift": machine["priority_word"]["prio_shift"],
                    "novac_low9": machine["priority_word"]["novac_low9"]},
        "tloss": describe_tloss(tloss_model(config["tloss"])) if config.get("tloss") else None,
    }


def trace_header(config: dict, summary: dict) -> dict:
    """The trace-file header of a run: who ran what, and the ``checker`` section."""
    header = {k: summary.get(k) for k in ("scenario", "program", "tloss_percent", "seed")}
    header["tloss_model"] = config.get("tloss")
    if config.get("padload"):
        header["padload"] = config["padload"]
    header["checker"] = checker_section(config)
    return header


def run_checked(config: dict, trace=None) -> tuple[dict, list]:
    """Run one descent with the detail trace and check it: ``(summary, violations)``.

    ``trace``: an ``executive.trace.Trace(detail=True)`` that keeps its records (default: a new one).
    """
    from executive.trace import Trace

    from . import runner
    from .check import check_records

    if trace is None:
        trace = Trace(detail=True)
    if not trace.detail:
        raise ValueError("run_checked needs a detail trace: Trace(detail=True)")
    summary = runner.run(config, trace=trace)
    return summary, check_records(trace.records, trace_header(config, summary))
