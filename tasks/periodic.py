"""T4RUPT (every 120 ms, T4RUPT_PROGRAM) and DOWNRUPT (every 20 ms, DOWN-TELEMETRY_PROGRAM): their
processor time from the cost table; they start no jobs in this model."""
from __future__ import annotations


def t4rupt(m):
    yield m.w("interrupts", "T4RUPT")


def downrupt(m):
    yield m.w("interrupts", "DOWNRUPT")


def register(m, fp) -> None:
    m.vectors["T4"] = t4rupt
    m.vectors["DOWN"] = downrupt
