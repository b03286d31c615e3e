"""File templates shipped with a package, filled with ``string.Template`` (``$name``).

``$`` is free in C, so templates read as the files they produce; CMake's own ``${VAR}`` is
written ``$${VAR}``. A placeholder without a value is an error, never left in the output.
"""

from __future__ import annotations

from importlib import resources
from string import Template

__all__ = ["render"]


def render(package: str, name: str, **values: object) -> str:
    """The template ``templates/<name>`` of ``package`` with ``values`` substituted."""
    text = resources.files(package).joinpath("templates", name).read_text("utf-8")
    return Template(text).substitute({k: str(v) for k, v in values.items()})
