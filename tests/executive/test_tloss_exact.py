"""TLOSS models against brute-force tick counting: P(t) and finish(t0, w) exact, and the machine's
work ends exactly where the model says (hypothesis, small cases)."""
from __future__ import annotations

import math
from fractions import Fraction

from hypothesis import given, settings, strategies as st
from examples_budget import examples

from executive import ops
from executive.stealing import Bursts, Constant, Profile, counter_train

from conftest import make, ticks

FAST = settings(max_examples=examples(150), deadline=None)


def brute_finish(P, t0, w):
    """Smallest t >= t0 with P(t) - P(t0) >= w, by stepping one tick at a time."""
    base = P(t0)
    t = t0
    while P(t) - base < w:
        t += 1
    return t


# ------------------------------------------------------------------ Bursts
def burst_P(n_mct, period, phase):
    b = n_mct * 12
    ph = phase % period

    def stolen(s):
        return s >= ph and (s - ph) % period < b

    cache = [0]

    def P(t):
        while len(cache) <= t:
            s = len(cache) - 1
            cache.append(cache[-1] + (0 if stolen(s) else 1))
        return cache[t]
    return P


@FAST
@given(n=st.integers(0, 8), extra=st.integers(1, 200), phase=st.integers(0, 400),
       t0=st.integers(0, 600), w=st.integers(1, 400))
def test_bursts_P_and_finish_match_tick_counting(n, extra, phase, t0, w):
    period = n * 12 + extra
    model = Bursts(n, period, phase)
    P = burst_P(n, period, phase)
    for t in (t0, t0 + 1, t0 + w, t0 + 3 * period):
        assert model.P(t) == P(t)
    assert model.finish(t0, w) == brute_finish(P, t0, w)


# ------------------------------------------------------------------ Constant
@FAST
@given(num=st.integers(0, 99), den=st.sampled_from([100, 7, 1000, 13]), t0=st.integers(0, 2000),
       w=st.integers(1, 500))
def test_constant_P_and_finish_match_tick_counting(num, den, t0, w):
    f = Fraction(num % den, den)
    model = Constant(f)

    def P(t):  # a counter cycle is taken as early as the fraction allows: floor of the integral
        return math.floor(t * (1 - f))
    assert model.P(t0) == P(t0)
    assert model.finish(t0, w) == brute_finish(P, t0, w)
    if t0 == 0:
        assert model.finish(0, w) == math.ceil(w / (1 - f))


# ------------------------------------------------------------------ Profile (piecewise linear)
def profile_P(points):
    """floor of the exact integral of 1 - f, f linear between integer breakpoints, summed tick by tick."""
    pts = list(points)
    if pts[0][0] > 0:
        pts.insert(0, (0, pts[0][1]))

    def right(s):   # f just after tick s
        val = pts[0][1]
        for i, (t, f) in enumerate(pts):
            if t <= s:
                val = f
                if i + 1 < len(pts) and pts[i + 1][0] > s:
                    tb, fb = pts[i + 1]
                    val = f + (fb - f) * Fraction(s - t, tb - t)
        return val

    def left(s):    # f just before tick s
        val = pts[0][1]
        for i, (t, f) in enumerate(pts):
            if t < s:
                val = f
                if i + 1 < len(pts) and pts[i + 1][0] >= s:
                    tb, fb = pts[i + 1]
                    val = f + (fb - f) * Fraction(s - t, tb - t)
        return val

    acc = [Fraction(0)]

    def P(t):
        while len(acc) <= t:
            s = len(acc) - 1
            acc.append(acc[-1] + 1 - (right(s) + left(s + 1)) / 2)
        return math.floor(acc[t])
    return P


points_st = st.lists(st.tuples(st.integers(0, 60), st.integers(0, 90)), min_size=1, max_size=4).map(
    lambda xs: [(t, Fraction(p, 100)) for t, p in sorted(xs, key=lambda x: x[0])])


@settings(max_examples=examples(80), deadline=None)
@given(points=points_st, scale=st.integers(1, 8), t0=st.integers(0, 400), w=st.integers(1, 200))
def test_profile_P_and_finish_match_tick_counting(points, scale, t0, w):
    points = [(t * scale, f) for t, f in points]
    model = Profile(points)
    P = profile_P(points)
    for t in (t0, t0 + w, t0 + 2 * w + 7):
        assert model.P(t) == P(t)
    assert model.finish(t0, w) == brute_finish(P, t0, w)


@settings(max_examples=examples(60), deadline=None)
@given(base=st.integers(0, 35), counts=st.lists(st.integers(0, 3), min_size=1, max_size=24),   # <= 95 %
       t0=st.integers(0, 1500), w=st.integers(1, 600))
def test_counter_train_finish_matches_tick_counting(base, counts, t0, w):
    """A counter train (a step every cell: the CDU offset's counts, many segments) against tick counting,
    across cells and into the base-only tail: finish's segment search by the segments' end P and its
    integer tail (issue 14) give the brute-force answer."""
    model = counter_train(Constant(Fraction(base, 100)), 60, counts)
    points = getattr(model, "points", [(0, Fraction(base, 100))])
    P = profile_P(points)
    for t in (t0, t0 + w):
        assert model.P(t) == P(t)
    assert model.finish(t0, w) == brute_finish(P, t0, w)


def test_profile_step_and_ramp_exact_values():
    # 0 % to 50 % linearly over [0, 1000), then a step to 20 %: A(1000) = 1000 - 250 = 750
    m = Profile([(0, 0), (1000, "0.5"), (1000, "0.2")])
    assert m.P(1000) == 750
    assert m.P(2000) == 750 + 800
    assert m.finish(1000, 800) == 2000
    assert m.fraction_at(500) == Fraction(1, 4)


# ------------------------------------------------------------------ the machine under each model
models_st = st.one_of(
    st.builds(lambda p: Constant(Fraction(p, 100)), st.integers(0, 90)),
    st.builds(lambda n, e, ph: Bursts(n, n * 12 + e, ph), st.integers(0, 5), st.integers(1, 150),
              st.integers(0, 300)),
    points_st.map(lambda pts: Profile([(t * 40, f) for t, f in pts])),
)


@settings(max_examples=examples(60), deadline=None)
@given(model=models_st, w=st.integers(1, 300))
def test_machine_job_ends_where_the_model_says(model, w):
    """A lone job: ADVAN 21 MCT then W MCT of processor time from tick 0 -> finish(0, (21 + W) x 12)."""
    def j(m, job):
        yield ops.work(w)

    m, tr = make(model, J=j)
    m.spawn(0o20, "J")
    end = model.finish(0, (21 + w + 40) * 12)
    m.run(end + 1)
    acc = m.finish()
    assert ticks(tr, "job_end") == [model.finish(0, (21 + w) * 12)]
    assert acc["busy"] == (21 + w + 40) * 12
    assert acc["busy"] + acc["idle"] + acc["stolen"] == acc["elapsed"] == end + 1
    assert acc["stolen"] == (end + 1) - model.P(end + 1)


@settings(max_examples=examples(60), deadline=None)
@given(model=models_st, t0=st.integers(0, 5000), d=st.integers(0, 5000), w=st.integers(0, 3000))
def test_no_model_gives_more_processor_time_than_elapses(model, t0, d, w):
    """P(t0 + d) - P(t0) <= d, so finish(t0, w) >= t0 + w: the dispatcher's horizon test (Processor._schedule)
    decides from now + w alone when that already reaches the horizon."""
    assert 0 <= model.P(t0 + d) - model.P(t0) <= d
    assert model.finish(t0, w) >= t0 + w
