"""The SERVICER job (PRIO20, FINDVAC, started by READACCS every 2 s): average-G navigation, the landing
radar logic, COPYCYCL under INHINT, SERVOUT (with the LM131R1 DAP: USEQRJTS and 1/ACCS, tasks/dap.py), then
LUNLAND's guidance dispatch (LM131R1 SERVICER.agc pp.855-872).
"""
from __future__ import annotations

from executive import ops
from guidance import servicer as nav
from tasks.dap import servicer_accs
from tasks.phases import phase_5_servicer

from .p63 import dsp2cadr
from .p66 import lunland

__all__ = ["servicer", "register"]


def servicer(m, job, fp):
    """SERVICER: PHASCHNG 16035 .. MUNRVG .. R12 .. COPYCYC .. SERVOUT .. AVGEXIT (= LUNLAND)."""
    e, pad = fp.e, fp.pad
    yield from m.phaschng(5, phase_5_servicer())
    yield m.w("jobs", "SERVICER_TO_AVERAGEG", interp=True)
    yield m.w("jobs", "AVERAGEG_TO_MUNRETRN", interp=True)
    nav.average_g(e, pad)
    if not fp.lrbypass:
        # LROFF?/HLROFF came with LM131R1 (PCR 942); Luminary 131 has no HLROFF and reads the radar down to touchdown
        above = "HLROFF" not in pad or e.HCALC > pad.HLROFF
        yield m.w("jobs", "LR_ABOVE_HLROFF" if above else "LR_BELOW_HLROFF", interp=True)
        nav.lr_update(e, pad, fp.vehicle.radar())
        # READV: the velocity read job (NOVAC PRIO32), SERVICER p.886
        yield from m.novac(0o32, "LRVJOB")
        yield ops.REL_OP
    yield m.w("jobs", "MUNRETRN_TO_COPYCYC_LRBYPASS", interp=True)
    # COPYCYC2/COPYCYCL under INHINT (SERVICER p.856, 862)
    yield ops.INH_OP
    yield m.w("jobs", "COPYCYCL")
    nav.copycycl(e, pad)
    yield ops.REL_OP
    if fp.dap is not None:
        # SERVOUT: USEQRJTS and 1/ACCS by BANKCALL (SERVICER p.857-858), before AVGEXIT: job work at PRIO 20
        yield from servicer_accs(m, fp)
    yield m.w("jobs", "SERVOUT_TAIL", interp=True)
    if fp.p63 is not None and not fp.p63.zoomed:    # AVGEXIT = DSP2CADR until P63ZOOM (jobs/p63.py)
        yield from dsp2cadr(m, job, fp)
        return
    yield from lunland(m, job, fp)


def register(m, fp) -> None:
    m.entries["SERVICER"] = lambda m, job: servicer(m, job, fp)
