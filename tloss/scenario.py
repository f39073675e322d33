"""Scenarios: TOML files naming the program revision, the initial LM state, padload overrides, the crew
event script, the TLOSS model and the duration.  Loading validates everything and raises
``tloss.errors.InputError`` with one line naming the problem.  ``template(name)`` (`tloss scenarios
--show NAME`) prints a built-in scenario with every key and its meaning (``FIELDS``);
``parse_set`` / ``apply_sets`` are `--set KEY=VALUE`, applied to the raw file before ``validate``.

Format (every table optional except [scenario]):

    [scenario]
    name = "apollo13-p66"
    description = "one line"
    program = "LM131R1"           # a revision of revisions/manifest.toml (`tloss programs`)
    duration_s = 120.0            # longest simulated time
    after_touchdown_s = 2.0       # keep running this long after touchdown
    seed = 1

    [initial]                     # the LM at t = 0 (guidance.plant.lm.LM init keys)
    h_m = 40.0                    # nav-base height above the surface
    vz_mps = -1.3                 # up positive
    vh_mps = 1.0                  # horizontal, downrange  (or vx_down_mps / vy_mps)
    mass_kg = 7000.0

    [options]
    lrbypass = false              # LRBYPASS: no radar reads, radar jobs or R12 processing
    flundisp = false              # FLUNDISP: P66 passes end without a display
    job_cost_scale = 1.0          # multiplies every [jobs] cost (sensitivity)
    radar_interlock = true        # RADSTALL's two-readers check, BAILOUT 1210/31210 (jobs/radar.py);
                                  # in every listing, so on by default; false: each read wakes its own job
    attitude = "rigidbody"        # the rigid-body LM flown by the LM131R1 DAP (tasks/dap.py), default;
                                  # "approximation": the former attitude tracker and fixed-cost DAP stand-in
    dap_deadband_deg = 1.0        # DB for the DAP (rigidbody only); default: the program's own (0.3 in P64/P66)

    [disturbance]                 # validation disturbances of the attitude loop (rigidbody only)
    cdu_offset = { amplitude_deg = 1.5, periods_s = [7.0, 11.0, 13.0], update_ms = 10.0 }
        # open loop: A sin(2 pi t / T) added per CDU axis (X, Y, Z) to the readings the DAP sees, updated
        # every update_ms; every CDU count it moves costs one counter cycle (1 MCT) of stolen time, so
        # [tloss] must then be a constant percent (the validated [tloss] carries it as cdu_offset)
    torque = { constant_nm = [0.0, 0.0, 0.0], amplitude_nm = [0.0, 200.0, 0.0], period_s = [1.0, 11.0, 1.0],
               phase_deg = [0.0, 0.0, 0.0] }
        # closed loop: a body torque c + a sin(2 pi t / T + phase) per axis (P, Q, R) on the rigid body

    [padload]                     # overrides, listing names: TAUHZ = 5.0, "2LATE466" = 150 ...

    [tloss]                       # one of:
    percent = 0.0                 #   constant
    profile = [[0.0, 0.0], [120.0, 60.0]]   #   piecewise linear: [time_s, percent] ...
    sources = [{ rate = 6400, start_s = 0.0, stop_s = 60.0 }]  # counter inputs, 1 MCT per count
    bursts = { mct = 128, period_ms = 10.0, phase_ms = 0.0 }   # discrete blocks
    rr_cdu = { start_s = 0.0, stop_s = 150.0, scale = 1.0 }     # Apollo 11's rendezvous-radar CDU fault:
    #   CDUT and CDUS counting at their maximum rate (machine.toml [counters.rr_cdu], 2 x 6,400 counts/s
    #   = 15 %) times ``scale`` (0..1; 0.867 gives Eyles's 13 %), from start_s to stop_s (default: the end)
    onset_s = 0.5                 # optional: the TLOSS starts at 0.5 s, none before (tloss.models)

    [[crew]]                      # the crew's script, in time order
    t_s = 20.0
    action = "rod_click"          # value = +1 (less descent rate) or -1
    # action = "throttle" value = "auto" | "manual" (manual_thrust_N = ...)
    # action = "attitude" value = "auto" | "hold"
    # action = "engine_arm" value = true | false
    # action = "proceed"          # PROCEED on the flashing V06N60
    # action = "extra_jobs" value = 8  prio = 0o10   # a burst of extra NOVAC jobs (load study)
    # action = "lpd_click" value = { az = 1, el = -2 }  # LPD redesignation clicks (P64, COUNT'EM)
    # action = "proceed" also answers the flashing V06N64 in P64 (P64CEED)
    # action = "keys" value = "V16N68E" | "KEYREL" | "V57E" | "V05N09E" # DSKY keys (KEYRUPT1 -> CHARIN), one every
    #          interval_s = 0.5 (default; estimated: about two keys a second); V16N68E keys the noun-68
    #          monitor (MONREQ every 1 s, MONDO; NVSUB busy), KEYREL releases the DSKY, V57E permits LR updates (LRINH), V05N09E shows the alarm codes

    [p64]                         # start at high gate in P64 (jobs/p64.py); [initial] is then ignored
    config = "B"                  # Memo 194 configuration A | B | C
    fix = false                   # the memo's fix (|LAND| doubled first: 1/16-m grid)
    # the P64 data are the [scenario] program's (its manifest `p64` entry); a program without any
    # (LUMINARY131, EARLY-AUTO-P66) cannot start in P64
    # high-gate state (p64_guidance.md 6.2): alt_m, range_m, hdot_mps, vdown_mps, vy_mps,
    # frame_rot_mrad, mass_kg, tgo_guess_s, t_ref_s
"""
from __future__ import annotations

