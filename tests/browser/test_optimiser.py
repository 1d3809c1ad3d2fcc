"""The optimiser page in Chromium: run Tab. 2 in the background and see the table and figures."""

import time
from pathlib import Path

import pytest

from core.defaults import PAPER_TABLE2
from tests.browser.helpers import wait_until

pytestmark = pytest.mark.browser


def trace_count(duo, graph_id):
    return duo.driver.execute_script(
        f"const gd = document.querySelector('#{graph_id} .js-plotly-plot');"
        "return gd && gd._fullData ? gd._fullData.length : 0;"
    )


def test_the_page_opens_with_tab2_and_both_figures_drawn(duo):
    duo.open("/optimizer")
    duo.wait_for_element("#optimizer-table", timeout=30)
    # No click: Tab. 2 is computed, the paper's values under ours, and Fig. 9/10 drawn.
    rows = duo.find_elements("#optimizer-table tbody tr")
    assert len(rows) == len(PAPER_TABLE2) and "%" in rows[0].text and "paper 9 019" in rows[0].text
    wait_until(lambda: trace_count(duo, "optimizer-fig9") == 4 and trace_count(duo, "optimizer-fig10") == 12)
    assert duo.find_element("#optimizer-csv-button").is_enabled()
    assert duo.get_logs() == []


def test_run_table2_fills_the_table_and_figures(duo):
    duo.open("/optimizer")
    duo.wait_for_element("#optimizer-run", timeout=30)
    assert "paper 9 019" in duo.find_element("#optimizer-table").text
    duo.find_element("#optimizer-run").click()
    duo.wait_for_contains_text("#optimizer-status", "Done", timeout=60)
    duo.wait_for_contains_text("#optimizer-table", "%", timeout=10)
    rows = duo.find_elements("#optimizer-table tbody tr")
    assert len(rows) == len(PAPER_TABLE2)
    assert "%" in rows[0].text and "paper 214.2" in rows[0].text
    assert "(J1 − J2) / J1" in duo.find_element("#optimizer-summary").text
    end = time.time() + 10
    while time.time() < end and (trace_count(duo, "optimizer-fig9") < 4 or trace_count(duo, "optimizer-fig10") < 12):
        time.sleep(0.2)
    assert trace_count(duo, "optimizer-fig9") == 4
    assert trace_count(duo, "optimizer-fig10") == 12
    assert duo.find_element("#optimizer-csv-button").is_enabled()
    # The run is kept for the session: away to the explorer and back, the table is still there.
    duo.find_element("#app-navbar a.nav-link[href='/explorer']").click()
    duo.wait_for_element("#explorer-graph", timeout=10)
    duo.find_element("#app-navbar a.nav-link[href='/optimizer']").click()
    duo.wait_for_contains_text("#optimizer-table", "%", timeout=10)
    assert duo.get_logs() == []


def test_a_sweep_can_be_cancelled_and_run_again(duo):
    duo.open("/optimizer")
    duo.wait_for_element("#optimizer-sweep-run", timeout=30)
    n_box = duo.find_element("#optimizer-sweep-n")
    n_box.clear()
    n_box.send_keys("60")
    duo.find_element("#optimizer-sweep-run").click()
    duo.wait_for_element("#optimizer-sweep-cancel:not([disabled])", timeout=20)
    duo.find_element("#optimizer-sweep-cancel").click()
    duo.wait_for_element("#optimizer-sweep-run:not([disabled])", timeout=20)
    assert trace_count(duo, "optimizer-sweep-graph") == 0
    n_box.clear()
    n_box.send_keys("3")
    duo.find_element("#optimizer-sweep-run").click()
    duo.wait_for_contains_text("#optimizer-sweep-status", "Done: 3 points", timeout=60)
    assert len(duo.find_elements("#optimizer-sweep-table tbody tr")) == 3
    # Away through the navbar and back: the finished sweep is still there.
    duo.find_element('.nav-link[href="/explorer"]').click()
    duo.wait_for_element("#explorer-graph", timeout=10)
    duo.find_element('.nav-link[href="/optimizer"]').click()
    duo.wait_for_element("#optimizer-sweep-run", timeout=10)
    wait_until(lambda: len(duo.find_elements("#optimizer-sweep-table tbody tr")) == 3)
    assert trace_count(duo, "optimizer-sweep-graph") == 2
    assert duo.get_logs() == []


def wait_for_file(folder, name, timeout=20):
    path = Path(folder) / name
    end = time.time() + timeout
    while time.time() < end:
        if path.exists() and path.stat().st_size > 0:
            return path
        time.sleep(0.2)
    raise AssertionError(f"{name} was not downloaded into {folder}: {sorted(p.name for p in Path(folder).iterdir())}")


def test_tab2_downloads_as_csv_and_fig9_as_svg(duo):
    duo.open("/optimizer")
    duo.wait_for_element("#optimizer-run", timeout=30)
    duo.find_element("#optimizer-run").click()
    duo.wait_for_contains_text("#optimizer-table", "%", timeout=60)
    duo.find_element("#optimizer-csv-button").click()
    csv = wait_for_file(duo.download_path, "inerterlab-table2.csv")
    lines = csv.read_text().splitlines()
    assert lines[0].startswith("row,k2 [N/m],") and len(lines) == 1 + len(PAPER_TABLE2)
    duo.find_element("""button[id*='"graph":"optimizer-fig9"']""").click()
    svg = wait_for_file(duo.download_path, "inerterlab-fig9.svg")
    assert svg.read_text().lstrip().startswith("<svg")
    assert duo.get_logs() == []


def test_on_a_phone_tab2_fits_without_its_own_sideways_scroll_and_says_what_the_grey_is(duo):
    duo.driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                               {"width": 390, "height": 1200, "deviceScaleFactor": 1, "mobile": True})
    duo.open("/optimizer")
    duo.wait_for_element("#optimizer-table tbody tr", timeout=30)
    fit = duo.driver.execute_script(
        "const t = document.querySelector('#optimizer-table'); const box = t.parentElement;"
        "return [t.scrollWidth, box.clientWidth, document.documentElement.scrollWidth];")
    assert fit[0] <= fit[1] and fit[2] <= 390, fit
    # Every number on one line: a cell of two lines (ours above the paper's) is never taller.
    heights = duo.driver.execute_script(
        "return [...document.querySelectorAll('#optimizer-table tbody td div.fw-semibold')].map("
        "d => d.getBoundingClientRect().height)")
    assert heights and max(heights) < 1.8 * min(heights), heights
    assert "the paper's printed one" in duo.find_element("#optimizer-table caption").text
    assert "9 019" in duo.find_element("#optimizer-table").text
    assert duo.get_logs() == []
