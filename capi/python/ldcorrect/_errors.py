"""The C statuses (ld_status) as exceptions: every failed call raises the LdError subclass of its
status with the library's message, which names the argument at fault."""
from __future__ import annotations

import enum
from typing import Union

from ._loader import _library


class Status(enum.IntEnum):
    """The ld_status codes of ld.h."""
    OK = 0
    NULL_ARGUMENT = 1
    INVALID_ARGUMENT = 2
    OUT_OF_RANGE = 3
    BAD_SIZE = 4
    UNSUPPORTED_FORMAT = 5
    NO_LINES = 6
    NOT_IMPLEMENTED = 7
    STRUCT_SIZE = 8
    BUFFER_TOO_SMALL = 9
    OUT_OF_MEMORY = 10
    INTERNAL = 11


class LdError(Exception):
    """A failed call into ld. ``status`` is the C status, ``message`` the library's detail."""

    status: Union[Status, int] = Status.INTERNAL

    def __init__(self, status: Union[Status, int], message: str) -> None:
        try:
            status = Status(status)
        except ValueError:
            pass
        self.status = status
        self.message = message
        name = status.name if isinstance(status, Status) else "status %d" % status
        super().__init__("%s: %s" % (name, message) if message else name)


class NullArgumentError(LdError):
    """A required argument was missing."""


class InvalidArgumentError(LdError, ValueError):
    """A value is NaN or infinite, inconsistent, or otherwise invalid."""


class OutOfRangeError(LdError, ValueError):
    """A value is outside its domain (a parameter, p, an index)."""


class BadSizeError(LdError, ValueError):
    """An image size or stride is impossible, too small for the method, or does not match."""


class UnsupportedFormatError(LdError, TypeError):
    """Channels or sample type that ld does not handle."""


class NoLinesError(LdError):
    """The image holds no usable straight line: there is nothing to estimate the distortion from."""


class NotImplementedInBuildError(LdError, NotImplementedError):
    """A feature missing from this build of the library (e.g. the Ceres refinement)."""


class StructSizeError(LdError):
    """These bindings and the library disagree on a structure: a version mismatch."""


class BufferTooSmallError(LdError, ValueError):
    """An output buffer is smaller than needed."""


class OutOfMemoryError(LdError, MemoryError):
    """The library could not allocate memory."""


class InternalError(LdError):
    """Any other failure inside the library."""


_ERRORS = {
    Status.NULL_ARGUMENT: NullArgumentError,
    Status.INVALID_ARGUMENT: InvalidArgumentError,
    Status.OUT_OF_RANGE: OutOfRangeError,
    Status.BAD_SIZE: BadSizeError,
    Status.UNSUPPORTED_FORMAT: UnsupportedFormatError,
    Status.NO_LINES: NoLinesError,
    Status.NOT_IMPLEMENTED: NotImplementedInBuildError,
    Status.STRUCT_SIZE: StructSizeError,
    Status.BUFFER_TOO_SMALL: BufferTooSmallError,
    Status.OUT_OF_MEMORY: OutOfMemoryError,
    Status.INTERNAL: InternalError,
}


def _check(status: int) -> None:
    if status != 0:
        # The message is thread-local in the library and ctypes calls run on this thread, so it
        # belongs to the call that just failed.
        raw = _library().ld_last_error_message()
        message = raw.decode("utf-8", "replace") if raw else ""
        raise _ERRORS.get(status, LdError)(status, message)
