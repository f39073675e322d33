"""The single-run interface: scenario -> machine -> trace -> summary.

API (stable; the sweep, timeline and check commands build on it):

- ``build_config(scenario=None, program=None, tloss=None, seed=None, sets=None, **overrides) -> dict``:
  a validated, JSON-serialisable run configuration (raises ``tloss.errors.InputError``).
  ``sets`` are `--set KEY=VALUE` pairs applied to the raw scenario first (tloss.scenario.apply_sets);
  ``tloss`` is a constant percentage that replaces the scenario's TLOSS model; overrides may set
  ``duration_s``, ``job_cost_scale``, ``lrbypass``, ``tloss_model`` (a [tloss] table), ``onset_s`` (the
  TLOSS onset, s: [tloss] onset_s, which a ``tloss`` constant keeps), ``padload``
  or ``p64`` (a dict of [p64] keys, e.g. ``{"config": "A"}``: updates or adds the scenario's [p64]).
- ``run(config, trace=None) -> dict``: runs one descent and returns the summary dict
  (fields: program, scenario, tloss_percent, seed, sim_end_s, p66{servicer_passes, omissions,
  throttlings, lateness_s{max, mean}}, alarms[{code, t_s}], restarts, rodcomp_max_concurrency,
  touchdown (None or {t_s, vz_mps, vh_mps, tilt_deg}), cpu{busy, idle, stolen},
  throttle{max_step_pct}).  Pass an ``executive.trace.Trace(detail=True)`` to keep the full
  event trace, or ``Trace(detail=True, keep=False, sink=executive.tracefile.TraceSink(path))`` to
  stream it to disk in bounded memory (the summary then comes from the summary-kind records alone,
  which the run keeps aside).
- ``scenarios() -> list[(name, one_line)]``, ``programs() -> list[(name, one_line)]``.
"""
from __future__ import annotations

import copy
import math
import random
from decimal import Decimal

import revisions
from executive import ops
from executive.clock import cs_to_ticks, seconds_to_ticks, ticks_to_seconds
from executive.data_tables import Costs, machine_constants
from executive.machine import Machine
from executive.trace import SUMMARY_KINDS, Trace
from guidance.initial import attitude_hold, flight_state
from guidance.p64 import COUNTEM
from guidance.padload import load_pad
from guidance.plant.lm import LM
from jobs.p63 import pdi_start
from jobs.p64 import NotModelled, high_gate
from jobs.program import FlightProgram, program_names
from tasks.crew import press_keys
from tasks.phases import phase_3_zoom, phase_5_4

from .models import tloss_model, tloss_percent_label
from .errors import InputError
from .metrics import summarize
from .scenario import DEFAULT_ATTITUDE, apply_sets, builtin_names, resolve, validate

__all__ = ["build_config", "run", "Run", "scenarios", "programs"]

READACCS_PERIOD_CS = 200     # READACCS's VARDELAY 2SECS: the first READACCS 2 s after t = 0


def scenarios() -> list[tuple[str, str]]:
    out = []
    for n in builtin_names():
        _, raw = resolve(n)
        out.append((n, raw.get("scenario", {}).get("description", "")))
    return out


def programs() -> list[tuple[str, str]]:
    """The revisions of revisions/manifest.toml, sorted by name, with their one-line descriptions."""
    return [(n, revisions.get(n).description) for n in program_names()]


def _pct(x, what="--tloss") -> float:
    if isinstance(x, str):
        try:
            x = float(Decimal(x))
        except Exception:
            raise InputError(f"{what} must be a number, not {x!r}") from None
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        raise InputError(f"{what} must be a finite number, not {x!r}")
    if not 0 <= x < 100:
        raise InputError(f"{what} = {x:g} is outside [0, 100)")
    return float(x)


