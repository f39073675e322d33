import os
import sys

import pytest

sys.path.insert(0, os.path.dirname(__file__))  # fake_runner importable here and in workers

import fake_runner  # noqa: E402


@pytest.fixture
def fake(monkeypatch):
    """Replace tloss.runner's API with the fake runner (in this process)."""
    import tloss.runner as r

    for name in ("build_config", "run", "scenarios", "programs"):
        monkeypatch.setattr(r, name, getattr(fake_runner, name), raising=False)
    return fake_runner
