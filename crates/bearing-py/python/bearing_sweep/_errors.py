"""The package's exceptions.

The native module raises them with the text the ``bearing`` command would
print (``FILE: line N: FIELD: what is wrong``) and the parts of it as
attributes, so a program can point at the field without parsing text.
"""

from __future__ import annotations


class _Located(ValueError):
    """A value error that knows where it is: ``file``, ``line`` and ``field``."""

    file: str | None
    """The file the error is in; None for text or a dict."""
    line: int | None
    """1-based line in ``file`` (or in the TOML text); None if not known."""
    field: str
    """The field as the user spelled it, e.g. ``operating.radial_load_n``."""
    message: str
    """What is wrong, in the user's units."""

    def __init__(
        self,
        text: str,
        *,
        file: str | None = None,
        line: int | None = None,
        field: str = "",
        message: str = "",
    ) -> None:
        super().__init__(text)
        self.file = file
        self.line = line
        self.field = field
        self.message = message or text


class CaseError(_Located):
    """A case that is not valid: an unknown or mistyped field, a value out of
    range. ``str(error)`` names the file, line and field."""


class SpecError(_Located):
    """A sweep spec that is not valid, or whose base case is not: the field
    is a path into the spec, such as ``axes[1].values`` or
    ``base.operating.speed_rpm``."""


class SimulationError(RuntimeError):
    """A valid case that did not simulate (it diverged, or the integrator
    gave up). In a sweep such a case is a ``failed`` row instead."""


class SweepError(RuntimeError):
    """A sweep that stopped before or between cases: an output that exists
    (``resume=True`` continues it, ``force=True`` starts over), a table
    written by another spec, another run writing the same table."""


class SweepInterrupted(KeyboardInterrupt):
    """A sweep stopped by Ctrl-C (``KeyboardInterrupt``) after the cases that
    were running finished.

    With ``out=`` given, the ``done`` cases are kept in ``parts`` (the
    table's ``.parts`` folder), and the same call with ``resume=True``
    computes only the rest. Catching ``KeyboardInterrupt`` catches this.
    """

    parts: str | None
    """The folder holding the finished cases; None if nothing was kept."""
    done: int
    """Cases finished and written, of ``total``."""
    total: int

    def __init__(
        self, text: str, *, parts: str | None = None, done: int = 0, total: int = 0
    ) -> None:
        super().__init__(text)
        self.parts = parts
        self.done = done
        self.total = total
