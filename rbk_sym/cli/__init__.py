"""The rigid-body model of Fossen's Chapter 3 and the marine craft around it, one subcommand a job.

Exit status: 0 success, 1 a check failed or the run failed numerically, 2 bad input (one line
on stderr naming the option or field).

One module per subcommand (also ``identify``, ``vessels`` and ``scenarios``), each with
``add_arguments`` and ``run``; its docstring (````rbk-sym NAME``: help.`` and a description) is
its ``--help``. Valid input that is likely not meant (:class:`~rbk_sym.errors.InputWarning`) is
one ``warning:`` line on stderr, once per message.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import sys
import warnings
from collections.abc import Sequence

import numpy as np

from rbk_sym.cli import (
    alloc_c,
    allocate,
    bem,
    dp_capability,
    estimate,
    fluid_memory,
    fmu,
    generate,
    identify,
    import_hydro,
    mex,
    mpc_c,
    nmpc,
    scenarios,
    show,
    simulate,
    verify,
    vessels,
)
from rbk_sym.cli.common import (
    EXIT_FAILED,
    EXIT_USAGE,
    Parser,
    cli_message,
    record_flags,
    subcommand,
)
from rbk_sym.errors import InputWarning, NumericalError
from rbk_sym.temporaries import Interrupted, raise_on_signals, signals_arrived, sweep

__all__ = ["build_parser", "main"]

#: The subcommands, in the order ``rbk-sym --help`` lists them.
SUBCOMMANDS = (show, verify, generate, simulate, estimate, nmpc, mpc_c, allocate, alloc_c,
               dp_capability, fmu, mex, identify, import_hydro, bem, fluid_memory, vessels, scenarios)  # fmt: skip


def build_parser() -> argparse.ArgumentParser:
    """The ``rbk-sym`` parser with every subcommand."""
    p = Parser(prog="rbk-sym", description=" ".join((__doc__ or "").split("\n\n")[:2]))
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser)
    for command in SUBCOMMANDS:
        parser = subcommand(sub, command)
        command.add_arguments(parser)
        record_flags(parser)
    return p


def _run(args: argparse.Namespace) -> int:
    """The subcommand; a failure after a signal arrived is that signal.

    CasADi turns an exception raised inside its evaluation into a failure of the integrator or
    solver it interrupted: the signal, not that failure, ended the run.
    """
    before = len(signals_arrived())
    try:
        return int(args.func(args))
    except Exception:
        arrived = signals_arrived()
        if len(arrived) > before:
            raise Interrupted(arrived[-1]) from None
        raise


#: The optional dependencies, and the extra that installs each (pyproject.toml)
OPTIONAL_PACKAGES = {
    "scipy": "rbk-sym[hydro]",
    "matplotlib": "rbk-sym[plot]",
    "fmpy": "rbk-sym[fmu]",
    "capytaine": "rbk-sym[bem]",
    "dask": "rbk-sym[cluster]",
    "distributed": "rbk-sym[cluster]",
}


def _one_line(e: BaseException) -> str:
    """The first line of an exception's message (CasADi's span many)."""
    text = str(e).strip() or e.__class__.__name__
    return text.splitlines()[0]


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``rbk-sym`` console script and ``python -m rbk_sym``.

    Exit status: 0 success, 1 a check failed or the run failed numerically, 2 bad input
    (including files that cannot be read or written), 128 + the signal when interrupted (130
    SIGINT, 143 SIGTERM). Every error is one line
    on stderr, never a traceback.
    """
    args = build_parser().parse_args(argv)
    flags = getattr(args, "flags", {})
    err = lambda msg: print(f"rbk-sym {args.command}: error: {msg}", file=sys.stderr)  # noqa: E731
    empty = [flag for dest, flag in flags.items() if getattr(args, dest, None) == ""]
    if empty:  # no option falls back to its default on an empty value
        err(f"{empty[0]}: must not be empty")
        return EXIT_USAGE
    raise_on_signals()  # SIGTERM and SIGHUP unwind too, so temporaries are removed
    sweep()  # and those a killed run left
    shown: set[str] = set()

    def warn(message: warnings.WarningMessage | Warning | str, category: type, *_: object,
             **__: object) -> None:  # fmt: skip
        text = str(message)
        if text not in shown:
            shown.add(text)
            print(f"rbk-sym {args.command}: warning: {text}", file=sys.stderr)

    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            # finiteness is checked where it matters; warnings would precede the one line
            warnings.simplefilter("ignore", RuntimeWarning)
            warnings.simplefilter("always", InputWarning)
            warnings.showwarning = warn
            return _run(args)
    except ValueError as e:
        err(cli_message(_one_line(e), flags))
        return EXIT_USAGE
    except NumericalError as e:
        err(cli_message(_one_line(e), flags))
        return EXIT_FAILED
    except BrokenPipeError:  # the reader went away (`rbk-sym show --json | head`)
        with contextlib.suppress(OSError, ValueError):  # no flush error at exit either
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_FAILED
    except ImportError as e:  # an optional dependency this command needs
        top = (e.name or "").split(".")[0]
        if not top:
            err(_one_line(e))
            return EXIT_USAGE
        extra = OPTIONAL_PACKAGES.get(top)
        err(f"needs the Python package {top} (pip install {f'{extra!r}' if extra else top})")
        return EXIT_USAGE
    except OSError as e:
        where = f"{e.filename}: " if e.filename else ""
        err(f"{where}{e.strerror or _one_line(e)}")
        return EXIT_USAGE
    except (MemoryError, OverflowError, RecursionError) as e:
        err(f"the input is too large to handle ({e.__class__.__name__}: {_one_line(e)})")
        return EXIT_USAGE
    except RuntimeError as e:  # CasADi's integrators and solvers raise these
        err(f"numerical failure: {_one_line(e)}")
        return EXIT_FAILED
    except KeyboardInterrupt as e:
        signum = e.signum if isinstance(e, Interrupted) else 2
        print(f"rbk-sym {args.command}: interrupted ({signal.Signals(signum).name})",
              file=sys.stderr)  # fmt: skip
        return 128 + signum


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
