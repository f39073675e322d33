"""Padload and rope-constant loader.

``load_pad(revision)`` returns a :class:`Pad` holding, for one program revision, the padload values of
``guidance/data/padload_<REVISION>.toml`` (with ``shares = "<OTHER>"`` files inheriting another revision's
values), the revision switches (``[flags]``) and the LGC rope constants of ``guidance/data/constants.toml``
(with ``[override.<REVISION>]`` applied).  Values are SI floats / integer centiseconds / pulses as stated
by each entry's ``unit``.  Access: ``pad.TAUHZ``; names that are not Python identifiers are mapped
(``"2LATE466"`` -> ``pad.LATE466_2``, ``"LAG/TAU"`` -> ``pad.LAG_TAU``); ``pad["2LATE466"]`` also works.
``pad.source(name)`` gives the recorded source of a value.
"""
from __future__ import annotations

import tomllib
from functools import lru_cache
from importlib import resources

REVISIONS = ("LM131R1", "LUMINARY131", "EARLY-AUTO-P66", "LUMINARY210", "LUMINARY178")
DEFAULT_REVISION = "LM131R1"


def _attr(name: str) -> str:
    """Python attribute name for a listing name ("2LATE466" -> "LATE466_2", "LAG/TAU" -> "LAG_TAU")."""
    n = name.replace("/", "_")
    if n[0].isdigit():
        n = n[1:] + "_" + n[0]
    return n


def _read(fname: str) -> dict:
    with resources.files("guidance.data").joinpath(fname).open("rb") as f:
        return tomllib.load(f)


class Pad:
    """Padload + flags + rope constants of one revision (read-only after construction)."""

    def __init__(self, revision: str, entries: dict, flags: dict, consts: dict):
        self.revision = revision
        self._entries = {}
        for table in (consts, entries, flags):
            for k, v in table.items():
                self._entries[k] = v
                object.__setattr__(self, _attr(k), v["value"] if isinstance(v, dict) and "value" in v else v)

    def __getitem__(self, name: str):
        return getattr(self, _attr(name))

    def __contains__(self, name: str) -> bool:
        return name in self._entries

    def source(self, name: str) -> str:
        return self._entries[name].get("source", "")

    def entry(self, name: str) -> dict:
        return self._entries[name]

    def names(self):
        return list(self._entries)

    def replace(self, **changes) -> "Pad":
        """A copy with some values changed (for studies, e.g. other Memo 143 gain rows)."""
        new = object.__new__(Pad)
        new.__dict__.update(self.__dict__)
        new._entries = dict(self._entries)
        for k, v in changes.items():
            new._entries[k] = {"value": v, "source": "override"}
            object.__setattr__(new, _attr(k), v)
        return new


def _pad_tables(revision: str) -> tuple[dict, dict]:
    data = _read(f"padload_{revision}.toml")
    shares = data.get("meta", {}).get("shares")
    if shares:
        pad, flags = _pad_tables(shares)
        pad, flags = dict(pad), dict(flags)
    else:
        pad, flags = {}, {}
    pad.update(data.get("pad", {}))
    flags.update(data.get("flags", {}))
    return pad, flags


@lru_cache(maxsize=None)
def load_constants(revision: str = DEFAULT_REVISION) -> dict:
    """Rope constants (dict name -> entry), revision overrides applied."""
    data = _read("constants.toml")
    over = data.pop("override", {})
    base = dict(data)
    base.update(over.get(revision, {}))
    if revision == "EARLY-AUTO-P66":
        base.update(over.get("LM131R1", {}))
    return base


@lru_cache(maxsize=None)
def load_pad(revision: str = DEFAULT_REVISION) -> Pad:
    """The Pad (padload + flags + constants) of ``revision`` (one of REVISIONS)."""
    if revision not in REVISIONS:
        raise ValueError(f"unknown revision {revision!r}; known: {REVISIONS}")
    pad, flags = _pad_tables(revision)
    return Pad(revision, pad, flags, load_constants(revision))


def decode_octal(octal: str, scaling_exp: int, unit_factor: float = 1.0) -> float:
    """Decode an AGC SP ('ooooo') or DP ('ooooo ooooo') octal word pair as a fraction times 2**scaling_exp.

    Words are ones'-complement 15-bit; DP value = (hi + lo/2^14)/2^14.  ``unit_factor`` converts the scaled
    unit to SI (e.g. 0.01 for cs -> s).  Used by the tests to check the padload values against their octal.
    """
    words = [int(w, 8) for w in octal.split()]

    def sp(w):
        return -(w ^ 0o77777) if w & 0o40000 else w

    if len(words) == 1:
        frac = sp(words[0]) / 16384.0
    else:
        frac = (sp(words[0]) + sp(words[1]) / 16384.0) / 16384.0
    return frac * 2.0 ** scaling_exp * unit_factor
