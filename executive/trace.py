"""The event trace: the single source of truth for metrics, timelines and invariant checks.

Every record is a plain tuple ``(tick, kind, name, data)``:

- ``tick``: int, master-clock ticks (1.024 MHz) since the start of the run;
- ``kind``: one of the strings in ``KINDS`` below;
- ``name``: the subject (a job, task or interrupt name, an alarm code, ...);
- ``data``: a tuple whose fields are named, per kind, in ``KINDS[kind].fields``.

Records come out in non-decreasing tick order.  Two classes of record exist:

- *summary* kinds are rare (a few per simulated second) and are always recorded, even with
  tracing "off": the run summary is computed from them and from nothing else;
- *detail* kinds (every dispatch, interrupt, task run, ...) are recorded only when detail
  tracing is on.  With it off, the emit sites cost one attribute test each.

A trace can be kept in memory (``records``) and/or streamed to a sink (a callable taking one
record), which is how long runs keep bounded memory (see ``executive.tracefile``).
"""
from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Kind", "KINDS", "SUMMARY_KINDS", "RESERVED_KINDS", "Trace", "as_dict"]


@dataclass(frozen=True)
class Kind:
    """One record kind: its name, its data fields and whether it is a summary kind."""

    name: str
    fields: tuple[str, ...]
    summary: bool
    doc: str


