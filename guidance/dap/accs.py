"""1/ACCS and 1/ACCONT: the 2-second DAP interface (AOSTASK_AND_AOSJOB.agc pp.1477-1498), LM alone, descent.

LM131R1 has no AOSTASK and no AOSJOB (the file of that name holds only 1/ACCS, DVOVSUB and 1/ACCONT): the
offset acceleration is estimated in every DAP pass (estimator.py) and this work runs inside SERVICER every
2 s (SERVOUT's BANKCALL), or as the 1/ACCJOB / 1/ACCSET jobs (PRIO 27).

1/ACCS, in the listing's order:
1. LEMMASS := MASS, clamped in descent to [HIASCENT + LODESCNT, HIDESCNT] (MASSFIX also rewrites MASS).
2. One-jet accelerations 1JACC (P), 1JACCQ, 1JACCR = A/(M + C) + B (descent fits), then COEFFQ/COEFFR
   (epsilon = 1 - 1JACCR/1JACCQ when 1JACCQ > 1JACCR, limited to .42265) and 1JACCU; L,PVT-CG (ft).
3. LRESC: T = ABDELV MASS / GFACTM (lbf, ABDELV = thrust acceleration in cm/s^2), ACCDOTR/Q =
   T L 1JACCR/Q / TORKJET1 (rad/s^3), KRDAP/KQ = .3 ACCDOT; Q(R)ACCDOT from the drive bits now in channel 12.
4. USEQRJTS set or the DAP not running -> DOWNGTS (ALLOWGTS = INGTS = 0); else if INGTS <= 0 -> TIMEGMBL.
5. 1/ACCONT: FLAT/ZONE3LIM, the P words, the U and V words (aided/opposed net accelerations, coast
   accelerations, ACCFCT, deadbands, AXISDIST, ACCSW, jet-failure substitutions); then ACCSOKAY.

Units: SI floats; DB and the deadbands in rad (the listing's pi/4 words), 1/ANET in s^2/rad.
"""
from __future__ import annotations

from math import pi
from typing import NamedTuple

from .constants import C
from .gts import drive_of_channel12, timegmbl
from .state import AccsBlock, AxisLaw, DapState

__all__ = ["AccsResult", "one_over_accs", "one_over_accont", "jet_accelerations", "coupling", "lrescale"]

_AMIN = C.AMIN_RADPS2
_U_MINUS, _V_MINUS, _U_PLUS, _V_PLUS = 0o110, 0o022, 0o204, 0o041   # -UMASK, -VMASK, +UMASK, +VMASK


class AccsResult(NamedTuple):
    """What one 1/ACCS run did: its cost segments, the mass it used (clamped), and the gimbal words."""
    segments: tuple
    lemmass_kg: float
    mass_clamped: bool
    channel12: int
    gimbal_drive: tuple      # (Q, R) -1/0/+1 after the run (TIMEGMBL may have set a nulling drive)
    gimbal_timer: tuple      # (QGIMTIMR, RGIMTIMR) in passes, -1 inactive
    timegmbl: bool           # TIMEGMBL ran


def _fit(coefs, mass: float) -> float:
    a, b, c = coefs
    return a / (mass + c) + b


def jet_accelerations(mass_kg: float) -> tuple:
    """(1JACC, 1JACCQ, 1JACCR) one-jet accelerations (rad/s^2) and L,PVT-CG (ft) by the descent fits."""
    return (_fit(C.JACC_P, mass_kg), _fit(C.JACC_Q, mass_kg), _fit(C.JACC_R, mass_kg)), \
        _fit(C.L_PVT_CG_FT, mass_kg)


def coupling(jacc_q: float, jacc_r: float) -> tuple:
    """COMMEQS/JACCUV: (COEFFQ, COEFFR, 1JACCU)."""
    if jacc_q - jacc_r > 0.0:                         # CS 1JACCR; AD 1JACCQ; BZMF BIGIQ not taken
        eps = min(1.0 - jacc_r / jacc_q, C.EPSMAX)    # (1JACCQ - 1JACCR)/1JACCQ, limited to .42265
        coeffr = C.COEFF_BASE * (1.0 + eps / 2.0)
        coeffq = -coeffr * (1.0 - eps)
    else:
        eps = min(1.0 - jacc_q / jacc_r, C.EPSMAX) if jacc_r > 0.0 else 0.0   # BIGIQ
        coeffq = -C.COEFF_BASE * (1.0 + eps / 2.0)
        coeffr = -coeffq * (1.0 - eps)
    jaccu = -coeffq * jacc_q + coeffr * jacc_r
    return coeffq, coeffr, jaccu


