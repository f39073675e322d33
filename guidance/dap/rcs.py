"""RCS jet selection and timing for the P axis and the U,V axes (P-AXIS_RCS_AUTOPILOT PURGENCY/PJETSLEC/
SELECTP/JETSOFF/ALTSYST pp.1428-1432; Q,R-AXES_RCS_AUTOPILOT DOROTAT/DOSKIP/SELCTSUB/FEEDBACK/NOROTAT
pp.1445-1450; T6-RUPT_PROGRAMS WRITEP/WRITEU/WRITEV p.1397).

Every function takes the DapState, writes the channel words the listing writes (channel 6 whole for P;
the U bits 00314 or the V bits 00063 of channel 5 for U and V), queues the turn-off event on the JTLST list
for firings of at most 150 ms, and returns the cost segments of the path it took plus any alarm.

Limits, as coded (TIME6 counts of 0.625 ms):
- P: |TJP| >= 240 counts (150 ms) is a long firing (no T6 event; PJETSLEC's 240 - ABSTJ <= 0); below 22
  counts (13.75 ms) it is raised to 22 (MINTIMES); 4 jets only when FIREFCT < -4 deg and |TJP| >= 258
  counts (|TJP| - 1 - 256 > 0).
- U, V: |TJ| > 240 is long (DOROTAT's ABSTJ - 240 <= 0 goes to DOSKIP, so exactly 240 is short: the
  listing's P and U,V limits differ by one count); below 22 it is raised to 22 and then a single jet,
  chosen by bit 1 of LOSCALAR when SENSETYP = 0 (NUMBERT 0 = -X member, 1 = +X member), fires.
"""
from __future__ import annotations

from .constants import C
from .jets import ALLJETS, JETSALL, TYPEP, TYPEPOLY, U_BITS, V_BITS
from .state import DapState
from .t6 import P_INDEX, U_INDEX, V_INDEX, jtlst

__all__ = ["write_p", "write_u", "write_v", "write_axis", "pjetslec", "jetsoff", "p_jet_count",
           "dorotat", "selctsub", "selectp", "P_LONG_COUNTS", "UV_SHORT_MAX_COUNTS", "MIN_COUNTS",
           "P4JET_MIN_COUNTS", "ALARM_NO_P_POLICY", "ALARM_NO_UV_POLICY"]

P_LONG_COUNTS = C.SHORT_LIMIT_COUNTS         # P-AXIS +150MST6: ABSTJ >= 240 is a long P firing
UV_SHORT_MAX_COUNTS = C.SHORT_LIMIT_COUNTS   # Q,R -150MS: ABSTJ <= 240 is a short U/V firing (DOSKIP)
MIN_COUNTS = C.MIN_COUNTS                    # +TJMINT6 (14MS) / MINTIMES: 22 counts
P4JET_MIN_COUNTS = C.P4JET_ABS_COUNTS        # 4 P jets when |TJP| >= 258
ALARM_NO_P_POLICY = C.ALARM_NO_P_POLICY      # 02003: SELECTP, every P policy has a failed jet
ALARM_NO_UV_POLICY = C.ALARM_NO_UV_POLICY    # 02004: SELCTSUB, no unfailed jet in the U/V rotation pair


def write_p(state: DapState, word: int) -> None:
    """WRITEP: channel 6 := word (all 8 bits)."""
    state.channel6 = word & 0o377


def write_u(state: DapState, word: int) -> None:
    """WRITEU: keep channel 5's V bits, put word (U bits 00314) in."""
    state.channel5 = (state.channel5 & ~U_BITS & 0o377) | (word & 0o377)


def write_v(state: DapState, word: int) -> None:
    """WRITEV: keep channel 5's U bits (00314), put word in."""
    state.channel5 = (state.channel5 & U_BITS) | (word & 0o377)


def write_axis(state: DapState, index: int, word: int | None = None) -> None:
    """INDEX L; TC WRITEP (-1): index 0 P, 4 U, 13 V; word None writes NEXTP/NEXTU/NEXTV (the '-1' entry)."""
    if index == P_INDEX:
        write_p(state, state.nextp if word is None else word)
    elif index == U_INDEX:
        write_u(state, state.nextu if word is None else word)
    elif index == V_INDEX:
        write_v(state, state.nextv if word is None else word)
    else:
        raise ValueError(f"jet list index {index} is not 0, 4 or 13")


def selectp(state: DapState, numbert: int, rotindex: int):
    """SELECTP: POLYTEMP = TYPEP[NUMBERT] & JETSALL[ROTINDEX]; on a failed jet (CH6MASK) try NUMBERT - 1
    down to 0.  Returns (POLYTEMP, NUMBERT) or None when every policy fails."""
    while True:
        poly = TYPEP[numbert] & JETSALL[rotindex]
        if poly & state.ch6mask == 0:
            return poly, numbert
        if numbert == 0:
            return None
        numbert -= 1


def jetsoff(state: DapState) -> list:
    """JETSOFF: channel 6 := NEXTP, TJP := 0."""
    write_p(state, state.nextp)
    state.tj[0] = 0
    return ["P_JETSOFF"]


