"""READACCS, the 2-s PIPA-reading task, and REREADAC, its restart entry (LM131R1 SERVICER p.853-854, 866).

Order (Errata B9): TIME5 nudge -> PIPASR (PIPTIME1, TEM, PIPATMP; PIPAs zeroed) -> FINDVAC PRIO20
SERVICER, whether or not the previous SERVICER has finished -> R10,R11 20 cs later when the chain is idle
-> MAKEACCS: GNUTFAZ5 (phase 5.4, TBASE5) -> VARDELAY 2SECS (the task ends; its continuation is the next
READACCS).  The TIME5 nudge is modelled as an exact phase lock (machine.toml interrupts.T5).
"""
from __future__ import annotations

from executive import ops
from guidance import servicer as nav

from .phases import phase_2_21, phase_5_4, phase_5_5

__all__ = ["readaccs", "rereadac", "redo55", "register"]


def readaccs(m, task, fp):
    """READACCS: runs every 2 s as one self-rescheduling task."""
    e = fp.e
    while True:
        yield m.w("tasks", "READACCS")
        vehicle = fp.vehicle
        counts = vehicle.pipa_counts()
        vehicle.zero_pipas()
        nav.piparead(e, counts, m.time_cs(), vehicle.cdus())
        m.trace.emit(m.env.now, "piptime", "READACCS", e.PIPTIME1)
        if fp.feat.get("readaccs_redo55"):
            m.set_phase(5, phase_5_5())           # PIPSDONE: GNUFAZE5, phase 5.5 (TBASE5 kept)
        yield from _redo55(m, fp)


def _redo55(m, fp):
    """REDO5.5 .. MAKEACCS: FINDVAC PRIO20 SERVICER (whether or not the previous one has finished), R10,R11
    when the chain is idle, GOREADAX (phase 5.4, TBASE5), VARDELAY 2SECS."""
    yield from m.findvac(0o20, "SERVICER")
    if fp.pipctr < 0:
        yield m.w("tasks", "R10SETUP")
        fp.pipctr = 7
        m.tbase[2] = m.env.now
        m.set_phase(2, phase_2_21())
        yield from m.waitlist(20, "R10R11")
    if fp.feat["lr_task"] == "R12READ" and not fp.lrbypass:
        yield from m.waitlist(175, "R12READ")
    m.tbase[5] = m.env.now
    m.set_phase(5, phase_5_4())
    yield ops.vardelay(200)


def redo55(m, task, fp):
    """REDO5.5 (5.5SPOT, Luminary 099): a restart after the PIPA read goes on from PIPSDONE without a second
    read -- the SERVICER job for the DELV already read, then READACCS again 2 s after this GOREADAX."""
    yield m.w("tasks", "REDO5.5")
    yield from _redo55(m, fp)
    yield from readaccs(m, task, fp)


def rereadac(m, task, fp):
    """REREADAC (SERVICER p.866): with no PIPA read in progress, go to READACCS."""
    yield from readaccs(m, task, fp)


def register(m, fp) -> None:
    m.entries["READACCS"] = lambda m, task: readaccs(m, task, fp)
    m.entries["REREADAC"] = lambda m, task: rereadac(m, task, fp)
    m.entries["REDO5.5"] = lambda m, task: redo55(m, task, fp)
