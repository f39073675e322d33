"""The revision manifest (revisions/manifest.toml): its loader's checks, that code reads it instead of
naming revisions, and that a new revision is one entry."""
from __future__ import annotations

import ast
import copy
import tomllib
from importlib import resources
from pathlib import Path

import pytest

import revisions
from guidance.padload import load_pad
from guidance.p64.program import load_program as p64_program, p64_revisions
from jobs.program import load_program, program_names
from tloss import runner
from tloss.errors import InputError

ROOT = Path(__file__).resolve().parents[2]


def _doc() -> dict:
    with resources.files("revisions").joinpath("manifest.toml").open("rb") as fh:
        return tomllib.load(fh)


def test_names_default_and_get():
    assert revisions.names() == ["LM131R1", "LUMINARY131", "EARLY-AUTO-P66", "LUMINARY210", "LUMINARY178",
                                "LUMINARY099"]
    assert revisions.DEFAULT == "LM131R1"
    r = revisions.get("LUMINARY178")
    assert r.shares == "LUMINARY210" and r.p64 == "luminary178.toml" and r.features["lr_task"] == "R12READ"
    assert revisions.get("LUMINARY131").p64 is None and revisions.get("LUMINARY131").shares is None
    with pytest.raises(Exception):              # frozen
        r.name = "X"


def test_unknown_name_is_a_key_error_naming_the_known_ones():
    with pytest.raises(KeyError, match="LM131R1, LUMINARY131, EARLY-AUTO-P66"):
        revisions.get("LUMINARY99")
    with pytest.raises(TypeError):
        revisions.get(131)


def test_constants_chain_root_first():
    assert revisions.chain("LUMINARY178") == ["LUMINARY210", "LUMINARY178"]
    assert revisions.chain("EARLY-AUTO-P66") == ["LM131R1", "EARLY-AUTO-P66"]
    assert revisions.chain("LM131R1") == ["LM131R1"]


@pytest.mark.parametrize("mutate, message", [
    (lambda d: d["revision"]["LM131R1"]["features"].pop("prio21"), "missing prio21"),
    (lambda d: d["revision"]["LM131R1"]["capabilities"].update(flies=True), "unknown flies"),
    (lambda d: d["revision"]["LM131R1"]["features"]["prio23"].pop("source"), "needs a value and a source"),
    (lambda d: d["revision"]["LM131R1"].update(shares="LUMINARY178", ) or
     d["revision"]["LUMINARY210"].update(shares="LM131R1"), "loops"),
    (lambda d: d["revision"]["LUMINARY131"].update(shares="LUMINARY99"), "unknown revision 'LUMINARY99'"),
    (lambda d: d.update(default="LUMINARY99"), "default"),
    (lambda d: d["revision"]["LM131R1"].pop("padload"), "missing padload"),
])
def test_loader_rejects_bad_entries(mutate, message):
    doc = copy.deepcopy(_doc())
    mutate(doc)
    with pytest.raises(ValueError, match=message):
        revisions.Manifest(doc)


def test_every_feature_and_capability_has_a_source():
    for n in revisions.names():
        r = revisions.get(n)
        assert set(r.features) == set(revisions.FEATURES) and all(r.feature_sources.values()), n
        assert set(r.capabilities) == set(revisions.CAPABILITIES) and all(r.capability_sources.values()), n


def test_readers_agree_with_the_manifest():
    assert program_names() == sorted(revisions.names())
    assert [n for n, _ in runner.programs()] == sorted(revisions.names())
    assert dict(runner.programs())["LUMINARY131"] == revisions.get("LUMINARY131").description
    assert p64_revisions() == ["LM131R1", "LUMINARY210", "LUMINARY178", "LUMINARY099"]
    assert load_program("LUMINARY178")["features"] == dict(revisions.get("LUMINARY178").features)
    # capabilities reach guidance as pad flags; HAS_P66HZ is no longer in any padload file
    assert load_pad("LUMINARY131").HAS_P66HZ is False and load_pad("LUMINARY131").CREW_HOLDS_ATTITUDE is True
    assert load_pad("LUMINARY178").HAS_P66HZ is True and load_pad("LUMINARY178").CREW_HOLDS_ATTITUDE is False
    for f in (ROOT / "guidance" / "data").glob("padload_*.toml"):
        raw = tomllib.loads(f.read_text())
        assert "HAS_P66HZ" not in raw.get("flags", {}) and "shares" not in raw.get("meta", {}), f.name
    # the constants chain: LUMINARY178 has its own THROTLAG override on top of LUMINARY210's
    assert load_pad("LUMINARY178").THROTLAG == 8 and "Luminary178" in load_pad("LUMINARY178").source("THROTLAG")
    assert load_pad("EARLY-AUTO-P66").THROTLAG == load_pad("LM131R1").THROTLAG == 20


def test_p64_data_follow_the_program():
    assert p64_program("LM131R1").layout == "block" and p64_program("LUMINARY178").layout == "interleaved"
    with pytest.raises(ValueError, match="LUMINARY131 has no P64 data"):
        p64_program("LUMINARY131")