def lrescale(thrust_accel_cmps2: float, mass_kg: float, l_ft: float, jacc_q: float, jacc_r: float) -> tuple:
    """LRESC: (ACCDOTQ, ACCDOTR) magnitudes, rad/s^3: T = ABDELV MASS / GFACTM lbf, ACCDOT = T L 1JACC / TORKJET1."""
    thrust_lbf = thrust_accel_cmps2 * mass_kg / C.GFACTM
    return (thrust_lbf * l_ft * jacc_q / C.TORKJET1_FTLBF_S, thrust_lbf * l_ft * jacc_r / C.TORKJET1_FTLBF_S)


def _net(anet: float, acoast: float) -> tuple:
    """DO1/NET+: (1/ANET, ACCFUN = -1/(ANET + ANET^2/ACOAST))."""
    return 1.0 / anet, -1.0 / (anet + anet * anet / acoast)


def _uv_axis(aos: float, jaccu: float, db: float, flat: float, ch5mask: int, uv: int):
    """BOTHAXES for U (uv 0) or V (uv 1): an AxisLaw and ACCSW."""
    a = abs(aos)
    sig = 1 if aos < 0.0 else 0                       # SIGNAOS
    aided, opposed = 1 - sig, sig                     # slot f of the firing AOS helps / opposes
    inv_acoast = [1.0 / _AMIN, 1.0 / _AMIN]
    dbb = {1: db, 2: db, 3: db, 4: db}                # DBB1 FIREDB[0], DBB2 FIREDB[1], DBB4 COASTDB[0], DBB3 COASTDB[1]
    big = a - _AMIN > 0.0
    if big:                                           # BIGAOS
        if flat <= 0.0:
            # DB2(1) = 2 DB by ADS, which leaves 2 DB in A, so "DB4(3)" gets 2 DB (the comment says 1 DB)
            dbb[2 if sig == 0 else 1] = 2.0 * db
            dbb[4 if sig == 0 else 3] = 2.0 * db
            if a - 0.1875 * pi / 2.0 > 0.0:
                fire = -0.5 * db
            else:
                fire = (1.0 - 16.0 * a / pi) * db
            dbb[1 if sig == 0 else 2] = fire
            dbb[3 if sig == 0 else 4] = -0.75 * db
        inv_acoast[1 - sig] = 1.0 / (C.ACOAST_FACTOR * a)   # 1/ACOSTT +1 - SIGNAOS = 1/(9/8 |AOS|)
        inv_acoast[sig] = 1.0 / _AMIN
    else:                                             # NOTMUCH
        if flat <= 0.0 and a - C.AOS_SMALL_RADPS2 > 0.0:   # SOMEAOS
            dbb[3 if sig == 0 else 4] = 0.5 * db
            dbb[4 if sig == 0 else 3] = db
    inv_anet = [0.0] * 4
    accfct = [0.0] * 4
    # aided side: max (2 jets) and min (1 jet), coast AMIN
    inv_anet[aided + 2], accfct[aided + 2] = _net(a + 2.0 * jaccu, _AMIN)
    inv_anet[aided], accfct[aided] = _net(a + jaccu, _AMIN)
    # opposed side: coast = the AOS deceleration (1/ACOSTT[1 - SIGNAOS])
    acoast_opp = 1.0 / inv_acoast[1 - sig]
    accsw = 0
    anet_max = 2.0 * jaccu - a
    if anet_max - _AMIN <= 0.0:
        anet_max = _AMIN                              # NETNEG
    inv_anet[opposed + 2], accfct[opposed + 2] = _net(anet_max, acoast_opp)
    anet_min = jaccu - a
    if anet_min - _AMIN <= 0.0:                       # FIXMIN: one jet too weak
        accsw = 1 if sig else -1
        failed_mask = (_U_PLUS, _V_PLUS)[uv] if accsw > 0 else (_U_MINUS, _V_MINUS)[uv]
        if ch5mask & failed_mask:
            inv_anet[opposed], accfct[opposed] = _net(_AMIN, acoast_opp)
        else:
            inv_anet[opposed], accfct[opposed] = inv_anet[opposed + 2], accfct[opposed + 2]
    else:
        inv_anet[opposed], accfct[opposed] = _net(anet_min, acoast_opp)
    if ch5mask & (_U_PLUS, _V_PLUS)[uv]:              # failed + pair: max slot takes the min value
        inv_anet[3], accfct[3] = inv_anet[1], accfct[1]
    if ch5mask & (_U_MINUS, _V_MINUS)[uv]:
        inv_anet[2], accfct[2] = inv_anet[0], accfct[0]
    if flat > 0.0:                                    # DRFDB
        firedb = (db, db)
        coastdb = (db + flat, db + flat)
        axisdist = (0.0, 0.0)
    else:
        firedb = (dbb[1], dbb[2])
        coastdb = (dbb[4], dbb[3])
        axisdist = (dbb[1] - dbb[3] + flat, dbb[2] - dbb[4] + flat)
    return AxisLaw(tuple(inv_anet), tuple(inv_acoast), tuple(accfct), firedb, coastdb, axisdist, accsw)


