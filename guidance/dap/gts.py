"""Trim-gimbal control (TRIM_GIMBAL_CONTROL_SYSTEM.agc pp.1464-1476; P-AXIS_RCS_AUTOPILOT PRETIMCK p.1420).

- ``gts_law``: the GTS pass for R then Q.  DEL = sgn(w + a|a|/(2K)),
  NEGUSUM = K e + a (DEL w + a^2/(3K)) + DEL sqrt(K) (DEL w + a^2/(2K))^(3/2) (the root of a negative
  argument is 0, GTSQRT), NEGU = sgn(NEGUSUM) (0 when K = 0); a new or stopped drive sets CALLGMBL (ACDT+C12
  at the next pass's PAXFILT), a reversal also zeroes xACCDOT and clears that axis's channel-12 bits at once.
  GTS sets COTROLER = -1 (next pass RCS), SKIPU = SKIPV = 4, INGTS = 2, both timers 2.
- ``acdt_c12``: ACDT+C12, channel 12 bits 9-12 from NEGUQ/NEGUR: NEGU = +1 -> bit 10 (Q) / bit 12 (R) and
  xACCDOT = -ACCDOT; NEGU = -1 -> bit 9 / bit 11 and xACCDOT = +ACCDOT.
- ``timegmbl``: the damped nulling drive, drive time 0.4 |AOS| / ACCDOT, timer 10 t passes (truncated; the
  DV gives |.4 AOS| x 10/1024 / ACCDOT with .4 AOS at pi/8 and ACCDOT at pi/2^7), ALLOWGTS := 1, or 0 with
  timer 25 when the time exceeds 2 s or -1.6 AOS overflows at pi/2.
- ``pretimck``: the per-pass timer count-down (> 0 decrement, +0 turn the drive off, < 0 inactive).

Angles in rad, rates rad/s, AOS rad/s^2, ACCDOT and K rad/s^3 (floats); timers in passes (ints, -1 for
NEGMAX inactive).  Axis order (Q, R).
"""
from __future__ import annotations

from math import pi, sqrt

from .constants import C
from .state import DapState

__all__ = ["gts_law", "acdt_c12", "timegmbl", "pretimck", "switching_function", "drive_of_channel12",
           "Q_BITS", "R_BITS", "GIMBAL_BITS", "NEGMAX_TIMER"]

Q_BITS = C.Q_GIMBAL_BITS      # channel 12 bit 9 (-pitch bell), bit 10 (+pitch bell)
R_BITS = C.R_GIMBAL_BITS      # bit 11 (-roll), bit 12 (+roll)
GIMBAL_BITS = C.GIMBAL_BITS   # BGIM: bits 9-12
NEGMAX_TIMER = -1             # QGIMTIMR/RGIMTIMR = NEGMAX: inactive
_AXIS_BITS = (Q_BITS, R_BITS)
_AOS_LIMIT = pi / 4.0         # GOQTRIMG: AOS rescaled to pi/4, limited to POSMAX
_QUOT_LIMIT = C.QUOT_LIMIT_RADPS   # HUGEQUOT: a^2/(2K) limited to POSMAX at 16 pi


def drive_of_channel12(word: int) -> tuple:
    """(Q, R) drive of a channel-12 word: +1 bit 10/12, -1 bit 9/11, 0 none."""
    out = []
    for minus, plus in _AXIS_BITS:
        out.append((1 if word & plus else 0) - (1 if word & minus else 0))
    return tuple(out)


def acdt_c12(state: DapState) -> None:
    """ACDT+C12: xACCDOT := -NEGU x ACCDOT; channel 12 bits 9-12 := the NEGU drives; CALLGMBL := 0."""
    bits = 0
    for axis in range(2):
        negu = state.negu[axis]
        state.accdot_signed[axis] = -negu * state.block.accdot[axis]
        minus, plus = _AXIS_BITS[axis]
        if negu > 0:
            bits |= plus
        elif negu < 0:
            bits |= minus
    state.channel12 = (state.channel12 & ~GIMBAL_BITS) | bits
    state.callgmbl = False


