"""The shell: pages at the issue's paths, the navbar, the background manager, `python app.py`."""

import os
import subprocess
import sys
import time
import urllib.request
from html import escape
from pathlib import Path

import dash
import pytest

from background import make_background_manager
from core.defaults import PAPER_TABLE2
from pages import _explorer_model as model
from pages._components import dom_id
from pages._ids import AppIds, ExplorerIds, HomeIds, OptimiserIds
from tests.browser.helpers import component_ids, page_heading, walk
from tests.conftest import free_port

ROOT = Path(__file__).resolve().parents[2]


def test_pages_sit_at_the_issue_paths(inerterlab_app):
    paths = {page["path"] for page in dash.page_registry.values()}
    assert paths == {"/", "/explorer", "/optimizer", "/fitting", "/devices", "/topology", "/road", "/catalogue",
                     "/ride", "/synthesis"}
    assert inerterlab_app.server is not None


def test_navbar_lists_every_page_in_order(inerterlab_app):
    from app import navbar

    import dash_bootstrap_components as dbc

    def links(component):
        if isinstance(component, dbc.NavLink):
            yield component.href
        children = getattr(component, "children", None)
        for child in children if isinstance(children, list) else [children]:
            if child is not None and not isinstance(child, str):
                yield from links(child)

    order = sorted(dash.page_registry.values(), key=lambda p: p["order"])
    assert list(links(navbar())) == [p["relative_path"] for p in order]
    assert [p["path"] for p in order][:3] == ["/", "/explorer", "/optimizer"]


def test_background_manager_is_diskcache_in_the_cache_dir(tmp_path, monkeypatch):
    monkeypatch.setenv("INERTERLAB_CACHE_DIR", str(tmp_path))
    manager = make_background_manager()
    assert isinstance(manager, dash.DiskcacheManager)
    assert Path(manager.handle.directory) == tmp_path


def registered_pages():
    return sorted(dash.page_registry.values(), key=lambda p: p["order"])


def test_every_page_lays_out_its_own_content(inerterlab_app):
    # Each registered page's layout(), called as Dash calls it: a heading of its own and ids no other
    # page uses (a page that raised, returned the shell or copied another would fail here).
    seen_headings, seen_ids = {}, {}
    for page in registered_pages():
        tree = page["layout"]()
        heading = page_heading(tree)
        assert heading, f"{page['path']} has no h1/h2"
        assert heading not in seen_headings, f"{page['path']} repeats the heading of {seen_headings.get(heading)}"
        seen_headings[heading] = page["path"]
        ids = component_ids(tree)
        assert ids, f"{page['path']} has no component with an id"
        assert len(ids) == len(set(ids)), f"{page['path']} repeats an id"
        for other_path, other_ids in seen_ids.items():
            assert not set(ids) & other_ids, f"{page['path']} and {other_path} share ids {set(ids) & other_ids}"
        seen_ids[page["path"]] = set(ids)


def test_the_explorer_optimiser_and_home_lay_out_their_figures_and_controls(inerterlab_app):
    explorer = component_ids(dash.page_registry["pages.explorer"]["layout"](preset="2"))
    for name in model.NAMES:
        assert dom_id({"type": ExplorerIds.SLIDER, "param": name}) in explorer
        assert dom_id({"type": ExplorerIds.TEXT, "param": name}) in explorer
    assert {ExplorerIds.GRAPH, ExplorerIds.J1, ExplorerIds.J2, ExplorerIds.IMPROVEMENT} <= set(explorer)
    optimiser = component_ids(dash.page_registry["pages.optimiser"]["layout"]())
    assert {OptimiserIds.TABLE, OptimiserIds.FIG9, OptimiserIds.FIG10, OptimiserIds.SWEEP_RUN} <= set(optimiser)
    home = component_ids(dash.page_registry["pages.home"]["layout"]())
    assert {HomeIds.GRAPH, HomeIds.K2} <= set(home)


def test_each_path_is_served_with_its_own_title_and_description(inerterlab_app):
    # The HTML is the same shell for every path except its meta title and description, which Dash
    # takes from the page registered there: an unregistered path would get the app's.
    client = inerterlab_app.server.test_client()
    for page in registered_pages():
        response = client.get(page["relative_path"])
        assert response.status_code == 200, page["path"]
        html_text = response.get_data(as_text=True)
        assert f'property="og:title" content="{escape(page["title"])}"' in html_text, page["path"]
        assert f'content="{escape(page["description"])}"' in html_text, page["path"]


def test_navbar_folds_into_a_menu_on_a_narrow_screen(inerterlab_app):
    from app import navbar

    import dash_bootstrap_components as dbc

    bar = navbar()
    assert bar.expand == "lg"
    found = {getattr(c, "id", None): c for c in walk(bar)}
    assert isinstance(found[AppIds.NAV_TOGGLER], dbc.NavbarToggler)
    assert isinstance(found[AppIds.NAV_COLLAPSE], dbc.Collapse) and found[AppIds.NAV_COLLAPSE].navbar is True
    links = [c.href for c in walk(found[AppIds.NAV_COLLAPSE]) if isinstance(c, dbc.NavLink)]
    assert links == [p["relative_path"] for p in registered_pages()]


def test_home_sentence_states_the_benefit_of_each_row():
    from pages import home

    for row in range(1, len(PAPER_TABLE2) + 1):
        figure, sentence = home.benefit(row)
        view = model.explore(model.preset(row))
        assert f"from {view.peak1.J:.3f} for S1 to {view.peak2.J:.3f} for S2" in sentence
        assert f"{view.improvement_pct:.1f} % lower" in sentence
        assert len(figure["data"]) == 3 and figure["data"][2]["y"] == [view.peak1.J, view.peak2.J]


@pytest.mark.slow  # seconds on this machine: in the whole suite, not the quick part (README)
def test_python_app_py_serves_on_port_from_the_environment(tmp_path):
    port = free_port()
    env = {**os.environ, "PORT": str(port), "HOST": "127.0.0.1", "INERTERLAB_CACHE_DIR": str(tmp_path)}
    env.pop("DASH_DEBUG", None)
    server = subprocess.Popen([sys.executable, "app.py"], cwd=ROOT, env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    try:
        body = None
        for _ in range(100):
            try:
                body = urllib.request.urlopen(f"http://127.0.0.1:{port}/explorer", timeout=2).read()
                break
            except OSError:
                if server.poll() is not None:
                    pytest.fail(f"app.py exited: {server.stdout.read().decode()[-2000:]}")
                time.sleep(0.2)
        assert body is not None and b"InerterLab" in body
    finally:
        server.terminate()
        server.wait(timeout=10)
