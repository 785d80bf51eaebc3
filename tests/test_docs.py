"""The documentation site (``make docs``) and the docstrings it is made from.

The site is built with warnings as errors into a temporary folder; the checks then read
the built HTML: every registered environment id has its page with the Gymnasium-style
sections, the command-line page has every subcommand, the results page has every table
row of the README sections it includes, and the getting-started example runs.

"Public API" for the docstring check means:

* every class, function and module named in ``hearth.__all__`` (read at run time, so the
  classes and functions of the compiled core count too), and the public methods and
  properties of those classes;
* in every public module of the package (a file under ``python/hearth`` whose dotted
  name has no part starting with ``_``; ``hearth.__main__`` is not a module one
  imports), the module itself, every top-level ``def`` and ``class`` whose name does not
  start with ``_``, and the public methods and properties defined in those classes
  (read from the source, so nothing is imported and inherited docstrings do not count).
"""

from __future__ import annotations

import argparse
import ast
import html
import importlib.util
import inspect
import os
import re
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

import gymnasium as gym
import pytest

import hearth
import hearth.envs
from hearth.cli import build_parser

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "python" / "hearth"
DOCS = ROOT / "docs"
#: The packages ``make setup`` installs for the site (the ``docs`` extra).
DOCS_PACKAGES = ("mkdocs", "material", "mkdocstrings", "mkdocstrings_handlers.python")
#: The sections every environment page has (from its class docstring).
ENV_SECTIONS = (
    "Description",
    "Action Space",
    "Observation Space",
    "Rewards",
    "Starting State",
    "Episode End",
    "Arguments",
)


