"""Cross-section checks of a vessel file: its parts must still belong together.

- :func:`balance`: ``[restoring]`` against the rigid body's mass (a payload raised in a copy
  leaves the weight or the displacement as it was);
- :func:`environment_fit`: a sea's hydro data and a wind's particulars against the vessel's
  size (another ship's RAOs are another ship's loads).

Each gives warnings (the CLI prints them, one line each) and raises ``ValueError`` where the
mismatch is beyond its documented factor.
"""

from __future__ import annotations

import warnings
from typing import Any

from rbk_sym.errors import InputWarning
from rbk_sym.marine.restoring import GRAVITY
from rbk_sym.marine.sea import Sea, Wind
from rbk_sym.names import Dofs
from rbk_sym.rigid.body import RigidBody

__all__ = ["BALANCE_TOLERANCE", "FIT_REFUSE", "FIT_WARN", "LOA_REFUSE", "LOA_WARN", "balance",
           "environment_fit", "free_dofs", "warn_environment_fit"]  # fmt: skip

#: Weight and buoyancy (or displacement and mass) that differ by more than this are warned of:
#: MSS takes g from the latitude (9.78 to 9.83 m/s^2), a half-percent spread
BALANCE_TOLERANCE = 0.01


def balance(data: dict[str, Any], body: RigidBody) -> list[str]:
    """Where ``[restoring]`` no longer matches the rigid body's mass (a payload raised in a copy).

    Submerged: ``weight`` against ``m g``; surface: ``rho * displaced_volume`` (its displacement)
    against ``m``. Each as a sentence naming the field.
    """
    r = data.get("restoring", {})
    m = float(body.m)
    out = []
    if r.get("kind") == "submerged":
        g, W = GRAVITY, float(r["weight"])
        if abs(W - m * g) > BALANCE_TOLERANCE * m * g:
            out.append(
                f"restoring.weight: {W:.6g} N, where the rigid body's m g is {m * g:.6g} N "
                f"(m = {m:.6g} kg): W = m g unless the body is not all of the weight"
            )
    elif r.get("kind") == "surface":
        disp = float(r.get("rho", 1025.0)) * float(r["displaced_volume"])
        if abs(disp - m) > BALANCE_TOLERANCE * m:
            out.append(
                f"restoring.displaced_volume: rho nabla is {disp:.6g} kg, where the rigid body's "
                f"mass is {m:.6g} kg: a floating vessel displaces its own mass, so weight and "
                "buoyancy now differ (set displaced_volume = m / rho)"
            )
    return out


#: A vessel and the hydro data of its sea differ in mass by at most this factor (else refused;
#: by more than :data:`FIT_WARN`, warned of): another ship's RAOs are another ship's loads
FIT_REFUSE, FIT_WARN = 10.0, 1.5
#: A wind's ``Loa`` over the vessel's length scale ``(m / 1025)^(1/3)``: ships lie within
#: about 3 to 12; outside :data:`LOA_REFUSE` refused, outside :data:`LOA_WARN` warned of
LOA_REFUSE, LOA_WARN = (1.0, 40.0), (2.0, 20.0)


def environment_fit(mass: float, sea: Sea | None, wind: Wind | None, where: str = "") -> list[str]:
    """Warnings for a sea or wind whose own particulars do not fit a vessel of ``mass`` kg.

    The hydro data's displacement (``main.m``, or ``rho * nabla``) against ``mass``, and the
    wind's ``Loa`` against the vessel's length scale; ``ValueError`` beyond the refusal
    factors (:data:`FIT_REFUSE`, :data:`LOA_REFUSE`), a warning beyond the others.
    """
    out = []
    if sea is not None:
        main = sea.hydro.main
        rho, nabla, m = (main.get(k) for k in ("rho", "nabla", "m"))
        num = lambda x: float(x) if isinstance(x, int | float) else None  # noqa: E731
        m_h = num(m) or (num(rho) or 1025.0) * (num(nabla) or 0.0)
        if m_h > 0:
            r = max(m_h / mass, mass / m_h)
            say = (
                f"{where}waves.hydro: {sea.hydro.name}'s data are of a {m_h:.3g} kg vessel "
                f"(Lpp {main.get('Lpp', '?')} m), this one is {mass:.3g} kg, {r:.3g} times"
            )
            if r > FIT_REFUSE:
                raise ValueError(f"{say}: its loads are another ship's; give this vessel's own "
                                 "hydro data (rbk-sym import-hydro)")  # fmt: skip
            if r > FIT_WARN:
                out.append(f"{say}: the loads scale with the hull, so they are off by about that")
    if wind is not None:
        scale = (mass / 1025.0) ** (1 / 3)
        q = wind.Loa / scale
        say = (
            f"{where}wind.Loa: {wind.Loa:g} m against this vessel's length scale "
            f"(m / 1025)^(1/3) = {scale:.3g} m, {q:.3g} times (ships: about 3 to 12)"
        )
        if not LOA_REFUSE[0] <= q <= LOA_REFUSE[1]:
            raise ValueError(f"{say}: its areas are another ship's; give this vessel's own")
        if not LOA_WARN[0] <= q <= LOA_WARN[1]:
            out.append(f"{say}: check the areas and lengths of [wind]")
    return out


def warn_environment_fit(
    mass: float, sea: Sea | None, wind: Wind | None, where: str = "", label: str = ""
) -> None:
    """:func:`environment_fit`'s warnings as :class:`InputWarning` (``label: `` first, if any).

    ``ValueError`` beyond its refusal factors, as :func:`environment_fit`.
    """
    for w in environment_fit(mass, sea, wind, where):
        warnings.warn(InputWarning(f"{label}: {w}" if label else w), stacklevel=3)


def free_dofs(vessel: Any, dofs: Dofs) -> str | None:
    """A warning when a marine craft without ``[restoring]`` runs with heave, roll or pitch.

    MSS's supply model is 3-DOF: in 4 or 6 DOF nothing holds those DOFs (no hydrostatics), so
    they drift on the least force and an estimator cannot see them. None for a bare rigid body
    (the chapter's example is 6-DOF by design) and for a 3-DOF run.
    """
    craft = vessel.craft
    if dofs == "3dof" or craft is None or craft.restoring is not None:
        return None
    return (
        f"vessel {vessel.name}: has no [restoring], so in {dofs} its heave, roll and pitch "
        "have no hydrostatics; give --dofs 3dof (MSS's supply model is such a 3-DOF model), or "
        "add [restoring]"
    )
