"""Helpers shared by the CLI modules: parsing option text, naming options in errors, printing JSON."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable, Mapping

from ..analysis.flexure.law import QuadraticLaw
from ..design.mesh import check_elements_per_side
from ..errors import InputError
from ..paper import PAPER_LOADS_N

__all__ = ["PAPER_LOADS_TEXT", "elements_per_side", "positive_int", "parse_loads", "parse_law", "as_flags",
           "print_json", "add_executor_options", "executor_of", "EXECUTOR_FLAGS", "add_min_safety_factor",
           "add_loads", "print_warnings", "parse_quantity", "add_fatigue_options", "parse_tension_cycle",
           "FATIGUE_FLAGS", "design_of", "add_corner_offsets", "add_width_model", "progress_lines",
           "ProgressCallback", "parse_range"]

#: API fields of the fatigue options -> the options
FATIGUE_FLAGS = {"tension_cycle": "--tension-cycle", "tension_cycle_N": "--tension-cycle",
                 "criterion": "--fatigue-criterion", "fatigue_criterion": "--fatigue-criterion"}

#: API fields of the executor options -> the options
EXECUTOR_FLAGS = {"workers": "--workers", "dask_scheduler": "--dask-scheduler", "dask_local": "--dask-local",
                  "dask_timeout_s": "--dask-timeout"}

#: loads all below this look like kN typed for N (the designs' ranges are hundreds of N) [N]
LOADS_LOOK_LIKE_KN_BELOW_N = 10.0

#: the paper's loads as a ``--loads`` value
PAPER_LOADS_TEXT = (f"{PAPER_LOADS_N[0]:g}:{PAPER_LOADS_N[-1]:g}:"
                    f"{PAPER_LOADS_N[1] - PAPER_LOADS_N[0]:g}")

#: API field -> option, or (option, the argument whose text the message quotes)
Flags = Mapping[str, str | tuple[str, str]]


#: fewest elements per side the command line accepts: below it a tapered side's taper ends add nodes, so
#: the mesh run would not be the one asked for (3 ran as 5)
MIN_ELEMENTS_PER_SIDE = 4


def elements_per_side(text: str) -> int:
    """argparse type: the mesh density (the rule of :func:`vsu.design.mesh.check_elements_per_side`, and at
    least :data:`MIN_ELEMENTS_PER_SIDE`)."""
    from ..design.mesh import MAX_ELEMENTS_PER_SIDE

    allowed = (f"an integer from {MIN_ELEMENTS_PER_SIDE} to {MAX_ELEMENTS_PER_SIDE} (the minimum "
               f"{MIN_ELEMENTS_PER_SIDE}: fewer would not be the mesh run, the taper ends add nodes)")
    try:
        n = check_elements_per_side(int(text))
    except (ValueError, InputError):
        n = None
    if n is None or n < MIN_ELEMENTS_PER_SIDE:
        raise argparse.ArgumentTypeError(f"expected {allowed}, got {text!r}") from None
    return n


def add_min_safety_factor(parser, what: str = "required yield / peak stress at every load") -> None:
    """The ``--min-safety-factor SF`` option every command that characterises takes (default 1.0)."""
    from ..analysis.strength.safety import DEFAULT_MIN_SAFETY_FACTOR

    parser.add_argument("--min-safety-factor", type=float, default=DEFAULT_MIN_SAFETY_FACTOR, metavar="SF",
                        help=f"{what} (default {DEFAULT_MIN_SAFETY_FACTOR:g}: no yield); results below it "
                        "say so everywhere and rank last")


def add_corner_offsets(parser) -> None:
    """The ``--corner-offsets root|half|none`` option: the beam model's rigid corner offsets
    (:mod:`vsu.design.offsets`) for every design, instead of each design's own (default ``root``)."""
    from ..design.model import CORNER_OFFSETS

    parser.add_argument("--corner-offsets", choices=CORNER_OFFSETS, default=None,
                        help="rigid corner offsets of the beam model: root (the default of every design: "
                        "rigid up to 0.29 thicknesses before the strip leaves the solid corner, measured "
                        "against 2D continuum runs), half (t*/2) or none (flexible up to the corner points, "
                        "for comparison)")


def add_width_model(parser, what: str) -> None:
    """The ``--width-model none|plate-strip`` option (:mod:`vsu.analysis.flexure.width`) for the design,
    instead of
    its own ``width_model`` key (default plate-strip); ``what`` says what the command does with it."""
    from ..design.model import WIDTH_MODELS

    parser.add_argument("--width-model", choices=WIDTH_MODELS, default=None,
                        help=f"{what}; default the design's width_model key, plate-strip")


