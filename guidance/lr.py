"""R12, the landing-radar part of SERVICER (MUNRETRN .. CONTSERV), and the radar jobs' data handling, as
pure functions on the erasable.  No scheduling: jobs/servicer.py and jobs/radar.py call these in the
listing's order, charge their costs and do the NOVAC/FINDVAC/WAITLIST the functions ask for.

Sources: LM131R1 SERVICER.agc (virtualagc fe36a2b7) p.867-890: LRHTASK, HIGATASK, MUNRETRN, 30KCHK, R12,
HITEST/HIGATCHK, POS1CHK/POS2CHK, UPDATCHK, POSUPDAT, NOREASON, LROFF? (PCR 942), NOREASN1, VMEASCHK,
VELUPDAT, VUPDAT/WSTOR, VALTCHK/READV, HFAIL/VFAIL, LRVJOB/RDGIMS, LRHJOB/HBAD, HIGATJOB/POSGOOD, SETPOS1/
SETPOS2/SETPOS, CONTSERV.  Luminary210 SERVICER.agc p.876-894 for the R12READ structure (LROFF? before R12,
POSTST with 511CTR, the DQFIX + H/4 test, R12THRU?, VELUPDAT from V1S and XNBPIP, HIGATCHK after VALTCHK,
HIGATJOB without SETPOS2).  Luminary 099 (apollo11.md 3.3): the READLR/35KCHK gate, no LROFF?.

Which variant a revision runs is data: the manifest features ``lr_task`` ("LRHTASK": R10 chain + LRHJOB/
LRVJOB, or "R12READ": the Luminary 1E structure), ``lr_readlr`` (the READLR gate) and ``lr_lroff``
("none", "NOREASON" as LM131R1, "MUNRETRN" as Luminary 210); the rope constants LR_H_TEST_DIVISOR,
VELREAD_SPEED, ALTCRIT_READLR, ALT_30KFT and HBEAMANT are in guidance/data/constants.toml.

Units: HMEAS is the slant range along the altitude beam (m), VMEAS the surface-relative velocity along
the beam axis VSELECT selects (m/s), both as the radar reports them (the plant, guidance/plant/radar.py);
the Doppler correction of the range (POSUPDAT's RADSKAL term) is taken as already applied by the radar.
VSELECT: 0 = Z, 1 = Y, 2 = X (SERVICER p.881 "IF VSELECT = 2 (X AXIS)", p.884 "TEST FOR Z COMPONENT").
"""
from __future__ import annotations

from math import radians

from .servicer import mungrav
from .vec import add, cross, dot, mxv, norm, scale, sm_to_nb, sub, unit, vxm, UNITX, UNITY

__all__ = ["antenna_to_nb", "setpos", "initial_state", "xorchk", "lroff_munretrn", "readlr_gate",
           "higatchk", "position_ok", "delta_h", "altitude_reasonable", "position_update", "hfail",
           "velocity_estimate", "velocity_test", "vfail", "velocity_update", "valtchk", "contserv",
           "store_altitude", "store_velocity", "next_vselect", "beam_sm", "rdgims"]


def antenna_to_nb(alpha: float, beta: float):
    """SETPOS's TRG*SMNB with CDUSPOT = (LRALPHA about X, LRBETA about Y, 0 about Z): the matrix that takes
    antenna-frame vectors to navigation-base axes (rows), rad."""
    return sm_to_nb((alpha, beta, 0.0))


def setpos(e, pad, position: int) -> None:
    """SETPOS1 / SETPOS2 (SERVICER p.889-890): the beam vectors in NB for antenna position 1 or 2:
    VYBEAMNB = M UNITY, VXBEAMNB = M UNITX, VZBEAMNB = VX x VY, HBEAMNB = M HBEAMANT (M = antenna_to_nb of
    LRALPHA/LRBETA1 or LRALPHA2/LRBETA2)."""
    if position == 1:
        mat = antenna_to_nb(pad.LRALPHA, pad.LRBETA1)
    else:
        mat = antenna_to_nb(pad.LRALPHA2, pad.LRBETA2)
    e.VYBEAMNB = mxv(mat, UNITY)
    e.VXBEAMNB = mxv(mat, UNITX)
    e.VZBEAMNB = cross(e.VXBEAMNB, e.VYBEAMNB)
    e.HBEAMNB = mxv(mat, unit(tuple(pad.HBEAMANT)))
    e.LRPOS = position


