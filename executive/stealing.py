"""Cycle stealing: how much processor time counter increments take (TLOSS), as a function of time.

Every model answers two questions exactly, in integer master-clock ticks:

- ``P(t)``: processor ticks left to the program in ``[0, t)`` (``t - P(t)`` were stolen);
- ``finish(t0, w)``: the first tick ``t >= t0`` by which ``w`` processor ticks have been available
  since ``t0`` (``P(t) - P(t0) >= w``).

For the smooth models ``P(t) = floor(A(t))`` with ``A(t)`` the integral of the non-stolen fraction
``1 - f``: counter cycles are taken as early as the fraction allows, so a work of ``W`` ticks started
at 0 under constant ``f`` ends at exactly ``ceil(W / (1 - f))``.  Fractions are exact rationals
(``fractions.Fraction``): percentages given as decimal strings stay exact (15.00 % is 3/20).

Models:
- ``Constant(f)``: a constant stolen fraction;
- ``Profile(points)``: piecewise-linear over time (``(tick, fraction)`` points; steps are allowed by
  repeating a tick); constant after the last point;
- ``counter_sources(sources)``: counter inputs given as increments per second (1 MCT each), each
  switched on and off at given times: a piecewise-constant ``Profile`` (two radar CDUs at 6,400/s
  each steal exactly 12,800 x 12 / 1,024,000 = 15 %);
- ``counter_train(base, cell_ticks, counts)``: a constant base plus counter increments given per cell of
  ``cell_ticks`` (``counts[k]`` increments, 1 MCT each, spread evenly over cell k): the CDU counts an
  open-loop attitude offset moves every 10 ms (tloss/scenario.py [disturbance]);
- ``Bursts(n_mct, period, phase)``: ``n_mct`` MCT stolen in one block every ``period`` ticks, the
  discrete counterpart used to validate the smooth models.
"""
from __future__ import annotations

import bisect
import math
from fractions import Fraction
from decimal import Decimal

from .clock import TICKS_PER_MCT, TICKS_PER_SECOND

__all__ = ["as_fraction", "Constant", "Profile", "counter_sources", "counter_train", "Bursts"]


def as_fraction(x) -> Fraction:
    """An exact fraction from an int, Fraction, Decimal, decimal string or float (floats via repr)."""
    if isinstance(x, Fraction):
        return x
    if isinstance(x, (int, Decimal)):
        return Fraction(x)
    if isinstance(x, str):
        return Fraction(Decimal(x))
    if isinstance(x, float):
        if not math.isfinite(x):
            raise ValueError(f"not a finite number: {x!r}")
        return Fraction(Decimal(repr(x)))
    raise TypeError(f"cannot make a fraction of {x!r}")


def _check_fraction(f: Fraction) -> Fraction:
    if not (0 <= f < 1):
        raise ValueError(f"a stolen fraction must lie in [0, 1): {float(f)!r}")
    return f


