"""The `tloss` command line: run, sweep, timeline, budget, study (atlas, memo143), scenarios, programs.

Conventions: results go to stdout and nothing else does (progress and notes go to stderr, the
progress bar only when stderr is a terminal); every error is one line on stderr with exit
status 2 (bad input) or 1 (a failure of the program itself), never a traceback (set
TLOSS_DEBUG=1 to see one); every output file is written atomically; a FILE of ``-`` is stdout and
an input TRACE of ``-`` is stdin.  Human output is rounded (``human_summary``); ``--json`` keeps full
precision.  ``add_set_option(parser)`` gives a sub-command ``--set KEY=VALUE`` (any scenario key,
validated as the file is), which ``_build_config(args, tloss, seed)`` passes on.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from importlib.metadata import PackageNotFoundError, version

from executive.clock import TICKS_PER_SECOND, seconds_to_ticks

from .check import add_check_parser, add_run_check_option, check_run
from .errors import InputError
from .recording import trace_header


class UsageError(Exception):
    """A command-line syntax error (argparse)."""


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, no usage dump
        raise UsageError(f"{self.prog}: {message} (see {self.prog} --help)")


class Formatter(argparse.RawDescriptionHelpFormatter):
    pass


def _version() -> str:
    try:
        return version("lgc-tloss")
    except PackageNotFoundError:  # pragma: no cover
        return "unknown"


def _runner():
    from . import runner

    return runner


def _scenario_args(p, tloss_help="TLOSS in percent of processor time stolen (default: the scenario's)"):
    p.add_argument("--scenario", metavar="NAME|FILE",
                   help="a built-in scenario (see `tloss scenarios`) or a scenario TOML file "
                        "(default: the built-in default scenario)")
    p.add_argument("--program", metavar="NAME",
                   help="program revision (see `tloss programs`; default: the scenario's)")
    if tloss_help:
        p.add_argument("--tloss", metavar="PERCENT", type=_percent, help=tloss_help)
        p.add_argument("--seed", metavar="N", type=_int,
                       help="random seed: it changes only the landing-radar noise (default: the scenario's)")
    p.add_argument("--job-cost-scale", metavar="X", type=_percent, dest="job_cost_scale",
                   help="multiply every job cost of the cost table by X, for sensitivity studies "
                        "(default: the scenario's, normally 1)")


def _percent(s: str) -> float:
    import math

    try:
        v = float(s)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{s!r} is not a number") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"{s!r} is not a finite number")
    return v


def _int(s: str) -> int:
    try:
        return int(s)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{s!r} is not an integer") from None


def _pos_int(s: str) -> int:
    v = _int(s)
    if v < 1:
        raise argparse.ArgumentTypeError(f"{s!r} must be at least 1")
    return v


MAX_SECONDS = 86400.0          # --from/--to beyond a day: no scenario runs that long (duration_s <= 3600)


def _seconds(s: str) -> float:
    v = _percent(s)
    if v < 0:
        raise argparse.ArgumentTypeError(f"{s!r} must not be negative")
    if v > MAX_SECONDS:
        raise argparse.ArgumentTypeError(f"{s!r} is beyond any run (at most {MAX_SECONDS:g} s)")
    return v


def _set_value(text: str):
    from .scenario import parse_set

    try:
        return parse_set(text)
    except InputError as e:
        raise argparse.ArgumentTypeError(str(e).removeprefix("--set ")) from None


def add_set_option(parser) -> None:
    """Add ``--set KEY=VALUE`` (repeatable) to a sub-command that runs a scenario; `_build_config`
    passes the pairs on (``args.sets``).  Used by run, sweep, timeline and budget."""
    parser.add_argument("--set", metavar="KEY=VALUE", dest="sets", action="append", type=_set_value,
                        help="override any scenario key, as in the scenario file (repeatable): "
                             "initial.h_m=30, scenario.duration_s=60, options.lrbypass=true, "
                             "tloss.profile=[[0,0],[60,40]], padload.TAUHZ=5 (see `tloss scenarios --show NAME`)")


def add_phase_option(parser) -> None:
    """Add ``--phase S`` (the TLOSS onset, [tloss] onset_s) to a sub-command that runs a scenario;
    `_build_config` passes it on (``args.phase``).  Used by run, sweep, timeline and budget."""
    parser.add_argument("--phase", metavar="S", type=_seconds,
                        help="TLOSS onset, s: no TLOSS before it, the scenario's (or --tloss's) from it on "
                             "(sets [tloss] onset_s; its place in the 2-s READACCS cycle, which starts at "
                             "every even second, is its phase; default: the scenario's, normally 0)")


def _sets(args):
    """The --set pairs as a list of [KEY, value] (None without any)."""
    sets = getattr(args, "sets", None)
    return [[k, v] for k, v in sets] if sets else None


def _build_config(args, tloss=None, seed=None):
    r = _runner()
    kw = {"sets": _sets(args)} if _sets(args) else {}
    if getattr(args, "phase", None) is not None:
        kw["onset_s"] = args.phase
    return r.build_config(scenario=args.scenario, program=args.program,
                          tloss=tloss, seed=seed, job_cost_scale=getattr(args, "job_cost_scale", None), **kw)


def _scenario_tloss(scenario, sets=None):
    """The scenario's own TLOSS model (after --set) when it is not a constant, else None."""
    try:
        from .scenario import apply_sets, resolve

        _, raw = resolve(scenario)
        own = apply_sets(raw, sets).get("tloss")
    except Exception:
        return None
    return own if isinstance(own, dict) and own and "percent" not in own else None


def _dump(obj) -> str:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=False)


def _out(text: str) -> None:
    sys.stdout.write(text)
    sys.stdout.flush()


def _write_output(path: str, text: str) -> None:
    from .atomic import write_text

    try:
        write_text(path, text)
    except OSError as e:
        raise InputError(f"cannot write {path}: {e.strerror or e}") from None


def _check_dir(path: str) -> None:
    d = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(d):
        raise InputError(f"cannot write {path}: no directory {d}")
    if not os.access(d, os.W_OK):
        raise InputError(f"cannot write {path}: directory {d} is not writable")


# --- tloss run -----------------------------------------------------------------------------------

def _num(x, digits: int = 2, strip: bool = False) -> str:
    """A float rounded for people to `digits` decimals (`strip`: without trailing zeros); '?' for None."""
    if x is None:
        return "?"
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        return str(x)
    s = f"{x:.{digits}f}"
    if strip and "." in s:
        s = s.rstrip("0").rstrip(".")
    return s[1:] if s.startswith("-") and float(s) == 0 else s


def _g(x) -> str:
    """A setting (a TLOSS percentage, a time) as written: up to 3 decimals, no trailing zeros."""
    return _num(x, 3, strip=True)


