"""Displays that run inside their caller's job (DISPLAY_INTERFACE_ROUTINES MAKEPLAY/REFLASH), and the
major-mode display job (NEWMODEX's DSPMMJOB).

DISPEX66 = DISPEXIT+3 (LLGE p.808-809, Errata B5): FLUNDISP set -> ENDOFJOB; otherwise VERTDISP
REFLASH V06N60: MAKEPLAY raises the job to PRIO33 (M9), the display is shown, the previous flashing
display job is woken and sent to ENDOFJOB (XCHTOEND), and this job sleeps in ENDIDLE holding its core set
(and, before Luminary 173, its VAC) until the next REFLASH replaces it.
"""
from __future__ import annotations

from executive import ops

__all__ = ["dispex66", "reflash", "regodsp", "dspmmjob", "register"]


def dispex66(m, job, fp):
    """DISPEXIT+3 -> VERTDISP -> REFLASH V06N60, then sleep until replaced (or crew response)."""
    if fp.flundisp:
        yield ops.END_OP
        return
    yield from reflash(m, job, fp, "V06N60", _stopfire)


def _stopfire(fp) -> None:
    """STOPFIRE (LM131R1): PROCEED on the flashing V06N60 -> WCHVERT := POSMAX, end the job."""
    fp.e.WCHVERT_POSMAX = True


def reflash(m, job, fp, noun: str, on_proceed, cost: str | None = None):
    """REFLASH ``noun`` (MAKEPLAY: PRIOCHNG PRIO33), wake the previous flashing display job into
    ENDOFJOB (XCHTOEND), VACRLEAS where the revision has it, sleep holding the core set until the next
    display replaces this one or the crew's PROCEED (then ``on_proceed(fp)``), then ENDOFJOB.
    The sleep address is fp.flashing's (tasks/flashing.py) for every flashing display (tasks/crew.py
    wakes it on PROCEED)."""
    yield ops.prio(0o33)                       # MAKEPLAY: PRIOCHNG PRIO33
    yield m.w("jobs", cost or noun)
    m.trace.emit(m.env.now, "display", job.name, job.id, noun)
    flashing = fp.flashing
    old = flashing.job_id
    if old is not None:
        yield from m.jobwake(flashing.key(old))  # XCHTOEND: the old display job ends when next dispatched
        yield ops.REL_OP
    if fp.feat["vacrleas"]:
        m.vacrleas(job)                         # VACRLEAS (173 on): the VAC goes back before sleeping
    yield ops.sleep(flashing.show(job.id))
    # woken: either replaced by the next REFLASH (XCHTOEND -> ENDOFJOB) or a crew PROCEED
    if flashing.answered(job.id):
        on_proceed(fp)
    yield ops.END_OP


def regodsp(m, job, fp, noun: str, cost: str | None = None):
    """REGODSP ``noun``: a static display (no crew response awaited); a flashing display job still
    asleep is sent to ENDOFJOB as by REFLASH; then this job ends."""
    yield m.w("jobs", cost or noun)
    m.trace.emit(m.env.now, "display", job.name, job.id, noun)
    old = fp.flashing.take_over()
    if old is not None:
        yield from m.jobwake(old)
        yield ops.REL_OP
    yield ops.END_OP


def dspmmjob(m, job, fp):
    """DSPMMJOB (PHASE_TABLE_MAINTENANCE NEWMODEX): show the new major mode, PRIO30, then end."""
    yield m.w("jobs", "DSPMMJOB")


def register(m, fp) -> None:
    m.entries["DSPMMJOB"] = lambda m, job: dspmmjob(m, job, fp)
