"""The import contracts (pyproject.toml [tool.importlinter], checked by import-linter's `lint-imports`).

CI runs `lint-imports` before the tests (.ci/run); these tests run it too, so a local pytest catches a
broken layer, and show on a copy of the tree that a forbidden import (a function-level one included)
is caught.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("executive", "jobs", "tasks", "guidance", "tloss", "revisions")
REPORTS_MAY_USE = {"executive.trace", "executive.tracefile", "executive.clock", "executive.invariants",
                   "executive.data_tables", "executive.stealing"}
"""What the reports may import from executive: the trace schema and file, the time base (with the
machine.toml reader behind it), the invariant library and the stolen-time mathematics."""

LINT_IMPORTS = shutil.which("lint-imports", path=os.path.dirname(sys.executable)) or shutil.which("lint-imports")
needs_linter = pytest.mark.skipif(LINT_IMPORTS is None,
                                  reason="import-linter is not installed (pip install -e '.[test]')")


def _contracts() -> list[dict]:
    with open(ROOT / "pyproject.toml", "rb") as f:
        return tomllib.load(f)["tool"]["importlinter"]["contracts"]


def _lint(root: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(root))
    return subprocess.run([LINT_IMPORTS, "--no-cache"], cwd=root, capture_output=True, text=True, env=env,
                          timeout=120)


@needs_linter
def test_the_tree_keeps_its_contracts():
    r = _lint(ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    assert f"Contracts: {len(_contracts())} kept, 0 broken." in r.stdout


def test_the_reports_contract_names_every_other_executive_module():
    """A new executive module is forbidden to the reports unless it is added to REPORTS_MAY_USE."""
    reports = next(c for c in _contracts() if c["name"].startswith("the reports"))
    modules = {f"executive.{p.stem}" for p in (ROOT / "executive").glob("*.py") if p.stem != "__init__"}
    missing = modules - REPORTS_MAY_USE - set(reports["forbidden_modules"])
    assert not missing, f"add to the reports contract's forbidden_modules: {sorted(missing)}"
    assert not REPORTS_MAY_USE & set(reports["forbidden_modules"])
    assert set(reports["source_modules"]) == {"tloss.timeline", "tloss.metrics", "tloss.check", "tloss.regime",
                                              "tloss.plot", "tloss.results", "tloss.budget"}


def _copy_tree(tmp_path: Path) -> Path:
    root = tmp_path / "tree"
    for p in PACKAGES:
        shutil.copytree(ROOT / p, root / p, ignore=shutil.ignore_patterns("__pycache__", "data", "scenarios"))
    shutil.copy(ROOT / "pyproject.toml", root / "pyproject.toml")
    return root


@needs_linter
@pytest.mark.parametrize("module, line, broken", [
    # a function-level import in a report, reaching the machine through the flight program
    ("tloss/timeline/text.py", "def _leak():\n    import jobs.program\n",
     "the reports read only the trace and its header"),
    # the machine layer reaching up into the reports package
    ("executive/trace.py", "def _leak():\n    from tloss import metrics\n",
     "executive imports none of guidance, jobs, tasks, tloss"),
    # guidance using the machine
    ("guidance/padload.py", "import executive.clock\n", "guidance imports none of executive, jobs, tasks, tloss"),
    # the checker reading today's padload instead of the trace header
    ("tloss/check.py", "def _leak():\n    from guidance.padload import load_pad\n",
     "the reports read only the trace and its header"),
    ("revisions/__init__.py", "import tloss.errors\n", "revisions imports none of the others"),
])
def test_a_forbidden_import_is_caught(tmp_path, module, line, broken):
    root = _copy_tree(tmp_path)
    assert _lint(root).returncode == 0            # the copy is as clean as the tree
    with open(root / module, "a", encoding="utf-8") as f:
        f.write("\n\n" + line)
    r = _lint(root)
    assert r.returncode != 0
    assert f"{broken} BROKEN" in r.stdout, r.stdout
