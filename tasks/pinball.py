"""The DSKY interlocks of PINBALL (PINBALL_GAME__BUTTONS_AND_LIGHTS) that decide whether an internal display
can go out: the one interface between the display jobs (jobs/displays.py), the crew's keys and the
monitor verb's MONREQ task (tasks/crew.py).

Luminary099 PINBALL p.437-465 (apollo11.md 3.6, 4.2):

- ``dsplock`` (DSPLOCK): set by every key the crew presses (CHARIN) except KEY REL; cleared by the
  MONITOR set-up, KEY REL (RELDSP) and any restart (STARTSB2);
- ``emb`` (MONSAVE1 bit 14, the external monitor bit): set when the crew keys a monitor verb (V16N68E);
  cleared by RELDSP and KILMONON;
- ``kill`` (MONSAVE1 bit 15, the kill-monitor bit): set by KILMONON (every NVSUB call that passes);
  MONREQ then ends the monitor (KILLMON);
- ``monitor`` (MONSAVE non-zero): a monitor is running (its MONREQ task re-arms every second);
- ``dsplist`` (DSPLIST): the job asleep in NVSUBUSY, at most one (a second sleeper is alarm 1206, which
  the display interface avoids: OKTOPLAY/WITCHONE first wakes the old sleeper into ENDOFJOB).

NVSUB is busy (returns to L+1 without displaying) while DSPLOCK or the external monitor bit is set.
"""
from __future__ import annotations

__all__ = ["NVSUBUSY", "Pinball"]

NVSUBUSY = "NVSUBUSY"     # the sleep address's first half of a display job asleep on a busy NVSUB


class Pinball:
    """DSPLOCK, the monitor bits and the NVSUBUSY sleeper (one per flight program)."""

    __slots__ = ("dsplock", "emb", "kill", "monitor", "dsplist", "released", "keys")

    def __init__(self) -> None:
        self.dsplock = False
        self.emb = False
        self.kill = False
        self.monitor = False
        self.dsplist: int | None = None     # the job id asleep in NVSUBUSY
        self.released: int | None = None    # the sleeper RELDSP woke (PLAYJUM1: it displays again)
        self.keys: list[str] = []           # keys pressed and not yet taken by KEYRUPT1

    def busy(self) -> bool:
        """NVSUB's test: DSPLOCK or the external monitor bit (p.452)."""
        return self.dsplock or self.emb

    def nvsub_passed(self) -> None:
        """An NVSUB call that found the display system free: KILMONON (MONSAVE1 := BIT15: kill bit on,
        external monitor bit off), so a running monitor ends at its next MONREQ."""
        self.kill = True
        self.emb = False

    def sleep(self, job_id: int) -> tuple[str, int]:
        """RESTSLEP -> NVSUBUSY: job ``job_id`` sleeps in DSPLIST; its sleep address."""
        self.dsplist = job_id
        return (NVSUBUSY, job_id)

    def take_sleeper(self) -> tuple[str, int] | None:
        """OKTOPLAY's WITCHONE: DSPLIST is emptied; the old sleeper's address (to wake it into ENDOFJOB,
        XCHTOEND), or None."""
        old, self.dsplist = self.dsplist, None
        return None if old is None else (NVSUBUSY, old)

    def monitor_setup(self) -> bool:
        """MONITOR (p.437-438) for a keyboard-initiated monitor verb: DSPLOCK := +0, external monitor bit
        set, kill bit off.  True when no monitor was running (MONREQ must be waitlisted in 1 cs)."""
        start = not self.monitor
        self.dsplock = False
        self.emb = True
        self.kill = False
        self.monitor = True
        return start

    def killmon(self) -> None:
        """KILLMON (MONREQ with the kill bit set): MONSAVE and MONSAVE1 zeroed."""
        self.monitor = False
        self.kill = False
        self.emb = False

    def reldsp(self) -> tuple[str, int] | None:
        """RELDSP (p.464-465): external monitor bit off, DSPLOCK := +0, the DSPLIST sleeper woken (returned:
        its address; it then displays again through PLAYJUM1)."""
        self.emb = False
        self.dsplock = False
        old = self.take_sleeper()
        if old is not None:
            self.released = old[1]
        return old

    def woken_to_play(self, job_id: int) -> bool:
        """Woken NVSUBUSY sleeper ``job_id``: True (and consumed) when RELDSP woke it to display again,
        False when the next display job's WITCHONE woke it into ENDOFJOB (XCHTOEND)."""
        if self.released == job_id:
            self.released = None
            return True
        return False

    def restart(self) -> None:
        """STARTSB2: DSPLOCK, MONSAVE, MONSAVE1, CADRSTOR and DSPLIST cleared (the monitor is killed)."""
        self.dsplock = self.emb = self.kill = self.monitor = False
        self.dsplist = self.released = None
        self.keys.clear()                   # a key request pending at GOJAM is lost with the others
