"""executive.stealing.counter_train: counter increments per cell on a constant base, exact in ticks."""
from __future__ import annotations

from fractions import Fraction

from hypothesis import given, settings, strategies as st

from executive.stealing import Constant, Profile, counter_train

CELL = 10_240          # 10 ms


def test_hand_worked_cells():
    """Cells 0..3 carry 0, 2, 2, 0 counts: 2 x 12 ticks stolen in each of cells 1 and 2, evenly."""
    m = counter_train(Constant(0), CELL, [0, 2, 2, 0])
    assert isinstance(m, Profile)
    assert m.P(CELL) == CELL                              # nothing stolen in cell 0
    assert m.P(2 * CELL) == 2 * CELL - 24
    assert m.P(4 * CELL) == 4 * CELL - 48
    assert m.P(CELL + CELL // 2) == CELL + CELL // 2 - 12   # half of cell 1: half of its 24 ticks
    assert m.fraction_at(CELL) == Fraction(24, CELL)
    assert m.fraction_at(10 * CELL) == 0                 # after the train: the base alone
    # 10,000 processor ticks from the start of cell 1: at 1 - 24/10240 they take ceil(10000 / (1 - 24/10240))
    assert m.finish(CELL, 10_000) == CELL + -(-10_000 * CELL // (CELL - 24))


def test_on_a_constant_base_and_no_counts():
    base = Constant(Fraction(3, 20))
    assert counter_train(base, CELL, [0, 0, 0]) is base
    m = counter_train(base, CELL, [1])
    assert m.fraction_at(0) == Fraction(3, 20) + Fraction(12, CELL)
    assert m.fraction_at(CELL) == Fraction(3, 20)


@settings(max_examples=60, deadline=None)
@given(counts=st.lists(st.integers(0, 6), min_size=1, max_size=40), t0=st.integers(0, 50 * CELL),
       w=st.integers(1, 20 * CELL))
def test_finish_is_the_first_tick_with_enough_processor_time(counts, t0, w):
    m = counter_train(Constant(Fraction(1, 10)), CELL, counts)
    t = m.finish(t0, w)
    assert m.P(t) - m.P(t0) >= w and m.P(t - 1) - m.P(t0) < w
    stolen = sum(counts) * 12
    assert (len(counts) * CELL - m.P(len(counts) * CELL)) >= stolen      # the base's share on top


def test_from_numerators_is_the_profile_of_those_fractions():
    """Points 0:1/10, 2000:1/10, 2000:1/4 (as 40/400, 40/400, 100/400) and a ramp to 1/8 at 6000: the same
    model as Profile() of the fractions, in P, finish, fraction_at and points (the common denominator
    reduced to 40)."""
    pts = [(0, Fraction(1, 10)), (2000, Fraction(1, 10)), (2000, Fraction(1, 4)), (6000, Fraction(1, 8))]
    a = Profile(pts)
    b = Profile.from_numerators([0, 2000, 2000, 6000], [40, 40, 100, 50], 400)
    assert b._D == 40 and b.points == a.points
    for t in (0, 1, 1999, 2000, 2001, 4000, 5999, 6000, 10_000):
        assert b.P(t) == a.P(t) and b.fraction_at(t) == a.fraction_at(t)
        assert b.finish(t, 3000) == a.finish(t, 3000)
    # P(2000) = floor(2000 x 9/10) = 1800 by hand
    assert b.P(2000) == 1800


def test_from_numerators_checks_as_the_constructor_does():
    import pytest
    with pytest.raises(ValueError, match=r"must lie in \[0, 1\): 1.0"):
        Profile.from_numerators([0, 10], [3, 4], 4)
    with pytest.raises(ValueError, match="times decrease"):
        Profile.from_numerators([10, 5], [1, 1], 4)
    p = Profile.from_numerators([100], [1], 4)              # a leading (0, f) as Profile() adds it
    assert p.points == [(0, Fraction(1, 4)), (100, Fraction(1, 4))]


def test_with_step_by_hand():
    """A step of 1/20 at tick 500 on a step profile, and on a ramp (interpolated at the step's tick)."""
    p = Profile([(0, Fraction(1, 10)), (1000, Fraction(1, 10)), (1000, Fraction(1, 5))]).with_step(500, Fraction(1, 20))
    assert p.points == [(0, Fraction(1, 10)), (500, Fraction(1, 10)), (500, Fraction(3, 20)),
                        (1000, Fraction(3, 20)), (1000, Fraction(1, 4))]
    r = Profile([(0, 0), (1000, Fraction(1, 5))]).with_step(500, Fraction(1, 10))
    assert r.points == [(0, 0), (500, Fraction(1, 10)), (500, Fraction(1, 5)), (1000, Fraction(3, 10))]
    # at a tick that already has points: the first is kept before the step, the last raised after it
    s = Profile([(0, 0), (500, 0), (500, Fraction(1, 10))]).with_step(500, Fraction(1, 10))
    assert s.points == [(0, 0), (500, 0), (500, Fraction(1, 5))]
    # after the last point
    e = Profile([(0, Fraction(1, 10))]).with_step(700, Fraction(1, 10))
    assert e.points == [(0, Fraction(1, 10)), (700, Fraction(1, 10)), (700, Fraction(1, 5))]


@settings(max_examples=40, deadline=None)
@given(counts=st.lists(st.integers(0, 6), min_size=1, max_size=30), onset=st.integers(1, 40 * CELL),
       pct=st.integers(0, 40))
def test_with_step_equals_the_fraction_arithmetic(counts, onset, pct):
    """with_step on a counter train gives the Profile built point by point with Fractions."""
    m = counter_train(Constant(0), CELL, counts)
    if not isinstance(m, Profile):
        m = Profile([(0, m.f)])
    f = Fraction(pct, 100)
    before = [p for p in m.points if p[0] < onset]
    at = [p for p in m.points if p[0] == onset]
    after = [p for p in m.points if p[0] > onset]
    left = at[0][1] if at else before[-1][1]
    right = at[-1][1] if at else before[-1][1]
    want = Profile(before + [(onset, left), (onset, right + f)] + [(t, g + f) for t, g in after])
    got = m.with_step(onset, f)
    assert got.points == want.points
    for t in (onset - 1, onset, onset + 1, 50 * CELL):
        assert got.P(t) == want.P(t)


def test_trace_changes_are_the_changes_as_floats():
    """Steps and a sampled ramp: trace_changes() is [(t, float(f))] of changes()."""
    p = Profile([(0, Fraction(1, 3)), (1000, Fraction(1, 3)), (1000, Fraction(1, 7)), (9_000_000, Fraction(2, 9))])
    assert p.trace_changes() == [(t, float(f)) for t, f in p.changes()]
    assert len(p.changes()) > 4                           # the ramp is sampled every 2 s
    assert Constant(Fraction(3, 20)).trace_changes() == [(0, 0.15)]
