"""SERVICER (READACCS task and the average-G job) as near the Moon in P66.

Sources: LM131R1 SERVICER.agc (virtualagc fe36a2b7): PIPASR p.864-865, SERVICER/GETABVAL/MASSMON p.855,
MUNRVG/MUNGRAV p.875-876 (R12, the radar part, is guidance/lr.py), COPYCYC2/COPYCYCL/COPYCYC p.856, 862, 872.
All functions read and write the shared :class:`~guidance.erasable.Erasable`; no scheduling knowledge.
"""
from __future__ import annotations

from bisect import bisect_left
from math import sqrt, radians

from .vec import add, sub, scale, dot, cross, norm, sm_to_nb


def piparead(e, pipa_counts, time_cs: int, cdus) -> None:
    """PIPASR (SERVICER p.864-865): read the PIPA counters at READACCS.

    ``pipa_counts``: integer pulses (x, y, z) accumulated since the last zeroing (the caller then zeroes
    the plant's counters); ``time_cs``: TIME2/TIME1 in cs; ``cdus``: (OGA, IGA, MGA) rad.
    Writes PIPTIME1, TEM := -counts, DELV := counts, PGUIDE := PIPTIME1 - PIPTIME, CDUTEMP, PIPATMP := DELV.
    """
    cx, cy, cz = int(pipa_counts[0]), int(pipa_counts[1]), int(pipa_counts[2])
    e.PIPTIME1 = int(time_cs)
    e.TEM = (-cx, -cy, -cz)
    e.DELV = (float(cx), float(cy), float(cz))
    e.PGUIDE = e.PIPTIME1 - e.PIPTIME
    e.CDUTEMP = tuple(cdus)
    e.PIPATMP = (cx, cy, cz)


def one_over_accs(pad, mass_kg: float) -> tuple:
    """1/ACCS (AOSTASK_AND_AOSJOB INERCONA/B/C): per-jet angular accelerations 1JACC (P, Q, R) in rad/s^2.

    Estimated by linear interpolation of the guidance_math.md 6.7 table (constants.toml ONEJACC_TABLE).
    """
    t = pad.ONEJACC_TABLE
    ms = t["mass_kg"]
    k = min(max(bisect_left(ms, mass_kg), 1), len(ms) - 1)
    f = (mass_kg - ms[k - 1]) / (ms[k] - ms[k - 1])
    f = min(max(f, 0.0), 1.0)
    return tuple(radians(col[k - 1] + f * (col[k] - col[k - 1])) for col in (t["p_degs2"], t["q_degs2"], t["r_degs2"]))


def mungrav(pad, r) -> tuple:
    """MUNGRAV (SERVICER p.876): GDT1/2 = -MU r/|r|^3 * 1 s (half of a fixed 2-s period, -MUDTMUN), m/s."""
    rr = dot(r, r)
    k = -pad.MUM / (rr * sqrt(rr))
    return scale(k, r)


