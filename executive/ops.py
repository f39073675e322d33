"""What flight-program code yields to the processor: the one definition of the operation codes.

Job, task and interrupt code are Python generators.  Each ``yield`` hands the processor one
operation; the machine carries it out and resumes the generator when it is done.  Operations are
small tuples so that the hot path stays cheap:

- ``(W, ticks, gran)``: run ``ticks`` of processor time (``work``).  ``gran`` > 0 marks interpretive
  code: a NEWJOB check point falls every ``gran`` ticks of it and at its end; 0 is basic code,
  which has no check point inside.
- ``CHK_OP``: an explicit NEWJOB check in basic code (CCS NEWJOB / TC CHANG1).
- ``INH_OP`` / ``REL_OP``: INHINT / RELINT.
- ``(PRIO, nn)``: PRIOCHNG to priority ``nn`` (the octal number of PRIOnn, e.g. ``0o21``).
- ``END_OP``: ENDOFJOB.  Falling off the end of a job's generator is ENDOFJOB too.
- ``(SLEEP, key)``: JOBSLEEP until a JOBWAKE with the same key.
- ``(DELAY, cs, fixed)``: in a waitlist task, VARDELAY (fixed False) or FIXDELAY (fixed True):
  the task ends here and its continuation (the rest of the generator) runs ``cs`` later.
- ``JASK_OP``: in an interrupt, the end of the inhibited front end: the rest of the code runs as a
  jask (interruptible, ahead of every job), as the DAP does after PAXIS's set-up.
"""

from .clock import TICKS_PER_MCT

__all__ = ["W", "CHK", "INH", "REL", "PRIO", "END", "SLEEP", "DELAY", "JASK", "CHK_OP", "INH_OP", "REL_OP",
           "END_OP", "JASK_OP", "work", "prio", "sleep", "vardelay", "fixdelay"]

W, CHK, INH, REL, PRIO, END, SLEEP, DELAY, JASK = range(9)

CHK_OP = (CHK,)
INH_OP = (INH,)
REL_OP = (REL,)
END_OP = (END,)
JASK_OP = (JASK,)


def work(mct: int, gran_mct: int = 0) -> tuple:
    """Run ``mct`` MCT; ``gran_mct`` > 0: interpretive, a check point every ``gran_mct`` MCT."""
    return (W, mct * TICKS_PER_MCT, gran_mct * TICKS_PER_MCT)


def prio(nn: int) -> tuple:
    """PRIOCHNG to PRIOnn (``nn`` the octal number, e.g. ``0o21``)."""
    return (PRIO, nn)


def sleep(key) -> tuple:
    """JOBSLEEP until a JOBWAKE with the same ``key``."""
    return (SLEEP, key)


def vardelay(cs: int) -> tuple:
    """VARDELAY: end this task here; the rest of its generator runs ``cs`` centiseconds later."""
    return (DELAY, cs, False)


def fixdelay(cs: int) -> tuple:
    """FIXDELAY: as VARDELAY, at FIXDELAY's cost."""
    return (DELAY, cs, True)
