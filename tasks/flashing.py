"""The flashing display and the crew's PROCEED: the one interface between the display jobs
(jobs/displays.py REFLASH/REGODSP) and the keyboard interrupt (tasks/crew.py KEYRUPT1).

A flashing display (V06N60, V06N64) leaves its job asleep in ENDIDLE holding its core set until the next
display replaces it or the crew answers PROCEED.  Every flashing display sleeps on the same kind of
address, ``(SLEEP_NOUN, job id)``, so whoever wakes it needs only the job id kept here.
"""
from __future__ import annotations

__all__ = ["SLEEP_NOUN", "FlashingDisplay"]

SLEEP_NOUN = "V06N60"     # the sleep address's first half for every flashing display (ENDIDLE)


class FlashingDisplay:
    """Which job is asleep on a flashing display, and whether the crew has answered PROCEED."""

    __slots__ = ("job_id", "proceed_pending")

    def __init__(self) -> None:
        self.job_id: int | None = None          # the job asleep on the flashing display (REFLASH)
        self.proceed_pending = False            # KEYRUPT1 PROCEED arrived; the woken job acts on it

    @staticmethod
    def key(job_id: int) -> tuple[str, int]:
        """The sleep address of job ``job_id``'s flashing display."""
        return (SLEEP_NOUN, job_id)

    def show(self, job_id: int) -> tuple[str, int]:
        """Job ``job_id`` now sleeps on the flashing display; returns its sleep address."""
        self.job_id = job_id
        return (SLEEP_NOUN, job_id)

    def take_over(self) -> tuple[str, int] | None:
        """A static display replaces the flashing one: the sleeping job's address (to wake it into
        ENDOFJOB), or None; nobody is left waiting."""
        old = self.job_id
        self.job_id = None
        return None if old is None else (SLEEP_NOUN, old)

    def proceed(self) -> tuple[str, int] | None:
        """The crew's PROCEED: the address to wake (and the answer recorded), or None if nothing flashes."""
        if self.job_id is None:
            return None
        self.proceed_pending = True
        return (SLEEP_NOUN, self.job_id)

    def answered(self, job_id: int) -> bool:
        """Woken job ``job_id``: True (and the answer consumed, the display gone) when the wake was the
        crew's PROCEED on this job's display, False when it was replaced by the next display."""
        if self.proceed_pending and self.job_id == job_id:
            self.proceed_pending = False
            self.job_id = None
            return True
        return False

    def forget(self) -> None:
        """GOPROG3: every job is gone, the sleeping display job too."""
        self.job_id = None