import math
import tomllib
from pathlib import Path

import revisions
from executive.clock import TICKS_PER_MCT, TICKS_PER_MS, TICKS_PER_SECOND, ms_to_ticks, seconds_to_ticks

from .errors import InputError

BUILTIN = Path(__file__).parent / "scenarios"

_TOP = {"scenario", "initial", "options", "padload", "tloss", "crew", "p64", "p63", "disturbance"}
_SCEN = {"name", "description", "program", "duration_s", "after_touchdown_s", "seed"}
_INIT = {"h_m", "vz_mps", "vh_mps", "vx_down_mps", "vy_mps", "y_m", "z_m", "mass_kg", "cdu_deg", "thrust_N",
         "manual_thrust_N"}
_OPTS = {"lrbypass", "flundisp", "job_cost_scale", "radar_interlock", "attitude", "dap_deadband_deg"}
ATTITUDE_MODELS = ("rigidbody", "approximation")
"""[options] attitude: the plant's attitude model and the DAP that flies it (guidance/plant/lm.py ATT_MODEL):
'rigidbody' = the rigid body under the LM131R1 DAP (tasks/dap.py, guidance/dap/); 'approximation' = the
former per-axis tracker with the fixed-cost DAP stand-in."""
DEFAULT_ATTITUDE = "rigidbody"
_DIST = {"cdu_offset", "torque"}
_CDU_OFFSET = {"amplitude_deg", "periods_s", "update_ms"}
_TORQUE = {"constant_nm", "amplitude_nm", "period_s", "phase_deg"}
_ACTIONS = {"rod_click", "throttle", "attitude", "engine_arm", "proceed", "extra_jobs", "lpd_click", "keys"}
_KEYED = ("V16N68E", "KEYREL", "V57E", "V05N09E")   # the keyed sequences the DSKY model knows (jobs/displays.py CHARIN)
KEY_INTERVAL_S = 0.5                    # estimated: a crew member keys about two keys a second
_P63 = {"start", "mass_pdi", "ttf_guess", "vign", "rignx", "rignz", "tland_after_pdi", "zoomtime",
        "ignition_thrust_fraction"}
_P64 = {"config", "fix", "quant_mode", "alt_m", "range_m", "hdot_mps", "vdown_mps", "vy_mps",
        "frame_rot_mrad", "mass_kg", "tgo_guess_s", "t_ref_s"}


def builtin_names() -> list[str]:
    return sorted(p.stem for p in BUILTIN.glob("*.toml"))


def _num(x, what: str, lo=None, hi=None, lo_open=False, hi_open=False) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise InputError(f"{what} must be a number, not {x!r}")
    x = float(x)
    if not math.isfinite(x):
        raise InputError(f"{what} must be finite, not {x!r}")
    if lo is not None and (x < lo or (lo_open and x == lo)):
        raise InputError(f"{what} = {x:g} is out of range (must be {'>' if lo_open else '>='} {lo:g})")
    if hi is not None and (x > hi or (hi_open and x == hi)):
        raise InputError(f"{what} = {x:g} is out of range (must be {'<' if hi_open else '<='} {hi:g})")
    return x


def _keys(tbl, allowed: set, where: str) -> None:
    if not isinstance(tbl, dict):
        raise InputError(f"[{where}] must be a table")
    extra = sorted(set(tbl) - allowed)
    if extra:
        raise InputError(f"unknown key {extra[0]!r} in [{where}]")


def read_scenario_file(path: str | Path) -> dict:
    """Parse a scenario file; TOML errors become one-line InputErrors."""
    p = Path(path)
    try:
        with open(p, "rb") as fh:
            raw = tomllib.load(fh)
    except FileNotFoundError:
        raise InputError(f"scenario file not found: {p}") from None
    except IsADirectoryError:
        raise InputError(f"scenario path is a directory: {p}") from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"malformed TOML in {p}: {exc}") from None
    except UnicodeDecodeError:
        raise InputError(f"scenario file is not UTF-8 text: {p}") from None
    return raw


def resolve(scenario: str | None) -> tuple[str, dict]:
    """A built-in name or a file path -> (name, raw TOML dict)."""
    scenario = scenario or "apollo13-p66"
    if scenario in builtin_names():
        return scenario, read_scenario_file(BUILTIN / f"{scenario}.toml")
    if scenario.endswith(".toml") or "/" in scenario or Path(scenario).is_file():
        return scenario, read_scenario_file(scenario)
    raise InputError(f"unknown scenario {scenario!r} (built in: {', '.join(builtin_names())})")


