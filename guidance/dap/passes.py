"""One DAP pass (T5RUPT, 100 ms), one T6RUPT, and the interface routines guidance and the crew use.

The pass follows the listing's order (P-AXIS_RCS_AUTOPILOT PAXIS pp.1413-1433, DAPIDLER_PROGRAM pp.1402-1412,
Q,R-AXES_RCS_AUTOPILOT pp.1434-1451, TRIM_GIMBAL_CONTROL_SYSTEM pp.1464-1476, KALMAN_FILTER pp.1462-1463):

  inhibited front end: T5 lead-in, PAXIS (overrun test -> BAILOUT 32000), CHEKBITS (mode switch, IMU,
  ALTDSPLY: NEEDLER or the error loading on alternate passes, CHEKMORE), CDU sample, CDUD ramp, PAXFILT
  (ACDT+C12 if CALLGMBL), jask set-up;
  jask: RATELOOP/ROTORQUE/BACKP/WORKTIME (estimator), PRETIMCK, P skip or CHKVISFZ + state logic
  (+ DETENTCK when XOVINHIB is clear, i.e. P66, or in attitude hold), PURGENCY (CALCPERR, TJETLAW, P jets),
  QRAXIS (EDOTQ/R, QERRCALC), Q,RORGTS: GTS, or TRYGTS -> GTS / CHKINGTS (TIMEGMBL) -> RCS, RCS U,V law
  (V then U: skip test, TJETLAW, DOROTAT), CLOSEOUT/ENDJASK.

Simplifications (documented, not tuned): the pass is computed at one instant, so TIME6 does not count down
between the JTLST insertions of one pass (the caller gives TIME6 as it reads at the pass, ``PassInputs.time6``);
the live CDU re-reads of CALCPERR/QERRCALC use ``PassInputs.cdu_late`` (default: the T5RUPT sample); manual
rate command (stick out of detent), minimum-impulse mode, translation, docked and ascent paths are not modelled
(the stick is in detent, PULSES and OURRCBIT are clear).
"""
from __future__ import annotations

from math import pi
from typing import NamedTuple

from .accs import one_over_accs
from .constants import C
from .estimator import estimate, gpmatrix
from .gts import GIMBAL_BITS, acdt_c12, drive_of_channel12, gts_law, pretimck, timegmbl
from .rcs import dorotat, jetsoff, p_jet_count, pjetslec, write_axis
from .state import POSMAX, DapState, cdu_difference, cdu_to_rad, fresh_start, startdap as _startdap_state
from .t6 import P_INDEX, U_INDEX, V_INDEX, pending_events, t6job
from .tjetlaw import tjetlaw

__all__ = ["PassInputs", "PassResult", "JetProgram", "GimbalCommand", "T6Result", "dap_pass", "t6rupt",
           "startdap", "fresh_start", "restart", "load_findcduw", "desired_angles", "stoprate", "zatteror",
           "set_deadband",
           "pflitedb", "allcoast", "p42ign", "one_over_accs", "DEADBANDS", "MS100_COUNTS"]

MS100_COUNTS = 10
"""PAXIS/SETTIME5: MS100 = oct 37766 = 16374, 10 TIME5 counts (10 ms) to overflow: 100 ms."""
_CDU_LSB = pi / 16384.0
_FOUR_DEG = -C.P4JET_FIREFCT_RAD   # 4 deg (P-AXIS -FOURDEG), rad
DEADBANDS = {
    "P63": C.POWERDB_RAD,      # PFLITEDB at P63 ignition: 1.0 deg
    "P64": C.P64DB_RAD,        # STARTP64: DB := P64DB = NARROWDB, 0.2994 deg (P66 keeps it)
    "P66": C.P64DB_RAD,
    "MAX": C.MAXDB_RAD,        # fresh start / SETMAXDB: 5 deg
    "MIN": C.P64DB_RAD,        # SETMINDB: NARROWDB
}


