"""The TLOSS model of a scenario: its [tloss] table made into a stolen-time model of the machine.

The mathematics of stolen time (``P(t)`` and ``finish``, exact in ticks) lives with the processor in
``executive.stealing``; this module reads the scenario's words (a percentage, a profile in seconds,
counter sources in counts per second, bursts in milliseconds) and builds the model object, and
names the one percentage a summary reports for it.
"""
from __future__ import annotations

from executive.clock import TICKS_PER_MCT, TICKS_PER_SECOND, ms_to_ticks, seconds_to_ticks
from executive.stealing import Bursts, Constant, Profile, as_fraction, counter_sources

__all__ = ["tloss_model", "tloss_percent_label"]


def tloss_model(t: dict):
    """The stolen-time model of a validated [tloss] table (``percent``, ``profile``, ``sources`` or ``bursts``)."""
    if "percent" in t:
        return Constant(as_fraction(repr(float(t["percent"]))) / 100)
    if "profile" in t:
        return Profile([(seconds_to_ticks(ts), as_fraction(repr(float(p))) / 100) for ts, p in t["profile"]])
    if "sources" in t:
        return counter_sources([(as_fraction(repr(float(s["rate"]))), seconds_to_ticks(s["start_s"]),
                                 None if s["stop_s"] is None else seconds_to_ticks(s["stop_s"]))
                                for s in t["sources"]])
    b = t["bursts"]
    return Bursts(b["mct"], ms_to_ticks(b["period_ms"]), ms_to_ticks(b["phase_ms"]))


def tloss_percent_label(t: dict):
    """The single TLOSS percentage a summary reports (the constant, or the profile's peak)."""
    if "percent" in t:
        return t["percent"]
    if "profile" in t:
        return max(p for _, p in t["profile"])
    if "sources" in t:
        return sum(s["rate"] for s in t["sources"]) * TICKS_PER_MCT / TICKS_PER_SECOND * 100
    b = t["bursts"]
    return b["mct"] * TICKS_PER_MCT / (b["period_ms"] * TICKS_PER_SECOND / 1000) * 100
