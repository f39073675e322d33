"""The 16 RCS jets as the LM131R1 DAP numbers them: channel 5/6 bits, rotation policies (spec 8.1).

Sources (LM131R1): Q,R-AXES_RCS_AUTOPILOT ALLJETS and TYPEPOLY (p.1450), P-AXIS_RCS_AUTOPILOT JETSALL and
TYPEP (p.1432), T6-RUPT_PROGRAMS WRITEU/WRITEV mask 00314 (p.1397).  Jet numbers are the ones of the
listing comments and of spec 8.1/14.1, so the rigid-body plant (guidance/plant) uses the same numbers.
Bit n of a channel word is ``1 << (n - 1)``.  The tables are read from data/dap.toml [jet_tables].
"""
from __future__ import annotations

from .constants import C

__all__ = ["CHANNEL5_JETS", "CHANNEL6_JETS", "ALLJETS", "TYPEPOLY", "JETSALL", "TYPEP", "U_BITS", "V_BITS",
           "jets_of", "channel_words_of", "JET_AXIS", "ROTATION"]

CHANNEL5_JETS = C.CHANNEL5_JETS     # channel 5 bit 1..8 -> jet number (the Q,R/U,V jets, X-firing)
CHANNEL6_JETS = C.CHANNEL6_JETS     # channel 6 bit 1..8 -> jet number (the P jets, Y/Z-firing)
ALLJETS = C.ALLJETS                 # by ROTINDEX 0..3 = -U, -V, +U, +V (channel 5 words)
TYPEPOLY = C.TYPEPOLY               # by NUMBERT 0..4 = -X, +X, A, B, ALL
JETSALL = C.JETSALL                 # by ROTINDEX 0 = -P, 1 = +P (channel 6 words)
TYPEP = C.TYPEP                     # by NUMBERT 0..6 (4: jets 3,4,11,12 couples; 5: 7,8,15,16; 6: all)
U_BITS = C.U_BITS                   # channel 5 bits owned by the U axis (WRITEU keeps the others)
V_BITS = 0o377 & ~U_BITS

# Which rotation each jet drives, by the policy tables: "+U" = jets 5, 14 etc.
ROTATION = {5: "+U", 14: "+U", 6: "-U", 13: "-U", 1: "+V", 10: "+V", 2: "-V", 9: "-V",
            4: "+P", 7: "+P", 12: "+P", 15: "+P", 3: "-P", 8: "-P", 11: "-P", 16: "-P"}
JET_AXIS = {j: r[1] for j, r in ROTATION.items()}


def jets_of(channel5: int, channel6: int) -> tuple:
    """Sorted jet numbers commanded on by a channel 5 and a channel 6 word."""
    on = [CHANNEL5_JETS[b] for b in range(8) if channel5 >> b & 1]
    on += [CHANNEL6_JETS[b] for b in range(8) if channel6 >> b & 1]
    return tuple(sorted(on))


def channel_words_of(jets) -> tuple:
    """(channel 5, channel 6) words that turn on the given jet numbers."""
    c5 = c6 = 0
    for j in jets:
        if j in CHANNEL5_JETS:
            c5 |= 1 << CHANNEL5_JETS.index(j)
        else:
            c6 |= 1 << CHANNEL6_JETS.index(j)
    return c5, c6
