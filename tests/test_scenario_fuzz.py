"""Fuzz of the scenario loader (issue 6, robustness): random TOML documents -- valid scenarios with
random mutations, and random structures of random types -- through a scenario file and
``tloss.runner.build_config`` (and ``tloss.scenario.validate`` directly): the result is either a config
dict (JSON-serialisable, finite) or an ``InputError``, never another exception."""
from __future__ import annotations

import datetime as dt
import json
import math

from hypothesis import HealthCheck, given, settings
from examples_budget import examples
from hypothesis import strategies as st

from jobs.program import program_names
from tloss import runner
from tloss.errors import InputError
from tloss.scenario import validate

# --- a tiny TOML writer: every table inline, so any nesting is one `key = value` line --------------

def _key(k: str) -> str:
    return json.dumps(k, ensure_ascii=False)


def _val(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, (dt.datetime, dt.date, dt.time)):
        return v.isoformat()
    if isinstance(v, list):
        return "[" + ", ".join(_val(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {_val(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def to_toml(doc: dict) -> str:
    return "".join(f"{_key(k)} = {_val(v)}\n" for k, v in doc.items())


# --- strategies ------------------------------------------------------------------------------------

text = st.text(st.characters(blacklist_categories=("Cs",)), max_size=12)
keys = st.one_of(st.sampled_from(["scenario", "initial", "options", "padload", "tloss", "crew", "p64",
                                  "name", "program", "duration_s", "after_touchdown_s", "seed", "h_m",
                                  "vz_mps", "vh_mps", "mass_kg", "cdu_deg", "percent", "profile", "sources",
                                  "bursts", "mct", "period_ms", "phase_ms", "rate", "start_s", "stop_s",
                                  "t_s", "action", "value", "prio", "lrbypass", "job_cost_scale", "TOOFEW",
                                  "2LATE466", "config", "fix", "alt_m"]), text)
scalars = st.one_of(
    st.booleans(), st.integers(-2**63, 2**63 - 1), st.integers(-5, 400),
    st.floats(allow_nan=True, allow_infinity=True), st.floats(-10, 400), text,
    st.sampled_from(["LM131R1", "EARLY-AUTO-P66", "LUMINARY178", "rod_click", "throttle", "attitude",
                     "proceed", "extra_jobs", "lpd_click", "engine_arm", "auto", "manual", "hold", "B"]),
    st.dates(min_value=dt.date(1000, 1, 1)), st.times(),
    st.datetimes(min_value=dt.datetime(1000, 1, 1)))
values = st.recursive(scalars, lambda c: st.lists(c, max_size=4) | st.dictionaries(keys, c, max_size=4),
                      max_leaves=12)

BASE = {
    "scenario": {"name": "fuzz", "program": "LM131R1", "duration_s": 20.0, "seed": 3},
    "initial": {"h_m": 40.0, "vz_mps": -1.0, "vh_mps": 0.5},
    "options": {"lrbypass": True, "job_cost_scale": 1.0},
    "padload": {"TOOFEW": 3},
    "tloss": {"percent": 10.0},
    "crew": [{"t_s": 1.0, "action": "rod_click", "value": 1},
             {"t_s": 2.0, "action": "throttle", "value": "manual", "manual_thrust_N": 12000.0}],
}
TLOSS_TABLES = [{"percent": 10.0}, {"profile": [[0.0, 0.0], [10.0, 30.0]]},
                {"sources": [{"rate": 6400, "start_s": 0.0, "stop_s": 5.0}]},
                {"bursts": {"mct": 80, "period_ms": 10.0, "phase_ms": 1.0}}]


@st.composite
def mutated(draw):
    """A valid scenario with a few random edits: a value replaced, a key added or dropped."""
    doc = json.loads(json.dumps(BASE))
    doc["tloss"] = json.loads(json.dumps(draw(st.sampled_from(TLOSS_TABLES))))
    if draw(st.booleans()):
        doc["p64"] = {"config": draw(st.sampled_from(["A", "B", "C", "D"])), "alt_m": 2000.0}
    for _ in range(draw(st.integers(0, 3))):
        op = draw(st.sampled_from(["set", "drop", "top"]))
        tables = [doc] + [v for v in doc.values() if isinstance(v, dict)] + \
                 [x for v in doc.values() if isinstance(v, list) for x in v if isinstance(x, dict)]
        t = draw(st.sampled_from(tables))
        if op == "set" and t:
            t[draw(st.sampled_from(sorted(t)))] = draw(values)
        elif op == "drop" and t:
            del t[draw(st.sampled_from(sorted(t)))]
        else:
            t[draw(keys)] = draw(values)
    return doc


documents = st.one_of(mutated(), st.dictionaries(keys, values, max_size=6))


def _ok_config(cfg):
    assert isinstance(cfg, dict)
    json.dumps(cfg, allow_nan=False)          # JSON-serialisable and finite


@settings(max_examples=examples(150), deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                                     HealthCheck.too_slow])
@given(doc=documents)
def test_build_config_from_a_random_file(tmp_path, doc):
    p = tmp_path / "fuzz.toml"
    p.write_text(to_toml(doc), encoding="utf-8")
    try:
        cfg = runner.build_config(scenario=str(p))
    except InputError as e:
        assert str(e) and "\n" not in str(e)
        return
    _ok_config(cfg)


@settings(max_examples=examples(200), deadline=None)
@given(doc=documents)
def test_validate_random_dict(doc):
    try:
        cfg = validate(doc, program_names(), {"TOOFEW", "2LATE466", "TAUHZ"})
    except InputError as e:
        assert str(e) and "\n" not in str(e)
        return
    _ok_config(cfg)


@settings(max_examples=examples(60), deadline=None)
@given(tl=st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**20, 10**20), text,
                    st.booleans(), st.none()),
       seed=st.one_of(st.integers(-5, 2**70), st.booleans(), text),
       program=st.one_of(st.none(), text, st.sampled_from(["LM131R1", "LUMINARY210"])))
def test_build_config_overrides(tl, seed, program):
    try:
        cfg = runner.build_config(tloss=tl, seed=seed, program=program)
    except InputError:
        return
    _ok_config(cfg)