def validate(raw: dict, programs: list[str], padload_names) -> dict:
    """Check a raw scenario dict and return it normalised (JSON-serialisable)."""
    _keys(raw, _TOP, "top level")
    sc = raw.get("scenario")
    if sc is None:
        raise InputError("missing [scenario] table")
    _keys(sc, _SCEN, "scenario")
    out: dict = {}
    out["name"] = str(sc.get("name", "unnamed"))
    out["description"] = str(sc.get("description", ""))
    prog = sc.get("program", revisions.DEFAULT)
    if prog not in programs:
        raise InputError(f"unknown program {prog!r} (known: {', '.join(programs)})")
    out["program"] = prog
    out["duration_s"] = _num(sc.get("duration_s", 120.0), "scenario.duration_s", 0, 3600, lo_open=True)
    out["after_touchdown_s"] = _num(sc.get("after_touchdown_s", 2.0), "scenario.after_touchdown_s", 0, 600)
    seed = sc.get("seed", 1)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise InputError(f"scenario.seed must be a non-negative integer, not {seed!r}")
    out["seed"] = seed
    init = raw.get("initial", {})
    _keys(init, _INIT, "initial")
    oi = {}
    for k, v in init.items():
        if k == "cdu_deg":
            if not isinstance(v, list) or len(v) != 3:
                raise InputError("initial.cdu_deg must be a list of three angles")
            oi[k] = [_num(a, "initial.cdu_deg", -360, 360) for a in v]
        elif k == "h_m":
            oi[k] = _num(v, "initial.h_m", 0, 20000, lo_open=True)
        elif k == "mass_kg":
            oi[k] = _num(v, "initial.mass_kg", 2000, 20000)
        else:
            oi[k] = _num(v, f"initial.{k}", -1e5, 1e5)
    out["initial"] = oi
    opts = raw.get("options", {})
    _keys(opts, _OPTS, "options")
    oo = {"lrbypass": False, "flundisp": False, "job_cost_scale": 1.0}
    if "radar_interlock" in opts:          # only when given: configs without it stay as they were
        oo["radar_interlock"] = opts["radar_interlock"]
        if not isinstance(oo["radar_interlock"], bool):
            raise InputError("options.radar_interlock must be true or false")
    for k in ("lrbypass", "flundisp"):
        if k in opts:
            if not isinstance(opts[k], bool):
                raise InputError(f"options.{k} must be true or false")
            oo[k] = opts[k]
    if "job_cost_scale" in opts:
        oo["job_cost_scale"] = _num(opts["job_cost_scale"], "options.job_cost_scale", 0, 10, lo_open=True)
    att = opts.get("attitude", DEFAULT_ATTITUDE)
    if att not in ATTITUDE_MODELS:
        raise InputError(f"options.attitude must be one of {', '.join(ATTITUDE_MODELS)}, not {att!r}")
    if att != DEFAULT_ATTITUDE:
        oo["attitude"] = att
    if "dap_deadband_deg" in opts:
        if att != "rigidbody":
            raise InputError("options.dap_deadband_deg needs options.attitude = 'rigidbody' (the LM131R1 DAP)")
        oo["dap_deadband_deg"] = _num(opts["dap_deadband_deg"], "options.dap_deadband_deg", 0, 5, lo_open=True)
    out["options"] = oo
    pl = raw.get("padload", {})
    if not isinstance(pl, dict):
        raise InputError("[padload] must be a table")
    for k, v in pl.items():
        if k not in padload_names:
            raise InputError(f"unknown padload name {k!r}")
        _num(v, f"padload.{k}")
    out["padload"] = dict(pl)
    out["tloss"] = _tloss(raw.get("tloss", {"percent": 0.0}), out["duration_s"])
    if "disturbance" in raw:               # only then: configs without one stay as they were
        dist = _disturbance(raw["disturbance"])
        if oo.get("attitude", DEFAULT_ATTITUDE) != "rigidbody":
            raise InputError("[disturbance] needs options.attitude = 'rigidbody' (the LM131R1 DAP on the rigid body)")
        out["disturbance"] = dist
        if "cdu_offset" in dist:
            if "percent" not in out["tloss"]:
                raise InputError("disturbance.cdu_offset adds its CDU counter cycles to the stolen time: "
                                 "[tloss] must then be a constant percent")
            # the stolen-time model includes the offset's counter cycles (tloss/models.py tloss_model)
            out["tloss"]["cdu_offset"] = dict(dist["cdu_offset"], until_s=out["duration_s"])
    crew = raw.get("crew", [])
    if not isinstance(crew, list):
        raise InputError("[[crew]] must be an array of tables")
    events = []
    last = -1.0
    for i, ev in enumerate(crew):
        _keys(ev, {"t_s", "action", "value", "prio", "manual_thrust_N", "interval_s"}, f"crew #{i + 1}")
        if "t_s" not in ev or "action" not in ev:
            raise InputError(f"crew event #{i + 1} needs t_s and action")
        t = _num(ev["t_s"], f"crew #{i + 1} t_s", 0)
        if t > out["duration_s"]:
            raise InputError(f"crew event #{i + 1} at {t:g} s is after the end ({out['duration_s']:g} s)")
        if t < last:
            raise InputError(f"crew events are not in time order (#{i + 1} at {t:g} s)")
        last = t
        a = ev["action"]
        if not isinstance(a, str) or a not in _ACTIONS:
            raise InputError(f"unknown crew action {a!r} (known: {', '.join(sorted(_ACTIONS))})")
        e = {"t_s": t, "action": a}
        v = ev.get("value")
        if a == "rod_click":
            if v not in (1, -1) or isinstance(v, bool):
                raise InputError(f"crew #{i + 1}: rod_click value must be +1 or -1")
        elif a == "throttle":
            if v not in ("auto", "manual"):
                raise InputError(f"crew #{i + 1}: throttle value must be 'auto' or 'manual'")
            if "manual_thrust_N" in ev:
                e["manual_thrust_N"] = _num(ev["manual_thrust_N"], f"crew #{i + 1} manual_thrust_N", 0, 50000)
        elif a == "attitude":
            if v not in ("auto", "hold"):
                raise InputError(f"crew #{i + 1}: attitude value must be 'auto' or 'hold'")
        elif a == "engine_arm":
            if not isinstance(v, bool):
                raise InputError(f"crew #{i + 1}: engine_arm value must be true or false")
        elif a == "lpd_click":
            if not isinstance(v, dict) or not v or set(v) - {"az", "el"} or any(
                    isinstance(x, bool) or not isinstance(x, int) or not -20 <= x <= 20 for x in v.values()):
                raise InputError(f"crew #{i + 1}: lpd_click value must be {{az = n, el = n}} (integers -20..20)")
        elif a == "keys":
            e.update(_crew_keys(ev, i))
        elif a == "extra_jobs":
            if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= 20:
                raise InputError(f"crew #{i + 1}: extra_jobs value must be an integer 1..20")
            p = ev.get("prio", 0o10)
            if isinstance(p, bool) or not isinstance(p, int) or not 1 <= p <= 0o37:
                raise InputError(f"crew #{i + 1}: prio must be an integer 1..31 (octal 01..037)")
            e["prio"] = p
        if v is not None:
            e["value"] = v
        events.append(e)
    out["crew"] = events
    if "p64" in raw:                      # only then: configs without P64 stay as they were
        if not revisions.get(prog).has_p64:
            with_p64 = [n for n in programs if revisions.get(n).has_p64]
            raise InputError(f"program {prog} has no P64 data, so the scenario cannot start in P64 "
                             f"(programs with P64 data: {', '.join(with_p64)})")
        out["p64"] = _p64(raw["p64"])
    if "p63" in raw:                      # start at PDI in P63 (jobs/p63.py)
        if "p64" in raw:
            raise InputError("[p63] and [p64] exclude each other: a run starts at PDI or at high gate")
        if not revisions.get(prog).has_p64:
            with_p64 = [n for n in programs if revisions.get(n).has_p64]
            raise InputError(f"program {prog} has no P63/P64 data, so the scenario cannot start at PDI "
                             f"(programs with them: {', '.join(with_p64)})")
        from guidance.p64.program import load_program as p64_data
        if not p64_data(prog).pdi:
            raise InputError(f"program {prog}: the P63 start at PDI is modelled for Luminary 099 only (its "
                             f"P63IGN/P63ZOOM, TTFINCR and R-form displays; apollo11.md 3.8); {prog}'s P64 data "
                             f"name no PDI data")
        out["p63"] = _p63(raw["p63"])
    return out


