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
