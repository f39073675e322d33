"""What every sub-command shares: the parser classes, argument types, ``--set``/``--phase``, building a run's config, running it, and writing output."""
from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version
import argparse
import json
import os
import sys

from ..errors import InputError

__all__ = ['UsageError', 'Parser', 'Formatter', 'MAX_SECONDS', 'add_set_option', 'add_phase_option', 'tloss_words',
           'previous_parameters']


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


def previous_parameters(args, filename: str, key: str):
    """With --resume and --out DIR: the parameters ``key`` of the study whose manifest ``filename`` is in
    DIR (a dict), so that a resume given only --out finishes DIR's study; None otherwise or when the file
    cannot be read (the study's own resume then reports it)."""
    if not (args.resume and args.out and os.path.exists(os.path.join(args.out, filename))):
        return None
    try:
        with open(os.path.join(args.out, filename), encoding="utf-8") as f:
            prev = json.load(f).get(key)
    except (OSError, ValueError, AttributeError):
        return None
    return prev if isinstance(prev, dict) else None


def _runner():
    from .. import runner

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
    from ..scenario import parse_set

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
        from ..scenario import apply_sets, resolve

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
    from ..atomic import write_text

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
    if "rr_cdu" in model:                         # the scenario's word, before validation expands it
        return "TLOSS from the rendezvous-radar CDUs (2 counter sources)"
    if "bursts" in model:
        b = model["bursts"]
        return f"TLOSS in bursts of {b.get('mct')} MCT every {_g(b.get('period_ms'))} ms"
    return "TLOSS ?"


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


def _meta(summary: dict) -> dict:
    return {k: summary.get(k) for k in ("scenario", "program", "tloss_percent", "seed")}
