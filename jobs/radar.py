"""The landing-radar jobs and tasks: LRHJOB and LRVJOB (NOVAC PRIO32) with RDGIMS, HIGATJOB (FINDVAC PRIO32),
Luminary 210's R12READ readings, and the radar-read interlock they share (P20-P25 INITREAD/RADAREAD,
IMU_MODE_SWITCHING_ROUTINES STALL/RADSTALL).

LRHJOB (LM131R1 SERVICER p.886-887) starts an altitude read (LRALT, one sample, about 95 ms) and LRVJOB
(p.885-886) a velocity read of the next VSELECT axis (LRVEL, five samples, about 500 ms; RDGIMS 170 ms in,
p.887); each then waits in RADSTALL until the read's end (RADARUPT -> GOODEND wakes it) and stores the
reading as guidance/lr.py store_altitude / store_velocity say (HMEAS, RNGEDBIT / VMEAS, VELDABIT, VSELECT,
STILBADH/STILBADV).  The plant (guidance/plant/radar.py) gives the sample: the altitude at the read's end,
the velocity at RDGIMS's time, which the listing puts "AT ABOUT THE MIDPOINT" of the five samples (p.887).
HIGATJOB (p.888) starts LRPOS2 and sleeps in RADSTALL, holding its core set and VAC, until the antenna
reaches position 2 (at most 22 s, else alarm 523), then POSGOOD: PRIOCHNG PRIO23, SETPOS2 (interpretive),
LPOS2FLG, NOLRREAD cleared; Luminary 210's (p.894) only clears NOLRREAD (its POSINDEX picks the beams).

R12READ (Luminary 178/210): READACCS waitlists it 1.75 s ahead, "0.25 SEC PRIOR TO NEXT READACCS ...
VELOCITY LANDING RADAR READINGS ARE CENTERED AROUND PIPTIME. 2 VELOCITY AND 1 ALTITUDE READINGS BEFORE
PIPTIME, 3 V AFTER" (Luminary210 SERVICER p.861).  R12READ's own code was not found in the stored listing,
so its structure here is estimated from that comment: a chain of six reads driven by RADARUPT (no job, no
RADSTALL), V V H V V V of one velocity axis, each velocity read one sample of R12_VEL_SAMPLE_MS taken at
its middle (so the five are centred on PIPTIME within a few ms); HMEAS is
stored at the altitude read's end (before PIPTIME); at the end VMEAS is the mean of the five velocity
readings and R12RDBIT is set, which SERVICER's R12THRU? waits for.

The interlock (Luminary099 p.553-555 and p.1329-1330, LM131R1 p.1321-1322): INITREAD takes the one
radar channel whatever read is in progress, so a second read replaces the first; RADSTALL looks at RADCADR
(MODECADR +2): +0 (read under way) -> the job sleeps with its CADR there; a CADR already there (another job
asleep in RADSTALL, its read now clobbered) -> MODABORT, BAILOUT 1210 (Luminary 099) / 31210 (LM131R1), a
software restart, which clears every MODECADR.  GOODEND wakes the RADSTALL sleeper.  (RADSTALL's -1 case,
a read ending before its job reaches RADSTALL, cannot arise here: the jobs call RADSTALL at once after
INITREAD.)  It is the scenario option ``radar_interlock`` (fp.radar_interlock), on by default; off, each read
wakes its own job at its end.
"""
from __future__ import annotations

from executive import ops
from executive.clock import TICKS_PER_MS, seconds_to_ticks
from guidance import lr

__all__ = ["RadarDevice", "lrhjob", "lrvjob", "rdgims", "higatjob", "r12read", "register", "ALT_READ_MS", "ALT_SAMPLES",
           "VEL_SAMPLES",
           "VEL_READ_MS", "VEL_SAMPLE_AT_MS", "R12_VEL_SAMPLE_MS", "R12_SEQUENCE", "HIGATE_LIMIT_S",
           "ALARM_523", "LRPOS2_CHECK_S"]

