"""What every subcommand shares: the parser that exits 2, number types, six-number options.

Library functions name their parameters in errors (``steps: must be >= 1``); each subcommand
registers which flag a parameter came from (:func:`flag_names`), and :func:`rbk_sym.cli.main`
rewrites the message to name the flag the user typed.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from types import ModuleType
from typing import Any, Literal, NoReturn, TextIO

import numpy as np

from rbk_sym.names import Dofs

__all__ = [
    "EXIT_FAILED",
    "EXIT_USAGE",
    "Parser",
    "actuator_inputs",
    "finite",
    "flag_names",
    "inputs_option",
    "natural",
    "out_dir_options",
    "positive",
    "progress_stream",
    "record_flags",
    "six",
    "subcommand",
    "vessel_option",
]

EXIT_FAILED = 1
EXIT_USAGE = 2


#: Every negative float Python's ``repr`` prints (``-5.2e-06``, ``-1e+300``, ``-inf``), which
#: argparse would otherwise take for an option (it knows only ``-12`` and ``-1.5``).
NEGATIVE_NUMBER = re.compile(
    r"^-(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$|^-(?:inf|infinity|nan)$", re.I
)


class Parser(argparse.ArgumentParser):
    """An ``ArgumentParser`` that exits with :data:`EXIT_USAGE` and reads negative numbers.

    Every float Python's ``repr`` prints, negative ones included, is taken as a value.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER

    def error(self, message: str) -> NoReturn:
        """Print the usage error and exit with status 2."""
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def finite(text: str) -> float:
    """A finite float (argparse type)."""
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if x != x or x in (float("inf"), float("-inf")):
        raise argparse.ArgumentTypeError(f"must be finite: {text!r}")
    return x


def positive(text: str) -> float:
    """A finite float > 0 (argparse type)."""
    x = finite(text)
    if x <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0: {text!r}")
    return x


def natural(text: str) -> int:
    """An integer >= 0 (argparse type)."""
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if n < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0: {text!r}")
    return n


def six(
    p: argparse.ArgumentParser,
    flag: str,
    names: tuple[str, ...],
    default: Sequence[float],
    help: str,
) -> None:
    """A six-number option (eta, nu or tau) of finite floats."""
    p.add_argument(flag, nargs=6, type=finite, default=list(default), metavar=names, help=help)


def out_dir_options(p: argparse.ArgumentParser, default: str | None) -> None:
    """``--out DIR`` and ``--force`` of the commands that write a tree.

    ``default`` is ``--out``'s default; None makes it required.
    """
    if default is None:
        p.add_argument("--out", metavar="DIR", required=True, help="the tree's directory")
    else:
        p.add_argument("--out", metavar="DIR", default=default, help=f"default: {default}/")
    p.add_argument(
        "--force", action="store_true",
        help="write into a non-empty directory that no rbk-sym run wrote (its files are kept)",
    )  # fmt: skip


def inputs_option(p: argparse.ArgumentParser) -> None:
    """``--u VALUE ...`` (the actuators' inputs, in the file's order) and ``--u-kind``."""
    p.add_argument(
        "--u", nargs="+", type=finite, metavar="U",
        help="the actuators' inputs in the vessel file's order instead of --tau (thrust N, "
        "azimuth angle rad, fin angle rad, screw shaft speed rev/s; names: rbk-sym show --json)",
    )  # fmt: skip
    p.add_argument(
        "--u-kind", choices=("input", "shaft"), default="input",
        help="input (default): --u as above; shaft: each propeller's, tunnel's and azimuth's "
        "thrust given as its shaft speed n (rad/s), thrust k n|n| as MSS otter.m, supply.m",
    )  # fmt: skip


def actuator_inputs(
    vessel: Any, u: Any, kind: Literal["input", "shaft"], command: str
) -> np.ndarray:
    """``--u`` (or rows of ``--u-file``) as the model's inputs; ``ValueError`` naming the option.

    Inputs beyond the actuators' limits are saturated at them, as the FMU does, and said so.
    """
    if vessel.actuators is None:
        raise ValueError(f"--u: vessel {vessel.name!r} has no [[actuators]] section")
    u = np.asarray(u, dtype=float)
    if u.shape[-1] != vessel.actuators.n_u:
        names = ", ".join(vessel.actuators.input_names)
        raise ValueError(f"--u: must be {vessel.actuators.n_u} numbers ({names})")
    acts = vessel.actuators
    u, n, j = acts.saturate(acts.inputs_from_shaft(u) if kind == "shaft" else u)
    if n:  # one rule with the FMU and the controllers: the actuator's limits hold
        lo, hi, _ = acts.bounds()
        more = f" (and {n - 1} more values)" if n > 1 else ""
        print(f"rbk-sym {command}: warning: --u: {acts.input_names[j]} is beyond its limits "
              f"[{lo[j]:g}, {hi[j]:g}]{more}; saturated there", file=sys.stderr)  # fmt: skip
    return u


_SUMMARY = re.compile(r"``rbk-sym ([a-z0-9-]+)``: (.+)\.")