def design_of(args):
    """The design file ``args.design`` with the model switches the command line set, where the command has
    them: ``--corner-offsets`` (:func:`add_corner_offsets`) and ``--width-model`` (:func:`add_width_model`),
    each replacing the design's own key."""
    from ..design import load_design

    design = load_design(args.design)
    changes = {key: value for key in ("corner_offsets", "width_model")
               if (value := getattr(args, key, None)) is not None}
    return design.with_changes(**changes) if changes else design


def add_loads(parser, what: str = "loads at which to report [N]") -> None:
    """The ``--loads`` option, spelled the same in every command (``--loads-N`` is accepted too)."""
    parser.add_argument("--loads", "--loads-N", dest="loads", default=PAPER_LOADS_TEXT,
                        metavar="START:STOP:STEP|T1,T2,...",
                        help=f"{what} (default {PAPER_LOADS_TEXT}, the paper's FEA)")


def add_fatigue_options(parser) -> None:
    """``--tension-cycle T_MIN,T_MAX`` [N] and ``--fatigue-criterion``, spelled the same in every command
    that assesses fatigue (:mod:`vsu.analysis.strength.fatigue`)."""
    from ..analysis.strength.fatigue import CRITERIA, DEFAULT_CRITERION, DEFAULT_TENSION_CYCLE_N

    lo, hi = DEFAULT_TENSION_CYCLE_N
    parser.add_argument("--tension-cycle", default=None, metavar="T_MIN,T_MAX",
                        help="the wire-tension cycle of the fatigue assessment, in N (default "
                        f"{lo:g},{hi:g}, the joint's; not assessed when the loads do not reach it); a "
                        "cycle given must lie within the loads")
    parser.add_argument("--fatigue-criterion", default=DEFAULT_CRITERION, choices=tuple(CRITERIA),
                        help="mean-stress criterion of the fatigue safety factor: " + ", ".join(
                            f"{k} ({v})" for k, v in CRITERIA.items()) + f" (default {DEFAULT_CRITERION})")


def parse_tension_cycle(text: str | None, field: str = "--tension-cycle",
                        t_max_N: float | None = None) -> tuple[float, float] | None:
    """Parse ``"100,900"`` (t_min,t_max in N) into a checked cycle
    (:func:`vsu.analysis.strength.fatigue.check_tension_cycle`, within ``t_max_N``: the largest load); errors
    quote
    the option as typed. None (the option not given): None, the default cycle."""
    from ..analysis.strength.fatigue import check_tension_cycle

    if text is None:
        return None
    parts = [p.strip() for p in str(text).split(",")]
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = None
    if values is None or len(values) != 2:
        raise InputError(field, text, "two tensions T_MIN,T_MAX in N with 0 <= T_MIN < T_MAX (e.g. 100,900)",
                         unit="N")
    try:
        return check_tension_cycle(values, field=field, t_max_N=t_max_N)
    except InputError as exc:
        raise InputError(field, text, exc.allowed, unit="N") from None


def parse_quantity(text: str | None, field: str, default_unit: str, units: tuple[str, ...]) -> float | None:
    """A number with an optional unit suffix (``3deg``, ``3 deg``, ``0.0524``, ``0.0524rad``), in SI; a bare
    number is in ``default_unit``; ``units`` are the suffixes allowed (keys of :data:`vsu.units.UNITS`).
    NaN and infinities pass (the analysis rejects them with its own message)."""
    import re

    from ..units import to_si

    if text is None:
        return None
    # a unit may be spelt with spaces and a slash: "2 N m" is 2Nm, "368.66 Nm/rad" 368.66Nm_per_rad
    m = re.fullmatch(r"\s*([-+]?(?:[0-9.]+(?:[eE][-+]?[0-9]+)?|nan|inf|infinity))\s*([A-Za-z_ ]*?)\s*",
                     str(text).replace("/", "_per_"), flags=re.IGNORECASE)
    allowed = f"a number with an optional unit ({', '.join(units)}; default {default_unit})"
    if m is None:
        raise InputError(field, text, allowed, unit=default_unit)
    unit = m.group(2).replace(" ", "") or default_unit
    if unit not in units:
        raise InputError(field, text, allowed, unit=default_unit)
    try:
        value = float(m.group(1))
    except ValueError:
        raise InputError(field, text, allowed, unit=default_unit) from None
    return float(to_si(value, unit))


def parse_numbers(text, flag: str, unit: str, count: int | None = None) -> list[float]:
    """The comma-separated numbers given to ``flag`` (``5,0,-10``): NaN and infinities refused naming the
    option and its unit, and with ``count`` exactly that many."""
    parts = [p.strip() for p in str(text).split(",")]
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise InputError(flag, text, "comma-separated numbers", unit=unit) from None
    if not all(math.isfinite(v) for v in values):
        raise InputError(flag, text, "finite numbers (no NaN or infinity)", unit=unit)
    if count is not None and len(values) != count:
        raise InputError(flag, text, f"{count} comma-separated numbers", unit=unit)
    return values