_K = [
    # --- processor -------------------------------------------------------------------------------
    Kind("hold", ("level", "job_id"), False,
         "the processor holder changes to `name`: an interrupt (level 1, 'RUPT:T5'), a waitlist task "
         "(level 1, 'TASK:READACCS'), the DAP jask (level 2, 'JASK:DAP'), a job (level 3, its name), "
         "the Executive switching jobs (level 3, 'EXEC') or the idle loop (level 4, 'DUMMYJOB'); "
         "job_id is the job's id at level 3, else -1"),
    Kind("tloss", ("fraction",), True,
         "the stolen fraction of processor time changes to `fraction` (a float, for display only)"),
    Kind("inhint", ("job_id",), False, "the running job sets INHINT (interrupts held off)"),
    Kind("relint", ("job_id",), False, "the running job releases INHINT"),
    Kind("rupt", ("vector",), False, "an interrupt is taken (name = T3, T4, T5, T6, DOWN, KEY1, KEY2, RADAR)"),
    Kind("rupt_end", ("vector",), False, "an interrupt's code ends (RESUME)"),
    Kind("jask_end", ("vector",), False, "the DAP jask (the rest of a T5RUPT after its front end) ends"),
    # --- executive -------------------------------------------------------------------------------
    Kind("job_new", ("job_id", "coreset", "vac", "prio", "word"), True,
         "NOVAC/FINDVAC created job `name` in core set `coreset` (vac = 1..5 or 0 for NOVAC) with "
         "PRIO `prio` (octal number as int, e.g. 0o20) and full priority word `word`"),
    Kind("dispatch", ("job_id", "prev_id", "how"), False,
         "job `name` starts or resumes running; how = 'CHANG' (check point), 'PRIOCHNG', 'ENDOFJOB', "
         "'JOBSLEEP', 'IDLE' (from DUMMYJOB), 'DIRECT' (placed in set 0)"),
    Kind("prio", ("job_id", "old", "new"), True, "PRIOCHNG: job's PRIO changes from old to new"),
    Kind("sleep", ("job_id",), True, "JOBSLEEP: the job sleeps, keeping its core set (and VAC)"),
    Kind("wake", ("job_id",), True, "JOBWAKE: the sleeping job becomes active again"),
    Kind("job_end", ("job_id",), True, "ENDOFJOB: the job's core set and VAC are freed"),
    Kind("flush", ("job_id",), True, "a restart (ENEMA) discarded the job"),
    Kind("vacrleas", ("job_id",), True,
         "VACRLEAS (Luminary 173 on): the job gave its VAC back and is a NOVAC job from now on"),
    Kind("pools", ("coresets", "vacs", "tasks"), False, "pool occupancy after a change"),
    # --- waitlist --------------------------------------------------------------------------------
    Kind("task_sched", ("task_id", "due", "delay_cs"), True,
         "WAITLIST/TWIDDLE/VARDELAY/FIXDELAY: task `name` due at tick `due`"),
    Kind("task_run", ("task_id", "due"), False, "the task starts at interrupt level"),
    Kind("task_end", ("task_id",), False, "TASKOVER"),
    Kind("task_flush", ("task_id",), True, "a restart emptied the waitlist of this task"),
    # --- alarms and restart ----------------------------------------------------------------------
    Kind("alarm", ("how", "failreg", "failreg1", "failreg2"), True,
         "ALARM / POODOO / BAILOUT with the 5-digit octal code as name; FAILREG.. after it"),
    Kind("holders", ("coresets", "vacs"), True,
         "who held the pools when BAILOUT `name` (the 5-digit octal code of a core-set, VAC-area or waitlist "
         "exhaustion: 31201/31202/31203, Luminary 099's 01201/01202/01203) was raised; emitted just before that "
         "`alarm` record, at the same tick.  coresets: one (coreset, job_id, job, word, prio, asleep, vac) per "
         "occupied core set, set 0 first (word the full 15-bit PRIORITY word as the job is awake: JOBSLP1 "
         "stores a sleeping job's complemented, which `asleep` (a bool) says; prio its PRIO number; vac "
         "1..5 or 0); vacs: one (vac, job_id) per VAC area in use, lowest first"),
    Kind("restart", ("groups",), True, "software restart (ENEMA/GOPROG3); groups = active groups rebuilt"),
    Kind("phase", ("group", "phase"), False, "PHASCHNG/FASTCHNG: the group's phase is now `phase`"),
    # --- flight program (written by jobs/ and tasks/) ---------------------------------------------
    Kind("program", ("job_id", "modreg"), True,
         "the major mode (MODREG) is now `name` ('P64', 'P66', ...): its value at the start of the run "
         "(job_id -1) and at each NEWMODEX (job_id the job that changed it); modreg the MODREG number"),
    Kind("piptime", ("time_cs",), True, "READACCS read the PIPAs: PIPTIME1 := time_cs"),
    Kind("p66_test", ("job_id", "elapsed_cs", "ok"), True, "P66 lateness test (2LATE466)"),
    Kind("omission", ("job_id", "old_cntthrot", "alarm"), True, "P66 pass omitted (RODFLAG cleared)"),
    Kind("rodcomp", ("job_id", "phase"), True,
         "a job enters (phase 'enter') RODCOMP or reaches its THROTTLE call (phase 'throttle')"),
    Kind("p63_zoom", ("task_id",), True,
         "P63ZOOM at TIG + ZOOMTIME: AVGEXIT := LUNLAND and FLATOUT (the DPS to the throttle stop)"),
    Kind("p63_pass", ("job_id", "tgo_s", "phase_switched", "wchphase"), True,
         "a P63 (braking-phase) guidance pass computed its outputs (tgo after TTF/8CL; phase_switched: "
         "EXTLOGIC switched to P64 on this, the final P63 pass; wchphase after EXTLOGIC)"),
    Kind("p63_throttle", ("job_id", "fc_pct", "pulses", "at_stop"), True,
         "THROTTLE from a P63 pass: commanded thrust in % of maximum, pulses sent, at_stop: FCOLD > HIGHCRIT "
         "after the pass (the engine held at the throttle stop, FTP)"),
    Kind("p64_pass", ("job_id", "tgo_s", "phase_switched", "tredes", "gain"), True,
         "a P64 guidance pass computed its outputs (tgo after TTF/8CL; phase_switched: EXTLOGIC switched to "
         "P66 on this, the final P64 pass; TREDES of V06N64; gain: the CGCALC gain used, None if not erected)"),
    Kind("p64_throttle", ("job_id", "fc_pct", "pulses"), True,
         "THROTTLE from a P64 pass (P63/P64 entry): commanded thrust in % of maximum, pulses sent"),
    Kind("p64_yaw", ("job_id", "cduxd_deg", "cphi_deg", "psi_mrad", "dpsi_mrad"), True,
         "P64 FINDCDUW: DAP CDUXD after the load, commanded OGA (CPHI, deg), guidance-frame azimuth atan2(ZG_y, ZG_z) (mrad) and its increment since the previous pass (None on the first)"),
    Kind("p64_handover", ("job_id", "p64_passes"), True,
         "the first pass after the phase switch goes to STARTP66 (automatic entry to P66)"),
    Kind("r12", ("job_id", "path", "deltah_m", "lrinh"), False,
         "SERVICER's R12 (jobs/servicer.py, guidance/lr.py) ended at CONTSERV: path = its costed pieces "
         "(costs.toml LR_*, R12THRU_LOOP once however often it spun) joined by ','; DELTAH (m, the last "
         "POSUPDAT's) and the LR update permit LRINH after it"),
    Kind("throttle", ("job_id", "fc_pct", "pulses"), True,
         "THROTTLE: commanded thrust in % of maximum, THRUST counter pulses sent"),
    Kind("attitude", ("job_id",), False, "FINDCDUW issued an attitude command to the DAP"),
    Kind("display", ("job_id", "noun"), False, "a display (e.g. V06N60) was shown by the job"),
    Kind("crew", ("what",), True, "a crew input from the scenario's event script"),
    Kind("touchdown", ("vz_mps", "vh_mps", "tilt_deg"), True, "a footpad reached the surface"),
    Kind("dap_bailout", (), True, "T5RUPT found the DAP still running"),
    Kind("dap_pass", ("entry_tick", "mct", "front_mct", "gts", "path", "cdu"), True,
         "one LM131R1 DAP pass (tasks/dap.py) ended with its jask: T5RUPT taken at `entry_tick`; `mct` = the "
         "processor time the pass was charged from the T5RUPT entry (hardware entry included) to the end of "
         "its jask, interrupt front end plus jask, in MCT (stolen cycles and any interrupt that preempted the "
         "jask not included: they are not the pass's work); `front_mct` the inhibited front end's share; "
         "gts: the Q,R axes ran the trim-gimbal law this pass; path: the costed segments the code took, "
         "joined by ','; cdu: (CDUX, CDUY, CDUZ) in counts (0..32767, 2^14 = 180 deg) as PAXIS sampled them"),
    Kind("t6rupt", ("request_tick", "axis"), True,
         "a T6RUPT (DOT6RUPT -> T6JOB) ran: TIME6 requested it at `request_tick` (the service latency is "
         "this record's tick minus it); axis = the jet-list event it performed: 'P' (channel 6 := NEXTP), "
         "'U' or 'V' (that axis's bits of channel 5)"),
    Kind("jets", ("ch5", "ch6", "by"), True,
         "the RCS jet channels changed: channel 5 and 6 words (bits 1-8, jets as guidance/plant/jets.py) "
         "after a write by `by` ('PAXIS' a DAP pass, 'T6' a T6RUPT, 'OFF' DAP shutdown or restart)"),
    Kind("gimbal", ("pitch", "roll"), True,
         "the trim-gimbal drive bits of channel 12 changed: pitch, roll each -1, 0 or +1 (bits 9/10, 11/12)"),
    Kind("cpu", ("level", "ticks", "window_start", "window_end"), True,
         "the CPU ledger of one accounting window (executive.accounting): activity `name` (a job, "
         "'TASK:<task>', 'RUPT:<vector>', 'JASK:T5', 'EXEC' for Executive overhead, 'DUMMYJOB', 'STOLEN') "
         "at level 0 stolen, 1 interrupt, 2 jask, 3 job, 4 idle had `ticks` of the window "
         "[window_start, window_end); a window's records add up to its length"),
    # --- end of run ------------------------------------------------------------------------------
    Kind("account", ("busy", "idle", "stolen", "elapsed"), True,
         "processor-time totals in ticks at the end of the run: busy + idle + stolen = elapsed"),
]

