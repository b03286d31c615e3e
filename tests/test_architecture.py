"""The layout stays small: module, class and function sizes (docs/architecture.md).

The import layers, and the absence of import cycles (function-level and type-checking imports
included), are checked by import-linter (``lint-imports``, run by CI) from the contracts in
``pyproject.toml``.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SOURCES = sorted((ROOT / "rbk_sym").rglob("*.py")) + sorted((ROOT / "codegen").rglob("*.py"))
MAX_MODULE, MAX_CLASS, MAX_FUNCTION = 400, 200, 80
#: Stated exceptions, ``"path:name": reason``: none today.
EXCEPTIONS: dict[str, str] = {}


def _rel(p: Path) -> str:
    return str(p.relative_to(ROOT))


@pytest.mark.parametrize("path", SOURCES, ids=_rel)
def test_sizes(path: Path) -> None:
    src = path.read_text()
    n = len(src.splitlines())
    assert n <= MAX_MODULE or _rel(path) in EXCEPTIONS, f"{_rel(path)}: {n} lines"
    for node in ast.walk(ast.parse(src)):
        if not isinstance(node, (ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            continue
        size = (node.end_lineno or node.lineno) - node.lineno + 1
        limit = MAX_CLASS if isinstance(node, ast.ClassDef) else MAX_FUNCTION
        key = f"{_rel(path)}:{node.name}"
        assert size <= limit or key in EXCEPTIONS, f"{key}: {size} lines (limit {limit})"


def test_every_public_name_imports_from_the_root() -> None:
    import rbk_sym

    missing = [n for n in rbk_sym.__all__ if getattr(rbk_sym, n, None) is None]
    assert not missing
    assert set(rbk_sym._LAZY) == set(rbk_sym.__all__)


def test_importing_the_rigid_body_loads_only_the_rigid_body_and_its_base() -> None:
    """``import rbk_sym.rigid.body`` loads the rigid body and the backend: the root is lazy."""
    code = (
        "import sys, rbk_sym.rigid, rbk_sym.rigid.body; "
        "print(sorted(m for m in sys.modules if m.startswith('rbk_sym')))"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    loaded = ast.literal_eval(r.stdout)
    assert len(loaded) <= 20, loaded
    layers = ("rbk_sym.rigid", "rbk_sym.backend", "rbk_sym.names", "rbk_sym.validation")
    assert all(m == "rbk_sym" or m.startswith(layers) for m in loaded), loaded


def test_codegen_installs_under_the_package_name(tmp_path: Path) -> None:
    """``codegen/`` is ``rbk_sym.codegen``: outside the checkout, ``import codegen`` fails."""
    code = "import importlib.util as u; print(u.find_spec('codegen') is None, u.find_spec('rbk_sym.codegen') is not None)"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                       cwd=tmp_path)  # fmt: skip
    assert r.stdout.split() == ["True", "True"], r.stdout


def test_no_symbolic_link_is_tracked() -> None:
    """A Windows checkout turns a tracked link into a text file: none is tracked (mode 120000)."""
    r = subprocess.run(["git", "ls-files", "-s"], cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        pytest.skip("not a Git checkout")
    links = [line.split("\t")[1] for line in r.stdout.splitlines() if line.startswith("120000")]
    assert links == []


def test_the_installed_packages_are_the_package_folders() -> None:
    """``pyproject.toml`` lists every folder of ``rbk_sym/`` and ``codegen/`` once (package-dir)."""
    import tomllib

    setuptools = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    assert setuptools["package-dir"] == {"rbk_sym.codegen": "codegen"}
    folders = {"rbk_sym": ROOT / "rbk_sym", "rbk_sym.codegen": ROOT / "codegen"}
    found = set(folders)
    for name, top in folders.items():
        for d in top.rglob("*"):
            if d.is_dir() and d.name != "__pycache__" and not d.name.endswith(".egg-info"):
                found.add(".".join([name, *d.relative_to(top).parts]))
    assert sorted(setuptools["packages"]) == sorted(found)


#: Dataclasses whose instances are rows of a table written one a line (the schema's keys, the
#: catalogue's quantities): positional fields keep the tables readable.
TABLE_ROWS = {"Key", "Quantity"}
MOST_POSITIONAL_FIELDS = 6


def _dataclasses() -> dict[str, tuple[str, int, bool]]:
    """Each dataclass of the package: its module, field count and whether it is keyword-only."""
    found = {}
    for path in SOURCES:
        for node in ast.walk(ast.parse(path.read_text())):
            if not isinstance(node, ast.ClassDef):
                continue
            decorators = [
                ast.unparse(d) for d in node.decorator_list if "dataclass" in ast.unparse(d)
            ]
            if decorators:
                fields = [s for s in node.body if isinstance(s, ast.AnnAssign)
                          and "ClassVar" not in ast.unparse(s.annotation)]  # fmt: skip
                found[f"{_rel(path)}:{node.name}"] = (
                    node.name,
                    len(fields),
                    "kw_only=True" in decorators[0],
                )
    return found


def test_large_dataclasses_are_keyword_only() -> None:
    """A dataclass of more than a few fields is built by name (``kw_only``), as ``Ocp`` is."""
    positional = [k for k, (name, n, kw) in _dataclasses().items()
                  if n > MOST_POSITIONAL_FIELDS and not kw and name not in TABLE_ROWS]  # fmt: skip
    assert positional == []


def test_no_class_is_constructed_with_ten_positional_arguments() -> None:
    """No call of a class of the package passes 10 or more arguments by position."""
    classes = {name for name, _, _ in _dataclasses().values()}
    for path in SOURCES:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ClassDef):
                classes.add(node.name)
    calls = []
    for path in [
        *SOURCES,
        *sorted((ROOT / "tests").rglob("*.py")),
        *sorted((ROOT / "benchmarks").rglob("*.py")),
    ]:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Call) and len(node.args) >= 10:
                f = node.func
                name = (
                    f.id
                    if isinstance(f, ast.Name)
                    else f.attr
                    if isinstance(f, ast.Attribute)
                    else ""
                )
                if name in classes or name == "cls":
                    calls.append(f"{_rel(path)}:{node.lineno} {name}")
    assert calls == []


#: Names that always take one of a closed set (a ``Literal`` alias or an enum, never ``str``).
CLOSED_SETS = {
    "dofs", "attitude", "real", "qp", "solver", "rti_qp", "estimator", "integrator",
    "current_form", "kinematics", "unexcited", "mode", "gusts", "spectrum", "kind", "target",
}  # fmt: skip
#: ``"path:name"``: where one of those names is free text, and why.
OPEN_NAMES = {"rbk_sym/validation.py:kind": "what the allowed keys belong to, quoted in errors"}


def test_no_closed_set_is_annotated_str() -> None:
    """A parameter or field of a closed set is typed by its set, so mypy checks every value."""
    loose = []
    for path in SOURCES:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                a = node.args
                named = [(x.arg, x.annotation) for x in [*a.posonlyargs, *a.args, *a.kwonlyargs]]
            elif isinstance(node, ast.ClassDef):
                named = [(s.target.id, s.annotation) for s in node.body
                         if isinstance(s, ast.AnnAssign) and isinstance(s.target, ast.Name)]  # fmt: skip
            else:
                continue
            for name, ann in named:
                if (
                    name in CLOSED_SETS
                    and ann is not None
                    and ast.unparse(ann) in ("str", "str | None")
                ):
                    key = f"{_rel(path)}:{name}"
                    if key not in OPEN_NAMES:
                        loose.append(f"{key} (line {ann.lineno})")
    assert loose == []


def _mentions_kind(node: ast.AST) -> bool:
    return any((isinstance(n, ast.Attribute) and n.attr == "kind") or (isinstance(n, ast.Name) and n.id == "kind")
               for n in ast.walk(node))  # fmt: skip


def test_no_module_but_the_sensor_kinds_branches_on_a_kind_s_name() -> None:
    """A kind is compared with a sensor kind's name, or looks one up in a table keyed by them,
    only in rbk_sym/marine/sensor_kinds.py: elsewhere its attributes (``biased``, ``angular``,
    ``positions``, ...) decide."""
    from rbk_sym.marine.sensor_kinds import KINDS

    names, found = set(KINDS), []
    for path in SOURCES:
        if path.name == "sensor_kinds.py":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Compare) and _mentions_kind(node):
                table: ast.AST | None = node
            elif (
                isinstance(node, ast.Subscript)
                and isinstance(node.value, ast.Dict)
                and _mentions_kind(node.slice)
            ):
                table = node.value
            elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                  and isinstance(node.func.value, ast.Dict) and any(_mentions_kind(a) for a in node.args)):  # fmt: skip
                table = node.func.value
            else:
                continue
            found += [f"{_rel(path)}:{c.lineno} {c.value!r}" for c in ast.walk(table)
                      if isinstance(c, ast.Constant) and c.value in names]  # fmt: skip
    assert found == []
