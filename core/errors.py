"""The project's own error type: everything a user can get wrong raises it."""

from __future__ import annotations


class InerterLabError(ValueError):
    """A problem with user input, with a message that names it and the fix.

    The engine speaks the model's words only: ``field`` names the offending parameter (``"k2"``,
    ``"time_col"``, ...) and each front end adds its own name for it -- the CLI its ``--flag``
    (``core.cli``), a page its label. The CLI prints ``error: <message>`` and exits 2; a page shows
    it in an alert.

    Parameters
    ----------
    message : str
        What is wrong and how to fix it, in the model's words.
    field : str or None
        The parameter (or input) at fault, when there is one.
    """

    def __init__(self, message: str, field: str | None = None) -> None:
        super().__init__(message)
        self.field = field

    def __reduce__(self):  # picklable with its field (background callbacks, Celery results)
        return (type(self), (str(self), self.field))
