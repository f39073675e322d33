"""Crew inputs: the ROD switch through MARKRUPT (KEYRUPT2) -> DESCBITS (LLGE p.817), and PROCEED on the
flashing V06N60 (KEYRUPT1 -> CHARIN -> the display's second return: STOPFIRE)."""
from __future__ import annotations

__all__ = ["markrupt", "keyrupt", "register"]


def markrupt(m, fp):
    """DESCBITS: one ROD click: RODCOUNT -1 (descend faster, channel 16 bit 7) or +1 (bit 6)."""
    yield m.w("interrupts", "MARKRUPT")
    if fp.rod_clicks:
        fp.e.RODCOUNT += fp.rod_clicks.pop(0)


def keyrupt(m, fp):
    """PROCEED while V06N60 flashes: wake the display job into STOPFIRE."""
    yield m.w("interrupts", "KEYRUPT")
    key = fp.flashing.proceed()
    if key is not None:
        yield from m.jobwake(key)


def register(m, fp) -> None:
    m.vectors["KEY2"] = lambda m: markrupt(m, fp)
    m.vectors["KEY1"] = lambda m: keyrupt(m, fp)
