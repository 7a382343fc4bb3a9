"""Progress relays: what the library calls back during long calls.

A relay is always passed to the library, even when the user gave no progress callable: each
call into Python lets the interpreter run pending signal handlers, so Ctrl-C
(KeyboardInterrupt) stops training or an extraction within one heartbeat instead of at the
end. The relay forwards to the user's callable at the cadence they asked for and remembers
whether the user asked to stop (a true return value, as in C) rather than an error.
"""
from __future__ import annotations

from typing import Any, Callable, Dict, Optional

Progress = Optional[Callable[[Dict[str, Any]], Any]]


class ProgressRelay:
    def __init__(self, progress: Progress, every: int = 0):
        """every: forward when info["done"] reaches each multiple of it (and at the end);
        0 forwards at the end only; None forwards every report."""
        if progress is not None and not callable(progress):
            raise TypeError(f"progress must be callable or None, not {type(progress).__name__}")
        self.progress = progress
        self.every = every
        self.next_due = every or 0
        self.stopped = False

    def heartbeat(self, interval: int) -> int:
        """The report interval to ask of the library: the user's, or finer."""
        return min(self.every, interval) if self.every else interval

    def _due(self, info: Dict[str, Any]) -> bool:
        if self.every is None:
            return True
        done = info["done"]
        if self.every and done >= self.next_due:
            self.next_due = (done // self.every + 1) * self.every
            return True
        if done == info["total"] and self.next_due != -1:
            self.next_due = -1  # the final report, once
            return True
        return False

    def __call__(self, info: Dict[str, Any]) -> bool:
        if self.progress is None or not self._due(info):
            return False
        if self.progress(info):
            self.stopped = True
            return True
        return False
