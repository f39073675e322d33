"""The public strategies (executive.strategies) reach the states the property tests are meant to cover,
and check their arguments eagerly, as hypothesis's own strategies do.

A property test over ``workloads()`` proves nothing about CHANG, PRIOCHNG or the restart if its draws
never get there; ``find_any`` (the idiom of hypothesis's own test suite: ``find`` without shrinking,
no example database) searches the strategy for one run that does.  The search is derandomized, so
each test examines the same draws every time and either always passes or always fails.
"""
from __future__ import annotations

from fractions import Fraction

import pytest
from hypothesis import HealthCheck, Phase, find, settings, strategies as st
from hypothesis.errors import InvalidArgument, NoSuchExample

from executive import stealing
from executive.clock import TICKS_PER_CS, TICKS_PER_SECOND
from executive.strategies import TLOSS_KINDS, run_workload, tloss_profiles, workloads

# enough draws for the rarest state (a 31201: six FINDVAC jobs alive at once, about one draw in 40),
# with room to spare; the search stops at the first hit
REACH = settings(max_examples=2000, database=None, derandomize=True, deadline=None,
                 phases=[Phase.generate], suppress_health_check=list(HealthCheck))


def find_any(strategy, condition, settings=REACH):
    """An example of ``strategy`` satisfying ``condition`` (no shrinking); fails if none is found."""
    return find(strategy, condition, settings=settings)


_RUNS = st.tuples(workloads(), tloss_profiles())      # (workload, TLOSS model)


def find_run(condition):
    """A drawn (workload, TLOSS) whose run's records satisfy ``condition``, and those records (the run
    is deterministic, so running it again gives the records the search saw)."""
    workload, tloss = find_any(_RUNS, lambda wt: condition(run_workload(*wt)))
    return workload, tloss, run_workload(workload, tloss)


def _dispatched(how):
    return lambda recs: any(r[1] == "dispatch" and r[3][2] == how for r in recs)


def _alarm(code):
    return lambda recs: any(r[1] == "alarm" and r[2] == code for r in recs)


@pytest.mark.parametrize("how", ["CHANG", "PRIOCHNG"])
def test_reaches_a_switch(how):
    """CHANG: a job at a check point gives way to a more urgent one; PRIOCHNG: a job lowers itself
    below a waiting one and hands over at once."""
    workload, tloss, recs = find_run(_dispatched(how))
    assert _dispatched(how)(recs)


@pytest.mark.parametrize("code,why", [("31201", "no VAC area"), ("31202", "no core set"),
                                      ("31203", "waitlist full")])
def test_reaches_each_pool_alarm(code, why):
    workload, tloss, recs = find_run(_alarm(code))
    alarm = next(r for r in recs if r[1] == "alarm" and r[2] == code)
    assert alarm[3][0] == "BAILOUT"                                # 1201/1202/1203 are BAILOUTs
    assert any(r[1] == "restart" and r[0] == alarm[0] for r in recs)  # ... and restart at that tick


def test_reaches_a_restart_that_rebuilds_a_group():
    def rebuilt(recs):
        return any(r[1] == "restart" and r[3][0] for r in recs)
    workload, tloss, recs = find_run(rebuilt)
    restart = next(r for r in recs if r[1] == "restart" and r[3][0])
    groups = {g for g, *_ in workload.phases}
    assert set(restart[3][0]) <= groups


def test_reaches_a_dap_overrun():
    workload, tloss, recs = find_run(_alarm("32000"))
    assert any(r[1] == "dap_bailout" for r in recs)
    assert any(v[0] == "T5" for v in workload.periodic)


@pytest.mark.parametrize("kind", TLOSS_KINDS)
def test_tloss_profiles_reach_every_kind_with_stolen_time(kind):
    # counter sources build a Profile (or a Constant when they never switch)
    cls = {"constant": stealing.Constant, "profile": stealing.Profile, "bursts": stealing.Bursts,
           "counters": (stealing.Profile, stealing.Constant)}
    horizon = 3 * TICKS_PER_SECOND
    model = find_any(tloss_profiles(kinds=(kind,)), lambda m: m.P(horizon) < horizon)
    assert isinstance(model, cls[kind])


# ------------------------------------------------------------------ eager argument checks
@pytest.mark.parametrize("kwargs", [
    {"max_jobs": 0}, {"max_jobs": 2.5}, {"max_jobs": True}, {"max_tasks": -1}, {"max_work_mct": 0},
    {"interrupts": 1}, {"restarts": None}, {"until": 0}, {"until": 1.5},
])
def test_workloads_rejects_bad_arguments_at_once(kwargs):
    with pytest.raises(InvalidArgument):
        workloads(**kwargs)                     # no draw: the check is eager


@pytest.mark.parametrize("kwargs", [
    {"max_fraction": 1}, {"max_fraction": 1.0}, {"max_fraction": -0.1}, {"max_fraction": float("nan")},
    {"max_fraction": "0.3"}, {"max_fraction": True},
    {"kinds": ()}, {"kinds": "constant"}, {"kinds": ["constant"]}, {"kinds": ("constant", "ramp")},
    {"kinds": ("bursts", "bursts")}, {"horizon": 0},
])
def test_tloss_profiles_rejects_bad_arguments_at_once(kwargs):
    with pytest.raises(InvalidArgument):
        tloss_profiles(**kwargs)


def test_strategies_take_keyword_arguments_only():
    with pytest.raises(TypeError):
        workloads(5)
    with pytest.raises(TypeError):
        tloss_profiles(0.3)


@pytest.mark.parametrize("max_fraction", [0, 0.3, 0.999])
def test_tloss_profiles_keep_within_max_fraction(max_fraction):
    """The bound is exact: 0.3 means 3/10, and no drawn model steals more at any tick."""
    bound = Fraction(str(max_fraction))

    def too_much(model):
        return any(model.fraction_at(t) > bound for t in range(0, 3 * TICKS_PER_SECOND + 1, 10 * TICKS_PER_CS))
    with pytest.raises(NoSuchExample):
        find(tloss_profiles(max_fraction=max_fraction, kinds=("constant", "profile", "counters")), too_much,
             settings=settings(REACH, max_examples=200))