def parse_range(text, flag: str, unit: str, allowed: str, most: int, lead: int = 0):
    """``text`` written A:B:STEP after ``lead`` leading numbers (``I:A:B:STEP``): the leading numbers and the
    values A, A + STEP, ... to B, at most ``most`` steps. Any other input (not numbers, NaN or infinity, a
    wrong count of colon-separated values) is bad input naming ``flag`` and quoting ``text`` as written, with
    ``allowed``."""
    import numpy as np

    try:
        parts = [float(p.strip()) for p in str(text).replace(",", ":").split(":")]  # (commas as before)
    except ValueError:
        raise InputError(flag, text, allowed, unit=unit) from None
    if len(parts) != lead + 3 or not all(math.isfinite(v) for v in parts) \
            or parts[-1] <= 0 or parts[-2] < parts[-3] or (parts[-2] - parts[-3]) / parts[-1] > most:
        raise InputError(flag, text, allowed, unit=unit)
    *head, a, b, step = parts
    return head, np.arange(a, b + 0.5 * step, step)


def add_subcommand(sub, name: str, *, help: str, description: str, examples) -> argparse.ArgumentParser:
    """A subcommand's parser (``vsu joint map``, ``vsu arm swtd``): its ``-h`` ends with an examples section
    laid out as every command's (``examples``: (command line, what it does) pairs)."""
    from ._examples import examples_section

    return sub.add_parser(name, help=help, description=description, epilog=examples_section(examples))


def add_design(parser, help: str = "design .toml file, or the name of one in data/designs") -> None:
    """The ``DESIGN.toml`` positional (read by :func:`design_of`: a file or a shipped design's name)."""
    parser.add_argument("design", metavar="DESIGN.toml", help=help)


def add_requirement(parser, what: str = "") -> None:
    """``--requirement REL`` (default 0.005): the relative tolerance of k_v ``what``; check it with
    :func:`check_requirement`."""
    parser.add_argument("--requirement", type=float, default=0.005, metavar="REL",
                        help=f"relative tolerance of k_v{' ' + what if what else ''} (default 0.005)")


def check_requirement(value: float) -> float:
    """``--requirement`` in (0, 1), else exit 2 naming it."""
    if not (0.0 < value < 1.0):
        raise InputError("--requirement", value, "a relative tolerance in (0, 1), e.g. 0.005")
    return value


def add_json(parser) -> None:
    """``--json``: print one JSON object instead of the text."""
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def print_warnings(command: str, warnings) -> None:
    """Each warning on stderr as ``vsu COMMAND: warning: ...``."""
    for w in warnings:
        print(f"vsu {command}: warning: {w}", file=sys.stderr)


def progress_lines(quiet: bool):
    """The progress callback of a command: each line on stderr, or None with ``--quiet``."""
    return None if quiet else _progress_line


def _progress_line(text: str) -> None:
    # one write: an interrupt lands before the line or after its newline, never between them (print()
    # writes the text and the newline apart, and the "interrupted" message then ran on after the text)
    sys.stderr.write(f"{text}\n")
    sys.stderr.flush()


