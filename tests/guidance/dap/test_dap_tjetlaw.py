"""TJETLAW's phase-plane regions, one hand-computed (E, EDOT) point per zone (TJET_LAW.agc pp.1452-1461).

The test law is round: 1/ANET = 20 s^2/rad (ANET = 0.05 rad/s^2) for every jet set, 1/ACOAST = 1/AMIN,
ACCFCT = -1/(ANET + ANET^2/AMIN), fire and coast deadband DB = 0.3 deg.  E and EDOT are chosen on their
listing words (E at pi: LSB pi/2^14; EDOT at pi/4: LSB (pi/4)/2^14), so the expected values below follow
from the listing's formulas by hand.  Jet times come back as signed TIME6 counts: the 4-s TJET word
trunc(TJET/4 s x 2^14), times SENSOR (6400/2^14), truncated; FULLTIME (BIT11 = 1024) is 400 counts.
"""
from math import pi, trunc

import pytest

from guidance.dap.constants import C
from guidance.dap.state import AxisLaw
from guidance.dap.tjetlaw import tjetlaw

E_LSB = pi / 16384
EDOT_LSB = (pi / 4) / 16384
ANET = 0.05
AMIN = pi / 128
ACCFCT = -1.0 / (ANET + ANET * ANET / AMIN)
DB = 0.3 * pi / 180


def law(axisdist=0.0) -> AxisLaw:
    return AxisLaw(inv_anet=(1 / ANET,) * 4, inv_acoast=(1 / AMIN, 1 / AMIN), accfct=(ACCFCT,) * 4,
                   firedb=(DB, DB), coastdb=(DB, DB), axisdist=(axisdist, axisdist), accsw=0)


def counts(tjet_s: float) -> int:
    """A TJET (s) through the 4-s word and SENSOR, as RETURNTJ does."""
    word = trunc(tjet_s / 4.0 * 16384)
    return trunc(word * 6400 / 16384)


def test_fulltime_is_400_counts_and_zone3_pulse_12():
    assert counts(0.25) == 400 and trunc(1024 * 6400 / 16384) == 400
    assert trunc(32 * 6400 / 16384) == 12          # BIT6 at 4 s = 7.8 ms -> 12 counts (7.5 ms)


def test_zone4_coast():
    e, edot = 0.0, 21 * EDOT_LSB                    # inside the deadband, slow: coast
    r = tjetlaw(e, edot, law(), 0.0, 0.0, 0)
    assert (r.tj, r.zone, r.segment) == (0, "ZONE4_COAST", "TJETLAW_ZONE4_COAST")
    assert r.firefct == pytest.approx(DB - edot * edot / ANET / 2)


def test_zone1_formula3_fires_against_the_rate():
    e, edot = 28 * E_LSB, 21 * EDOT_LSB             # just past the fire curve, moving away
    firefct = DB - e - edot * edot / (2 * ANET)     # -0.000143 rad
    assert firefct < 0
    tto = edot / ANET                              # time to null the rate: 20.1 ms
    h = firefct * ACCFCT                            # FLAT = 0, AXISDIST = 0: 0.000942 s^2
    assert h <= 2 * 8 / 16384 and (0.15 - tto) ** 2 / 2 > h
    r = tjetlaw(e, edot, law(), 0.0, 0.0, 0)
    assert (r.zone, r.segment) == ("ZONE1", "TJETLAW_ZONE1_F3")
    assert r.tj == -counts(h / 0.025 + tto) == -92  # FORMULA3 57.8 ms, negative jets against the rate


def test_zone1_mirror_for_a_negative_rate():
    r = tjetlaw(-28 * E_LSB, -21 * EDOT_LSB, law(), 0.0, 0.0, 0)
    assert (r.tj, r.zone, r.negedot) == (92, "ZONE1", True)


def test_zone1_long_formula():
    e, edot = 31 * E_LSB, 21 * EDOT_LSB
    firefct = DB - e - edot * edot / (2 * ANET)
    tto = edot / ANET
    h = firefct * ACCFCT                            # 0.00473 s^2: above 2 LSB, below 0.5 (0.15 - TTOAXIS)^2
    assert 2 * 8 / 16384 < h < (0.15 - tto) ** 2 / 2
    r = tjetlaw(e, edot, law(), 0.0, 0.0, 0)
    assert r.segment == "TJETLAW_ZONE1_BIG"
    assert r.tj == -counts(h / 0.1 + tto + C.FORMULA_BIG_S) == -167


def test_zone1_fulltime():
    e, edot = 104 * E_LSB, 42 * EDOT_LSB            # 1.14 deg: H = 0.097 s^2 > 0.5 (0.15 - 0.04)^2
    r = tjetlaw(e, edot, law(), 0.0, 0.0, 0)
    assert (r.tj, r.segment) == (-400, "TJETLAW_ZONE1_FULLTIME")


