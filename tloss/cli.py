"""The `tloss` command line: run, sweep, timeline, scenarios, programs.

Conventions: results go to stdout and nothing else does (progress and notes go to stderr, the
progress bar only when stderr is a terminal); every error is one line on stderr with exit
status 2 (bad input) or 1 (a failure of the program itself), never a traceback (set
TLOSS_DEBUG=1 to see one); every output file is written atomically.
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
        p.add_argument("--seed", metavar="N", type=_int, help="random seed (default: the scenario's)")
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


def _seconds(s: str) -> float:
    v = _percent(s)
    if v < 0:
        raise argparse.ArgumentTypeError(f"{s!r} must not be negative")
    return v


def _build_config(args, tloss=None, seed=None):
    r = _runner()
    return r.build_config(scenario=args.scenario, program=args.program,
                          tloss=tloss, seed=seed, job_cost_scale=getattr(args, "job_cost_scale", None))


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

def human_summary(s: dict) -> str:
    from .results import touchdown_outcome

    g = s.get
    p66 = g("p66") or {}
    lat = p66.get("lateness_s") or {}
    lines = [f"{g('scenario')} / {g('program')}, TLOSS {g('tloss_percent')} %, seed {g('seed')}: "
             f"{g('sim_end_s')} s simulated"]
    lines.append(f"P66: {p66.get('servicer_passes')} lateness tests, {p66.get('omissions')} omitted, "
                 f"{p66.get('throttlings')} throttlings; lateness max {lat.get('max')} s, "
                 f"mean {lat.get('mean')} s")
    alarms = g("alarms") or []
    if alarms:
        shown = ", ".join(f"{a.get('code')} at {a.get('t_s')} s" for a in alarms[:8])
        more = f" and {len(alarms) - 8} more" if len(alarms) > 8 else ""
        lines.append(f"alarms ({len(alarms)}): {shown}{more}")
    else:
        lines.append("alarms: none")
    lines.append(f"restarts: {g('restarts')}; most jobs in RODCOMP at once: {g('rodcomp_max_concurrency')}")
    td = g("touchdown")
    if td:
        lines.append(f"touchdown at {td.get('t_s')} s: vz {td.get('vz_mps')} m/s, vh {td.get('vh_mps')} m/s, "
                     f"tilt {td.get('tilt_deg')} deg ({touchdown_outcome(td)})")
    else:
        lines.append("touchdown: none before the end of the run")
    cpu = g("cpu") or {}

    def pc(x):
        return "?" if x is None else f"{100 * x:.1f} %"

    lines.append(f"cpu: busy {pc(cpu.get('busy'))}, idle {pc(cpu.get('idle'))}, "
                 f"stolen {pc(cpu.get('stolen'))}; largest throttle step "
                 f"{(g('throttle') or {}).get('max_step_pct')} %")
    dap = g("dap")
    if dap:
        lines.append(dap_line(dap, g("sim_end_s")))
    return "\n".join(lines) + "\n"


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


def cmd_run(args) -> int:
    r = _runner()
    cfg = _build_config(args, args.tloss, args.seed)
    trace = None
    if args.trace:
        _check_dir(args.trace)
    if args.trace and not args.check and trace_text([], args.trace, {}) is None:
        # the trace-file format: stream it to disk as the run goes (bounded memory on long runs)
        from executive.trace import Trace
        from executive.tracefile import TraceSink

        if os.path.isdir(args.trace):
            raise InputError(f"cannot write {args.trace}: Is a directory")
        label = getattr(r, "tloss_percent_label", None)
        tl = cfg.get("tloss")
        meta = trace_header(cfg, {"scenario": cfg.get("scenario"), "program": cfg.get("program"),
                                  "tloss_percent": label(tl) if label and tl else None,
                                  "seed": cfg.get("seed")})
        try:
            sink = TraceSink(args.trace, header=meta)
        except OSError as e:
            raise InputError(f"cannot write {args.trace}: {e.strerror or e}") from None
        try:
            summary = r.run(cfg, trace=Trace(detail=True, keep=False, sink=sink))
            sink.close()
        except OSError as e:
            sink.abort()
            raise InputError(f"cannot write {args.trace}: {e.strerror or e}") from None
        except BaseException:
            sink.abort()
            raise
        _out(_dump(summary) + "\n" if args.json else human_summary(summary))
        return 0
    if args.trace or args.check:  # --check also needs the detailed trace
        from executive.trace import Trace

        trace = Trace(detail=True)
    summary = r.run(cfg, trace=trace) if trace is not None else r.run(cfg)
    header = trace_header(cfg, summary) if trace is not None else None
    if args.trace:
        write_trace_file(trace.records, args.trace, header)
    status = check_run(trace.records, header) if args.check else 0  # violations: stderr, 1
    _out(_dump(summary) + "\n" if args.json else human_summary(summary))
    return status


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
    for k, v in SWEEP_DEFAULTS.items():
        if getattr(args, k) is None:
            setattr(args, k, v)


def cmd_sweep(args) -> int:
    from . import plot, sweep
    from .grid import parse_grid
    from .progress import RichProgress
    from .regime import render

    _sweep_defaults(args)
    grid = parse_grid(args.tloss)
    plot_files = []
    for p in args.plot or []:
        plot_files += [t for t, _ in plot.targets(p)]
    spec = sweep.Spec(scenario=args.scenario, program=args.program, grid=grid, seeds=args.seeds,
                      job_cost_scale=args.job_cost_scale,
                      sweep_seed=args.seed)
    plan = sweep.make_plan(spec)
    out = args.out or f"tloss-sweep-{plan.config_hash.split(':')[1][:10]}"
    jobs = args.jobs or os.cpu_count() or 1
    if args.executor == "serial":
        jobs = 1
    if args.scheduler and args.executor != "dask":
        raise InputError("--scheduler needs --executor dask")
    def announce(todo, done, workers):
        print(f"tloss sweep: {len(plan.runs)} runs ({len(grid)} TLOSS levels x {args.seeds} seeds), "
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
             f"{len(plan.runs)} runs ({args.seeds} per level), config {plan.config_hash[:19]}")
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


# --- tloss timeline ------------------------------------------------------------------------------

def cmd_timeline(args) -> int:
    from executive.trace import Trace

    from . import timeline

    fmt = args.format
    if fmt is None:
        fmt = timeline.EXTENSIONS.get(os.path.splitext(args.output or "")[1].lower(), "text")
    if args.t_from is not None and args.t_to is not None and args.t_to <= args.t_from:
        raise InputError(f"--to {args.t_to} must be after --from {args.t_from}")
    if args.output and args.output != "-":
        _check_dir(args.output)
    if args.input:
        if any(getattr(args, k) is not None for k in ("scenario", "program", "tloss", "seed")):
            raise InputError("--input renders a recorded trace: drop --scenario/--program/--tloss/--seed")
        records = read_trace_file(args.input)
        meta = {"trace": os.path.basename(args.input)}
    else:
        r = _runner()
        cfg = _build_config(args, args.tloss, args.seed)
        trace = Trace(detail=True)
        summary = r.run(cfg, trace=trace)
        records, meta = trace.records, _meta(summary)
    t_from = None if args.t_from is None else seconds_to_ticks(args.t_from)
    t_to = None if args.t_to is None else seconds_to_ticks(args.t_to)
    end = max((r[0] for r in records), default=0)
    if t_from is not None and t_from >= end:
        raise InputError(f"--from {args.t_from} s is not before the end of the trace ({end / TICKS_PER_SECOND:g} s)")
    text = timeline.render(fmt, records, t_from, t_to, meta=meta)
    if args.output and args.output != "-":
        _write_output(args.output, text)
    else:
        _out(text)
    return 0


# --- listings ------------------------------------------------------------------------------------

def _listing(items) -> str:
    items = list(items)
    w = max((len(n) for n, _ in items), default=0)
    return "".join(f"{n:<{w}}  {d}\n" for n, d in items)


def cmd_scenarios(args) -> int:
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
                      "  tloss timeline --tloss 20 --from 30 --to 40\n"
                      "  tloss timeline --format perfetto -o p66.json\n\n"
                      "Exit status: 0 success, 1 failure (e.g. failed sweep runs), 2 bad input.")
    p.add_argument("--version", action="version", version=f"tloss {_version()}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    sub.required = True

    _add_run(sub)
    _add_sweep(sub)
    _add_timeline(sub)
    _add_listings(sub)
    _add_study(sub)
    add_check_parser(sub)
    return p


def _add_run(sub) -> None:
    r = sub.add_parser("run", help="run one descent and print its summary", formatter_class=Formatter,
                       description="Run one scenario and print its summary.",
                       epilog="examples:\n  tloss run\n  tloss run --tloss 25 --json\n"
                              "  tloss run --scenario hover-lr-bypassed --program EARLY-AUTO-P66 --seed 3\n"
                              "  tloss run --tloss 30 --trace run.jsonl  (trace file; .csv .json .vcd .html .txt "
                              "give that timeline format)")
    _scenario_args(r)
    r.add_argument("--json", action="store_true", help="print exactly one JSON object (sorted keys)")
    r.add_argument("--trace", metavar="FILE", help="also write the detailed event trace to FILE")
    r.set_defaults(func=cmd_run)
    add_run_check_option(r)


def _add_sweep(sub) -> None:
    s = sub.add_parser("sweep", help="run a TLOSS sweep and print the regime table",
                       formatter_class=Formatter,
                       description="Run a scenario over a TLOSS grid (and seeds), in parallel, into an\n"
                                   "output directory (manifest.json, journal.jsonl, results.parquet,\n"
                                   "results.csv, regime.json, regime.png/svg); print the regime table.",
                       epilog="examples:\n  tloss sweep                       (0:60:1 on the default scenario)\n"
                              "  tloss sweep --tloss 0:40:0.5 --seeds 4 --jobs 2 --out s1\n"
                              "  tloss sweep --tloss 5,10,20 --executor serial\n"
                              "  tloss sweep --out s1 --resume     (finish an interrupted sweep)\n"
                              "  tloss sweep --executor dask --scheduler tcp://host:8786\n"
                              "  tloss sweep --plot regime          (writes regime.png and regime.svg)")
    _scenario_args(s, tloss_help=None)
    s.add_argument("--tloss", metavar="GRID",
                   help="TLOSS grid in percent: start:stop:step (stop included) or a comma list "
                        "(default 0:60:1)")
    s.add_argument("--seeds", metavar="N", type=_pos_int,
                   help="seeds (replicates) per TLOSS level (default 1)")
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
                       epilog="examples:\n  tloss timeline --tloss 20 --from 30 --to 34\n"
                              "  tloss timeline --format perfetto -o p66.json   (open in ui.perfetto.dev)\n"
                              "  tloss timeline --format vcd -o p66.vcd          (open in GTKWave)\n"
                              "  tloss timeline --format csv > trace.csv\n"
                              "  tloss timeline --format html -o p66.html --tloss 30\n"
                              "  tloss run --tloss 30 --trace t.jsonl && tloss timeline --input t.jsonl")
    _scenario_args(t)
    t.add_argument("--from", dest="t_from", metavar="S", type=_seconds, help="start of the interval (s)")
    t.add_argument("--to", dest="t_to", metavar="S", type=_seconds, help="end of the interval (s)")
    t.add_argument("--format", choices=("text", "perfetto", "vcd", "csv", "html"),
                   help="output format (default: from the -o extension, else text)")
    t.add_argument("-o", "--output", metavar="FILE", help="write to FILE (atomically) instead of stdout")
    t.add_argument("--input", metavar="TRACE",
                   help="render a recorded trace (tloss run --trace FILE: .jsonl trace file or .csv) "
                        "instead of running a scenario")
    t.set_defaults(func=cmd_timeline)


def _add_listings(sub) -> None:
    sc = sub.add_parser("scenarios", help="list the built-in scenarios",
                        description="List the built-in scenarios, one a line.",
                        epilog="example:\n  tloss scenarios", formatter_class=Formatter)
    sc.set_defaults(func=cmd_scenarios)
    pr = sub.add_parser("programs", help="list the program revisions",
                        description="List the program revisions, one a line.",
                        epilog="example:\n  tloss programs", formatter_class=Formatter)
    pr.set_defaults(func=cmd_programs)


def _add_study(sub) -> None:
    st = sub.add_parser("study", help="run a named study (memo143)", formatter_class=Formatter,
                        description="Run a named study on the machine and print its result.\n"
                                    "memo143: Luminary Memo 143's automatic-P66 oscillation with the thrust held\n"
                                    "at hover, at the soft throttle stop and at maximum thrust (the rigid-body\n"
                                    "plant and the LM131R1 DAP; tloss/memo143.py).",
                        epilog="examples:\n  tloss study memo143\n  tloss study memo143 --json\n"
                               "  tloss study memo143 --plot memo143.png")
    st.add_argument("name", choices=("memo143",), help="the study")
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
