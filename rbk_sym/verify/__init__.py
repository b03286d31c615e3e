"""Proofs of the chapter's identities (SymPy exact, CasADi numeric) and their report.

:mod:`~rbk_sym.verify.checks` states each identity once against the backend layer,
:mod:`~rbk_sym.verify.engine` proves it by both methods, :mod:`~rbk_sym.verify.report` writes
the result.
"""

from rbk_sym.verify.engine import run_verification
from rbk_sym.verify.report import (
    CheckResult,
    MethodResult,
    Report,
    report_files,
    report_json,
    report_markdown,
    report_text,
)

__all__ = [
    "CheckResult",
    "MethodResult",
    "Report",
    "report_files",
    "report_json",
    "report_markdown",
    "report_text",
    "run_verification",
]
