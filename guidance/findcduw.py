"""FINDCDUW, the guidance-to-DAP interface (Luminary Memo 27; LM131R1 FINDCDUW_-_GUIDAP_INTERFACE.agc,
virtualagc fe36a2b7, pp.902-920).

Inputs: UNFC/2 (thrust-acceleration command, any length), UNWC/2, OGABIAS, XOVINFLG (XOVINHIB), CSMDOCKD,
DELV (SERVICER's last PIPA reading), the body axes at PIPTIME (XNBPIP, ZNBPIP), the actual CDUs and the
DAP's desired angles CDUD (both (OGA, IGA, MGA) rad), 1JACC.  Outputs (also stored in the Erasable):
DELCDU = gimbal-angle increment per 0.1-s DAP pass (rad, to be ADDED to CDUD; the LGC stores the negative
and the DAP subtracts), OMEGAD (P, Q, R commanded body rates, rad/s), DELEROR (lag angles, rad), CPHI,
the filtered thrust offsets UNFV/2 and alarm codes (00401 middle-gimbal limit, 00402 no attitude control).
"""
from __future__ import annotations

from math import atan2, cos, sin, sqrt, radians, isfinite
from typing import NamedTuple

from .vec import add, sub, scale, dot, cross, norm, sm_to_nb, mxv, wrap_pi

ALARM_MGA = 0o401
ALARM_NOATT = 0o402

# Largest UNFC/2 / UNWC/2 component that fits the DP word (2^-4 m/cs^2 scaling = 625 m/s^2); NORMUNIT of a
# zero (or non-finite) vector overflows.
_MAXCOMP = 625.0


class FindcduwResult(NamedTuple):
    """What FINDCDUW hands to the DAP."""
    delcdu: tuple      # rad per DAP pass (add to CDUD)
    omegad: tuple      # rad/s commanded body rates P, Q, R
    lag: tuple         # rad lag angles P, Q, R
    stoprate: bool     # True: the DAP command is a STOPRATE (all zero)
    alarms: tuple      # alarm codes raised on this call
    cphi: tuple        # commanded gimbal angles (N22), rad


def stoprate_command(alarms=()) -> FindcduwResult:
    """A STOPRATE as a DAP command (DELCDU, OMEGAD, lag all zero)."""
    z = (0.0, 0.0, 0.0)
    return FindcduwResult(z, z, z, True, tuple(alarms), z)


def initcduw(e) -> None:
    """INITCDUW (p.904): OGABIAS := 0; UNFV/2 := UNITX (thrust offsets zero); UNWC/2 := UNITX."""
    e.OGABIAS = 0.0
    e.UNFV2 = (0.0, 0.0)
    e.UNWC2 = (1.0, 0.0, 0.0)


def _normunit(v, maxcomp=_MAXCOMP):
    """NORMUNIT: unit vector, or None on overflow (zero, non-finite or too long for its DP scaling)."""
    if not all(isfinite(c) for c in v) or max(abs(v[0]), abs(v[1]), abs(v[2])) >= maxcomp:
        return None
    n = norm(v)
    if n < 1e-12:
        return None
    return (v[0] / n, v[1] / n, v[2] / n)


def _lim(x, l):
    return l if x > l else (-l if x < -l else x)


def fltrsub(f: float, m: float, gain: float, dlim: float, lim: float) -> float:
    """FLTRSUB (p.914): f := clamp(f + clamp(gain (m - f), +-dlim), +-lim)."""
    return _lim(f + _lim(gain * (m - f), dlim), lim)


def parltest(w, x, dotswfmx: float) -> bool:
    """UNWCTEST (p.914): True (pass) if (w.x)^2 < DOTSWFMX, i.e. w is > 15 deg from (anti)parallel to x."""
    d = dot(w, x)
    return d * d < dotswfmx


def dcmcl(x1, z1, fy: float, fz: float):
    """DCMCL (p.907): the commanded frame in two steps (Memo 27; guidance_math.md 4.2 F6).

    Y1 = unit(Z1' x X1), Z1 = X1 x Y1; X = unit(X1 - fy Y1 - fz Z1) so that the THRUST (body X offset by
    the filtered offsets) points along X1; Y = Z1 x X, Z = X x Y.  Rows in SM coordinates.
    """
    y1 = cross(z1, x1)
    n = norm(y1)
    y1 = (y1[0] / n, y1[1] / n, y1[2] / n)
    zz = cross(x1, y1)
    x = sub(x1, add(scale(fy, y1), scale(fz, zz)))
    n = norm(x)
    x = (x[0] / n, x[1] / n, x[2] / n)
    y = cross(zz, x)
    z = cross(x, y)
    return x, y, z


def nb2cdusp(x, y, z):
    """NB2CDUSP (p.915-916): gimbal angles (OGA, IGA, MGA) from the commanded axes.

    MGA = atan2(X_y, sqrt(1 - X_y^2)); IGA = atan2(-X_z, X_x); OGA = atan2(-Z_y, Y_y), the X_x, X_z, Y_y,
    Z_y elements being divided by cos(MGA) first.  DVBYCOSM: a division whose (half-unit) operand is not smaller than
    cos(MGA) is skipped and the (small, <= 0) difference cos(MGA) - |operand|/2 is used, so near MGA = +-90 deg
    IGA and OGA come out as near-arbitrary multiples of pi/2, as in the listing.
    """
    sm = x[1]
    cm = sqrt(max(0.0, 1.0 - sm * sm))
    mga = atan2(sm, cm)

    def dv(op):
        # the listing's operands are half-unit (they contain cos(MGA)/2 as a factor), so the divide is
        # done when |op|/2 < cos(MGA); otherwise the skipped-divide chaff cos(MGA) - |op|/2 is used.
        if 0.5 * abs(op) < cm:
            return op / cm
        return cm - 0.5 * abs(op)

    iga = atan2(-dv(x[2]), dv(x[0]))
    oga = atan2(-dv(z[1]), dv(y[1]))
    return (oga, iga, mga)


