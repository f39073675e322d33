"""Settings shared by the whole test suite.

Property tests draw all their examples only when slow tests are selected (CI's
``-m "slow or not slow"``); the default quick run draws a quarter (tests/support/examples_budget.py).
"""
from __future__ import annotations

import os


def pytest_configure(config):
    expression = (config.getoption("markexpr") or "").replace("not slow", "")
    os.environ["LGC_TLOSS_FULL_PROPERTIES"] = "1" if "slow" in expression else "0"
