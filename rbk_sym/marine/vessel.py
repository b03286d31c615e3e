"""A vessel: its name, rigid body, marine-craft model and actuators, and where it came from.

Read from a vessel file by :func:`rbk_sym.io.vessel.load_vessel`; written back by
:func:`rbk_sym.io.writer.vessel_file`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from rbk_sym.marine.actuators import Actuators
from rbk_sym.marine.craft import MarineCraft
from rbk_sym.marine.sea import Sea, Wind
from rbk_sym.marine.sensors import Sensor
from rbk_sym.rigid.body import RigidBody
from rbk_sym.rigid.composite import Component

if TYPE_CHECKING:
    from rbk_sym.marine.dnv_balance import Level1

__all__ = ["Vessel"]


@dataclass(kw_only=True, frozen=True, eq=False)
class Vessel:
    """A named vessel: its rigid body and where it was read from."""

    name: str
    body: RigidBody
    source: str
    description: str = ""
    craft: MarineCraft | None = None
    #: ``rigid_body.enforce_triangle_inequality`` of the file.
    triangle: bool = True
    #: The name it was loaded by when it is a shipped vessel, else "".
    shipped: str = ""
    #: The ``[[actuators]]`` of the file (None without that section).
    actuators: Actuators | None = None
    #: The ``[[rigid_body.components]]`` the body was combined from (None: given directly).
    components: tuple[Component, ...] | None = None
    #: The file's tables as read and validated (what :func:`rbk_sym.io.writer.vessel_file`
    #: writes back); None for a vessel not read from a file.
    data: dict[str, Any] | None = field(default=None, repr=False)
    #: The ``[waves]`` and ``[wind]`` of the file (None without them): what the simulation sees.
    sea: Sea | None = field(default=None, repr=False)
    wind: Wind | None = field(default=None, repr=False)
    #: The ``[[sensors]]`` of the file: what ``simulate`` logs and an estimator reads.
    sensors: tuple[Sensor, ...] = ()
    #: The ``[dp_level1]`` of the file: DNV-ST-0111 level 1's view of it (None without)
    dp_level1: Level1 | None = field(default=None, repr=False)

    @property
    def model(self) -> MarineCraft:
        """The marine-craft model (the bare rigid body when the file has no other section)."""
        return self.craft if self.craft is not None else MarineCraft(body=self.body)
