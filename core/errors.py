"""The project's own error type: everything a user can get wrong raises it."""


class InerterLabError(ValueError):
    """A problem with user input, with a message that names it and the fix.

    The CLI prints it as ``error: <message>`` and exits 2; a page shows it in an alert.
    """