def findcduw(e, pad, unfc2, cdus, cdud, pngcs_auto: bool = True, engine_on: bool = True) -> FindcduwResult:
    """FINDCDUW (pp.904-913) in full: filter, window selection, DCMCL, NB2CDUSP, limits, DAP outputs.

    ``unfc2``: thrust command (m/s^2, any length); ``cdus``/``cdud``: actual / desired gimbal angles (rad).
    Reads/writes e.UNFV2, e.FLAGOODW, e.CPHI, e.DELCDU, e.OMEGAD, e.DELEROR, e.ALARMS.
    """
    alarms = []
    docked = bool(e.CSMDOCKD)
    e.FLAGOODW = bool(e.XOVINFLG)  # window good for X control only if X override inhibited
    spot = tuple(cdud) if pngcs_auto else tuple(cdus)  # CDUSPOT
    # FETCH INPUTS (PAUTNO)
    x1 = _normunit(unfc2)
    z1w = _normunit(e.UNWC2)
    if x1 is None or z1w is None:
        alarms.append(ALARM_NOATT)
        e.ALARMS.append(ALARM_NOATT)
        _stop(e)
        return stoprate_command(alarms)
    # THRUST DIRECTION FILTER (skipped if UNIT(DELV) overflows)
    dvu = _normunit(e.DELV, 16384.0)  # DELV: pulses at 2^14 cm/s
    if dvu is not None:
        m = mxv(sm_to_nb(spot), dvu)  # *SMNB*
        gain = pad.GAINFLTR_DOCKED if docked else pad.GAINFLTR
        fy = fltrsub(e.UNFV2[0], m[1], gain, pad.DUNFVLIM, pad.UNFVLIM)
        fz = fltrsub(e.UNFV2[1], m[2], gain, pad.DUNFVLIM, pad.UNFVLIM)
        e.UNFV2 = (fy, fz)
    fy, fz = e.UNFV2
    # FIND A SUITABLE WINDOW POINTING VECTOR (AFTRFLTR / FETCHZNB / UNWCTEST)
    dmx = pad.DOTSWFMX
    if e.FLAGOODW and parltest(z1w, x1, dmx):
        zc = z1w
    else:
        e.FLAGOODW = False
        zc = e.ZNBPIP
        if not parltest(zc, x1, dmx):
            xn = e.XNBPIP
            zc = (-xn[0], -xn[1], -xn[2])  # -X: never tested (Z and -X cannot both be parallel)
    # DCMCL and NB2CDUSP
    xa, ya, za = dcmcl(x1, zc, fy, fz)
    oga, iga, mga = nb2cdusp(xa, ya, za)
    oga = wrap_pi(oga + e.OGABIAS)
    # LIMIT THE MGA (alarm 00401, continue)
    zlim = radians(pad.CDUZDLIM)
    mgal = _lim(mga, zlim)
    if mgal != mga:
        alarms.append(ALARM_MGA)
        e.ALARMS.append(ALARM_MGA)
    cdc = (oga, iga, mgal)
    e.CPHI = cdc
    # UNLIMITED GIMBAL ANGLE CHANGES (modular subtraction) and the 45-degree false-start rule
    du = (wrap_pi(cdc[0] - cdud[0]), wrap_pi(cdc[1] - cdud[1]), wrap_pi(cdc[2] - cdud[2]))
    fs = radians(pad.FALSESTART)
    if abs(du[2]) > fs or abs(du[1]) > fs:
        e.FLAGOODW = False
    if not pngcs_auto or not engine_on:
        _stop(e)
        return FindcduwResult((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), True, tuple(alarms), cdc)
    # LIMIT THE ATTITUDE ANGLE CHANGES in the prime frame (trig of CDUSPOT)
    amax = radians(pad.DAXMAX_DOCKED if docked else pad.DAXMAX)
    so, co = sin(spot[0]), cos(spot[0])
    sz, cz = sin(spot[2]), cos(spot[2])
    dz = _lim(du[2], amax)
    dyp = _lim(cz * du[1], amax)
    dy = dyp / cz if abs(cz) > 1e-9 else 0.0
    dattx = _lim(du[0] + sz * du[1], amax) if e.FLAGOODW else 0.0
    dx = dattx - sz * dy
    # COMMANDED ATTITUDE RATES (2-s computation period)
    wp = (dx + sz * dy) / 2.0
    wq = (cz * co * dy + so * dz) / 2.0
    wr = (-cz * so * dy + co * dz) / 2.0
    # FINAL TRANSFER: increments per DAP pass and lag angles omega|omega|/(2 * 2-jet accel), <= 10 deg
    k = pad.DTDELT
    delcdu = (k * dx, k * dy, k * dz)
    lmax = radians(pad.DELERLIM)
    j = e.ONEJACC
    lag = (_lim(wp * abs(wp) / (4.0 * j[0]), lmax), _lim(wq * abs(wq) / (4.0 * j[1]), lmax),
           _lim(wr * abs(wr) / (4.0 * j[2]), lmax))
    e.DELCDU = delcdu
    e.OMEGAD = (wp, wq, wr)
    e.DELEROR = lag
    return FindcduwResult(delcdu, (wp, wq, wr), lag, False, tuple(alarms), cdc)


def _stop(e):
    e.DELCDU = (0.0, 0.0, 0.0)
    e.OMEGAD = (0.0, 0.0, 0.0)
    e.DELEROR = (0.0, 0.0, 0.0)