def tloss_words(model) -> str:
    """A TLOSS model in words: 'TLOSS 25 %', 'TLOSS profile 0 -> 60 % (peak 60 %)' ..."""
    if not isinstance(model, dict):
        return "TLOSS ?"
    if model.get("onset_s"):
        rest = {k: v for k, v in model.items() if k != "onset_s"}
        return f"{tloss_words(rest)} from {_g(model['onset_s'])} s (none before)"
    if "percent" in model:
        return f"TLOSS {_g(model['percent'])} %"
    if "profile" in model:
        pts = model["profile"]
        vals = " -> ".join(f"{_g(p)} %" for _, p in pts[:4]) + (" -> ..." if len(pts) > 4 else "")
        return (f"TLOSS profile {vals} over {_g(pts[0][0])}-{_g(pts[-1][0])} s "
                f"(peak {_g(max(p for _, p in pts))} %)")
    if "sources" in model:
        return f"TLOSS from {len(model['sources'])} counter source(s)"
    if "bursts" in model:
        b = model["bursts"]
        return f"TLOSS in bursts of {b.get('mct')} MCT every {_g(b.get('period_ms'))} ms"
    return "TLOSS ?"


def _alarm_line(alarms: list) -> list[str]:
    from .results import ALARM_WORDS

    if not alarms:
        return ["alarms: none"]
    by: dict[str, list] = {}
    for a in alarms:
        by.setdefault(str(a.get("code")), []).append(a.get("t_s"))
    parts = []
    for code, ts in by.items():
        when = f"at {_num(ts[0], 1)} s" if len(ts) == 1 else f"x{len(ts)}, first at {_num(ts[0], 1)} s"
        parts.append(f"{code} {when}")
    lines = [f"alarms ({len(alarms)}): " + "; ".join(parts)]
    for code in by:
        if code in ALARM_WORDS:
            lines.append(f"  {code}: {ALARM_WORDS[code]}")
    lines += _holders_lines(alarms)
    return lines


HOLDERS_SHOWN = 5
"""Pool alarms whose holders the human summary lists (the JSON has them all)."""


def _holders_lines(alarms: list) -> list[str]:
    """One line per pool alarm (core sets, VACs, waitlist) with who held the pools, the first few."""
    from .metrics import holders_words

    pool = [a for a in alarms if a.get("holders")]
    lines = []
    for a in pool[:HOLDERS_SHOWN]:
        prog = f" ({a['program']})" if a.get("program") else ""
        lines.append(f"  {a.get('code')} at {_num(a.get('t_s'), 1)} s{prog}: {holders_words(a['holders'])}")
    if len(pool) > HOLDERS_SHOWN:
        lines.append(f"  ... and {len(pool) - HOLDERS_SHOWN} more pool alarms (holders in --json)")
    return lines


def human_summary(s: dict, lateness_test: bool | None = None) -> str:
    """The summary of `tloss run` for people: rounded numbers, plain words (`--json` keeps them all).
    `lateness_test`: whether the program has the 2LATE466 test (None: not known)."""
    from .results import touchdown_criteria_text, touchdown_exceeded, touchdown_outcome

    g = s.get
    p66 = g("p66") or {}
    lat = p66.get("lateness_s") or {}
    model = g("tloss_model")
    tl = tloss_words(model) if model is not None else f"TLOSS {_g(g('tloss_percent'))} %"
    lines = [f"{g('scenario')} / {g('program')}, {tl}, seed {g('seed')}: {_num(g('sim_end_s'), 1, strip=True)} s simulated"]
    passes = p66.get("servicer_passes") or 0
    if not passes:
        lines.append("P66: no pass ran")
    else:
        s66 = f"P66: {passes} passes, {p66.get('omissions')} omitted, {p66.get('throttlings')} throttlings"
        if lateness_test is False:
            s66 += f" ({g('program')} has no lateness test: no pass can be omitted)"
        else:
            s66 += (f"; lateness (2LATE466 test, TIME - PIPTIME) max {_num(lat.get('max'))} s, "
                    f"mean {_num(lat.get('mean'))} s")
        lines.append(s66)
    lines += _alarm_line(g("alarms") or [])
    lines.append(f"restarts: {g('restarts')}; most jobs in RODCOMP at once: {g('rodcomp_max_concurrency')}")
    td = g("touchdown")
    if td:
        outcome = touchdown_outcome(td)
        why = touchdown_exceeded(td)
        word = outcome + (f": {', '.join(why)} over the limit" if why else "")
        lines.append(f"touchdown at {_num(td.get('t_s'), 1)} s: vz {_num(td.get('vz_mps'))} m/s, "
                     f"vh {_num(td.get('vh_mps'))} m/s, tilt {_num(td.get('tilt_deg'), 1)} deg ({word})")
        if not passes and not g("p64"):
            lines.append("  P66 never ran: the LM came down on its entry thrust, not under P66")
        lines.append(f"  ({touchdown_criteria_text()})")
    else:
        end = g("end_state")
        if end:
            lines.append(f"touchdown: none before the end of the run; at {_num(end.get('t_s'), 1, strip=True)} s the LM was at "
                         f"{_num(end.get('h_m'), 1)} m, vz {_num(end.get('vz_mps'))} m/s, "
                         f"vh {_num(end.get('vh_mps'))} m/s")
        else:
            lines.append("touchdown: none before the end of the run")
    cpu = g("cpu") or {}

    def pc(x):
        return "?" if x is None else f"{100 * x:.1f} %"

    lines.append(f"cpu: busy {pc(cpu.get('busy'))}, idle {pc(cpu.get('idle'))}, "
                 f"stolen {pc(cpu.get('stolen'))}; largest throttle step "
                 f"{_num((g('throttle') or {}).get('max_step_pct'), 1)} %")
    lines += _budget_lines(cpu)
    dap = g("dap")
    if dap:
        lines.append(dap_line(dap, g("sim_end_s")))
    return "\n".join(lines) + "\n"


def _budget_lines(cpu) -> list:
    from .budget import summary_lines

    return summary_lines(cpu)


def _lateness_test(cfg) -> bool | None:
    """Whether the run's program (with its padload overrides) has the 2LATE466 lateness test."""
    try:
        from .recording import checker_section

        return bool(checker_section(cfg)["promises"]["lateness_test"])
    except Exception:  # a stand-in runner's config, or no such program: not known
        return None


def _end_state(lm) -> dict:
    st = lm.state()
    return {k: st[k] for k in ("t_s", "h_m", "vz_mps", "vh_mps", "tilt_deg")}


def _execute(cfg, trace=None) -> dict:
    """Run one descent; the summary gains ``end_state`` (the LM at the end of the run: t_s, h_m,
    vz_mps, vh_mps, tilt_deg, from ``runner.Run.lm``) when the real runner is in use."""
    r = _runner()
    if getattr(r.run, "__module__", None) == r.__name__ and hasattr(r, "Run"):
        one = r.Run(cfg, trace)
        summary = one.execute()
        summary["end_state"] = _end_state(one.lm)
        return summary
    return r.run(cfg, trace=trace) if trace is not None else r.run(cfg)


def _note_tloss_replaced(args) -> None:
    """Say so (stderr) when --tloss replaces a scenario's own TLOSS model that is not a constant."""
    if getattr(args, "tloss", None) is None:
        return
    own = _scenario_tloss(args.scenario, _sets(args))
    if own is not None:
        print(f"tloss: note: --tloss {_g(args.tloss)} replaces the scenario's own TLOSS model "
              f"({tloss_words(own)}) with a constant", file=sys.stderr)