def initial_state(e, pad, high_gate_passed: bool) -> None:
    """The R12 cells of a run that starts during the descent: XORFLG and READLR as 30KCHK and 35KCHK would
    have left them, after
    high gate (a start in P64 or P66) PSTHIGAT and LPOS2FLG set and the beams of position 2 (HIGATJOB's
    POSGOOD), else position 1 (SETPOS1).  STILBADH/STILBADV 0: the radar has been tracking."""
    e.XORFLG = e.HCALC < pad.ALT_30KFT
    e.READLR = e.HCALC < pad.ALTCRIT_READLR
    e.PSTHIGAT = e.LPOS2FLG = bool(high_gate_passed)
    setpos(e, pad, 2 if high_gate_passed else 1)


def xorchk(e, pad) -> bool:
    """MUNRETRN's 30KCHK (p.869): below 30,000 ft set XOVINFLG and XORFLG (once).  True when it set them."""
    if e.XORFLG or e.HCALC >= pad.ALT_30KFT:
        return False
    e.XOVINFLG = True
    e.XORFLG = True
    return True


def lroff_munretrn(e, pad) -> bool:
    """Luminary 210 LROFF? (SERVICER p.877, every pass once XORFLG is set): H < HLROFF -> LRINH cleared.
    True when it cleared the permit."""
    if e.HCALC < pad.HLROFF and e.LRINH:
        e.LRINH = False
        return True
    return False


def readlr_gate(e, pad) -> bool:
    """Luminary 099's 35KCHK (apollo11.md 3.3): READLR is set once HCALC < ALTCRIT (50,000 ft in the
    table the test uses).  True when the R12 logic runs this pass (READLR set)."""
    if not e.READLR and e.HCALC < pad.ALTCRIT_READLR:
        e.READLR = True
    return e.READLR


def higatchk(e, pad, ttf_s: float | None) -> bool:
    """HIGATCHK (p.869-870): TTF/8 + RPCRTIME > 0 (TTF negative, RPCRTIME in the same units) and
    QSW - UXBXP <= 0 (UXBXP = XNBPIP's x component in SM) -> HIGATASK.  ``ttf_s`` the guidance's TTF (s),
    None when no guidance phase keeps one (the test then fails: BZMF POS1CHK)."""
    if ttf_s is None or ttf_s + pad.RPCRTIME <= 0.0:
        return False
    return pad.RPCRTQSW - e.XNBPIP[0] <= 0.0


def position_ok(e, antenna_position: int | None) -> bool:
    """POS1CHK / POS2CHK (p.870): the antenna discrete (CHAN33 bit 6 / 7) of the expected position.
    ``antenna_position`` the plant's (1, 2, or None while repositioning: neither discrete)."""
    want = 2 if e.PSTHIGAT else 1
    return antenna_position == want


def beam_sm(beam_nb, xnb_rows):
    """A beam vector from NB to SM through the body axes (VXM XNBPIP, or *NBSM* on the matrix of CDUs)."""
    return vxm(beam_nb, xnb_rows)


def delta_h(e) -> float:
    """POSUPDAT (p.877): the radar altitude HMEAS (HBEAM in SM . UNIT/R/, the slant-range vector's
    vertical part; HBEAM points down, HSCAL's sign turns it up) less HCALC: DELTAH, m."""
    hbeam = beam_sm(e.HBEAMNB, (e.XNBPIP, e.YNBPIP, e.ZNBPIP))
    alt = -e.HMEAS * dot(hbeam, e.UNIT_R)
    e.DELTAH = alt - e.HCALC
    return e.DELTAH


def altitude_reasonable(e, pad) -> bool:
    """The DELQFIX test after high gate (p.878): |DELTAH| - (DELQFIX + HCALC/8) < 0 (LM131R1: ABS DSU
    DELQFIX, SL3, DSU HCALC); Luminary 210 p.888 DSU SL2 DSU: DELQFIX + HCALC/4 (LR_H_TEST_DIVISOR).
    INCR LRLCTR either way; passing turns the ALT FAIL lamp bit (HFLSHFLG) off."""
    e.LRLCTR += 1
    ok = abs(e.DELTAH) - (pad.DELQFIX + e.HCALC / pad.LR_H_TEST_DIVISOR) < 0.0
    if ok:
        e.HFLSHFLG = False
    return ok


