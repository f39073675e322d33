"""How many examples a property test draws: all of them in CI's run, a quarter in the quick default run.

The default ``pytest -q`` (marker expression ``not slow``) is the check a developer runs while working;
CI runs ``pytest -q -m "slow or not slow"``.  ``tests/conftest.py`` tells this module which run it is
(``LGC_TLOSS_FULL_PROPERTIES``), before any test module is imported, so a property test written as
``@settings(max_examples=examples(120))`` draws 120 examples in CI and 30 in the quick run.
"""
from __future__ import annotations

import os

__all__ = ["examples", "full_run"]


def full_run() -> bool:
    """True when slow tests are selected (CI's run), so every property test draws all its examples."""
    return os.environ.get("LGC_TLOSS_FULL_PROPERTIES") == "1"


def examples(n: int) -> int:
    """``n`` in the full run, a quarter of it (at least 10) in the quick run."""
    if n < 1:
        raise ValueError(f"a property test needs at least one example, not {n}")
    return n if full_run() else max(10, n // 4)
