"""Progress callables: the user's function, plus whether it asked the call to stop."""
from __future__ import annotations

from typing import Any, Callable, Dict, Optional


class StopRecorder:
    """Wraps progress(dict) -> bool; a true return value stops the call (as in C), and
    .stopped remembers that it was the user's request rather than an error."""

    def __init__(self, progress: Optional[Callable[[Dict[str, Any]], Any]]):
        if progress is not None and not callable(progress):
            raise TypeError(f"progress must be callable or None, not {type(progress).__name__}")
        self.progress = progress
        self.stopped = False

    def __call__(self, info: Dict[str, Any]) -> bool:
        if self.progress(info):
            self.stopped = True
            return True
        return False

    @property
    def callback(self) -> Optional["StopRecorder"]:
        return None if self.progress is None else self
