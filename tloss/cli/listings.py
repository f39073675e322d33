"""`tloss scenarios` and `tloss programs`."""
from __future__ import annotations

from .common import Formatter, _out, _runner

__all__ = ['cmd_scenarios', 'cmd_programs']


def _listing(items) -> str:
    items = list(items)
    w = max((len(n) for n, _ in items), default=0)
    return "".join(f"{n:<{w}}  {d}\n" for n, d in items)


def cmd_scenarios(args) -> int:
    if args.show:
        from ..scenario import template

        _out(template(args.show))
        return 0
    _out(_listing(_runner().scenarios()))
    return 0


def cmd_programs(args) -> int:
    _out(_listing(_runner().programs()))
    return 0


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