def build_config(scenario=None, program=None, tloss=None, seed=None, sets=None, **overrides) -> dict:
    """Resolve a scenario (built-in name or TOML path) and the command-line overrides into a config.
    ``sets``: (KEY, value) pairs of ``--set KEY=VALUE`` (tloss.scenario.apply_sets), applied first."""
    name, raw = resolve(scenario)
    raw = copy.deepcopy(raw) if not sets else apply_sets(raw, sets)
    if not isinstance(raw, dict) or "scenario" not in raw:
        raise InputError(f"{name}: missing [scenario] table")
    if not isinstance(raw["scenario"], dict):
        raise InputError(f"{name}: [scenario] must be a table, not {type(raw['scenario']).__name__}")
    sc = raw["scenario"]
    if program is not None:
        if program not in program_names():
            raise InputError(f"unknown program {program!r} (known: {', '.join(program_names())})")
        sc["program"] = program
    if seed is not None:
        if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
            raise InputError(f"--seed must be a non-negative integer, not {seed!r}")
        sc["seed"] = seed
    if tloss is not None:                        # a constant in place of the model; the onset stays
        own = raw.get("tloss")
        raw["tloss"] = {"percent": _pct(tloss)}
        if isinstance(own, dict) and "onset_s" in own:
            raw["tloss"]["onset_s"] = own["onset_s"]
    onset = overrides.pop("onset_s", None)
    for k, v in overrides.items():
        if v is None:
            continue
        if k == "duration_s":
            sc["duration_s"] = v
        elif k in ("job_cost_scale", "lrbypass", "flundisp", "radar_interlock"):
            raw.setdefault("options", {})[k] = v
        elif k == "tloss_model":
            raw["tloss"] = v

        elif k == "padload":
            raw.setdefault("padload", {}).update(v)
        elif k == "p64":                          # [p64] keys (config, fix, ...), validated as the table
            raw.setdefault("p64", {}).update(v)
        else:
            raise InputError(f"unknown override {k!r}")
    if onset is not None:                         # [tloss] onset_s (--phase), after any model override
        t = raw.get("tloss")
        raw["tloss"] = dict(t) if isinstance(t, dict) and t else {"percent": 0.0}
        raw["tloss"]["onset_s"] = onset
    prog = sc.get("program", revisions.DEFAULT)
    pad_names = load_pad(prog).names() if prog in program_names() else []
    cfg = validate(raw, program_names(), set(pad_names))
    cfg["scenario"] = name
    return cfg


def _cdu_offset(c):
    """The open-loop CDU offset of a validated [disturbance] cdu_offset table (None: none)."""
    if c is None:
        return None
    from guidance.plant.disturbance import CduOffset
    return CduOffset(c["amplitude_deg"], tuple(c["periods_s"]), c["update_ms"] / 1000.0)


def _extra_jobs(m, n, prio):
    """UPRUPT-like burst: ``n`` NOVAC jobs at ``prio`` that each compute for 2,000 MCT (a load study)."""
    def handler(m):
        yield m.w("interrupts", "KEYRUPT")
        for _ in range(n):
            yield from m.novac(prio, "EXTRAJOB")
    m.vectors["UP"] = handler
    m.request("UP")


def _extrajob(m, job):
    yield ops.work(2000, 40)


