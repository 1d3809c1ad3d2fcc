"""``python -m core <command>``: one module a command group, each with ``register(subparsers)``.

A command function takes the parsed ``argparse.Namespace`` and returns a JSON-ready dict. With
``--json`` stdout holds exactly that document; otherwise a readable table. Errors a user can cause
print one line ``error: ...`` on stderr and exit 2.
"""

from __future__ import annotations

import argparse
import functools
import importlib
import sys
from collections.abc import Sequence

from core.cli._output import emit
from core.errors import InerterLabError

#: Each command and the module of ``core.cli`` that registers it, in the order ``--help`` lists them.
#: Only the module of the command asked for is imported: the fitting stack (pandas, scipy)
#: costs a second of start-up that ``dmf`` does not need.
COMMANDS = {
    "dmf": "core.cli.response",
    "peak": "core.cli.response",
    "topology": "core.cli.response",
    "optimize": "core.cli.optimise",
    "table2": "core.cli.optimise",
    "device": "core.cli.device",
    "fit": "core.cli.fit",
    "identify": "core.cli.identify",
    "optimize-network": "core.cli.network",
    "presets": "core.cli.network",
    "simulate": "core.cli.simulate",
    "catalogue": "core.cli.catalogue",
    "ride": "core.cli.ride",
    "pareto": "core.cli.ride",
    "compare-layouts": "core.cli.ride",
    "optimize-car": "core.cli.car",
    "pr": "core.cli.synthesis",
    "realise": "core.cli.synthesis",
    "ceiling": "core.cli.synthesis",
    "networks": "core.cli.synthesis",
}
COMMAND_MODULES = tuple(dict.fromkeys(COMMANDS.values()))


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line and exit 2, like every other error."""

    def error(self, message: str) -> None:  # noqa: D102 - argparse's hook
        command = " ".join(self.prog.split()[3:])  # "python -m core dmf" -> "dmf"
        raise InerterLabError(f"{message} (see 'python -m core {command} --help')".replace("  ", " "))


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The argument parser of ``python -m core``: every command, or only ``command``'s module."""
    parser = _Parser(prog="python -m core", description="InerterLab engine: two-terminal masses.")
    subparsers = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    modules = (COMMANDS[command],) if command in COMMANDS else COMMAND_MODULES
    for name in modules:
        importlib.import_module(name).register(subparsers)
    return parser


@functools.cache
def _parser(command: str | None) -> argparse.ArgumentParser:
    """:func:`build_parser` of ``command`` (None: every command), built once a process: parsing leaves a
    parser as it was, and the pages' tests and the fuzzers run :func:`main` thousands of times in one
    process (argparse's construction, its gettext look-ups included, took 5 ms a call)."""
    return build_parser(command)


def _options(parser: argparse.ArgumentParser, command: str | None) -> set[str]:
    """The option strings (``--k2`` ...) of ``command``'s subparser."""
    for action in parser._subparsers._group_actions if parser._subparsers else ():
        sub = getattr(action, "choices", {}).get(command)
        if sub is not None:
            return {opt for a in sub._actions for opt in a.option_strings}
    return set()


def error_message(exc: InerterLabError, options: set[str]) -> str:
    """The CLI's words for an engine error: the message, and the flag of its field when it has one."""
    flag = "--" + exc.field.replace("_", "-") if exc.field else None
    return one_line(f"{exc} ({flag})" if flag in options else str(exc))


def one_line(text: str) -> str:
    """``text`` with every character that is not printable escaped (``\\n``, ``\\x1e``).

    An error echoes what the user typed (a column name, a path); a line feed or a record separator in
    it would break the one ``error: ...`` line that scripts read (``str.splitlines`` ends a line at both).
    """
    return "".join(ch if ch.isprintable() else ch.encode("unicode_escape").decode("ascii") for ch in text)


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; return the process exit status (0 ok, 2 bad input)."""
    from background.threads import follow_settings

    follow_settings()  # the BLAS threads the app's processes run with, so their answers agree to the bit
    parser, options = None, set()
    try:
        argv = list(sys.argv[1:] if argv is None else argv)
        parser = _parser(argv[0] if argv and argv[0] in COMMANDS else None)
        options = _options(parser, argv[0] if argv else None)
        args = parser.parse_args(argv)
        payload = args.func(args)
    except InerterLabError as exc:
        print(f"error: {error_message(exc, options)}", file=sys.stderr)
        return 2
    emit(payload, as_json=getattr(args, "json", False), render=getattr(args, "render", None))
    return 0