class PassInputs(NamedTuple):
    """What one T5RUPT pass reads from outside the DAP erasable.

    cdu: CDUX, CDUY, CDUZ counts (two's complement at pi, 0..32767) as PAXIS samples them.
    cdu_late: the CDUs as CALCPERR/QERRCALC read them later in the jask (None: same as cdu).
    m_matrix: (M11, M21, M22, M31, M32) as T4RUPT's GPMATRIX last left them (None: computed from cdu).
    command: a FINDCDUW output (object with delcdu, omegad, lag in rad, rad/s, rad; delcdu ADDED to CDUD per
      pass, guidance.findcduw.FindcduwResult) loaded before this pass, as load_findcduw does; None: the DAP
      keeps its current increments (they persist until the next FINDCDUW or STOPRATE).
    mode: channel 31 bits 13-14, "AUTO", "ATT_HOLD" or "OFF".
    pgncs_control: channel 30 bit 10 (PGNCS has control).  imu_usable: IMODES33 bit 6 clear.
    loscalar: LOSCALAR (channel 4, the scaler counting at 3,200 Hz) as read by DOSKIP: its bit 1 picks the
      one jet of a U/V minimum impulse (0: the -X member, 1: the +X member).
    time6: the TIME6 register as it reads at this pass (the pending T6RUPT is time6 + 1 counts away);
      None when none is pending (or to keep the value the last pass left).
    jask_in_progress: the previous pass's jask has not reached ENDJASK (DAPZRUPT > 0): BAILOUT 32000.
    """
    cdu: tuple
    cdu_late: tuple | None = None
    m_matrix: tuple | None = None
    command: object | None = None
    mode: str = "AUTO"
    pgncs_control: bool = True
    imu_usable: bool = True
    loscalar: int = 0
    time6: int | None = None
    jask_in_progress: bool = False


class JetProgram(NamedTuple):
    """The RCS jets after a pass.

    channel5, channel6: the words the pass left written (the plant's jets from now on).
    time6: the value in TIME6 (counts of 0.625 ms) after the pass, None if no T6RUPT is pending (POSMAX).
      The hardware decrements it at 1600 Hz: n DINCs take n to -0, the next one raises T6RUPT, so the
      T6RUPT comes n + 1 counts after TIME6 = n is loaded (T6-RUPT_PROGRAMS p.1395 conventions).
    events: ((counts from the TURNON, channel5, channel6), ...): what each pending T6RUPT will write, in
      order (run t6rupt at each for the real words, the re-armed TIME6 and the costs).
    turnon_segment: index in PassResult.segments of the segment whose JTLST (re)loaded TIME6 and enabled
      it, or None (TIME6 left as it was).
    writes: ((segment index, channel5, channel6), ...): each channel 5/6 write of the pass, in order, with
      the index in PassResult.segments of the segment that made it (the jets change at that point).
    """
    channel5: int
    channel6: int
    time6: int | None
    events: tuple
    turnon_segment: int | None
    writes: tuple = ()


class GimbalCommand(NamedTuple):
    """Trim-gimbal drives after a pass: drive (Q, R), each +1 (channel 12 bit 10 / bit 12, +pitch/+roll bell
    motion), -1 (bit 9 / bit 11) or 0; timer (QGIMTIMR, RGIMTIMR) in passes before PRETIMCK stops a drive
    (None: inactive); channel12: bits 9-12 as written."""
    drive: tuple
    timer: tuple
    channel12: int


class PassResult(NamedTuple):
    """One T5RUPT pass.

    kind: "PAXIS" (a DAP pass), "DAPIDLER", "STARTDAP" (the idler started the DAP), "SHUTDOWN" (CHEKBITS
      stopped it), "BAILOUT" (overrun).
    front: cost segments of the inhibited front end (interrupt level), in order.
    segments: cost segments of the jask (interrupts enabled, ahead of every job), in order; () if none.
    jets, gimbal: the actuator commands; gts: this pass ran the GTS law for Q,R.
    t5_rephase: TIME5 := MS100 (TS: next T5RUPT 100 ms from now) instead of PAXIS's ADS (100 ms after the
      previous overflow).
    novac: ((job name, priority), ...) jobs the pass starts (DAPIDLER's 1/ACCSET at PRIO 27).
    alarms: alarm codes; bailout: 0o32000 on an overrun (the caller performs the software restart and then
      calls restart(state)).
    """
    kind: str
    front: tuple
    segments: tuple
    jets: JetProgram
    gimbal: GimbalCommand
    gts: bool
    t5_rephase: bool
    novac: tuple = ()
    alarms: tuple = ()
    bailout: int | None = None


class T6Result(NamedTuple):
    """One T6RUPT: its cost segments, the channel words after it, TIME6 counts to the next T6RUPT (None: the
    list is empty and TIME6 = POSMAX), and the axis index it served (0 P, 4 U, 13 V)."""
    segments: tuple
    channel5: int
    channel6: int
    next_counts: int | None
    index: int


