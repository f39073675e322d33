"""T4RUPT (every 120 ms, T4RUPT_PROGRAM) and DOWNRUPT (every 20 ms, DOWN-TELEMETRY_PROGRAM): they start
no jobs in this model and only take their processor time from the cost table, so they are registered as
cost-only handlers (an int of ticks: the machine runs them without a generator)."""
from __future__ import annotations

__all__ = ["register"]


def register(m, fp) -> None:
    m.vectors["T4"] = m.costs.ticks("interrupts", "T4RUPT")
    m.vectors["DOWN"] = m.costs.ticks("interrupts", "DOWNRUPT")
