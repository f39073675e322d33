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
- ``sources`` (and ``rr_cdu``, which validates to sources): every ``start_s`` / ``stop_s`` is counted
  from the onset;
- ``bursts``: the first block comes at ``T`` + ``phase_ms``, then one every ``period_ms``.  The
  executive's ``Bursts`` model places its first block within its first period, so the onset plus
  ``phase_ms`` must be less than ``period_ms`` (``tloss.scenario`` refuses a later one).

With a [disturbance] ``cdu_offset`` (added to a constant percent) only the percent starts at the
onset: the offset's CDU counter cycles are the disturbance's, from t = 0 (``cdu_offset_model``).

The delayed constant, profile and sources are ``executive.stealing.Profile`` models (a step at ``T``),
the delayed bursts a ``Bursts`` with the later phase: models the trace header describes exactly
(``tloss.recording.describe_tloss``), so the checker and the timelines rebuild them unchanged.  The
onset's place in the 2-s guidance cycle (READACCS every 2 s from t = 2 s, so at every even second) is
its *phase*, ``onset_s`` modulo 2 s.  Without ``onset_s`` (or with 0) the model is the undelayed one.
"""
from __future__ import annotations

import functools
from fractions import Fraction

from executive.clock import TICKS_PER_MCT, TICKS_PER_SECOND, ms_to_ticks, seconds_to_ticks
from executive.stealing import Bursts, Constant, Profile, as_fraction, counter_sources, counter_train

__all__ = ["tloss_model", "tloss_percent_label", "cdu_offset_model", "onset_ticks"]


def onset_ticks(t: dict) -> int:
    """The onset tick of a validated [tloss] table (0 without ``onset_s``)."""
    return seconds_to_ticks(t["onset_s"]) if t.get("onset_s") else 0


def tloss_model(t: dict):
    """The stolen-time model of a validated [tloss] table (``percent``, ``profile``, ``sources`` or ``bursts``;
    with ``cdu_offset`` the counter cycles of the open-loop CDU offset are added: tloss/scenario.py; with
    ``onset_s`` delayed: see the module's docstring)."""
    if "cdu_offset" in t:
        return cdu_offset_model(t)
    onset = onset_ticks(t)
    if onset:
        return _delayed(tloss_model({k: v for k, v in t.items() if k != "onset_s"}), onset)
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


def _delayed(model, onset: int):
    """`model` delayed to start at tick `onset` > 0: nothing stolen before it, then the model with its
    own clock starting at the onset (P(t) = onset + P_model(t - onset))."""
    if isinstance(model, Constant):
        return model if model.f == 0 else Profile([(0, 0), (onset, 0), (onset, model.f)])
    if isinstance(model, Profile):                 # its points start at tick 0
        return Profile([(0, 0), (onset, 0)] + [(onset + t, f) for t, f in model.points])
    phase = onset + model.phase                    # Bursts: the phase already reduced to one period
    if phase >= model.period:
        raise ValueError("bursts: onset + phase_ms must be less than period_ms")
    return Bursts(model.n_mct, model.period, phase)


def _add_step(model, onset: int, f):
    """`model` (a Constant or Profile) plus the stolen fraction `f` from tick `onset` > 0 on
    (``executive.stealing.Profile.with_step``)."""
    base = Profile([(0, model.f)]) if isinstance(model, Constant) else model
    return base.with_step(onset, f)


def cdu_offset_model(t: dict):
    """A constant percent plus one counter cycle per CDU count the open-loop offset moves (every update).
    With ``onset_s`` only the percent starts at the onset: the offset's counter cycles are the
    disturbance's, from t = 0."""
    c = t["cdu_offset"]
    f = as_fraction(repr(float(t["percent"]))) / 100
    onset = onset_ticks(t)
    key = (float(c["amplitude_deg"]), tuple(float(p) for p in c["periods_s"]), float(c["update_ms"]),
           float(c["until_s"]))
    if onset and f:
        return _add_step(_cdu_train(*key, Fraction(0)), onset, f)
    return _cdu_train(*key, f)


@functools.lru_cache(maxsize=8)
def _cdu_train(amplitude_deg: float, periods_s: tuple, update_ms: float, until_s: float, base):
    """The offset's counter cycles from t = 0 to ``until_s`` on the constant ``base``: the same for every
    TLOSS level and onset of a study on a zero base, so a process builds it once (a model is never changed
    after it is made; ``with_step`` makes a new one)."""
    from guidance.plant.disturbance import CduOffset

    offset = CduOffset(amplitude_deg, periods_s, update_ms / 1000.0)
    cell = ms_to_ticks(update_ms)
    n = -(-seconds_to_ticks(until_s) // cell) + 1
    return counter_train(Constant(base), cell, offset.moves(n))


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
