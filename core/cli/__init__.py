"""``python -m core <command>``: one module a command group, each with ``register(subparsers)``.

A command function takes the parsed ``argparse.Namespace`` and returns a JSON-ready dict. With
``--json`` stdout holds exactly that document; otherwise a readable table. Errors a user can cause
print one line ``error: ...`` on stderr and exit 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from core.cli._output import emit
from core.errors import InerterLabError

#: Modules of ``core.cli`` that register commands, in the order ``--help`` lists them.
COMMAND_MODULES = (
    "core.cli.response",
    "core.cli.optimize",
    "core.cli.device",
    "core.cli.fit",
    "core.cli.network",
)


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line and exit 2, like every other error."""

    def error(self, message: str) -> None:  # noqa: D102 - argparse's hook
        command = " ".join(self.prog.split()[3:])  # "python -m core dmf" -> "dmf"
        raise InerterLabError(f"{message} (see 'python -m core {command} --help')".replace("  ", " "))


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser of ``python -m core``."""
    parser = _Parser(prog="python -m core", description="InerterLab engine: two-terminal masses.")
    subparsers = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; return the process exit status (0 ok, 2 bad input)."""
    try:
        args = build_parser().parse_args(argv)
        payload = args.func(args)
    except InerterLabError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    emit(payload, as_json=getattr(args, "json", False), render=getattr(args, "render", None))
    return 0