def dap_line(dap: dict, sim_end_s) -> str:
    """The DAP summary in one line: passes and their cost, T6RUPTs and jet firings (per minute), GTS, overruns."""
    minutes = (sim_end_s or 0.0) / 60.0

    def per_min(n):
        return f"{n / minutes:.0f}/min" if minutes > 0 else "?"

    def r(x):
        return "?" if x is None else f"{x:.0f}"

    return (f"DAP: {dap.get('passes')} passes of {r(dap.get('mct_min'))}-{r(dap.get('mct_max'))} MCT "
            f"(mean {r(dap.get('mct_mean'))}), {dap.get('gts_passes')} on the trim gimbal; "
            f"{dap.get('t6rupts')} T6RUPTs ({per_min(dap.get('t6rupts', 0))}), {dap.get('rcs_firings')} jet "
            f"firings ({per_min(dap.get('rcs_firings', 0))}); overruns {dap.get('overruns')}")


def trace_text(records, path: str, meta: dict) -> str:
    """The trace written by `tloss run --trace FILE`, in the format of its extension: .csv, .json
    (perfetto), .vcd, .html, .txt, else JSON lines of records [tick, kind, name, [data...]]."""
    from . import timeline

    ext = os.path.splitext(path)[1].lower()
    fmt = timeline.EXTENSIONS.get(ext)
    if fmt:
        return timeline.render(fmt, records, meta=meta)
    return None  # the trace-file format (executive.tracefile), written by write_trace_file


def write_trace_file(records, path: str, meta: dict) -> None:
    text = trace_text(records, path, meta)
    if text is not None:
        _write_output(path, text)
        return
    from executive.tracefile import write_trace

    try:
        write_trace(records, path, header=meta)
    except OSError as e:
        raise InputError(f"cannot write {path}: {e.strerror or e}") from None


def read_trace_file(path: str) -> list:
    """Records from a trace file: .csv (tloss timeline --format csv) or a trace file
    (executive.tracefile JSON lines)."""
    from .timeline import csvfmt

    if path == "-":
        return _records_from_stdin()
    if path.lower().endswith(".csv"):
        try:
            with open(path, encoding="utf-8", newline="") as f:
                return csvfmt.read(f.read())
        except OSError as e:
            raise InputError(f"cannot read {path}: {e.strerror or e}") from None
        except (KeyError, ValueError, TypeError) as e:
            raise InputError(f"{path}: not a trace CSV ({e})") from None
    from executive.tracefile import TraceFileError, load_trace

    try:
        return load_trace(path)
    except TraceFileError as e:
        raise InputError(str(e)) from None


def _recorded_tloss(path: str):
    """The stolen-time model a trace file's header recorded (None for a CSV, stdin or an old header):
    with it a timeline draws discrete bursts as bursts, without it as their mean fraction."""
    if path == "-" or path.lower().endswith(".csv"):
        return None
    from executive.tracefile import TraceFileError, load_trace_with_header

    try:
        header = load_trace_with_header(path)[0]
    except TraceFileError as e:
        raise InputError(str(e)) from None
    return (header.get("checker") or {}).get("tloss")


def _summary_text(args, summary, cfg) -> str:
    return _dump(summary) + "\n" if args.json else human_summary(summary, _lateness_test(cfg))


def _records_from_stdin() -> list:
    """Records of a trace file (or a trace CSV) read from stdin (`--input -`)."""
    import tempfile

    from executive.tracefile import TraceFileError, load_trace

    from .timeline import csvfmt

    data = sys.stdin.read()
    if data.startswith("tick,") or data.startswith("\ufefftick,"):
        try:
            return csvfmt.read(data)
        except (KeyError, ValueError, TypeError) as e:
            raise InputError(f"stdin: not a trace CSV ({e})") from None
    with tempfile.TemporaryDirectory(prefix="tloss-stdin-") as d:
        path = os.path.join(d, "stdin.jsonl")
        with open(path, "w", encoding="utf-8") as f:
            f.write(data)
        try:
            return load_trace(path)
        except TraceFileError as e:
            raise InputError(str(e).replace(path, "stdin")) from None


def cmd_run(args) -> int:
    r = _runner()
    cfg = _build_config(args, args.tloss, args.seed)
    _note_tloss_replaced(args)
    to_stdout = args.trace == "-"
    trace = None
    if args.trace and not to_stdout:
        _check_dir(args.trace)
    if args.trace and not args.check and (to_stdout or trace_text([], args.trace, {}) is None):
        # the trace-file format: stream it to disk as the run goes (bounded memory on long runs);
        # `--trace -` streams to a temporary file, then copies it to stdout (the summary goes to stderr)
        from executive.trace import Trace
        from executive.tracefile import TraceSink

        if not to_stdout and os.path.isdir(args.trace):
            raise InputError(f"cannot write {args.trace}: Is a directory")
        label = getattr(r, "tloss_percent_label", None)
        tl = cfg.get("tloss")
        meta = trace_header(cfg, {"scenario": cfg.get("scenario"), "program": cfg.get("program"),
                                  "tloss_percent": label(tl) if label and tl else None,
                                  "seed": cfg.get("seed")})
        tmpdir = None
        path = args.trace
        if to_stdout:
            import tempfile

            tmpdir = tempfile.TemporaryDirectory(prefix="tloss-trace-")
            path = os.path.join(tmpdir.name, "trace.jsonl")
        try:
            try:
                sink = TraceSink(path, header=meta)
            except OSError as e:
                raise InputError(f"cannot write {args.trace}: {e.strerror or e}") from None
            try:
                summary = _execute(cfg, trace=Trace(detail=True, keep=False, sink=sink))
                sink.close()
            except OSError as e:
                sink.abort()
                raise InputError(f"cannot write {args.trace}: {e.strerror or e}") from None
            except BaseException:
                sink.abort()
                raise
            if to_stdout:
                import shutil

                with open(path, encoding="utf-8") as f:
                    shutil.copyfileobj(f, sys.stdout)
                sys.stdout.flush()
        finally:
            if tmpdir is not None:
                tmpdir.cleanup()
        text = _summary_text(args, summary, cfg)
        if to_stdout:
            sys.stderr.write(text)
        else:
            _out(text)
        return 0
    if args.trace or args.check:  # --check also needs the detailed trace
        from executive.trace import Trace

        trace = Trace(detail=True)
    summary = _execute(cfg, trace)
    header = trace_header(cfg, summary) if trace is not None else None
    if args.trace:
        if to_stdout:       # --check with --trace -: the trace-file format on stdout, the summary on stderr
            _out(_trace_file_text(trace.records, header))
        else:
            write_trace_file(trace.records, args.trace, header)
    status = check_run(trace.records, header) if args.check else 0  # violations: stderr, 1
    text = _summary_text(args, summary, cfg)
    if to_stdout:
        sys.stderr.write(text)
    else:
        _out(text)
    return status


