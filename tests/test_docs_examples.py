"""Every example in README.md and in every `--help` runs as written (issue 12).

The examples are extracted, not listed here: README.md's fenced code blocks give their lines that start
with ``tloss `` or ``.venv/bin/tloss `` (a trailing ``# comment`` dropped), and each sub-command's
``--help`` epilog gives its ``tloss ...`` lines after "examples:" (a trailing annotation after two
spaces and a parenthesis dropped).  The fast tests check the extraction and that every command line
parses; the slow one runs them all, in order, with ``tloss`` on PATH, in one temporary directory per
README or ``--help`` (an example may use a file or sweep an earlier one of the same text made, as
`--resume` does).
"""
from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"

_COMMENT = re.compile(r"\s+#\s.*$")            # README: `tloss run   # what it does`
_NOTE = re.compile(r"\s{2,}\(.*$")             # --help: `tloss sweep   (what it does)`


def readme_examples(text: str | None = None) -> list[str]:
    """The `tloss ...` lines of README.md's fenced code blocks, with `.venv/bin/tloss` as `tloss`."""
    text = README.read_text(encoding="utf-8") if text is None else text
    out, inside = [], False
    for line in text.splitlines():
        if line.startswith("```"):
            inside = not inside
            continue
        if not inside:
            continue
        cmd = _COMMENT.sub("", line.strip())
        if cmd.startswith(".venv/bin/tloss "):
            cmd = cmd[len(".venv/bin/"):]
        if cmd.startswith("tloss ") or cmd == "tloss":
            out.append(cmd)
    return out


def help_examples() -> list[tuple[str, str]]:
    """(parser, example) for every `tloss ...` line of the epilog of `tloss --help` and of every
    sub-command's `--help`."""
    import argparse

    from tloss.cli import build_parser

    top = build_parser()
    parsers = []

    def walk(name, parser):                       # every sub-command, nested ones (tloss study atlas) too
        parsers.append((name, parser))
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                for sub, p in action.choices.items():
                    walk(f"{name} {sub}", p)
    walk("tloss", top)
    out = []
    for name, p in parsers:
        lines = (p.epilog or "").splitlines()
        on = False
        for line in lines:
            if line.strip() in ("examples:", "example:"):
                on = True
                continue
            if on and not line.strip():
                on = False
            if on and line.strip().startswith("tloss "):
                out.append((name, _NOTE.sub("", line.strip())))
    return out


ALL = [("README.md", c) for c in readme_examples()] + help_examples()


def _commands(example: str) -> list[list[str]]:
    """The `tloss` command lines of a shell example (split at && | ;), redirections dropped."""
    out = []
    for part in re.split(r"&&|\||;", example):
        words, skip = [], False
        for w in shlex.split(part):
            if skip:
                skip = False
            elif re.fullmatch(r"\d?[<>]{1,2}", w):       # `> file`: the target is the next word
                skip = True
            elif not re.match(r"^\d?[<>]", w):          # `2>/dev/null`
                words.append(w)
        if words and words[0] == "tloss":
            out.append(words[1:])
    return out


def test_examples_are_found():
    readme = readme_examples()
    assert len(readme) >= 8, readme
    assert "tloss timeline --scenario hover-lr-bypassed --tloss 30 --from 60 --to 70 --format text" in readme
    helps = help_examples()
    named = {n for n, _ in helps}
    assert {"tloss", "tloss run", "tloss sweep", "tloss timeline", "tloss scenarios", "tloss programs",
            "tloss check", "tloss study", "tloss study atlas", "tloss study memo143",
            "tloss study apollo11"} <= named, named
    # the examples issue 12 found failing are gone
    every = [c for _, c in ALL]
    for gone in ("tloss timeline --tloss 30 --from 60 --to 70 --format text",
                 "tloss timeline --tloss 20 --from 30 --to 40", "tloss timeline --tloss 20 --from 30 --to 34"):
        assert gone not in every


def test_extraction_rules():
    text = "x\n```sh\ntloss run --json      # a comment\n.venv/bin/tloss programs\necho tloss\n```\ntloss no\n"
    assert readme_examples(text) == ["tloss run --json", "tloss programs"]
    assert _commands("tloss run --trace - 2>/dev/null | tloss check -") == [["run", "--trace", "-"], ["check", "-"]]
    assert _commands("tloss timeline --format csv > trace.csv") == [["timeline", "--format", "csv"]]


@pytest.mark.parametrize("where,example", ALL, ids=[f"{w}: {c}" for w, c in ALL])
def test_example_parses(where, example):
    from tloss.cli import build_parser

    cmds = _commands(example)
    assert cmds, example
    for argv in cmds:
        try:
            build_parser().parse_args(argv)
        except Exception as e:      # tloss.cli.UsageError: a syntax error in the example
            pytest.fail(f"{where}: {example!r}: {e}")


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    d = tmp_path_factory.mktemp("examples")
    bindir = d / "bin"
    bindir.mkdir()
    shim = bindir / "tloss"
    shim.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m tloss.cli "$@"\n')
    shim.chmod(0o755)
    env = {k: v for k, v in os.environ.items() if k != "TLOSS_DEBUG"}
    env["PATH"] = str(bindir) + os.pathsep + env.get("PATH", "")
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return d, env


GROUPS: dict[str, list[str]] = {}
for _where, _example in ALL:
    GROUPS.setdefault(_where, []).append(_example)
"""The examples of each README / --help, in their order: a later example may use what an earlier one
wrote (`tloss sweep --out s1 --resume` after the sweep into s1), so one test runs them all, in one
directory, in one process (test processes do not share a module fixture's directory)."""


@pytest.mark.slow
@pytest.mark.parametrize("where", list(GROUPS), ids=list(GROUPS))
def test_examples_run(workdir, where):
    base, env = workdir
    work = base / re.sub(r"[^A-Za-z0-9]+", "-", where)       # one directory per README / --help
    work.mkdir(exist_ok=True)
    for example in GROUPS[where]:
        r = subprocess.run(["bash", "-o", "pipefail", "-c", example], cwd=work, env=env, capture_output=True,
                           text=True, timeout=600, stdin=subprocess.DEVNULL)
        assert r.returncode == 0, f"{where}: {example!r} exit {r.returncode}\n{r.stderr[-2000:]}"
        assert "error" not in r.stderr.lower(), f"{where}: {example!r}\n{r.stderr[-2000:]}"
        assert "Traceback" not in r.stderr
