"""Run metrics, computed from the event trace and nothing else (summary record kinds suffice).

``summarize(records)`` reads the records once; each record kind that counts has one handler in
``_Tally.HANDLERS`` (keyed on executive.trace KINDS), and ``_Tally.summary()`` puts the figures
together.

The CPU budget (``cpu.by_level`` and ``cpu.by_activity``) comes from the ``cpu`` records of the
machine's ledger (executive.accounting): see ``_Tally.cpu_``.
"""
from __future__ import annotations

from executive.clock import TICKS_PER_SECOND

__all__ = ["summarize", "holders_dict", "holders_words", "YAW_LAST_N", "LEVELS", "level_word", "cpu_budget"]

YAW_LAST_N = 5            # p64.yaw: the last 5 P64 passes (10 s, tgo ~20 s to the phase switch, M194 Fig. 5)


LEVELS = ("stolen", "interrupt", "jask", "job", "idle")
"""The word of each processor level of a ``cpu`` record, level 0 first (the words of
executive.accounting's LEVEL_NAMES, which a report may not import: it is part of the machine)."""


def level_word(level) -> str:
    """'stolen', 'interrupt', 'jask', 'job' or 'idle' for a level number (its number as text if unknown)."""
    return LEVELS[level] if isinstance(level, int) and 0 <= level < len(LEVELS) else str(level)


def cpu_budget(ledger: dict) -> dict:
    """``{"by_level": {...}, "by_activity": [...]}`` of a ledger ``{(level, name): ticks}``.

    ``by_level``: the fraction of the ledger's ticks at each level, keyed by the words of ``LEVELS``
    (every level present, 0.0 when unused; the fractions sum to 1 unless the ledger is empty).
    Executive overhead (``EXEC``: CHANJOB, ENDOFJOB, JOBSLEEP, the switches of PRIOCHNG, leaving
    DUMMYJOB) is charged at job level, so it counts under ``job``; the idle loop DUMMYJOB is ``idle``
    and STOLEN (counter cycles) ``stolen``.  ``by_activity``: one entry per activity
    ``{"name", "level" (word), "ticks", "share"}``, largest share first (ties by level, then name);
    the shares sum to 1.
    """
    total = sum(ledger.values())
    by_level = dict.fromkeys(LEVELS, 0.0)
    level_ticks = dict.fromkeys(LEVELS, 0)
    for (level, _), ticks in ledger.items():
        w = level_word(level)
        level_ticks[w] = level_ticks.get(w, 0) + ticks
    for w, ticks in level_ticks.items():
        by_level[w] = ticks / total if total else 0.0
    acts = [{"name": name, "level": level_word(level), "ticks": ticks, "share": ticks / total if total else 0.0}
            for (level, name), ticks in sorted(ledger.items(), key=lambda kv: (-kv[1], str(kv[0][0]), kv[0][1]))]
    return {"by_level": by_level, "by_activity": acts}


def _s(tick: int) -> float:
    return tick / TICKS_PER_SECOND


def _mean(xs):
    return sum(xs) / len(xs) if xs else None


