"""MkDocs hooks of the Hearth documentation site (``mkdocs.yml``: ``hooks:``).

The pages that would go stale if written by hand are made from the code at build time:

* one page per Gymnasium environment id registered by ``import hearth`` (every id in
  ``gymnasium.registry`` under the ``hearth/`` namespace), from its class docstring, its
  constructor signature and its default spaces; they form the "Environments" section of
  the navigation, so a newly registered id gets a page with no edit here;
* ``cli.md``: ``hearth --help`` and the help of every subcommand, from
  :func:`hearth.cli.build_parser`;
* ``<!-- readme: TITLE -->`` in a page is replaced by the body of the README section
  with that heading (the results tables and the two commands live only in README.md);
  ``<!-- hearth:env-table -->`` by a table of the registered environments.

A README section or an environment docstring that is missing fails the build.
"""

from __future__ import annotations

import argparse
import importlib
import inspect
import os
import posixpath
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from mkdocs.exceptions import PluginError
from mkdocs.structure.files import File, Files

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
#: The navigation entry that becomes the section of environment pages.
ENV_NAV_TITLE = "Environments"
ENV_INDEX = "envs/index.md"
CLI_PAGE = "cli.md"
#: Width of the generated ``--help`` texts.
HELP_WIDTH = 90

_README_DIRECTIVE = re.compile(r"^<!-- readme: (?P<title>.+?) -->[ \t]*$", re.M)
_ENV_TABLE_DIRECTIVE = "<!-- hearth:env-table -->"
_ROLE = re.compile(r":(?:class|func|meth|mod|data|attr|exc|obj):`~?([^`]+)`")
_HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
_LINK = re.compile(r"(\]\()([^)#\s]+)")


# -- environments ---------------------------------------------------------------------


def _gym() -> Any:
    """Gymnasium, with the hearth environments registered."""
    import gymnasium as gym

    import hearth  # noqa: F401  (registers the envs)

    return gym


def env_ids() -> list[str]:
    """The Gymnasium ids registered by ``import hearth``, in registration order."""
    return [env_id for env_id in _gym().registry if env_id.startswith("hearth/")]


def env_page_path(env_id: str) -> str:
    """The page (relative to ``docs/``) of an environment id."""
    return f"envs/{env_id.split('/', 1)[1].lower()}.md"


def _entry(spec_entry: Any) -> Any:
    if isinstance(spec_entry, str):
        module, _, name = spec_entry.partition(":")
        return getattr(importlib.import_module(module), name)
    return spec_entry


def _entry_name(spec_entry: Any) -> str:
    if isinstance(spec_entry, str):
        return spec_entry.replace(":", ".")
    return f"{spec_entry.__module__}.{spec_entry.__qualname__}"


def _escape(text: str) -> str:
    """Docstring prose as Markdown text: ``<`` and ``*`` are literal (as in ``L*``), except
    a ``*`` that starts a list item."""
    text = text.replace("<", "&lt;").replace("*", "\\*")
    return re.sub(r"(?m)^([ \t]*)\\\*(?= )", r"\1*", text)


def _markdown_text(text: str) -> str:
    """Docstring text as Markdown: Sphinx roles become code, the prose outside code spans
    is escaped (:func:`_escape`)."""
    text = _ROLE.sub(lambda m: f"``{m.group(1)}``", text)
    parts = re.split(r"(``.*?``|`[^`]*`)", text, flags=re.S)
    return "".join(p if i % 2 else _escape(p) for i, p in enumerate(parts))


def _default_spaces(cls: type) -> tuple[str, str]:
    from hearth.envs import _common

    kind = getattr(cls, "_kind", "household")
    observation = _common.observation_space(_common.env_config(kind).layout())
    return repr(_common.action_space()), repr(observation)


def _signature(cls: type) -> str:
    """The constructor's signature, one parameter a line (annotations as written)."""
    params = []
    for p in inspect.signature(cls).parameters.values():
        text = p.name
        if p.annotation is not inspect.Parameter.empty:
            ann = (
                p.annotation
                if isinstance(p.annotation, str)
                else inspect.formatannotation(p.annotation)
            )
            text += f": {ann}"
        if p.default is not inspect.Parameter.empty:
            text += f" = {p.default!r}"
        params.append(f"    {text},")
    return "\n".join([f"{cls.__name__}(", *params, ")"])


