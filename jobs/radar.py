"""Landing-radar read jobs (SERVICER LRHTASK/LRHJOB, READV/LRVJOB, RDGIMS; NOVAC PRIO32) and the radar-read
interlock they share (P20-P25 INITREAD/RADAREAD, IMU_MODE_SWITCHING_ROUTINES STALL/RADSTALL).

LRHJOB starts an altitude read (LRALT, one sample, about 95 ms) and LRVJOB a velocity read (LRVEL, five
samples, about 500 ms, RDGIMS 170 ms in); each then waits in RADSTALL until the read's end (RADARUPT ->
GOODEND wakes it; spec 7.1).  Their processor time is the LR allowance of the cost table (estimated).

The interlock (Luminary099 p.553-555 and p.1329-1330, LM131R1 p.1321-1322): INITREAD takes the one
radar channel (CHAN13's select bits) whatever read is in progress, so a second read replaces the first;
RADSTALL looks at RADCADR (MODECADR +2): +0 (read under way) -> the job sleeps with its CADR there; a
CADR already there (another job asleep in RADSTALL, its read now clobbered) -> MODABORT, BAILOUT 1210
(Luminary 099) / 31210 (LM131R1), a software restart, which clears every MODECADR.  GOODEND wakes the
RADSTALL sleeper.  (RADSTALL's -1 case, a read ending before its job reaches RADSTALL, cannot arise here:
the jobs call RADSTALL at once after INITREAD.)

The interlock is the scenario option ``radar_interlock`` (fp.radar_interlock), off by default: the listing
always has it, but switching it on changes LM131R1 runs with the radar on under high TLOSS (the
speed fixture a13_sources then gets a 31210 at 24.03 s), and regenerating those fixtures is not this
change's to make.  Off, each read wakes its own job at its end, as before.
"""
from __future__ import annotations

from executive import ops
from executive.clock import TICKS_PER_MS

__all__ = ["RadarDevice", "lrhjob", "lrvjob", "rdgims", "register", "ALT_READ_MS", "VEL_READ_MS"]

ALT_READ_MS = 95       # SERVICER p.893 LRHJOB: "GOES TO SLEEP WHILE THE SAMPLING IS DONE -- ABOUT 95 MS"
VEL_READ_MS = 500      # SERVICER p.892 LRVJOB: "5 VELOCITY SAMPLES ... ABOUT 500 MS"


class RadarDevice:
    """RADCADR and the read in progress: ``reader`` (the job asleep in RADSTALL and its sleep address),
    ``read`` (the number of the read the channel now serves: INITREAD and a restart start a new one, so
    an older read's end is ignored)."""

    __slots__ = ("reader", "read")

    def __init__(self) -> None:
        self.reader: tuple[int, object] | None = None
        self.read = 0

    def initread(self) -> int:
        """INITREAD: the channel now serves a new read (any read in progress is replaced)."""
        self.read += 1
        return self.read

    def restart(self) -> None:
        """A software restart clears RADCADR; a read in progress ends unseen."""
        self.reader = None
        self.read += 1


def _read(m, job, fp, duration_ms: int, key):
    """INITREAD for a read of ``duration_ms``, then RADSTALL (sleep until GOODEND, or BAILOUT 1210)."""
    if not fp.radar_interlock:                 # each read wakes its own job (no RADCADR model)
        m.at(m.env.now + duration_ms * TICKS_PER_MS, _radar_wake, m, key)
        yield ops.sleep(key)
        return
    dev = fp.radar_device
    rid = dev.initread()
    m.at(m.env.now + duration_ms * TICKS_PER_MS, _sample_end, m, fp, rid)
    if dev.reader is not None:                 # STALL: RADCADR holds another job's CADR -> MODABORT
        yield from m.bailout(m.codes["radar_busy"])
        return
    dev.reader = (job.id, key)                 # MODESLP: RADCADR := this job's CADR, JOBSLEEP
    yield ops.sleep(key)


def _sample_end(m, fp, rid: int) -> None:
    """The radar's sample-end interrupt (RADARUPT -> RADAREAD -> GOODEND) for read ``rid``."""
    def handler(m):
        yield m.w("interrupts", "RADARUPT")
        dev = fp.radar_device
        if dev.read != rid or dev.reader is None:   # replaced by a newer INITREAD, or a restart since
            return
        _, key = dev.reader
        dev.reader = None
        yield from m.jobwake(key)
    m.vectors["RADAR"] = handler
    m.request("RADAR")


def _radar_wake(m, key):
    """RADARUPT at the end of a read, waking the job that started it (interlock off)."""
    def handler(m):
        yield m.w("interrupts", "RADARUPT")
        yield from m.jobwake(key)
    m.vectors["RADAR"] = handler
    m.request("RADAR")


def lrhjob(m, job, fp):
    """LRHJOB: LRALT (one altitude sample, about 95 ms), RADSTALL until RADARUPT, store the reading."""
    yield m.w("jobs", "LRHJOB")
    yield from _read(m, job, fp, ALT_READ_MS, ("LRH", job.id))


def lrvjob(m, job, fp):
    """LRVJOB: RDGIMS 170 ms in (a waitlist task), LRVEL (five velocity samples over about 500 ms),
    RADSTALL until RADARUPT."""
    yield m.w("jobs", "LRVJOB")
    yield from m.waitlist(17, "RDGIMS")
    yield ops.REL_OP
    yield from _read(m, job, fp, VEL_READ_MS, ("LRV", job.id))


def rdgims(m, task, fp):
    """RDGIMS: read the gimbal angles during the velocity read."""
    yield m.w("tasks", "RDGIMS")


def register(m, fp) -> None:
    fp.radar_device = RadarDevice()
    m.entries["LRHJOB"] = lambda m, job: lrhjob(m, job, fp)
    m.entries["LRVJOB"] = lambda m, job: lrvjob(m, job, fp)
    m.entries["RDGIMS"] = lambda m, task: rdgims(m, task, fp)
