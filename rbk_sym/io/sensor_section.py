"""The ``[[sensors]]`` section of a vessel or scenario file (:mod:`rbk_sym.marine.sensors`).

One table per sensor::

    [[sensors]]
    kind = "gnss"                  # gnss | compass | gyro | accelerometer | dvl | depth
    name = "gnss"                  # default: the kind; its log columns are <name>_<component>
    rate = 5.0                     # Hz
    noise_std = 0.5                # a sample's white noise, SI (here m)
    lever_arm = [1.0, 0.0, -1.5]   # m, in {b} from the CO (gnss, accelerometer, dvl, depth)
    dropouts = [[60.0, 90.0]]      # s: no samples in [start, end)

    [[sensors]]
    kind = "gyro"
    rate = 50.0
    noise_std = 0.001              # rad/s
    bias_std = 0.002               # rad/s: the bias starts N(0, bias_std^2) a component
    bias_walk = 1e-4               # rad/s / sqrt(s): and walks
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal, get_args

from rbk_sym.io.schema import SCENARIO, SCHEMA
from rbk_sym.marine.sensors import KINDS, Sensor
from rbk_sym.validation import check_table, check_unique_name, check_vector

__all__ = ["ESTIMATORS", "Estimator", "EstimatorTuning", "parse_estimation", "parse_sensors"]

#: The estimators a closed loop may see the plant through ("none": the true state)
#: The estimators a scenario's controller may see its sensors through ("none": the true state)
Estimator = Literal["none", "ekf", "mhe"]
ESTIMATORS: tuple[Estimator, ...] = get_args(Estimator)

_SCHEMA = SCHEMA["sensors"]


def _number(t: dict[str, Any], key: str, where: str, default: float) -> float:
    v = t.get(key, default)
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise ValueError(f"{where}.{key}: must be a number (got {v!r})")
    return float(v)


def _dropouts(v: Any, where: str) -> tuple[tuple[float, float], ...]:
    if not isinstance(v, list):
        raise ValueError(f"{where}.dropouts: must be an array of [start, end] (s)")
    out = []
    for i, w in enumerate(v):
        a, b = check_vector(w, 2, f"{where}.dropouts[{i}]")
        if not b > a:
            raise ValueError(f"{where}.dropouts[{i}]: the end must be after the start (got {w!r})")
        out.append((float(a), float(b)))
    return tuple(out)


def _sensor(t: Any, i: int, seen: set[str]) -> Sensor:
    where = f"sensors[{i}]"
    t = check_table(t, where, _SCHEMA.allowed(), required=_SCHEMA.required(), header="[[sensors]]")
    kind = t["kind"]
    if kind not in KINDS:
        raise ValueError(f"{where}.kind: must be one of {', '.join(KINDS)} (got {kind!r})")
    spec = KINDS[kind]
    name = check_unique_name(t.get("name", kind), f"{where}.name", seen,
                             "names log columns and C identifiers")  # fmt: skip
    where = f"sensors.{name}"
    for key in ("bias_std", "bias_walk"):
        if key in t and not spec.biased:
            raise ValueError(f"{where}.{key}: a gyro's or an accelerometer's only")
    if "lever_arm" in t and "lever_arm" not in spec.limits:
        raise ValueError(f"{where}.lever_arm: a {kind} reads the same anywhere on a rigid body")
    r = check_vector(t.get("lever_arm", [0.0, 0.0, 0.0]), 3, f"{where}.lever_arm")
    rate = _number(t, "rate", where, 0.0)
    if not rate > 0:
        raise ValueError(f"{where}.rate: must be > 0 Hz (got {t['rate']!r})")
    unit = spec.unit
    for key, most in spec.limits.items():
        v = max(abs(float(x)) for x in r) if key == "lever_arm" else _number(t, key, where, 0.0)
        if v > most:
            u = "m" if key == "lever_arm" else f"{unit}/sqrt(s)" if key == "bias_walk" else unit
            raise ValueError(f"{where}.{key}: at most {most:g} {u} for a {kind} (got {v:g})")
    return Sensor(
        kind=kind,
        name=name,
        rate=rate,
        noise_std=_number(t, "noise_std", where, 0.0),
        r=(float(r[0]), float(r[1]), float(r[2])),
        bias_std=_number(t, "bias_std", where, 0.0),
        bias_walk=_number(t, "bias_walk", where, 0.0),
        dropouts=_dropouts(t.get("dropouts", []), where),
    )


def parse_sensors(v: Any) -> tuple[Sensor, ...]:
    """``[[sensors]]`` as :class:`~rbk_sym.marine.sensors.Sensor` s, in file order."""
    if not isinstance(v, list) or not v:
        raise ValueError("sensors: must be one or more [[sensors]] tables")
    seen: set[str] = set()
    return tuple(_sensor(t, i, seen) for i, t in enumerate(v))


@dataclass(frozen=True)
class EstimatorTuning:
    """A scenario's ``[estimation]``: the estimator's options by state name (SI units).

    ``horizon``: the MHE's window (intervals of the scenario's ``dt``); ``bounds``: the MHE's
    bounds ``(lower, upper)``; ``wave_filter``: ``(omega0 rad/s, zeta)`` of a 2nd-order wave
    model per position or angle; ``gyro_bias``, ``accelerometer_bias``: each such sensor's bias
    estimated; ``q``: process noise
    densities. The names are checked against the estimator's states when it is built.
    """

    horizon: int = 20
    bounds: dict[str, tuple[float, float]] = field(default_factory=dict)
    wave_filter: dict[str, tuple[float, float]] = field(default_factory=dict)
    gyro_bias: bool = True
    q: dict[str, float] = field(default_factory=dict)
    accelerometer_bias: bool = True


def _pairs(t: dict[str, Any], key: str) -> dict[str, tuple[float, float]]:
    v = check_table(t.get(key, {}), f"estimation.{key}")
    out = {}
    for name, pair in v.items():
        a, b = check_vector(pair, 2, f"estimation.{key}.{name}")
        out[str(name)] = (float(a), float(b))
    return out


def _tuning(d: dict[str, Any]) -> EstimatorTuning:
    sec = SCENARIO["estimation"]
    t = check_table(d.get("estimation", {}), "estimation", sec.allowed())
    h = t.get("horizon", 20)
    if isinstance(h, bool) or not isinstance(h, int) or not 2 <= h <= 200:
        raise ValueError(f"estimation.horizon: must be an integer from 2 to 200 (got {h!r})")
    gb, ab = (t.get(k, True) for k in ("gyro_bias", "accelerometer_bias"))
    for k, v in (("gyro_bias", gb), ("accelerometer_bias", ab)):
        if not isinstance(v, bool):
            raise ValueError(f"estimation.{k}: must be true or false (got {v!r})")
    q = check_table(t.get("q", {}), "estimation.q")
    qs = {str(k): _number(q, k, "estimation.q", 0.0) for k in q}
    for k, v in qs.items():
        if not 0 <= v < float("inf"):
            raise ValueError(f"estimation.q.{k}: must be a finite number >= 0 (got {v!r})")
    return EstimatorTuning(h, _pairs(t, "bounds"), _pairs(t, "wave_filter"), gb, qs, ab)


def parse_estimation(
    d: dict[str, Any],
) -> tuple[tuple[Sensor, ...], Literal["", "ekf", "mhe"], EstimatorTuning]:
    """A scenario's ``[[sensors]]``, ``estimator`` ("" for none) and ``[estimation]``.

    An estimator needs sensors; ``[estimation]`` needs an estimator.
    """
    sensors = parse_sensors(d["sensors"]) if "sensors" in d else ()
    estimator = d.get("estimator", "none")
    if estimator not in ESTIMATORS:
        raise ValueError(f"estimator: must be one of {', '.join(ESTIMATORS)} (got {estimator!r})")
    if estimator != "none" and not sensors:
        raise ValueError(f"estimator: {estimator} needs the plant's [[sensors]]")
    if "estimation" in d and estimator == "none":
        raise ValueError("estimation: tunes an estimator, and the scenario names none (estimator)")
    tuning = _tuning(d)  # its keys and types first
    if estimator == "ekf" and "horizon" in d.get("estimation", {}):
        raise ValueError('estimation.horizon: the MHE\'s window (estimator = "mhe"); the EKF has '
                         "none")  # fmt: skip
    return sensors, "" if estimator == "none" else estimator, tuning
