"""Fuzz the command line (hypothesis): any arguments to any command, and any file to the readers,
give a result (exit 0, and with --json exactly one JSON document) or ``error: ...`` with exit 2;
never a traceback, never a hang.

Each command's options come from its own argparse parser, so an option added later is fuzzed
without editing this file. Values are drawn from the edges that break code: each parameter's range
ends and just beyond, 0, negatives, NaN, inf, huge and tiny numbers, text, empty strings; files are
the shipped presets and examples mutated byte by byte, and random JSON.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import signal
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from core.cli import COMMANDS, build_parser
from core.params import Param
from core.quarter_car.model import VEHICLE_PARAMS
from core.rational.response import BAND_PARAMS
from core.road.spectrum import ROAD_PARAMS
from core.road.profiles import ROAD_TEST_PARAMS
from tests.conftest import run_cli

ROOT = Path(__file__).resolve().parents[2]
PRESETS = sorted((ROOT / "core" / "presets").glob("*.json")) + sorted((ROOT / "examples").glob("*_car.json"))
RECORDINGS = sorted((ROOT / "examples").glob("*.[ct]sv"))
#: The commands whose fuzzing takes seconds (their calls optimise or realise): in the whole suite,
#: not the quick part (README; .ci/run's --durations shows the figures).
SLOW_FUZZ = {"realise", "compare-layouts", "optimize-network", "table2"}
#: The commands of issues 11, 12 and 14 and the readers' commands; ``COMMANDS`` grows, this follows.
FUZZED = [pytest.param(c, marks=pytest.mark.slow) if c in SLOW_FUZZ else c for c in sorted(COMMANDS)]
#: Seconds one call may take: a value that makes the engine run for ever must be refused instead.
TIME_LIMIT_S = int(os.environ.get("INERTERLAB_FUZZ_TIME_LIMIT_S", "60"))

FUZZ = settings(max_examples=int(os.environ.get("INERTERLAB_PROPERTY_EXAMPLES", "40")), deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

PARAMS: dict[str, Param] = {**VEHICLE_PARAMS, **BAND_PARAMS, **ROAD_PARAMS, **ROAD_TEST_PARAMS}
EDGES = ["0", "-0", "-1", "1", "2", "1e-300", "-1e-300", "1e300", "1e308", "nan", "NaN", "inf", "-inf",
         "1e3", "1e6", "1e9", "0.5", "3", "64", "65", "200", "201", "100000", "4294967296", "", " ", "abc",
         "1,5", "0x10", "1_000", "--", "=", "S3", "s2", "Z"]


def edges_of(dest: str) -> list[str]:
    """Values at and just beyond a parameter's physical range (when the option is one)."""
    param = PARAMS.get(dest)
    if param is None or param.is_choice:
        return []
    out = [repr(param.maximum), repr(param.maximum * (1 + 1e-9)), repr(param.minimum),
           repr(param.minimum * (1 + 1e-9) + 1e-12), repr(param.minimum - 1.0), str(param.default)]
    if param.slider:
        out += [repr(param.slider[0]), repr(param.slider[1])]
    return out


def value_for(action, draw) -> str:
    """A value for one option: its choices, its range's edges, or anything."""
    if action.choices:
        pool = [str(c) for c in action.choices]
        return draw(st.one_of(st.sampled_from(pool), st.sampled_from(EDGES)))
    special = edges_of(action.dest)
    number = st.floats(allow_nan=True, allow_infinity=True).map(repr)
    integer = st.integers(-10**12, 10**12).map(str)
    return draw(st.one_of(st.sampled_from(EDGES), number, integer, st.text(max_size=6),
                          *([st.sampled_from(special)] if special else [])))


def _actions(command: str) -> list:
    parser = build_parser(command)
    return next(a for a in parser._subparsers._group_actions).choices[command]._actions


def options_of(command: str) -> list:
    return [a for a in _actions(command) if a.option_strings and a.dest != "help"]


def positionals_of(command: str) -> list:
    return [a for a in _actions(command) if not a.option_strings]