def _p63(t) -> dict:
    """[p63]: start at PDI in P63 (jobs/p63.py); overrides of guidance/p64/data/pdi_luminary099.toml."""
    _keys(t, _P63, "p63")
    o = {"start": "pdi"}
    if "start" in t and t["start"] != "pdi":
        raise InputError(f"p63.start must be 'pdi', not {t['start']!r}")
    rng = {"mass_pdi": (5000, 20000), "ttf_guess": (-2000, -10), "vign": (0, 3000), "rignx": (-2e5, 2e5),
           "rignz": (-2e6, 0), "tland_after_pdi": (0, 3600), "zoomtime": (0, 100),
           "ignition_thrust_fraction": (0.1, 1.0)}
    for k, (lo, hi) in rng.items():
        if k in t:
            o[k] = _num(t[k], f"p63.{k}", lo, hi)
    return o


def _crew_keys(ev: dict, i: int) -> dict:
    """A "keys" crew event: a keyed sequence the DSKY model knows and the spacing of its keys."""
    if ev.get("value") not in _KEYED:
        raise InputError(f"crew #{i + 1}: keys value must be one of {', '.join(_KEYED)}")
    return {"interval_s": _num(ev.get("interval_s", KEY_INTERVAL_S), f"crew #{i + 1} interval_s", 0.05, 10)}


def _triple(v, what: str, lo=None, hi=None, lo_open=False) -> list:
    if not isinstance(v, list) or len(v) != 3:
        raise InputError(f"{what} must be a list of three numbers")
    return [_num(x, what, lo, hi, lo_open=lo_open) for x in v]


