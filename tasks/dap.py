"""T5RUPT and T6RUPT: the DAP every 100 ms and its jet timer, on the machine.

Two DAPs exist, chosen by the scenario (tloss/scenario.py [options] attitude):

- ``"rigidbody"``: the LM131R1 DAP (guidance/dap/, pure mathematics) on the rigid-body plant.  Each T5RUPT
  computes one pass with ``guidance.dap.dap_pass`` from the CDUs as PAXIS samples them (plus the open-loop
  validation offset, guidance/plant/disturbance.py, when the scenario has one) and charges exactly the MCT
  of the path the code took: the ``front`` segments at interrupt level (inhibited), then ``JASK_OP`` and the
  ``segments`` as the jask (interruptible, ahead of every job), each segment's MCT from costs.toml [dap].
  The RCS channels are written at the end of each segment that writes them (``JetProgram.writes``: WRITEP,
  WRITEU, WRITEV), TIME6 armed (``Machine.arm_t6``) at the end of the segment whose JTLST turned it on
  (``JetProgram.turnon_segment``); the trim-gimbal bits of channel 12 after the front end when PAXFILT ran
  ACDT+C12, else at the end of the jask.  Each T6RUPT runs
  ``guidance.dap.t6rupt`` (T6JOB: the due axis's channel write, TIME6 re-armed for the next event) and costs
  its segment.  DAPIDLER's NOVAC of 1/ACCSET (PRIO 27) is a real job (``accset``); SERVICER's 1/ACCS every
  2 s is job work in SERVICER (``servicer_accs``, called from jobs/servicer.py).
  Overrun: a T5RUPT that finds the previous pass's jask still running is PAXIS's CCS DAPZRUPT -> BAILOUT
  OCT 32000 (P-AXIS_RCS_AUTOPILOT p.1413); the machine raises it when it takes the T5 request
  (executive/processor.py), and the restart hook (``restart``) puts the DAP on DAPIDLER (STARTSB1).
  Simplifications: the pass is computed at its T5RUPT instant (guidance/dap/passes.py says what that
  implies), its writes then happen at their segments' ends; the T5 period is the machine's fixed, phase-
  locked one, so DAPIDLER's re-phasing of TIME5 (TS instead of ADS) is not modelled; the ~25 MCT of lead-in
  and PAXIS before BAILOUT 32000 are not charged.

- ``"approximation"``: the former stand-in, exactly as before (front end 256 MCT, then 1,966 / 1,784-MCT
  passes alternating, the plant's approximate attitude tracker).
"""
from __future__ import annotations

from executive import ops
from executive.clock import TICKS_PER_TIME6, ms_to_ticks
from executive.ops import W
from guidance import dap as gdap
from guidance.dap.state import POSMAX, cdu_to_rad, rad_to_cdu

__all__ = ["t5rupt", "t6rupt_handler", "register", "Dap", "initial_state", "servicer_accs", "accset",
           "LOSCALAR_TICKS"]

LOSCALAR_TICKS = 320
"""LOSCALAR (channel 4) counts the 3200-Hz scaler: one count every 320 ticks (bit 1 picks the U/V
minimum-impulse jet, Q,R-AXES DOSKIP)."""
_T6_AXIS = {0: "P", 4: "U", 13: "V"}


def initial_state(cdu_counts, mass_kg: float, thrust_n: float, phase: str = "P66",
                  deadband_rad: float | None = None):
    """The DAP erasable at the start of a run in powered descent: fresh start, P63's ignition (P42IGN:
    powered-flight curves), the phase's deadband (P63 1.0 deg via PFLITEDB; P64/P66 0.3 deg, STARTP64's
    P64DB, which P66 keeps; or ``deadband_rad``), XOVINHIB clear in P66, the DAP running (STARTDAP on the
    current CDUs) and one 1/ACCS done with the gimbal usable (SERVICER's USEGTS in a DPS burn)."""
    st = gdap.fresh_start()
    gdap.p42ign(st)
    gdap.set_deadband(st, phase)
    if deadband_rad is not None:
        st.db = float(deadband_rad)
    st.xovinhib = phase != "P66"
    gdap.startdap(st, list(cdu_counts))
    gdap.one_over_accs(st, mass_kg, thrust_n, useqrjts=False)
    return st