#: A well-formed call of the commands that need arguments, so the fuzz also reaches past the parser.
BASE = {
    "fit": [str(ROOT / "examples" / "paper_eq9_eq12.csv")],
    "optimize-network": ["--network", str(ROOT / "core" / "presets" / "s2.json"), "--free", "B,G"],
    "catalogue": ["--max-elements", "1"],
    "optimize-car": ["--car", str(ROOT / "examples" / "half_car.json"), "--starts", "0"],
    "device": ["ballscrew", "--pitch"],  # a value follows: the fuzz's
    "pr": ["--num", "4,1,1", "--den", "1,1,1"],
    "realise": ["--num", "4,1,1", "--den", "1,1,1"],
    "ceiling": ["--degree", "1", "--starts", "1"],
    "networks": ["--max-elements", "3"],
}


@st.composite
def argvs(draw, command: str, tmp: Path) -> list[str]:
    """``[command, --opt, value, ...]``: a few options of ``command`` with edge values, now and then an
    unknown option, a repeated one, a stray positional, a fuzzed file; half the time after a
    well-formed call of the command (:data:`BASE`), so the values reach the engine."""
    if command in BASE and draw(st.booleans()):
        argv = [command, *BASE[command]]
        options = options_of(command)
        for action in draw(st.lists(st.sampled_from(options), max_size=3)) if options else []:
            flag = action.option_strings[-1]
            argv += [flag] if action.nargs == 0 else [flag, value_for(action, draw)]
        return argv + (["--json"] if draw(st.booleans()) else [])
    argv = [command]
    actions = options_of(command)
    for action in draw(st.lists(st.sampled_from(actions), max_size=6)) if actions else []:
        flag = draw(st.sampled_from(action.option_strings))
        if action.nargs == 0:
            argv.append(flag)
        elif action.dest in ("network", "file", "path", "recording", "csv") or "FILE" in str(action.metavar):
            argv += [flag, str(draw(files(tmp)))]
        else:
            argv += [flag, value_for(action, draw)]
    for positional in positionals_of(command):  # fit's recordings: the CSV reader
        argv += [str(draw(files(tmp))) for _ in range(draw(st.integers(0 if positional.nargs == "*" else 1, 3)))]
    if draw(st.booleans()):
        argv.append("--json")
    extra = draw(st.sampled_from([None, None, None, "--no-such-option", "stray", "-x", "--json=1"]))
    if extra:
        argv.append(extra)
    if command == "catalogue" and not any(a.startswith("--max-elements") for a in argv):
        argv += ["--max-elements", draw(st.sampled_from(["1", "2", "0", "7", "x"]))]  # N = 5, 6 take minutes
    return argv


def mutate(raw: bytes, draw) -> bytes:
    data = bytearray(raw)
    for _ in range(draw(st.integers(0, 8))):
        if not data:
            break
        i = draw(st.integers(0, len(data) - 1))
        op = draw(st.sampled_from(["flip", "drop", "dup", "zero"]))
        if op == "flip":
            data[i] = draw(st.integers(0, 255))
        elif op == "drop":
            del data[i]
        elif op == "dup":
            data[i:i] = data[i:i + draw(st.integers(1, 16))]
        else:
            data[i] = 0
    return bytes(data)


json_values = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(), st.text(max_size=8)),
    lambda children: st.one_of(st.lists(children, max_size=4), st.dictionaries(st.text(max_size=8), children, max_size=4)),
    max_leaves=20,
)


@st.composite
def files(draw, tmp: Path) -> Path:
    """A file for a reader: a mutated preset or recording, random JSON, random bytes, or no file."""
    kind = draw(st.sampled_from(["preset", "recording", "json", "bytes", "missing", "folder"]))
    path = tmp / f"fuzz-{draw(st.integers(0, 10**9))}.dat"
    if kind == "preset":
        path.write_bytes(mutate(draw(st.sampled_from(PRESETS)).read_bytes(), draw))
    elif kind == "recording":
        path.write_bytes(mutate(draw(st.sampled_from(RECORDINGS)).read_bytes(), draw))
    elif kind == "json":
        path.write_text(json.dumps(draw(json_values)))
    elif kind == "bytes":
        path.write_bytes(draw(st.binary(max_size=300)))
    elif kind == "folder":
        return tmp
    return path


class TookTooLong(Exception):
    pass


def _alarm(_signum, _frame):
    raise TookTooLong