ALT_READ_MS = 95       # SERVICER p.886 LRHJOB: "GOES TO SLEEP WHILE THE SAMPLING IS DONE -- ABOUT 95 MS"
VEL_READ_MS = 500      # SERVICER p.885 LRVJOB: "5 VELOCITY SAMPLES ... ABOUT 500 MS"
VEL_SAMPLE_AT_MS = 170  # the five samples' mean, taken at RDGIMS's time: "AT ABOUT THE MIDPOINT" (p.887)
ALT_SAMPLES = 1        # Luminary099 p.554 LRALT: TC INITREAD -1 "ONE SAMPLE PER READING"
VEL_SAMPLES = 5        # Luminary099 SERVICER LRVEL: CAF FIVE "SPECIFY FIVE SAMPLES" to INITREAD (NSAMP, SAMPLIM)
R12_VEL_SAMPLE_MS = 78  # estimated: one LRVEL sample; 2 V + 1 H (95 ms) fill the 250 ms before PIPTIME
R12_SEQUENCE = ("V", "V", "H", "V", "V", "V")   # Luminary210 SERVICER p.861 comment at WAITLIST R12READ
HIGATE_LIMIT_S = 22    # SERVICER p.888 HIGATJOB: "IF THE LR ANTENNA ACHIEVES POSITION 2 WITHIN 22 SECONDS"
ALARM_523 = 0o523      # SERVICER p.888-889 POSALARM: OCT523, PRIOLARM
LRPOS2_CHECK_S = 0.01  # estimated: LRPOS2's own test of the position discrete (its code not read)


class RadarDevice:
    """RADCADR and the read in progress: ``reader`` (the job asleep in RADSTALL and its sleep address),
    ``read`` (the number of the read the channel now serves: INITREAD and a restart start a new one, so
    an older read's end is ignored), ``samples`` (the plant's reading of each read, by read number or, with
    the interlock off, by sleep address)."""

    __slots__ = ("reader", "read", "samples", "r12")

    def __init__(self) -> None:
        self.reader: tuple[int, object] | None = None
        self.read = 0
        self.samples: dict = {}
        self.r12: list | None = None          # R12READ's readings so far, or None when no chain runs

    def initread(self) -> int:
        """INITREAD: the channel now serves a new read (any read in progress is replaced)."""
        self.read += 1
        return self.read

    def restart(self) -> None:
        """A software restart clears RADCADR; a read in progress ends unseen."""
        self.reader = None
        self.read += 1
        self.samples.clear()
        self.r12 = None


def _sample(fp, kind: str, axis: int) -> dict:
    """The plant's reading now (the vehicle view brings the plant to the machine's clock)."""
    return fp.vehicle.radar(kind, axis)


