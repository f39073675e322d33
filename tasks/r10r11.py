"""R10,R11: the landing analog displays, four times a second (LM131R1 P70-P71 R10,R11 p.823;
LANDING_ANALOG_DISPLAYS LANDISP p.895), and LRHTASK on its 8th pass (SERVICER p.867, Errata B9).

LRHTASK's tests are the listing's: LRBYPASS and NOLRREAD (and Luminary 099's READLR, feature lr_readlr).
Luminary 178/210 have no LRHTASK: their R12READ task is jobs/radar.py's.

The chain is started by READACCS (PIPCTR := 7, 20 cs later) and re-arms itself with TWIDDLE 25 cs while
PIPCTR counts 7 -> 0; LANDISP splits each pass with VARDELAY 40 ms "to let other rupts in", so the chain
holds two Waitlist slots during that pause (M13).  The 8th pass branches into LRHTASK, which starts
LRHJOB (NOVAC PRIO32) unless the landing radar is bypassed.
"""
from __future__ import annotations

from executive import ops

__all__ = ["r10r11", "register"]


def r10r11(m, task, fp):
    """One R10,R11 pass: re-arm (TWIDDLE 25 cs) or LRHTASK, LANDISP, 40-ms pause, the second half."""
    if fp.pipctr > 0:
        fp.pipctr -= 1
        yield from m.twiddle(25, "R10R11")
        last = False
    else:
        last = True
    yield m.w("tasks", "R10R11_A")
    yield ops.vardelay(4)
    yield m.w("tasks", "R10R11_B")
    if last:
        fp.pipctr = -1
        m.set_phase(2, None)
        yield m.w("tasks", "LRHTASK")
        e = fp.e
        # LRHTASK (SERVICER p.867): LRBYPASS or NOLRREAD set -> GRP2OFF; Luminary 099 also READLR clear
        if (fp.feat["lr_task"] == "LRHTASK" and not fp.lrbypass and not e.NOLRREAD
                and (e.READLR or not fp.feat["lr_readlr"])):
            yield from m.novac(0o32, "LRHJOB")


def register(m, fp) -> None:
    m.entries["R10R11"] = lambda m, task: r10r11(m, task, fp)
