"""The LGC's I/O with the vehicle: the PIPAs, the CDUs, the landing radar, the THRUST counter, the DAP's
cells and the crew's switches, seen from the flight program.

The plant (guidance.plant.lm.LM) keeps its own time; the machine keeps the LGC's.  This object is the
one place where the two meet: every read or command first brings the plant up to the machine's present
instant, so the jobs and tasks never advance the plant by hand.  (Advancing twice to the same instant is
a no-op, so the plant sees exactly the instants at which the flight program touches it.)
"""
from __future__ import annotations

from executive.clock import ticks_to_seconds

__all__ = ["VehicleIO"]


class VehicleIO:
    """The vehicle as the flight program reaches it, kept in step with the machine's clock."""

    __slots__ = ("lm", "_env", "dap", "_tick")

    def __init__(self, lm, env):
        self.lm = lm
        self._env = env
        self.dap = None         # tasks.dap.Dap when the LM131R1 DAP flies the plant: it owns CDUD, DELCDU ...
        self._tick = -1         # the machine tick the plant was last brought up to

    def catch_up(self):
        """The plant brought up to the machine's present instant (returned)."""
        lm = self.lm
        now = self._env.now
        if now != self._tick:
            # a second advance to the same instant is a no-op (LM.advance), so it is not made
            lm.advance(ticks_to_seconds(now))
            self._tick = now
        return lm

    # sensors
    def pipa_counts(self):
        return self.catch_up().pipa_counts()

    def zero_pipas(self) -> None:
        self.catch_up().zero_pipas()

    def cdus(self):
        return self.catch_up().cdus()

    def cdud(self):
        """CDUXD, CDUYD, CDUZD (rad): the DAP's desired gimbal angles."""
        if self.dap is not None:
            return self.dap.cdud()
        return self.catch_up().cdud()

    def radar(self, kind: str = "altitude", axis: int = 0) -> dict:
        return self.catch_up().radar(kind, axis)

    def radar_discrete(self) -> int | None:
        return self.catch_up().radar_discrete()

    def body_rate_q(self) -> float:
        """The body's pitch rate now (rad/s): what DEIMUBOB's lever-arm correction reads."""
        return self.catch_up().body_rate_q

    @property
    def touchdown(self):
        return self.catch_up().touchdown

    @property
    def crew(self) -> dict:
        """The crew's switches (auto_throttle, attitude_hold, engine_arm, manual_thrust_N)."""
        return self.catch_up().crew

    # commands
    def thrust_pulses(self, n: int) -> None:
        self.catch_up().thrust_pulses(n)

    def thrust_percent(self, force_n: float) -> float:
        """A thrust command in percent of the engine's nominal thrust."""
        return 100.0 * force_n / self.lm.nominal_thrust_N

    def dap_load(self, cmd) -> None:
        """FINDCDUW's writes into the DAP's cells (DELCDU, OMEGAD, lag angles)."""
        if self.dap is not None:
            self.dap.load(cmd)
            return
        self.catch_up().dap_load(cmd)

    def dap_stoprate(self) -> None:
        if self.dap is not None:
            self.dap.stoprate()
            return
        self.catch_up().dap_stoprate()

    def dap_idle(self, flag: bool = True) -> None:
        """T5ADR := DAPIDLER (flag True)."""
        if self.dap is not None:
            self.dap.idle(flag)
            return
        self.catch_up().dap_idle(flag)

    def dap_pass(self) -> None:
        self.catch_up().dap_pass()

    # the rigid-body plant (ATT_MODEL = "rigidbody"): what the DAP writes to the LGC's output channels
    def write_jets(self, ch5: int | None = None, ch6: int | None = None) -> None:
        """WRITE CHAN5 / CHAN6 now: the RCS jets (bits 1-8)."""
        self.catch_up().set_jet_channels(ch5, ch6)

    def write_channel12(self, word: int) -> None:
        """The trim-gimbal drive bits 9-12 of channel 12, now."""
        self.catch_up().set_channel12(word)