# ----------------------------------------------------------------------------------------------------------
# interface routines (called by guidance jobs and programs, not by the pass)

def load_findcduw(state: DapState, command) -> None:
    """FINDCDUW's writes (under INHINT): DELCDUX/Y/Z (stored as the LGC does, the negative of the per-pass
    increment, in CDU counts, nearest count: estimated), OMEGAPD/QD/RD and DELPEROR/QEROR/REROR."""
    state.delcdu = [-int(round(d / _CDU_LSB)) for d in command.delcdu]
    state.omegad = [float(w) for w in command.omegad]
    state.lag = [float(x) for x in command.lag]


def desired_angles(state: DapState) -> tuple:
    """CDUXD, CDUYD, CDUZD as angles (rad, -pi..pi): the DAP's desired gimbal angles now."""
    return tuple(cdu_to_rad(cdu_difference(c, 0)) for c in state.cdud)


def stoprate(state: DapState) -> None:
    """STOPRATE (DAP_INTERFACE_SUBROUTINES): OMEGAxD, DELCDUx and DELxEROR := 0 (CDUD then stays put)."""
    state.delcdu = [0, 0, 0]
    state.omegad = [0.0, 0.0, 0.0]
    state.lag = [0.0, 0.0, 0.0]


def zatteror(state: DapState, cdu) -> None:
    """ZATTEROR: CDUxD := CDUx, then STOPRATE."""
    state.cdud = [int(c) % 32768 for c in cdu]
    stoprate(state)


def set_deadband(state: DapState, phase: str) -> tuple:
    """DB := the phase's deadband (DEADBANDS); it takes effect at the next 1/ACCS.  Returns the NOVAC the
    listing makes (RESTORDB/SETMAXDB/SETMINDB NOVAC 1/ACCJOB at PRIO 27; STARTP64 just stores DB: ())."""
    try:
        state.db = DEADBANDS[phase]
    except KeyError:
        raise ValueError(f"unknown deadband phase {phase!r}; one of {sorted(DEADBANDS)}") from None
    return () if phase in ("P64", "P66") else (("1/ACCJOB", 27),)


def pflitedb(state: DapState, cdu) -> tuple:
    """PFLITEDB (P63SPOT2, before ignition): ZATTEROR, DB := POWERDB (1.0 deg), NOVAC 1/ACCJOB PRIO 27."""
    zatteror(state, cdu)
    state.db = C.POWERDB_RAD
    return (("1/ACCJOB", 27),)


def p42ign(state: DapState) -> None:
    """P42IGN (also taken by P63 at ignition): DRIFTBIT := 0, powered-flight switching curves."""
    state.driftbit = False


def allcoast(state: DapState) -> tuple:
    """ALLCOAST (engine off): STOPRATE, AOS/ALPHA/AOSTERM := 0, DRIFTBIT := 1, RESTORDB (NOVAC 1/ACCJOB)."""
    stoprate(state)
    state.aos = [0.0, 0.0]
    state.alpha = [0.0, 0.0]
    state.aosterm = [0.0, 0.0]
    state.driftbit = True
    return (("1/ACCJOB", 27),)


def startdap(state: DapState, cdu) -> DapState:
    """STARTDAP (DAPIDLER p.1403) on the current CDUs: see state.startdap; TIME5 := MS100."""
    return _startdap_state(state, cdu)


def restart(state: DapState) -> DapState:
    """The DAP part of a software restart (STARTSB1): T5ADR := DAPIDLER, ACCSOKAY and RCSFLAGS bit 13
    cleared (the next DAPIDLER pass NOVACs 1/ACCSET); the caller sets TIME5 to POSMAX - 3 (30 ms)."""
    state.t5adr = "DAPIDLER"
    state.accsokay = False
    state.idler_job_requested = False
    state.jask_in_progress = False
    return state


# ----------------------------------------------------------------------------------------------------------
# the pass

class _Channels:
    """The words write_axis reads and writes (channels 5 and 6, NEXTP/U/V): a shadow of the DapState in which
    _jet_program plays the pending T6RUPT writes forward."""

    __slots__ = ("channel5", "channel6", "nextp", "nextu", "nextv")

    def __init__(self, state: DapState):
        self.channel5, self.channel6 = state.channel5, state.channel6
        self.nextp, self.nextu, self.nextv = state.nextp, state.nextu, state.nextv