def _read(m, job, fp, duration_ms: int, key, kind: str, axis: int = 0, sample_at_ms: int | None = None,
          samples: int = 1):
    """INITREAD for a read of ``duration_ms`` in ``samples`` equal samples, then RADSTALL (sleep until
    GOODEND, or BAILOUT 1210).  Every sample ends in a RADARUPT (RADAREAD); the last one's GOODEND wakes
    the job, the others start the next sample (NSAMP counted down).  Returns the reading
    (guidance/plant/radar.py), taken ``sample_at_ms`` into the read (default its end)."""
    at = duration_ms if sample_at_ms is None else sample_at_ms
    now = m.env.now
    dev = fp.radar_device
    read_ticks = duration_ms * TICKS_PER_MS
    if not fp.radar_interlock:                 # each read wakes its own job (no RADCADR model)
        for k in range(1, samples):
            m.at(now + read_ticks * k // samples, _sample_next, m, fp, None)
        m.at(now + at * TICKS_PER_MS, _take, fp, key, kind, axis)
        m.at(now + read_ticks, _radar_wake, m, key)
        yield ops.sleep(key)
        return dev.samples.pop(key, None)
    rid = dev.initread()
    for k in range(1, samples):
        m.at(now + read_ticks * k // samples, _sample_next, m, fp, rid)
    m.at(now + at * TICKS_PER_MS, _take, fp, rid, kind, axis)
    m.at(now + read_ticks, _sample_end, m, fp, rid)
    if dev.reader is not None:                 # STALL: RADCADR holds another job's CADR -> MODABORT
        yield from m.bailout(m.codes["radar_busy"])
        return None
    dev.reader = (job.id, key)                 # MODESLP: RADCADR := this job's CADR, JOBSLEEP
    yield ops.sleep(key)
    return dev.samples.pop(rid, None)


def _take(fp, slot, kind: str, axis: int) -> None:
    """The radar's sample of a read in progress, kept for the job that started it."""
    dev = fp.radar_device
    if isinstance(slot, int) and slot != dev.read:     # replaced by a newer INITREAD, or a restart since
        return
    dev.samples[slot] = _sample(fp, kind, axis)


def _sample_next(m, fp, rid: int | None) -> None:
    """RADARUPT at the end of a sample that is not a read's last (RADAREAD: the sample summed, NSAMP
    counted down, the next sample started); nothing when the read was replaced or a restart came since."""
    if rid is not None and rid != fp.radar_device.read:
        return

    def handler(m):
        yield m.w("interrupts", "RADARUPT")
    m.vectors["RADAR"] = handler
    m.request("RADAR")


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
    reading = yield from _read(m, job, fp, ALT_READ_MS, ("LRH", job.id), "altitude", samples=ALT_SAMPLES)
    if reading is not None:
        lr.store_altitude(fp.e, reading)


def lrvjob(m, job, fp):
    """LRVJOB: WAITLIST RDGIMS 170 ms, LRVEL of the next VSELECT axis (five velocity samples over about
    500 ms), RADSTALL until RADARUPT, store the reading (ENDLRV: VSELECT := that axis)."""
    yield m.w("jobs", "LRVJOB")
    yield from m.waitlist(17, "RDGIMS")
    yield ops.REL_OP
    axis = lr.next_vselect(fp.e.VSELECT)
    reading = yield from _read(m, job, fp, VEL_READ_MS, ("LRV", job.id), "velocity", axis, VEL_SAMPLE_AT_MS,
                               samples=VEL_SAMPLES)
    if reading is not None:
        lr.store_velocity(fp.e, reading)


def rdgims(m, task, fp):
    """RDGIMS: TIME2/TIME1, the CDUs and the PIPA counters (not zeroed) at about the velocity read's middle."""
    yield m.w("tasks", "RDGIMS")
    v = fp.vehicle
    lr.rdgims(fp.e, m.time_cs(), v.cdus(), v.pipa_counts())


def higatjob(m, job, fp):
    """HIGATJOB: BANKCALL LRPOS2 (the antenna starts for position 2), RADSTALL (asleep, holding its core
    set and VAC) until the position-2 discrete, then POSGOOD; no position 2 within 22 s -> alarm 523."""
    yield m.w("jobs", "HIGATJOB")
    lm = fp.vehicle.catch_up()
    lm.radar_reposition(2)
    arrive = lm.lr.moving_until if lm.lr.moving_until is not None else lm.t   # already there: at once
    key = ("HIGAT", job.id)
    good = arrive - lm.t <= HIGATE_LIMIT_S
    wait = (arrive - lm.t) if good else HIGATE_LIMIT_S
    # estimated: LRPOS2's GOODEND comes LRPOS2_CHECK_S after the discrete (at least that after the command)
    m.at(m.env.now + seconds_to_ticks(max(wait, LRPOS2_CHECK_S)), _radar_wake, m, key)
    yield ops.sleep(key)
    e = fp.e
    if not good:
        yield from m.alarm(ALARM_523)          # POSALARM (PRIOLARM): the crew's V34 terminates R12
        return
    if fp.feat["lr_task"] == "R12READ":        # Luminary 210 p.894: LRPOS := 1, NOLRREAD cleared
        e.NOLRREAD = False
        return
    yield ops.prio(0o23)                       # POSGOOD: PRIOCHNG PRIO23 "FOR INTERPRETIVE COMPS"
    yield m.w("jobs", "POSGOOD", interp=True)  # SETPOS2, UPFLAG LPOS2FLG, DOWNFLAG NOLRREAD, PHASCHNG 1
    lr.setpos(e, fp.pad, 2)
    e.LPOS2FLG = True
    e.NOLRREAD = False


def r12read(m, task, fp):
    """R12READ (Luminary 178/210): the readings centred on PIPTIME, as a RADARUPT-driven chain (see the
    module docstring: structure estimated).  R12RDBIT is cleared now and set by the chain's last read."""
    yield m.w("tasks", "R12READ")
    e = fp.e
    if fp.lrbypass or e.NOLRREAD:
        return
    e.R12RDBIT = False
    dev = fp.radar_device
    dev.r12 = []
    _r12_next(m, fp, lr.next_vselect(e.VSELECT))


def _r12_next(m, fp, axis: int) -> None:
    """Start the next read of the R12READ chain (INITREAD), its end a RADARUPT."""
    dev = fp.radar_device
    kind = R12_SEQUENCE[len(dev.r12)]
    rid = dev.initread()
    ms = ALT_READ_MS if kind == "H" else R12_VEL_SAMPLE_MS

    def end(m, fp=fp):
        def handler(m):
            yield m.w("interrupts", "RADARUPT")
            if dev.read != rid or dev.r12 is None:
                return
            reading = _sample(fp, "altitude", 0) if kind == "H" else dev.samples.pop(rid)
            dev.r12.append(reading)
            if kind == "H":                    # the altitude reading, just before PIPTIME, is stored at once
                lr.store_altitude(fp.e, reading)
            if len(dev.r12) < len(R12_SEQUENCE):
                yield m.w("tasks", "R12READ_NEXT")
                _r12_next(m, fp, axis)
                return
            _r12_done(fp, axis)
        m.vectors["RADAR"] = handler
        m.request("RADAR")
    if kind == "V":                            # the sample at the read's middle (readings centred on PIPTIME)
        m.at(m.env.now + ms * TICKS_PER_MS // 2, _r12_take, fp, rid, axis)
    m.at(m.env.now + ms * TICKS_PER_MS, end, m)


def _r12_take(fp, rid: int, axis: int) -> None:
    dev = fp.radar_device
    if dev.read == rid and dev.r12 is not None:
        dev.samples[rid] = _sample(fp, "velocity", axis)


def _r12_done(fp, axis: int) -> None:
    """The chain's end: VMEAS the mean of the five velocity readings (good only if all were), R12RDBIT set
    (HMEAS was stored at the altitude read's end, estimated: before PIPTIME, for this pass's POSUPDAT)."""
    dev, e = fp.radar_device, fp.e
    readings, dev.r12 = dev.r12, None
    vels = [r for k, r in zip(R12_SEQUENCE, readings) if k == "V"]
    lr.store_velocity(e, {"vel_mps": sum(r["vel_mps"] for r in vels) / len(vels),
                          "good": all(r["good"] for r in vels), "axis": axis})
    e.R12RDBIT = True


def register(m, fp) -> None:
    fp.radar_device = RadarDevice()
    m.entries["LRHJOB"] = lambda m, job: lrhjob(m, job, fp)
    m.entries["LRVJOB"] = lambda m, job: lrvjob(m, job, fp)
    m.entries["RDGIMS"] = lambda m, task: rdgims(m, task, fp)
    m.entries["HIGATJOB"] = lambda m, job: higatjob(m, job, fp)
    m.entries["R12READ"] = lambda m, task: r12read(m, task, fp)