def test_a_program_without_p64_data_cannot_start_in_p64(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('[scenario]\nprogram = "LUMINARY131"\n[p64]\nconfig = "B"\n')
    with pytest.raises(InputError, match="program LUMINARY131 has no P64 data") as ei:
        runner.build_config(str(f))
    assert "\n" not in str(ei.value)
    f.write_text('[scenario]\nprogram = "LUMINARY178"\n[p64]\nprogram = "LM131R1"\n')
    with pytest.raises(InputError, match="the \\[scenario\\] program decides the P64 data"):
        runner.build_config(str(f))


def test_p64_scenario_on_lm131r1_flies_lm131r1_data():
    cfg = runner.build_config("apollo14-p64", program="LM131R1", duration_s=6.0)
    run = runner.Run(cfg)
    assert run.fp.p64.st.prog.name == "LM131R1" and run.fp.p64.st.prog.layout == "block"
    run178 = runner.Run(runner.build_config("apollo14-p64", duration_s=6.0))
    assert run178.fp.p64.st.prog.name == "LUMINARY178"


def test_a_new_revision_is_one_manifest_entry(monkeypatch):
    """A fake revision, LM131R1's data under another name, runs through the whole runner with no code
    change and gives LM131R1's summary (only the program name differs)."""
    doc = copy.deepcopy(_doc())
    doc["revision"]["TEST-REV"] = copy.deepcopy(doc["revision"]["LM131R1"])
    doc["revision"]["TEST-REV"]["description"] = "a test revision: LM131R1's data under another name"
    previous = revisions.use(revisions.Manifest(doc))
    try:
        assert "TEST-REV" in program_names()
        assert dict(runner.programs())["TEST-REV"].startswith("a test revision")
        new = runner.run(runner.build_config("apollo13-p66", program="TEST-REV", duration_s=12.0, tloss=20))
        assert load_pad("TEST-REV").revision == "TEST-REV"
    finally:
        revisions.use(previous)
    assert "TEST-REV" not in program_names()
    old = runner.run(runner.build_config("apollo13-p66", program="LM131R1", duration_s=12.0, tloss=20))
    assert new.pop("program") == "TEST-REV" and old.pop("program") == "LM131R1"
    assert new == old
    assert old["p66"]["servicer_passes"] > 0


def test_with_values_takes_listing_names_and_records_the_source():
    pad = load_pad("LM131R1")
    new = pad.with_values({"2LATE466": 100, "LAG/TAU": 0.3})
    assert new.LATE466_2 == 100 and new["2LATE466"] == 100 and new.LAG_TAU == 0.3
    assert new.source("2LATE466") == "scenario override" and new.source("LAG/TAU") == "scenario override"
    assert pad.LATE466_2 == 150 and "ERASABLE" in pad.source("2LATE466")      # the original is untouched
    with pytest.raises(KeyError, match="NOSUCH"):
        pad.with_values({"NOSUCH": 1})
    # replace() by attribute name now records under the listing name too
    assert pad.replace(LATE466_2=120).source("2LATE466") == "override"


def test_runner_records_the_override_source():
    run = runner.Run(runner.build_config("apollo13-p66", padload={"2LATE466": 120}, duration_s=2.0))
    assert run.pad.LATE466_2 == 120 and run.pad.source("2LATE466") == "scenario override"


def _revision_name_comparisons(path: Path, names: set[str]) -> list[str]:
    out = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Compare):
            for part in [node.left, *node.comparators]:
                for c in ast.walk(part):
                    if isinstance(c, ast.Constant) and c.value in names:
                        out.append(f"{path.name}:{node.lineno}: compares with {c.value!r}")
        if isinstance(node, ast.Match):
            for case in node.cases:
                for c in ast.walk(case.pattern):
                    if isinstance(c, ast.Constant) and c.value in names:
                        out.append(f"{path.name}:{case.pattern.lineno}: matches {c.value!r}")
    return out


def test_no_module_branches_on_a_revision_name():
    names = set(revisions.names())
    found = []
    for pkg in ("guidance", "jobs", "tasks", "tloss", "executive"):
        for p in sorted((ROOT / pkg).rglob("*.py")):
            found += _revision_name_comparisons(p, names)
    assert found == []


def test_the_scan_finds_a_name_branch(tmp_path):
    p = tmp_path / "probe.py"
    p.write_text('def f(revision):\n    if revision == "EARLY-AUTO-P66":\n        return 1\n'
                 '    return revision in ("LUMINARY131", "X")\n')
    assert _revision_name_comparisons(p, set(revisions.names())) == [
        "probe.py:2: compares with 'EARLY-AUTO-P66'", "probe.py:4: compares with 'LUMINARY131'"]


def test_revisions_imports_none_of_the_layers():
    for p in (ROOT / "revisions").rglob("*.py"):
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, ast.Import):
                mods = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                mods = [node.module or ""]
            else:
                continue
            for m in mods:
                assert m.split(".")[0] not in {"executive", "jobs", "tasks", "guidance", "tloss"}, (p, m)
