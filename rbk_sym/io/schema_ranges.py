"""The ranges of the vessel file's and the scenario file's numbers, by section and key.

A key's range is ``[lo, hi]`` (``(`` or ``)`` open); :mod:`rbk_sym.io.schema` attaches them
to its keys and :mod:`rbk_sym.io.ranges` checks every number of a file against them.
"""

from __future__ import annotations

from rbk_sym.marine.coefficients import NAMES as COEFFICIENT_NAMES

__all__ = ["SCENARIO_RANGES", "VESSEL_RANGES"]

#: Where a vessel's numbers may lie, by section and key: physical bounds far beyond any craft
#: (the largest ship is ~7e8 kg, ~500 m), near enough to keep the model within double precision.
_LENGTH, _AREA, _RHO, _DEG = "[1e-4, 1e4]", "[1e-8, 1e8]", "[1, 2e4]", "[-360, 360]"
_INERTIA, _FORCE, _POS = "[-1e18, 1e18]", "[-1e9, 1e9]", "[-1e4, 1e4]"
VESSEL_RANGES: dict[str, dict[str, str]] = {
    "rigid_body": {"mass": "[1e-6, 1e10]", "r_bg": _POS, "radii_of_gyration": "(0, 1e4]",
                   "inertia_cg": _INERTIA},
    "rigid_body.components": {"mass": "[1e-6, 1e10]", "position": _POS, "orientation_deg": _DEG,
                              "radii_of_gyration": "[0, 1e4]", "inertia_cg": _INERTIA,
                              "size": _LENGTH, "radius": _LENGTH, "length": _LENGTH,
                              "semi_axes": _LENGTH},
    "added_mass": {"matrix": _INERTIA, "diagonal": _INERTIA, "derivatives": _INERTIA,
                   "derivatives_diagonal": _INERTIA, "coriolis_zero": "[1, 6]"},
    "damping": {"linear": _INERTIA, "linear_diagonal": _INERTIA, "quadratic_diagonal": "[0, 1e18]",
                "fade_surge_rate": "[0, 1e3]", "surge_blend": "[-1e18, 0]",
                "surge_crossover": "(0, 100]"},
    "restoring": {"weight": "(0, 1e11]", "buoyancy": "[0, 1e11]", "r_bb": _POS,
                  "displaced_volume": "[0, 1e7]", "waterplane_area": _AREA, "GM_T": _POS,
                  "GM_L": _POS, "r_bf": _POS, "rho": _RHO, "g": "[0.1, 100]",
                  "G": "[-1e18, 1e18]", "payload_mass": "(0, 1e10]", "payload_position": _POS},
    "current": {"velocity_ned": "[-20, 20]"},
    "waves": {"Hs": "(0, 30]", "w0": "[0.1, 5]", "gamma": "[1, 7]", "direction_deg": _DEG,
              "frequencies": "[1, 1000]", "directions": "[1, 100]", "seed": "[0, 1e9]",
              "speed": "[-30, 30]"},
    # projected areas: the largest ship's lateral area is some 4e4 m^2
    "wind": {"speed": "[0, 80]", "direction_deg": _DEG, "vessel_type": "[1, 17]",
             "AFw": "[1e-6, 1e5]", "ALw": "[1e-6, 1e5]", "sH": _POS, "sL": _POS, "Loa": _LENGTH,
             "gust_frequencies": "[1, 1000]", "gust_seed": "[0, 1e9]", "height": "[1, 200]"},
    "crossflow_drag": {"length": _LENGTH, "draft": _LENGTH, "cd": "[0, 10]", "beam": _LENGTH,
                       "strips": "[1, 10000]", "rho": _RHO, "diameter": _LENGTH},
    "hull_lift_drag": {"span": _LENGTH, "area": _AREA, "cd0": "(0, 10]", "oswald": "[0.05, 1]",
                       "rho": _RHO},
    "coefficients": {"length": _LENGTH, "rho": _RHO, "cdy": "[0, 10]", "cdz": "[0, 10]",
                     "height": _LENGTH, "width": _LENGTH, "cd0": "[0, 10]",
                     "delta_max_deg": "(0, 90]", "n_max": "(0, 1e5]",
                     **{n: "[-1e6, 1e6]" for n in COEFFICIENT_NAMES}},
    "sensors": {"rate": "(0, 1000]", "noise_std": "[0, 1e6]", "lever_arm": _POS,
                "bias_std": "[0, 1e3]", "bias_walk": "[0, 1e3]", "dropouts": "[0, 1e7]"},
    "actuators": {"position": _POS, "angle_deg": _DEG, "thrust_min": _FORCE, "thrust_max": _FORCE,
                  "k_pos": "[0, 1e9]", "k_neg": "[0, 1e9]", "n_max": "(0, 1e5]",
                  "n_min": "[-1e5, 1e5]", "thrust_rate": "(0, 1e10]", "alpha_min_deg": _DEG,
                  "alpha_max_deg": _DEG, "alpha_rate_deg": "(0, 3600]", "forbidden_deg": _DEG,
                  "area": _AREA,
                  "cl_delta": "(0, 100]", "delta_max_deg": "(0, 90]",
                  "delta_rate_deg": "(0, 3600]", "diameter": _LENGTH, "kt": "[-10, 10]",
                  "kq": "[-10, 10]", "j_max": "(0, 10]", "wake_fraction": "[0, 1)",
                  "thrust_deduction": "[0, 1)", "torque_scale": "[-1e3, 1e3]",
                  "n_rate": "(0, 1e6]", "rho": _RHO},
}  # fmt: skip
#: The scenario file's, the same way; a table by name (``Q = {psi = 10}``) bounds its values.
SCENARIO_RANGES: dict[str, dict[str, str]] = {
    "": {"N": "[1, 500]", "dt": "(0, 60]", "steps": "[1, 100000]", "plant_substeps": "[1, 1000]",
         "substeps": "[1, 100]",
         "x0": "[-1e7, 1e7]", "input_noise": "[0, 1]", "seed": "[0, 1e9]"},
    "weights": {"Q": "[0, 1e12]", "R": "[0, 1e12]", "P": "[0, 1e12]", "S": "[0, 1e12]"},
    "bounds": {k: "[-1e9, 1e9]" for k in ("u_min", "u_max", "xs_min", "xs_max")}
    | {"du_max": "(0, 1e10]"},
    "current": {"speed": "[0, 10]", "direction_deg": _DEG},
    "allocation": {"fail_at": "[0, 1e7)"},
    "estimation": {"horizon": "[2, 200]", "q": "[0, 1e9]", "wave_filter": "[0, 100]",
                   "bounds": "[-1e12, 1e12]"},
    "path": {"points": "[-1e7, 1e7]", "lawn_mower": "[-1e7, 1e7]", "intermediate": "[1, 100]",
             "R_switch": "[0, 1e5]", "speed": "(0, 100]", "w_path": "(0, 1e9]",
             "w_speed": "(0, 1e9]", "Delta_h": "(0, 1e5]", "Delta_v": "(0, 1e5]",
             "gamma_h": "[0, 10]", "gamma_v": "[0, 10]", "kappa": "[0, 10]",
             "M_theta_deg": "[0, 90]"},
    "tolerance": {"position": "(0, 1e6]", "heading_deg": "(0, 180]", "speed": "(0, 100]",
                  "depth": "(0, 1e4]"},
    "reference": {"t": "[0, 1e7]", "points": "[-1e7, 1e7]", "speed": "(0, 100]"},
}  # fmt: skip
