"""TJETLAW, the phase-plane jet-time law for one axis (TJET_LAW.agc pp.1452-1461; spec 7).

E (rad) and EDOT (rad/s) are first quantised to their listing words (E at pi, EDOT at pi/4, truncated), so
the sign tests (BZMF on EDOT, CCS EDOT in Zone 3) act as on the LGC; the zone arithmetic is then done in
floats with the listing's thresholds and the "<= 0" sense of each BZMF.  TJET is carried as a 4-s word
(truncated) and converted to signed TIME6 counts by the MP with SENSOR, as RETURNTJ does, so FULLTIME is
400 counts (250 ms) and the Zone-3 BIT6 pulse 12 counts (7.5 ms; jet selection then raises it to 22).

Zones (EDOT normalised positive, s = rate sense):
  FIREFCT = FIREDB_s - E - EDOT^2 (1/ANET)/2 <= 0       -> Zones 1-3 (fire against the rate)
  G = E + EDOT^2 (1/ACOAST_s)/2 + COASTDB_s <= 0          -> Zone 5 (fire with the rate)
  otherwise Zone 4 (coast), unless jets already fire against the rate (JETSON).
"""
from __future__ import annotations

from math import pi, trunc
from typing import NamedTuple

from .constants import C
from .state import AxisLaw

__all__ = ["TjetResult", "tjetlaw", "word4_to_counts", "seconds_to_word4", "quantise_e", "quantise_edot"]

_E_LSB = pi / 16384.0
_EDOT_LSB = C.RATE_LSB_RADPS
_NEGMAX_FIREFCT = -pi / 4.0      # FIREFCT := NEGMAX at pi/4 (RUFSETUP)


class TjetResult(NamedTuple):
    tj: int             # signed TIME6 counts (TJP/TJU/TJV)
    numbert: int        # jet-count switch (4 = max jets; U,V also 0/1 for min jets)
    firefct: float      # rad (P uses it for the 4-jet test)
    zone: str           # "ZONE1" ... "ZONE5", "ZONE4_COAST", "ZONE4_JETSON", "RUFLAW1" ...
    segment: str        # cost segment of this TJETLAW call
    negedot: bool       # EDOT <= 0 (the NEGEDOT path, + cost)


def _word(x: float, lsb: float) -> int:
    """x as a listing word (truncated toward zero; a value within 1e-9 LSB of a word is that word)."""
    return trunc(round(x / lsb, 9))


def quantise_e(e: float) -> float:
    """E as its word at pi (truncated toward zero)."""
    return _word(e, _E_LSB) * _E_LSB


def quantise_edot(edot: float) -> float:
    """EDOT as its word at pi/4 rad/s (truncated toward zero)."""
    return _word(edot, _EDOT_LSB) * _EDOT_LSB


def seconds_to_word4(t: float) -> int:
    """A jet time (s) as the TJETLAW word at 4 s (truncated)."""
    return _word(t, C.TJET_SCALE_S / 16384.0)


def word4_to_counts(word: int) -> int:
    """RETURNTJ's MP by SENSOR: 4-s word -> TIME6 counts (high word of the product)."""
    return trunc(word * C.SENSOR_WORD / 16384)


_SENSOR_WORD = C.SENSOR_WORD