def test_zone1_takes_flat_in_its_distance():
    """ZON1,2,3 enters ZONE1 with FIREFCT + FLAT in A (the listing), so H shrinks by FLAT x ACCFCT."""
    e, edot = 52 * E_LSB, 21 * EDOT_LSB
    flat = 0.004
    firefct = DB - e - edot * edot / (2 * ANET)
    assert firefct + flat < 0
    tto = edot / ANET
    h = (firefct + flat) * ACCFCT
    assert 2 * 8 / 16384 < h < (0.15 - tto) ** 2 / 2 < firefct * ACCFCT   # without FLAT: FULLTIME
    r = tjetlaw(e, edot, law(), flat, 0.0, 0)
    assert r.segment == "TJETLAW_ZONE1_BIG"
    assert r.tj == -counts(h / 0.1 + tto + C.FORMULA_BIG_S)


def test_zone2_fires_to_null_the_rate():
    flat = 0.8 * pi / 180                           # GTS allowed: FLAT = 0.8 deg, ZONE3LIM = 0
    e, edot = 28 * E_LSB, 21 * EDOT_LSB
    r = tjetlaw(e, edot, law(), flat, 0.0, 0)
    assert r.zone == "ZONE2" and r.tj == -counts(edot / ANET) == -32


def test_zone3_minimum_impulse():
    flat = 0.8 * pi / 180                           # drifting: ZONE3LIM = 17.5 ms
    e, edot = 28 * E_LSB, 10 * EDOT_LSB             # TTOAXIS 9.6 ms < 17.5 ms
    r = tjetlaw(e, edot, law(), flat, 0.0175, 0)
    assert (r.zone, r.tj) == ("ZONE3", -12)         # BIT6 at 4 s: 7.8 ms, 12 counts (raised to 22 later)


def test_zone5_formula2_fires_with_the_rate():
    e, edot = -29 * E_LSB, 21 * EDOT_LSB            # short of the deadband, drifting back too slowly
    g = e + edot * edot / (2 * AMIN) + DB           # coast function < 0
    h = g * ACCFCT
    tto = edot / ANET
    assert g < 0 and h - 0.05 * tto - 2 * 8 / 16384 > 0 and h - 0.15 * tto - C.ZONE5_F2_S2 <= 0
    r = tjetlaw(e, edot, law(), 0.0, 0.0, 0)
    assert r.segment == "TJETLAW_ZONE5_F2"
    assert r.tj == counts((h + 0.00375) / (0.1 + tto)) == 76


def test_zone5_formula1_below_tjmin_is_zero():
    e, edot = -28 * E_LSB, 21 * EDOT_LSB
    g = e + edot * edot / (2 * AMIN) + DB
    h = g * ACCFCT
    tto = edot / ANET
    assert h / (0.025 + tto) < 0.020               # 16.4 ms < TJMIN
    r = tjetlaw(e, edot, law(), 0.0, 0.0, 0)
    assert (r.tj, r.zone, r.segment) == (0, "ZONE5_MIN", "TJETLAW_ZONE5_F1")


def test_zone5_fulltime():
    r = tjetlaw(-104 * E_LSB, 21 * EDOT_LSB, law(), 0.0, 0.0, 0)
    assert (r.tj, r.segment) == (400, "TJETLAW_ZONE5_FULLTIME")


def test_zone4_jets_on_keep_firing_toward_the_target_parabola():
    e, edot = 21 * E_LSB, 21 * EDOT_LSB
    axisdist = 0.002
    firefct = DB - e - edot * edot / (2 * ANET)     # > 0: Zone 4
    assert 0 < firefct < axisdist
    tto = edot / ANET
    h = (firefct - axisdist) * ACCFCT               # JETSON enters ZONE1 with FIREFCT (no FLAT)
    assert tjetlaw(e, edot, law(axisdist), 0.0, 0.0, 0).tj == 0          # jets off: coast
    r = tjetlaw(e, edot, law(axisdist), 0.0, 0.0, -100)                  # jets on against the rate
    assert r.zone == "ZONE4_JETSON_ZONE1"
    assert r.tj == -counts(h / 0.1 + tto + C.FORMULA_BIG_S) == -176


def test_rough_laws():
    e, edot = 1303 * E_LSB, 21 * EDOT_LSB           # 14.3 deg > pi/16: RUFLAW2, fire to -6.5 deg/s
    change = C.RUFRATE_RADPS + edot
    r = tjetlaw(e, edot, law(), 0.0, 0.0, 0)
    assert r.zone == "RUFLAW2" and r.tj == -counts(change / ANET) == -3661   # up to 4 s, not FULLTIME
    assert r.firefct == -pi / 4                     # NEGMAX: 4 P jets
    r = tjetlaw(52 * E_LSB, 2503 * EDOT_LSB, law(), 0.0, 0.0, 0)              # 6.9 deg/s > pi/32
    assert (r.zone, r.tj) == ("RUFLAW3_FULLTIME", -400)
