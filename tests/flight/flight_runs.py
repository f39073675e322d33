"""Shared runs for the flight-program demonstrations of issue 4 (each run is cached per session)."""
from __future__ import annotations

import functools

from executive.trace import Trace
from tloss import runner


@functools.lru_cache(maxsize=None)
def summary(scenario=None, program=None, tloss=None, seed=None, **kw):
    return runner.run(runner.build_config(scenario, program=program, tloss=tloss, seed=seed, **kw))


def traced(scenario=None, program=None, tloss=None, seed=None, **kw):
    """(summary, records) with the summary-kind trace kept in memory."""
    tr = Trace(detail=False)
    s = runner.run(runner.build_config(scenario, program=program, tloss=tloss, seed=seed, **kw), tr)
    return s, list(tr.records)


def codes(s):
    return [a["code"] for a in s["alarms"]]
