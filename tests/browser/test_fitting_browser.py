"""The fitting page as a person uses it: it opens on the paper's signals fitted, takes an upload, names
files it cannot take (too large alone, too large together, broken) and keeps the results; the console
stays clean; on a 390 px phone nothing scrolls sideways."""

from pathlib import Path

import pytest

from pages._fitting_model import MAX_BATCH_BYTES

pytestmark = pytest.mark.browser

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
FILE_INPUT = "#fitting-upload input[type=file]"


def choose_files(duo, *paths: Path) -> None:
    """Pick ``paths`` in the upload's file dialog (a fresh choice, as a person's second pick is)."""
    field = duo.find_element(FILE_INPUT)
    duo.driver.execute_script("arguments[0].value = '';", field)
    field.send_keys("\n".join(str(p) for p in paths))


def sparse(path: Path, size: int) -> Path:
    with path.open("wb") as handle:
        handle.truncate(size)
    return path


def traces(duo, graph_id: str) -> int:
    return duo.driver.execute_script(
        f"const gd = document.querySelector('#{graph_id} .js-plotly-plot');"
        "return gd && gd._fullData ? gd._fullData.length : 0;")


def test_the_page_opens_fitted_takes_an_upload_and_names_the_files_it_cannot_take(duo, tmp_path):
    duo.open("/fitting")
    # Fitted before anyone touches it: the paper's own signals, both methods, every plot drawn.
    duo.wait_for_contains_text("#fitting-paper", "34.12 kg", timeout=30)
    assert "8.357 kg" in duo.find_element("#fitting-lsq").text
    assert "counted damping as inertance" in duo.find_element("#fitting-finding").text
    assert traces(duo, "fitting-graph-force") == 3 and traces(duo, "fitting-graph-loop") == 4

    choose_files(duo, EXAMPLES / "rig_realistic.csv")
    duo.wait_for_contains_text("#fitting-lsq", "28.49 kg", timeout=15)
    assert "Sample" in duo.find_element("#fitting-preview").text

    # Above 50 MB: the browser holds it back, the page names it, the results stay.
    choose_files(duo, sparse(tmp_path / "huge.csv", 51_000_000))
    duo.wait_for_contains_text("#fitting-size-alert", "huge.csv is 51.0 MB, above the limit of 50.0 MB", timeout=10)
    assert "28.49 kg" in duo.find_element("#fitting-lsq").text

    # Each below 50 MB, together more than one request carries (the server would answer 413): named too.
    half = MAX_BATCH_BYTES // 2 + 1_000_000
    choose_files(duo, sparse(tmp_path / "a.csv", half), sparse(tmp_path / "b.csv", half))
    duo.wait_for_contains_text("#fitting-size-alert", "too large together", timeout=10)
    assert "a.csv, b.csv: together" in duo.find_element("#fitting-size-alert").text
    assert "28.49 kg" in duo.find_element("#fitting-lsq").text

    # A broken file: named in an alert, the previous files stay loaded and fitted.
    broken = tmp_path / "broken.csv"
    broken.write_text("t [ms],x [mm],F [N]\n")
    choose_files(duo, broken)
    duo.wait_for_contains_text("#fitting-upload-alert", "broken.csv", timeout=10)
    assert "header but no data rows" in duo.find_element("#fitting-upload-alert").text
    assert "Still loaded: paper_eq9_eq12.csv, rig_realistic.csv" in duo.find_element("#fitting-upload-alert").text
    assert "28.49 kg" in duo.find_element("#fitting-lsq").text

    assert duo.get_logs() == []


def test_nothing_scrolls_sideways_on_a_390_px_phone(duo):
    duo.driver.set_window_size(390, 844)
    duo.open("/fitting")
    duo.wait_for_contains_text("#fitting-paper", "34.12 kg", timeout=30)
    width = duo.driver.execute_script("return [document.documentElement.scrollWidth, "
                                      "document.documentElement.clientWidth]")
    assert width[0] <= width[1], width
    assert duo.get_logs() == []
