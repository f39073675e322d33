"""P66: the automatic horizontal channel (P66HZ) and the rate-of-descent (ROD) vertical channel.

Sources: LM131R1 LUNAR_LANDING_GUIDANCE_EQUATIONS.agc (virtualagc b1164ed8) pp.795-796 (STARTP66,
STRTP66A, RESTART?), p.810 (STRTP66B), pp.811-814 (RODTASK, P66VERT, RODCOMP, RODCOMPA, ITRPNT1,
AFCSPOT, ITRPNT2), p.822 (P66, RSTCTHRT, OMITWALM, OVFDESC); LM131R1 SERVICER.agc (fe36a2b7) p.890
(P66HZ, GHZ, P66A, ENGARM?, CDUWHZ).  Luminary210 differences (DEIMUBOB, CHANBKUP, RE-IN66 VHZC) are
switched by the revision flags of the Pad.

Every function takes the shared Erasable ``e`` and the revision's Pad ``pad``; they know nothing about
priorities, jobs or ticks.  Step boundaries follow the listing's INHINT / PRIOCHNG / interpretive
boundaries, in the order the jobs call them (see guidance/ideal.py):

  SERVICER job:  [startp66 on first entry | strtp66a if not RODFLAG]  -> lateness_ok? ->
                 p66hz_command -> (PRIOCHNG 21) -> p66hz_limit -> p66a_cduwhz (FINDCDUW) ->
                 (P66VERT: TWIDDLE RODTASK) -> RODCOMP
  ROD job:       RODCOMP
  RODCOMP  =     (PRIOCHNG 23) rodcomp_clicks -> rodcompa -> rodcomp_equations -> throttle
                 (INCR CNTTHROT and the display are the jobs layer's).
"""
from __future__ import annotations

from math import sqrt

from .vec import add, sub, scale, dot, cross, norm, unit, sm_to_nb
from .findcduw import findcduw, stoprate_command

ALARM_OVERFLOW = 0o1410
ALARM_TOOFEW = 0o1466

# DDV overflow in the AGC saturates at the largest value representable at the result's scaling:
# a_meas is at 2^-4 m/cs^2 -> 2^-4 * 1e4 m/s^2.
_AMEAS_SATURATION = 625.0


def strtp66a(e, pad) -> None:
    """STRTP66A (LLGE p.795-796): P66 (re)initialisation on first entry, after a restart or an omission.

    VBIAS := PBIAS*1 s (SET RODFLAG); OLDPIPA := -TEM; DELVROD := 0; RODSCAL1 := RODSCALE;
    LASTTPIP := PIPTIME; FCOLD := FWEIGHT := 0; WCHPHOLD := WCHPHASE := 2; STOPRATE (the DAP command is
    zeroed: e.DELCDU/OMEGAD/DELEROR := 0 -- the caller must also zero the DAP's copy, see ideal.py);
    XOVINFLG and REDFLAG cleared.  VHZC, CNTTHROT and VDGVERT are kept (Luminary210 RE-IN66 also recomputes
    VHZC: flag REINIT_VHZC).
    """
    if not ("VBIAS_IN_NORMLIZE" in pad and pad.VBIAS_IN_NORMLIZE):   # Luminary 210: NORMLIZE formed it
        e.VBIAS = (pad.PBIASX * 1.0, pad.PBIASY * 1.0, pad.PBIASZ * 1.0)
    e.RODFLAG = True
    e.OLDPIPA = (-e.TEM[0], -e.TEM[1], -e.TEM[2])
    e.DELVROD = (0, 0, 0)
    e.RODSCAL1 = pad.RODSCALE
    e.LASTTPIP = e.PIPTIME
    e.FCOLD = 0.0
    e.FWEIGHT = 0.0
    e.WCHPHOLD = 2
    e.WCHPHASE = 2
    stoprate(e)
    e.XOVINFLG = False
    e.REDFLAG = False
    if pad.REINIT_VHZC:
        e.VHZC = cross(e.WM, e.R)


def stoprate(e) -> None:
    """STOPRATE (DAP_INTERFACE_SUBROUTINES): zero DELCDU, the commanded rates and the lag angles."""
    e.DELCDU = (0.0, 0.0, 0.0)
    e.OMEGAD = (0.0, 0.0, 0.0)
    e.DELEROR = (0.0, 0.0, 0.0)


def cntthrot(e):
    """CNTTHROT's contents as a number (ones' complement: a stored -0 is the Python value -0.0, so that
    ``value <= 0`` holds for it as for BZMF)."""
    return -0.0 if e.CNTTHROT_NEG0 else e.CNTTHROT