def _trace_file_text(records, header) -> str:
    """The trace-file format (executive.tracefile) as text, through a temporary file."""
    import tempfile

    from executive.tracefile import write_trace

    with tempfile.TemporaryDirectory(prefix="tloss-trace-") as d:
        path = os.path.join(d, "trace.jsonl")
        write_trace(records, path, header=header)
        with open(path, encoding="utf-8") as f:
            return f.read()


def _meta(summary: dict) -> dict:
    return {k: summary.get(k) for k in ("scenario", "program", "tloss_percent", "seed")}


# --- tloss sweep ---------------------------------------------------------------------------------

SWEEP_DEFAULTS = {"tloss": "0:60:1", "seeds": 1, "seed": 0}


def _sweep_defaults(args) -> None:
    """Fill the sweep parameters not given.  With --resume and an existing manifest in --out they
    come from the manifest (so `tloss sweep --out DIR --resume` finishes DIR's sweep); otherwise
    from SWEEP_DEFAULTS.  Parameters given explicitly are kept: if they differ from the sweep in
    DIR, the configuration hash differs and the resume is refused."""
    from .sweep import MANIFEST

    prev = None
    if args.resume and args.out and os.path.exists(os.path.join(args.out, MANIFEST)):
        try:
            with open(os.path.join(args.out, MANIFEST), encoding="utf-8") as f:
                prev = json.load(f).get("sweep")
        except (OSError, ValueError, AttributeError):
            prev = None  # run_sweep reports the unreadable manifest
    if isinstance(prev, dict):
        if args.scenario is None:
            args.scenario = prev.get("scenario")
        if args.program is None:
            args.program = prev.get("program")
        if args.tloss is None and prev.get("tloss_grid"):
            args.tloss = ",".join(str(x) for x in prev["tloss_grid"])
        if args.seeds is None and isinstance(prev.get("seeds"), int):
            args.seeds = prev["seeds"]
        if args.seed is None and isinstance(prev.get("sweep_seed"), int):
            args.seed = prev["sweep_seed"]
        if args.job_cost_scale is None and isinstance(prev.get("job_cost_scale"), (int, float)):
            args.job_cost_scale = prev["job_cost_scale"]
        if not args.sets and isinstance(prev.get("sets"), list):
            args.sets = [tuple(kv) for kv in prev["sets"]]
        if args.phases is None and isinstance(prev.get("phases"), int):
            args.phases = prev["phases"]
        if args.phase is None and isinstance(prev.get("phase_s"), str):
            args.phase = float(prev["phase_s"])
    for k, v in SWEEP_DEFAULTS.items():
        if getattr(args, k) is None:
            setattr(args, k, v)


def cmd_sweep(args) -> int:
    from decimal import Decimal

    from . import plot, sweep
    from .grid import parse_grid
    from .progress import RichProgress
    from .regime import render

    if args.out == "-":
        raise InputError("--out -: a sweep writes a directory, not stdout (the regime table goes to stdout)")
    if args.resume and not args.out:
        raise InputError("--resume needs --out DIR, the directory of the sweep to finish")
    if args.resume and not os.path.exists(os.path.join(args.out, sweep.MANIFEST)):
        raise InputError(f"--resume: {args.out} holds no sweep to finish (no {sweep.MANIFEST}); "
                         "drop --resume to start one")
    _sweep_defaults(args)
    grid = parse_grid(args.tloss)
    plot_files = []
    for p in args.plot or []:
        if p == "-":
            raise InputError("--plot -: a plot is written to a file (.png, .svg, .pdf), not stdout")
        plot_files += [t for t, _ in plot.targets(p)]
    for t in plot_files:          # before any run: a sweep must not run for an hour, then refuse its plot
        if os.path.isdir(t):
            raise InputError(f"cannot write {t}: Is a directory")
        _check_dir(t)
    spec = sweep.Spec(scenario=args.scenario, program=args.program, grid=grid, seeds=args.seeds,
                      job_cost_scale=args.job_cost_scale,
                      sweep_seed=args.seed, sets=_sets(args), phases=args.phases,
                      phase_s=None if args.phase is None else Decimal(repr(args.phase)))
    plan = sweep.make_plan(spec)
    own = _scenario_tloss(args.scenario, spec.sets)
    if own is not None:
        print(f"tloss sweep: note: every run of the sweep has a constant TLOSS from --tloss, in place of the "
              f"scenario's own TLOSS model ({tloss_words(own)})", file=sys.stderr)
    out = args.out or f"tloss-sweep-{plan.config_hash.split(':')[1][:10]}"
    jobs = args.jobs or os.cpu_count() or 1
    if args.executor == "serial":
        jobs = 1
    if args.scheduler and args.executor != "dask":
        raise InputError("--scheduler needs --executor dask")
    def announce(todo, done, workers):
        per = f" x {args.phases} phases" if args.phases else ""
        print(f"tloss sweep: {len(plan.runs)} runs ({len(grid)} TLOSS levels{per} x {args.seeds} seeds), "
              f"{done} already done, {todo} to run on {args.executor} x {workers}, into {out}",
              file=sys.stderr)

    res = sweep.run_sweep(plan, out, executor=args.executor, jobs=jobs, scheduler=args.scheduler,
                          resume=args.resume, batch=args.batch, progress=RichProgress(),
                          plot_files=plot_files, announce=announce,
                          warn=lambda m: print(f"tloss sweep: warning: {m}", file=sys.stderr))
    if res.interrupted:
        print(f"tloss sweep: interrupted after {res.skipped + res.ran} of {len(plan.runs)} runs; "
              f"finish it with the same command and --resume --out {out}", file=sys.stderr)
        return 130
    first = plan.runs[0]
    title = (f"regime table: {first.get('scenario') or args.scenario} / {first.get('program') or args.program}, "
             f"{len(plan.runs)} runs ({len(plan.runs) // len(grid)} per level), config {plan.config_hash[:19]}")
    if args.json:
        _out(_dump(res.regime) + "\n")
    else:
        _out(render(res.regime, title=title))
    rate = f", {res.ran / res.wall_s:.2f} runs/s" if res.ran and res.wall_s > 0 else ""
    print(f"tloss sweep: {res.ran} runs done, {res.skipped} already done, {res.failed} failed, "
          f"{res.wall_s:.1f} s{rate}; results in {out}/results.parquet and results.csv", file=sys.stderr)
    if res.failed:
        print(f"tloss sweep: {res.failed} runs failed (see {out}/journal.jsonl); "
              "--resume retries them", file=sys.stderr)
        return 1
    return 0


# --- tloss study atlas ---------------------------------------------------------------------------

def _names(s: str) -> list[str]:
    names = [x.strip() for x in s.split(",") if x.strip()]
    if not names:
        raise argparse.ArgumentTypeError(f"{s!r} names nothing (a comma list)")
    return names


def _decimal(s: str):
    from decimal import Decimal, InvalidOperation

    try:
        d = Decimal(s.strip())
    except InvalidOperation:
        raise argparse.ArgumentTypeError(f"{s!r} is not a number") from None
    if not d.is_finite() or d <= 0:
        raise argparse.ArgumentTypeError(f"{s!r} must be a number > 0")
    return d


