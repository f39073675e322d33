"""The sweep's live progress bar (rich, on stderr; silent when stderr is not a terminal)."""
from __future__ import annotations

import sys


class RichProgress:
    """Runs done / total, rate (runs/s), elapsed and time left.  Never writes to stdout."""

    def __init__(self, label: str = "sweep", enabled: bool | None = None):
        self.label = label
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self._p = None
        self._task = None

    def start(self, total: int, done: int) -> None:
        if not self.enabled:
            return
        from rich.console import Console
        from rich.progress import (BarColumn, MofNCompleteColumn, Progress, ProgressColumn,
                                   TextColumn, TimeElapsedColumn, TimeRemainingColumn)
        from rich.text import Text

        class Rate(ProgressColumn):
            def render(self, task):
                s = task.speed
                return Text("  -  runs/s" if s is None else f"{s:5.2f} runs/s")

        self._p = Progress(TextColumn("[bold]{task.description}"), BarColumn(),
                           MofNCompleteColumn(), TextColumn("runs"), Rate(),
                           TimeElapsedColumn(), TextColumn("left"), TimeRemainingColumn(),
                           console=Console(stderr=True), transient=False, speed_estimate_period=60)
        self._p.start()
        self._task = self._p.add_task(self.label, total=total, completed=done)

    def advance(self, n: int) -> None:
        if self._p is not None:
            self._p.advance(self._task, n)

    def stop(self) -> None:
        if self._p is not None:
            self._p.stop()
            self._p = None