def _hooks() -> ModuleType:
    """The site's hooks module (``scripts/mkdocs_hooks.py``)."""
    spec = importlib.util.spec_from_file_location("mkdocs_hooks", ROOT / "scripts/mkdocs_hooks.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _text(page: Path) -> str:
    """The visible text of a built page's article (tags dropped, entities decoded)."""
    s = page.read_text(encoding="utf-8")
    start, end = s.find("<article"), s.find("</article>")
    assert start >= 0 and end > start, f"{page} has no article"
    s = re.sub(r"<[^>]+>", "", s[start:end])
    return html.unescape(re.sub(r"[ \t]+", " ", s))


def _headings(page: Path, level: int) -> list[str]:
    """The texts of a built page's ``<hN>`` headings (permalinks dropped)."""
    s = page.read_text(encoding="utf-8")
    found = re.findall(rf"<h{level}[^>]*>(.*?)</h{level}>", s, flags=re.S)
    return [html.unescape(re.sub(r"<[^>]+>", "", h)).replace("¶", "").strip() for h in found]


def _registered_ids() -> list[str]:
    return [env_id for env_id in gym.registry if env_id.startswith("hearth/")]


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The site, built by ``mkdocs build --strict`` as ``make docs`` does."""
    missing = [m for m in DOCS_PACKAGES if importlib.util.find_spec(m.split(".")[0]) is None]
    if missing:
        pytest.fail(
            f"the documentation packages are not installed ({', '.join(missing)}): "
            "run `make setup` or `pip install 'hearth[docs]'`"
        )
    out = tmp_path_factory.mktemp("site")
    env = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}
    # No --quiet: it would also hide the warnings that --strict turns into errors.
    proc = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(out)],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, f"mkdocs build --strict failed:\n{proc.stdout}\n{proc.stderr}"
    assert (out / "index.html").is_file()
    return out


def test_every_registered_env_id_has_a_page(site: Path) -> None:
    ids = _registered_ids()
    # The ids the package declares are all registered (and so all get pages).
    assert {env_id for env_id, _, _ in hearth.envs.ENVS} <= set(ids)
    pages = {}
    for page in (site / "envs").rglob("index.html"):
        for title in _headings(page, 1):
            pages[title] = page
    index = (site / "envs" / "index.html").read_text(encoding="utf-8")
    for env_id in ids:
        assert env_id in pages, f"no page with the title {env_id} under envs/"
        page = pages[env_id]
        text = _text(page)
        cls = gym.spec(env_id).entry_point
        module, _, name = str(cls).partition(":")
        doc = inspect.getdoc(getattr(importlib.import_module(module), name))
        assert doc, f"{env_id}: {cls} has no docstring"
        assert doc.splitlines()[0].replace("``", "") in text
        sections = _headings(page, 2)
        missing = [s for s in ENV_SECTIONS if s not in sections]
        assert not missing, f"{env_id}: the page lacks the sections {missing} (has {sections})"
        for row in ("Action space", "Default observation space", "Vector env"):
            assert row in text, f"{env_id}: the page lacks the {row!r} row"
        link = page.parent.relative_to(site / "envs").as_posix()
        assert f'href="{link}/"' in index, f"envs/index.html does not link {env_id}'s page"


def _subparsers(parser: argparse.ArgumentParser) -> Iterator[argparse.ArgumentParser]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                yield sub
                yield from _subparsers(sub)


def test_cli_page_has_every_subcommand(site: Path) -> None:
    page = site / "cli" / "index.html"
    headings = _headings(page, 2)
    progs = [sub.prog for sub in _subparsers(build_parser())]
    assert "hearth eval" in progs and "hearth train jarvis-modules" in progs
    assert [p for p in progs if p not in headings] == []
    text = _text(page)
    for sub in _subparsers(build_parser()):
        for action in sub._actions:
            for flag in action.option_strings:
                assert flag in text, f"{sub.prog} {flag} is not on the command-line page"


def test_results_page_has_the_readme_tables(site: Path) -> None:
    hooks = _hooks()
    sections = hooks.readme_sections((ROOT / "README.md").read_text(encoding="utf-8"))
    wanted = re.findall(r"<!-- readme: (.+?) -->", (DOCS / "results.md").read_text())
    assert len(wanted) >= 3
    text = _text(site / "results" / "index.html")
    rows = 0
    for title in wanted:
        body = sections[title][1]
        for line in body.splitlines():
            if line.startswith("|") and not set(line) <= set("|-: "):
                cells = [c.strip().replace("`", "") for c in line.strip("|").split("|")]
                rows += 1
                for cell in cells:
                    assert cell in text, f"{title!r}: table cell {cell!r} is not on the page"
    assert rows >= 10


def test_getting_started_example_runs(site: Path) -> None:
    assert (site / "getting-started" / "index.html").is_file()
    page = (DOCS / "getting-started.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", page, flags=re.S)
    assert blocks, "getting-started.md has no Python example"
    for code in blocks:
        exec(compile(code, "getting-started.md", "exec"), {"__name__": "docs_example"})


def _public_modules(package: Path) -> Iterator[tuple[str, Path]]:
    for path in sorted(package.rglob("*.py")):
        parts = path.relative_to(package.parent).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if not any(p.startswith("_") for p in parts):
            yield ".".join(parts), path


def _undocumented_in_source(package: Path = PACKAGE) -> tuple[set[str], int]:
    """Names of the public modules' undocumented objects, and how many were looked at."""
    missing: set[str] = set()
    seen = 0

    def skip(node: ast.AST) -> bool:
        decorators = getattr(node, "decorator_list", [])
        return any(
            (isinstance(d, ast.Attribute) and d.attr in ("setter", "deleter"))
            or (isinstance(d, ast.Name) and d.id == "overload")
            for d in decorators
        )

    defs = (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)
    for module, path in _public_modules(package):
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        seen += 1
        if not ast.get_docstring(tree):
            missing.add(module)
        for node in tree.body:
            if not isinstance(node, defs) or node.name.startswith("_") or skip(node):
                continue
            seen += 1
            if not ast.get_docstring(node):
                missing.add(f"{module}.{node.name}")
            if isinstance(node, ast.ClassDef):
                for member in node.body:
                    if (
                        isinstance(member, defs[:2])
                        and not member.name.startswith("_")
                        and not skip(member)
                    ):
                        seen += 1
                        if not ast.get_docstring(member):
                            missing.add(f"{module}.{node.name}.{member.name}")
    return missing, seen


def _undocumented_exports() -> set[str]:
    """The names of ``hearth.__all__`` (and their classes' public members) without one."""
    missing = set()
    for name in hearth.__all__:
        obj = getattr(hearth, name)
        if inspect.isclass(obj):
            if not (obj.__dict__.get("__doc__") or "").strip():
                missing.add(f"hearth.{name}")
            for member, value in vars(obj).items():
                if member.startswith("_") or not (callable(value) or isinstance(value, property)):
                    continue
                if not (getattr(value, "__doc__", None) or "").strip():
                    missing.add(f"hearth.{name}.{member}")
        elif (inspect.ismodule(obj) or callable(obj)) and not (obj.__doc__ or "").strip():
            missing.add(f"hearth.{name}")
    return missing


def test_public_api_has_docstrings() -> None:
    in_source, seen = _undocumented_in_source()
    assert seen > 200, f"only {seen} public objects found: is the package path right?"
    missing = in_source | _undocumented_exports()
    assert not missing, f"public objects without a docstring: {sorted(missing)}"


def test_docstring_check_finds_what_is_missing(tmp_path: Path) -> None:
    package = tmp_path / "pkg"
    (package / "_private").mkdir(parents=True)
    (package / "__init__.py").write_text('"""Doc."""\n')
    (package / "_private" / "__init__.py").write_text("def hidden(): ...\n")
    (package / "mod.py").write_text(
        "def f(): ...\n"
        "def _g(): ...\n"
        'class C:\n    """Doc."""\n'
        "    def m(self): ...\n"
        "    def _n(self): ...\n"
        "    @property\n"
        '    def p(self):\n        """Doc."""\n'
        "    @p.setter\n"
        "    def p(self, v): ...\n"
    )
    missing, seen = _undocumented_in_source(package)
    assert missing == {"pkg.mod", "pkg.mod.f", "pkg.mod.C.m"}
    assert seen == 6  # pkg, pkg.mod, f, C, C.m, C.p
