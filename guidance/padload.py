"""Padload and rope-constant loader.

``load_pad(revision)`` returns a :class:`Pad` holding, for one program revision of the manifest
(revisions/manifest.toml), the padload values of its padload file in ``guidance/data/`` (a revision that
``shares`` another inherits that one's values first), the revision switches (``[flags]``, plus the
manifest's capabilities as upper-case flags: ``has_p66hz`` -> ``HAS_P66HZ``) and the LGC rope constants of
``guidance/data/constants.toml`` (with ``[override.<R>]`` applied for every revision of its constants
chain, root first).  Values are SI floats / integer centiseconds / pulses as stated
by each entry's ``unit``.  Access: ``pad.TAUHZ``; names that are not Python identifiers are mapped
(``"2LATE466"`` -> ``pad.LATE466_2``, ``"LAG/TAU"`` -> ``pad.LAG_TAU``); ``pad["2LATE466"]`` also works.
``pad.source(name)`` gives the recorded source of a value; ``pad.with_values({"2LATE466": 100})`` is a
copy with values changed by listing name, their source recorded as "scenario override".
"""
from __future__ import annotations

import tomllib
from importlib import resources

import revisions

__all__ = ["Pad", "load_pad", "load_constants", "decode_octal", "REVISIONS", "DEFAULT_REVISION",
           "OVERRIDE_SOURCE"]

REVISIONS = tuple(revisions.names())     # the built-in manifest's revisions, in its order
DEFAULT_REVISION = revisions.DEFAULT
OVERRIDE_SOURCE = "scenario override"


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
        """A copy with some values changed, by attribute name (for studies, e.g. other Memo 143 gain rows)."""
        by_attr = {_attr(k): k for k in self._entries}
        return self._changed({by_attr.get(k, k): v for k, v in changes.items()}, "override")

    def with_values(self, changes: dict, source: str = OVERRIDE_SOURCE) -> "Pad":
        """A copy with values changed by listing name (``{"2LATE466": 100, "LAG/TAU": 0.3}``), each
        recorded with ``source`` (``pad.source("2LATE466")`` then says so).  Unknown names: KeyError."""
        unknown = [k for k in changes if k not in self._entries]
        if unknown:
            raise KeyError(f"not in the {self.revision} padload: {', '.join(map(repr, unknown))}")
        return self._changed(changes, source)

    def _changed(self, changes: dict, source: str) -> "Pad":
        new = object.__new__(Pad)
        new.__dict__.update(self.__dict__)
        new._entries = dict(self._entries)
        for k, v in changes.items():
            new._entries[k] = {"value": v, "source": source}
            object.__setattr__(new, _attr(k), v)
        return new


def _pad_tables(revision: str) -> tuple[dict, dict]:
    """Padload values and flags along the revision's constants chain, root first."""
    pad, flags = {}, {}
    for name in revisions.chain(revision):
        data = _read(revisions.get(name).padload)
        pad.update(data.get("pad", {}))
        flags.update(data.get("flags", {}))
    rev = revisions.get(revision)
    for k, v in rev.capabilities.items():
        flags[k.upper()] = {"value": v, "source": rev.capability_sources[k] + " (revisions/manifest.toml)"}
    return pad, flags


_CONSTANTS: dict = {}
_PADS: dict = {}


def load_constants(revision: str = DEFAULT_REVISION) -> dict:
    """Rope constants (dict name -> entry), the overrides of the revision's constants chain applied."""
    key = (revisions.current(), revision)
    if key not in _CONSTANTS:
        chain = revisions.chain(revision)
        data = _read("constants.toml")
        over = data.pop("override", {})
        base = dict(data)
        for name in chain:
            base.update(over.get(name, {}))
        _CONSTANTS[key] = base
    return _CONSTANTS[key]


def load_pad(revision: str = DEFAULT_REVISION) -> Pad:
    """The Pad (padload + flags + constants) of ``revision`` (a manifest revision; KeyError otherwise)."""
    key = (revisions.current(), revision)
    if key not in _PADS:
        pad, flags = _pad_tables(revision)
        _PADS[key] = Pad(revision, pad, flags, load_constants(revision))
    return _PADS[key]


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
