"""The lifetime every package object shares: it holds one libmofb handle until close()."""
from __future__ import annotations

from typing import Any

from . import capi


class HandleOwner:
    """close() drops this object's reference to its handle (the C object is destroyed when no
    job or other object still holds it); afterwards every use raises StateError. Also a
    context manager."""

    _handle: Any = None
    _kind = "object"

    def close(self) -> None:
        """Releases this object's hold on its handle. Idempotent."""
        self._handle = None

    @property
    def closed(self) -> bool:
        return self._handle is None

    def __enter__(self):
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def _live(self) -> Any:
        if self._handle is None:
            raise capi.StateError(f"the {self._kind} is closed")
        return self._handle