def env_summary(env_id: str) -> tuple[Any, str, str]:
    """``(spec, class docstring summary, rest of the docstring)`` of an environment id."""
    spec = _gym().spec(env_id)
    cls = _entry(spec.entry_point)
    doc = cls.__dict__.get("__doc__")
    if not doc or not doc.strip():
        raise PluginError(f"{env_id}: {_entry_name(spec.entry_point)} has no docstring")
    summary, _, body = inspect.cleandoc(doc).partition("\n")
    return spec, summary.strip(), body.strip()


def env_page(env_id: str) -> str:
    """The Markdown page of one registered environment id."""
    spec, summary, body = env_summary(env_id)
    cls = _entry(spec.entry_point)
    action, observation = _default_spaces(cls)
    make = f'gymnasium.make("{env_id}")'
    if spec.vector_entry_point is not None:
        vector = (
            f'`gymnasium.make_vec("{env_id}", num_envs=N)`: native '
            f"(`{_entry_name(spec.vector_entry_point)}`)"
        )
    else:
        vector = "Gymnasium's `SyncVectorEnv` / `AsyncVectorEnv` (no native vector env)"
    signature = _signature(cls)
    lines = [
        f"# {env_id}",
        "",
        _markdown_text(summary),
        "",
        "| | |",
        "|---|---|",
        f"| Make | `{make}` (after `import hearth`) |",
        f"| Class | `{_entry_name(spec.entry_point)}` |",
        f"| Vector env | {vector} |",
        f"| Action space | `{action}` |",
        f"| Default observation space | `{observation}` |",
        "",
        "Constructor (the keyword arguments of `gymnasium.make`):",
        "",
        "```python",
        signature,
        "```",
        "",
        _link_env_ids(_markdown_text(body), env_id),
        "",
    ]
    return "\n".join(lines)


def _link_env_ids(markdown: str, env_id: str) -> str:
    """Code spans naming another registered id become links to its page."""
    for other in env_ids():
        if other != env_id:
            page = posixpath.basename(env_page_path(other))
            markdown = markdown.replace(f"``{other}``", f"[``{other}``]({page})")
    return markdown


def env_table(page_path: str) -> str:
    """A Markdown table of the registered environments, linked from ``page_path``."""
    rows = ["| id | class | native vector env | |", "|---|---|---|---|"]
    for env_id in env_ids():
        spec, summary, _ = env_summary(env_id)
        link = posixpath.relpath(env_page_path(env_id), posixpath.dirname(page_path) or ".")
        vector = "yes" if spec.vector_entry_point is not None else "no"
        name = _entry_name(spec.entry_point).rsplit(".", 1)[1]
        rows.append(f"| [`{env_id}`]({link}) | `{name}` | {vector} | {_markdown_text(summary)} |")
    return "\n".join(rows)


# -- command line ---------------------------------------------------------------------