class Constant:
    """A constant stolen fraction ``f`` (0 <= f < 1)."""

    __slots__ = ("f", "_p", "_q", "_qp")

    def __init__(self, f):
        self.f = _check_fraction(as_fraction(f))
        self._p = self.f.numerator
        self._q = self.f.denominator
        self._qp = self._q - self._p

    def P(self, t: int) -> int:
        # floor(t * (q - p) / q)
        return (t * self._qp) // self._q

    def finish(self, t0: int, w: int) -> int:
        # smallest t with floor(t (q-p)/q) >= X  <=>  t >= X q / (q-p)
        x = (t0 * self._qp) // self._q + w
        t = -((-x * self._q) // self._qp)
        return t if t > t0 else t0             # w = 0: t0 itself (the formula alone may give an earlier tick)

    def fraction_at(self, t: int) -> Fraction:
        return self.f

    def changes(self):
        """(tick, fraction) where the fraction changes: for the trace."""
        return [(0, self.f)]

    def trace_changes(self):
        """``changes()`` with each fraction as the float a ``tloss`` trace record carries."""
        return [(0, float(self.f))]

    def describe(self) -> str:
        return f"constant {float(self.f) * 100:.4g} %"


class Profile:
    """Piecewise-linear stolen fraction through ``points`` = [(tick, fraction), ...].

    Ticks must not decrease; a repeated tick makes a step.  Before the first point the first
    fraction holds, after the last point the last one.
    """

    def __init__(self, points):
        pts = [(int(t), _check_fraction(as_fraction(f))) for t, f in points]
        D = 1
        for _, f in pts:
            D = math.lcm(D, f.denominator)
        self._setup([t for t, _ in pts], [f.numerator * (D // f.denominator) for _, f in pts], D)

    @classmethod
    def from_numerators(cls, ticks, nums, D: int) -> "Profile":
        """The profile through ``(ticks[i], nums[i] / D)``: the same model ``Profile(points)`` builds from
        those fractions, made without a ``Fraction`` per point (a counter train has tens of thousands of
        points).  Checked in integers as ``__init__`` checks: 0 <= nums[i] < D, ticks not decreasing, the
        first tick >= 0."""
        ticks = [int(t) for t in ticks]
        nums = [int(n) for n in nums]
        D = int(D)
        if len(ticks) != len(nums):
            raise ValueError("a profile needs one numerator per tick")
        if D <= 0:
            raise ValueError("a profile's common denominator must be positive")
        bad = next((n for n in nums if not 0 <= n < D), None)
        if bad is not None:
            raise ValueError(f"a stolen fraction must lie in [0, 1): {bad / D!r}")
        self = cls.__new__(cls)
        self._setup(ticks, nums, D)
        return self

    def _setup(self, ticks: list, nums: list, D: int) -> None:
        """The checks both constructors make (at least one point, ticks not decreasing, none before 0),
        a leading (0, f) when the first tick is later, the common denominator reduced, then ``_build``."""
        if not ticks:
            raise ValueError("a profile needs at least one point")
        for ta, tb in zip(ticks, ticks[1:]):
            if tb < ta:
                raise ValueError(f"profile times decrease ({ta} then {tb})")
        if ticks[0] > 0:
            ticks.insert(0, 0)
            nums.insert(0, nums[0])
        elif ticks[0] < 0:
            raise ValueError("profile times must be >= 0")
        g = math.gcd(D, *nums)                     # the smallest common denominator
        if g > 1:
            D //= g
            nums = [n // g for n in nums]
        self._build(ticks, nums, D)
        self._points = None

    def _build(self, ticks: list, num: list, D: int) -> None:
        """Everything P, finish and fraction_at read, from the points as integers ``num[i] / D``."""
        # segments (t_a, t_b, p_a, p_b) and A the integral of (1 - f), all in integers: every fraction is
        # p / D over one common denominator D, so A(t_a) = A2 / (2 D) with A2 an integer; each segment
        # carries (c0, c1, c2, M) with floor(A(t_a + d)) = (c0 + c1 d - c2 d^2) // M exactly
        # (A(t_a + d) = A(t_a) + d - f_a d - (f_b - f_a) d^2 / (2 L), times M = 4 L D^2)
        segs = []
        coef = []
        a_start = []                               # A2 at each segment's start
        a2 = 0
        D2 = 2 * D
        DD4 = 4 * D * D
        D4 = 4 * D
        for k in range(len(ticks) - 1):
            ta = ticks[k]
            tb = ticks[k + 1]
            if tb == ta:
                continue
            pa, pb = num[k], num[k + 1]
            segs.append((ta, tb, pa, pb))
            a_start.append(a2)
            L = tb - ta
            M = L * DD4
            coef.append((a2 * L * D2, M - L * D4 * pa, (pb - pa) * D2, M))
            a2 += L * (D2 - pa - pb)
        self._segs = segs
        self._coef = coef
        self._D = D
        self._ticks = ticks
        self._nums = num
        a = Fraction(a2, D2)                       # A at the last point
        ft = Fraction(num[-1], D)
        self._tail = (ticks[-1], ft, a)
        self._tailc = (ticks[-1], a.numerator * ft.denominator, (ft.denominator - ft.numerator) * a.denominator,
                       a.denominator * ft.denominator)
        self._starts = [sg[0] for sg in segs]
        # for finish(): each segment's P at its end (for an integer x, A(t_b) >= x exactly when
        # floor(A(t_b)) >= x), A at each start (for the guess, as A2 / 2D) and the tail's A as an exact
        # ceiling and a numerator/denominator pair
        self._pend = [(c0 + c1 * (tb - ta) - c2 * (tb - ta) ** 2) // M
                      for (ta, tb, _, _), (c0, c1, c2, M) in zip(segs, coef)]
        self._a2 = a_start
        self._d2 = D2
        # the guess's slope terms as floats: n / D is the correctly rounded float of the fraction, as
        # float(Fraction) is
        self._kc = [((pb / D - pa / D) / (2 * (tb - ta)), 1.0 - pa / D) for ta, tb, pa, pb in segs]
        self._tail_ceil = -((-a.numerator) // a.denominator)
        self._tail_div = (a.numerator, a.denominator, ft.numerator, ft.denominator)

    @property
    def points(self) -> list:
        """The points [(tick, Fraction)], a leading (0, f) added when the first tick was later."""
        if self._points is None:
            D = self._D
            self._points = [(t, Fraction(n, D)) for t, n in zip(self._ticks, self._nums)]
        return self._points

    def with_step(self, t: int, f) -> "Profile":
        """This profile plus the stolen fraction ``f`` from tick ``t`` > 0 on: a step at ``t`` (the points
        before ``t`` kept, the fraction just before ``t`` and the last one at ``t`` + ``f`` after it, every
        later point raised by ``f``; between two points the fraction at ``t`` is interpolated)."""
        t = int(t)
        if t <= 0:
            raise ValueError("a step needs a tick > 0")
        f = as_fraction(f)
        ticks, nums, D = self._ticks, self._nums, self._D
        lo = bisect.bisect_left(ticks, t)          # ticks[:lo] < t
        hi = bisect.bisect_right(ticks, t)         # ticks[lo:hi] == t, ticks[hi:] > t
        if hi > lo:
            left, right = Fraction(nums[lo], D), Fraction(nums[hi - 1], D)
        elif hi < len(ticks):
            ta, tb = ticks[lo - 1], ticks[lo]
            left = right = Fraction(nums[lo - 1], D) + Fraction(nums[lo] - nums[lo - 1], D) * Fraction(t - ta, tb - ta)
        else:
            left = right = Fraction(nums[-1], D)
        right = right + f
        E = math.lcm(D, left.denominator, right.denominator, f.denominator)
        k = E // D
        step = f.numerator * (E // f.denominator)
        out_t = ticks[:lo] + [t, t] + ticks[hi:]
        out_n = ([n * k for n in nums[:lo]] + [left.numerator * (E // left.denominator),
                                                right.numerator * (E // right.denominator)]
                 + [n * k + step for n in nums[hi:]])
        return Profile.from_numerators(out_t, out_n, E)

    def P(self, t: int) -> int:
        tt, n0, n1, den = self._tailc
        if t >= tt:
            return (n0 + (t - tt) * n1) // den
        i = bisect.bisect_right(self._starts, t) - 1
        if i < 0:
            i = 0
        c0, c1, c2, M = self._coef[i]
        d = t - self._starts[i]
        return (c0 + c1 * d - c2 * d * d) // M


    def finish(self, t0: int, w: int) -> int:
        x = self.P(t0) + w
        # in the constant tail (A(tt) <= x, i.e. ceil(A(tt)) <= x for an integer x):
        # t = tt + ceil((x - A(tt)) / (1 - ft)), in integers
        if self._tail_ceil <= x:
            an, ad, fn, fd = self._tail_div
            num = (x * ad - an) * fd
            den = ad * (fd - fn)
            t = self._tail[0] - ((-num) // den)
            return max(t, t0)
        # the first segment from the one holding t0 whose end reaches x (segments ending at or before
        # t0 cannot hold it; P at the segments' ends does not decrease)
        first = bisect.bisect_right(self._starts, t0) - 1
        i = bisect.bisect_left(self._pend, x, first if first > 0 else 0)
        ta = self._starts[i]
        c0, c1, c2, M = self._coef[i]
        if not c2:
            # a constant segment (a counter train has only these): P(ta + d) = (c0 + c1 d) // M, so the
            # first d with P >= x is ceil((x M - c0) / c1), exactly (c1 = 4 L D (D - p) > 0)
            t = ta - ((c0 - x * M) // c1)
            return t if t > t0 else t0
        # solve a + (1 - fa) d - k d^2 = x for d in [0, L], k = (fb - fa) / (2 L), in the
        # cancellation-free form d = 2 (x - a) / (c1 + sqrt(c1^2 - 4 k (x - a))): a close guess, which
        # _first_at_least makes exact
        k, c1 = self._kc[i]
        xa = x - self._a2[i] / self._d2
        d = 2.0 * xa / (c1 + math.sqrt(max(c1 * c1 - 4.0 * k * xa, 0.0)))
        return self._first_at_least(x, max(t0, ta + int(d)), t0)

    def _first_at_least(self, x: int, guess: int, lo: int) -> int:
        """The smallest tick t >= lo with P(t) >= x, searched exactly around a close guess."""
        P = self.P
        if P(guess) >= x:
            hi = guess
            step = 1
            low = guess - 1
            while low > lo and P(low) >= x:
                hi = low
                step *= 2
                low = hi - step
            low = max(low, lo - 1)
        else:
            low = guess
            step = 1
            hi = guess + 1
            while P(hi) < x:
                low = hi
                step *= 2
                hi = low + step
        # invariant: P(low) < x (or low < lo), P(hi) >= x
        while hi - low > 1:
            mid = (low + hi) // 2
            if mid >= lo and P(mid) >= x:
                hi = mid
            else:
                low = mid
        return max(hi, lo)

    def fraction_at(self, t: int) -> Fraction:
        tt, ft, _ = self._tail
        if t >= tt:
            return ft
        i = bisect.bisect_right(self._starts, t) - 1
        ta, tb, pa, pb = self._segs[i]
        return Fraction(pa * (tb - ta) + (pb - pa) * (t - ta), self._D * (tb - ta))

    def _change_values(self, sample: int):
        """(tick, numerator, denominator) of every point, and along a sloped segment a sample every
        ``sample`` ticks: what ``changes`` and ``trace_changes`` give, from the integer numerators."""
        ticks, nums, D = self._ticks, self._nums, self._D
        for k in range(len(ticks) - 1):
            ta, pa = ticks[k], nums[k]
            yield ta, pa, D
            tb, pb = ticks[k + 1], nums[k + 1]
            if pb != pa and tb > ta:
                L = tb - ta
                t = ta + sample
                while t < tb:
                    yield t, pa * L + (pb - pa) * (t - ta), D * L
                    t += sample
        yield ticks[-1], nums[-1], D

    def changes(self, sample: int = 2 * TICKS_PER_SECOND):
        """(tick, fraction) for the trace: every point, and along a sloped segment a sample every
        ``sample`` ticks (2 s by default) so that a timeline can draw a ramp."""
        return [(t, Fraction(n, d)) for t, n, d in self._change_values(sample)]

    def trace_changes(self, sample: int = 2 * TICKS_PER_SECOND):
        """``changes(sample)`` with each fraction as the float a ``tloss`` trace record carries (``n / d``
        of two ints is the correctly rounded float, as ``float(Fraction(n, d))`` is), without a
        ``Fraction`` per point."""
        return [(t, n / d) for t, n, d in self._change_values(sample)]

    def describe(self) -> str:
        return "profile " + ", ".join(f"{t / TICKS_PER_SECOND:g}s:{float(f) * 100:.4g}%" for t, f in self.points)


def counter_sources(sources) -> Profile | Constant:
    """A piecewise-constant model from counter inputs.

    ``sources`` = [(counts_per_second, start_tick, stop_tick_or_None), ...]; each count costs
    1 MCT = 12 ticks of the 1,024,000 ticks in a second.
    """
    edges = {0}
    srcs = []
    for rate, start, stop in sources:
        r = as_fraction(rate)
        if r < 0:
            raise ValueError("a counter rate cannot be negative")
        srcs.append((r, int(start), None if stop is None else int(stop)))
        edges.add(int(start))
        if stop is not None:
            edges.add(int(stop))
    ts = sorted(edges)

    def frac(t):
        s = sum((r for r, a, b in srcs if a <= t and (b is None or t < b)), Fraction(0))
        return s * TICKS_PER_MCT / TICKS_PER_SECOND

    if len(ts) == 1:
        return Constant(frac(0))
    pts = []
    prev = None
    for t in ts:
        f = frac(t)
        if prev is not None:
            pts.append((t, prev))
        pts.append((t, f))
        prev = f
    return Profile(pts)


def counter_train(base, cell_ticks: int, counts) -> Profile | Constant:
    """``base`` (a ``Constant``) plus counter increments per cell: cell k = [k cell_ticks, (k+1) cell_ticks)
    carries ``counts[k]`` increments of 1 MCT each, taken evenly over the cell; after the last cell the
    base alone.  Consecutive cells with equal counts are one step of the resulting ``Profile``."""
    if not isinstance(base, Constant):
        raise ValueError("a counter train can only be added to a constant stolen fraction")
    cell_ticks = int(cell_ticks)
    if cell_ticks <= 0:
        raise ValueError("counter-train cells must be a positive number of ticks")
    # every fraction over one denominator: f0 = p0 / q0 and a cell's counts n x 12 / cell_ticks
    f0 = base.f
    D = math.lcm(f0.denominator, cell_ticks)
    base_num = f0.numerator * (D // f0.denominator)
    per_count = TICKS_PER_MCT * (D // cell_ticks)
    ticks: list = []
    nums: list = []
    prev = None
    n_cells = 0
    for k, n in enumerate(counts):
        n = int(n)
        if n < 0:
            raise ValueError("a counter train cannot have negative counts")
        n_cells = k + 1
        if n == prev:
            continue
        v = base_num + n * per_count
        t = k * cell_ticks
        if ticks:
            ticks.append(t)
            nums.append(nums[-1])
        ticks.append(t)
        nums.append(v)
        prev = n
    if not ticks or (len(ticks) == 1 and nums[0] == base_num):
        return base
    end = n_cells * cell_ticks
    ticks += [end, end]
    nums += [nums[-1], base_num]
    return Profile.from_numerators(ticks, nums, D)


class Bursts:
    """``n_mct`` MCT stolen in one block every ``period`` ticks, the first block at ``phase``."""

    __slots__ = ("b", "period", "phase", "n_mct")

    def __init__(self, n_mct: int, period: int, phase: int = 0):
        self.n_mct = int(n_mct)
        self.b = int(n_mct) * TICKS_PER_MCT
        self.period = int(period)
        self.phase = int(phase) % self.period if period else 0
        if self.period <= 0 or not (0 <= self.b < self.period):
            raise ValueError("bursts need 0 <= n_mct * 12 < period")

    def _S(self, t: int) -> int:
        # stolen ticks in [0, t)
        u = t - self.phase
        if u <= 0:
            return 0
        k, r = divmod(u, self.period)
        return k * self.b + min(self.b, r)

    def P(self, t: int) -> int:
        return t - self._S(t)

    def finish(self, t0: int, w: int) -> int:
        x = self.P(t0) + w
        # P over one period rises by period - b; invert piecewise
        free = self.period - self.b
        if x <= self.phase:
            return x if x > t0 else t0         # w = 0: t0 itself
        y = x - self.phase  # processor ticks needed after the phase point
        k, r = divmod(y, free)
        if r == 0:
            # the k-th period's free part ends exactly: t = phase + k*period
            t = self.phase + k * self.period
        else:
            t = self.phase + k * self.period + self.b + r
        return max(t, t0)

    def fraction_at(self, t: int) -> Fraction:
        return Fraction(self.b, self.period)

    def changes(self):
        return [(0, Fraction(self.b, self.period))]

    def trace_changes(self):
        """``changes()`` with the fraction as the float a ``tloss`` trace record carries."""
        return [(0, float(Fraction(self.b, self.period)))]

    def describe(self) -> str:
        return f"bursts of {self.n_mct} MCT every {self.period} ticks ({100 * self.b / self.period:.4g} %)"
