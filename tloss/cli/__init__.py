"""The `tloss` command line: run, sweep, timeline, budget, study (atlas, memo143), scenarios, programs.

Conventions: results go to stdout and nothing else does (progress and notes go to stderr, the
progress bar only when stderr is a terminal); every error is one line on stderr with exit
status 2 (bad input) or 1 (a failure of the program itself), never a traceback (set
TLOSS_DEBUG=1 to see one); every output file is written atomically; a FILE of ``-`` is stdout and
an input TRACE of ``-`` is stdin.  Human output is rounded (``human_summary``); ``--json`` keeps full
precision.  ``add_set_option(parser)`` gives a sub-command ``--set KEY=VALUE`` (any scenario key,
validated as the file is), which ``_build_config(args, tloss, seed)`` passes on.

The package has a module per sub-command (``run``, ``sweep``, ``timeline``, ``budget``, ``study``,
``listings``), what they share (``common``: parser classes, argument types, config building, output;
``summary``: the human run summary; ``traces``: trace files on the command line) and the parser with
``main`` (``parser``).
"""
from __future__ import annotations

from .common import Formatter, Parser, UsageError, add_phase_option, add_set_option, tloss_words
from .parser import build_parser, main
from .summary import _holders_lines, dap_line, human_summary
from .timeline import timeline_format
from .traces import read_trace_file, trace_text, write_trace_file

__all__ = ["main", "build_parser", "Parser", "Formatter", "UsageError", "add_set_option", "add_phase_option",
           "human_summary", "dap_line", "tloss_words", "read_trace_file", "trace_text", "write_trace_file",
           "timeline_format"]