def _disturbance(t) -> dict:
    """[disturbance]: the open-loop CDU offset and the closed-loop torque (guidance/plant/disturbance.py)."""
    _keys(t, _DIST, "disturbance")
    out = {}
    if "cdu_offset" in t:
        c = t["cdu_offset"]
        _keys(c, _CDU_OFFSET, "disturbance.cdu_offset")
        if "amplitude_deg" not in c:
            raise InputError("disturbance.cdu_offset needs amplitude_deg")
        upd = _num(c.get("update_ms", 10.0), "disturbance.cdu_offset.update_ms", 0, 1000, lo_open=True)
        if (upd * TICKS_PER_MS) != int(upd * TICKS_PER_MS) or int(upd * TICKS_PER_MS) % TICKS_PER_MS:
            raise InputError("disturbance.cdu_offset.update_ms must be a whole number of milliseconds")
        out["cdu_offset"] = {"amplitude_deg": _num(c["amplitude_deg"], "disturbance.cdu_offset.amplitude_deg", 0, 20),
                             "periods_s": _triple(c.get("periods_s", [7.0, 11.0, 13.0]),
                                                  "disturbance.cdu_offset.periods_s", 0, 1e4, lo_open=True),
                             "update_ms": upd}
    if "torque" in t:
        q = t["torque"]
        _keys(q, _TORQUE, "disturbance.torque")
        tq = {"constant_nm": _triple(q.get("constant_nm", [0.0, 0.0, 0.0]), "disturbance.torque.constant_nm",
                                     -1e5, 1e5),
              "amplitude_nm": _triple(q.get("amplitude_nm", [0.0, 0.0, 0.0]), "disturbance.torque.amplitude_nm",
                                      -1e5, 1e5),
              "period_s": _triple(q.get("period_s", [1.0, 1.0, 1.0]), "disturbance.torque.period_s", 0, 1e4,
                                  lo_open=True),
              "phase_deg": _triple(q.get("phase_deg", [0.0, 0.0, 0.0]), "disturbance.torque.phase_deg", -360, 360)}
        out["torque"] = tq
    if not out:
        raise InputError("[disturbance] needs cdu_offset and/or torque")
    return out


def _p64(t) -> dict:
    """[p64]: start at high gate in P64 (jobs/p64.py); Memo 194 configuration and the high-gate state."""
    if isinstance(t, dict) and "program" in t:
        raise InputError("p64.program is not a key: the [scenario] program decides the P64 data")
    _keys(t, _P64, "p64")
    o = {"config": "B", "fix": False, "quant_mode": "m194"}
    if "config" in t:
        if t["config"] not in ("A", "B", "C"):
            raise InputError(f"p64.config must be 'A', 'B' or 'C', not {t['config']!r}")
        o["config"] = t["config"]
    if "fix" in t:
        if not isinstance(t["fix"], bool):
            raise InputError("p64.fix must be true or false")
        o["fix"] = t["fix"]
    if "quant_mode" in t:
        if t["quant_mode"] not in ("m194", "coordinate", "none"):
            raise InputError(f"p64.quant_mode must be 'm194', 'coordinate' or 'none', not {t['quant_mode']!r}")
        o["quant_mode"] = t["quant_mode"]
    rng = {"alt_m": (100, 20000), "range_m": (0, 1e5), "hdot_mps": (-500, 500), "vdown_mps": (-500, 2000),
           "vy_mps": (-100, 100), "frame_rot_mrad": (-100, 100), "mass_kg": (2000, 20000),
           "tgo_guess_s": (10, 1000), "t_ref_s": (0, 3600)}
    for k, (lo, hi) in rng.items():
        if k in t:
            o[k] = _num(t[k], f"p64.{k}", lo, hi)
    return o


MAX_ONSET_S = 3600.0
"""The latest TLOSS onset (``[tloss] onset_s``): the longest scenario (``duration_s`` <= 3600)."""


def _tloss(t, duration_s: float) -> dict:
    if not isinstance(t, dict):
        raise InputError("[tloss] must be a table")
    _keys(t, {"percent", "profile", "sources", "bursts", "rr_cdu", "onset_s"}, "tloss")
    given = [k for k in ("percent", "profile", "sources", "bursts", "rr_cdu") if k in t]
    if len(given) != 1:
        raise InputError("[tloss] needs exactly one of percent, profile, sources, bursts, rr_cdu")
    out = _tloss_model(t, given[0])
    if "onset_s" in t:
        out["onset_s"] = _onset(t["onset_s"], out)
    return out


def _onset(v, model: dict) -> float:
    """[tloss] onset_s: the TLOSS starts at this time, s (none before it; tloss.models says what it
    means for each model).  An onset after the end of the run is allowed: nothing is stolen then."""
    onset = _num(v, "tloss.onset_s", 0, MAX_ONSET_S)
    if "bursts" in model and onset:
        b = model["bursts"]
        period = ms_to_ticks(b["period_ms"])
        if seconds_to_ticks(onset) + ms_to_ticks(b["phase_ms"]) % period >= period:
            raise InputError(f"tloss.onset_s = {onset:g} s with bursts: the first block (onset + phase_ms) must "
                             f"come within the first period ({b['period_ms']:g} ms); use a constant, profile "
                             "or sources for a later onset")
    return onset