class Run:
    """One descent set up from a config; ``execute()`` runs it and returns the summary."""

    def __init__(self, cfg: dict, trace: Trace | None = None):
        self.cfg = cfg
        self.trace = trace if trace is not None else Trace(detail=False)
        self._summary_records = None
        if not self.trace._keep:              # streamed trace (keep=False): keep the summary kinds only
            self._summary_records = kept = []
            inner = self.trace._sink

            def sink(rec, _keep=kept.append, _kinds=SUMMARY_KINDS, _inner=inner):
                if rec[1] in _kinds:
                    _keep(rec)
                if _inner is not None:
                    _inner(rec)
            self._user_sink = inner
            self.trace._sink = sink
        pad = load_pad(cfg["program"])
        if cfg["padload"]:
            pad = pad.with_values(cfg["padload"])
        self.pad = pad
        opts = cfg["options"]
        self.m = m = Machine(tloss_model(cfg["tloss"]), self.trace, Costs(job_scale=opts["job_cost_scale"]))
        p64m = None
        attitude = opts.get("attitude", DEFAULT_ATTITUDE)
        params = {"ATT_MODEL": "rigidbody"} if attitude == "rigidbody" else None
        p63s = None
        if cfg.get("p64") is not None:          # start at high gate in P64 (jobs/p64.py), the program's data
            lm, p64m = high_gate(cfg["p64"], random.Random(cfg["seed"]), cfg["program"], params)
        elif cfg.get("p63") is not None:        # start at PDI in P63 (jobs/p63.py)
            lm, p64m, p63s = pdi_start(cfg["p63"], random.Random(cfg["seed"]), cfg["program"], params)
        else:
            lm = LM(dict(cfg["initial"]), params, random.Random(cfg["seed"]))
        self.lm = lm
        self.e = e = flight_state(pad, lm, p64=None if p64m is None else p64m.st)
        dist = cfg.get("disturbance") or {}
        self.fp = fp = FlightProgram(m, cfg["program"], pad, e, lm, opts["lrbypass"], opts["flundisp"],
                                     attitude=attitude, dap_deadband_deg=opts.get("dap_deadband_deg"),
                                     dap_phase="P66" if p64m is None else ("P64" if p63s is None else "P63"),
                                     cdu_offset=_cdu_offset(dist.get("cdu_offset")),
                                     radar_interlock=opts.get("radar_interlock", True))
        if "torque" in dist:
            tq = dist["torque"]
            lm.set_disturbance(constant_nm=tuple(tq["constant_nm"]), amplitude_nm=tuple(tq["amplitude_nm"]),
                               period_s=tuple(tq["period_s"]),
                               phase_rad=tuple(math.radians(x) for x in tq["phase_deg"]))
        fp.p64 = p64m
        fp.p63 = p63s
        m.entries["EXTRAJOB"] = _extrajob
        k = machine_constants()["interrupts"]
        m.start()
        # t = 0 is the end of a SERVICER pass; the first READACCS comes 2 s later (READACCS's VARDELAY
        # 2SECS).  The DAP is phase-locked 70 ms after every READACCS; 2 s is a whole number of DAP
        # periods, so its first pass is at 70 ms.
        m.start_periodic("T5", k["T5"]["period"], k["T5"]["phase_after_readaccs"])
        m.start_periodic("T4", k["T4"]["period"], k["T4"]["phase"])
        m.start_periodic("DOWN", k["DOWN"]["period"], k["DOWN"]["phase"])
        m.tbase[5] = 0
        m.set_phase(5, phase_5_4())
        m.schedule_task(READACCS_PERIOD_CS, "READACCS")
        if p63s is not None:                    # P63IGN: WAITLIST ZOOMTIME P63ZOOM (t = 0 is TIG), group 3.3
            m.schedule_task(p63s.zoomtime_cs, "P63ZOOM")
            m.tbase[3] = 0
            m.set_phase(3, phase_3_zoom(p63s.zoomtime_cs))
        fp.start_radar()
        # the CPU ledger closes a window at every nominal READACCS time, so each window is one 2-s
        # guidance cycle (the last one ends with the run)
        m.account_every(cs_to_ticks(READACCS_PERIOD_CS), cs_to_ticks(READACCS_PERIOD_CS))
        for ev in cfg["crew"]:
            m.at(seconds_to_ticks(ev["t_s"]), self._crew, ev)

    def _crew(self, ev) -> None:
        m, fp = self.m, self.fp
        a = ev["action"]
        # the crew's panel, read through the LGC's I/O: every crew event is an instant at which the
        # vehicle is touched (the plant is brought up to it, whatever the action)
        crew = fp.vehicle.crew
        m.trace.emit(m.env.now, "crew", a, ev.get("value"))
        if a == "rod_click":
            fp.rod_clicks.append(ev["value"])
            m.request("KEY2")
        elif a == "throttle":
            crew["auto_throttle"] = ev["value"] == "auto"
            if "manual_thrust_N" in ev:
                crew["manual_thrust_N"] = ev["manual_thrust_N"]
        elif a == "attitude":
            crew["attitude_hold"] = attitude_hold(ev["value"] == "hold", self.pad)
        elif a == "engine_arm":
            crew["engine_arm"] = ev["value"]
        elif a == "proceed":
            m.request("KEY1")
        elif a == "lpd_click":                    # hand-controller deflections counted by COUNT'EM (RUPT10)
            if fp.p64 is not None:
                COUNTEM(fp.p64.st, ev["value"].get("az", 0), ev["value"].get("el", 0),
                        attitude_hold=crew["attitude_hold"])
        elif a == "extra_jobs":
            _extra_jobs(m, ev["value"], ev["prio"])
        elif a == "keys":                         # DSKY keys, one KEYRUPT1 each (tasks/crew.py)
            press_keys(m, fp, ev["value"], ev["interval_s"])

    def execute(self) -> dict:
        cfg = self.cfg
        m, fp = self.m, self.fp
        end = seconds_to_ticks(cfg["duration_s"])
        after = seconds_to_ticks(cfg["after_touchdown_s"])
        step = seconds_to_ticks(1.0)
        t = 0
        stop = end
        while t < stop:
            t = min(t + step, stop)
            try:
                m.run(t)
            except NotModelled as exc:            # e.g. Luminary 099's P65: one line, as bad input
                raise InputError(str(exc)) from None
            if fp.touchdown_seen and stop == end:
                stop = min(end, m.env.now + after)
        fp.vehicle.catch_up()                     # the plant at the run's end (Run.lm for callers)
        m.finish()
        if self._summary_records is not None:
            self.trace._sink = self._user_sink
            records = self._summary_records
        else:
            records = self.trace.records
        s = summarize(records)
        out = {"program": cfg["program"], "scenario": cfg["scenario"],
               "tloss_percent": tloss_percent_label(cfg["tloss"]), "tloss_model": cfg["tloss"],
               "seed": cfg["seed"], "sim_end_s": ticks_to_seconds(_elapsed_ticks(records))}
        out.update(s)
        return out


def _elapsed_ticks(records) -> int:
    """The run's length in ticks, from the trace's end-of-run ``account`` record (its ``elapsed``)."""
    for rec in reversed(records):
        if rec[1] == "account":
            return rec[3][3]
    raise ValueError("the trace has no account record (the run did not finish)")


def run(config: dict, trace: Trace | None = None) -> dict:
    """Run one descent from a config made by build_config; returns the summary dict."""
    return Run(config, trace).execute()
