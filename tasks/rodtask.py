"""RODTASK (LM131R1 LLGE p.811): 1 s after P66VERT's TWIDDLE, FINDVAC PRIO22 into RODCOMP ("bumps all of
servicer job except RODCOMP"); no lateness test, no attitude command."""
from __future__ import annotations

__all__ = ["rodtask", "register"]


def rodtask(m, task, fp):
    yield m.w("tasks", "RODTASK")
    yield from m.findvac(fp.feat["rodjob_prio"], "RODJOB")


def register(m, fp) -> None:
    m.entries["RODTASK"] = lambda m, task: rodtask(m, task, fp)
