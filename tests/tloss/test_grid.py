from decimal import Decimal

import pytest

from tloss.errors import InputError
from tloss.grid import fmt, parse_grid


def test_range_is_inclusive_and_exact():
    g = parse_grid("0:0.3:0.1")
    assert [fmt(x) for x in g] == ["0", "0.1", "0.2", "0.3"]
    assert g[-1] == Decimal("0.3")  # float accumulation would give 0.30000000000000004 or miss it


def test_default_grid_has_61_points():
    g = parse_grid("0:60:1")
    assert len(g) == 61 and fmt(g[0]) == "0" and fmt(g[-1]) == "60"


def test_fine_range_hits_stop_exactly():
    g = parse_grid("10:20:0.05")
    assert len(g) == 201 and fmt(g[-1]) == "20"


def test_step_not_dividing_stops_below():
    assert [fmt(x) for x in parse_grid("0:10:3")] == ["0", "3", "6", "9"]


def test_comma_list_sorted_deduplicated():
    assert [fmt(x) for x in parse_grid("20, 5,10,5.0")] == ["5", "10", "20"]


def test_fmt_has_no_exponent():
    assert fmt(Decimal("1E+1")) == "10" and fmt(Decimal("12.50")) == "12.5"


@pytest.mark.parametrize("bad", ["", "a:b:c", "0:10:0", "0:10:-1", "10:0:1", "0:1:2:3", "nan",
                                 "5,x", "0:100:1", "-1", "inf", "0:1e9:0.0001"])
def test_bad_grids(bad):
    with pytest.raises(InputError):
        parse_grid(bad)
