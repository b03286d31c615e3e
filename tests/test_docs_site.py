"""The documentation site builds with warnings as errors, its doctests pass, and its reference
is the code's: every public name in the inventory, every subcommand's every option on its page,
the vessel and scenario files' every key as the schema declares it.

The site is built once for the module by the command the README gives (``sphinx-build -W -b
html docs scratch/site``, its output redirected to a temporary directory).
"""

from __future__ import annotations

import hashlib
import importlib
import os
import re
import subprocess
import sys
import tempfile
import zlib
from html.parser import HTMLParser
from pathlib import Path

import pytest
from filelock import FileLock
from support import ROOT

for _package in ("sphinx", "myst_parser", "numpydoc", "furo", "sphinxarg"):
    if os.environ.get("CI") == "true":  # CI installs the docs extra: never skipped there
        importlib.import_module(_package)
    pytest.importorskip(_package, reason="the docs extra: pip install -e '.[docs]'")

sys.path.insert(0, str(ROOT / "docs" / "_ext"))
import rbk_docs  # noqa: E402

pytestmark = pytest.mark.slow


def _readme_command(program: str) -> list[str]:
    """The README's ``$ program ...`` line of its console blocks, as argv."""
    readme = (ROOT / "README.md").read_text()
    for block in re.findall(r"```console\n(.*?)```", readme, re.S):
        for line in block.splitlines():
            if line.startswith(f"$ {program} "):
                return line[2:].split()
    raise AssertionError(f"README.md: no '$ {program}' line in a console block")


def _build(builder: str, out: Path) -> subprocess.CompletedProcess[str]:
    """The README's ``sphinx-build`` with ``builder``, into ``out``, from the checkout.

    One build at a time: each writes the reference's pages and autosummary's stubs into
    ``docs/``, and two test workers may build at once.
    """
    argv = _readme_command("sphinx-build")
    assert argv[-2:] == ["docs", "scratch/site"] and "-W" in argv, argv
    argv = [a if a != "html" else builder for a in argv[:-1]] + [str(out)]
    cmd = [sys.executable, "-m", "sphinx", *argv[1:]]
    key = hashlib.sha256(str(ROOT).encode()).hexdigest()[:12]
    with FileLock(Path(tempfile.gettempdir()) / f"rbk-sym-docs-{key}.lock"):
        return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=False)


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("site")
    r = _build("html", out)
    assert r.returncode == 0, f"sphinx-build -W failed:\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}"
    return out


def _inventory(site: Path) -> dict[str, str]:
    """objects.inv: each object's name and its domain:role."""
    head, _, body = (site / "objects.inv").read_bytes().partition(b"compressed using zlib.\n")
    assert head.startswith(b"# Sphinx inventory version 2")
    out = {}
    for line in zlib.decompress(body).decode().splitlines():
        name, role = re.match(r"(.+?)\s+(\S+:\S+)\s+-?\d+\s", line).groups()  # type: ignore[union-attr]
        out[name] = role
    return out


class _Text(HTMLParser):
    """A page's text, and the cells of each table row."""

    def __init__(self) -> None:
        super().__init__()
        self.parts: list[str] = []
        self.rows: list[list[str]] = []
        self._cell: list[str] | None = None

    def handle_starttag(self, tag: str, attrs: object) -> None:
        if tag == "tr":
            self.rows.append([])
        elif tag in ("td", "th"):
            self._cell = []

    def handle_endtag(self, tag: str) -> None:
        if tag in ("td", "th") and self._cell is not None:
            self.rows[-1].append(" ".join("".join(self._cell).split()))
            self._cell = None

    def handle_data(self, data: str) -> None:
        self.parts.append(data)
        if self._cell is not None:
            self._cell.append(data)


def _page(site: Path, name: str) -> _Text:
    parser = _Text()
    parser.feed((site / name).read_text())
    return parser


def test_the_site_builds_with_warnings_as_errors(site: Path) -> None:
    assert (site / "index.html").exists() and (site / "objects.inv").exists()


def test_the_doctests_pass(tmp_path: Path) -> None:
    r = _build("doctest", tmp_path)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert re.search(r"\b([1-9]\d*) tests\b", (tmp_path / "output.txt").read_text())


def test_every_public_name_is_in_the_inventory(site: Path) -> None:
    inventory = _inventory(site)
    for package in rbk_docs.API_PACKAGES:
        module = importlib.import_module(package)
        missing = [n for n in module.__all__ if f"{package}.{n}" not in inventory]
        assert not missing, f"{package}: no page for {missing}"
        assert inventory[f"{package}.{module.__all__[0]}"].startswith("py:")


