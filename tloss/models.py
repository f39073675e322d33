"""The TLOSS model of a scenario: its [tloss] table made into a stolen-time model of the machine.

The mathematics of stolen time (``P(t)`` and ``finish``, exact in ticks) lives with the processor in
``executive.stealing``; this module reads the scenario's words (a percentage, a profile in seconds,
counter sources in counts per second, bursts in milliseconds) and builds the model object, and
names the one percentage a summary reports for it.

**Onset** (``[tloss] onset_s``, ``--phase``): the TLOSS starts at the onset tick ``T`` (the tick
nearest ``onset_s`` seconds, ``executive.clock.seconds_to_ticks``) and nothing is stolen before it.
The model as written is delayed by ``T``: its own clock starts at the onset, so that
``P(t) = t`` for ``t <= T`` and ``P(t) = T + P_model(t - T)`` after.  For each model:

- ``percent``: the constant fraction from tick ``T`` on; the first stolen tick is ``T`` itself (counter
  cycles are taken as early as the fraction allows, as at t = 0 without an onset);
- ``profile``: the profile's times are counted from the onset (the whole profile shifted by ``T``;
  its first fraction holds from ``T`` up to its first point, as it holds from 0 without an onset);
- ``sources``: every source's ``start_s`` / ``stop_s`` is counted from the onset;
- ``bursts``: the first block comes at ``T`` + ``phase_ms``, then one every ``period_ms``.  The
  executive's ``Bursts`` model places its first block within its first period, so the onset plus
  ``phase_ms`` must be less than ``period_ms`` (``tloss.scenario`` refuses a later one).

The delayed constant, profile and sources are ``executive.stealing.Profile`` models (a step at ``T``),
the delayed bursts a ``Bursts`` with the later phase: models the trace header describes exactly
(``tloss.recording.describe_tloss``), so the checker and the timelines rebuild them unchanged.  The
onset's place in the 2-s guidance cycle (READACCS every 2 s from t = 2 s, so at every even second) is
its *phase*, ``onset_s`` modulo 2 s.  Without ``onset_s`` (or with 0) the model is the undelayed one.
"""
from __future__ import annotations

from executive.clock import TICKS_PER_MCT, TICKS_PER_SECOND, ms_to_ticks, seconds_to_ticks
from executive.stealing import Bursts, Constant, Profile, as_fraction, counter_sources

__all__ = ["tloss_model", "tloss_percent_label", "onset_ticks"]


def onset_ticks(t: dict) -> int:
    """The onset tick of a validated [tloss] table (0 without ``onset_s``)."""
    return seconds_to_ticks(t["onset_s"]) if t.get("onset_s") else 0


def tloss_model(t: dict):
    """The stolen-time model of a validated [tloss] table (``percent``, ``profile``, ``sources`` or
    ``bursts``, with an optional ``onset_s``: see the module's docstring)."""
    onset = onset_ticks(t)
    if onset:
        return _delayed(t, onset)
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


def _delayed(t: dict, onset: int):
    """The model of table `t` delayed to start at tick `onset` > 0 (nothing stolen before it)."""
    if "percent" in t:
        f = as_fraction(repr(float(t["percent"]))) / 100
        return Constant(f) if f == 0 else Profile([(0, 0), (onset, 0), (onset, f)])
    if "profile" in t:
        pts = [(onset + seconds_to_ticks(ts), as_fraction(repr(float(p))) / 100) for ts, p in t["profile"]]
        return Profile([(0, 0), (onset, 0), (onset, pts[0][1])] + pts)
    if "sources" in t:
        return counter_sources([(as_fraction(repr(float(s["rate"]))), onset + seconds_to_ticks(s["start_s"]),
                                 None if s["stop_s"] is None else onset + seconds_to_ticks(s["stop_s"]))
                                for s in t["sources"]])
    b = t["bursts"]
    period = ms_to_ticks(b["period_ms"])
    phase = onset + ms_to_ticks(b["phase_ms"]) % period      # as Bursts reduces a phase
    if phase >= period:
        raise ValueError("bursts: onset + phase_ms must be less than period_ms")
    return Bursts(b["mct"], period, phase)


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