def hfail(e) -> None:
    """HFAIL (p.883): tracker-fail lamp when LRRCTR != 0 and LRLCTR - LRRCTR < 4 (two bad of the last four);
    LRRCTR := LRLCTR."""
    if e.LRRCTR != 0 and (e.LRLCTR - e.LRRCTR) < 4:
        e.HFLSHFLG = True
    e.LRRCTR = e.LRLCTR


def position_update(e, pad, regravitate: bool = True) -> bool:
    """NOREASN1 .. RUPDATED (p.878-879): with HCALC below 2^14 m and LRHMAX, R1S += DELTAH LRWH (1 -
    H/LRHMAX) UNIT/R/, then (``regravitate``, LM131R1's STCALL GNUR MUNGRAV) GDT1/2 and UNIT/R/ of the new
    R1S; Luminary 210's POSUP stores GNUR without MUNGRAV (p.889).  True when it updated."""
    h = e.HCALC
    if h >= 16384.0 or pad.LRHMAX - h <= 0.0:
        return False
    w = pad.LRWH * (pad.LRHMAX - h) / pad.LRHMAX
    e.R1S = add(e.R1S, scale(e.DELTAH * w, e.UNIT_R))
    if regravitate:
        e.GDT1_2 = mungrav(pad, e.R1S)
        e.UNIT_R = unit(e.R1S)
    return True


def velocity_estimate(e, pad, at_piptime: bool) -> tuple:
    """VELUPDAT's V(EST) (p.879-880): LM131R1 VU = V + KPIP PIPTEM + (LRVTIME - PIPTIME)/1 s GDT/2 + DELVS
    (the velocity at RDGIMS's mid-read time, relative to the surface); Luminary 210 (readings centred on
    PIPTIME, ``at_piptime``) V1S - VSURFACE.  m/s, SM."""
    if at_piptime:
        return sub(e.V1S, cross(e.WM, e.R1S))
    dt_s = (e.LRVTIME - e.PIPTIME) * 0.01
    vu = add(add(e.V, scale(pad.KPIP, e.PIPTEM)), scale(dt_s, e.GDT_2))
    return add(vu, e.DELVS)


def velocity_test(e, pad, at_piptime: bool):
    """VELUPDAT's test (p.880): the beam of VSELECT in SM (LM131R1: *NBSM* on the CDUs RDGIMS read; Luminary
    210: VXM XNBPIP), DELTAV = VMEAS - VU . beam, passing when |DELTAV| < VELBIAS + |VU|/8 (the code's ABVAL
    is of VU, the comment's "ABS(VM)").  INCR LRMCTR.  Returns (passed, DELTAV, beam in SM)."""
    nb = (e.VZBEAMNB, e.VYBEAMNB, e.VXBEAMNB)[e.VSELECT]
    rows = (e.XNBPIP, e.YNBPIP, e.ZNBPIP) if at_piptime else sm_to_nb(e.LRCDU)
    beam = beam_sm(nb, rows)
    vu = velocity_estimate(e, pad, at_piptime)
    dv = e.VMEAS - dot(vu, beam)
    e.LRMCTR += 1
    ok = abs(dv) - (pad.VELBIAS + norm(vu) / 8.0) < 0.0
    if ok:
        e.VFLSHFLG = False
    return ok, dv, beam


def vfail(e) -> None:
    """VFAIL/NOLITE (p.883-884): velocity-fail lamp when LRSCTR != 0 and LRMCTR - LRSCTR < 4; LRSCTR :=
    LRMCTR; a failed Z component (VSELECT 0) sets VXINH (skip the next X update: cross-lobe lock-up)."""
    if e.LRSCTR != 0 and (e.LRMCTR - e.LRSCTR) < 4:
        e.VFLSHFLG = True
    e.LRSCTR = e.LRMCTR
    if e.VSELECT == 0:
        e.VXINH = True


def velocity_update(e, pad, dv: float, beam) -> bool:
    """After a passed test (p.880-882): VXINH set -> clear it, and an X reading (VSELECT 2) is not used;
    LRINH clear -> no update; weight W = LRWVFF in P65-P67 (MODREG > 64), else LRWVF* below LRVF, 0 above
    LRVMAX, LRWV* (1 - V/LRVMAX) between (V = ABVEL); V1S += W DELTAV beam.  True when it updated."""
    if e.VXINH:
        e.VXINH = False
        if e.VSELECT == 2:
            return False
    if not e.LRINH:
        return False
    v = e.ABVEL
    axis = ("Z", "Y", "X")[e.VSELECT]
    if v - pad.LRVF <= 0.0:
        w = pad[f"LRWVF{axis}"]
    elif pad.LRVMAX - v <= 0.0:
        w = 0.0
    else:
        w = pad[f"LRWV{axis}"] * (pad.LRVMAX - v) / pad.LRVMAX
    if e.MODREG - 64 > 0:
        w = pad.LRWVFF
    e.V1S = add(e.V1S, scale(w * dv, beam))
    return True