def test_every_subcommand_has_its_page_with_every_option(site: Path) -> None:
    from rbk_sym.cli import build_parser

    action = next(a for a in build_parser()._actions if a.dest == "command")
    assert set(rbk_docs.subcommands()) == set(action.choices)
    for name, parser in action.choices.items():
        page = site / "reference" / "cli" / f"{name}.html"
        assert page.exists(), f"rbk-sym {name}: no reference page"
        text = "".join(_page(site, f"reference/cli/{name}.html").parts)
        words = " ".join(text.split())
        for opt in parser._actions:
            if opt.dest == "help":  # -h, --help: not listed
                continue
            for flag in opt.option_strings:
                assert flag in text, f"rbk-sym {name}: {flag} is not on its page"
            if opt.help:
                assert " ".join(opt.help.split()[:6]) in words, f"rbk-sym {name} {opt.dest}: help"
            if opt.default not in (None, False) and opt.option_strings:
                assert f"Default: {opt.default!r}" in text, f"rbk-sym {name} {opt.dest}: default"


def _schema_rows(markdown: str) -> list[list[str]]:
    """The table rows of the schema's Markdown, each cell as the page shows its text."""
    rows = []
    for line in markdown.splitlines():
        if line.startswith("| ") and not line.startswith("|---"):
            cells = re.split(r"(?<!\\)\|", line.strip()[1:-1])
            rows.append([" ".join(c.replace("`", "").replace("\\", "").split()) for c in cells])
    return rows


@pytest.mark.parametrize(("page", "name"), [("vessel-file", "vessel-file"),
                                            ("scenario-file", "scenario-file"),
                                            ("catalogue", "catalogue")])  # fmt: skip
def test_the_file_references_and_the_catalogue_are_the_code(site: Path, page: str,
                                                             name: str) -> None:  # fmt: skip
    """Every row of the schema's (the catalogue's) table is a row of the built page, in order."""
    source = (ROOT / "docs" / "reference" / f"{page}.md").read_text()
    assert f"<!-- rbk:{name} -->" in source
    want = _schema_rows(rbk_docs.RENDER[name]())
    got = [r for r in _page(site, f"reference/{page}.html").rows if r]
    assert got == want


def test_the_mss_names_are_the_exported_ones(site: Path) -> None:
    import rbk_sym

    rows = _page(site, "reference/mss-names.html").rows
    names = {r[1] for r in rows if len(r) == 3 and r[1].startswith("rbk_sym.")}
    for n in ("Smtrx", "Hmtrx", "m2c", "rbody", "LOSchi", "EKF_5states", "waveForceRAO"):
        assert f"rbk_sym.{n}" in names
    assert all(n.split(".", 1)[1] in rbk_sym.__all__ for n in names)


def test_the_c_reference_shows_every_generated_header(site: Path) -> None:
    text = "".join(_page(site, "reference/c-api.html").parts)
    for header in ("rbk.h", "rbk_example.h", "rbk_mpc.h", "rbk_mpc_model.h", "rbk_mpc_est.h",
                   "rbk_mpc_alloc.h", "rbk_mpc_sea.h"):  # fmt: skip
        assert header in text
    assert "column-major" in text


def test_an_unknown_marker_is_refused() -> None:
    with pytest.raises(ValueError, match="rbk:nonsense"):
        rbk_docs.render("<!-- rbk:nonsense -->\n")


def test_the_readme_is_short_and_links_into_the_site() -> None:
    readme = (ROOT / "README.md").read_text()
    assert len(readme.splitlines()) <= 250
    written = [f"docs/{w}" for w in ("reference/api", "reference/cli")]  # by the build
    for link in re.findall(r"\]\((docs/[^)#]+)", readme):
        assert (ROOT / link).exists() and not link.startswith(tuple(written)), link


def test_the_readmes_tutorials_are_the_sites_in_its_order() -> None:
    """The README's table of tutorials lists the pages of the site's toctree, in its order."""
    readme = (ROOT / "README.md").read_text()
    table = re.search(r"^\| tutorials \| \|\n(.*?)\n\n", readme, re.S | re.M)
    assert table, "README.md: no '| tutorials | |' table"
    linked = re.findall(r"^\| \[[^\]]+\]\(docs/tutorials/([\w-]+)\.md\)", table.group(1), re.M)
    index = (ROOT / "docs" / "tutorials" / "index.md").read_text()
    toc = re.search(r"```\{toctree\}\n(.*?)```", index, re.S)
    assert toc
    entries = [ln for ln in toc.group(1).splitlines() if ln and not ln.startswith(":")]
    assert linked == entries
