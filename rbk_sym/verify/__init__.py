"""Proofs of the chapter's identities (SymPy exact, CasADi numeric) and their report.

:mod:`~rbk_sym.verify.checks` states each identity once against the backend layer,
:mod:`~rbk_sym.verify.engine` proves it by both methods, :mod:`~rbk_sym.verify.report` writes
the result.
"""

from rbk_sym.verify import report
from rbk_sym.verify.engine import run_verification
from rbk_sym.verify.report import CheckResult as CheckResult
from rbk_sym.verify.report import MethodResult as MethodResult
from rbk_sym.verify.report import Report as Report
from rbk_sym.verify.report import report_files as report_files
from rbk_sym.verify.report import report_json as report_json
from rbk_sym.verify.report import report_markdown as report_markdown
from rbk_sym.verify.report import report_text as report_text

__all__ = ["run_verification", *report.__all__]