def _tloss_model(t: dict, k: str) -> dict:
    v = t[k]
    if k == "rr_cdu":
        return _rr_cdu(v)
    if k == "percent":
        return {"percent": _num(v, "tloss.percent", 0, 100, hi_open=True)}
    if k == "profile":
        if not isinstance(v, list) or not v:
            raise InputError("tloss.profile must be a non-empty list of [time_s, percent]")
        pts = []
        last = -1.0
        for p in v:
            if not isinstance(p, list) or len(p) != 2:
                raise InputError("tloss.profile points must be [time_s, percent]")
            ts = _num(p[0], "tloss.profile time", 0)
            if ts < last:
                raise InputError(f"tloss.profile times decrease ({last:g} then {ts:g})")
            last = ts
            pts.append([ts, _num(p[1], "tloss.profile percent", 0, 100, hi_open=True)])
        return {"profile": pts}
    if k == "sources":
        if not isinstance(v, list) or not v:
            raise InputError("tloss.sources must be a non-empty list of tables")
        srcs = []
        for s in v:
            _keys(s, {"rate", "start_s", "stop_s"}, "tloss.sources")
            rate = _num(s.get("rate"), "tloss.sources rate", 0, 85000)
            a = _num(s.get("start_s", 0.0), "tloss.sources start_s", 0)
            b = s.get("stop_s")
            if b is not None:
                b = _num(b, "tloss.sources stop_s", a)
            srcs.append({"rate": rate, "start_s": a, "stop_s": b})
        total = sum(s["rate"] for s in srcs)
        if total * TICKS_PER_MCT >= TICKS_PER_SECOND:
            raise InputError("tloss.sources steal 100 % or more of the processor")
        return {"sources": srcs}
    _keys(v, {"mct", "period_ms", "phase_ms"}, "tloss.bursts")
    mct = _num(v.get("mct"), "tloss.bursts mct", 1, 1e6)
    per = _num(v.get("period_ms"), "tloss.bursts period_ms", 0, 1e5, lo_open=True)
    ph = _num(v.get("phase_ms", 0.0), "tloss.bursts phase_ms", 0)
    if mct * TICKS_PER_MCT >= per * TICKS_PER_MS:
        raise InputError("tloss.bursts steal 100 % or more of the processor")
    return {"bursts": {"mct": int(mct), "period_ms": per, "phase_ms": ph}}


def _rr_cdu(v) -> dict:
    """[tloss] rr_cdu: the rendezvous-radar CDUs as counter sources (apollo11.md 2.3): one source per
    channel at machine.toml's rate times ``scale``, switched on from start_s to stop_s (None: to the end)."""
    from executive.data_tables import machine_constants

    _keys(v, {"start_s", "stop_s", "scale"}, "tloss.rr_cdu")
    cdu = machine_constants()["counters"]["rr_cdu"]
    scale = _num(v.get("scale", 1.0), "tloss.rr_cdu scale", 0, 1)
    a = _num(v.get("start_s", 0.0), "tloss.rr_cdu start_s", 0)
    b = v.get("stop_s")
    if b is not None:
        b = _num(b, "tloss.rr_cdu stop_s", a)
    rate = cdu["rate_per_channel"] * scale
    return {"sources": [{"rate": rate, "start_s": a, "stop_s": b} for _ in range(cdu["channels"])]}


# --- --set KEY=VALUE (command-line overrides of any scenario key) ----------------------------------

_TLOSS_MODELS = ("percent", "profile", "sources", "bursts", "rr_cdu")


