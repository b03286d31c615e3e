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
