"""``python -m core dmf|peak|topology|optimize|table2``: the JSON contracts and the error path."""

import json
import subprocess
import sys

import numpy as np
import pytest

from core.cli import main
from tests.conftest import run_cli
from core.quarter_car.model import QuarterCar, dmf_closed_form


def run(*args):
    result = run_cli(*args)
    return result.code, result.out, result.err


def test_a_real_process_prints_one_json_document_and_exits_2_on_bad_input():
    # The one subprocess smoke test of the CLI: the entry point, stdout and the exit status for real.
    proc = subprocess.run([sys.executable, "-m", "core", "peak", "--layout", "S2", "--json"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["J"] == pytest.approx(1.24519649, rel=1e-7)
    proc = subprocess.run([sys.executable, "-m", "core", "peak", "--k2", "-1"], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 2 and proc.stderr.startswith("error: ") and "Traceback" not in proc.stderr


def test_dmf_json_contract():
    code, out, err = run("dmf", "--layout", "S1", "--m1", "30", "--m2", "350", "--k1", "230000",
                         "--k2", "60000", "--c", "8366", "--fmin", "0", "--fmax", "50", "--n", "11", "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert set(doc) == {"f_hz", "dmf"}
    np.testing.assert_allclose(doc["f_hz"], np.linspace(0, 50, 11))
    expected = dmf_closed_form("S1", QuarterCar(k2=60e3, c=8366.0), np.linspace(0, 50, 11))
    np.testing.assert_allclose(doc["dmf"], expected, rtol=1e-10)


def test_peak_json_contract_and_defaults(capsys):
    assert main(["peak", "--layout", "S2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(doc) == {"J", "f_peak_hz"}
    assert doc["J"] == pytest.approx(1.24519649, rel=1e-7)  # Tab. 2 row 1 printed S2 parameters


def test_undamped_peak_is_null_with_a_warning(capsys):
    assert main(["peak", "--layout", "S1", "--c", "0", "--json"]) == 0
    captured = capsys.readouterr()
    doc = json.loads(captured.out)
    assert doc["J"] is None and doc["unbounded"] is True
    assert "undamped resonance" in captured.err


def test_topology_json_contract(capsys):
    assert main(["topology", "--layout", "S1", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["nodes"] == [0, 1, 2, 3]
    assert doc["branches"][0] == {"name": "A", "element": "spring", "symbol": "k2", "nodes": [2, 3]}
    assert doc["matrix"][0] == [0, 0, 1, 1, 0, 1]


def test_optimise_json_contract(capsys):
    assert main(["optimize", "--layout", "S2", "--k2", "80000", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(doc) == {"c", "b", "J", "f_peak_hz", "evaluations", "elapsed_s"}
    assert doc["J"] < 1.3665212  # J at the printed row 4
    assert main(["optimize", "--layout", "S1", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["b"] == 0


def test_table2_json_contract():
    code, out, err = run("table2", "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert set(doc) == {"rows", "improvement_pct", "elapsed_s"}
    assert len(doc["rows"]) == 6
    assert set(doc["rows"][0]) >= {"k2", "c1", "J1", "c2", "b2", "J2", "paper"}
    assert set(doc["rows"][0]["paper"]) == {"c1", "c2", "b2", "J1", "J2"}
    assert set(doc["improvement_pct"]) == {"relative_to_J2", "relative_to_J1"}


def test_readable_output_without_json(capsys):
    assert main(["topology", "--layout", "S2"]) == 0
    out = capsys.readouterr().out
    assert "G: inerter" in out and out.splitlines()[0].split() == ["node", *"ABCDEFG"]


@pytest.mark.parametrize(
    "args, words",
    [
        (["dmf", "--m1", "-3", "--json"], "m1"),
        (["dmf", "--m2", "abc"], "--m2: the value must be a number, got 'abc'"),
        # The pages' number rule (core.numbers): float() read 1_000 and took 1,000 for nothing.
        (["dmf", "--m2", "1_000"], "without '_'"),
        (["peak", "--k2", "60,000"], "reads as 60 (decimal comma) or 60000 (thousands separator)"),
        (["peak", "--k2", "٦٠٠٠٠"], "the digits 0-9"),
        (["dmf", "--n", "2.5"], "--n: the value must be a whole number"),
        (["dmf", "--fmin", "5", "--fmax", "1"], "fmin must be below fmax"),
        (["dmf", "--n", "1"], "n must be"),
        (["peak", "--k2", "nan"], "finite"),
        (["peak", "--layout", "S1", "--b", "10"], "S2"),
        (["topology", "--layout", "S9"], "unknown layout"),
        (["optimize", "--b-max", "-1"], "b_max"),
        (["nonsense"], "invalid choice"),
        # What the user typed is echoed escaped: a record separator or a line feed in a column name
        # ended the one line (str.splitlines breaks at both; found by tests/core/test_fuzz_cli.py).
        (["fit", "examples/paper_eq9_eq12.csv", "--time-col", "0\x1e0"], "no column '0\\x1e0' for time"),
        (["fit", "examples/paper_eq9_eq12.csv", "--force-col", "F\nx"], "no column 'F\\nx'"),
    ],
)
def test_bad_input_exits_2_with_one_line(args, words):
    code, out, err = run(*args)
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and words in lines[0]
    assert "Traceback" not in err
