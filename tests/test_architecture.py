"""The layout stays small: module, class and function sizes (docs/architecture.md).

The import layers are checked by import-linter (``lint-imports``, run by CI) from the
contract in ``pyproject.toml``.
"""

from __future__ import annotations

import ast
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
    assert set(rbk_sym._LAZY) <= set(rbk_sym.__all__)
