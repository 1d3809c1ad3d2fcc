"""The layers point one way: pages -> core, cli -> core; core knows neither the CLI nor the app.

Read from the sources (ast), so a new module is covered the day it is added.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def imports_of(path: Path) -> set[str]:
    """Every module a file imports, absolute names (``from x import y`` gives ``x`` and ``x.y``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
            names.update(f"{node.module}.{alias.name}" for alias in node.names)
    return names


def modules(folder: str) -> list[Path]:
    return sorted((ROOT / folder).rglob("*.py"))


def _is(name: str, package: str) -> bool:
    return name == package or name.startswith(package + ".")


ENGINE = [p for p in modules("core")
          if "cli" not in p.relative_to(ROOT / "core").parts and p.name != "__main__.py"]


@pytest.mark.parametrize("path", ENGINE, ids=lambda p: str(p.relative_to(ROOT)))
def test_the_engine_imports_neither_the_app_nor_the_cli(path):
    bad = sorted(n for n in imports_of(path)
                 if any(_is(n, pkg) for pkg in ("dash", "plotly", "flask", "pages", "core.cli", "app")))
    assert not bad, f"{path.relative_to(ROOT)} imports {bad}"


@pytest.mark.parametrize("path", modules("pages"), ids=lambda p: str(p.relative_to(ROOT)))
def test_pages_do_not_import_the_cli(path):
    bad = sorted(n for n in imports_of(path) if _is(n, "core.cli"))
    assert not bad, f"{path.relative_to(ROOT)} imports {bad}: the CLI is a front end beside the pages"


def test_the_checks_see_a_forbidden_import(tmp_path):
    # The test must be able to fail: a file importing dash is caught.
    bad = tmp_path / "m.py"
    bad.write_text("from dash import html\nimport core.cli._output\n")
    assert {"dash", "core.cli._output"} <= imports_of(bad)


@pytest.mark.parametrize("path", [*modules("core"), *modules("pages")], ids=lambda p: str(p.relative_to(ROOT)))
def test_no_module_is_over_600_lines(path):
    n = len(path.read_text(encoding="utf-8").splitlines())
    assert n <= 600, f"{path.relative_to(ROOT)} has {n} lines: split it along its sections"
