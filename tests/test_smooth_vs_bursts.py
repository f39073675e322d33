"""Smooth vs discrete TLOSS (issue 6): on the same scenario the thresholds of the first P66 omission and
of the first 01466 alarm found with the constant (smooth) model and with the ``bursts`` model of the same
average fraction (N MCT every 10 ms, 1 MCT = 12 ticks, so the fraction is 12 N / 10,240) differ by at
most 1 percentage point.

Scenario: hover-lr-bypassed shortened to 40 s (P66 passes every 2 s from the start).  Each threshold is
found by a 1-pp scan from 20 % to 40 % and a bisection in the last step (to 1/8 pp for the constant
model, to one MCT per burst = 0.117 pp for the bursts model).  Measured (2026-12): omission 25.750 % vs
25.781 % (220 MCT per 10 ms), 01466 32.750 % vs 32.695 % (279 MCT), printed with -s.
"""
from __future__ import annotations

import pytest

from fractions import Fraction

from tloss import runner

SCENARIO = "hover-lr-bypassed"
DURATION_S = 40.0
PERIOD_TICKS = 10_240        # 10 ms


def _events(**kw):
    s = runner.run(runner.build_config(scenario=SCENARIO, duration_s=DURATION_S, **kw))
    return s["p66"]["omissions"] > 0, any(a["code"] == "01466" for a in s["alarms"])


def constant(p):
    return _events(tloss=float(p))


def bursts(n):
    return _events(tloss_model={"bursts": {"mct": int(n), "period_ms": 10.0, "phase_ms": 0.0}})


def burst_pct(n) -> Fraction:
    return Fraction(12 * n * 100, PERIOD_TICKS)


def _first(pred, grid, refine):
    """The first grid point where ``pred`` holds, refined by bisection in the step before it."""
    prev = None
    for g in grid:
        if pred(g):
            return refine(prev, g) if prev is not None else g
        prev = g
    return None


def thresholds(run, grid, refine_step):
    cache = {}

    def ev(x):
        if x not in cache:
            cache[x] = run(x)
        return cache[x]

    out = []
    for i in (0, 1):
        def pred(x, i=i):
            return ev(x)[i]

        def refine(lo, hi, pred=pred):
            while hi - lo > refine_step:
                mid = (lo + hi) / 2 if refine_step < 1 else (lo + hi) // 2
                if pred(mid):
                    hi = mid
                else:
                    lo = mid
            return hi
        out.append(_first(pred, grid, refine))
    return out


@pytest.mark.slow   # over 1.5 s: CI runs it; the quick run stays under a minute
def test_smooth_and_burst_thresholds_agree():
    c_om, c_1466 = thresholds(constant, [Fraction(p) for p in range(20, 41)], Fraction(1, 8))
    n_grid = sorted({round(Fraction(p) * PERIOD_TICKS / 1200) for p in range(20, 41)})
    b_om, b_1466 = thresholds(bursts, n_grid, 1)
    assert None not in (c_om, c_1466, b_om, b_1466), (c_om, c_1466, b_om, b_1466)
    b_om_pct, b_1466_pct = burst_pct(b_om), burst_pct(b_1466)
    print(f"\nfirst omission: constant {float(c_om):.3f} %, bursts {float(b_om_pct):.3f} % ({b_om} MCT/10 ms); "
          f"first 01466: constant {float(c_1466):.3f} %, bursts {float(b_1466_pct):.3f} % ({b_1466} MCT/10 ms)")
    assert abs(c_om - b_om_pct) <= 1
    assert abs(c_1466 - b_1466_pct) <= 1
    assert c_om < c_1466 and b_om < b_1466
