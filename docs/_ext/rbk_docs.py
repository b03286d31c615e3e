"""The site's reference, rendered from the code when Sphinx builds it (nothing written twice).

- The API pages (``reference/api/*.md``): one a package, an ``autosummary`` of its ``__all__``
  (``rbk_sym`` and each subpackage that declares one), written when the build starts;
- the command line (``reference/cli/*.md``): one page a subcommand, from ``build_parser()``
  by sphinx-argparse, written when the build starts;
- a line ``<!-- rbk:NAME -->`` in a page is replaced, as the page is read, by :data:`RENDER`'s
  ``NAME``: the vessel and scenario files from the schema, the catalogue, MSS's names and the
  C headers that ``rbk-sym generate`` and ``rbk-sym mpc-c`` write.

The written pages are ignored by git (``docs/.gitignore``); each is rewritten only when its
text changes, so a rebuild reads nothing again.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import os
import re
import subprocess
import sys
import tempfile
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any

DOCS = Path(__file__).resolve().parent.parent
#: The packages whose ``__all__`` the API reference renders, ``rbk_sym`` first.
API_PACKAGES = ("rbk_sym", "rbk_sym.backend", "rbk_sym.functions", "rbk_sym.verify",
                "rbk_sym.cli")  # fmt: skip
MARKER = re.compile(r"^<!-- rbk:([\w-]+) -->$", re.M)


def _write(path: Path, text: str) -> None:
    """``text`` to ``path``, unless it already holds it.

    Written whole: a build beside this one reads the old text or the new.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.exists() and path.read_text() == text:
        return
    tmp = path.with_name(f".{path.name}.{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, path)


def _escape(markdown: str) -> str:
    """``<`` outside code spans escaped: ``rbk_<name>`` is text, not an HTML tag."""
    parts = re.split(r"(`[^`]*`)", markdown)
    return "".join(p if p.startswith("`") else p.replace("<", r"\<") for p in parts)


def api_pages() -> dict[str, str]:
    """Each API page's name and text: an autosummary of the package's ``__all__``."""
    pages = {}
    for name in API_PACKAGES:
        module = importlib.import_module(name)
        summary = (inspect.getdoc(module) or "").split("\n\n")[0]
        names = "\n".join(f"   {n}" for n in sorted(module.__all__, key=str.lower))
        pages[name] = (
            f"# `{name}`\n\n{summary}\n\n```{{eval-rst}}\n.. currentmodule:: {name}\n\n"
            f".. autosummary::\n   :toctree: generated\n\n{names}\n```\n"
        )
    return pages


def subcommands() -> dict[str, str]:
    """Each subcommand of ``rbk-sym`` and its one-line help, in ``--help``'s order."""
    from rbk_sym.cli import build_parser

    action = next(a for a in build_parser()._actions if a.choices and a.dest == "command")
    helps = {c.dest: c.help for c in action._choices_actions}
    return {name: helps.get(name, "") for name in action.choices}


def cli_pages() -> dict[str, str]:
    """Each subcommand's page: sphinx-argparse on its parser.

    The page shows the description, and every option with its choices and default.
    """
    return {
        name: (
            f"# `rbk-sym {name}`\n\n{help_[:1].upper()}{help_[1:]}.\n\n```{{eval-rst}}\n"
            f".. argparse::\n   :module: rbk_sym.cli\n   :func: build_parser\n"
            f"   :prog: rbk-sym\n   :path: {name}\n```\n"
        )
        for name, help_ in subcommands().items()
    }


def _index(title: str, intro: str, entries: list[str]) -> str:
    """A page that lists ``entries`` in its toctree."""
    toc = "\n".join(entries)
    return f"# {title}\n\n{intro}\n\n```{{toctree}}\n:maxdepth: 1\n\n{toc}\n```\n"


def write_pages(_app: Any = None, _config: Any = None) -> None:
    """The API and command-line pages, under ``reference/api`` and ``reference/cli``."""
    api = DOCS / "reference" / "api"
    for name, text in api_pages().items():
        _write(api / f"{name}.md", text)
    intro = ("Every public name, from each package's `__all__` (`rbk_sym` imports its own "
             "lazily: `from rbk_sym import M_RB` loads the rigid body only).")  # fmt: skip
    _write(api / "index.md", _index("API", intro, list(API_PACKAGES)))
    cli = DOCS / "reference" / "cli"
    pages = cli_pages()
    for name, text in pages.items():
        _write(cli / f"{name}.md", text)
    _write(cli / "index.md", _index(
        "Command line", "`rbk-sym SUBCOMMAND [options]`; each page is the subcommand's parser, "
        "every option with its default. Exit status: 0 success, 1 a check failed or the run "
        "failed numerically, 2 bad input (one line on stderr naming the option or field), "
        "128 + the signal when interrupted.", list(pages)))  # fmt: skip


def vessel_file() -> str:
    """Every key of the vessel file, from :mod:`rbk_sym.io.schema`."""
    from rbk_sym.io.schema import markdown

    return markdown()


def scenario_file() -> str:
    """Every key of the scenario file, from :mod:`rbk_sym.io.schema`."""
    from rbk_sym.io.schema import SCENARIO, markdown

    return markdown(SCENARIO)


def catalogue() -> str:
    """The catalogue's table, from :mod:`rbk_sym.functions`."""
    from rbk_sym.functions import markdown_table

    return markdown_table()


#: ``MSS ``name``` (or ``MSS's ``name```) in a docstring's first line: the MSS function
_MSS_NAME = re.compile(r"MSS(?:'s)? ``(?:\[[^\]]*\] = |[\w.]+ = )?(\w+)")


def _mss_modules() -> list[Any]:
    """The modules named ``mss``: their ``__all__`` is MSS's functions under MSS's names."""
    import pkgutil

    import rbk_sym

    found = []
    for info in pkgutil.iter_modules(rbk_sym.__path__):
        if info.ispkg and importlib.util.find_spec(f"rbk_sym.{info.name}.mss"):
            found.append(importlib.import_module(f"rbk_sym.{info.name}.mss"))
    return found


def mss_names() -> str:
    """MSS's functions here: under MSS's names, then MSS's results under the chapter's names.

    Read from the code: the ``mss`` modules' ``__all__`` and the docstrings' first lines.
    """
    import rbk_sym

    own, other = set(), set()
    homes = _mss_modules()
    for name in rbk_sym.__all__:
        obj = getattr(rbk_sym, name)
        if not callable(obj):
            continue
        home = next((m.__name__ for m in homes if name in m.__all__), None)
        first = (inspect.getdoc(obj) or "").split("\n")[0]
        said = set(_MSS_NAME.findall(first))
        if home or name in said or f"= {name}(" in first:
            own.add((name, home or obj.__module__))
        other |= {(m, name) for m in said - {name}}
    lines = ["| MSS | rbk-sym | module |", "|---|---|---|"]
    lines += [
        f"| `{n}` | `rbk_sym.{n}` | `{mod}` |" for n, mod in sorted(own, key=lambda r: r[0].lower())
    ]
    lines += ["", "MSS's results under the chapter's names:", "",
              "| MSS | rbk-sym |", "|---|---|"]  # fmt: skip
    lines += [f"| `{m}` | `rbk_sym.{n}` |" for m, n in sorted(other, key=lambda r: r[0].lower())]
    return "\n".join(lines)


#: The commands whose headers the C reference shows: (title, arguments of ``rbk-sym``, the
#: headers shown by their names' endings, none: all)
C_HEADERS = (
    ("The C library of a vessel (`rbk-sym generate`, the default vessel)", ["generate"], ()),
    ("The C controller (`rbk-sym mpc-c`, the 6-DOF benchmark)", ["mpc-c"], ()),
    ("The estimator (`rbk-sym mpc-c --vessel otter --scenario gnss_dropout`)",
     ["mpc-c", "--vessel", "otter", "--scenario", "gnss_dropout"], ("_est",)),
    ("The thrust allocation and the sea (`rbk-sym mpc-c --vessel osv --scenario dp_osv`)",
     ["mpc-c", "--vessel", "osv", "--scenario", "dp_osv"], ("_alloc", "_sea")),
)  # fmt: skip


@cache
def c_api() -> str:
    """Each generated header, as the commands of :data:`C_HEADERS` write it."""
    out = []
    with tempfile.TemporaryDirectory(prefix="rbk-docs-") as work:
        for k, (title, args, names) in enumerate(C_HEADERS):
            where = Path(work) / str(k)
            cmd = [sys.executable, "-m", "rbk_sym", *args, "--out", str(where)]
            subprocess.run(cmd, check=True, capture_output=True, text=True)
            out.append(f"## {title}\n")
            for header in sorted(where.rglob("*.h")):
                if names and not header.stem.endswith(names):
                    continue
                rel = header.relative_to(where)
                out.append(f"### `{rel}`\n\n```c\n{header.read_text().rstrip()}\n```\n")
    return "\n".join(out)


#: What a ``<!-- rbk:NAME -->`` line becomes
RENDER: dict[str, Callable[[], str]] = {
    "vessel-file": vessel_file,
    "scenario-file": scenario_file,
    "catalogue": catalogue,
    "mss-names": mss_names,
    "c-api": c_api,
}


def render(text: str) -> str:
    """``text`` with each ``<!-- rbk:NAME -->`` line replaced by what it renders."""

    def one(m: re.Match[str]) -> str:
        if m[1] not in RENDER:
            raise ValueError(f"docs: <!-- rbk:{m[1]} --> renders nothing (known: {sorted(RENDER)})")
        body = RENDER[m[1]]()
        return body if m[1] == "c-api" else _escape(body)

    return MARKER.sub(one, text)


def _data_doc(_app: Any, what: str, name: str, obj: Any, _options: Any, lines: list[str]) -> None:
    """A re-exported constant's ``#:`` comment, from the module that defines it.

    Autodoc would show the builtin's docstring (a tuple's) for a constant it cannot analyse.
    """
    builtin = (inspect.getdoc(type(obj)) or "").splitlines()
    if what not in ("data", "attribute") or [ln for ln in lines if ln] != [
        ln for ln in builtin if ln
    ]:
        return
    from sphinx.pycode import ModuleAnalyzer

    short = name.rsplit(".", 1)[-1]
    for module in sorted(m for m in sys.modules if m.startswith("rbk_sym")):
        if getattr(sys.modules[module], short, None) is not obj:
            continue
        try:
            doc = ModuleAnalyzer.for_module(module).find_attr_docs().get(("", short))
        except Exception:
            continue
        if doc:
            value = repr(obj)
            shown = [f"``{value}``", ""] if len(value) <= 200 else []
            lines[:] = [*doc, "", *shown, f"Defined in :mod:`{module}`."]
            return


def _source_read(app: Any, _docname: str, source: list[str]) -> None:
    """The page's markers rendered.

    The doctest builder writes no page: it skips the C headers, whose commands take seconds.
    """
    text = source[0]
    if app.builder.name == "doctest":
        text = text.replace("<!-- rbk:c-api -->", "(the C headers: rendered in the HTML build)")
    source[0] = render(text)


def setup(app: Any) -> dict[str, Any]:
    """Sphinx's entry: the pages first (before autosummary reads them), then the markers."""
    app.connect("config-inited", write_pages)
    app.connect("source-read", _source_read)
    app.connect("autodoc-process-docstring", _data_doc, priority=100)  # before numpydoc
    return {"parallel_read_safe": True, "parallel_write_safe": True}