def average_g(e, pad) -> None:
    """SERVICER job navigation, GETABVAL..MUNRVG..MUNRETRN (SERVICER p.855-876), enough for P66.

    Reads DELV, PGUIDE, CDUTEMP, R, V, GDT/2, MASS, LAND, WM, PBIAS (pad).  Writes DELV (1/PIPA bias
    compensation), ABDELV, MASS1 (MASSMON), XNBPIP/YNBPIP/ZNBPIP (FLESHPOT on CDUTEMP), R1S, V1S, GDT1/2,
    UNIT/R/, ABVEL, HDOTDISP, DELVS, HCALC.
    """
    pg = e.PGUIDE * 0.01
    # 1/PIPA: remove the modelled PIPA bias over the period (scale-factor errors not modelled).
    kp = pad.KPIP
    b = (pad.PBIASX * pg / kp, pad.PBIASY * pg / kp, pad.PBIASZ * pg / kp)
    dv_c = (e.DELV[0] - b[0], e.DELV[1] - b[1], e.DELV[2] - b[2])
    e.DELV = dv_c
    e.ABDELV = norm(dv_c)
    # MASSMON (SERVICER p.855): MASS1 = MASS (1 - |DV|/VEX), bypassed on the surface.
    e.MASS1 = e.MASS
    if not e.SURFFLAG:
        e.MASS1 = e.MASS - e.MASS * (e.ABDELV * kp) / pad.DPSVEX
    # QUICTRIG + FLESHPOT on CDUSPOT = CDUTEMP: body axes at PIPTIME.
    e.XNBPIP, e.YNBPIP, e.ZNBPIP = sm_to_nb(e.CDUTEMP)
    # MUNRVG (SERVICER p.875): R1S = R + (V + DV/2 + GDT/2) PGUIDE; V1S = V + DV + GDT/2 + GDT1/2.
    dv = scale(kp, dv_c)
    half = add(scale(0.5, dv), e.GDT_2)
    e.R1S = add(e.R, scale(pg, add(e.V, half)))
    g1 = mungrav(pad, e.R1S)
    e.GDT1_2 = g1
    e.V1S = add(add(e.V, half), add(scale(0.5, dv), g1))
    r1 = norm(e.R1S)
    e.UNIT_R = scale(1.0 / r1, e.R1S)
    e.ABVEL = norm(e.V1S)
    e.HDOTDISP = dot(e.UNIT_R, e.V1S)
    e.DELVS = cross(e.R1S, e.WM)
    e.HCALC = r1 - norm(e.LAND)


def copycycl(e, pad=None) -> None:
    """NOR29NOW .. COPYCYC2 + COPYCYCL (SERVICER p.871-872, 856, 862): install the new state.

    HCALC/HCALC1 := |R1S| - |LAND|; RN1 := R1S, VN1 := V1S; (INHINT) R := R1S, V := V1S; COPYCYC:
    RN, VN, PIPTIME, GDT/2, MASS := RN1, VN1, PIPTIME1, GDT1/2, MASS1; PIPATMP := 0; STEERSW per DVMON
    is left to the caller.  1/ACCS (SERVOUT) recomputes 1JACC from MASS when ``pad`` is given.
    """
    r1 = norm(e.R1S)
    e.HCALC = r1 - norm(e.LAND)
    e.HCALC1 = e.HCALC
    e.UNIT_R = scale(1.0 / r1, e.R1S)
    e.RN1 = e.R1S
    e.VN1 = e.V1S
    e.R = e.R1S
    e.V = e.V1S
    e.RN = e.RN1
    e.VN = e.VN1
    e.PIPTIME = e.PIPTIME1
    e.GDT_2 = e.GDT1_2
    e.MASS = e.MASS1
    e.PIPATMP = (0, 0, 0)
    if pad is not None:
        e.ONEJACC = one_over_accs(pad, e.MASS)
    if "VBIAS_IN_NORMLIZE" in pad and pad.VBIAS_IN_NORMLIZE:
        e.VBIAS = (pad.PBIASX * 1.0, pad.PBIASY * 1.0, pad.PBIASZ * 1.0)


def init_state(e, pad, r, v, mass_kg, time_cs: int, land, wm) -> None:
    """Initialise the navigated state as if SERVICER had just completed a pass at ``time_cs`` (NORMLIZE-like;
    where NORMLIZE forms VBIAS, pad flag VBIAS_IN_NORMLIZE (Luminary 178/210), VBIAS := PBIAS x 1 s too)."""
    e.R = e.RN = e.R1S = e.RN1 = tuple(r)
    e.V = e.VN = e.V1S = e.VN1 = tuple(v)
    e.PIPTIME = e.PIPTIME1 = int(time_cs)
    e.GDT_2 = e.GDT1_2 = mungrav(pad, e.R)
    e.MASS = e.MASS1 = float(mass_kg)
    e.LAND = tuple(land)
    e.WM = tuple(wm)
    rn = norm(e.R)
    e.UNIT_R = scale(1.0 / rn, e.R)
    e.HCALC = e.HCALC1 = rn - norm(e.LAND)
    e.HDOTDISP = dot(e.UNIT_R, e.V)
    e.ABVEL = norm(e.V)                       # MUNRVG's |V1S| of that pass (VALTCHK reads it first)
    e.ONEJACC = one_over_accs(pad, e.MASS)
