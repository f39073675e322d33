"""The SERVICER job (PRIO20, FINDVAC, started by READACCS every 2 s): average-G navigation, the landing
radar logic (R12: MUNRETRN .. CONTSERV, guidance/lr.py), COPYCYCL under INHINT, SERVOUT (with the LM131R1
DAP: USEQRJTS and 1/ACCS, tasks/dap.py), then LUNLAND's guidance dispatch (LM131R1 SERVICER.agc
pp.855-872).

R12 in the listing's order: the LRBYPASS test (its cost is inside MUNRETRN_TO_COPYCYC_LRBYPASS), then the
pieces guidance/lr.py reports, each charged from costs.toml [jobs] (LR_*): the gates (30KCHK, R12's
NOLRREAD, HITEST/HIGATCHK, POS1CHK/POS2CHK), POSUPDAT (DELTAH and the reasonableness test), LROFF?, the
altitude incorporation, VELUPDAT (estimate and test), the velocity incorporation, VALTCHK, CONTSERV; with
what they ask for done where the listing does it: HIGATASK's FINDVAC PRIO32 HIGATJOB, ALARM 511, READV's
NOVAC PRIO32 LRVJOB.  Luminary 178/210 (feature lr_task "R12READ") wait at R12THRU? between the two parts:
CCS NEWJOB / TC CHANG1 until the R12READ readings are through, a busy wait that yields only to more
urgent jobs (luminary_scheduling.md 1.3).
"""
from __future__ import annotations

from executive import ops
from guidance import lr
from guidance import servicer as nav
from tasks.dap import servicer_accs
from tasks.phases import phase_5_servicer

from .p63 import dsp2cadr
from .p66 import lunland

__all__ = ["servicer", "munretrn_r12", "register", "ALARM_511"]

ALARM_511 = 0o511      # SERVICER p.870 LRPOSALM: TC ALARM OCT 511 (LR not in the proper position)
_INTERPRETIVE = frozenset({"LR_POSUPDAT", "LR_LROFF", "LR_POS_INCORP", "LR_VELUPDAT", "LR_VEL_INCORP"})


def servicer(m, job, fp):
    """SERVICER: PHASCHNG 16035 .. MUNRVG .. R12 .. COPYCYC .. SERVOUT .. AVGEXIT (= LUNLAND)."""
    e, pad = fp.e, fp.pad
    yield from m.phaschng(5, phase_5_servicer())
    yield m.w("jobs", "SERVICER_TO_AVERAGEG", interp=True)
    yield m.w("jobs", "AVERAGEG_TO_MUNRETRN", interp=True)
    nav.average_g(e, pad)
    if not fp.lrbypass:
        yield from munretrn_r12(m, job, fp)
    yield m.w("jobs", "MUNRETRN_TO_COPYCYC_LRBYPASS", interp=True)
    # COPYCYC2/COPYCYCL under INHINT (SERVICER p.856, 862)
    yield ops.INH_OP
    yield m.w("jobs", "COPYCYCL")
    nav.copycycl(e, pad)
    yield ops.REL_OP
    if fp.dap is not None:
        # SERVOUT: USEQRJTS and 1/ACCS by BANKCALL (SERVICER p.857-858), before AVGEXIT: job work at PRIO 20
        yield from servicer_accs(m, fp)
    else:
        yield m.w("jobs", "SERVOUT_ACCS", interp=True)     # 1/ACCS at its fixed cost_model 7.2 share
    yield m.w("jobs", "SERVOUT_TAIL", interp=True)
    if fp.p63 is not None and not fp.p63.zoomed:    # AVGEXIT = DSP2CADR until P63ZOOM (jobs/p63.py)
        yield from dsp2cadr(m, job, fp)
        return
    yield from lunland(m, job, fp)


def _guidance_ttf(fp) -> float | None:
    """TTF the HIGATCHK test reads (TTF/8 of the guidance phase running): the P64 erasable's, else None."""
    p64 = getattr(fp, "p64", None)
    if p64 is not None and p64.active:
        return p64.st.ttf
    return None


def _requests(m, requests):
    for r in requests:
        if r == "HIGATASK":
            yield from m.findvac(0o32, "HIGATJOB")
        elif r == "LRVJOB":
            yield from m.novac(0o32, "LRVJOB")
            yield ops.REL_OP
        elif r == "ALARM_511":
            yield from m.alarm(ALARM_511)


def munretrn_r12(m, job, fp):
    """R12 (MUNRETRN after the LRBYPASS test .. CONTSERV) in the listing's order, with its costs."""
    e, pad, style = fp.e, fp.pad, fp.r12_style
    ttf = _guidance_ttf(fp)
    pieces, requests, go_on = lr.r12_position_part(e, pad, style, fp.vehicle.radar_discrete(), ttf)
    path = list(pieces)
    for name in pieces:
        yield m.w("jobs", name, interp=name in _INTERPRETIVE)
    yield from _requests(m, requests)
    if not go_on:
        yield m.w("jobs", "LR_CONTSERV")
        path.append("LR_CONTSERV")
    else:
        if style.task == "R12READ":
            # R12THRU? (Luminary210 SERVICER p.889): CS FLGWRD11, MASK R12RDBIT, CCS A, CCS NEWJOB,
            # TC CHANG1, TCF R12THRU? until the R12READ readings are through
            if not e.R12RDBIT:
                path.append("R12THRU_LOOP")
            while not e.R12RDBIT:
                yield m.w("jobs", "R12THRU_LOOP")
                yield ops.CHK_OP
        pieces, requests = lr.r12_velocity_part(e, pad, style, ttf)
        path += pieces
        for name in pieces:
            yield m.w("jobs", name, interp=name in _INTERPRETIVE)
        yield from _requests(m, requests)
    if m.trace.detail:
        m.trace.emit(m.env.now, "r12", "R12", job.id, ",".join(path), e.DELTAH, e.LRINH)


def register(m, fp) -> None:
    m.entries["SERVICER"] = lambda m, job: servicer(m, job, fp)
