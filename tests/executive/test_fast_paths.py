"""The dispatcher's tracing-off fast paths (processor.start_periodic's fire: a cost-only periodic handler
taken and accounted in one step inline, and the next request handled without an event of its own when it
is the very next event) must give exactly what the general path gives.  Detail tracing takes the general
path, so for random workloads whose periodic handlers are cost-only the records a run with tracing off
keeps must equal the same kinds of records of the detail run, window by window."""
from __future__ import annotations

from hypothesis import given, settings

from executive.clock import TICKS_PER_CS as CS, TICKS_PER_MCT
from executive.strategies import build_machine, tloss_profiles, workloads
from executive.trace import Trace


def _run(workload, tloss, detail):
    tr = Trace(detail=detail)
    m = build_machine(workload, tloss, tr)
    for vector, _period, _first, front, jask in workload.periodic:
        if not jask:
            m.vectors[vector] = front * TICKS_PER_MCT       # the same ticks, as a cost-only handler
    m.account_every(3 * CS + 1)
    m.run(workload.until)
    totals = m.finish()
    return tr.records, totals, m


@settings(max_examples=60, deadline=None)
@given(workload=workloads(), tloss=tloss_profiles(max_fraction=0.4))
def test_tracing_off_fast_paths_keep_every_summary_record(workload, tloss):
    on, totals_on, _ = _run(workload, tloss, True)
    off, totals_off, m = _run(workload, tloss, False)
    kinds = {r[1] for r in off}
    assert totals_off == totals_on
    assert off == [r for r in on if r[1] in kinds]


def _skeleton(detail, tloss):
    """A busy job under DOWNRUPT/T4RUPT-like cost-only trains and a T5 with a jask, 3 s in 0.25-s runs."""
    from executive import ops
    from executive.machine import Machine

    seen = []

    def busy(m, j):
        while True:
            yield ops.work(3_000)
            seen.append(m.env._now)                 # the tick of every piece's end: any shift shows
            yield ops.INH_OP
            yield ops.work(40)
            yield ops.REL_OP

    def t5(m):
        yield ops.work(25)
        yield ops.JASK_OP
        yield ops.work(170)

    tr = Trace(detail=detail)
    m = Machine(tloss, tr)
    m.vectors["DOWN"] = m.costs.ticks("interrupts", "DOWNRUPT")
    m.vectors["T4"] = m.costs.ticks("interrupts", "T4RUPT")
    m.vectors["T5"] = t5
    m.entries["BUSY"] = busy
    m.account_every(7 * CS + 3)
    m.start()
    m.spawn(0o20, "BUSY", findvac=False)
    m.start_periodic("T5", 102_400, 1000)
    m.start_periodic("T4", 122_880, 3000)
    m.start_periodic("DOWN", 20_480, 7000)
    for k in range(1, 13):
        m.run(k * 256_000)
    return tr.records + [("job piece ends", seen)], m.finish(), m


@settings(max_examples=25, deadline=None)
@given(tloss=tloss_profiles(max_fraction=0.5))
def test_requests_handled_without_their_own_event_change_nothing(tloss):
    """The DOWNRUPT train over a job with INHINT sections: many requests are the very next event and are
    handled inside the previous one's callback; the summary records and totals stay the detail run's."""
    on, totals_on, _ = _skeleton(True, tloss)
    off, totals_off, m = _skeleton(False, tloss)
    assert m.requests_inline > 0
    assert off[-1] == on[-1] and len(on[-1][1]) > 20
    kinds = {r[1] for r in off[:-1]}
    assert totals_off == totals_on
    assert off[:-1] == [r for r in on[:-1] if r[1] in kinds]
