"""The `tloss` parser (one ``_add_*`` per sub-command) and ``main``."""
from __future__ import annotations

import os
import sys

from ..check import add_check_parser
from ..errors import InputError
from .budget import _add_budget
from .common import Formatter, Parser, UsageError, _version
from .listings import _add_listings
from .run import _add_run
from .study import _add_study
from .sweep import _add_sweep
from .timeline import _add_timeline

__all__ = ['build_parser', 'main']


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


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread as an interrupt: a sweep or study stopped by `kill`, `timeout`
    or a batch system ends as one stopped by Ctrl-C (journal closed, workers shut down, `--resume`
    named), not mid-write."""


def _on_sigterm(signum, frame):
    raise Terminated()


def main(argv=None) -> int:
    import signal
    import threading

    previous = None
    if threading.current_thread() is threading.main_thread():
        previous = signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        return _main(argv)
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _main(argv=None) -> int:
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
