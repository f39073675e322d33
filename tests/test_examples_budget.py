"""The property-test example budget (tests/support/examples_budget.py) follows the selected run."""
import pytest

from examples_budget import examples, full_run


def test_budget_follows_the_run(pytestconfig):
    full = "slow" in (pytestconfig.getoption("markexpr") or "").replace("not slow", "")
    assert full_run() is full
    assert examples(120) == (120 if full else 30)
    assert examples(12) == (12 if full else 10)


def test_budget_rejects_no_examples():
    with pytest.raises(ValueError, match="at least one example"):
        examples(0)
