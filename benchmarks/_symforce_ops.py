"""Run under a Python that has symforce==0.12: SymForce's C++ codegen of given expressions.

    python _symforce_ops.py SPEC.json OUT_DIR   ->   prints {"name": total_ops, ...}

SPEC maps a function name to its output entries as SymPy strings in the symbols
``m x_g y_g z_g I_x I_y I_z I_xy I_xz I_yz`` (p) and ``nu_0..5``, ``tau_0..5``. The count is
SymForce's own "Total ops" line of each generated function. Benchmark helper, not a dependency.
"""

import json
import re
import sys
from pathlib import Path

import symforce

symforce.set_epsilon_to_symbol()
import symforce.symbolic as sf  # noqa: E402
from symforce import codegen  # noqa: E402

P_NAMES = "m x_g y_g z_g I_x I_y I_z I_xy I_xz I_yz".split()


def make_function(entries: list[str], parametric: bool):  # type: ignore[no-untyped-def]
    """A typed Python function SymForce's Codegen accepts, returning the given entries."""
    n_out = len(entries)
    out_t = sf.matrix_type_from_shape((n_out, 1))

    def build(nu, tau, p):  # type: ignore[no-untyped-def]
        subs = {f"nu_{i}": nu[i] for i in range(6)} | {f"tau_{i}": tau[i] for i in range(6)}
        subs |= {n: p[i] for i, n in enumerate(P_NAMES)}
        vals = [
            sf.sympy.sympify(e).subs({sf.Symbol(k): v for k, v in subs.items()}) for e in entries
        ]
        return out_t(sf.Matrix(n_out, 1, vals))

    if parametric:

        def f(nu, tau, p):  # type: ignore[no-untyped-def]
            return build(nu, tau, p)

        f.__annotations__ = {
            "nu": sf.V6,
            "tau": sf.V6,
            "p": sf.matrix_type_from_shape((10, 1)),
            "return": out_t,
        }
    else:

        def f(nu, tau):  # type: ignore[no-untyped-def]
            return build(nu, tau, [0] * 10)

        f.__annotations__ = {"nu": sf.V6, "tau": sf.V6, "return": out_t}
    return f


def main() -> int:
    spec = json.loads(Path(sys.argv[1]).read_text())
    out = Path(sys.argv[2])
    result = {}
    for name, entries in spec.items():
        text = " ".join(entries)
        parametric = any(re.search(rf"\b{n}\b", text) for n in P_NAMES)
        fn = make_function(entries, parametric)
        cg = codegen.Codegen.function(func=fn, config=codegen.CppConfig(), name=name)
        data = cg.generate_function(output_dir=out / name, skip_directory_nesting=True)
        src = "\n".join(Path(f).read_text() for f in data.generated_files if str(f).endswith(".h"))
        result[name] = int(re.search(r"Total ops: (\d+)", src).group(1))  # type: ignore[union-attr]
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