class _Tally:
    """The running figures of one trace; one method per record kind that counts."""

    def __init__(self):
        self.tests = self.omissions = self.throttlings = self.restarts = self.rod_max = 0
        self.late: list[float] = []
        self.alarms: list[dict] = []
        self.ledger: dict[tuple[int, str], int] = {}   # (level, name) -> ticks, from the cpu records
        self.in_rod: set[int] = set()
        self.touchdown = self.cpu = None
        self.fcs: list[float] = []
        self.first_omission = self.first_1466 = None
        self.p64_t: list[float] = []
        self.p64_piptimes: list = []
        self.p64_tgo: list[float] = []
        self.p64_switch = self.p64_handover = None
        self.p64_fc: list[float] = []
        self.p64_yaw: list[tuple] = []
        self.p63_zoom = self.p63_down = self.p63_switch = None
        self.p63_n = 0
        self.p63_at_stop = None
        self.piptime_s = None
        self.program = None                        # the last program record's name (MODREG), for alarms
        self.phases: list[dict] = []               # [{program, t_s}] at each change of program
        self.holders = None                        # (tick, code, holders dict) of a holders record not yet used
        self.dap = _DapTally()

    def piptime(self, tick, name, data):
        self.piptime_s = data[0] / 100.0

    def p64_pass(self, tick, name, data):
        self.p64_t.append(_s(tick))
        self.p64_piptimes.append(self.piptime_s)
        self.p64_tgo.append(data[1])
        if data[2] and self.p64_switch is None:
            self.p64_switch = {"t_s": round(_s(tick), 6), "tgo_s": round(data[1], 6)}

    def p63_zoom_(self, tick, name, data):
        if self.p63_zoom is None:
            self.p63_zoom = _s(tick)

    def p63_pass_(self, tick, name, data):
        self.p63_n += 1
        if data[2] and self.p63_switch is None:
            self.p63_switch = {"t_s": round(_s(tick), 6), "tgo_s": round(data[1], 6)}

    def p63_throttle_(self, tick, name, data):
        """The throttle-down: the first P63 THROTTLE that commands below the stop (PIFPSET = FP - FMAXODD)."""
        if self.p63_down is None and data[2] < 0:
            self.p63_down = {"t_s": round(_s(tick), 6), "fc_pct": data[1]}

    def p63(self) -> dict | None:
        """The P63 figures, or None for a run that never was in P63's braking phase."""
        if self.p63_zoom is None and not self.p63_n:
            return None
        return {"zoom_s": None if self.p63_zoom is None else round(self.p63_zoom, 6), "passes": self.p63_n,
                "throttle_down": self.p63_down, "phase_switch": self.p63_switch}

    def p64_throttle(self, tick, name, data):
        self.p64_fc.append(data[1])

    def p64_yaw_(self, tick, name, data):
        self.p64_yaw.append(data)

    def p64_handover_(self, tick, name, data):
        if self.p64_handover is None:
            self.p64_handover = _s(tick)

    def p66_test(self, tick, name, data):
        self.tests += 1
        self.late.append(data[1] / 100.0)

    def omission(self, tick, name, data):
        self.omissions += 1
        if self.first_omission is None:
            self.first_omission = _s(tick)

    def throttle(self, tick, name, data):
        self.throttlings += 1
        if self.touchdown is None:    # in flight: on the surface P66 keeps commanding (engine not stopped)
            self.fcs.append(data[1])

    def alarm(self, tick, name, data):
        entry = {"code": name, "t_s": round(_s(tick), 6), "program": self.program}
        if self.holders is not None and self.holders[:2] == (tick, name):
            entry["holders"] = self.holders[2]
        self.holders = None
        self.alarms.append(entry)
        if name == "01466" and self.first_1466 is None:
            self.first_1466 = _s(tick)

    def program_(self, tick, name, data):
        """NEWMODEX (jobs.program.FlightProgram.newmode): the run's phases are the changes of MODREG; a
        record that repeats the program in force (a restart re-entering it) is not a new phase."""
        if name != self.program:
            self.phases.append({"program": name, "t_s": round(_s(tick), 6)})
        self.program = name

    def holders_(self, tick, name, data):
        """A pool alarm's holders (executive ``holders`` record), given to the alarm record that follows."""
        self.holders = (tick, name, holders_dict(data))

    def restart(self, tick, name, data):
        self.restarts += 1
        self.in_rod.clear()

    def rodcomp(self, tick, name, data):
        if data[1] == "enter":
            self.in_rod.add(data[0])
            if len(self.in_rod) > self.rod_max:
                self.rod_max = len(self.in_rod)
        else:
            self.in_rod.discard(data[0])

    def job_gone(self, tick, name, data):
        self.in_rod.discard(data[0])

    def cpu_(self, tick, name, data):
        """One activity's ticks in one accounting window (executive.accounting), summed over the run."""
        level, ticks = data[0], data[1]
        key = (level, name)
        self.ledger[key] = self.ledger.get(key, 0) + ticks

    def touchdown_(self, tick, name, data):
        if self.touchdown is None:
            self.touchdown = {"t_s": round(_s(tick), 6), "vz_mps": round(data[0], 6),
                              "vh_mps": round(data[1], 6), "tilt_deg": round(data[2], 6)}

    def account(self, tick, name, data):
        busy, idle, stolen, elapsed = data
        self.cpu = {"busy": busy / elapsed if elapsed else 0.0, "idle": idle / elapsed if elapsed else 0.0,
                    "stolen": stolen / elapsed if elapsed else 0.0,
                    "busy_ticks": busy, "idle_ticks": idle, "stolen_ticks": stolen, "elapsed_ticks": elapsed}

    HANDLERS = {"cpu": cpu_,
                "program": program_, "holders": holders_,
                "piptime": piptime, "p63_zoom": p63_zoom_, "p63_pass": p63_pass_, "p63_throttle": p63_throttle_,
                "p64_pass": p64_pass, "p64_throttle": p64_throttle, "p64_yaw": p64_yaw_,
                "p64_handover": p64_handover_, "p66_test": p66_test, "omission": omission,
                "throttle": throttle, "alarm": alarm, "restart": restart, "rodcomp": rodcomp,
                "flush": job_gone, "job_end": job_gone, "touchdown": touchdown_, "account": account}

    def p64(self) -> dict | None:
        """The P64 figures, or None for a run that never was in P64."""
        if not self.p64_t and self.p64_handover is None:
            return None
        # pass timing: when each pass's outputs were ready, measured from the PIPA read it used
        ready = [t - pt for t, pt in zip(self.p64_t, self.p64_piptimes) if pt is not None]
        gaps = [b - a for a, b in zip(self.p64_t, self.p64_t[1:])]
        fc = self.p64_fc
        return {"passes": len(self.p64_t),
                "interval_s": {"mean": _mean(gaps), "max": max(gaps) if gaps else None},
                "ready_after_piptime_s": {"mean": _mean(ready), "max": max(ready) if ready else None},
                "first_tgo_s": self.p64_tgo[0] if self.p64_tgo else None,
                "phase_switch": self.p64_switch,
                "handover_s": None if self.p64_handover is None else round(self.p64_handover, 6),
                "throttle": {"min_pct": min(fc) if fc else None, "max_pct": max(fc) if fc else None,
                             "max_step_pct": max((abs(b - a) for a, b in zip(fc, fc[1:])), default=0.0)},
                "yaw": _p64_yaw(self.p64_yaw)}

    def _cpu(self) -> dict | None:
        """The end-of-run account (busy, idle, stolen) and, from the ledger, the CPU budget."""
        if self.cpu is None and not self.ledger:
            return None
        out = dict(self.cpu or {})
        if self.ledger:
            out.update(cpu_budget(self.ledger))
        return out

    def summary(self) -> dict:
        fcs = self.fcs
        steps = [abs(b - a) for a, b in zip(fcs, fcs[1:])]
        out = {
            "p66": {"servicer_passes": self.tests, "omissions": self.omissions, "throttlings": self.throttlings,
                    "lateness_s": {"max": max(self.late) if self.late else None, "mean": _mean(self.late)},
                    "first_omission_s": self.first_omission, "first_01466_s": self.first_1466},
            "phases": self.phases,
            "alarms": self.alarms,
            "restarts": self.restarts,
            "rodcomp_max_concurrency": self.rod_max,
            "touchdown": self.touchdown,
            "cpu": self._cpu(),
            "throttle": {"max_step_pct": max(steps) if steps else 0.0,
                         "min_pct": min(fcs) if fcs else None, "max_pct": max(fcs) if fcs else None},
        }
        dap = self.dap.summary()
        if dap is not None:
            # only runs of the LM131R1 DAP (options.attitude = "rigidbody") carry the key
            out["dap"] = dap
        p63 = self.p63()
        if p63 is not None:
            # only runs that start at PDI (jobs/p63.py) carry the key, as for p64
            out["p63"] = p63
        p64 = self.p64()
        if p64 is not None:
            # only runs that start in P64 carry the key, so P66-only summaries stay byte-identical to the
            # regression fixtures (tests/fixtures/speed); readers use summary.get("p64")
            out["p64"] = p64
        return out