class ProgressCallback:
    """``progress(done, total)`` of a job onto a :class:`~vsu.report.progress.ProgressBar` (on a terminal
    only, off with ``quiet``), made at the first call, when the total is known; ``close()`` at the end."""

    def __init__(self, quiet: bool, desc: str, unit: str):
        self.quiet, self.desc, self.unit, self.bar, self.done = quiet, desc, unit, None, 0

    def __call__(self, done: int, total: int) -> None:
        # imported here: vsu.report loads scipy, which must wait for the environment's check in main()
        from ..report.progress import ProgressBar

        if self.bar is None:
            self.bar = ProgressBar(total, desc=self.desc, quiet=self.quiet, unit=self.unit)
        self.bar.update(max(0, done - self.done))
        self.done = max(done, self.done)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def positive_int(text: str) -> int:
    """argparse type: an integer >= 2 (a budget of evaluations)."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 2, got {text!r}") from None
    if v < 2:
        raise argparse.ArgumentTypeError(f"expected an integer >= 2, got {v}")
    return v


def parse_loads(text: str, field: str = "--loads") -> tuple[float, ...]:
    """Parse ``"100:900:100"`` (start:stop:step, stop included) or ``"100,250,900"`` into loads [N]; the
    analysis checks them (:func:`vsu.analysis.flexure.characterise.check_loads`)."""
    from ..analysis.flexure.characterise import MAX_LOADS

    text = str(text).strip()
    try:
        parts = [float(p) for p in text.split(":" if ":" in text else ",") if p.strip()]
    except ValueError:
        parts = None
    if parts is None or (":" in text and len(parts) != 3):
        raise InputError(field, text, "start:stop:step or a comma-separated list of forces", unit="N")
    if ":" in text:
        start, stop, step = parts
        if not (math.isfinite(start + stop + step) and step > 0 and stop >= start):
            raise InputError(field, text, "start:stop:step with step > 0 and stop >= start", unit="N")
        span = (stop - start) / step  # inf when step is tiny against the span
        if not span + 1e-9 < MAX_LOADS:
            raise InputError(field, text, f"at most {MAX_LOADS} loads", unit="N")
        count = math.floor(span + 1e-9) + 1
        parts = [start + i * step for i in range(count)]
    if parts and max(parts) < LOADS_LOOK_LIKE_KN_BELOW_N and _valid_loads(parts):  # 0.1:0.9:0.1 for kN
        print(f"vsu: warning: {field} {text}: every load is below {LOADS_LOOK_LIKE_KN_BELOW_N:g} N; loads "
              f"are in N (the paper's are {PAPER_LOADS_TEXT}): were they typed in kN?", file=sys.stderr)
    return tuple(parts)


def _valid_loads(loads) -> bool:
    """True when the analysis accepts ``loads`` (else its error is the one message, with no warning)."""
    from ..analysis.flexure.characterise import check_loads

    try:
        check_loads(loads)
    except InputError:
        return False
    return True


def parse_law(text: str, field: str = "--law") -> QuadraticLaw:
    """Parse ``"a,b,c"`` (N/m per N^2, N/m per N, N/m) into a
    :class:`~vsu.analysis.flexure.law.QuadraticLaw`."""
    parts = [p for p in str(text).replace(";", ",").split(",") if p.strip()]
    if len(parts) != 3:
        raise InputError(field, text, "three comma-separated coefficients a,b,c of k = a t^2 + b t + c",
                         unit="N/m, t in N")
    try:
        a, b, c = (float(p) for p in parts)
    except ValueError:
        raise InputError(field, text, "three numbers a,b,c", unit="N/m, t in N") from None
    return QuadraticLaw(a, b, c, name=f"{field} {','.join(p.strip() for p in parts)}")


def as_flags(exc: InputError, flags: Flags | Callable[[argparse.Namespace], Flags], args) -> InputError:
    """An API error about a field the user gave as an option, restated naming the option (``loads_N`` as
    ``--loads``); with (option, argument), the message quotes the option's text as typed."""
    table = flags(args) if callable(flags) else flags
    entry = table.get(exc.field)
    if entry is None:
        return exc
    flag, attr = entry if isinstance(entry, tuple) else (entry, None)
    value = exc.value if attr is None else getattr(args, attr)
    return type(exc)(flag, value, exc.allowed, unit=exc.unit, source=exc.source)


def print_json(obj) -> None:
    """Print one strict JSON object (NaN and infinities as null) to stdout."""
    from ..report.serialise import json_text

    print(json_text(obj))


def add_executor_options(p: argparse.ArgumentParser) -> None:
    """``--workers N`` and, exclusive with it, ``--dask-scheduler ADDRESS`` or ``--dask-local N``."""
    g = p.add_mutually_exclusive_group()
    g.add_argument("-j", "--workers", type=int, default=None, metavar="N",
                   help="local worker processes (default: all cores; 1: in this process)")
    g.add_argument("--dask-scheduler", default=None, metavar="ADDRESS",
                   help="run on the Dask distributed cluster of this scheduler (tcp://HOST:8786; needs "
                   'pip install "vsu[dask]")')
    g.add_argument("--dask-local", type=int, default=None, metavar="N",
                   help="run on a local Dask cluster of N worker processes started for the job")
    from ..analysis.studies.executor import DASK_TIMEOUT_S

    p.add_argument("--dask-timeout", type=float, default=DASK_TIMEOUT_S, metavar="SECONDS",
                   help=f"how long to try to reach --dask-scheduler (default {DASK_TIMEOUT_S:g} s)")


def executor_of(args):
    """The context manager opening the executor the options ask for
    (:func:`vsu.analysis.studies.executor.open_executor`)."""
    from ..analysis.studies.executor import open_executor

    command = getattr(args, "command", "")
    return open_executor(args.workers, dask_scheduler=args.dask_scheduler, dask_local=args.dask_local,
                         dask_timeout_s=args.dask_timeout, quiet=getattr(args, "quiet", False),
                         notify=lambda w: print_warnings(command, [w.replace("workers", "--workers", 1)]))
