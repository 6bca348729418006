"""The package's typed errors, in one place (a leaf: imports nothing from admsel).

The CLI maps each to an exit code (``admsel.cli.EXIT_CODES``): bad input is 2 with one line, a
failure of the work itself is 1 with a report that says so.
"""

from __future__ import annotations


class SpecError(ValueError):
    """An invalid input file (a spec, a report, an A file). ``str(err)`` is the one-line message.

    The message is ``file: path: what (expected ...)``; the CLI prints it and exits with code 2.

    Args:
        file: the file's path as the user wrote it.
        path: the field (a YAML path, e.g. ``contact_states[2].theta_deg``); empty for the whole file.
        what: what is wrong.
        expected: what was expected (appended as ``(expected ...)``).

    Attributes:
        file: as given.
        path: as given.
        what: as given.
        expected: as given.
    """

    def __init__(self, file: str, path: str, what: str, expected: str | None = None):
        self.file, self.path, self.what, self.expected = file, path, what, expected
        msg = f"{file}: {path}: {what}" if path else f"{file}: {what}"
        if expected:
            msg += f" (expected {expected})"
        super().__init__("".join(ch if ch.isprintable() else repr(ch)[1:-1] for ch in msg))


class ConditionError(ValueError):
    """A state whose conditions can never hold, whatever the admittance.

    Raised while the rows are built: a row that is identically zero can never be negative (e.g. a
    two-point state whose omega is 0 for every A); the message names the state, the family and the
    row. The CLI exits with code 2.
    """


class UsageError(ValueError):
    """Arguments that cannot go together or are out of range. ``str(err)`` is the one-line message.

    Raised by the API for its arguments and by :func:`admsel.from_flags` for the command line's flags
    (named as the user wrote them). The CLI exits with code 2.
    """


class SolveError(RuntimeError):
    """The solver failed with an exception (CasADi/IPOPT).

    The CLI writes ``report`` in place of a result and exits with code 1.

    Args:
        message: the one-line message.
        report: the error report (status ``error``) to write in place of a result.

    Attributes:
        report: as given.
    """

    def __init__(self, message: str, report: dict):
        super().__init__(message)
        self.report = report


class MissingExtra(ImportError):
    """An optional dependency is not installed; the message names the ``pip install`` that brings it.

    :func:`admsel.check_extra` raises it before any work that needs the extra (``plot``: matplotlib,
    ``mujoco``, ``dask``). The CLI exits with code 2.
    """
