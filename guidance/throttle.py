"""THROTTLE (LM131R1 THROTTLE_CONTROL_ROUTINES.agc, virtualagc c55fa810, pp.788-792), P66 entry THROTTLE+3.

Thrust words are in THRUST-counter pulses (1 pulse = 1/SCALEFAC = 12.532 N).  The DP words FC, FP keep
their fraction (MASSMULT leaves integer.fraction); PIF's high word (the integer pulses) is what is sent.
"""
from __future__ import annotations

from math import trunc


def massmult(pad, accel_mps2: float, mass_kg: float) -> float:
    """MASSMULT (p.791-792): force in pulses = accel * MASS * SCALEFAC, saturating at POSMAX."""
    f = accel_mps2 * mass_kg * pad.SCALEFAC
    if f >= pad.POSMAX + 1:
        return float(pad.POSMAX)
    return f


def throttle(e, pad, time_cs: int, measured_mps2: float, p66: bool = True) -> tuple[int, float]:
    """THROTTLE+3 (p.788-791) with MPAC = the measured acceleration (RODCOMP's a_meas).

    FP := MASSMULT(measured); FC := MASSMULT(/AFC/), FCODD := FC; THRDISP; if (TIME1 - TTHROT) < 3 s then
    FP += FWEIGHT.  WHERETO: PIFPSET := 0; if FCOLD > HIGHCRIT (at the stop): FC > LOWCRIT -> FCODD := FP,
    PIFPSET := FEXTRA (no throttle change), else PIFPSET := FP - FMAXODD (return to the throttleable region);
    elif FC > HIGHCRIT: FCODD := FMAXPOS, PIFPSET := FEXTRA (throttle up to the stop).  DOPIF: FCOLD := FCODD,
    PIF := FCODD - FP; DOIT: THRUST := PIF + PIFPSET, TTHROT := TIME1; FWCOMP: FWEIGHT for next pass =
    PIF*((TIME1 - t_ref + THROTLAG) mod 256 cs)/PGUID + PIF|PIF|/(2 PGUID FRATE), t_ref = THISTPIP and
    PGUID = 1 s in P66 (PIPTIME and 2 s otherwise).
    ``time_cs``: TIME2/TIME1 at the throttling (cs).  Returns (pulses to send to the THRUST counter,
    commanded thrust FC in N).
    """
    mass = e.MASS
    fp = massmult(pad, measured_mps2, mass)
    fc = massmult(pad, e.AFC, mass)
    e.FC = float(trunc(fc))
    fcodd = fc
    e.THRDISP = (int(trunc(fc)) & 0o17777) / pad.FMAXNOM4 * 400.0
    time1 = int(time_cs) & 0o37777
    if ((time1 - e.TTHROT) & 0o37777) < pad.THREESECS:
        fp += e.FWEIGHT
    pifpset = 0
    if e.FCOLD > pad.HIGHCRIT:
        if fcodd > pad.LOWCRIT:
            fcodd = fp
            pifpset = pad.FEXTRA
        else:
            pifpset = int(trunc(fp - pad.FMAXODD))
    elif fcodd > pad.HIGHCRIT:
        fcodd = float(pad.FMAXPOS)
        pifpset = pad.FEXTRA
    e.FCODD = fcodd
    e.FCOLD = float(trunc(fcodd))
    e.FP = fp
    # PIF's integer pulses live in one 15-bit word: saturate (estimated: two jobs interleaving in RODCOMP,
    # EARLY-AUTO-P66 under TLOSS, can otherwise drive FP/FWEIGHT to a float overflow)
    pif = max(-pad.POSMAX, min(pad.POSMAX, int(trunc(fcodd - fp))))
    e.PIF = pif
    e.PIFPSET = pifpset
    pulses = pif + pifpset
    e.THRUST = pulses
    e.TTHROT = time1
    # FWCOMP
    if p66:
        tref, q = e.THISTPIP, 200
    else:
        tref, q = e.PIPTIME, 400
    dt = (int(time_cs) - tref + pad.THROTLAG) & 0o377
    e.FWEIGHT = pif * dt / (q / 2.0) + trunc(pif * abs(pif) / (q * pad.FRATE))
    return pulses, e.FC / pad.SCALEFAC