def _subcommands(
    parser: argparse.ArgumentParser,
) -> Iterator[tuple[str, argparse.ArgumentParser]]:
    """``(help line, parser)`` of every subcommand below ``parser``, depth first."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            helps = {a.dest: a.help or "" for a in action._choices_actions}
            for name, sub in action.choices.items():
                yield helps.get(name, ""), sub
                yield from _subcommands(sub)


def cli_page() -> str:
    """The Markdown page of the ``hearth`` command line."""
    from hearth.cli import build_parser

    old = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = str(HELP_WIDTH + 2)  # argparse wraps at COLUMNS - 2
    try:
        parser = build_parser()
        lines = [
            "# Command line",
            "",
            "`hearth` (the console script) and `python -m hearth` are the same program. "
            "Every subcommand returns an exit code; a Hearth error is printed as one line "
            "and gives exit code 2. This page is generated from the program's own "
            "`--help`.",
            "",
            "```text",
            "$ hearth --help",
            parser.format_help().rstrip(),
            "```",
            "",
        ]
        for help_line, sub in _subcommands(parser):
            lines += [f"## {sub.prog}", ""]
            if help_line:
                lines += [help_line[0].upper() + help_line[1:] + ".", ""]
            lines += ["```text", f"$ {sub.prog} --help", sub.format_help().rstrip(), "```", ""]
    finally:
        if old is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = old
    return "\n".join(lines)


# -- README sections ------------------------------------------------------------------


def readme_sections(text: str) -> dict[str, tuple[int, str]]:
    """``{heading: (level, body)}`` of a Markdown text (headings inside code fences are not
    headings); a body is the section's own text, up to the next heading of any level
    (a page includes the subsections it wants one by one)."""
    heads: list[tuple[int, int, str]] = []  # (line index, level, title)
    lines = text.splitlines()
    fence = None
    for i, line in enumerate(lines):
        stripped = line.lstrip()
        if stripped.startswith(("```", "~~~")):
            mark = stripped[:3]
            fence = mark if fence is None else (None if mark == fence else fence)
            continue
        m = _HEADING.match(line) if fence is None else None
        if m:
            heads.append((i, len(m.group(1)), m.group(2)))
    out = {}
    for k, (i, level, title) in enumerate(heads):
        end = heads[k + 1][0] if k + 1 < len(heads) else len(lines)
        out[title] = (level, "\n".join(lines[i + 1 : end]).strip("\n"))
    return out


def _relink(body: str, page_path: str) -> str:
    """README links to ``docs/...`` rewritten relative to a page of the site."""
    base = posixpath.dirname(page_path) or "."

    def fix(m: re.Match[str]) -> str:
        target = m.group(2)
        if target.startswith("docs/"):
            target = posixpath.relpath(target[len("docs/") :], base)
        return m.group(1) + target

    return _LINK.sub(fix, body)


def include_readme(markdown: str, page_path: str) -> str:
    """Replaces every ``<!-- readme: TITLE -->`` line with that README section's body."""
    if not _README_DIRECTIVE.search(markdown):
        return markdown
    sections = readme_sections(README.read_text(encoding="utf-8"))

    def body(m: re.Match[str]) -> str:
        title = m.group("title").strip()
        if title not in sections:
            raise PluginError(
                f"{page_path}: README.md has no section {title!r} "
                f"(its sections: {', '.join(sections)})"
            )
        return _relink(sections[title][1], page_path)

    return _README_DIRECTIVE.sub(body, markdown)


# -- the hooks ------------------------------------------------------------------------


def on_config(config: Any) -> Any:
    """Expands the "Environments" navigation entry into the index and one page per id."""
    pages: list[Any] = [ENV_INDEX]
    pages += [{env_id: env_page_path(env_id)} for env_id in env_ids()]
    nav = config.nav or []
    for k, item in enumerate(nav):
        if isinstance(item, dict) and item.get(ENV_NAV_TITLE) == ENV_INDEX:
            nav[k] = {ENV_NAV_TITLE: pages + _extra_env_pages()}
            break
    else:
        raise PluginError(f"mkdocs.yml: the nav needs the entry '{ENV_NAV_TITLE}: {ENV_INDEX}'")
    return config


def _extra_env_pages() -> list[Any]:
    """Hand-written pages of the envs folder beside the generated ones (e.g. TATC)."""
    docs = ROOT / "docs"
    generated = {env_page_path(i) for i in env_ids()}
    extra = []
    for path in sorted((docs / "envs").glob("*.md")):
        rel = path.relative_to(docs).as_posix()
        if rel != ENV_INDEX and rel not in generated:
            extra.append(rel)
    return extra


def on_files(files: Files, config: Any) -> Files:
    """Adds the generated environment pages and the command-line page."""
    for env_id in env_ids():
        path = env_page_path(env_id)
        if files.get_file_from_path(path) is not None:
            raise PluginError(f"docs/{path} exists: that page is generated from {env_id}")
        files.append(File.generated(config, path, content=env_page(env_id)))
    files.append(File.generated(config, CLI_PAGE, content=cli_page()))
    return files


def on_page_markdown(markdown: str, page: Any, config: Any, files: Files) -> str:
    """Fills the ``readme:`` and ``hearth:env-table`` directives of a page."""
    path = page.file.src_uri
    markdown = include_readme(markdown, path)
    if _ENV_TABLE_DIRECTIVE in markdown:
        markdown = markdown.replace(_ENV_TABLE_DIRECTIVE, env_table(path))
    return markdown


def on_page_content(html: str, page: Any, config: Any, files: Files) -> str:
    """Drops the Sphinx role prefixes (``:class:``) that docstrings put before code."""
    return re.sub(r":(?:class|func|meth|mod|data|attr|exc|obj):(?=<code)", "", html)


def on_serve(server: Any, config: Any, builder: Any) -> Any:
    """``mkdocs serve`` also rebuilds when the README or the package changes."""
    server.watch(str(README))
    server.watch(str(ROOT / "python" / "hearth"))
    return server