def switching_function(theta: float, omega: float, alpha: float, k: float) -> tuple:
    """The GTS switching function for one axis: (NEGU, NEGUSUM, DEL).  K = 0 gives NEGU = 0 (no authority)."""
    if k <= 0.0:
        return 0, 0.0, 0
    alpha = max(-_AOS_LIMIT, min(_AOS_LIMIT, alpha))
    # HUGEQUOT: the listing tests K - a^2/2 <= 0 in its words (K at pi/2^8, a^2/2 at pi^2/16), i.e. the
    # quotient a^2/(2K) reaching POSMAX at 16 pi, and then uses POSMAX.
    a2 = min(alpha * alpha / (2.0 * k), _QUOT_LIMIT)
    function = omega + (a2 if alpha > 0.0 else -a2)
    dl = 1 if function > 0.0 else (-1 if function < 0.0 else 0)
    x = (dl * omega if dl else 0.0) + a2               # DEL w + a^2/(2K)  (DEFUNCT: DEL = 0 drops w)
    s = k * theta + alpha * (x - a2 / 3.0)             # + a (DEL w + a^2/(3K))
    if dl != 0:
        arg = k * x
        root = sqrt(arg) if arg > 0.0 else 0.0         # GTSQRT: zero or negative arguments give 0
        s += dl * root * x                             # DEL sqrt(K) x^(3/2), sign carried by x and DEL
    negu = 1 if s > 0.0 else (-1 if s < 0.0 else 0)
    return negu, s, dl


def gts_law(state: DapState) -> list:
    """One GTS pass (R then Q).  Returns its segments (GTS, plus GTS_DRIVE_CHANGE / GTS_REVERSAL per axis)."""
    state.cotroler = -1
    state.skip = [4, 4]
    state.ingts = C.INGTS_GTS
    state.gimbal_timer = [C.GIMBAL_TIMER_GTS, C.GIMBAL_TIMER_GTS]
    segments = ["GTS"]
    edot_qr = (state.edot[1], state.edot[2])
    for axis in (1, 0):                                # R first (GTSGO+DN), then Q
        negu, _, _ = switching_function(state.errors[1 + axis], edot_qr[axis], state.aos[axis],
                                        state.block.k[axis])
        old = state.negu[axis]
        state.negu[axis] = negu
        product = old * negu
        if product > 0:
            continue                                   # LOUPE: the same drive continues
        if product < 0:                                # REVERSAL: zero-drive pause at once
            state.accdot_signed[axis] = 0.0
            state.channel12 &= ~(_AXIS_BITS[axis][0] | _AXIS_BITS[axis][1])
            segments.append("GTS_REVERSAL")
        else:
            segments.append("GTS_DRIVE_CHANGE")        # ZEROLOUP: either drive zero
        state.callgmbl = True
    return segments


def timegmbl(state: DapState) -> None:
    """TIMEGMBL (under INHINT): ALLOWGTS := 1; for R then Q set the damped nulling drive and its timer;
    then ACDT+C12 writes channel 12 and xACCDOT at once."""
    state.allowgts = 1
    for axis in (1, 0):
        accdot = state.block.accdot[axis]
        aos = state.aos[axis]
        if accdot <= 0.0 or aos == 0.0:                # TGOFFNOW (timer unchanged)
            state.negu[axis] = 0
            continue
        sign = 1 if aos > 0.0 else -1
        state.negu[axis] = sign
        if abs(1.6 * aos) >= pi / 2.0:                 # -1.6 AOS overflows at pi/2: NOTALLOW
            state.gimbal_timer[axis] = C.NOTALLOW_TIMER
            state.allowgts = 0
            continue
        t = C.TIMEGMBL_FRACTION * abs(aos) / accdot    # drive time, s
        if 2.0 * accdot - C.TIMEGMBL_FRACTION * abs(aos) <= 0.0:   # more than 2 s: NOTALLOW
            state.gimbal_timer[axis] = C.NOTALLOW_TIMER
            state.allowgts = 0
            continue
        timer = int(t * 10.0)                          # passes (DV quotient, truncated)
        if timer == 0:
            state.negu[axis] = 0                       # TGOFFNOW
            continue
        state.gimbal_timer[axis] = timer
    acdt_c12(state)


def pretimck(state: DapState) -> list:
    """PRETIMCK: count the Q then R gimbal timers down; a timer at +0 turns its drive off (TURNOFFQ/R)."""
    segments = []
    for axis in range(2):
        t = state.gimbal_timer[axis]
        if t > 0:
            state.gimbal_timer[axis] = t - 1
            segments.append("GIMBAL_TIMER_DOWN")
        elif t == 0:
            state.negu[axis] = 0
            state.accdot_signed[axis] = 0.0
            state.channel12 &= ~(_AXIS_BITS[axis][0] | _AXIS_BITS[axis][1])
            state.gimbal_timer[axis] = NEGMAX_TIMER
            segments.append("GIMBAL_TURNOFF")
    return segments
