"""The shell: pages at the issue's paths, the navbar, the background manager, `python app.py`."""

import os
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import dash
import pytest

from background import make_background_manager
from core.defaults import PAPER_TABLE2
from pages import _explorer_model as model
from tests.conftest import free_port

ROOT = Path(__file__).resolve().parents[2]


def test_pages_sit_at_the_issue_paths(inerterlab_app):
    paths = {page["path"] for page in dash.page_registry.values()}
    assert paths == {"/", "/explorer", "/optimizer", "/fitting", "/devices", "/topology"}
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


def test_every_page_renders_on_the_server(inerterlab_app):
    client = inerterlab_app.server.test_client()
    for path in ("/", "/explorer?preset=2", "/optimizer", "/fitting", "/devices", "/topology"):
        assert client.get(path).status_code == 200, path


def test_home_sentence_states_the_benefit_of_each_row():
    from pages import home

    for row in range(1, len(PAPER_TABLE2) + 1):
        figure, sentence = home.benefit(row)
        view = model.explore(model.preset(row))
        assert f"J1 = {view.peak1.J:.3f}" in sentence and f"J2 = {view.peak2.J:.3f}" in sentence
        assert f"{view.improvement_pct:.1f} % lower" in sentence
        assert len(figure["data"]) == 4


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