def rstcthrt(e, pad) -> int:
    """RSTCTHRT (LLGE p.822): CNTTHROT := -TOOFEW, returning the previous contents (see ``cntthrot``)."""
    old = cntthrot(e)
    e.CNTTHROT = -int(pad.TOOFEW)
    e.CNTTHROT_NEG0 = e.CNTTHROT == 0  # CS TOOFEW of 0 gives -0
    return old


def incr_cntthrot(e) -> None:
    """INCR CNTTHROT after each throttling (LLGE p.814); ones' complement: -1 -> -0 -> +1."""
    if e.CNTTHROT_NEG0:
        e.CNTTHROT, e.CNTTHROT_NEG0 = 1, False
    elif e.CNTTHROT == -1:
        e.CNTTHROT, e.CNTTHROT_NEG0 = 0, True
    else:
        e.CNTTHROT += 1


def strtp66b(e, pad) -> int:
    """STRTP66B (LLGE p.810, LM131R1 first entry only): WCHVERT := -0; RSTCTHRT; VHZC := WM x R; then STRTP66A.

    Returns RSTCTHRT's old CNTTHROT (meaningless here: the cell is FLPASS0 until P66 starts).
    """
    e.WCHVERT_POSMAX = False
    old = rstcthrt(e, pad)
    e.VHZC = cross(e.WM, e.R)
    strtp66a(e, pad)
    return old


def startp66(e, pad) -> None:
    """STARTP66 (LLGE p.795): NEWMODEX 66 (MODREG := 66), VDGVERT := HDOTDISP, then STRTP66B (LM131R1) or
    straight to STRTP66A (Luminary 131: flag STRTP66B_REINIT false; Luminary 210's STARTP66 sets
    CNTTHROT := -TOOFEW and RE-IN66 recomputes VHZC, modelled by the same calls)."""
    e.MODREG = 66
    e.VDGVERT = e.HDOTDISP
    if pad.STRTP66B_REINIT:
        strtp66b(e, pad)
    else:
        if pad.HAS_LATENESS_TEST:
            rstcthrt(e, pad)
        e.WCHVERT_POSMAX = False
        if pad.HAS_P66HZ:
            e.VHZC = cross(e.WM, e.R)
        strtp66a(e, pad)


def lateness_ok(time_cs: int, piptime_cs: int, pad) -> bool:
    """The P66 entry test (LLGE p.822 label P66): go ahead iff 2LATE466 - (TIME - PIPTIME) >= 0 (cs).

    Revisions without the test (Luminary 131) always go ahead.
    """
    if not pad.HAS_LATENESS_TEST:
        return True
    return pad.LATE466_2 - (int(time_cs) - int(piptime_cs)) >= 0


def omit_pass(e, pad) -> int | None:
    """The omission branch of P66 (LLGE p.822): CLEAR RODFLAG, RSTCTHRT, ALARM 01466 if the old CNTTHROT
    <= 0 (OMITWALM).  Returns the alarm code or None.  (In Luminary 173/210 OMITWALM also does STOPRATE:
    flag OMITWALM_STOPRATE.)  Provided for the jobs layer, which owns the decision to call it."""
    e.RODFLAG = False
    old = rstcthrt(e, pad)
    if old <= 0:
        e.ALARMS.append(ALARM_TOOFEW)
        if pad.OMITWALM_STOPRATE:
            stoprate(e)
        return ALARM_TOOFEW
    return None


def p66hz_command(e, pad) -> tuple:
    """P66HZ first half (SERVICER p.890, interpretive, before PRIOCHNG PRIO21): the unlimited HZ command
    (VHZC - V)/TAUHZ - QHZ*UNFC/2(i-1), m/s^2, returned as the job's MPAC (not stored in erasable)."""
    q = pad.QHZ
    tau = pad.TAUHZ
    u = e.UNFC2
    v = e.V
    w = e.VHZC
    return ((w[0] - v[0]) / tau - q * u[0], (w[1] - v[1]) / tau - q * u[1], (w[2] - v[2]) / tau - q * u[2])


def _limitsub(x: float, lim: float) -> float:
    """LIMITSUB (FINDCDUW p.919): magnitude-limit x to lim."""
    if x > lim:
        return lim
    if x < -lim:
        return -lim
    return x


