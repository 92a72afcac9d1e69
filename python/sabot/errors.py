"""errors.py: the library's statuses (include/sabot/status.h) as Python exceptions. Each carries
the library's one-line message, word for word what the command line prints for the same
mistake, and the status. Depends on nothing."""


class SabotError(Exception):
    """A failed call of the library: .status is its sb_status (negative), .message its
    message ("FILE:LINE:COL: error: FIELD: ..." for a file)."""

    status = None

    def __init__(self, message, status=None):
        super().__init__(message)
        self.message = message
        if status is not None:
            self.status = status


class InputError(SabotError, ValueError):
    """SB_ERR_INPUT: a malformed file, an unknown key, a value out of its range."""

    status = -1


class DomainError(SabotError, ValueError):
    """SB_ERR_DOMAIN: a request outside the physics (a subsonic shock, a detached wedge)."""

    status = -2


class SolverError(SabotError):
    """SB_ERR_SOLVER: the integrator failed, a step limit or the wall-time budget was hit."""

    status = -3


class FileError(SabotError, OSError):
    """SB_ERR_IO: the file system."""

    status = -4


class NoMemoryError(SabotError, MemoryError):
    """SB_ERR_NOMEM."""

    status = -5


class StoppedError(SabotError):
    """SB_ERR_INTERRUPTED: the stop flag ended the call (a KeyboardInterrupt is raised as
    itself, not as this)."""

    status = -6


_BY_STATUS = {c.status: c for c in (InputError, DomainError, SolverError, FileError,
                                    NoMemoryError, StoppedError)}


def error_for(status, message):
    """The exception of a status, with the message."""
    cls = _BY_STATUS.get(status, SabotError)
    return cls(message, status)