def tjetlaw(e: float, edot: float, law: AxisLaw, flat: float, zone3lim: float, tj_now: int,
            sensetyp: int = 0) -> TjetResult:
    """One TJETLAW call.  tj_now is the axis's TJ after RATELOOP (the Zone-4 JETSON test)."""
    e = trunc(round(e / _E_LSB, 9)) * _E_LSB                  # quantise_e, quantise_edot written out
    edot = trunc(round(edot / _EDOT_LSB, 9)) * _EDOT_LSB
    negedot = edot <= 0.0
    s = 1 if negedot else 0
    if negedot:
        e, edot = -e, -edot
    rotsense = -1 if negedot else 1
    numbert = 4
    firefct = 0.0
    accsw = law.accsw

    def finish(tjet_word: int, zone: str, segment: str, rot: int, nbt: int, ff: float) -> TjetResult:
        counts = trunc(tjet_word * _SENSOR_WORD / 16384) * rot          # word4_to_counts
        if counts * accsw > 0:
            nbt = 4
        return TjetResult(counts, nbt, ff, zone, segment, negedot)

    def chkmintj(tjet: float, zone: str, segment: str, rot: int, nbt: int, ff: float) -> TjetResult:
        if tjet - C.TJMIN_S <= 0.0:
            return finish(0, zone + "_MIN", segment, rot, nbt, ff)
        return finish(seconds_to_word4(tjet), zone, segment, rot, nbt, ff)

    # --- rough laws (large error or rate)
    if abs(e) >= C.ROUGH_E_RAD:
        numbert, firefct = 4, _NEGMAX_FIREFCT
        if e < 0:                                         # RUFLAW1: fire to a +6.5 deg/s rate
            change = edot - C.RUFRATE_RADPS
            if change <= 0.0:                             # SMALRATE: fire with the rate
                f, rot, change = 1 - s, rotsense, -change
            else:
                f, rot = s, -rotsense
            zone = "RUFLAW1"
        else:                                             # RUFLAW2: fire to an opposing 6.5 deg/s
            f, rot, change = s, -rotsense, C.RUFRATE_RADPS + edot
            zone = "RUFLAW2"
            if change >= pi / 4.0:
                return finish(C.FULLTIME_WORD, zone + "_FULLTIME", "TJETLAW_RUFLAW", rot, numbert, firefct)
        tjet = change * law.inv_anet[f + 2]
        if tjet >= C.TJET_SCALE_S:
            return finish(C.FULLTIME_WORD, zone + "_FULLTIME", "TJETLAW_RUFLAW", rot, numbert, firefct)
        return chkmintj(tjet, zone, "TJETLAW_RUFLAW", rot, numbert, firefct)
    if abs(edot) >= C.ROUGH_EDOT_RADPS:                   # RUFLAW3: fire FULLTIME above the switch curve
        numbert, firefct = 4, _NEGMAX_FIREFCT
        rot = -rotsense
        d = e - law.firedb[s] + edot * edot * law.inv_anet[s + 2] / 2.0
        if d > 0.0:
            return finish(C.FULLTIME_WORD, "RUFLAW3_FULLTIME", "TJETLAW_RUFLAW3", rot, numbert, firefct)
        return finish(0, "RUFLAW3_COAST", "TJETLAW_RUFLAW3", rot, numbert, firefct)

    # --- jet count (ERRTEST/SENSTEST): max jets unless a translation prefers min jets
    m = 1
    if abs(e) - C.MAXJET_ERROR_RAD - law.firedb[s] <= 0.0 and sensetyp > 0:
        m, numbert = 0, sensetyp - 1
    edotsq = edot * edot
    firefct = law.firedb[s] - e - edotsq * law.inv_anet[s + 2 * m] / 2.0

    def z123comp():
        """Z123COMP: reverse ROTSENSE, time to null the rate; None if > 150 ms (FULLTIME)."""
        tto = edot * law.inv_anet[s + 2 * m]
        return tto

    def zone1(tto: float, h_base: float, ff: float, zone: str, segment_prefix: str) -> TjetResult:
        """ZONE1 entered with h_base in A: FIREFCT + FLAT from ZON1,2,3, FIREFCT from JETSON."""
        rot = -rotsense
        h = (h_base - law.axisdist[s]) * law.accfct[s + 2 * m]
        if (C.TJMAX_S - tto) ** 2 / 2.0 <= h:
            return finish(C.FULLTIME_WORD, zone + "_FULLTIME", segment_prefix + "_FULLTIME", rot, numbert, ff)
        if h <= C.H_SMALL_S2:
            return chkmintj(h / 0.025 + tto, zone, segment_prefix + "_F3", rot, numbert, ff)
        tjet = h / 0.1 + tto + C.FORMULA_BIG_S
        return finish(seconds_to_word4(tjet), zone, segment_prefix + "_BIG", rot, numbert, ff)

    if firefct <= 0.0:                                    # Zones 1, 2, 3
        tto = z123comp()
        rot = -rotsense
        if tto - C.TJMAX_S > 0.0:
            return finish(C.FULLTIME_WORD, "Z123_FULLTIME", "TJETLAW_Z123_FULLTIME", rot, numbert, firefct)
        if firefct + flat <= 0.0:
            return zone1(tto, firefct + flat, firefct, "ZONE1", "TJETLAW_ZONE1")
        if tto - zone3lim <= 0.0:                         # Zone 3: one-jet minimum impulse
            word = C.ZONE3_PULSE_WORD if edot > 0.0 else 0
            return finish(word, "ZONE3", "TJETLAW_ZONE3", rot, numbert, firefct)
        return finish(seconds_to_word4(tto), "ZONE2", "TJETLAW_ZONE2", rot, numbert, firefct)

    g = e + edotsq * law.inv_acoast[s] / 2.0 + law.coastdb[s]
    if g > 0.0:                                           # Zone 4: coast unless the jets fire against the rate
        jets_against = trunc(-tj_now * rotsense * C.SENSOR_WORD / 16384) > 0
        if not jets_against:
            return finish(0, "ZONE4_COAST", "TJETLAW_ZONE4_COAST", rotsense, numbert, firefct)
        if flat > 0.0:                                    # DRIFT/ON
            if firefct - 2.0 * law.firedb[s] <= 0.0:
                tto = z123comp()
                rot = -rotsense
                if tto - C.TJMAX_S > 0.0:
                    return finish(C.FULLTIME_WORD, "ZONE4_JETSON_FULLTIME", "TJETLAW_JETSON_FULLTIME", rot,
                                  numbert, firefct)
                if tto - zone3lim <= 0.0:
                    word = C.ZONE3_PULSE_WORD if edot > 0.0 else 0
                    return finish(word, "ZONE4_JETSON_ZONE3", "TJETLAW_JETSON_ZONE23", rot, numbert, firefct)
                return finish(seconds_to_word4(tto), "ZONE4_JETSON_ZONE2", "TJETLAW_JETSON_ZONE23", rot,
                              numbert, firefct)
            return finish(0, "ZONE4_JETSON_COAST", "TJETLAW_JETSON_COAST", rotsense, numbert, firefct)
        if law.axisdist[s] - firefct > 0.0:               # powered: keep firing toward the target parabola
            tto = z123comp()
            if tto - C.TJMAX_S > 0.0:
                return finish(C.FULLTIME_WORD, "ZONE4_JETSON_FULLTIME", "TJETLAW_JETSON_FULLTIME", -rotsense,
                              numbert, firefct)
            return zone1(tto, firefct, firefct, "ZONE4_JETSON_ZONE1", "TJETLAW_JETSON_ZONE1")
        return finish(0, "ZONE4_JETSON_COAST", "TJETLAW_JETSON_COAST", rotsense, numbert, firefct)

    # Zone 5: fire with the rate (f = 1 - s)
    f = 1 - s
    h = g * law.accfct[f + 2 * m]
    tto = edot * law.inv_anet[f + 2 * m]
    if h - 0.05 * tto - C.ZONE5_F1_S2 <= 0.0:
        return chkmintj(h / (0.025 + tto), "ZONE5", "TJETLAW_ZONE5_F1", rotsense, numbert, firefct)
    if h - 0.15 * tto - C.ZONE5_F2_S2 <= 0.0:
        tjet = (h + C.FORMULA2_S2) / (0.1 + tto)
        return finish(seconds_to_word4(tjet), "ZONE5", "TJETLAW_ZONE5_F2", rotsense, numbert, firefct)
    return finish(C.FULLTIME_WORD, "ZONE5_FULLTIME", "TJETLAW_ZONE5_FULLTIME", rotsense, numbert, firefct)
