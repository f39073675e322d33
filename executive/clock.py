"""The LGC's time base: the 1.024 MHz master clock and the units the program counts in.

Every duration on the scheduling path is an integer number of master-clock ticks.  This module is
the one place where ticks are converted to and from the other units a reader meets in the listings
and the reports: the memory cycle time (MCT, the unit of every cost), the centisecond (what TIME1,
TIME3, TIME4 and TIME5 count) and the second.  The numbers come from ``executive/data/machine.toml``
[clock], where each carries its source.
"""
from __future__ import annotations

from .data_tables import machine_constants

__all__ = ["TICKS_PER_SECOND", "TICKS_PER_MCT", "TICKS_PER_CS", "TICKS_PER_MS", "MCT_PER_SECOND",
           "seconds_to_ticks", "ms_to_ticks", "ticks_to_seconds", "ticks_to_cs", "cs_to_ticks",
           "mct_to_ticks", "TICKS_PER_TIME6", "TIME6_PHASE", "TIME6_ZOUT", "time6_fire_tick",
           "ms_to_time6"]

_clock = machine_constants()["clock"]

TICKS_PER_SECOND: int = _clock["ticks_per_second"]
"""Master-clock ticks in one second (1,024,000)."""
TICKS_PER_MCT: int = _clock["ticks_per_mct"]
"""Ticks in one memory cycle time, 11.71875 microseconds (12)."""
TICKS_PER_CS: int = _clock["ticks_per_cs"]
"""Ticks in one centisecond, one count of TIME1/TIME3 (10,240)."""
TICKS_PER_MS: int = TICKS_PER_SECOND // 1000
"""Ticks in one millisecond (1,024)."""
TICKS_PER_TIME6: int = _clock["ticks_per_time6"]
"""Ticks in one TIME6 count, 0.625 ms at 1600 Hz (640)."""
TIME6_PHASE: int = _clock["time6_phase"]
"""The tick of the first TIME6 pulse: TIME6 counts at ``TIME6_PHASE + k * TICKS_PER_TIME6`` (320)."""
TIME6_ZOUT: int = _clock["time6_zout_count"]
"""Pulses after TIME6 has counted down to -0 before the T6RUPT request (the ZOUT of DINC at -0: 1)."""
MCT_PER_SECOND: int = TICKS_PER_SECOND // TICKS_PER_MCT
"""Whole MCT in one second (85,333; the exact figure is 85,333 1/3)."""

if TICKS_PER_CS % TICKS_PER_TIME6 or not 0 <= TIME6_PHASE < TICKS_PER_TIME6:
    raise ValueError("machine.toml [clock]: a centisecond must be a whole number of TIME6 counts, phase within one")

if TICKS_PER_SECOND % 100 or TICKS_PER_SECOND // 100 != TICKS_PER_CS or TICKS_PER_SECOND % 1000:
    raise ValueError("machine.toml [clock]: ticks_per_cs must be ticks_per_second / 100, a whole number")


def seconds_to_ticks(seconds: float) -> int:
    """The tick nearest to ``seconds`` (scenario times are given in seconds)."""
    return round(seconds * TICKS_PER_SECOND)


def ms_to_ticks(ms: float) -> int:
    """The tick nearest to ``ms`` milliseconds."""
    return round(ms * TICKS_PER_SECOND / 1000)


def ticks_to_seconds(ticks: int) -> float:
    """Seconds, as a float, for reports and for the plant (never for scheduling)."""
    return ticks / TICKS_PER_SECOND


def ticks_to_cs(ticks: int) -> int:
    """The centisecond count a TIME register shows at ``ticks`` (truncated, as the counter is)."""
    return ticks // TICKS_PER_CS


def cs_to_ticks(cs: int) -> int:
    """Ticks in ``cs`` whole centiseconds."""
    return cs * TICKS_PER_CS


def mct_to_ticks(mct: int) -> int:
    """Ticks in ``mct`` memory cycles."""
    return mct * TICKS_PER_MCT


def time6_fire_tick(now: int, counts: int) -> int:
    """The tick of the T6RUPT request after TIME6 := ``counts`` (>= 0) and enabled at tick ``now``: TIME6
    counts down once per TIME6 pulse (the first pulse strictly after ``now``) to -0 in ``counts`` pulses,
    and the next pulse's ZOUT requests the interrupt."""
    first = (now - TIME6_PHASE) // TICKS_PER_TIME6 + 1        # index of the first pulse after now
    return TIME6_PHASE + (first + counts - 1 + TIME6_ZOUT) * TICKS_PER_TIME6


def ms_to_time6(ms: float) -> int:
    """The whole TIME6 counts nearest to ``ms`` milliseconds (0.625 ms each)."""
    return round(ms * TICKS_PER_SECOND / 1000 / TICKS_PER_TIME6)
