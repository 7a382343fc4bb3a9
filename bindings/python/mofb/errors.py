"""libmofb's errors. Each status code has its own class, a subclass of mofb.Error and of the
builtin exception that fits it: a bad argument is a ValueError, a missing file an OSError, an
unknown id a LookupError. Every instance has .status, the C status code.
"""
from .capi import (CallbackError, CanceledError, Error, FileError, InternalError,
                   InvalidArgumentError, NotFoundError, NotSupportedError, OutOfMemoryError,
                   RangeError, StateError, VersionError)

__all__ = ["Error", "InvalidArgumentError", "OutOfMemoryError", "RangeError", "StateError",
           "VersionError", "NotSupportedError", "FileError", "CallbackError", "CanceledError",
           "InternalError", "NotFoundError"]