KINDS: dict[str, Kind] = {k.name: k for k in _K}
SUMMARY_KINDS = frozenset(k.name for k in _K if k.summary)
RESERVED_KINDS: frozenset[str] = frozenset()
"""Kinds declared for readers although nothing emits them yet (each with the reason in its doc);
every other kind has an emit site (tests/executive/test_tracefile.py checks both ways)."""


class Trace:
    """Collects records. ``detail`` switches the detail kinds on; summary kinds are always kept.

    ``keep`` keeps records in ``self.records``; ``sink`` (a callable) receives every record too.
    """

    __slots__ = ("detail", "records", "_sink", "_keep")

    def __init__(self, detail: bool = False, keep: bool = True, sink=None):
        self.detail = detail
        self.records: list[tuple] = []
        self._sink = sink
        self._keep = keep

    def emit(self, tick: int, kind: str, name: str, *data) -> None:
        rec = (tick, kind, name, data)
        if self._keep:
            self.records.append(rec)
        if self._sink is not None:
            self._sink(rec)

    def of(self, *kinds: str):
        """The kept records whose kind is one of `kinds`, in order."""
        ks = set(kinds)
        return [r for r in self.records if r[1] in ks]


def as_dict(rec: tuple) -> dict:
    """A record as a flat dict: tick, kind, name and the kind's named fields."""
    tick, kind, name, data = rec
    d = {"tick": tick, "kind": kind, "name": name}
    d.update(zip(KINDS[kind].fields, data))
    return d