def holders_dict(data) -> dict:
    """A ``holders`` record's data as ``{"coresets": [...], "vacs": [...]}``: per occupied core set
    ``{coreset, job, job_id, word, prio, asleep, vac}``, per VAC area in use ``{vac, job, job_id}``."""
    sets, vacs = data
    names = {s[1]: s[2] for s in sets}
    return {"coresets": [{"coreset": c, "job": n, "job_id": i, "word": w, "prio": p, "asleep": bool(a), "vac": v}
                         for c, i, n, w, p, a, v in sets],
            "vacs": [{"vac": v, "job": names.get(i), "job_id": i} for v, i in vacs]}


def holders_words(h: dict) -> str:
    """One rounded line of a pool alarm's holders, for people: jobs by name with their count, PRIO
    (octal, as the listings write it) and how many sleep, e.g. ``core sets held by MAKEPLAY x5 (PRIO20,
    asleep 5), SERVICER (PRIO20); VACs by SERVICER, ...``."""
    def group(items):
        order, by = [], {}
        for it in items:
            if it["job"] not in by:
                order.append(it["job"])
                by[it["job"]] = []
            by[it["job"]].append(it)
        out = []
        for name in order:
            its = by[name]
            prios = sorted({it["prio"] for it in its if isinstance(it.get("prio"), int)})
            words = []
            if prios:
                words.append("PRIO" + "/".join(f"{p:o}" for p in prios))
            asleep = sum(1 for it in its if it.get("asleep"))
            if asleep:
                words.append(f"asleep {asleep}")
            out.append(f"{name}{f' x{len(its)}' if len(its) > 1 else ''}"
                       + (f" ({', '.join(words)})" if words else ""))
        return ", ".join(out)

    sets = h.get("coresets") or []
    line = f"core sets held by {group(sets)}" if sets else "no core set held"
    vacs = h.get("vacs") or []
    line += f"; VACs by {group(vacs)}" if vacs else "; no VAC held"
    return line