ATLAS_DEFAULTS = {"max_tloss": "60", "step": "0.25", "phases": 8, "seeds": 1, "seed": 0}


def _atlas_defaults(args) -> None:
    """The atlas parameters not given: from the atlas in --out with --resume, else ATLAS_DEFAULTS."""
    from decimal import Decimal

    from .atlas import ATLAS

    prev = None
    if args.resume and args.out and os.path.exists(os.path.join(args.out, ATLAS)):
        try:
            with open(os.path.join(args.out, ATLAS), encoding="utf-8") as f:
                prev = json.load(f).get("atlas")
        except (OSError, ValueError, AttributeError):
            prev = None
    if isinstance(prev, dict):
        for key, name in (("revisions", "revisions"), ("scenarios", "scenarios")):
            if getattr(args, name) is None and isinstance(prev.get(key), list):
                setattr(args, name, prev[key])
        for key in ("max_tloss", "step"):
            if getattr(args, key) is None and isinstance(prev.get(key), str):
                setattr(args, key, Decimal(prev[key]))
        for key, name in (("phases", "phases"), ("seeds", "seeds"), ("sweep_seed", "seed")):
            if getattr(args, name) is None and isinstance(prev.get(key), int):
                setattr(args, name, prev[key])
        if not args.sets and isinstance(prev.get("sets"), list):
            args.sets = [tuple(kv) for kv in prev["sets"]]
    for k, v in ATLAS_DEFAULTS.items():
        if getattr(args, k) is None:
            setattr(args, k, Decimal(v) if isinstance(v, str) else v)


def cmd_study_atlas(args) -> int:
    """`tloss study atlas`: every revision x scenario x TLOSS level x onset phase (tloss.atlas)."""
    from . import atlas
    from .progress import RichProgress

    if args.out == "-":
        raise InputError("--out -: an atlas writes a directory, not stdout (the summary goes to stdout)")
    if args.resume and not args.out:
        raise InputError("--resume needs --out DIR, the directory of the atlas to finish")
    if args.scheduler and args.executor != "dask":
        raise InputError("--scheduler needs --executor dask")
    _atlas_defaults(args)
    if args.max_tloss >= 100:
        raise InputError(f"--max-tloss {args.max_tloss} must be below 100")
    spec = atlas.AtlasSpec(revisions=args.revisions, scenarios=args.scenarios, max_tloss=args.max_tloss,
                           step=args.step, phases=args.phases, seeds=args.seeds, sweep_seed=args.seed,
                           sets=_sets(args))
    plan = atlas.plan_atlas(spec, runner=args.runner,
                            note=lambda m: print(f"tloss study atlas: note: {m}", file=sys.stderr))
    out = args.out or f"tloss-atlas-{plan.config_hash.split(':')[1][:10]}"
    jobs = 1 if args.executor == "serial" else (args.jobs or os.cpu_count() or 1)

    def announce(todo, done, workers):
        print(f"tloss study atlas: {plan.runs} runs in {len(plan.cells)} cells (revision x scenario), "
              f"{done} already done, {todo} to run on {args.executor} x {workers}, into {out}", file=sys.stderr)

    res = atlas.run_atlas(plan, out, executor=args.executor, jobs=jobs, scheduler=args.scheduler,
                          resume=args.resume, batch=args.batch, progress=RichProgress("atlas"),
                          announce=announce,
                          warn=lambda m: print(f"tloss study atlas: warning: {m}", file=sys.stderr))
    if res.interrupted:
        print(f"tloss study atlas: interrupted after {res.skipped + res.ran} of {plan.runs} runs; "
              f"finish it with --resume --out {out}", file=sys.stderr)
        return 130
    if args.json:
        _out(_dump({"config_hash": plan.config_hash, "cells": res.summary}) + "\n")
    else:
        _out(atlas.summary_table(res.summary, plan))
    rate = f", {res.ran / res.wall_s:.2f} runs/s" if res.ran and res.wall_s > 0 else ""
    print(f"tloss study atlas: {res.ran} runs done, {res.skipped} already done, {res.failed} failed, "
          f"{res.wall_s:.1f} s{rate}; results in {out}/atlas.parquet, per cell in {out}/<revision>/<scenario>/",
          file=sys.stderr)
    if res.failed:
        print(f"tloss study atlas: {res.failed} runs failed (see the cells' journal.jsonl); --resume retries them",
              file=sys.stderr)
        return 1
    return 0


# --- tloss timeline ------------------------------------------------------------------------------

def timeline_format(fmt: str | None, output: str | None) -> str:
    """The timeline format: --format, else the -o file's extension (.txt .json .vcd .csv .html .htm),
    else text for stdout; an unknown extension without --format is bad input."""
    from . import timeline

    if fmt is not None:
        return fmt
    if not output or output == "-":
        return "text"
    ext = os.path.splitext(output)[1].lower()
    if ext not in timeline.EXTENSIONS:
        known = " ".join(sorted(timeline.EXTENSIONS))
        raise InputError(f"-o {output}: cannot tell the format from {ext or 'no extension'!r} "
                         f"(known: {known}); name one with --format")
    return timeline.EXTENSIONS[ext]


def cmd_timeline(args) -> int:
    from executive.trace import Trace

    from . import timeline

    fmt = timeline_format(args.format, args.output)
    if args.t_from is not None and args.t_to is not None and args.t_to <= args.t_from:
        raise InputError(f"--to {args.t_to:g} must be after --from {args.t_from:g}")
    if args.output and args.output != "-":
        _check_dir(args.output)
    if args.input:
        if any(getattr(args, k) is not None for k in ("scenario", "program", "tloss", "seed", "phase")) or getattr(args, "sets", None):
            raise InputError("--input renders a recorded trace: drop --scenario/--program/--tloss/--seed/--set/--phase")
        records = read_trace_file(args.input)
        meta = {"trace": "stdin" if args.input == "-" else os.path.basename(args.input)}
        tloss = _recorded_tloss(args.input)
    else:
        from .recording import checker_section

        cfg = _build_config(args, args.tloss, args.seed)
        _note_tloss_replaced(args)
        trace = Trace(detail=True)
        summary = _execute(cfg, trace)
        records, meta = trace.records, _meta(summary)
        tloss = None
        if isinstance(cfg.get("tloss"), dict):          # (a stand-in runner's config has none)
            meta["tloss_words"] = tloss_words(cfg["tloss"])   # a profile by its points, not only its peak
            tloss = checker_section(cfg)["tloss"]      # the exact model: bursts are drawn as bursts
    t_from = None if args.t_from is None else seconds_to_ticks(args.t_from)
    t_to = None if args.t_to is None else seconds_to_ticks(args.t_to)
    end = max((r[0] for r in records), default=0)
    if t_from is not None and t_from >= end:
        hint = ("" if args.input else "; a run ends 2 s after touchdown or at its duration_s: try a longer "
                "scenario (hover-lr-bypassed) or --set initial.h_m=... --set scenario.duration_s=...")
        raise InputError(f"--from {args.t_from:g} s is not before the end of the trace "
                         f"({end / TICKS_PER_SECOND:.1f} s){hint}")
    text = timeline.render(fmt, records, t_from, t_to, meta=meta, tloss=tloss)
    if args.output and args.output != "-":
        _write_output(args.output, text)
    else:
        _out(text)
    return 0


