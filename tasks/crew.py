"""Crew inputs: the ROD switch through MARKRUPT (KEYRUPT2) -> DESCBITS (LLGE p.817), PROCEED on the
flashing V06N60 (KEYRUPT1 -> CHARIN -> the display's second return: STOPFIRE), the DSKY keys of a keyed
verb (V16N68E, KEY REL: KEYRUPT1 -> NOVAC CHRPRIO CHARIN, jobs/displays.py), and the monitor verb's MONREQ
task (PINBALL p.438: every MONDEL = 1 s while the monitor runs)."""
from __future__ import annotations

from executive.clock import seconds_to_ticks

__all__ = ["markrupt", "keyrupt", "monreq", "press_keys", "split_keys", "register", "MONDEL_CS"]

MONDEL_CS = 100        # PINBALL p.438 MONDEL OCT 144 "FOR 1 SEC MONITOR INTERVALS"


def markrupt(m, fp):
    """DESCBITS: one ROD click: RODCOUNT -1 (descend faster, channel 16 bit 7) or +1 (bit 6)."""
    yield m.w("interrupts", "MARKRUPT")
    if fp.rod_clicks:
        fp.e.RODCOUNT += fp.rod_clicks.pop(0)


def keyrupt(m, fp):
    """KEYRUPT1: a DSKY key of a keyed verb -> NOVAC CHRPRIO CHARIN; otherwise (the scenario's PROCEED)
    PROCEED while V06N60 flashes: wake the display job into STOPFIRE."""
    keys = fp.pinball.keys
    if keys:
        yield m.w("interrupts", "KEYRUPT1_LEADIN")
        yield from m.novac(0o30, "CHARIN", keys.pop(0))   # CHRPRIO (PINBALL p.461)
        return
    yield m.w("interrupts", "KEYRUPT")
    key = fp.flashing.proceed()
    if key is not None:
        yield from m.jobwake(key)


def monreq(m, task, fp):
    """MONREQ (PINBALL p.438): LODSAMPT; kill bit set -> KILLMON (the monitor ends); else WAITLIST itself
    in MONDEL (1 s) and NOVAC CHRPRIO MONDO."""
    pin = fp.pinball
    yield m.w("tasks", "MONREQ")
    if pin.kill:
        pin.killmon()
        return
    yield from m.waitlist(MONDEL_CS, "MONREQ")
    yield from m.novac(0o30, "MONDO")


def split_keys(keys: str) -> list[str]:
    """A keyed sequence as DSKY keys: "V16N68E" -> V, 1, 6, N, 6, 8, E; "KEYREL" -> KEY REL."""
    return ["KEYREL"] if keys == "KEYREL" else list(keys)


def press_keys(m, fp, keys: str, interval_s: float) -> None:
    """The crew presses ``keys`` from now on, one key every ``interval_s`` (each a KEYRUPT1)."""
    step = seconds_to_ticks(interval_s)
    for i, k in enumerate(split_keys(keys)):
        m.at(m.env.now + i * step, _press, m, fp, k)


def _press(m, fp, key: str) -> None:
    fp.pinball.keys.append(key)
    m.request("KEY1")


def register(m, fp) -> None:
    m.vectors["KEY2"] = lambda m: markrupt(m, fp)
    m.vectors["KEY1"] = lambda m: keyrupt(m, fp)
    m.entries["MONREQ"] = lambda m, task: monreq(m, task, fp)
