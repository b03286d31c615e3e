"""The verification report: results of each check and method, as Markdown, JSON and text.

The Markdown and JSON are what ``rbk-sym verify`` and ``rbk-sym generate`` write
(:func:`report_files`); with ``timings=False`` they are byte-identical on every machine.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

from rbk_sym.io.jsonout import dumps as json_dumps
from rbk_sym.io.preamble import preamble
from rbk_sym.rigid.sname import derive_sname

__all__ = [
    "CheckResult",
    "MethodResult",
    "Report",
    "report_files",
    "report_json",
    "report_markdown",
    "report_text",
]

#: Tolerance of the numeric method: relative to the magnitude of the compared quantities.
NUMERIC_RTOL = 1e-9

#: How a check is proved: exactly by SymPy, or numerically by CasADi at random points
Method = Literal["sympy-exact", "casadi-numeric"]


@dataclass
class MethodResult:
    """One method's result for one check."""

    method: Method
    passed: bool
    detail: str
    seconds: float | None


@dataclass(kw_only=True)
class CheckResult:
    """A check's results, by method, and what it exhibits."""

    id: str
    title: str
    reference: str
    statement: str
    claims: list[str]
    methods: list[MethodResult] = field(default_factory=list)
    #: LaTeX of what a check shows (e.g. how two parametrizations differ), by claim label.
    exhibits: dict[str, str] = field(default_factory=dict)

    @property
    def passed(self) -> bool:
        """True when every method passed."""
        return all(m.passed for m in self.methods)


@dataclass
class Report:
    """A verification run: the body, each check, the time taken."""

    body: dict[str, Any]
    checks: list[CheckResult]
    seconds: float | None

    @property
    def passed(self) -> bool:
        """True when every check passed."""
        return all(c.passed for c in self.checks)

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> Report:
        """The report :meth:`to_json` gave (its ``passed`` entries follow from the methods)."""
        checks = [
            CheckResult(id=c["id"], title=c["title"], reference=c["reference"],
                        statement=c["statement"], claims=list(c["claims"]),
                        methods=[MethodResult(**m) for m in c["methods"]],
                        exhibits=dict(c["exhibits"]))
            for c in d["checks"]
        ]  # fmt: skip
        return cls(body=d["body"], checks=checks, seconds=d["seconds"])

    def to_json(self) -> dict[str, Any]:
        """The report as plain JSON types."""
        return {
            "passed": self.passed,
            "body": self.body,
            "seconds": self.seconds,
            "checks": [
                {
                    "id": c.id,
                    "title": c.title,
                    "reference": c.reference,
                    "statement": c.statement,
                    "claims": c.claims,
                    "passed": c.passed,
                    "methods": [m.__dict__ for m in c.methods],
                    "exhibits": c.exhibits,
                }
                for c in self.checks
            ],
        }


def report_markdown(rep: Report) -> str:
    """The report for a code forge: summary table, then each check with its methods."""
    if rep.body["kind"] == "symbolic":
        body = (
            "fully symbolic body, $p = ["
            + ", ".join(rep.body["p"])
            + "]$ (products of inertia included)"
        )
    else:
        body = f"vessel `{rep.body['name']}`, $p = {rep.body['p']}$"
    total = "" if rep.seconds is None else f" in {rep.seconds:.1f} s"
    out = [
        "# rbk-sym verification report",
        "",
        preamble("The verification report of rbk-sym verify.", style="html").rstrip(),
        "",
        f"Body: {body}. Result: **{'PASSED' if rep.passed else 'FAILED'}**{total}.",
        "",
        "Methods: `sympy-exact` builds both sides from SymPy symbols and expands their difference to",
        "exactly zero; `casadi-numeric` evaluates the same claim as a CasADi SX graph at random",
        f"physically valid bodies (point-mass clouds, products of inertia included) and velocities, tolerance {NUMERIC_RTOL:g} relative.",
        "",
        "| check | reference | sympy-exact | casadi-numeric |",
        "|---|---|---|---|",
    ]
    for c in rep.checks:
        by = {m.method: ("pass" if m.passed else "**FAIL**") for m in c.methods}
        out.append(
            f"| [`{c.id}`](#{c.id.lower()}) | {c.reference} | {by.get('sympy-exact', 'n/a')} | {by.get('casadi-numeric', 'n/a')} |"
        )
    for c in rep.checks:
        out += [
            "",
            f"## {c.id}",
            "",
            f"**{c.title}** ({c.reference}).",
            "",
            "$$",
            c.statement,
            "$$",
            "",
            "Claims:",
        ]
        out += [f"- `{cl}`" for cl in c.claims]
        out += ["", "| method | result | detail | seconds |", "|---|---|---|---|"]
        for m in c.methods:
            secs = "-" if m.seconds is None else f"{m.seconds:.3f}"
            detail = m.detail.replace("|", "\\|").replace("\n", " ")
            out.append(f"| {m.method} | {'pass' if m.passed else '**FAIL**'} | {detail} | {secs} |")
        for label, tex in c.exhibits.items():
            out += ["", f"`{label}`, lhs - rhs:", "", "$$", tex, "$$"]
    form = derive_sname()
    out += [
        "",
        "## The SNAME (1950) component form, derived",
        "",
        "Expanded from $\\mathbf{M}_{RB}\\dot{\\boldsymbol{\\nu}} + \\mathbf{C}_{RB}(\\boldsymbol{\\nu})\\boldsymbol{\\nu}$ "
        "with SymPy and grouped as the chapter prints it; $I_x, \\dots, I_{yz}$ are about the CO ($\\mathbf{I}_b$).",
        "",
        "$$",
        form.latex(),
        "$$",
        "",
        "```text",
        form.text(),
        "```",
        "",
    ]
    return "\n".join(out)


def report_json(rep: Report) -> str:
    """The report as JSON text (``verification.json``)."""
    return json_dumps(rep.to_json()) + "\n"


def report_text(rep: Report) -> str:
    """The short summary printed on stdout."""
    lines = [f"{'check':24} {'sympy-exact':12} {'casadi-numeric':15} seconds"]
    for c in rep.checks:
        by = {m.method: m for m in c.methods}
        cells = [
            ("pass" if by[k].passed else "FAIL") if k in by else "n/a"
            for k in ("sympy-exact", "casadi-numeric")
        ]
        secs = sum(m.seconds or 0.0 for m in c.methods)
        lines.append(f"{c.id:24} {cells[0]:12} {cells[1]:15} {secs:.2f}")
    n_ok = sum(c.passed for c in rep.checks)
    total = f" in {rep.seconds:.1f} s" if rep.seconds is not None else ""
    lines.append(
        f"{n_ok}/{len(rep.checks)} checks passed{total}: {'PASSED' if rep.passed else 'FAILED'}"
    )
    return "\n".join(lines)


def report_files(rep: Report) -> dict[str, str]:
    """``verification.md`` and ``verification.json`` of ``rep`` (relative path -> text)."""
    return {"verification.md": report_markdown(rep), "verification.json": report_json(rep)}