class Dap:
    """The LM131R1 DAP on one machine: its erasable (``state``) and the LGC's I/O around it (CDU reads with
    the optional validation offset, channels 5, 6 and 12 to the plant, TIME6)."""

    def __init__(self, m, fp, state, cdu_offset=None):
        self.m = m
        self.fp = fp
        self.state = state
        self.cdu_offset = cdu_offset
        costs = m.costs
        self._ticks = {s: costs.ticks("dap", s) for s in gdap.SEGMENTS}
        self._mct = {s: costs("dap", s) for s in gdap.SEGMENTS}
        self.ch5 = self.ch6 = 0             # what the plant was last given
        self.drive = (0, 0)
        self.t6_request = None              # tick at which the pending T6RUPT is requested
        self._offset_cell = ms_to_ticks(cdu_offset.update_s * 1000.0) if cdu_offset is not None else 0

    # ------------------------------------------------------------------ costs
    def ticks(self, segments) -> int:
        return sum(map(self._ticks.__getitem__, segments))

    def mct(self, segments) -> int:
        return sum(map(self._mct.__getitem__, segments))

    # ------------------------------------------------------------------ inputs
    def cdu_counts(self) -> tuple:
        """CDUX, CDUY, CDUZ as the DAP reads them now: the plant's CDUs plus the validation offset."""
        g = self.fp.vehicle.cdus()
        c = [rad_to_cdu(a) for a in g]
        off = self.cdu_offset
        if off is not None:
            k = self.m.env.now // self._offset_cell
            o = off.counts(k)
            c = [(c[0] + o[0]) % 32768, (c[1] + o[1]) % 32768, (c[2] + o[2]) % 32768]
        return tuple(c)

    def time6(self):
        """TIME6 as it reads now: the counts still to go before it reaches -0; 0 (-0) while a T6RUPT is
        requested and not yet served; None when TIME6 is stopped."""
        m = self.m
        t = m.t6_at
        if t is None:
            return 0 if "T6" in m.pending or (m.rupt is not None and m.rupt.vector == "T6") else None
        remaining = (t - m.env.now + TICKS_PER_TIME6 - 1) // TICKS_PER_TIME6   # pulses in (now, t]
        return max(remaining - 1, 0)

    def mode(self) -> str:
        return "ATT_HOLD" if self.fp.vehicle.crew["attitude_hold"] else "AUTO"

    # ------------------------------------------------------------------ outputs
    def write_jets(self, ch5: int, ch6: int, by: str) -> None:
        if ch5 == self.ch5 and ch6 == self.ch6:
            return
        self.fp.vehicle.write_jets(ch5, ch6)
        self.ch5, self.ch6 = ch5, ch6
        m = self.m
        m.trace.emit(m.env.now, "jets", by, ch5, ch6, by)

    def write_gimbal(self, drive: tuple, channel12: int) -> None:
        """Channel 12's trim-gimbal bits 9-12 now (``drive`` = (Q, R), each -1, 0 or +1)."""
        if drive == self.drive:
            return
        self.fp.vehicle.write_channel12(channel12)
        self.drive = drive
        m = self.m
        m.trace.emit(m.env.now, "gimbal", "CH12", drive[0], drive[1])

    def arm_t6(self, counts: int) -> None:
        self.t6_request = self.m.arm_t6(counts)

    # ------------------------------------------------------------------ flight-program interface
    def cdud(self) -> tuple:
        """CDUXD, CDUYD, CDUZD (rad), what FINDCDUW reads."""
        return tuple(cdu_to_rad(((c + 16384) % 32768) - 16384) for c in self.state.cdud)

    def load(self, cmd) -> None:
        if cmd is None:
            return
        if getattr(cmd, "stoprate", False):
            gdap.stoprate(self.state)
        else:
            gdap.load_findcduw(self.state, cmd)

    def stoprate(self) -> None:
        gdap.stoprate(self.state)

    def idle(self, flag: bool) -> None:
        """P66 after touchdown (and a restart) sets T5ADR := DAPIDLER."""
        if flag:
            self.state.t5adr = "DAPIDLER"