def check_run(argv: list[str]) -> None:
    """The CLI's promise for one call."""
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(TIME_LIMIT_S)
    try:
        run = run_cli(*argv)
    except TookTooLong:
        pytest.fail(f"python -m core {' '.join(argv)} ran for more than {TIME_LIMIT_S} s")
    except BaseException as exc:  # noqa: BLE001 - the point: nothing but a result or an exit code
        pytest.fail(f"python -m core {' '.join(argv)} raised {exc!r}")
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    assert "Traceback" not in run.err, run.err
    assert run.code in (0, 2), (argv, run.code, run.err)
    if run.code == 2:
        # The error is the last line (a catalogue's --progress lines may come before it).
        last = run.err.strip().splitlines()[-1] if run.err.strip() else ""
        assert last.startswith("error: ") and last != "error:", (argv, run.err)
        return
    if "--json" in argv and "--help" not in argv:
        json.loads(run.out)  # exactly one document (json.loads refuses trailing text)


@pytest.fixture(autouse=True)
def private_store(tmp_path, monkeypatch):
    # The catalogue keeps answers in the cache folder: the fuzz writes into its own.
    monkeypatch.setenv("INERTERLAB_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("REDIS_URL", raising=False)


#: Commands whose well-formed calls run optimisations (seconds each): fewer examples in the suite.
HEAVY = {"optimize-network", "compare-layouts", "table2", "pareto", "catalogue", "ceiling"}


#: Commands whose answer depends on nothing but their parsed arguments (the catalogue's reads its store,
#: so a repeat reaches code the first call did not).
STATELESS = set(COMMANDS) - {"catalogue"}


def parsed_key(command: str, argv: list[str], tmp: Path) -> tuple | None:
    """What the engine is asked (the parsed arguments) when that alone decides the outcome; else None.

    Two calls that parse to the same namespace run the same function on the same arguments: the
    second checks nothing the first did not (``realise ... --search``, drawn 14 times in 40 examples,
    costs 8-12 s of CPU each time). A call naming a fuzzed file is never keyed (its path is reused
    with other bytes), nor one that the parser refuses or answers itself (``--help``).
    """
    if command not in STATELESS or any(str(tmp) in a for a in argv):
        return None
    try:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            namespace = build_parser(command).parse_args(argv)
    except BaseException:  # noqa: BLE001 - refused or answered by the parser: cheap, always run
        return None
    return tuple(sorted((k, repr(v)) for k, v in vars(namespace).items()))


@pytest.mark.parametrize("command", FUZZED)
def test_any_arguments_give_a_result_or_an_error_with_exit_2(command, tmp_path):
    passed: set[tuple] = set()  # the parsed calls checked already, in this test

    @settings(FUZZ, max_examples=max(8, FUZZ.max_examples // 4) if command in HEAVY else FUZZ.max_examples)
    @given(st.data())
    def fuzz(data):
        argv = data.draw(argvs(command, tmp_path))
        key = parsed_key(command, argv, tmp_path)
        if key is not None and key in passed:
            return
        check_run(argv)
        if key is not None:
            passed.add(key)

    fuzz()


@pytest.mark.parametrize("argv", [
    ["catalogue", "--max-elements", "1", "--seed", "-5", "--no-store"],  # was a numpy ValueError traceback
    ["catalogue", "--max-elements", "1", "--starts", "1000000", "--no-store"],  # ran for hours
    ["catalogue", "--max-elements", "1", "--bounds", "spring=1:1e300"],  # outside the physical range
    ["optimize", "--layout", "S2", "--k2", "1e30"],  # the example
    ["optimize", "--road", "0", "--c-max", "1.4070938291962023e+82"],  # was a LinAlgError traceback
    ["optimize-network", "--network", str(ROOT / "core" / "presets" / "s2.json"), "--free", "B,G", "--seed", "-1"],
    ["pareto", "--network", str(ROOT / "core" / "presets" / "s2.json"), "--free", "B,G", "--seed", "-1", "--n", "3"],
    ["simulate", "--dt", "1e-300"],
    ["ride", "--network", "/etc/passwd"],
    [],
    ["no-such-command"],
])
def test_found_by_the_fuzz_and_kept(argv):
    check_run(argv)
