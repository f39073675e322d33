"""T5RUPT: the DAP every 100 ms (P-AXIS_RCS_AUTOPILOT PAXIS, Q,R-AXES, TJETLAW), or DAPIDLER.

PAXIS's inhibited front end (CDU reads, CDUXD/YD/ZD stepping by the FINDCDUW increments) runs at
interrupt level; the rest runs as a jask, interruptible and ahead of every job (spec 3.1).  A T5RUPT that
finds the previous pass still running is BAILOUT 32000 (the machine checks that).  Passes alternate between
the trim-gimbal and RCS laws (0a: 1,966 / 1,784 MCT).  After a restart T5ADR is DAPIDLER; the idler's
CHEKBITS starts the DAP again on its next pass (estimated: the descent DAP is always wanted in P66).
"""
from __future__ import annotations

from executive import ops

__all__ = ["t5rupt", "register"]


def t5rupt(m, fp):
    if fp.t5adr == "PAXIS":
        yield m.w("interrupts", "T5_FRONT")
        fp.vehicle.dap_pass()
        td = fp.vehicle.touchdown
        if td is not None and not fp.touchdown_seen:
            fp.touchdown_seen = True
            m.trace.emit(m.env.now, "touchdown", "LM", td["vz_mps"], td["vh_mps"], td["tilt_deg"])
        yield ops.JASK_OP
        fp.dap_alt ^= 1
        name = "DAP_PASS_A" if fp.dap_alt else "DAP_PASS_B"
        yield (ops.W, m.costs.ticks("interrupts", name) - m.costs.ticks("interrupts", "T5_FRONT"), 0)
    else:
        yield m.w("interrupts", "DAP_IDLER")
        fp.vehicle.dap_pass()
        if fp.dap_wanted and not fp.e.WCHVERT_POSMAX:
            fp.t5adr = "PAXIS"
            fp.vehicle.dap_idle(False)


def register(m, fp) -> None:
    m.vectors["T5"] = lambda m: t5rupt(m, fp)
