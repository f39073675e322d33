"""The TLOSS model of a scenario: its [tloss] table made into a stolen-time model of the machine.

The mathematics of stolen time (``P(t)`` and ``finish``, exact in ticks) lives with the processor in
``executive.stealing``; this module reads the scenario's words (a percentage, a profile in seconds,
counter sources in counts per second, bursts in milliseconds) and builds the model object, and
names the one percentage a summary reports for it.
"""
from __future__ import annotations

from executive.clock import TICKS_PER_MCT, TICKS_PER_SECOND, ms_to_ticks, seconds_to_ticks
from executive.stealing import Bursts, Constant, Profile, as_fraction, counter_sources, counter_train

__all__ = ["tloss_model", "tloss_percent_label", "cdu_offset_model"]


def tloss_model(t: dict):
    """The stolen-time model of a validated [tloss] table (``percent``, ``profile``, ``sources`` or ``bursts``;
    with ``cdu_offset`` the counter cycles of the open-loop CDU offset are added: tloss/scenario.py)."""
    if "cdu_offset" in t:
        return cdu_offset_model(t)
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


def cdu_offset_model(t: dict):
    """A constant percent plus one counter cycle per CDU count the open-loop offset moves (every update)."""
    from guidance.plant.disturbance import CduOffset

    c = t["cdu_offset"]
    offset = CduOffset(c["amplitude_deg"], tuple(c["periods_s"]), c["update_ms"] / 1000.0)
    cell = ms_to_ticks(c["update_ms"])
    n = -(-seconds_to_ticks(c["until_s"]) // cell) + 1
    return counter_train(Constant(as_fraction(repr(float(t["percent"]))) / 100), cell, offset.moves(n))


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
