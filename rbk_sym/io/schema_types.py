"""The vessel-file schema's building blocks: a key (type, unit, default, range) and a section."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["REQUIRED", "Key", "Section"]

REQUIRED = "required"


@dataclass(frozen=True)
class Key:
    """One key of a table: TOML type, unit, default (or ``"required"``), one line of doc.

    ``variants``: the variants of its section that take it (empty: all).
    """

    name: str
    type: str
    unit: str
    default: str
    doc: str
    variants: tuple[str, ...] = ()
    #: Every number the value holds lies in this interval ("(0, 1e10]"); "" for non-numbers.
    range: str = ""

    def bounds(self) -> tuple[float, float, bool, bool]:
        """``(lo, hi, lo_open, hi_open)`` of :attr:`range`."""
        r = self.range.strip()
        lo, hi = (float(x) for x in r[1:-1].split(","))
        return lo, hi, r[0] == "(", r[-1] == ")"

    def holds(self, x: float) -> bool:
        """Whether the number ``x`` lies in :attr:`range` (NaN never does)."""
        lo, hi, lo_open, hi_open = self.bounds()
        return (lo < x if lo_open else lo <= x) and (x < hi if hi_open else x <= hi)


@dataclass(frozen=True)
class Section:
    """A table of the vessel file: its keys, and the key that picks a variant (if any)."""

    name: str
    doc: str
    keys: tuple[Key, ...]
    variant_key: str = ""

    def key(self, name: str) -> Key:
        """The key called ``name``."""
        for k in self.keys:
            if k.name == name:
                return k
        raise KeyError(f"{self.name}.{name}: not in the schema")

    def allowed(self, variant: str | None = None) -> set[str]:
        """The keys a table of this section (of ``variant``) may hold."""
        return {
            k.name for k in self.keys if variant is None or not k.variants or variant in k.variants
        }

    def required(self, variant: str | None = None) -> tuple[str, ...]:
        """The keys it must hold."""
        return tuple(
            k.name for k in self.keys if k.default == REQUIRED and k.name in self.allowed(variant)
        )
