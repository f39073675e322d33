"""The program revisions, read from their one manifest (revisions/manifest.toml).

A :class:`Revision` names everything that differs between flight-program revisions: its padload file and
constants chain (``shares``), its scheduling features, its P64 data file, and its capabilities.  Code
branches on features and capabilities, never on a revision's name; adding a revision is one manifest entry
plus its data files.

This package imports nothing from executive, jobs, tasks, guidance or tloss, so every layer may read it.

API: ``names()`` (manifest order), ``get(name) -> Revision`` (``KeyError`` naming the known revisions),
``DEFAULT`` (the default revision's name), ``load(path) -> Manifest`` (another manifest, for tests and
studies), ``use(manifest)`` (make a manifest the current one; returns the previous).
"""
from __future__ import annotations

import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

__all__ = ["Revision", "Manifest", "names", "get", "chain", "load", "use", "current", "DEFAULT"]

FEATURES = ("prio21", "prio23", "rodjob_prio", "vacrleas", "rodcomp_exclusive", "lr_task", "lr_readlr", "lr_lroff",
            "alarm_table", "p66_display", "guidance_restart_prio", "p64_display", "p64_exit", "readaccs_redo55")
CAPABILITIES = ("has_p66hz", "crew_holds_attitude")
_FIELDS = {"description", "listing", "padload", "shares", "p64", "features", "capabilities"}


@dataclass(frozen=True)
class Revision:
    """One program revision as the manifest states it (read-only).

    ``padload``: its file in guidance/data/; ``shares``: the revision it inherits padload values and
    constant overrides from (None: none); ``p64``: its file in guidance/p64/data/ (None: no P64 data);
    ``features`` / ``capabilities``: name -> value, with ``feature_sources`` / ``capability_sources``."""
    name: str
    description: str
    listing: str
    padload: str
    shares: str | None
    p64: str | None
    features: Mapping[str, object]
    feature_sources: Mapping[str, str]
    capabilities: Mapping[str, object]
    capability_sources: Mapping[str, str]

    @property
    def has_p64(self) -> bool:
        return self.p64 is not None


def _table(name: str, kind: str, raw, expected: tuple[str, ...]) -> tuple[dict, dict]:
    if not isinstance(raw, dict):
        raise ValueError(f"revision {name}: [{kind}] must be a table")
    missing = [k for k in expected if k not in raw]
    extra = [k for k in raw if k not in expected]
    if missing or extra:
        raise ValueError(f"revision {name}: [{kind}] " + "; ".join(
            ([f"missing {', '.join(missing)}"] if missing else []) + ([f"unknown {', '.join(extra)}"] if extra else [])))
    values, sources = {}, {}
    for k in expected:
        v = raw[k]
        if not isinstance(v, dict) or "value" not in v or not v.get("source"):
            raise ValueError(f"revision {name}: {kind}.{k} needs a value and a source")
        values[k], sources[k] = v["value"], v["source"]
    return values, sources


def _revision(name: str, raw) -> Revision:
    if not isinstance(raw, dict):
        raise ValueError(f"revision {name}: must be a table")
    missing = sorted(_FIELDS - set(raw))
    extra = sorted(set(raw) - _FIELDS)
    if missing or extra:
        raise ValueError(f"revision {name}: " + "; ".join(
            ([f"missing {', '.join(missing)}"] if missing else []) + ([f"unknown {', '.join(extra)}"] if extra else [])))
    for k in ("description", "listing", "padload", "shares", "p64"):
        if not isinstance(raw[k], str):
            raise ValueError(f"revision {name}: {k} must be a string")
    if not raw["padload"]:
        raise ValueError(f"revision {name}: padload must name a file")
    feats, fsrc = _table(name, "features", raw["features"], FEATURES)
    caps, csrc = _table(name, "capabilities", raw["capabilities"], CAPABILITIES)
    return Revision(name=name, description=raw["description"], listing=raw["listing"], padload=raw["padload"],
                    shares=raw["shares"] or None, p64=raw["p64"] or None,
                    features=MappingProxyType(feats), feature_sources=MappingProxyType(fsrc),
                    capabilities=MappingProxyType(caps), capability_sources=MappingProxyType(csrc))


class Manifest:
    """A parsed manifest: the revisions in their written order and the default one."""

    def __init__(self, doc: dict):
        revs = doc.get("revision")
        if not isinstance(revs, dict) or not revs:
            raise ValueError("manifest: no [revision.<NAME>] entries")
        self.revisions = {n: _revision(n, r) for n, r in revs.items()}
        self.default = doc.get("default")
        if self.default not in self.revisions:
            raise ValueError(f"manifest: default {self.default!r} is not a revision")
        for r in self.revisions.values():        # every shares chain ends, among known revisions
            seen = [r.name]
            s = r.shares
            while s is not None:
                if s not in self.revisions:
                    raise ValueError(f"revision {seen[-1]}: shares unknown revision {s!r}")
                if s in seen:
                    raise ValueError(f"revision {r.name}: shares chain loops ({' -> '.join(seen + [s])})")
                seen.append(s)
                s = self.revisions[s].shares

    def names(self) -> list[str]:
        return list(self.revisions)

    def get(self, name: str) -> Revision:
        if not isinstance(name, str):
            raise TypeError(f"a revision name is a string, not {type(name).__name__}")
        try:
            return self.revisions[name]
        except KeyError:
            raise KeyError(f"unknown revision {name!r} (known: {', '.join(self.revisions)})") from None

    def chain(self, name: str) -> list[str]:
        """The constants chain of ``name``, root first, ``name`` last (its ``shares`` followed back)."""
        out = [self.get(name).name]
        while self.revisions[out[0]].shares is not None:
            out.insert(0, self.revisions[out[0]].shares)
        return out


def load(path: str | Path) -> Manifest:
    """Parse the manifest at ``path``."""
    with open(path, "rb") as fh:
        return Manifest(tomllib.load(fh))


def _builtin() -> Manifest:
    with resources.files(__name__).joinpath("manifest.toml").open("rb") as fh:
        return Manifest(tomllib.load(fh))


_current = _builtin()
DEFAULT: str = _current.default


def current() -> Manifest:
    return _current


def use(manifest: Manifest) -> Manifest:
    """Make ``manifest`` the one every reader sees (a study's or a test's); returns the previous one."""
    global _current
    if not isinstance(manifest, Manifest):
        raise TypeError(f"use() takes a Manifest, not {type(manifest).__name__}")
    previous, _current = _current, manifest
    return previous


def names() -> list[str]:
    """The revision names, in manifest order."""
    return _current.names()


def get(name: str) -> Revision:
    """The :class:`Revision` called ``name`` (``KeyError`` naming the known ones)."""
    return _current.get(name)


def chain(name: str) -> list[str]:
    """``name``'s constants chain, root first."""
    return _current.chain(name)
