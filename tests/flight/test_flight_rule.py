"""Issue 4 property: on the trace of random TLOSS profiles an omission raises 01466 iff <= TOOFEW (3)
throttlings completed since P66 start or the previous omission (CNTTHROT survives restarts)."""
from __future__ import annotations

import math

import pytest

from hypothesis import HealthCheck, given, settings, strategies as st
from examples_budget import examples

from flight_runs import traced

TOOFEW = 3


def check_rule(records):
    n = 0                 # throttle records since P66 start / the previous omission
    omissions = 0
    alarmed = 0
    pending = 0           # alarming omissions whose ALARM 01466 has not been recorded yet
    lost = 0              # ... and that a restart flushed before their ALARM (the job died in OMISSION)
    n1466 = 0
    for tick, kind, name, data in records:
        if kind == "throttle":
            n += 1
        elif kind == "alarm" and name == "01466":
            assert pending == 1, tick             # every 01466 comes from the omission just before it
            pending, n1466 = 0, n1466 + 1
        elif kind == "restart":
            lost, pending = lost + pending, 0
        elif kind == "omission":
            _, old, alarm = data
            omissions += 1
            # independent count of throttlings
            assert alarm == (n <= TOOFEW), (tick, n, old, alarm)
            # the recorded old CNTTHROT is -TOOFEW + n, with -0 after exactly TOOFEW
            assert old == n - TOOFEW, (tick, n, old)
            if n == TOOFEW:
                assert math.copysign(1.0, old) < 0           # ones' complement -0 counts as <= 0
            # the trace's own alarm flag agrees with BZMF on the old count
            assert alarm == (old < 0 or math.copysign(1.0, old) < 0 or old == 0)
            assert pending == 0, tick
            alarmed += alarm
            pending = int(alarm)
            n = 0
    assert n1466 + lost + pending == alarmed
    return omissions, alarmed


profiles = st.lists(st.tuples(st.floats(0.0, 60.0), st.floats(0.0, 58.0)), min_size=1, max_size=5)


@pytest.mark.slow   # over 1.5 s: CI runs it; the quick run stays under a minute
@settings(max_examples=examples(12), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(points=profiles, seed=st.integers(0, 5))
def test_01466_rule_on_random_profiles(points, seed):
    pts = sorted(points)
    if pts[0][0] > 0.0:
        pts = [(0.0, pts[0][1])] + pts
    s, rec = traced("hover-lr-bypassed", seed=seed, duration_s=60.0,
                    tloss_model={"profile": [[t, p] for t, p in pts]})
    om, al = check_rule(rec)
    assert om == s["p66"]["omissions"]


@pytest.mark.slow   # over 1.5 s: CI runs it; the quick run stays under a minute
def test_01466_rule_on_known_traces():
    # the ramp and a constant level that mixes silent and alarming omissions, restarts included
    tot_om = tot_al = 0
    for args in (dict(scenario="tloss-ramp"), dict(scenario="hover-lr-bypassed", tloss=34.0),
                 dict(scenario="hover-lr-bypassed", tloss=42.0), dict(scenario="apollo13-p66", tloss=30.0)):
        s, rec = traced(**args)
        om, al = check_rule(rec)
        tot_om += om
        tot_al += al
    assert tot_al > 0 and tot_om - tot_al > 0          # both branches exercised


@pytest.mark.slow
@settings(max_examples=examples(60), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(points=profiles, seed=st.integers(0, 50))
def test_01466_rule_on_many_random_profiles(points, seed):
    test_01466_rule_on_random_profiles.hypothesis.inner_test(points, seed)