# --- tloss budget --------------------------------------------------------------------------------

def cmd_budget(args) -> int:
    """`tloss budget`: run the scenario at each TLOSS level and print the CPU budget per 2-s cycle."""
    from executive.trace import Trace

    from . import budget
    from .grid import fmt, parse_grid

    if args.input:
        if (any(getattr(args, k) is not None for k in ("scenario", "program", "tloss", "seed", "job_cost_scale", "phase"))
                or getattr(args, "sets", None)):
            raise InputError("--input budgets a recorded trace: drop --scenario/--program/--tloss/--seed/--set/--phase")
    if args.plot:
        budget.check_plot_target(args.plot)      # refuse a bad --plot before running anything
    budgets = []
    if args.input:
        from executive.tracefile import TraceFileError, load_trace_with_header

        try:
            header, records = load_trace_with_header(args.input)
        except TraceFileError as e:
            raise InputError(str(e)) from None
        budgets.append(budget.budget(records, header))
    else:
        from .progress import RichProgress

        levels = [None] if args.tloss is None else [float(fmt(v)) for v in parse_grid(args.tloss)]
        r = _runner()
        cfgs = [_build_config(args, level, args.seed) for level in levels]   # every level checked first
        _note_tloss_replaced(args)
        progress = RichProgress("budget", enabled=None if len(cfgs) > 1 else False)
        progress.start(len(cfgs), 0)
        try:
            for cfg in cfgs:
                trace = Trace(detail=False)
                summary = r.run(cfg, trace=trace)
                budgets.append(budget.budget(trace.records, _meta(summary)))
                progress.advance(1)
        finally:
            progress.stop()
    if args.plot:
        b0 = budgets[0]
        title = " / ".join(str(b0[k]) for k in ("scenario", "program") if b0.get(k))
        budget.plot(budgets, args.plot, title=f"CPU budget per guidance cycle: {title}" if title else "")
    if args.json:
        _out(_dump({"budgets": budgets}) + "\n")
    else:
        _out(budget.table(budgets))
    return 0


# --- listings ------------------------------------------------------------------------------------

def _listing(items) -> str:
    items = list(items)
    w = max((len(n) for n, _ in items), default=0)
    return "".join(f"{n:<{w}}  {d}\n" for n, d in items)


def cmd_scenarios(args) -> int:
    if args.show:
        from .scenario import template

        _out(template(args.show))
        return 0
    _out(_listing(_runner().scenarios()))
    return 0


def cmd_programs(args) -> int:
    _out(_listing(_runner().programs()))
    return 0


# --- the parser ----------------------------------------------------------------------------------

