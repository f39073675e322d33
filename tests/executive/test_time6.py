"""TIME6 as a one-shot interrupt timer (executive.processor.arm_t6), hand-worked in ticks.

TIME6 pulses fall at 320 + 640 k ticks (the odd phase of the 3200-Hz scaler); TIME6 := N counts down to
-0 in N pulses and the next pulse's ZOUT requests T6RUPT (T6-RUPT_PROGRAMS p.1395 convention 3.C.IV).
So N = 1 written at tick 0 counts at 320 (to -0) and requests at 960.
"""
from __future__ import annotations

import pytest
from hypothesis import given, settings, strategies as st

from executive import ops
from executive.clock import TICKS_PER_TIME6, TIME6_PHASE, time6_fire_tick

from conftest import MCT, make, recs


def test_fire_tick_hand_worked():
    assert time6_fire_tick(0, 1) == 960
    assert time6_fire_tick(319, 1) == 960           # first pulse strictly after the write: 320
    assert time6_fire_tick(320, 1) == 1600          # written on a pulse: that pulse does not count
    # 22 counts (the 13.75-ms minimum impulse) from tick 1000: pulses at 1600, 2240, ...; the 22nd brings
    # TIME6 to -0 at 1600 + 21*640 = 15040, the request one pulse later
    assert time6_fire_tick(1000, 22) == 15680


@settings(max_examples=200, deadline=None)
@given(now=st.integers(0, 10**9), counts=st.integers(0, 16383))
def test_fire_tick_property(now, counts):
    t = time6_fire_tick(now, counts)
    assert (t - TIME6_PHASE) % TICKS_PER_TIME6 == 0                 # on a TIME6 pulse
    assert counts * TICKS_PER_TIME6 < t - now <= (counts + 1) * TICKS_PER_TIME6


def _t6_machine(handler_mct=76):
    fired = []

    def t6(m):
        fired.append(m.env.now)
        yield ops.work(handler_mct)

    m, tr = make()
    m.vectors["T6"] = t6
    return m, tr, fired


def test_t6rupt_taken_at_the_exact_tick_and_costs_its_handler():
    m, tr, fired = _t6_machine()
    m.at(1000, m.arm_t6, 22)
    m.run(40_000)
    m.finish()
    assert fired == [15680]
    r = recs(tr, "rupt", "rupt_end")
    assert [(x[0], x[1], x[2]) for x in r] == [(15680, "rupt", "T6"), (15680 + 76 * MCT, "rupt_end", "T6")]
    assert m.t6_at is None


def test_rearm_replaces_and_disarm_cancels():
    m, tr, fired = _t6_machine()
    m.at(0, m.arm_t6, 100)         # would fire at 320 + 100*640 = 64,320
    m.at(5000, m.arm_t6, 2)        # replaces: pulses 5440, 6080 (-0), request 6720
    m.at(7000, m.arm_t6, 10)       # fires at 7360 + 10*640 = 13,760 ...
    m.at(8000, m.disarm_t6)        # ... but is stopped
    m.run(100_000)
    m.finish()
    assert fired == [6720]


def test_t6_waits_for_a_running_interrupt_and_outranks_t5():
    """No nesting: a T6 request during a T5 handler waits until its RESUME; when T5 and T6 are both
    waiting, T6 (first in the hardware order) is taken first."""
    order = []

    def t5(m):
        order.append(("T5", m.env.now))
        yield ops.work(1000)            # 12,000 ticks

    def t6(m):
        order.append(("T6", m.env.now))
        yield ops.work(76)

    def blocker(m):
        yield ops.work(500)             # 6,000 ticks, both requests arrive meanwhile

    m, tr = make()
    m.vectors.update(T5=t5, T6=t6, UP=blocker)
    m.at(0, m.request, "UP")
    m.at(100, m.arm_t6, 1)              # request at 960, while UP runs
    m.at(2000, m.request, "T5")         # also while UP runs
    m.run(100_000)
    m.finish()
    assert order == [("T6", 6000), ("T5", 6000 + 76 * MCT)]


def test_no_t6_no_change():
    """A machine that never arms TIME6 has no T6 record and no T6 state beyond the idle defaults."""
    m, tr, fired = _t6_machine()
    m.run(50_000)
    m.finish()
    assert fired == [] and m.t6_at is None and not recs(tr, "rupt")


def test_arm_needs_a_count_of_zero_or_more():
    """TIME6 := +0 (two jet events at one instant, T6JOB re-arms with T6NEXT = 0): the next pulse's DINC
    finds +0 and its ZOUT requests at once -- the spec's 'two T6RUPTs ~0.6 ms apart'."""
    assert time6_fire_tick(1000, 0) == 1600
    m, tr, fired = _t6_machine()
    with pytest.raises(ValueError):
        m.arm_t6(-1)