def _jet_program(state: DapState, turnon_segment: int | None, writes=()) -> JetProgram:
    events = []
    pending = pending_events(state.t6)
    if pending:
        shadow = _Channels(state)
        for counts, index in pending:
            write_axis(shadow, index)
            events.append((counts, shadow.channel5, shadow.channel6))
    time6 = None if state.t6.time6 == POSMAX else state.t6.time6
    return JetProgram(state.channel5, state.channel6, time6, tuple(events), turnon_segment, tuple(writes))


def _gimbal(state: DapState) -> GimbalCommand:
    timer = tuple(t if t >= 0 else None for t in state.gimbal_timer)
    return GimbalCommand(drive_of_channel12(state.channel12), timer, state.channel12 & GIMBAL_BITS)


def _result(state, kind, front, segments, gts, rephase, turnon=None, novac=(), alarms=(), bailout=None,
            writes=()):
    return PassResult(kind, tuple(front), tuple(segments), _jet_program(state, turnon, writes), _gimbal(state),
                      gts, rephase, tuple(novac), tuple(alarms), bailout)


def _errors(state: DapState, cdu, p: bool = True, qr: bool = True) -> None:
    """CALCPERR (p) and QERRCALC (qr) on the given CDUs: PERROR, QERROR, RERROR (rad) with the lag angles."""
    m11, m21, m22, m31, m32 = state.m_matrix
    dy = cdu_to_rad(cdu_difference(cdu[1], state.cdud[1]))
    if p:
        dx = cdu_to_rad(cdu_difference(cdu[0], state.cdud[0]))
        state.errors[0] = m11 * dy + dx + state.lag[0]
    if qr:
        dz = cdu_to_rad(cdu_difference(cdu[2], state.cdud[2]))
        state.errors[1] = m21 * dy + m22 * dz + state.lag[1]
        state.errors[2] = m31 * dy + m32 * dz + state.lag[2]


def _shutdown(state: DapState) -> None:
    """SHUTDOWN: T5ADR := DAPIDLER, NEXTs := 0, channels 5 and 6 := 0, channel 12 bits 9-12 := 0."""
    state.t5adr = "DAPIDLER"
    state.nextp = state.nextu = state.nextv = 0
    state.channel5 = 0
    state.channel6 = 0
    state.channel12 &= ~GIMBAL_BITS


def _chekbits(state: DapState, inputs: PassInputs, front: list, cdu) -> bool:
    """CHEKBITS/ALTDSPLY/CHEKMORE.  Appends the front segments; True if the DAP may stay on."""
    if inputs.mode == "OFF":
        _errors(state, cdu)
        front += ["CHEKBITS_OFF", "MOREIDLE"]
        return False
    if not inputs.imu_usable:
        state.needle_init = 4                         # RCSFLAGS bit 3: re-initialise the needles
        front.append("CHEKBITS_IMU")
        return False
    front += ["CHEKBITS", "ALTDSPLY"]
    state.dsplyalt = not state.dsplyalt
    if state.dsplyalt:
        if state.needle_init == 4:
            state.needle_init = 2
            front.append("NEEDLER_INIT")
        elif state.needle_init == 2:
            state.needle_init = 0
            front.append("NEEDLER_ENABLE")
        else:
            front.append("NEEDLER")
    else:
        state.ak = [-state.errors[0], -state.errors[1], -state.errors[2]]
        front.append("ALTDSPLY_ERRORS")
    front.append("CHEKMORE")
    if not inputs.pgncs_control:
        _errors(state, cdu)
        front.append("MOREIDLE")
        return False
    return True


def _dapidler(state: DapState, inputs: PassInputs) -> PassResult:
    front = ["T5_LEADIN", "DAPIDLER_ENTRY"]
    novac = ()
    if not state.idler_job_requested:
        state.idler_job_requested = True
        novac = (("1/ACCSET", 27),)
        front.append("DAPIDLER_NOVAC")
    cdu = inputs.cdu_late if inputs.cdu_late is not None else inputs.cdu
    on = _chekbits(state, inputs, front, cdu)
    if not on:
        _shutdown(state)
        front.append("SHUTDOWN")
        return _result(state, "DAPIDLER", front, (), False, True, novac=novac)
    if not state.accsokay:
        _errors(state, cdu)
        front += ["DAPIDLER_WAIT", "MOREIDLE", "SHUTDOWN"]
        _shutdown(state)
        return _result(state, "DAPIDLER", front, (), False, True, novac=novac)
    startdap(state, inputs.cdu)
    front.append("STARTDAP")
    return _result(state, "STARTDAP", front, (), False, True, novac=novac)


