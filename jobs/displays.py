"""The display interface (DISPLAY_INTERFACE_ROUTINES) and the PINBALL jobs of a descent: displays that run
inside their caller's job (MAKEPLAY/REFLASH), the R-form displays that start a separate display job
(REGODSPR), the monitor verb's MONDO job, the keyboard's CHARIN job, and the major-mode display job
(NEWMODEX's DSPMMJOB).

DISPEX66 = DISPEXIT+3 (LLGE p.808-809, Errata B5): FLUNDISP set -> ENDOFJOB; otherwise VERTDISP and the
revision's P66 display form (manifest feature ``p66_display``):

- ``REFLASH`` (LM131R1): MAKEPLAY raises the job to PRIO33 (M9), the display is shown, the previous
  flashing display job is woken and sent to ENDOFJOB (XCHTOEND), and this job sleeps in ENDIDLE holding
  its core set (and, before Luminary 173, its VAC) until the next REFLASH replaces it; with the DSKY
  busy (a keyed monitor) the job first sleeps in NVSUBUSY, as the display job below;
- ``REGODSPR`` (Luminary 099, LLGE p.814-815, DISPLAY_INTERFACE p.1358-1361): GODSPRS1 starts a NOVAC
  display job at the user's priority (PRIORITY MASK PRIO37) and returns; the guidance job ends
  (ENDLLJOB), freeing its core set and VAC.  The display job (MAKEPLAY) raises itself to PRIO33 when first
  dispatched, wakes the previous NVSUBUSY sleeper into ENDOFJOB (OKTOPLAY: WITCHONE, XCHTOEND), and calls
  NVSUB: free -> the display goes out (KILMONON), ENDOFJOB; busy (DSPLOCK or the external monitor bit,
  tasks/pinball.py) -> REST/RESTSLEP: it sleeps in NVSUBUSY holding its core set until KEY REL (RELDSP:
  PLAYJUM1, display again) or the next display job's WITCHONE (ENDOFJOB).

V16N68 (PINBALL p.437-439, apollo11.md 4.2): the MONREQ task (tasks/crew.py) starts MONDO (NOVAC PRIO30)
every second; MONDO ends at once if the kill bit is set, goes to MONBUSY (KEY REL light) if DSPLOCK is
set, otherwise displays the noun in V06 form.  It never sleeps.  CHARIN (NOVAC PRIO30, one per key,
KEYRUPT1) sets DSPLOCK, runs the MONITOR set-up on the ENTER of V16N68E and VBRELDSP on KEY REL.
"""
from __future__ import annotations

from executive import ops

__all__ = ["dispex66", "reflash", "regodsp", "regodspr", "reflashr", "makeplay", "makeflash", "mondo", "charin",
           "dspmmjob", "register",
           "MONDO_PRIO", "CHARIN_PRIO"]

MONDO_PRIO = 0o30      # PINBALL p.438 MONREQ: CAF CHRPRIO, TC NOVAC MONDO (CHRPRIO OCT 30000, p.461)
CHARIN_PRIO = 0o30     # KEYRUPT1: NOVAC CHRPRIO CHARIN (PINBALL p.461 CHRPRIO)


def dispex66(m, job, fp):
    """DISPEXIT+3 -> VERTDISP -> REFLASH V06N60, then sleep until replaced (or crew response)."""
    if fp.flundisp:
        yield ops.END_OP
        return
    if fp.feat["p66_display"] == "REGODSPR":
        yield from regodspr(m, job, fp, "V06N60")
        yield ops.END_OP                        # ENDLLJOB: TCF ENDOFJOB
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
    if fp.pinball.busy() or fp.pinball.dsplist is not None:
        if not (yield from _in_job_busy(m, job, fp)):
            yield ops.END_OP
            return
    yield m.w("jobs", cost or noun)
    fp.pinball.nvsub_passed()                   # NVSUB passed: KILMONON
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
    if fp.pinball.busy() or fp.pinball.dsplist is not None:
        if not (yield from _in_job_busy(m, job, fp)):
            yield ops.END_OP
            return
    yield m.w("jobs", cost or noun)
    fp.pinball.nvsub_passed()                   # NVSUB passed: KILMONON
    m.trace.emit(m.env.now, "display", job.name, job.id, noun)
    old = fp.flashing.take_over()
    if old is not None:
        yield from m.jobwake(old)
        yield ops.REL_OP
    yield ops.END_OP


