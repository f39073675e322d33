"""Hypothesis property tests of the machine core over random job/task/interrupt workloads and TLOSS
profiles (issue 2), using the public strategies and invariant library."""
from __future__ import annotations

from hypothesis import HealthCheck, given, settings

from executive.invariants import check, most_urgent, pool_limits
from executive.clock import TICKS_PER_SECOND as SECOND
from executive.strategies import check_gap_bound, run_workload, tloss_profiles, workloads

PROPS = settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@PROPS
@given(w=workloads(), tl=tloss_profiles())
def test_every_invariant_holds(w, tl):
    """One holder at a time, busy + idle + stolen = elapsed exactly (and matches the model and the
    idle holds), time monotonic, switches only at check points / PRIOCHNG / ENDOFJOB / JOBSLEEP, the
    running job most urgent except between check points (bounded by the workload's check spacing),
    pools within 8/5/9 with 1201/1202/1203 exactly at exhaustion, no interrupt nesting, INHINT
    exclusive."""
    recs = run_workload(w, tl)
    assert check(recs, tloss=tl, max_check_gap=check_gap_bound(w), readaccs=False) == []


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(w=workloads(max_work_mct=1000, until=20 * SECOND), tl=tloss_profiles())
def test_every_created_job_ends_sleeps_or_is_flushed(w, tl):
    """Work per job <= 6 x 1,000 MCT and at most a few dozen jobs: well under 20 s of processor time
    even at 50 % TLOSS, so a job still ready at the end means the machine lost it."""
    recs = run_workload(w, tl)
    state = {}
    for r in recs:
        if r[1] == "job_new":
            state[r[3][0]] = "new"
        elif r[1] in ("job_end", "flush", "sleep", "wake"):
            state[r[3][0]] = r[1]
    # a DAP that overruns every period restarts the machine every 100 ms: then only jobs re-created
    # after the last restart may still be running
    last_restart = max((r[0] for r in recs if r[1] == "restart"), default=-1)
    born = {r[3][0]: r[0] for r in recs if r[1] == "job_new"}
    live = [j for j, s in state.items() if s in ("new", "wake")]
    assert [j for j in live if born[j] < last_restart] == []
    if last_restart < w.until - 5 * SECOND:
        assert live == []


@PROPS
@given(w=workloads(), tl=tloss_profiles())
def test_same_workload_same_trace(w, tl):
    assert run_workload(w, tl) == run_workload(w, tl)


@settings(max_examples=60, deadline=None)
@given(w=workloads(interrupts=False, restarts=False), tl=tloss_profiles(kinds=("constant",)))
def test_pools_and_urgency_without_interrupts(w, tl):
    recs = run_workload(w, tl)
    assert pool_limits(recs) == []
    assert most_urgent(recs, max_check_gap=check_gap_bound(w), tloss=tl) == []
    assert [r[0] for r in recs] == sorted(r[0] for r in recs)
    acc = [r for r in recs if r[1] == "account"][0][3]
    assert acc[0] + acc[1] + acc[2] == acc[3] == w.until
