"""Fixed-point helpers for the few places where LGC word lengths change the answer.

The AGC word is 15 bits, one's complement: 14 magnitude bits and a sign.  Here a word is held as a
signed Python int in [-16383, 16383] (its value in LSBs); -0 is not distinguished except where a test
needs it (:func:`oc_add`).  DP = (high, low), value = (high*2^14 + low) * 2^(n-28) at scale 2^n.

Choice (written next to every use): fixed point for the 1/8-m landing-site truncation, for the erasable
words that the CGCALC indexing mistake reads, and for the SP time tests done on the TTF/8 high word;
floating point for everything else.
"""
from __future__ import annotations

import math

WORDMAX = 0o37777          # POSMAX
LSB_SP = 2.0 ** -14
LSB_DP = 2.0 ** -28

# Physical unit -> LGC unit (landing code uses m, cs).
UNIT_TO_LGC = {"m": 1.0, "m/s": 1e-2, "m/s2": 1e-4, "m/s3": 1e-6, "s": 100.0, "frac": 1.0}


def octal_to_word(text: str) -> int:
    """15-bit octal word (e.g. "77776") -> signed int (one's complement: 77776 -> -1)."""
    w = int(text, 8) & 0o77777
    return w - 0o77777 if w & 0o40000 else w


def word_to_octal(w: int) -> str:
    """Signed int word -> 5-digit octal string (one's complement)."""
    return f"{(w if w >= 0 else (0o77777 + w)) & 0o77777:05o}"


def to_dp_words(value_lgc: float, scale: int) -> tuple[int, int]:
    """Value in LGC units at 2^scale -> (high, low) words, rounded to nearest as NASSP DoubleToBuffer.

    Sign-consistent words (both carry the sign of the value), as YUL and NASSP produce them.
    """
    total = round(abs(value_lgc) * 2.0 ** (28 - scale))
    total = min(total, (WORDMAX << 14) | WORDMAX)
    hi, lo = divmod(total, 1 << 14)
    s = -1 if value_lgc < 0 else 1
    return s * hi, s * lo


def to_sp_word(value_lgc: float, scale: int) -> int:
    """Value in LGC units at 2^scale -> SP word, rounded to nearest."""
    w = round(abs(value_lgc) * 2.0 ** (14 - scale))
    return int(math.copysign(min(w, WORDMAX), value_lgc))


def dp_value(hi: int, lo: int, scale: int = 0) -> float:
    """DP words -> value (mixed signs allowed, as the AGC sums the two words)."""
    return (hi * LSB_SP + lo * LSB_DP) * 2.0 ** scale


def sp_value(w: int, scale: int = 0) -> float:
    return w * LSB_SP * 2.0 ** scale


def oc_add(a: int, b: int) -> int | str:
    """One's-complement SP add for the CCS/BZMF tests: returns int, or '-0' when an exact cancellation
    of non-zero operands gives minus zero (x + (-x) = 11...1 in the AGC adder).  No overflow modelled:
    the operands of the time tests are far below 1."""
    s = a + b
    if s == 0 and (a != 0 or b != 0):
        return "-0"
    if s == 0 and (a == 0 and b == 0):
        return 0
    return s


def ccs_branch(x) -> int:
    """CCS: 0 for > 0, 1 for +0, 2 for < 0, 3 for -0 (the skip count)."""
    if x == "-0":
        return 3
    if x > 0:
        return 0
    if x == 0:
        return 1
    return 2


def ttf8_high_word(ttf_s: float) -> int:
    """High word of TTF/8 (DP at 2^14 cs, so 1 LSB = 8 cs of TTF), truncated toward zero as the
    sign-consistent DP is (TTF < 0 before the target)."""
    return int(math.trunc(ttf_s * 100.0 / 8.0))


def truncate_toward_zero(x: float, quantum: float) -> float:
    """x truncated toward zero to a multiple of quantum (the AGC DP multiply drops low-order partial
    products of a sign-magnitude-consistent product, i.e. truncates magnitudes)."""
    return math.trunc(x / quantum) * quantum