def subcommand(sub: Any, command: ModuleType) -> argparse.ArgumentParser:
    """The parser of a subcommand's module, which its ``run`` carries out.

    The module's docstring gives the name and the help (````rbk-sym NAME``: help.``, its
    first line) and the description (the rest).
    """
    summary, _, description = (command.__doc__ or "").partition("\n")
    match = _SUMMARY.fullmatch(summary)
    assert match, f"{command.__name__}: the docstring's first line names no subcommand"
    p: argparse.ArgumentParser = sub.add_parser(
        match[1], help=match[2], description=" ".join(description.split())
    )
    p.set_defaults(func=command.run)
    return p


def vessel_option(p: argparse.ArgumentParser, default: str = "example") -> None:
    """``--vessel FILE|NAME``: a vessel file or a shipped vessel's name (``default``: without)."""
    p.add_argument(
        "--vessel", metavar="FILE|NAME",
        help=f"vessel TOML file or shipped name (rbk-sym vessels lists them; default: {default})",
    )  # fmt: skip


def flag_names(p: argparse.ArgumentParser, **flags: str) -> None:
    """Name the flag of each library parameter not named as an option's dest (``out_dir="--out"``).

    :func:`record_flags` adds every option's own dest.
    """
    p.set_defaults(flags=flags)


def record_flags(p: argparse.ArgumentParser) -> None:
    """Record, for each library parameter, the flag it comes from, for :func:`cli_message`.

    Each option's dest names its longest option string (``half_width`` names ``--half-width``);
    :func:`flag_names` adds the parameters named otherwise.
    """
    flags = {
        a.dest: max(a.option_strings, key=len)
        for a in p._actions  # argparse keeps no public list of a parser's options
        if a.option_strings and a.dest != "help"
    }
    p.set_defaults(flags=flags | (p.get_default("flags") or {}))


def progress_stream(args: argparse.Namespace) -> TextIO | None:
    """Where progress goes: stderr, in every mode (``--json`` keeps stdout for the result)."""
    del args  # one rule for every command and mode
    return sys.stderr


def cli_message(message: str, flags: dict[str, Any]) -> str:
    """``message`` with a leading ``param:`` replaced by the flag it came from."""
    head, sep, rest = message.partition(":")
    if sep and head in flags:
        return f"{flags[head]}:{rest}"
    return message


#: A copy's name (``vessels --copy``, ``scenarios --copy``): one of its own for its C prefix and
#: FMU identifier
COPY_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_-]{0,63}")


def copy_destination(
    dest: str, new: str | None, shipped: tuple[str, ...], name: str
) -> tuple[Path, str]:
    """The new file ``dest`` of a copy of shipped ``name``, and the copy's name.

    The name is ``new``, or ``dest``'s stem. ``ValueError`` for a directory, an existing file
    or a name not its own.
    """
    path = Path(dest)
    if dest.endswith(("/", os.sep)) or path.is_dir():
        raise ValueError(f"copy: {dest} is a directory; give the copy's file name (FILE.toml)")
    if path.exists() or path.is_symlink():
        raise ValueError(f"copy: {dest} exists; refusing to overwrite it")
    from rbk_sym.io.paths import check_output_file

    check_output_file(path, "copy")  # its directory exists, or is made inside the working one
    new = new if new is not None else path.stem
    if not COPY_NAME.fullmatch(new):
        raise ValueError(f"--name: {new!r}: must be a letter, then up to 63 letters, digits, - "
                         "or _ (give --name when FILE's stem is not one)")  # fmt: skip
    if new in shipped and new != name:
        raise ValueError(f"--name: {new!r} is the name of another shipped file")
    return path, new


def renamed(text: str, old: str, new: str) -> str:
    """A shipped file's text with its top-level ``name = "old"`` line naming ``new``."""
    line = f'name = "{old}"'
    assert text.count(f"\n{line}\n") == 1, old  # the shipped files name themselves once
    return text.replace(f"\n{line}\n", f'\nname = "{new}"\n', 1)


def check_outputs(
    inputs: Mapping[str, str | Path | None], outputs: Mapping[str, str | Path | None]
) -> None:
    """No output is a file the run reads (nor another output), before any work.

    ``inputs`` by what they are (``vessel``, ``waves.hydro``, ``log[0]``, ...): those that are
    files; a shipped name is none.
    """
    from rbk_sym.io.paths import check_distinct

    check_distinct({k: v for k, v in inputs.items() if v and Path(v).is_file()}, outputs)


def scenario_files(arg: str | None, scenario: Any) -> dict[str, str | Path | None]:
    """The files a scenario was read from: its file (``arg``) and its [waves] hydro data."""
    sea = getattr(scenario, "sea", None)
    return {"scenario": arg, "scenario waves.hydro": sea.hydro.path if sea is not None else None}


def warn_free_dofs(vessel: Any, dofs: Dofs) -> None:
    """The warning of :func:`~rbk_sym.io.vessel_checks.free_dofs`, if any (one line)."""
    import warnings

    from rbk_sym.errors import InputWarning
    from rbk_sym.io.vessel_checks import free_dofs

    w = free_dofs(vessel, dofs)
    if w:
        warnings.warn(InputWarning(w), stacklevel=2)