def _wake_previous(m, fp):
    """OKTOPLAY's WITCHONE: wake the NVSUBUSY sleeper, or else the ENDIDLE one (a flashing display)."""
    old = fp.pinball.take_sleeper()
    if old is None:
        old = fp.flashing.take_over()
    if old is not None:
        yield from m.jobwake(old)
        yield ops.REL_OP


def _in_job_busy(m, job, fp):
    """A display inside its caller's job (REFLASH, REGODSP: GOFLASH2 -> MAKEPLAY) while the DSKY is busy
    or a job sleeps in NVSUBUSY: OKTOPLAY's WITCHONE wakes the NVSUBUSY sleeper (or else the ENDIDLE one,
    a flashing display) into ENDOFJOB; while NVSUB is busy the job sleeps in NVSUBUSY holding its core set
    (and its VAC, unless the revision has VACRLEAS).  True: RELDSP woke it, the display goes on; False:
    the next display job woke it into ENDOFJOB."""
    pin = fp.pinball
    yield from _wake_previous(m, fp)
    while pin.busy():
        if fp.feat["vacrleas"]:
            m.vacrleas(job)
        yield m.w("jobs", "MAKEPLAY_BUSY")
        yield ops.sleep(pin.sleep(job.id))
        if not pin.woken_to_play(job.id):
            return False
    return True


def regodspr(m, job, fp, noun: str, cost: str | None = None):
    """REGODSPR ``noun`` (GODSPR2 -> GODSPRS1 -> BOTHJOBS): a NOVAC display job (MAKEPLAY) at the user's
    nominal priority, then the immediate return to the user (RELINT, BANKJUMP)."""
    yield m.w("jobs", "GODSPRS1")
    yield from m.novac(job.prio, "MAKEPLAY", noun, cost)
    yield ops.REL_OP


def makeplay(m, job, fp, noun: str, cost: str | None = None):
    """The display job of an R-form static display: PRIOCHNG PRIO33, WITCHONE/XCHTOEND on the old NVSUBUSY
    sleeper, then NVSUB: out (cost ``cost`` or ``noun``), or asleep in NVSUBUSY while the DSKY is busy."""
    yield ops.prio(0o33)                        # MAKEPLAY: PRIOCHNG PRIO33 "for fast jobs after wake"
    pin = fp.pinball
    old = pin.take_sleeper()                    # OKTOPLAY: WITCHONE (DSPLIST, else CADRSTOR), JOBWAKE,
    if old is None:                             # XCHTOEND
        old = fp.flashing.take_over()
    if old is not None:
        yield from m.jobwake(old)
        yield ops.REL_OP
    while pin.busy():                           # NVMONOPT returns to L+1: REST -> RESTSLEP -> NVSUBUSY
        yield m.w("jobs", "MAKEPLAY_BUSY")
        yield ops.sleep(pin.sleep(job.id))
        if not pin.woken_to_play(job.id):       # XCHTOEND by the next display job: ENDOFJOB
            yield ops.END_OP
            return
        # RELDSP woke it at PLAYJUM1: GOPLAY (NVDSP) again
    yield m.w("jobs", cost or noun)
    pin.nvsub_passed()                          # NVSUB passed: KILMONON
    m.trace.emit(m.env.now, "display", job.name, job.id, noun)
    yield ops.END_OP                            # ISITN00: not flash, not GOPERF -> ENDOFJOB


def reflashr(m, job, fp, noun: str, on_proceed, cost: str | None = None):
    """REFLASHR ``noun`` (GODSPRS -> GODSPRS1 -> VACDSP/SPVAC): a FINDVAC display job (MAKEFLASH) at the
    user's nominal priority, then the immediate return (CALL CADR +4: ENDLLJOB)."""
    yield m.w("jobs", "GODSPRS1")
    yield from m.findvac(job.prio, "MAKEFLASH", noun, on_proceed, cost)
    yield ops.REL_OP