def one_over_accont(state: DapState) -> None:
    """1/ACCONT: the TJETLAW parameter block from DB, AOSU/AOSV, DRIFTBIT, ALLOWGTS, 1JACC, 1JACCU, CH5MASK."""
    b = state.block
    db = state.db
    coeffq, coeffr = b.coeffq, b.coeffr
    aosq, aosr = state.aos
    aos_u = -coeffq * aosq + coeffr * aosr            # GETAOSUV: ROT-TOUV(AOSQ, AOSR)
    aos_v = coeffq * aosq + coeffr * aosr
    drifting = state.driftbit
    if drifting or state.allowgts > 0:
        flat = C.FLATVAL_RAD
        zone3lim = C.ZONE3MAX_S if drifting else 0.0
    else:
        flat = 0.0
        zone3lim = b.zone3lim                         # left unwritten by the listing (unused with FLAT = 0)
    if drifting:
        aos_u = aos_v = 0.0
    anet_p = 2.0 * b.jacc[0]
    p = AxisLaw(inv_anet=(0.0, 0.0, 1.0 / anet_p, 1.0 / anet_p), inv_acoast=(1.0 / _AMIN, 1.0 / _AMIN),
                accfct=(0.0, 0.0) + (-1.0 / (anet_p + anet_p * anet_p / _AMIN),) * 2,
                firedb=(db, db), coastdb=(db + flat, db + flat), axisdist=(0.0, 0.0), accsw=0)
    u = _uv_axis(aos_u, b.jaccu, db, flat, state.ch5mask, 0)
    v = _uv_axis(aos_v, b.jaccu, db, flat, state.ch5mask, 1)
    b.p, b.u, b.v = p, u, v
    b.flat, b.zone3lim = flat, zone3lim
    b.aos_uv = (aos_u, aos_v)


def one_over_accs(state: DapState, mass_kg: float, thrust_n: float, useqrjts: bool | None = None) -> AccsResult:
    """1/ACCS (descent, LM alone).  thrust_n is the engine thrust the PIPAs saw over the last 2 s (the
    listing's ABDELV is that thrust acceleration, cm/s^2); useqrjts, when given, is the USEQRJTS bit SERVICER
    sets just before (USEGTS/USEJETS)."""
    segments = ["ONE_OVER_ACCS"]
    if useqrjts is not None:
        state.useqrjts = bool(useqrjts)
    low = C.HIASCENT_KG + C.LODESCNT_KG
    lemmass = min(max(mass_kg, low), C.HIDESCNT_KG)
    clamped = lemmass != mass_kg
    b: AccsBlock = state.block
    b.lemmass_kg = lemmass
    b.jacc, b.l_pvt_cg_ft = jet_accelerations(lemmass)
    b.coeffq, b.coeffr, b.jaccu = coupling(b.jacc[1], b.jacc[2])
    accel_cmps2 = 100.0 * thrust_n / lemmass if lemmass > 0 else 0.0
    b.accdot = lrescale(accel_cmps2, lemmass, b.l_pvt_cg_ft, b.jacc[1], b.jacc[2])
    b.k = (C.DGBF * b.accdot[0], C.DGBF * b.accdot[1])
    drive = drive_of_channel12(state.channel12)       # LOOP3: signed jerk from the drive bits now set
    state.accdot_signed = [-drive[0] * b.accdot[0], -drive[1] * b.accdot[1]]
    ran_timegmbl = False
    if state.useqrjts or state.t5adr != "PAXIS":      # DOWNGTS
        state.allowgts = 0
        state.ingts = 0
        segments.append("ONE_OVER_ACCS_DOWNGTS")
    elif state.ingts <= 0:
        timegmbl(state)
        ran_timegmbl = True
        segments.append("TIMEGMBL")
    else:
        segments.append("ONE_OVER_ACCS_INGTS")               # GTS in control: straight on to 1/ACCONT
    one_over_accont(state)
    state.accsokay = True
    return AccsResult(tuple(segments), lemmass, clamped, state.channel12, drive_of_channel12(state.channel12),
                      tuple(state.gimbal_timer), ran_timegmbl)

