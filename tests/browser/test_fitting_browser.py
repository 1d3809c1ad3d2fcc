"""The fitting page as a person uses it: drop the paper's file on the upload, read the results, then
try a file that is too large and one that is broken; the results stay and the console stays clean."""

from pathlib import Path

import pytest

pytestmark = pytest.mark.browser

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
FILE_INPUT = "#fitting-upload input[type=file]"


def choose_file(duo, path: Path) -> None:
    """Pick ``path`` in the upload's file dialog (a fresh choice, as a person's second pick is)."""
    field = duo.find_element(FILE_INPUT)
    duo.driver.execute_script("arguments[0].value = '';", field)
    field.send_keys(str(path))


def test_uploading_the_paper_file_shows_both_methods_and_bad_files_leave_them(duo, tmp_path):
    duo.open("/fitting")
    duo.wait_for_contains_text("#fitting-paper", "No recording fitted yet", timeout=10)

    choose_file(duo, EXAMPLES / "paper_eq9_eq12.csv")
    duo.wait_for_contains_text("#fitting-paper", "34.12 kg", timeout=15)
    duo.wait_for_contains_text("#fitting-lsq", "8.357 kg", timeout=5)
    assert "not identifiable at one frequency" in duo.find_element("#fitting-lsq").text
    assert "counted damping as inertance" in duo.find_element("#fitting-finding").text
    # The pickers were prefilled from the header, and the plots were drawn.
    assert "t [ms]" in duo.find_element("#fitting-preview").text
    assert duo.driver.execute_script(
        "const gd = document.querySelector('#fitting-graph-force .js-plotly-plot');"
        "return gd && gd._fullData ? gd._fullData.length : 0;") == 3

    # Above 50 MB: the browser refuses it, the page names it, the results stay.
    huge = tmp_path / "huge.csv"
    with huge.open("wb") as handle:
        handle.truncate(51_000_000)
    choose_file(duo, huge)
    duo.wait_for_contains_text("#fitting-size-alert", "huge.csv is 51.0 MB, above the limit of 50.0 MB", timeout=10)
    assert "34.12 kg" in duo.find_element("#fitting-paper").text

    # A broken file: named in an alert, the previous file stays loaded and fitted.
    broken = tmp_path / "broken.csv"
    broken.write_text("t [ms],x [mm],F [N]\n")
    choose_file(duo, broken)
    duo.wait_for_contains_text("#fitting-upload-alert", "broken.csv", timeout=10)
    assert "header but no data rows" in duo.find_element("#fitting-upload-alert").text
    assert "Still loaded: paper_eq9_eq12.csv" in duo.find_element("#fitting-upload-alert").text
    assert "34.12 kg" in duo.find_element("#fitting-paper").text

    assert duo.get_logs() == []
