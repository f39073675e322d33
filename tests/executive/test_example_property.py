"""Example: your own property test with the public strategies and invariant library (README)."""
from hypothesis import given, settings

from executive.invariants import check
from executive.strategies import check_gap_bound, run_workload, tloss_profiles, workloads


@settings(max_examples=25, deadline=None)
@given(workload=workloads(), tloss=tloss_profiles(max_fraction=0.3))
def test_scheduler_keeps_its_invariants(workload, tloss):
    records = run_workload(workload, tloss)              # detail trace, ends with the account record
    violations = check(records, tloss=tloss, max_check_gap=check_gap_bound(workload), readaccs=False)
    assert violations == [], "\n".join(map(str, violations))
