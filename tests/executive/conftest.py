"""Shared helpers for the machine-core tests: a fresh machine with detail tracing."""
from __future__ import annotations

import pytest

from executive.data_tables import Costs
from executive.machine import Machine
from executive.trace import Trace
from executive.stealing import Constant

MCT = 12          # ticks per MCT
CS = 10_240       # ticks per centisecond


# The machine-level costs (MCT) the hand-worked timelines were derived with.  They are pinned as
# overrides so that a later re-calibration of costs.toml does not silently change the expected ticks;
# test_costs_pinned_match_table says whether the table still agrees.
PINNED = {
    "executive.NOVAC_BASE": 73, "executive.NOVAC_PER_SET": 14,
    "executive.FINDVAC_BASE": 82, "executive.FINDVAC_PER_VAC": 2,
    "executive.CHANG": 111, "executive.PRIOCHNG": 89, "executive.PRIOCHNG_SWITCH": 209,
    "executive.ENDOFJOB_SWITCH": 204, "executive.ENDOFJOB_IDLE": 40,
    "executive.JOBSLEEP_SWITCH": 203, "executive.JOBSLEEP_IDLE": 40, "executive.JOBWAKE": 131,
    "executive.ADVAN_START": 21, "executive.NUCHANG2": 111, "executive.ALARM": 100,
    "executive.ENEMA": 600, "executive.RESTART_GROUP": 150,
    "executive.PHASCHNG_A": 78, "executive.PHASCHNG_BC": 145, "executive.INTERP_CHECK": 320,
    "waitlist.WAITLIST": 117, "waitlist.TWIDDLE": 134, "waitlist.VARDELAY": 125,
    "waitlist.FIXDELAY": 131, "waitlist.T3RUPT": 87, "waitlist.TASKOVER": 20,
    "waitlist.TASKOVER_NEXT": 77,
}


def make(tloss=None, detail=True, pinned=True, **entries):
    """A started machine on ``tloss`` (default no TLOSS) with ``entries`` registered."""
    tr = Trace(detail=detail)
    costs = Costs(overrides=PINNED) if pinned else None
    m = Machine(tloss if tloss is not None else Constant(0), tr, costs=costs)
    m.entries.update(entries)
    m.start()
    return m, tr


def recs(tr, *kinds, name=None):
    """Records of the given kinds (optionally with a given name), in order."""
    ks = set(kinds)
    return [r for r in tr.records if r[1] in ks and (name is None or r[2] == name)]


def ticks(tr, kind, name=None):
    return [r[0] for r in recs(tr, kind, name=name)]


@pytest.fixture
def machine():
    return make
