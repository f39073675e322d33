"""Loading the machine's data files: constants (machine.toml) and the one cost table (costs.toml).

Each entry in those files is a table with a value (``value`` or ``mct``) and its ``source``; this
module hands the values out and keeps the sources for reports.
"""
from __future__ import annotations

import tomllib
from functools import lru_cache
from pathlib import Path

DATA = Path(__file__).parent / "data"


def _values(tbl: dict) -> dict:
    out = {}
    for k, v in tbl.items():
        if isinstance(v, dict) and ("value" in v or "mct" in v):
            out[k] = v.get("value", v.get("mct"))
        elif isinstance(v, dict):
            out[k] = _values(v)
        else:
            out[k] = v
    return out


@lru_cache(maxsize=None)
def machine_constants() -> dict:
    """machine.toml as nested dicts of plain values."""
    with open(DATA / "machine.toml", "rb") as fh:
        return _values(tomllib.load(fh))


@lru_cache(maxsize=None)
def _cost_file() -> dict:
    with open(DATA / "costs.toml", "rb") as fh:
        return tomllib.load(fh)


class Costs:
    """The cost table in MCT, by section and name; ``job_scale`` multiplies the [jobs] section.

    ``costs.ticks(section, name)`` gives master-clock ticks (machine.toml ticks_per_mct, 12 per MCT), rounded to whole MCT after
    scaling so that time stays exact.
    """

    def __init__(self, job_scale=1.0, overrides: dict | None = None):
        raw = _cost_file()
        self.sources = {(s, k): v["source"] for s, tbl in raw.items() for k, v in tbl.items()}
        self.mct = {(s, k): int(v["mct"]) for s, tbl in raw.items() for k, v in tbl.items()}
        for key, val in (overrides or {}).items():
            sec, name = key.split(".", 1)
            if (sec, name) not in self.mct:
                raise KeyError(f"unknown cost {key}")
            self.mct[(sec, name)] = int(val)
        self.job_scale = job_scale
        self.ticks_per_mct = machine_constants()["clock"]["ticks_per_mct"]
        if job_scale != 1.0:
            for (s, k), v in list(self.mct.items()):
                if s == "jobs":
                    self.mct[(s, k)] = max(1, round(v * job_scale))

    def __call__(self, section: str, name: str) -> int:
        """Cost in MCT."""
        return self.mct[(section, name)]

    def ticks(self, section: str, name: str) -> int:
        return self.mct[(section, name)] * self.ticks_per_mct