def valtchk(e, pad) -> bool:
    """VALTCHK (p.882): READVEL set, or ABVEL below VELREAD_SPEED (then READVEL is set) -> READV, NOVAC
    PRIO32 LRVJOB.  True when the velocity read job is to be started."""
    if e.READVEL:
        return True
    if pad.VELREAD_SPEED - e.ABVEL <= 0.0:
        return False
    e.READVEL = True
    return True


def contserv(e) -> None:
    """CONTSERV (p.870): clear the measurement-made discretes (BITS4-7: RNGEDBIT, VELDABIT)."""
    e.RNGEDBIT = False
    e.VELDABIT = False


def store_altitude(e, reading) -> str:
    """LRHJOB after RADSTALL (p.886-887): bad data (HBAD) -> STILBADH := 2; good with STILBADH > 0 ("data good
    just present: must wait 4 seconds") -> STILBADH - 1; else HMEAS, MKTIME := PIPTIME1, AIG/AMG/AOG :=
    CDUTEMP, RNGEDBIT.  ``reading`` the radar's {"range_m", "good"}.  Returns "stored", "wait" or "bad"."""
    if not reading["good"]:
        e.STILBADH = 2
        return "bad"
    if e.STILBADH > 0:
        e.STILBADH -= 1
        return "wait"
    e.HMEAS = reading["range_m"]
    e.MKTIME = e.PIPTIME1
    e.RNGEDBIT = True
    return "stored"


def next_vselect(vselect: int) -> int:
    """LRVJOB's / ENDLRV's VSELECT sequence (CCS VSELECT, zero -> TWO): 2 -> 1 -> 0 -> 2 (X, Y, Z)."""
    return vselect - 1 if vselect > 0 else 2


def store_velocity(e, reading) -> str:
    """LRVJOB after RADSTALL (p.885-886): as store_altitude with STILBADV, storing VMEAS and VELDABIT; then
    ENDLRV: VSELECT := the beam just read (the read used next_vselect of the old VSELECT)."""
    if not reading["good"]:
        e.STILBADV = 2
        result = "bad"
    elif e.STILBADV > 0:
        e.STILBADV -= 1
        result = "wait"
    else:
        e.VMEAS = reading["vel_mps"]
        e.VELDABIT = True
        result = "stored"
    e.VSELECT = reading["axis"]
    return result


def rdgims(e, time_cs: int, cdus, pipa_counts) -> None:
    """RDGIMS (p.887): LRVTIME := TIME2/TIME1, LRXCDU..LRZCDU := the CDUs, PIPTEM := the PIPA counters
    (read, not zeroed), at about the middle of the velocity read."""
    e.LRVTIME = int(time_cs)
    e.LRCDU = tuple(cdus)
    e.PIPTEM = (int(pipa_counts[0]), int(pipa_counts[1]), int(pipa_counts[2]))



# ---------------------------------------------------------------- the R12 pass in the listing's order
class R12Style:
    """How a revision's R12 runs (manifest features): ``task`` "LRHTASK" (the R10 chain's LRHTASK/LRHJOB,
    LRVJOB from VALTCHK: Luminary 099, 131, LM131R1) or "R12READ" (Luminary 178/210: the R12READ task's
    readings centred on PIPTIME, R12THRU?, POSTST with 511CTR, HIGATCHK after VALTCHK); ``readlr`` the
    Luminary 099 READLR gate; ``lroff`` "none", "NOREASON" (LM131R1: after NOREASON's LRINH test) or
    "MUNRETRN" (Luminary 210: before R12, every pass once XORFLG is set)."""

    __slots__ = ("task", "readlr", "lroff")

    def __init__(self, task: str = "LRHTASK", readlr: bool = False, lroff: str = "NOREASON"):
        if task not in ("LRHTASK", "R12READ") or lroff not in ("none", "NOREASON", "MUNRETRN"):
            raise ValueError(f"unknown R12 style {task!r}/{lroff!r}")
        self.task, self.readlr, self.lroff = task, bool(readlr), lroff

    @classmethod
    def of(cls, feat) -> "R12Style":
        return cls(feat["lr_task"], feat["lr_readlr"], feat["lr_lroff"])


