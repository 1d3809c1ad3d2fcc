"""The layers point one way: pages -> core, cli -> core; core knows neither the CLI nor the app.

The engine (everything in core/ but its command line) is numerics only: no web framework, no job
queue, no store, no environment. Infrastructure (Celery, Redis, diskcache, the settings read from
the environment) lives in background/, which the shell, the pages and the CLI may use.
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


#: What the engine may not import: the app, the CLI, and every piece of infrastructure.
FORBIDDEN_IN_ENGINE = ("dash", "plotly", "flask", "pages", "core.cli", "app", "background", "worker", "security",
                       "celery", "kombu", "redis", "diskcache")


def reads_environment(path: Path) -> list[int]:
    """Lines of ``path`` that read the environment (``os.environ``, ``os.getenv``, ``from os import environ``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    lines = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and node.attr in ("environ", "getenv", "environb") \
                and isinstance(node.value, ast.Name) and node.value.id == "os":
            lines.append(node.lineno)
        elif isinstance(node, ast.ImportFrom) and node.module == "os" \
                and any(a.name in ("environ", "getenv", "environb") for a in node.names):
            lines.append(node.lineno)
    return lines


def engine_violations(path: Path) -> list[str]:
    """What in ``path`` the engine may not have: forbidden imports and environment reads."""
    bad = sorted(n for n in imports_of(path) if any(_is(n, pkg) for pkg in FORBIDDEN_IN_ENGINE))
    return bad + [f"the environment (line {n})" for n in sorted(reads_environment(path))]


ENGINE = [p for p in modules("core")
          if "cli" not in p.relative_to(ROOT / "core").parts and p.name != "__main__.py"]


@pytest.mark.parametrize("path", ENGINE, ids=lambda p: str(p.relative_to(ROOT)))
def test_the_engine_is_numerics_only(path):
    bad = engine_violations(path)
    assert not bad, f"{path.relative_to(ROOT)} uses {bad}: infrastructure belongs in background/"


@pytest.mark.parametrize("path", modules("pages"), ids=lambda p: str(p.relative_to(ROOT)))
def test_pages_do_not_import_the_cli(path):
    bad = sorted(n for n in imports_of(path) if _is(n, "core.cli"))
    assert not bad, f"{path.relative_to(ROOT)} imports {bad}: the CLI is a front end beside the pages"


def test_the_checks_see_a_forbidden_import(tmp_path):
    # The test must be able to fail: a file importing dash, the CLI or the infrastructure is caught,
    # and so is each way of reading the environment; a clean numerics module is not.
    bad = tmp_path / "m.py"
    bad.write_text("from dash import html\nimport core.cli._output\nimport redis\nfrom celery import group\n"
                   "import diskcache.core\nfrom background.settings import settings\nimport os\n"
                   "url = os.environ.get('REDIS_URL')\nhome = os.getenv('HOME')\nfrom os import environ\n")
    found = engine_violations(bad)
    for name in ("dash", "core.cli._output", "redis", "celery", "diskcache.core", "background.settings"):
        assert name in found
    assert [f for f in found if f.startswith("the environment")] == [
        "the environment (line 8)", "the environment (line 9)", "the environment (line 10)"]
    good = tmp_path / "ok.py"
    good.write_text("import os\nimport numpy as np\nfrom core.errors import InerterLabError\nn = os.cpu_count()\n")
    assert engine_violations(good) == []


@pytest.mark.parametrize("path", [*modules("core"), *modules("pages")], ids=lambda p: str(p.relative_to(ROOT)))
def test_no_module_is_over_600_lines(path):
    n = len(path.read_text(encoding="utf-8").splitlines())
    assert n <= 600, f"{path.relative_to(ROOT)} has {n} lines: split it along its sections"