def build_parser() -> Parser:
    """The `tloss` parser: one sub-command per ``_add_*`` function (and tloss.check's `check`)."""
    p = Parser(prog="tloss", formatter_class=Formatter,
               description="Apollo LM Guidance Computer emulator: time loss (TLOSS) studies of P66.",
               epilog="examples:\n  tloss run --json\n  tloss sweep\n"
                      "  tloss timeline --tloss 20 --from 20 --to 24\n"
                      "  tloss timeline --format perfetto -o p66.json\n"
                      "  tloss scenarios --show hover-lr-bypassed\n\n"
                      "A FILE argument of - is stdout (an input TRACE of - is stdin).\n"
                      "Exit status: 0 success, 1 failure (e.g. failed sweep runs), 2 bad input.")
    p.add_argument("--version", action="version", version=f"tloss {_version()}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    sub.required = True

    _add_run(sub)
    _add_sweep(sub)
    _add_timeline(sub)
    _add_budget(sub)
    _add_study(sub)
    _add_listings(sub)
    add_check_parser(sub)
    return p


def _add_run(sub) -> None:
    r = sub.add_parser("run", help="run one descent and print its summary", formatter_class=Formatter,
                       description="Run one scenario and print its summary.",
                       epilog="examples:\n  tloss run\n  tloss run --tloss 25 --json\n"
                              "  tloss run --scenario hover-lr-bypassed --program EARLY-AUTO-P66 --seed 3\n"
                              "  tloss run --tloss 30 --trace run.jsonl  (trace file; .csv .json .vcd .html .txt "
                              "give that timeline format)\n"
                              "  tloss run --tloss 30 --trace - 2>/dev/null | tloss check -  (- is stdout: the "
                              "summary then goes to stderr)\n"
                              "  tloss run --scenario hover-lr-bypassed --set initial.h_m=60 --set scenario.duration_s=60\n\n"
                              "The seed changes only the landing-radar noise.")
    _scenario_args(r)
    add_set_option(r)
    add_phase_option(r)
    r.add_argument("--json", action="store_true", help="print exactly one JSON object (sorted keys)")
    r.add_argument("--trace", metavar="FILE",
                   help="also write the detailed event trace to FILE (- is stdout; the summary then goes "
                        "to stderr)")
    r.set_defaults(func=cmd_run)
    add_run_check_option(r)


def _add_sweep(sub) -> None:
    s = sub.add_parser("sweep", help="run a TLOSS sweep and print the regime table",
                       formatter_class=Formatter,
                       description="Run a scenario over a TLOSS grid (and seeds), in parallel, into an\n"
                                   "output directory (manifest.json, journal.jsonl, results.parquet,\n"
                                   "results.csv, regime.json, regime.png/svg); print the regime table.",
                       epilog="examples:\n  tloss sweep                       (0:60:1 on the default scenario)\n"
                              "  tloss sweep --tloss 0:40:2 --seeds 4 --jobs 2 --out s1\n"
                              "  tloss sweep --tloss 5,10,20 --executor serial\n"
                              "  tloss sweep --out s1 --resume     (finish an interrupted sweep)\n"
                              "  tloss sweep --tloss 0:20:10 --executor dask --jobs 2   (a local Dask cluster; "
                              "--scheduler tcp://HOST:8786 uses a running one)\n"
                              "  tloss sweep --tloss 0:30:5 --plot regime          (also writes regime.png and "
                              "regime.svg here)\n"
                              "  tloss sweep --scenario hover-lr-bypassed --set scenario.duration_s=60 --tloss 0:40:10\n"
                              "  tloss sweep --scenario hover-lr-bypassed --set scenario.duration_s=30 --tloss 20,40 "
                              "--phases 4   (TLOSS onsets at 2, 2.5, 3, 3.5 s)\n\n"
                              "A sweep replaces the scenario's TLOSS model by each constant of --tloss (a note\n"
                              "says so when the scenario has a profile, sources or bursts).")
    _scenario_args(s, tloss_help=None)
    add_set_option(s)
    s.add_argument("--tloss", metavar="GRID",
                   help="TLOSS grid in percent: start:stop:step (stop included) or a comma list "
                        "(default 0:60:1)")
    s.add_argument("--seeds", metavar="N", type=_pos_int,
                   help="seeds (replicates) per TLOSS level (default 1)")
    add_phase_option(s)
    s.add_argument("--phases", metavar="N", type=_pos_int,
                   help="TLOSS onsets per level, evenly spaced across one 2-s guidance cycle: onset k is "
                        "B + k x 2 s / N to the nearest tick, B = --phase or the first READACCS (2 s) "
                        "(default: one, the scenario's)")
    s.add_argument("--seed", metavar="N", type=_int,
                   help="the sweep seed from which every run's seed is derived (default 0)")
    s.add_argument("--jobs", metavar="N", type=_pos_int, help="worker processes (default: CPU count)")
    s.add_argument("--executor", choices=("serial", "process", "dask"), default="process",
                   help="where runs execute (default process)")
    s.add_argument("--scheduler", metavar="ADDRESS",
                   help="Dask scheduler address (default: a local cluster of --jobs workers)")
    s.add_argument("--batch", metavar="N", type=_pos_int, help="runs per task (default: automatic)")
    s.add_argument("--out", metavar="DIR", help="output directory (default tloss-sweep-<config hash>)")
    s.add_argument("--resume", action="store_true",
                   help="finish the sweep in --out (its parameters are the defaults): skip runs done, "
                        "refuse if the configuration changed")
    s.add_argument("--plot", metavar="FILE", action="append",
                   help="also write the plot to FILE (.png, .svg, .pdf; no suffix: both .png and .svg)")
    s.add_argument("--json", action="store_true", help="print the regime as one JSON object instead")
    s.set_defaults(func=cmd_sweep)


def _add_timeline(sub) -> None:
    t = sub.add_parser("timeline", help="render one run's timeline (text, perfetto, vcd, csv, html)",
                       formatter_class=Formatter,
                       description="Run one scenario with the detailed trace and render the interval.",
                       epilog="examples:\n  tloss timeline --tloss 20 --from 20 --to 24\n"
                              "  tloss timeline --scenario hover-lr-bypassed --tloss 30 --from 60 --to 64\n"
                              "  tloss timeline --format perfetto -o p66.json   (open in ui.perfetto.dev)\n"
                              "  tloss timeline --format vcd -o p66.vcd          (open in GTKWave)\n"
                              "  tloss timeline --format csv > trace.csv\n"
                              "  tloss timeline --format html -o p66.html --tloss 30\n"
                              "  tloss run --tloss 30 --trace t.jsonl && tloss timeline --input t.jsonl\n"
                              "  tloss run --tloss 30 --trace - 2>/dev/null | tloss timeline --input - --from 10 --to 12\n\n"
                              "The default run ends 2 s after touchdown (about 30 s): a later --from needs a\n"
                              "longer scenario (hover-lr-bypassed) or --set scenario.duration_s=... with a\n"
                              "higher start (--set initial.h_m=...).")
    _scenario_args(t)
    add_set_option(t)
    add_phase_option(t)
    t.add_argument("--from", dest="t_from", metavar="S", type=_seconds, help="start of the interval (s)")
    t.add_argument("--to", dest="t_to", metavar="S", type=_seconds, help="end of the interval (s)")
    t.add_argument("--format", choices=("text", "perfetto", "vcd", "csv", "html"),
                   help="output format (default: from the -o extension, else text)")
    t.add_argument("-o", "--output", metavar="FILE",
                   help="write to FILE (atomically) instead of stdout (- is stdout); without --format the "
                        "extension names the format: .txt .json .vcd .csv .html")
    t.add_argument("--input", metavar="TRACE",
                   help="render a recorded trace (tloss run --trace FILE: .jsonl trace file or .csv; "
                        "- reads stdin) instead of running a scenario")
    t.set_defaults(func=cmd_timeline)


def _add_budget(sub) -> None:
    b = sub.add_parser("budget", help="where each 2-s guidance cycle's processor time goes",
                       formatter_class=Formatter,
                       description="Run a scenario (at each level of a TLOSS list) and print its CPU budget:\n"
                                   "per 2-s guidance cycle (READACCS to READACCS), the mean and the largest\n"
                                   "share of each job, task, interrupt and of stolen time, and the margin\n"
                                   "left (the idle loop's share: mean and smallest).  Shares are in percent\n"
                                   "of a cycle; EXEC is the Executive's overhead (job level).",
                       epilog="examples:\n  tloss budget\n"
                              "  tloss budget --scenario hover-lr-bypassed --tloss 0,25\n"
                              "  tloss budget --scenario apollo13-p66 --json\n"
                              "  tloss budget --scenario hover-lr-bypassed --tloss 0:30:10 --plot budget.png\n"
                              "  tloss run --tloss 20 --trace t.jsonl && tloss budget --input t.jsonl")
    _scenario_args(b, tloss_help=None)
    add_set_option(b)
    add_phase_option(b)
    b.add_argument("--tloss", metavar="LIST",
                   help="TLOSS levels in percent, as for sweep: start:stop:step (stop included) or a comma "
                        "list (default: the scenario's own TLOSS)")
    b.add_argument("--seed", metavar="N", type=_int, help="random seed (default: the scenario's)")
    b.add_argument("--json", action="store_true", help="print one JSON object {\"budgets\": [...]} instead")
    b.add_argument("--plot", metavar="FILE",
                   help="also write the stacked plot of the shares against TLOSS to FILE "
                        "(.png, .svg, .pdf; no suffix: both .png and .svg)")
    b.add_argument("--input", metavar="TRACE",
                   help="budget a recorded trace file (tloss run --trace FILE) instead of running")
    b.set_defaults(func=cmd_budget)


def _add_study(sub) -> None:
    """`tloss study STUDY`: named studies, one sub-command each (``_add_study_atlas``,
    ``_add_study_memo143``)."""
    st = sub.add_parser("study", help="named studies: atlas (TLOSS at scale, on Dask), memo143",
                        formatter_class=Formatter,
                        description="Named studies, one sub-command each: atlas (every revision x scenario x TLOSS\n"
                                    "level x onset phase, many sweeps run as one resumable command on Dask) and\n"
                                    "memo143 (Luminary Memo 143's automatic-P66 oscillation on the machine).",
                        epilog="examples:\n"
                               "  tloss study memo143 --json\n"
                               "  tloss study atlas --revisions LM131R1 --scenarios hover-lr-bypassed --max-tloss 40 "
                               "--step 20 --phases 2 --set scenario.duration_s=10 --jobs 2 --out atlas1\n\n"
                               "`tloss study atlas --help` and `tloss study memo143 --help` say more.")
    studies = st.add_subparsers(dest="study", metavar="STUDY", parser_class=Parser)
    studies.required = True
    _add_study_atlas(studies)
    _add_study_memo143(studies)


def _add_study_atlas(study_subparsers) -> None:
    a = study_subparsers.add_parser(
        "atlas", help="every revision x scenario x TLOSS level x onset phase, on Dask",
        formatter_class=Formatter,
        description="The TLOSS atlas: every program revision, the scenarios hover-lr-bypassed, hover-lr-on,\n"
                    "hover-disturbed and apollo13-p66 (those in this tree; a missing default one is skipped\n"
                    "with a note), TLOSS 0 to 60 % in 0.25 % steps at 8 onset phases over the 2-s cycle:\n"
                    "about 40,000 runs on Dask (a local cluster of --jobs workers, or --scheduler ADDRESS),\n"
                    "resumable.  Writes atlas.parquet (every run), summary.txt/.json and atlas.png, and per\n"
                    "revision and scenario a sweep directory REVISION/SCENARIO/ with results.parquet,\n"
                    "regime.txt, regime.json and regime.png; prints the summary table.",
        epilog="examples:\n"
               "  tloss study atlas --revisions LM131R1 --scenarios hover-lr-bypassed --max-tloss 40 --step 10 "
               "--phases 2 --set scenario.duration_s=20 --out a1\n"
               "  tloss study atlas --out a1 --resume            (finish an interrupted atlas)\n"
               "  tloss study atlas --scheduler tcp://HOST:8786 --out atlas   (the full atlas on a running cluster)\n"
               "  tloss study atlas --revisions LM131R1,LUMINARY131 --scenarios hover-lr-bypassed --step 1 "
               "--max-tloss 40 --phases 4")
    a.add_argument("--revisions", metavar="LIST", type=_names,
                   help="comma list of program revisions (default: every one, see `tloss programs`)")
    a.add_argument("--scenarios", metavar="LIST", type=_names,
                   help="comma list of scenarios, each of which must exist (default: hover-lr-bypassed, "
                        "hover-lr-on, hover-disturbed, apollo13-p66, those in this tree)")
    a.add_argument("--max-tloss", metavar="PERCENT", type=_decimal, dest="max_tloss",
                   help="highest TLOSS level, %% (default 60)")
    a.add_argument("--step", metavar="PERCENT", type=_decimal, help="TLOSS step, %% (default 0.25)")
    a.add_argument("--phases", metavar="N", type=_pos_int,
                   help="onset phases per level, evenly spaced across the first whole 2-s guidance cycle, "
                        "from the first READACCS at 2 s (default 8)")
    a.add_argument("--seeds", metavar="N", type=_pos_int, help="seeds per level and phase (default 1)")
    a.add_argument("--seed", metavar="N", type=_int, help="the sweep seed (default 0)")
    add_set_option(a)
    a.add_argument("--executor", choices=("dask", "process", "serial"), default="dask",
                   help="where runs execute (default dask)")
    a.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running Dask scheduler (default: a local cluster of --jobs workers)")
    a.add_argument("--jobs", metavar="N", type=_pos_int, help="local workers (default: CPU count)")
    a.add_argument("--batch", metavar="N", type=_pos_int, help="runs per task (default: automatic)")
    a.add_argument("--out", metavar="DIR", help="output directory (default tloss-atlas-<config hash>)")
    a.add_argument("--resume", action="store_true",
                   help="finish the atlas in --out (its parameters are the defaults): skip runs done, "
                        "refuse if the configuration changed")
    a.add_argument("--json", action="store_true", help="print the summary as one JSON object instead")
    a.add_argument("--runner", default="tloss.runner:run", help=argparse.SUPPRESS)   # tests: a stand-in runner
    a.set_defaults(func=cmd_study_atlas)


def _add_listings(sub) -> None:
    sc = sub.add_parser("scenarios", help="list the built-in scenarios, or show one as a template",
                        description="List the built-in scenarios, one a line; with --show NAME print that\n"
                                    "scenario as a commented TOML template (every key, with what it means).",
                        epilog="examples:\n  tloss scenarios\n  tloss scenarios --show hover-lr-bypassed\n"
                               "  tloss scenarios --show apollo13-p66 > my.toml && tloss run --scenario my.toml",
                        formatter_class=Formatter)
    sc.add_argument("--show", metavar="NAME", help="print the built-in scenario NAME as a commented template")
    sc.set_defaults(func=cmd_scenarios)
    pr = sub.add_parser("programs", help="list the program revisions",
                        description="List the program revisions, one a line.",
                        epilog="example:\n  tloss programs", formatter_class=Formatter)
    pr.set_defaults(func=cmd_programs)


def _add_study_memo143(study_subparsers) -> None:
    st = study_subparsers.add_parser(
        "memo143", help="Memo 143's automatic-P66 oscillation on the machine", formatter_class=Formatter,
        description="Run a named study on the machine and print its result.\n"
                    "memo143: Luminary Memo 143's automatic-P66 oscillation with the thrust held\n"
                    "at hover, at the soft throttle stop and at maximum thrust (the rigid-body\n"
                    "plant and the LM131R1 DAP; tloss/memo143.py).",
        epilog="examples:\n  tloss study memo143\n  tloss study memo143 --json\n"
               "  tloss study memo143 --plot memo143.png")
    st.add_argument("--json", action="store_true", help="print exactly one JSON object (sorted keys)")
    st.add_argument("--plot", metavar="FILE",
                    help="also plot the attitude (CDUY) against time to FILE (.png, .svg, .pdf; no suffix: both)")
    st.set_defaults(func=cmd_study)


def cmd_study(args) -> int:
    from . import memo143
    from .plot import targets

    if args.plot:
        targets(args.plot)                        # a bad name is bad input before the runs
    results = [memo143.run_case(c) for c in memo143.CASES]
    keys = ("case", "thrust_n", "k", "period_s", "growth_pct_per_cycle")
    out = {"cases": [{k: r[k] for k in keys} for r in results]}
    if args.plot:
        memo143.plot(results, args.plot)
    if args.json:
        _out(_dump(out) + "\n")
        return 0

    def r1(x, unit=""):
        return "none" if x is None else f"{x:.1f}{unit}"

    lines = ["Memo 143 on the machine (automatic P66, thrust held, 0.3 m/s downrange error):"]
    for c in out["cases"]:
        lines.append(f"  {c['case']:<10} thrust {c['thrust_n'] / 1000:.1f} kN, k {c['k']:.2f}: period "
                     f"{r1(c['period_s'], ' s')}, growth {r1(c['growth_pct_per_cycle'], ' %')} per cycle")
    _out("\n".join(lines) + "\n")
    return 0


def main(argv=None) -> int:
    debug = bool(os.environ.get("TLOSS_DEBUG"))
    try:
        args = build_parser().parse_args(argv)
        return args.func(args)
    except (InputError, UsageError) as e:
        msg = str(e).splitlines()[0] if str(e) else type(e).__name__
        print(f"tloss: error: {msg}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("tloss: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader went away (e.g. `| head`): stop quietly
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except OSError:
            pass
        return 1
    except Exception as e:
        if debug:
            raise
        msg = (str(e).splitlines() or [""])[0]
        print(f"tloss: internal error: {type(e).__name__}: {msg} (TLOSS_DEBUG=1 shows the traceback)",
              file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