def r12_position_part(e, pad, style: R12Style, discrete: int | None, ttf_s: float | None):
    """MUNRETRN after the LRBYPASS test, through UPDATCHK/POSUPDAT, to VMEASCHK.

    ``discrete`` the antenna position discrete (1, 2 or None), ``ttf_s`` the guidance's TTF or None.
    Returns (pieces, requests, go_on): the cost pieces in order (costs.toml [jobs] names), what the caller
    must do ("HIGATASK": FINDVAC PRIO32 HIGATJOB; "ALARM_511"), and whether the velocity part follows
    (False: the pass went to CONTSERV, whose discretes this function has already cleared)."""
    pieces = ["LR_GATES"]
    requests = []
    if style.readlr and not readlr_gate(e, pad):
        contserv(e)
        return pieces, requests, False
    xorchk(e, pad)
    if style.lroff == "MUNRETRN" and e.XORFLG:
        lroff_munretrn(e, pad)
    if e.NOLRREAD:                                   # R12: repositioning -> CONTSERV
        contserv(e)
        return pieces, requests, False
    if style.task == "R12READ":
        pieces.append("LR_POSTST")
        if discrete is None:                         # POSTST: no single position discrete -> 511?
            if e.CTR511 > 0:
                e.CTR511 -= 1
            elif e.CTR511 == 0:
                requests.append("ALARM_511")
                e.CTR511 = -1                        # -0: bypass the alarm from now on
            contserv(e)
            return pieces, requests, False
        e.CTR511 = 4
        changed = discrete != e.LRPOS
        if changed:
            setpos(e, pad, discrete)                 # LRPOS updated; POSINDEX picks the other beams
            contserv(e)
            return pieces, requests, False
    elif not e.NO511FLG:
        if not e.PSTHIGAT and higatchk(e, pad, ttf_s):
            pieces.append("LR_HIGATASK")
            requests.append("HIGATASK")
            e.PSTHIGAT = e.NOLRREAD = True           # HIGATASK: CS FLGWRD11 MASK PRIO3 ADS (bits 10, 11)
            contserv(e)
            return pieces, requests, False
        if not position_ok(e, discrete):             # LRPOSALM: alarm 511, no update
            requests.append("ALARM_511")
            contserv(e)
            return pieces, requests, False
    if e.RNGEDBIT:                                   # UPDATCHK -> POSUPDAT
        pieces.append("LR_POSUPDAT")
        delta_h(e)
        passed = True
        if e.PSTHIGAT:
            passed = altitude_reasonable(e, pad)
            if not passed:
                hfail(e)
        if passed and e.LRINH:                       # NOREASON
            if style.lroff == "NOREASON":
                pieces.append("LR_LROFF")
                if e.HCALC - pad.HLROFF < 0.0:       # LROFF?: BPL NOREASN1, else CLEAR LRINH
                    e.LRINH = False
                    passed = False
            if passed and position_update(e, pad, regravitate=style.task != "R12READ"):
                pieces.append("LR_POS_INCORP")
    return pieces, requests, True


def r12_velocity_part(e, pad, style: R12Style, ttf_s: float | None):
    """VMEASCHK (after Luminary 210's R12THRU? wait) .. VALTCHK .. CONTSERV.  Returns (pieces, requests):
    "LRVJOB" (NOVAC PRIO32 LRVJOB, VALTCHK's READV) or "HIGATASK" (Luminary 210's HIGATCHK)."""
    pieces, requests = [], []
    at_piptime = style.task == "R12READ"
    if e.VELDABIT:
        pieces.append("LR_VELUPDAT")
        ok, dv, beam = velocity_test(e, pad, at_piptime)
        if not ok:
            vfail(e)
        elif velocity_update(e, pad, dv, beam):
            pieces.append("LR_VEL_INCORP")
    if style.task == "R12READ":
        if not e.PSTHIGAT and higatchk(e, pad, ttf_s):
            pieces.append("LR_HIGATASK")
            requests.append("HIGATASK")
            e.PSTHIGAT = e.NOLRREAD = True
    else:
        pieces.append("LR_VALTCHK")
        if valtchk(e, pad):
            requests.append("LRVJOB")
    pieces.append("LR_CONTSERV")
    contserv(e)
    return pieces, requests


__all__ += ["R12Style", "r12_position_part", "r12_velocity_part"]
