"""Validation disturbances of the attitude loop (issue 11): an open-loop offset on the CDU readings the DAP
sees, and (through guidance.plant.rigidbody.RigidBody.set_disturbance) a closed-loop torque on the body.

Open-loop CDU offset: per CDU axis (X, Y, Z = OGA, IGA, MGA) the reading is shifted by
A sin(2 pi t / T_axis), T = (7, 11, 13) s by default, updated every ``update_s`` (10 ms): during update
interval k, [k update_s, (k+1) update_s), the offset is ``counts(k)`` = the nearest whole CDU counts of
A sin(2 pi k update_s / T).  The jets do not act back on it (open loop).  Each count it moves at an update
is one CDU counter increment, which in the LGC takes one memory cycle from the program (the counter cycle
of the CDU interface: executive/stealing.py counter_train); ``moved(k)`` gives those counts.
Pure and deterministic: a function of the update index only.
"""
from __future__ import annotations

from math import pi, sin

__all__ = ["CduOffset", "CDU_LSB_DEG"]

CDU_LSB_DEG = 360.0 / 32768.0
"""One CDU count, deg (the CDU counter LSB 360/2^15 deg, plant.toml CDU_LSB)."""


class CduOffset:
    """A sin(2 pi t / T) per CDU axis, in whole CDU counts, held for ``update_s`` between updates."""

    def __init__(self, amplitude_deg: float, periods_s=(7.0, 11.0, 13.0), update_s: float = 0.01,
                 lsb_deg: float = CDU_LSB_DEG):
        if not amplitude_deg >= 0.0:
            raise ValueError("the CDU offset amplitude must be >= 0")
        if len(periods_s) != 3 or not all(p > 0.0 for p in periods_s):
            raise ValueError("the CDU offset needs three positive periods (X, Y, Z)")
        if not update_s > 0.0:
            raise ValueError("the CDU offset update interval must be positive")
        self.amplitude_deg = float(amplitude_deg)
        self.periods_s = tuple(float(p) for p in periods_s)
        self.update_s = float(update_s)
        self._a = self.amplitude_deg / lsb_deg
        self._w = tuple(2.0 * pi * self.update_s / p for p in self.periods_s)

    def counts(self, k: int) -> tuple:
        """The offset (CDU counts, X, Y, Z) during update interval k (k < 0: before the first update, 0)."""
        if k <= 0:
            return (0, 0, 0)
        a = self._a
        w = self._w
        return (round(a * sin(w[0] * k)), round(a * sin(w[1] * k)), round(a * sin(w[2] * k)))

    def moved(self, k: int) -> int:
        """CDU counts the update at the start of interval k moves, all three axes (each one counter cycle)."""
        c1, c0 = self.counts(k), self.counts(k - 1)
        return abs(c1[0] - c0[0]) + abs(c1[1] - c0[1]) + abs(c1[2] - c0[2])

    def moves(self, n: int) -> list:
        """``moved(k)`` for k = 0 .. n-1."""
        out = []
        prev = (0, 0, 0)
        for k in range(n):
            c = self.counts(k)
            out.append(abs(c[0] - prev[0]) + abs(c[1] - prev[1]) + abs(c[2] - prev[2]))
            prev = c
        return out
