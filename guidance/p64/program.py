"""Program revisions as data: padload values, the erasable layout the CGCALC mistake reads, and the
redesignation step sizes.  Data files: guidance/p64/data/, one per revision that has P64 data, named by the
revision's ``p64`` entry in revisions/manifest.toml.

The padload block is turned into a word-level memory image (address -> signed word) so that the
misindexed reads of CGCALC fetch the real neighbouring words, exactly as the listing does.
"""
from __future__ import annotations

import copy
import tomllib
from dataclasses import dataclass, field
from importlib import resources

import numpy as np

import revisions

from .fixedpoint import (UNIT_TO_LGC, dp_value, octal_to_word, sp_value, to_dp_words, to_sp_word)

__all__ = ["Item", "P64Program", "load_program", "p64_revisions", "MEMO194_PROGRAM"]

MEMO194_PROGRAM = "LUMINARY178"    # the revision Luminary Memo 194 analyses (the standalone studies' default)


def p64_revisions() -> list[str]:
    """The manifest's revisions that have P64 data."""
    return [n for n in revisions.names() if revisions.get(n).has_p64]


@dataclass
class Item:
    name: str
    addr: int
    kind: str
    scale: int
    si: float
    unit: str


@dataclass
class P64Program:
    """One revision's P64 data: padload words in a memory image plus code-level differences."""
    name: str
    layout: str
    targtdex: list[int]
    exit_word: int
    cgcalc_index: str
    window_test: str
    zeromid: bool
    azeach: float
    eleach: float
    items: dict[str, Item]
    mem: dict[int, int] = field(default_factory=dict)
    site: dict = field(default_factory=dict)
    source: str = ""
    pdi: str = ""          # the revision's PDI data file (guidance/p64/braking.py), "" if P63 from PDI is not modelled

    # -- memory access -------------------------------------------------------------------------
    def addr(self, name: str) -> int:
        return self.items[name].addr

    def dp(self, addr: int, scale: int = 0) -> float:
        """DP value at addr (high word at addr, low at addr+1), LGC units at 2^scale."""
        return dp_value(self.mem.get(addr, 0), self.mem.get(addr + 1, 0), scale)

    def value(self, name: str) -> float:
        """Decoded value of a padload item, in SI units (what the LGC holds, after rounding)."""
        it = self.items[name]
        if it.kind == "DP":
            v = self.dp(it.addr, it.scale)
        else:
            v = sp_value(self.mem.get(it.addr, 0), it.scale)
        return v / UNIT_TO_LGC[it.unit]

    def word(self, addr: int) -> int:
        return self.mem.get(addr, 0)

    def poke(self, name_or_addr, word: int) -> None:
        a = self.items[name_or_addr].addr if isinstance(name_or_addr, str) else name_or_addr
        self.mem[a] = word

    def vec(self, prefix: str, phase: int) -> np.ndarray:
        """Target vector (x, y, z) of phase 0 (BR) / 1 (AP), SI.  prefix 'R', 'V' or 'A'.

        Read through TARGTDEX like `RDG,1` with ZEROMID where the revision has it: in the interleaved
        layout the middle word read at base+TARGTDEX+2 is the other phase's X (ZEROMID zeroes it)."""
        base = self.addr(f"{prefix}BRFGX")
        off = self.targtdex[phase]
        scale = self.items[f"{prefix}BRFGX"].scale
        unit = UNIT_TO_LGC[self.items[f"{prefix}BRFGX"].unit]
        comps = [self.dp(base + off + 2 * k, scale) / unit for k in range(3)]
        if self.zeromid:
            comps[1] = 0.0
        return np.array(comps)

    def star(self, prefix: str, phase: int) -> float:
        """Starred TTF coefficient words (V*, A*, J*) read like `VDG2TTF,1`, SI."""
        it = self.items[f"{prefix}BRFG*"]
        return self.dp(it.addr + self.targtdex[phase], it.scale) / UNIT_TO_LGC[it.unit]

    def copy(self) -> "P64Program":
        return copy.deepcopy(self)


def load_program(name: str) -> P64Program:
    """Load a revision's P64 data file (its manifest ``p64``) and build its memory image.  KeyError for an
    unknown revision, ValueError for one without P64 data."""
    rev = revisions.get(name.upper())
    if rev.p64 is None:
        raise ValueError(f"revision {rev.name} has no P64 data (revisions with P64 data: "
                         f"{', '.join(p64_revisions())})")
    fname = rev.p64
    text = resources.files("guidance.p64").joinpath("data").joinpath(fname).read_text()
    d = tomllib.loads(text)
    pr = d["program"]
    items: dict[str, Item] = {}
    mem: dict[int, int] = {}
    for sect in ("padload", "e7"):
        for nm, (addr, kind, scale, si, unit) in d[sect].items():
            it = Item(nm, int(addr, 8), kind, int(scale), float(si), unit)
            items[nm] = it
            lgc = it.si * UNIT_TO_LGC[unit]
            if kind == "DP":
                hi, lo = to_dp_words(lgc, it.scale)
                mem[it.addr], mem[it.addr + 1] = hi, lo
            else:
                mem[it.addr] = to_sp_word(lgc, it.scale)
    if pr["layout"] == "block":
        # block layout: RDG etc. are 3-vectors; give the vector reader the interleaved-style names
        pass
    return P64Program(name=pr["name"], layout=pr["layout"], targtdex=list(pr["targtdex"]),
                      exit_word=octal_to_word(pr["exit_word_octal"]), cgcalc_index=pr["cgcalc_index"],
                      window_test=pr["window_test"], zeromid=bool(pr["zeromid"]),
                      azeach=float(pr["azeach"]), eleach=float(pr["eleach"]), items=items, mem=mem,
                      site=dict(d.get("site", {})), source=pr.get("source", ""), pdi=pr.get("pdi", ""))