def p_jet_count(state: DapState, tjp: int, firefct: float, four_deg: float) -> int | None:
    """HEADTJET's jet count after TJETLAW: NUMBERT 4/5 (2 jets, couple by AORBSYST), 6 (4 jets), None = JETSOFF."""
    if -firefct - four_deg <= 0.0:            # CS FIREFCT; AD -FOURDEG; BZMF: FIREFCT >= -4 deg
        return 5 if state.aorbsyst else 4
    if tjp == 0:
        return None
    if abs(tjp) < P4JET_MIN_COUNTS:
        return 5 if state.aorbsyst else 4
    return 6


def pjetslec(state: DapState, numbert: int):
    """PJETSLEC with TJP set: select, WRITEP, and for a short firing JTLST + P skip + ALTSYST.

    Returns (segments, alarms, turned_on) where turned_on says JTLST (re)loaded TIME6."""
    tjp = state.tj[0]
    if tjp == 0:
        return jetsoff(state), (), False
    rotindex = 1 if tjp > 0 else 0
    abstj = abs(tjp)
    chosen = selectp(state, numbert, rotindex)
    if chosen is None:
        return ["P_SELECT_FAIL"] + jetsoff(state), (ALARM_NO_P_POLICY,), False
    poly, numbert = chosen
    state.no_jets[0] = 4 if numbert == 6 else 2
    write_p(state, poly)
    if abstj >= P_LONG_COUNTS:
        return ["P_LONG_FIRING"], (), False
    segments = ["P_SHORT_FIRING"]
    if abstj < MIN_COUNTS:
        abstj = MIN_COUNTS
        state.tj[0] = MIN_COUNTS if rotindex else -MIN_COUNTS
        segments.append("P_MIN_IMPULSE")
    turned_on = jtlst(state.t6, abstj, P_INDEX)
    state.paxis_run = False               # RCSFLAGS bit 12 := 0: skip the P law next pass
    state.aorbsyst = not state.aorbsyst   # ALTSYST
    return segments, (), turned_on


def selctsub(state: DapState, rotindex: int, numbert: int):
    """SELCTSUB: POLYTEMP = ALLJETS[ROTINDEX] & TYPEPOLY[NUMBERT]; on a failed jet (CH5MASK) try NUMBERT
    3, 2, 1, 0.  Returns (POLYTEMP, NUMBERT) or None (no unfailed jet)."""
    poly = ALLJETS[rotindex] & TYPEPOLY[numbert]
    if poly & state.ch5mask == 0:
        return poly, numbert
    for n in (3, 2, 1, 0):
        poly = ALLJETS[rotindex] & TYPEPOLY[n]
        if poly & state.ch5mask == 0:
            return poly, n
    return None


def dorotat(state: DapState, axis: int, numbert: int, loscalar: int):
    """DOROTAT for U (axis 1) or V (axis 2) with TJU/TJV set by TJETLAW.

    Returns (segments, alarms, turned_on)."""
    index = U_INDEX if axis == 1 else V_INDEX
    tj = state.tj[axis]
    if tj == 0:
        write_axis(state, index)           # NOROTAT: NEXTU/NEXTV (0 without translation)
        return ["UV_NOROTAT"], (), False
    axisctr = axis - 1                     # 0 U, 1 V
    rotindex = axisctr + (2 if tj > 0 else 0)
    abstj = abs(tj)
    alarms = ()
    if abstj > UV_SHORT_MAX_COUNTS:        # long firing: SELCTSUB, write, no T6 event
        chosen = selctsub(state, rotindex, numbert)
        if chosen is None:
            state.tj[axis] = 0
            write_axis(state, index)
            return ["UV_LONG_FIRING", "UV_SELECT_FAIL"], (ALARM_NO_UV_POLICY,), False
        poly, numbert = chosen
        write_axis(state, index, poly)
        state.no_jets[axis] = 2 if numbert > 3 else 1
        return ["UV_LONG_FIRING"], alarms, False
    segments = ["UV_SHORT_FIRING"]
    if abstj < MIN_COUNTS:                 # DOSKIP: raise to 14 ms, one jet chosen by LOSCALAR bit 1
        abstj = MIN_COUNTS
        state.tj[axis] = MIN_COUNTS if tj > 0 else -MIN_COUNTS
        if state.sensetyp > 0:
            numbert = state.sensetyp - 1
        else:
            numbert = loscalar & 1
        segments.append("UV_MIN_IMPULSE")
    chosen = selctsub(state, rotindex, numbert)
    if chosen is None:
        state.tj[axis] = 0
        write_axis(state, index)
        return segments + ["UV_SELECT_FAIL"], (ALARM_NO_UV_POLICY,), False
    poly, numbert = chosen
    write_axis(state, index, poly)
    turned_on = jtlst(state.t6, abstj, index)
    state.skip[axisctr] = 0                # SKIPU/SKIPV := 0: skip this axis next pass
    state.no_jets[axis] = 2 if numbert > 3 else 1
    return segments, alarms, turned_on
