"""The jet list for T6RUPT: JTLST insertion (Q,R-AXES p.1448) and the T6JOB shift (T6-RUPT_PROGRAMS p.1396).

Times are TIME6 counts (0.625 ms).  ``jtlst(t6, counts, index)`` inserts "turn axis ``index`` off in
``counts`` from now" given the list as it stands now (``t6.time6`` = counts left until the next T6RUPT, or
POSMAX); it returns True when TIME6 was reloaded (TURNON: the caller re-times its T6RUPT).  ``t6job``
performs one T6RUPT: shift the list up, re-arm TIME6 for the next slot (or POSMAX), and return the axis
index whose channel write is due (0: channel 6 := NEXTP, 4: U bits of channel 5 := NEXTU, 13: V bits).
The list has exactly three slots; the 150-ms limit and the skip logic keep a fourth event from arriving.
"""
from __future__ import annotations

from .constants import C
from .state import POSMAX, T6List

__all__ = ["jtlst", "t6job", "EMPTY_SLOT", "P_INDEX", "U_INDEX", "V_INDEX", "pending_events"]

EMPTY_SLOT = C.EMPTY_SLOT_COUNTS
"""T6JOB: a slot is empty when T6NEXT + PRIO37 (oct 37000 = 15872) overflows, i.e. T6NEXT >= 512 counts."""
P_INDEX, U_INDEX, V_INDEX = 0, 4, 13


def jtlst(t6: T6List, counts: int, index: int) -> bool:
    """JTLST with T6FURTHA = counts, T6FURTHA+1 = index.  Returns True if TIME6 was (re)loaded."""
    if t6.time6 - counts > 0:                       # new first event
        old_first, old_second = t6.index[0], t6.index[1]
        t6.t6furtha = t6.t6next
        t6.index[2] = old_second
        t6.t6next = t6.time6 - counts
        t6.index[1] = old_first
        t6.time6 = counts
        t6.index[0] = index
        return True
    if t6.time6 + t6.t6next - counts > 0:           # becomes the second event
        t6.t6furtha = t6.time6 + t6.t6next - counts
        t6.index[2] = t6.index[1]
        t6.t6next = counts - t6.time6
        t6.index[1] = index
        return False
    t6.t6furtha = counts - t6.time6 - t6.t6next     # last
    t6.index[2] = index
    return False


def t6job(t6: T6List) -> int:
    """One T6RUPT (T6JOB): shift the list up, TIME6 := old T6NEXT (POSMAX if that slot is empty, i.e. >= 512
    counts), normalise an empty T6NEXT to POSMAX; returns the index of the channel write now due."""
    due = t6.index[0]
    old_next, old_furtha = t6.t6next, t6.t6furtha
    t6.index = [t6.index[1], t6.index[2], 0]
    t6.t6furtha = POSMAX
    t6.t6next = old_furtha
    if old_next >= EMPTY_SLOT:
        t6.time6 = POSMAX
    else:
        t6.time6 = old_next
        if t6.t6next >= EMPTY_SLOT:
            t6.t6next = POSMAX
    return due


def pending_events(t6: T6List) -> list:
    """[(counts from now, index), ...] of the events the list holds, in order."""
    out = []
    if t6.time6 == POSMAX:
        return out
    t = t6.time6
    out.append((t, t6.index[0]))
    if t6.t6next < EMPTY_SLOT:
        t += t6.t6next
        out.append((t, t6.index[1]))
        if t6.t6furtha < EMPTY_SLOT:
            t += t6.t6furtha
            out.append((t, t6.index[2]))
    return out