def dap_pass(state: DapState, inputs: PassInputs) -> PassResult:
    """One T5RUPT: PAXIS (T5ADR = PAXIS) or DAPIDLER.  Mutates state; returns the pass's costed path and
    actuator commands."""
    if inputs.command is not None:
        load_findcduw(state, inputs.command)
    if inputs.time6 is not None and state.t6.time6 != POSMAX:
        state.t6.time6 = int(inputs.time6)
    state.m_matrix = tuple(inputs.m_matrix) if inputs.m_matrix is not None else gpmatrix(inputs.cdu)
    if state.t5adr != "PAXIS":
        return _dapidler(state, inputs)
    cdu_late = inputs.cdu_late if inputs.cdu_late is not None else inputs.cdu
    front = ["T5_LEADIN", "PAXIS_ENTRY"]
    if inputs.jask_in_progress:
        front.append("PAXIS_BAILOUT")
        return _result(state, "BAILOUT", front, (), False, False, alarms=(0o32000,), bailout=0o32000)
    if not _chekbits(state, inputs, front, cdu_late):
        _shutdown(state)
        front.append("SHUTDOWN")
        return _result(state, "SHUTDOWN", front, (), False, True)
    # CDU sample and the CDUD ramp (CDUxD := CDUxD - DELCDUx), manual timers
    state.sample = [int(c) % 32768 for c in inputs.cdu]
    state.cdud = [(d - inc) % 32768 for d, inc in zip(state.cdud, state.delcdu)]
    front.append("CDU_SAMPLE_RAMP")
    if state.callgmbl:
        acdt_c12(state)
        front.append("ACDT_C12")
    front.append("PAXFILT")
    state.jask_in_progress = True
    segments: list = []
    alarms: list = []
    writes: list = []
    turnon = None

    # --- estimator
    est = estimate(state, state.m_matrix)
    segments.extend(est.path)
    # --- PRETIMCK, jet counters, P skip
    segments.append("PRETIMCK")
    segments.extend(pretimck(state))
    if not state.paxis_run:
        state.paxis_run = True
        segments.append("SKIPPAXS")
    else:
        segments.append("CHKVISFZ")                   # no translation: NEXTP := 0
        state.nextp = 0
        segments.append("STATE_LOGIC")
        if inputs.mode != "AUTO" or not state.xovinhib:
            segments.append("DETENTCK")               # P66 (XOVINHIB clear) or attitude hold: stick in detent
        # PURGENCY
        _errors(state, cdu_late, qr=False)
        state.edot[0] = state.omega[0] - state.omegad[0]
        segments.append("PURGENCY")
        law = tjetlaw(state.errors[0], state.edot[0], state.block.p, state.block.flat, state.block.zone3lim,
                      state.tj[0], sensetyp=0)
        state.tj[0] = law.tj
        state.firefct_p = law.firefct
        state.last_zones["P"] = law.zone
        segments.append(law.segment)
        if law.negedot:
            segments.append("TJETLAW_NEGEDOT")
        numbert = p_jet_count(state, law.tj, law.firefct, _FOUR_DEG)
        if numbert is None:
            segments.extend(jetsoff(state))
        else:
            segs, al, on = pjetslec(state, numbert)
            segments.extend(segs)
            alarms.extend(al)
            if on:
                turnon = len(segments) - len(segs)
        writes.append((len(segments) - 1, state.channel5, state.channel6))
    # --- QRAXIS
    state.edot[2] = _limit(state.omega[2] - state.omegad[2])
    state.edot[1] = _limit(state.omega[1] - state.omegad[1])
    _errors(state, cdu_late, p=False)                 # QERRCALC (CALLQERR: AUTO, or not in rate command)
    segments.append("QRAXIS")
    gts = False
    if state.cotroler > 0:
        rcs = False
        gts = True
    elif state.cotroler == 0:
        if state.useqrjts:
            rcs = True
            segments.append("TRYGTS_USEJETS")
        elif state.allowgts <= 0:
            rcs = True
            segments.append("TRYGTS_NOTALLOWED")
        elif state.channel5 == 0:
            rcs, gts = False, True
            segments.append("TRYGTS_GTS")
        else:
            rcs = True
            segments.append("TRYGTS_JETSON")
            if state.ingts > 0:                       # CHKINGTS: GTS was in control, jets now on
                timegmbl(state)
                segments.append("CHKINGTS_TIMEGMBL")
                state.ingts = 0
    else:
        rcs = True
    if gts:
        segments.extend(gts_law(state))
    if rcs:
        segs, al, on, uv_writes = _rcs_uv(state, inputs)
        if on is not None:
            turnon = len(segments) + on
        writes.extend((len(segments) + i, c5, c6) for i, c5, c6 in uv_writes)
        segments.extend(segs)
        alarms.extend(al)
    segments.append("CLOSEOUT")
    state.jask_in_progress = False                    # ENDJASK: DAPZRUPT := NEGMAX
    return _result(state, "PAXIS", front, segments, gts, False, turnon=turnon, alarms=alarms, writes=writes)


