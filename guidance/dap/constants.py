"""The DAP's constants, read once from ``guidance/dap/data/dap.toml`` (each entry: value and source).

``C.TJMAX_S`` etc. give values; ``source(name)`` gives an entry's recorded source.
"""
from __future__ import annotations

import tomllib
from importlib import resources
from types import SimpleNamespace

__all__ = ["C", "source", "entries"]


def _load() -> dict:
    with resources.files("guidance.dap").joinpath("data/dap.toml").open("rb") as f:
        data = tomllib.load(f)
    flat = {}
    for table in data.values():
        for name, entry in table.items():
            if name in flat:
                raise ValueError(f"dap.toml: {name} defined twice")
            flat[name] = entry
    return flat


_ENTRIES = _load()
C = SimpleNamespace(**{name: (tuple(e["value"]) if isinstance(e["value"], list) else e["value"])
                       for name, e in _ENTRIES.items()})


def source(name: str) -> str:
    """Recorded source of a DAP constant."""
    return _ENTRIES[name]["source"]


def entries() -> dict:
    """All entries (name -> {value, source}), for audits."""
    return dict(_ENTRIES)