def _touchdown(m, fp) -> None:
    td = fp.vehicle.touchdown
    if td is not None and not fp.touchdown_seen:
        fp.touchdown_seen = True
        m.trace.emit(m.env.now, "touchdown", "LM", td["vz_mps"], td["vh_mps"], td["tilt_deg"])


def _paxis(m, fp):
    """One T5RUPT of the LM131R1 DAP (PAXIS or DAPIDLER)."""
    d = fp.dap
    entry = m.env.now
    cdu = d.cdu_counts()
    mode = "ATT_HOLD" if fp.vehicle.crew["attitude_hold"] else "AUTO"          # d.mode() written out
    inputs = gdap.PassInputs(cdu=cdu, mode=mode, loscalar=(entry // LOSCALAR_TICKS) & 0o37777, time6=d.time6())
    res = gdap.dap_pass(d.state, inputs)
    front = res.front
    yield (W, d.ticks(front), 0)
    _touchdown(m, fp)
    for name, prio in res.novac:                  # DAPIDLER: NOVAC 1/ACCSET (interrupt level, INHINT kept)
        yield from m.novac(prio, name)
    jets, gimbal = res.jets, res.gimbal
    if "ACDT_C12" in front:
        d.write_gimbal(gimbal.drive, gimbal.channel12)
    segs = res.segments
    if not segs:                                  # DAPIDLER, STARTDAP, SHUTDOWN: no jask
        d.write_jets(jets.channel5, jets.channel6, "OFF")
        d.write_gimbal(gimbal.drive, gimbal.channel12)
        return
    yield ops.JASK_OP
    # the jask up to each channel 5/6 write (WRITEP / WRITEU / WRITEV) and the JTLST that turned TIME6 on,
    # each at the end of the segment that made it; then the rest of the jask
    actions = {}
    for k, ch5, ch6 in jets.writes:
        actions.setdefault(k, []).append((ch5, ch6))
    turnon = jets.turnon_segment
    if turnon is not None:
        actions.setdefault(turnon, [])
    done = 0
    for k in sorted(actions):
        yield (W, d.ticks(segs[done:k + 1]), 0)
        done = k + 1
        for ch5, ch6 in actions[k]:
            d.write_jets(ch5, ch6, "PAXIS")
        if k == turnon:
            d.arm_t6(jets.time6)
    yield (W, d.ticks(segs[done:]), 0)
    d.write_jets(jets.channel5, jets.channel6, "PAXIS")     # (no change unless a write was not listed)
    d.write_gimbal(gimbal.drive, gimbal.channel12)
    fm = d.mct(front)
    m.trace.emit(m.env.now, "dap_pass", "PAXIS", entry, fm + d.mct(segs), fm, res.gts, ",".join(front + segs),
                 cdu)


def t6rupt_handler(m, fp):
    """T6RUPT: DOT6RUPT -> T6JOBCHK -> T6JOB (T6-RUPT_PROGRAMS p.1396): the due jet write, TIME6 re-armed."""
    d = fp.dap
    request = d.t6_request
    d.t6_request = None
    st = d.state
    if st.t6.time6 == POSMAX:                     # nothing listed (a restart's STARTDAP emptied the list)
        yield (W, d.ticks(("T6RUPT_P",)), 0)
        return
    r = gdap.t6rupt(st)
    yield (W, d.ticks(r.segments), 0)
    if r.next_counts is not None:
        d.arm_t6(r.next_counts)
    d.write_jets(r.channel5, r.channel6, "T6")
    m.trace.emit(m.env.now, "t6rupt", "T6", request, _T6_AXIS[r.index])


def _thrust_n(e, pad) -> float:
    """The thrust the PIPAs saw over the last SERVICER period: |DELV| x KPIP x MASS / PGUIDE."""
    pg = e.PGUIDE * 0.01
    return e.ABDELV * pad.KPIP * e.MASS / pg if pg > 0 else 0.0


def servicer_accs(m, fp):
    """SERVOUT's USEQRJTS update and 1/ACCS (SERVICER p.857-858), as SERVICER job work (PRIO 20): every 2 s,
    competing for the processor with the other jobs.  USEGTS (USEQRJTS := 0) while the engine is armed and
    SERVICER sees thrust; USEJETS otherwise."""
    d = fp.dap
    e, pad = fp.e, fp.pad
    thrust = _thrust_n(e, pad)
    use_jets = not (fp.vehicle.crew["engine_arm"] and thrust > 0.0 and not e.SURFFLAG)
    r = gdap.one_over_accs(d.state, e.MASS, thrust, useqrjts=use_jets)
    yield (W, d.ticks(r.segments), 0)
    d.write_gimbal(r.gimbal_drive, r.channel12)


def accset(m, job, fp):
    """1/ACCSET (PRIO 27, NOVAC by DAPIDLER after a restart): AOS zeroed, 1/ACCS; ACCSOKAY then lets the
    idler's next pass start the DAP."""
    d = fp.dap
    st = d.state
    st.aos = [0.0, 0.0]
    st.alpha = [0.0, 0.0]
    e, pad = fp.e, fp.pad
    r = gdap.one_over_accs(st, e.MASS, _thrust_n(e, pad))
    yield (W, d.ticks(r.segments), 0)
    d.write_gimbal(r.gimbal_drive, r.channel12)


def restart(fp) -> None:
    """The DAP part of a software restart: STARTSB1 (T5ADR := DAPIDLER, ACCSOKAY cleared)."""
    gdap.restart(fp.dap.state)


def t5rupt(m, fp):
    if fp.dap is not None:
        yield from _paxis(m, fp)
        return
    if fp.t5adr == "PAXIS":
        yield m.w("interrupts", "T5_FRONT")
        fp.vehicle.dap_pass()
        td = fp.vehicle.touchdown
        if td is not None and not fp.touchdown_seen:
            fp.touchdown_seen = True
            m.trace.emit(m.env.now, "touchdown", "LM", td["vz_mps"], td["vh_mps"], td["tilt_deg"])
        yield ops.JASK_OP
        fp.dap_alt ^= 1
        name = "DAP_PASS_A" if fp.dap_alt else "DAP_PASS_B"
        yield (ops.W, m.costs.ticks("interrupts", name) - m.costs.ticks("interrupts", "T5_FRONT"), 0)
    else:
        yield m.w("interrupts", "DAP_IDLER")
        fp.vehicle.dap_pass()
        if fp.dap_wanted and not fp.e.WCHVERT_POSMAX:
            fp.t5adr = "PAXIS"
            fp.vehicle.dap_idle(False)


def register(m, fp) -> None:
    if fp.dap is not None:
        # t5rupt's first test decided once (fp.dap is set before register and never changes): the pass's
        # generator itself, without a ``yield from`` level on each of its operations
        m.vectors["T5"] = lambda m: _paxis(m, fp)
    else:
        m.vectors["T5"] = lambda m: t5rupt(m, fp)
    if fp.dap is not None:
        m.vectors["T6"] = lambda m: t6rupt_handler(m, fp)
        m.entries["1/ACCSET"] = lambda m, job: accset(m, job, fp)