def _limit(x: float) -> float:
    """A rate word's POSMAX/NEGMAX limit at pi/4 rad/s (OVERSUB, ROT-TOUV overflow)."""
    lim = C.RATE_LIMIT_RADPS
    return lim if x > lim else (-lim if x < -lim else x)


def _limit_pi(x: float) -> float:
    """ROT-TOUV's overflow limit for an angle at pi."""
    return pi if x > pi else (-pi if x < -pi else x)


def _rcs_uv(state: DapState, inputs: PassInputs):
    """RCS: the Q,R law in U,V.  Returns (segments, alarms, index of the segment that turned TIME6 on,
    ((segment index, channel5, channel6), ...) of its channel writes)."""
    b = state.block
    state.cotroler = 0
    segs = ["RCS_QR"]
    alarms = []
    writes = []
    turnon = None
    cq, cr = b.coeffq, b.coeffr
    eq, er = state.edot[1], state.edot[2]
    state.uv_rates = [_limit(-cq * eq + cr * er), _limit(cq * eq + cr * er)]   # OMEGAU, OMEGAV
    state.nextu = state.nextv = 0                     # SENSEGET: no X translation, no ullage
    state.sensetyp = 0                                # DPS burn (APS would give 2)
    if inputs.mode != "AUTO":                         # CHEKSTIK: attitude hold, stick in detent
        state.ingts = 0
        state.cotroler = -1
        segs.append("CHEKSTIK")
    qe, re = state.errors[1], state.errors[2]
    state.uv_errors = [_limit_pi(-cq * qe + cr * re), _limit_pi(cq * qe + cr * re)]   # UERROR, VERROR (STILLRCS)
    for axis, name in ((2, "V"), (1, "U")):           # TJLAW: V first (AXISCTR 1), then U
        k = axis - 1
        if state.skip[k] == 0:
            state.skip[k] = 4
            segs.append("UV_SKIPPED")
            continue
        law = tjetlaw(state.uv_errors[k], state.uv_rates[k], b.v if axis == 2 else b.u, b.flat, b.zone3lim,
                      state.tj[axis], sensetyp=state.sensetyp)
        state.tj[axis] = law.tj
        state.last_zones[name] = law.zone
        segs.append("UV_AXIS")
        segs.append(law.segment)
        if law.negedot:
            segs.append("TJETLAW_NEGEDOT")
        if state.snuffbit and not state.apsflag and not state.driftbit:
            state.tj[1] = state.tj[2] = 0             # XTRANS: no U,V control
            write_axis(state, U_INDEX)
            write_axis(state, V_INDEX)
            state.skip = [4, 4]
            segs.append("XTRANS")
            writes.append((len(segs) - 1, state.channel5, state.channel6))
            break
        s2, al, on = dorotat(state, axis, law.numbert, inputs.loscalar)
        if on:
            turnon = len(segs)
        segs.extend(s2)
        alarms.extend(al)
        writes.append((len(segs) - len(s2), state.channel5, state.channel6))
    return segs, alarms, turnon, writes


def t6rupt(state: DapState) -> T6Result:
    """One T6RUPT (T6 lead-in, DOT6RUPT, T6JOBCHK, T6JOB): shift the jet list, re-arm TIME6 or leave it
    POSMAX, and write the due axis's NEXTP/NEXTU/NEXTV."""
    if state.t6.time6 == POSMAX:
        raise ValueError("t6rupt: no T6RUPT is pending (TIME6 = POSMAX)")
    index = t6job(state.t6)
    write_axis(state, index)
    rearm = state.t6.time6 != POSMAX
    name = {P_INDEX: "P", U_INDEX: "U", V_INDEX: "V"}[index]
    segments = ("T6RUPT_REARM_" + name,) if rearm else ("T6RUPT_" + name,)
    return T6Result(segments, state.channel5, state.channel6, state.t6.time6 if rearm else None, index)
