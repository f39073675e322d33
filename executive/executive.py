"""The Executive (EXECUTIVE.agc): core sets, VAC areas, NEWJOB and the switching of jobs.

8 core sets physically swapped with set 0 by CHANJOB; 5 VAC areas handed out lowest first; core sets
found by NOVAC3's lowest-first scan.  The whole 15-bit PRIORITY word is compared strictly-greater,
low 9 bits included (FINDVAC jobs carry their VAC's address there, NOVAC jobs FAKEPRET).  NEWJOB is
-0 while idle (``-1`` here), +0 when nothing waits (``0``), or the core set that should run next.
NOVAC, FINDVAC and JOBWAKE return with INHINT still set (Errata B3).  Each method names the routine
it models.
"""
from __future__ import annotations

from . import ops
from .activities import Activity, Job, Restart
from .ops import W

__all__ = ["Executive"]


class Executive:
    """NOVAC/FINDVAC, JOBWAKE, VACRLEAS, EJSCAN, CHANJOB/CHANG, PRIOCHNG, ENDOFJOB, JOBSLEEP, DUMMYJOB."""

    __slots__ = ()

    def _word_of(self, j: Job | None) -> int:
        """A core set's PRIORITY word as a signed number: -0 (free) and asleep (negative) lose."""
        if j is None:
            return -1
        return -j.word if j.asleep else j.word

    def _create(self, prio: int, name: str, findvac: bool, args: tuple, entry: str | None = None,
                fn=None) -> Job:
        """NOVAC / FINDVAC: reserve a VAC (FINDVAC), the lowest free core set, then SETLOC."""
        vac = 0
        if findvac:
            for n in range(1, self.n_vacs + 1):
                if not self.vacs[n]:
                    vac = n
                    break
            else:
                self._holders(self.codes["no_vac"])
                self._bailout(self.codes["no_vac"])
        for i in range(self.n_sets):
            if self.sets[i] is None:
                break
        else:
            self._holders(self.codes["no_coreset"])
            self._bailout(self.codes["no_coreset"])
        if vac:
            self.vacs[vac] = True
        low9 = self.vac_low9[vac - 1] if vac else self.novac_low9
        word = (prio << self.prio_shift) | low9
        self._ids += 1
        job = Job(self._ids, name, prio, word, vac, entry or name)
        fn = fn or self.entries[entry or name]
        job.gen = fn(self, job, *args)
        self.sets[i] = job
        self._post_newjob(i, word)
        tr = self.trace
        tr.emit(self.env._now, "job_new", name, job.id, i, vac, prio, word)
        if self._detail:
            self._pools()
        return job

    def _post_newjob(self, i: int, word: int) -> None:
        """SETLOC/NEWJOB (NOVAC2, JOBWAKE2): core set ``i`` now holds an active job of ``word``.

        Set 0 is free only while idle (SPECTEST): the job is started directly (NUDIRECT), NEWJOB := +0,
        unless a more urgent candidate already waits.  Any other set becomes NEWJOB's single
        candidate if its word is strictly greater than the present candidate's (or the running job's).
        """
        newjob = self.newjob
        if i == 0:
            if newjob == -1:
                self.newjob = 0
            elif newjob > 0 and word > self._word_of(self.sets[newjob]):
                self.newjob = 0
        elif word > self._word_of(self.sets[newjob] if newjob > 0 else self.sets[0]):
            self.newjob = i

    def _holders(self, code: int) -> None:
        """The ``holders`` record before a pool-exhaustion BAILOUT (FINDVAC2, NEXTCORE, FILLED): every
        occupied core set's job (PRIORITY word, PRIO, asleep, VAC) and every VAC area's job.  Only at
        these alarms, so off the hot path."""
        sets = tuple((i, j.id, j.name, j.word, j.prio, j.asleep, j.vac)
                     for i, j in enumerate(self.sets) if j is not None)
        vacs = tuple(sorted((j.vac, j.id) for j in self.sets if j is not None and j.vac))
        self.trace.emit(self.env._now, "holders", f"{code:05o}", sets, vacs)

    def _pools(self) -> None:
        self.trace.emit(self.env._now, "pools", "POOLS", sum(1 for s in self.sets if s is not None),
                        sum(self.vacs), len(self.tasks))

    def _scanned(self) -> int:
        """How many occupied core sets NOVAC3's lowest-first scan passes before a free one (its cost)."""
        n = 0
        for s in self.sets:
            if s is None:
                break
            n += 1
        return n

    def novac(self, prio: int, name: str, *args, entry=None, fn=None):
        """NOVAC (EXECUTIVE p.1097): a job with no VAC area; returns with INHINT still set (Errata B3)."""
        occupied = self._scanned()
        yield ops.INH_OP
        yield (W, self._cost["NOVAC_BASE"] + occupied * self._cost["NOVAC_PER_SET"], 0)
        return self._create(prio, name, False, args, entry, fn)

    def findvac(self, prio: int, name: str, *args, entry=None, fn=None):
        """FINDVAC (EXECUTIVE p.1097-1101): a job with a VAC area; returns with INHINT still set."""
        occupied = self._scanned()
        yield ops.INH_OP
        yield (W, self._cost["FINDVAC_BASE"] + sum(self.vacs) * self._cost["FINDVAC_PER_VAC"]
               + occupied * self._cost["NOVAC_PER_SET"], 0)
        return self._create(prio, name, True, args, entry, fn)

    def jobwake(self, key):
        """JOBWAKE (EXECUTIVE JOBWAKE2): wake the sleeping job whose LOC is ``key``; None if none."""
        yield ops.INH_OP
        yield (W, self._cost["JOBWAKE"], 0)
        for i, j in enumerate(self.sets):
            if j is not None and j.asleep and j.wake_key == key:
                j.asleep = False
                j.wake_key = None
                self.trace.emit(self.env._now, "wake", j.name, j.id)
                self._post_newjob(i, j.word)
                return j
        return None

    def vacrleas(self, job: Job) -> None:
        """VACRLEAS (Luminary 173 on): release the job's VAC; it becomes a NOVAC job (low 9 bits FAKEPRET)."""
        if self._free_vac(job):
            job.word = (job.word & ~((1 << self.prio_shift) - 1)) | self.novac_low9
            self.trace.emit(self.env._now, "vacrleas", job.name, job.id)
            if self._detail:
                self._pools()

    def _free_vac(self, job: Job) -> bool:
        """Give the job's VAC area back to the pool (ENDOFJOB, VACRLEAS); False if it held none."""
        if not job.vac:
            return False
        self.vacs[job.vac] = False
        job.vac = 0
        return True

    def _ejscan(self, high: int) -> int:
        """EJSCAN: the core set (1..7) with the highest active word strictly above ``high``, or 0."""
        best = 0
        for k in range(1, self.n_sets):
            j = self.sets[k]
            if j is not None and not j.asleep and j.word > high:
                high = j.word
                best = k
        return best

    def _chanjob(self, k: int, how: str, overhead: int) -> None:
        """CHANJOB: swap core set 0 with set ``k``; the job now in set 0 runs (with RELINT)."""
        out = self.cur
        s = self.sets
        s[0], s[k] = s[k], s[0]
        self.newjob = 0
        j = s[0]
        j.inhint = False
        j.overhead = overhead
        j.no_check_at = j.done
        self.cur = j
        self._begin(j)
        if self._detail:
            self.trace.emit(self.env._now, "dispatch", j.name, j.id, out.id, how)

    def _chang(self) -> None:
        """CHANG1/CHANG2: the running job meets NEWJOB > 0 at a check point and gives way."""
        self._chanjob(self.newjob, "CHANG", self._cost["CHANG"])

    def _priochng(self, a: Activity, nn: int) -> None:
        """PRIOCHNG (EXECUTIVE PRIOCH2/EJSCAN): switch at once only if a job is strictly more urgent."""
        if a is not self.cur or a.kind != "JOB":
            raise ValueError("PRIOCHNG outside a job")
        old = a.prio
        a.prio = nn
        a.word = (nn << self.prio_shift) | (a.word & ((1 << self.prio_shift) - 1))
        self.trace.emit(self.env._now, "prio", a.name, a.id, old, nn)
        k = self._ejscan(a.word)
        a.inhint = False                      # ENDPRCHG RELINT
        if k:
            self.newjob = k
            self._chanjob(k, "PRIOCHNG", self._cost["PRIOCHNG_SWITCH"])
        else:
            self.newjob = 0                   # ENDPRCHG -1: TS NEWJOB with +0
            a.remaining = self._cost["PRIOCHNG"]
            a.check_every = 0
            a.done = 0
            self._begin(a)

    def _endofjob(self) -> None:
        """ENDOFJOB (ENDJOB1): free core set 0 and the VAC, then EJSCAN or DUMMYJOB."""
        j = self.cur
        if j.kind != "JOB":
            raise ValueError("ENDOFJOB outside a job")
        self.trace.emit(self.env._now, "job_end", j.name, j.id)
        self._spend(j)
        self.sets[0] = None
        self._free_vac(j)
        k = self._ejscan(-1)
        if k:
            self._chanjob(k, "ENDOFJOB", self._cost["ENDOFJOB_SWITCH"])
        else:
            self._to_idle(self._cost["ENDOFJOB_IDLE"])
        if self._detail:
            self._pools()

    def _jobsleep(self, key) -> None:
        """JOBSLEEP (JOBSLP1): complement PRIORITY (asleep), keep core set and VAC, then EJSCAN."""
        j = self.cur
        j.asleep = True
        j.wake_key = key
        self.trace.emit(self.env._now, "sleep", j.name, j.id)
        k = self._ejscan(-1)
        if k:
            self._chanjob(k, "JOBSLEEP", self._cost["JOBSLEEP_SWITCH"])
        else:
            self._to_idle(self._cost["JOBSLEEP_IDLE"])

    def _to_idle(self, overhead: int) -> None:
        """DUMMYJOB: NEWJOB := -0, RELINT, loop at ADVAN."""
        self.newjob = -1
        self.idle.overhead = overhead
        self.idle.inhint = False
        self.cur = self.idle
        self._begin(self.idle)

    def _leave_idle(self) -> None:
        """ADVAN sees NEWJOB: +0 -> NUDIRECT (job already in set 0), positive -> NUCHANG2/CHANJOB."""
        self._charge()
        if self.newjob == 0:
            j = self.sets[0]
            j.inhint = False
            j.overhead = self._cost["ADVAN_START"]
            self.cur = j
            self._begin(j)
            if self._detail:
                self.trace.emit(self.env._now, "dispatch", j.name, j.id, -1, "DIRECT")
        else:
            self._chanjob(self.newjob, "IDLE", self._cost["NUCHANG2"])

    def spawn(self, prio: int, name: str, *args, findvac=True, fn=None) -> Job:
        """Create a job from outside any code (a scenario's initial state), at no processor cost.

        A full pool is handled as inside code: alarm 1201/1202 and a restart (returns None)."""
        self._charge()
        try:
            j = self._create(prio, name, findvac, args, None, fn)
        except Restart as r:
            self._enema(r)
            j = None
        self._go()
        return j