def parse_set(text: str) -> tuple[str, object]:
    """``KEY=VALUE`` -> (KEY, value).  KEY is a dotted path into the scenario file (``initial.h_m``,
    ``scenario.duration_s``, ``padload.TAUHZ``, ``tloss.profile``, ``p64.config``, ``crew``); VALUE is a
    TOML value (``40.0``, ``true``, ``[[0.0, 0.0], [30.0, 20.0]]``, ``{ mct = 100, period_ms = 10.0 }``,
    ``"text"``), or, when it does not parse as one, the text itself (``p64.config=A``)."""
    key, sep, value = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise InputError(f"--set {text!r}: use KEY=VALUE (e.g. initial.h_m=30)")
    parts = key.split(".")
    if any(not p for p in parts):
        raise InputError(f"--set {text!r}: {key!r} is not a dotted key")
    if parts[0] not in _TOP:
        raise InputError(f"--set {key}: unknown table {parts[0]!r} (known: {', '.join(sorted(_TOP))})")
    if len(parts) == 1 and parts[0] != "crew":
        raise InputError(f"--set {key}: name a key of [{key}], e.g. {key}.<key>=VALUE")
    try:
        v = tomllib.loads(f"v = {value.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        v = value.strip()
    return key, v


def apply_sets(raw: dict, sets) -> dict:
    """A copy of the raw scenario dict with each (KEY, value) of ``sets`` put in place (see
    ``parse_set``), in order.  Setting one of [tloss]'s models (``tloss.percent``, ``tloss.profile``
    ...) replaces the table, which holds exactly one.  Nothing is checked here: ``validate`` checks the
    result exactly as it checks a file."""
    import copy

    out = copy.deepcopy(raw)
    for key, value in sets or ():
        parts = key.split(".") if isinstance(key, str) else list(key)
        if parts == ["crew"]:
            out["crew"] = copy.deepcopy(value)
            continue
        if parts[0] == "tloss" and len(parts) >= 2 and parts[1] in _TLOSS_MODELS:
            t = out.get("tloss")
            if not isinstance(t, dict) or parts[1] not in t:      # the onset is not a model: it stays
                out["tloss"] = {"onset_s": t["onset_s"]} if isinstance(t, dict) and "onset_s" in t else {}
        node = out
        for i, p in enumerate(parts[:-1]):
            nxt = node.get(p)
            if nxt is None:
                nxt = node[p] = {}
            elif not isinstance(nxt, dict):
                raise InputError(f"--set {key}: {'.'.join(parts[:i + 1])} is not a table")
            node = nxt
        node[parts[-1]] = copy.deepcopy(value)
    return out


# --- `tloss scenarios --show NAME`: a scenario as a commented template ---------------------------

FIELDS = {
    "scenario": [
        ("name", '"my-scenario"', "the name reports carry"),
        ("description", '"one line"', "shown by `tloss scenarios`"),
        ("program", f'"{revisions.DEFAULT}"', "a program revision (`tloss programs`)"),
        ("duration_s", "120.0", "longest simulated time, s (0 < duration_s <= 3600)"),
        ("after_touchdown_s", "2.0", "keep running this long after touchdown, s"),
        ("seed", "1", "random seed: it changes only the landing-radar noise (`--seed`)"),
    ],
    "initial": [
        ("h_m", "40.0", "nav-base height above the surface, m"),
        ("vz_mps", "0.0", "vertical velocity, m/s, up positive"),
        ("vh_mps", "0.0", "horizontal velocity, m/s, downrange (or vx_down_mps / vy_mps)"),
        ("vx_down_mps", "0.0", "downrange velocity, m/s"),
        ("vy_mps", "0.0", "cross-range velocity, m/s"),
        ("y_m", "0.0", "cross-range position, m"),
        ("z_m", "0.0", "downrange position, m"),
        ("mass_kg", "7000.0", "LM mass, kg (2000..20000; default: the plant's)"),
        ("cdu_deg", "[0.0, 0.0, 0.0]", "IMU gimbal angles, deg"),
        ("thrust_N", "0.0", "descent-engine thrust at t = 0, N (default: hover thrust)"),
        ("manual_thrust_N", "0.0", "thrust under manual throttle, N"),
    ],
    "options": [
        ("lrbypass", "false", "LRBYPASS: no radar reads, radar jobs or R12 processing"),
        ("flundisp", "false", "FLUNDISP: P66 passes end without a display"),
        ("job_cost_scale", "1.0", "multiplies every job cost of the cost table (sensitivity)"),
        ("radar_interlock", "true", "RADSTALL's two-readers check, BAILOUT 1210/31210 (on by default, as every listing)"),
        ("attitude", '"rigidbody"', 'the rigid-body LM under the LM131R1 DAP; "approximation": the old stand-in'),
        ("dap_deadband_deg", "1.0", "the DAP's deadband, deg (default: the program's own, 0.3 in P64/P66)"),
    ],
    "disturbance": [
        ("cdu_offset", "{ amplitude_deg = 1.5, periods_s = [7.0, 11.0, 13.0], update_ms = 10.0 }",
         "open loop: A sin(2 pi t / T) per CDU axis on what the DAP reads; 1 MCT per count"),
        ("torque", "{ constant_nm = [0.0, 0.0, 0.0], amplitude_nm = [0.0, 200.0, 0.0], "
                   "period_s = [1.0, 11.0, 1.0], phase_deg = [0.0, 0.0, 0.0] }",
         "closed loop: a body torque c + a sin(2 pi t / T + phase) per axis (P, Q, R)"),
    ],
    "tloss": [
        ("percent", "0.0", "constant TLOSS, % of processor time stolen (0 <= percent < 100)"),
        ("profile", "[[0.0, 0.0], [120.0, 60.0]]", "piecewise linear: [time_s, percent] points"),
        ("sources", "[{ rate = 6400, start_s = 0.0, stop_s = 60.0 }]", "counter inputs, 1 MCT per count"),
        ("bursts", "{ mct = 128, period_ms = 10.0, phase_ms = 0.0 }", "discrete blocks of stolen time"),
        ("rr_cdu", "{ start_s = 0.0, stop_s = 150.0, scale = 1.0 }",
         "Apollo 11's rendezvous-radar CDUs: 2 x 6,400 counts/s (15 %) times scale"),
        ("onset_s", "0.0", "the TLOSS starts at this time, s (none before; its place in the 2-s cycle is its phase)"),
    ],
    "p63": [
        ("start", '"pdi"', "start at PDI: P63IGN, P63ZOOM at ZOOMTIME, the braking phase (jobs/p63.py)"),
        ("mass_pdi", "15151.0", "LM mass at PDI, kg (data: guidance/p64/data/pdi_luminary099.toml)"),
        ("ttf_guess", "-664.4", "first guess of the braking-phase time to go, s (GUIDDURN)"),
        ("vign", "1690.26", "IGNALG target speed at throttle-up, m/s (VIGN)"),
        ("rignx", "-39782.0", "IGNALG target RGU x (up), m (RIGNX)"),
        ("rignz", "-436656.0", "IGNALG target RGU z (downrange), m (RIGNZ)"),
        ("tland_after_pdi", "846.05", "TLAND after PDI, s: XP through the site then"),
        ("zoomtime", "26.0", "ZOOMTIME, s (P63ZOOM after TIG)"),
        ("ignition_thrust_fraction", "0.1", "DPS thrust before FLATOUT, fraction of F_NOM"),
    ],
    "p64": [
        ("config", '"B"', "Memo 194 configuration A | B | C"),
        ("fix", "false", "the memo's fix (|LAND| doubled first: 1/16-m grid)"),
        ("quant_mode", '"m194"', "m194 | coordinate | none"),
        ("alt_m", "2200.0", "high-gate altitude, m"),
        ("range_m", "7900.0", "range to the site, m"),
        ("hdot_mps", "-45.0", "vertical velocity, m/s"),
        ("vdown_mps", "150.0", "downrange velocity, m/s"),
        ("vy_mps", "0.0", "cross-range velocity, m/s"),
        ("frame_rot_mrad", "0.0", "guidance-frame rotation, mrad"),
        ("mass_kg", "7000.0", "LM mass, kg"),
        ("tgo_guess_s", "149.0", "first time-to-go guess, s"),
        ("t_ref_s", "0.0", "reference time, s"),
    ],
}
"""Every key of every scenario table with an example value and its meaning (the template of
``template``; ``validate`` is the authority on ranges)."""

CREW_ACTIONS = [
    'action = "rod_click"   value = +1 (less descent rate) or -1',
    'action = "throttle"    value = "auto" | "manual"  (manual_thrust_N = ...)',
    'action = "attitude"    value = "auto" | "hold"',
    'action = "engine_arm"  value = true | false',
    'action = "proceed"     PROCEED on the flashing V06N60 (in P64: V06N64, P64CEED)',
    'action = "extra_jobs"  value = 8  prio = 0o10   (a burst of extra NOVAC jobs: a load study)',
    'action = "lpd_click"   value = { az = 1, el = -2 }  (LPD redesignation clicks, P64)',
    'action = "keys"        value = "V16N68E" | "KEYREL" | "V57E" | "V05N09E"  interval_s = 0.5  (DSKY keys, one KEYRUPT1 each)',
]


def toml_value(v) -> str:
    """A value as TOML (inline tables and arrays): what ``--set`` and the template write."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        r = repr(v)
        return r if ("." in r or "e" in r or "n" in r) else r + ".0"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_toml_key(k)} = {toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"no TOML form for {v!r}")


def _toml_key(k: str) -> str:
    return k if k.replace("_", "").replace("-", "").isalnum() and not k[:1].isdigit() else toml_value(k)


def _line(key: str, value: str, doc: str, on: bool) -> str:
    text = f"{'' if on else '# '}{key} = {value}"
    return f"{text:<44} # {doc}"


def template(name: str) -> str:
    """The built-in scenario `name` as a commented TOML template: its own keys set, every other key
    commented out with an example value, each with what it means.  The text is a valid scenario file
    that validates to the same configuration as the built-in."""
    if name not in builtin_names():
        raise InputError(f"unknown scenario {name!r} (built in: {', '.join(builtin_names())})")
    text = (BUILTIN / f"{name}.toml").read_text(encoding="utf-8")
    raw = tomllib.loads(text)
    head = [ln for ln in text.splitlines() if ln.startswith("#")]
    first_table = next((i for i, ln in enumerate(text.splitlines()) if ln.startswith("[")), 0)
    head = [ln for ln in text.splitlines()[:first_table] if ln.startswith("#")]
    out = [f"# Scenario {name!r} as a template: `tloss scenarios --show {name} > my.toml`, edit it, then",
           "# `tloss run --scenario my.toml`.  Lines commented out are the keys this scenario leaves at",
           "# their defaults, with an example value; a table left out entirely takes the defaults.",
           "# Any key can also be set on the command line: --set TABLE.KEY=VALUE (e.g. --set initial.h_m=30).",
           "# The seed changes only the landing-radar noise.", ""]
    out += head + ([""] if head else [])
    for table in ("scenario", "initial", "options", "disturbance", "padload", "tloss", "p64", "p63"):
        have = raw.get(table)
        if table == "p63" and have is None:
            continue
        if table == "padload":
            if have:
                out.append("[padload]                                    # overrides of the program's "
                           "padload, by listing name")
                out += [f"{_toml_key(k)} = {toml_value(v)}" for k, v in have.items()]
            else:
                out.append('# [padload]                                  # overrides by listing name: '
                           'TAUHZ = 5.0, "2LATE466" = 150 ...')
            out.append("")
            continue
        if table == "p64" and have is None:
            out.append("# [p64]                                      # start at high gate in P64 ([initial] "
                       "is then ignored); keys (example values: the Apollo 14 high gate, p64_guidance.md 6.2):")
            out += ["#   " + _line(k, v, d, True) for k, v, d in FIELDS["p64"]]
            out.append("")
            continue
        on_table = have is not None
        doc = {"scenario": "", "initial": "the LM at t = 0", "options": "",
               "disturbance": "validation disturbances of the attitude loop (rigidbody only)",
               "tloss": "exactly one of the four models", "p64": "start at high gate in P64",
               "p63": "start at PDI in P63 (Luminary 099)"}[table]
        head_line = f"{'' if on_table else '# '}[{table}]"
        out.append(f"{head_line:<44} # {doc}" if doc else head_line)
        have = have or {}
        for k, example, d in FIELDS[table]:
            if k in have:
                out.append(_line(k, toml_value(have[k]), d, True))
            else:
                out.append(_line(k, example, d, False))
        out.append("")
    crew = raw.get("crew") or []
    for ev in crew:
        out.append("[[crew]]")
        out += [f"{_toml_key(k)} = {oct(v) if k == 'prio' and isinstance(v, int) else toml_value(v)}"
                for k, v in ev.items()]
        out.append("")
    out.append("# [[crew]]                                   # the crew's script, in time order: t_s = ..., then")
    out += [f"#   {a}" for a in CREW_ACTIONS]
    return "\n".join(out).rstrip() + "\n"