def p66hz_limit(e, pad, mpac) -> tuple:
    """P66HZ second half (after PRIOCHNG PRIO21): X := GHZ (lunar g, rope constant), Y and Z each limited
    to AHZLIM (LIMITSUB, high-order word only -- the effect below one SP LSB is neglected).  Returns the
    command vector (still job-local MPAC; CDUWHZ stores it into UNFC/2)."""
    lim = pad.AHZLIM
    return (pad.GHZ, _limitsub(mpac[1], lim), _limitsub(mpac[2], lim))


def p66a_cduwhz(e, pad, mpac, cdus, cdud, engine_arm: bool = True, pngcs_auto: bool = True,
                engine_on: bool = True):
    """P66A / ENGARM? / CDUWHZ (SERVICER p.890) with OVFDESC (LLGE p.822).

    If OVFIND: ALARM 01410, STOPRATE, OVFIND := 0, no HZ command.  ENGARM?: if the engine-arm switch is off
    and the crew has PROCEEDed after touchdown (WCHVERT = POSMAX) -> T5ADR := DAPIDLER, no HZ command.
    Otherwise CDUWHZ: UNFC/2 := mpac, then FINDCDUW.
    Returns a dict: {"cmd": FindcduwResult or None, "alarms": [...], "dapidler": bool}.  ``cmd`` is what
    the machine must hand to the DAP (its ``stoprate`` field tells a STOPRATE).
    """
    out = {"cmd": None, "alarms": [], "dapidler": False}
    if e.OVFIND:
        e.ALARMS.append(ALARM_OVERFLOW)
        out["alarms"].append(ALARM_OVERFLOW)
        stoprate(e)
        e.OVFIND = False
        out["cmd"] = stoprate_command()
        return out
    if not engine_arm and e.WCHVERT_POSMAX:
        out["dapidler"] = True
        return out
    e.UNFC2 = tuple(mpac)
    res = findcduw(e, pad, e.UNFC2, cdus, cdud, pngcs_auto=pngcs_auto, engine_on=engine_on)
    out["cmd"] = res
    out["alarms"].extend(res.alarms)
    return out


def rodcomp_clicks(e, pad, auto_throttle: bool) -> None:
    """RODCOMP first part (LLGE p.811, under INHINT): VDGVERT += RODCOUNT*RODSCAL1, RODCOUNT := 0; if the
    throttle is not in auto (channel 30 bit 5) VDGVERT := HDOTDISP (Memo 143 item 7).  Luminary 210:
    skipped when CHANBKUP bit 4 is set (MANTHRT?)."""
    e.VDGVERT += e.RODCOUNT * e.RODSCAL1
    e.RODCOUNT = 0
    if not auto_throttle and not (int(pad.CHANBKUP) & 0o10):
        e.VDGVERT = e.HDOTDISP


def rodcompa(e, pad, pipa_counts, time_cs: int, omega_q: float = 0.0) -> tuple:
    """RODCOMPA (LLGE p.811-812, under INHINT): PIPA snapshot without zeroing.

    ``pipa_counts``: current counter contents (pulses); ``time_cs``: TIME2/TIME1.  OLDPIPA := counts (the
    previous OLDPIPA kept in RUPTREG1-3), THISTPIP := time; DELVROD := -counts + TEM + previous OLDPIPA
    (= -delta-V since the last P66 pass); TEM := 0.  Luminary 210 DEIMUBOB (flag): the X count is reduced by
    omega_q*RIMUZ (pitch rate lever arm), in PIPA pulses.
    Returns the job's MPAC: delta-V since PIPTIME in pulses (counts + PIPATMP), for rodcomp_equations.
    """
    cx, cy, cz = int(pipa_counts[0]), int(pipa_counts[1]), int(pipa_counts[2])
    prev = e.OLDPIPA
    e.OLDPIPA = (cx, cy, cz)
    e.THISTPIP = int(time_cs)
    px = float(cx)
    if pad.DEIMUBOB:
        px = cx - omega_q * pad.RIMUZ / pad.KPIP
    t = e.TEM
    a = e.PIPATMP
    mpac = (px + a[0], cy + a[1], cz + a[2])
    e.DELVROD = (-cx + t[0] + prev[0], -cy + t[1] + prev[1], -cz + t[2] + prev[2])
    e.TEM = (0, 0, 0)
    return mpac