class _DapTally:
    """The DAP figures of a trace (issue 11): its dap_pass, t6rupt, jets and dap_bailout records."""

    def __init__(self):
        self.mct: list[int] = []
        self.gts = self.t6 = self.firings = self.overruns = 0
        self.on5 = self.on6 = 0
        self.seen = False

    def dap_pass(self, tick, name, data):
        self.seen = True
        self.mct.append(data[1])
        if data[3]:
            self.gts += 1

    def t6rupt(self, tick, name, data):
        self.t6 += 1

    def jets(self, tick, name, data):
        """A firing is one jet turned on: a bit of channel 5 or 6 that goes from 0 to 1."""
        ch5, ch6 = data[0], data[1]
        self.firings += bin(ch5 & ~self.on5 & 0o377).count("1") + bin(ch6 & ~self.on6 & 0o377).count("1")
        self.on5, self.on6 = ch5, ch6

    def bailout(self, tick, name, data):
        self.overruns += 1

    def summary(self) -> dict | None:
        if not self.seen and not self.t6:
            return None
        m = self.mct
        return {"passes": len(m), "mct_mean": _mean(m), "mct_min": min(m) if m else None,
                "mct_max": max(m) if m else None, "t6rupts": self.t6, "rcs_firings": self.firings,
                "gts_passes": self.gts, "overruns": self.overruns}


def _dap_handler(method):
    def handler(tally, tick, name, data):
        method(tally.dap, tick, name, data)
    return handler


_Tally.HANDLERS.update({"dap_pass": _dap_handler(_DapTally.dap_pass), "t6rupt": _dap_handler(_DapTally.t6rupt),
                        "jets": _dap_handler(_DapTally.jets), "dap_bailout": _dap_handler(_DapTally.bailout)})


def summarize(records) -> dict:
    """The P66, alarm, restart, RODCOMP, touchdown, CPU and throttle figures of one run's trace."""
    tally = _Tally()
    handlers = _Tally.HANDLERS
    for tick, kind, name, data in records:
        handler = handlers.get(kind)
        if handler is not None:
            handler(tally, tick, name, data)
    return tally.summary()


def _p64_yaw(recs) -> dict | None:
    """Memo 194 yaw at P64 terminus from the p64_yaw records (one per P64 pass, the last is the final
    pass, the one that switched phase): commanded OGA (CPHI) of the final pass and of the one before,
    the DAP's CDUXD at the final pass, the largest |CPHI change| between successive passes and the
    largest |guidance-frame rotation increment| over the last YAW_LAST_N passes, and the final one."""
    if not recs:
        return None
    cphi = [d[2] for d in recs]
    dpsi = [d[4] for d in recs]
    last = cphi[-YAW_LAST_N:]
    steps = [abs(b - a) for a, b in zip(last, last[1:]) if a is not None and b is not None]
    dl = [abs(x) for x in dpsi[-YAW_LAST_N:] if x is not None]
    return {"final_deg": cphi[-1], "before_final_deg": cphi[-2] if len(cphi) > 1 else None,
            "cduxd_final_deg": recs[-1][1], "last_n": YAW_LAST_N,
            "max_change_last_n_deg": max(steps) if steps else None,
            "final_dpsi_mrad": dpsi[-1], "max_abs_dpsi_last_n_mrad": max(dl) if dl else None}
