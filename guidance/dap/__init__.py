"""The LM131R1 powered-flight digital autopilot (DAP) as pure mathematics: no time, no priorities.

A caller (the machine side, tasks/ and jobs/) owns the clock and the costs; this package says what each
DAP activity computes and which costed path it took (segment names, each a key of executive/data/costs.toml
[dap]).  Public interface (stable; changes are announced in commit messages starting "dap interface:"):

  fresh_start() -> DapState                 the erasable after a fresh start (DAP idling)
  startdap(state, cdu)                      STARTDAP on the given CDUs (the idler does this itself)
  restart(state)                            the DAP part of a software restart (T5ADR := DAPIDLER ...)
  dap_pass(state, PassInputs) -> PassResult one T5RUPT (PAXIS or DAPIDLER)
  t6rupt(state) -> T6Result                 one T6RUPT (jet turn-off from the JTLST list)
  one_over_accs(state, mass_kg, thrust_n, useqrjts=None) -> AccsResult   the 2-s 1/ACCS (SERVICER job work)
  load_findcduw(state, cmd), stoprate(state), zatteror(state, cdu)       FINDCDUW / STOPRATE / ZATTEROR
  desired_angles(state)                     CDUXD/YD/ZD in rad
  set_deadband(state, phase), pflitedb(state, cdu), p42ign(state), allcoast(state)   deadband and burn state

Flags the programs own are DapState attributes: xovinhib (DAPBOOLS XOVINHIB: SERVICER sets it below
30,000 ft, VRTSTART clears it for P66; clear it and the P law adds DETENTCK), useqrjts (set by SERVICER
before each 1/ACCS: pass it to one_over_accs), driftbit (p42ign / allcoast), db (set_deadband, pflitedb).

Sources: virtualagc/virtualagc LM131R1/ (P-AXIS_RCS_AUTOPILOT, Q,R-AXES_RCS_AUTOPILOT, TJET_LAW,
KALMAN_FILTER, TRIM_GIMBAL_CONTROL_SYSTEM, AOSTASK_AND_AOSJOB, T6-RUPT_PROGRAMS, DAPIDLER_PROGRAM), with
shared/spec/dap.md; constants in guidance/dap/data/dap.toml.
"""
from .accs import AccsResult, one_over_accs
from .passes import (DEADBANDS, GimbalCommand, JetProgram, PassInputs, PassResult, T6Result, allcoast,
                     dap_pass, desired_angles, load_findcduw, p42ign, pflitedb, restart, set_deadband, startdap,
                     stoprate, t6rupt, zatteror)
from .segments import FRONT_SEGMENTS, JASK_SEGMENTS, OTHER_SEGMENTS, SEGMENTS
from .state import DapState, fresh_start

__all__ = ["DapState", "fresh_start", "startdap", "restart", "dap_pass", "PassInputs", "PassResult",
           "JetProgram", "GimbalCommand", "t6rupt", "T6Result", "one_over_accs", "AccsResult",
           "load_findcduw", "desired_angles", "stoprate", "zatteror", "set_deadband", "pflitedb", "p42ign", "allcoast",
           "DEADBANDS", "SEGMENTS", "FRONT_SEGMENTS", "JASK_SEGMENTS", "OTHER_SEGMENTS"]