def rodcomp_itrpnt1(e, pad, cdus, mpac) -> tuple:
    """RODCOMP interpretive part 1 (ITRPNT1, LLGE p.812-813): extrapolate V to THISTPIP and form the
    unlimited-by-lag command.

    v66 = V + KPIP*mpac + (THISTPIP - PIPTIME)[s] (GDT/2 - VBIAS); HDOTDISP := v66 . UNIT(R);
    HCALC1 := |R| + HDOTDISP*t_p - |LAND|; g = |GDT/2|/1 s; c = (CDU*NBSM of UNITX with the current
    ``cdus``) . UNIT(R); /AFC/ := ((VDGVERT - HDOTDISP)/TAUROD + g)/c.
    Returns the push-down list (g, c) for part 2.
    """
    tp = (e.THISTPIP - e.PIPTIME) * 0.01
    kp = pad.KPIP
    gd = e.GDT_2
    vb = e.VBIAS
    v = e.V
    v66 = (v[0] + kp * mpac[0] + tp * (gd[0] - vb[0]),
           v[1] + kp * mpac[1] + tp * (gd[1] - vb[1]),
           v[2] + kp * mpac[2] + tp * (gd[2] - vb[2]))
    r = e.R
    rn = norm(r)
    ur = (r[0] / rn, r[1] / rn, r[2] / rn)
    hdot = dot(v66, ur)
    e.HDOTDISP = hdot
    e.HCALC1 = rn + hdot * tp - norm(e.LAND)
    g = norm(gd)  # |GDT/2| / 1 s
    xb = sm_to_nb(cdus)[0]
    c = dot(xb, ur)
    a = (e.VDGVERT - hdot) / pad.TAUROD + g
    if c <= 1e-6:  # BDDV overflow: the thrust axis is at or below the horizontal
        e.OVFIND = True
        e.AFC = _AMEAS_SATURATION
    else:
        e.AFC = a / c
    return (g, c)


def rodcomp_measure(e, pad, pdl) -> float:
    """RODCOMP interpretive part 2 (LLGE p.813-814 to AFCSPOT/ITRPNT2): measured thrust acceleration,
    FWEIGHT and LAG/TAU corrections, MINFORCE/MAXFORCE limits.

    a_meas = |KPIP*DELVROD + VBIAS| / (THISTPIP - LASTTPIP)[s]; LASTTPIP := THISTPIP;
    a_fw = FWEIGHT/(MASS*SCALEFAC); A = /AFC/ + LAG/TAU (g/c - (a_meas + a_fw));
    /AFC/ := clamp(A, MINFORCE/MASS, MAXFORCE/MASS).  A zero or negative PERP66 (interleaved jobs) is a
    DDV overflow: a_meas saturates and OVFIND is set.  Returns a_meas (m/s^2, the MPAC for THROTTLE+3).
    """
    g, c = pdl
    kp = pad.KPIP
    d = e.DELVROD
    vb = e.VBIAS
    dv = norm((kp * d[0] + vb[0], kp * d[1] + vb[1], kp * d[2] + vb[2]))
    per = (e.THISTPIP - e.LASTTPIP) * 0.01
    e.LASTTPIP = e.THISTPIP
    if per <= 0.0 or dv >= _AMEAS_SATURATION * per:
        e.OVFIND = True
        ameas = _AMEAS_SATURATION
    else:
        ameas = dv / per
    mass = e.MASS
    afw = e.FWEIGHT / (mass * pad.SCALEFAC)
    gc = g / c if c > 1e-6 else _AMEAS_SATURATION
    a = e.AFC + pad.LAG_TAU * (gc - (ameas + afw))
    amax = pad.MAXFORCE / mass
    amin = pad.MINFORCE / mass
    e.AFC = amin if a < amin else (amax if a > amax else a)
    return ameas


def rodcomp_equations(e, pad, cdus, mpac) -> float:
    """The whole interpretive part of RODCOMP (ITRPNT1 .. ITRPNT2): rodcomp_itrpnt1 then rodcomp_measure.
    Returns the measured acceleration (m/s^2) for throttle()."""
    return rodcomp_measure(e, pad, rodcomp_itrpnt1(e, pad, cdus, mpac))


def n60(e) -> tuple:
    """V06 N60 display (VERTDISP, LLGE p.810): (forward velocity m/s, HDOTDISP m/s, HCALC1 m).

    Forward velocity is modelled as the surface-relative horizontal speed from V at PIPTIME (R10's
    VHORIZ computation is not transcribed)."""
    ur = e.UNIT_R
    rel = sub(e.V, cross(e.WM, e.R))
    vh = sub(rel, scale(dot(rel, ur), ur))
    return (norm(vh), e.HDOTDISP, e.HCALC1)