def makeflash(m, job, fp, noun: str, on_proceed, cost: str | None = None):
    """The display job of an R-form flashing display: PRIOCHNG PRIO33, WITCHONE/XCHTOEND on the old
    sleeper, NVSUB (asleep in NVSUBUSY while the DSKY is busy), then FLASHSUB/ENDIDLE: asleep holding its
    core set and VAC until the crew's PROCEED (ENDIT: PRIOCHNG back to the user's priority, then the
    user's PROCEED return ``on_proceed(fp)`` in this job) or the next display's XCHTOEND; ENDOFJOB."""
    user_prio = job.prio                         # MAKEPLAY: USERPRIO := PRIORITY MASK PRIO37
    yield ops.prio(0o33)
    pin = fp.pinball
    yield from _wake_previous(m, fp)
    while pin.busy():
        yield m.w("jobs", "MAKEPLAY_BUSY")
        yield ops.sleep(pin.sleep(job.id))
        if not pin.woken_to_play(job.id):
            yield ops.END_OP
            return
    yield m.w("jobs", cost or noun)
    pin.nvsub_passed()
    m.trace.emit(m.env.now, "display", job.name, job.id, noun)
    yield ops.sleep(fp.flashing.show(job.id))    # FLASHSUB -> ENDIDLE (CADRSTOR)
    if fp.flashing.answered(job.id):
        yield ops.prio(user_prio)                # ENDIT: CA USERPRIO, PRIOCHNG
        on_proceed(fp)                           # BANKJUMP to the user's CADR +2 (P64CEED)
    yield ops.END_OP


def mondo(m, job, fp):
    """MONDO (PINBALL p.438-439): kill bit -> ENDOFJOB; DSPLOCK -> MONBUSY (KEY REL light); else the noun
    in V06 form (UPDATNN, TESTNN, the three registers, PASTEVB) -> ENDOFJOB.  Never sleeps, no VAC."""
    pin = fp.pinball
    if pin.kill:
        yield m.w("jobs", "MONBUSY")
        return
    if pin.dsplock:
        yield m.w("jobs", "MONBUSY")
        return
    yield m.w("jobs", "MONDO")
    m.trace.emit(m.env.now, "display", job.name, job.id, "V16N68")


def charin(m, job, fp, key: str):
    """CHARIN (PINBALL): one key.  KEY REL -> VBRELDSP; any other key sets DSPLOCK; the ENTER that
    completes V16N68 runs the MONITOR set-up (DSPLOCK := +0, external monitor bit, MONREQ in 1 cs), the one
    of V57 sets LRINH (permit LR updates), the one of V05N09 displays the alarm codes."""
    pin = fp.pinball
    yield m.w("jobs", "CHARIN")
    if key == "KEYREL":
        # VBRELDSP: old DSPLOCK and EMB both set -> UNSUSPEN (the monitor goes on); else RELDSP, which
        # wakes the NVSUBUSY sleeper to display again
        if pin.dsplock and pin.emb:
            pin.dsplock = False
            return
        old = pin.reldsp()
        if old is not None:
            yield from m.jobwake(old)
            yield ops.REL_OP
        return
    pin.dsplock = True
    fp.verb_buffer = key if key == "V" else fp.verb_buffer + key
    if key == "E":
        typed, fp.verb_buffer = fp.verb_buffer, ""
        if typed == "V16N68E":
            yield m.w("jobs", "MONITOR_SETUP")
            if pin.monitor_setup():
                yield from m.waitlist(1, "MONREQ")   # under INHINT, then RELINT
                yield ops.REL_OP
        elif typed == "V57E":
            # V57, "PERMIT LANDING RADAR UPDATES" (extended verb, in this CHARIN job): UPFLAG LRINH
            yield m.w("jobs", "V57_PERMIT")
            fp.e.LRINH = True
        elif typed == "V05N09E":
            # V05N09E: noun 09, the alarm codes, in octal (FAILREG); DSPLOCK stays set until KEY REL
            yield m.w("jobs", "V05N09_DISPLAY")


def dspmmjob(m, job, fp):
    """DSPMMJOB (PHASE_TABLE_MAINTENANCE NEWMODEX): show the new major mode, PRIO30, then end."""
    yield m.w("jobs", "DSPMMJOB")


def register(m, fp) -> None:
    m.entries["DSPMMJOB"] = lambda m, job: dspmmjob(m, job, fp)
    m.entries["MAKEPLAY"] = lambda m, job, noun, cost=None: makeplay(m, job, fp, noun, cost)
    m.entries["MAKEFLASH"] = lambda m, job, noun, on_proceed, cost=None: makeflash(m, job, fp, noun, on_proceed,
                                                                                  cost)
    m.entries["MONDO"] = lambda m, job: mondo(m, job, fp)
    m.entries["CHARIN"] = lambda m, job, key: charin(m, job, fp, key)
